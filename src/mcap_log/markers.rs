//! What changes in the 3-D view at every logged step: the grasp point, the end-effector trail
//! and the wrench arrows on the base.
//!
//! The trail is incremental: each step's message carries only the points since the last
//! keyframe (entity [`TRAIL_RECENT_ENTITY_ID`] on `/markers`); every [`KEYFRAME_EVERY`] points
//! the trail from the start (decimated to at most [`MAX_TRAIL_POINTS`]) is written once on
//! `/trail` (entity [`TRAIL_ENTITY_ID`]). A player that jumps to a time shows the last message
//! of each topic, so the two together draw the whole trail at any time, while the file holds
//! each point about `1 + MAX_TRAIL_POINTS / KEYFRAME_EVERY` times instead of once per step.
//!
//! Positions and arrow lengths are rounded to micrometres ([`round_um`]): they are drawn, not
//! read back (the numeric topics keep full precision), and short numbers keep the log small.

use nalgebra::{UnitQuaternion, Vector3 as NVector3};

use super::foxglove::{
    ArrowPrimitive, Color, LinePrimitive, Pose, Quaternion, SceneEntity, SpherePrimitive, Time, Vector3,
};
use super::{check_finite, McapLogError};

/// Entity id of the grasp-point sphere on `/markers`.
pub const GRASP_ENTITY_ID: &str = "grasp_point";
/// Entity id of the trail from the start to the last keyframe, on `/trail`.
pub const TRAIL_ENTITY_ID: &str = "end_effector_trail";
/// Entity id of the trail since the last keyframe, on `/markers`.
pub const TRAIL_RECENT_ENTITY_ID: &str = "end_effector_trail_recent";
/// Entity id of the commanded base force and torque arrows, on `/arrows`.
pub const BASE_WRENCH_ENTITY_ID: &str = "base_wrench";
/// Entity id of the arm's reaction force and torque arrows on the base, on `/arrows`.
pub const ARM_REACTION_ENTITY_ID: &str = "arm_reaction";
/// Points between two trail keyframes.
pub const KEYFRAME_EVERY: usize = 32;
/// Most points a trail keyframe holds (older points are decimated by two when it would exceed).
pub const MAX_TRAIL_POINTS: usize = 1024;

/// Diameter of the grasp-point sphere (m).
const GRASP_DIAMETER_M: f64 = 0.06;
/// Colour of the grasp point (red).
const GRASP_COLOR: Color = Color { r: 0.9, g: 0.1, b: 0.1, a: 1.0 };
/// Colour of the end-effector trail (green).
const TRAIL_COLOR: Color = Color { r: 0.2, g: 0.8, b: 0.3, a: 1.0 };
/// Trail thickness (screen pixels).
const TRAIL_THICKNESS_PX: f64 = 2.0;
/// Colours of the commanded base force and torque arrows (blue, cyan).
const BASE_FORCE_COLOR: Color = Color { r: 0.15, g: 0.35, b: 0.95, a: 1.0 };
const BASE_TORQUE_COLOR: Color = Color { r: 0.1, g: 0.8, b: 0.9, a: 1.0 };
/// Colours of the arm reaction force and torque arrows (magenta, purple).
const ARM_FORCE_COLOR: Color = Color { r: 0.9, g: 0.2, b: 0.7, a: 1.0 };
const ARM_TORQUE_COLOR: Color = Color { r: 0.55, g: 0.3, b: 0.85, a: 1.0 };
/// Colours of the grasp force and moment arrows on the target (red, orange).
pub const GRASP_FORCE_COLOR: Color = Color { r: 0.95, g: 0.15, b: 0.15, a: 1.0 };
pub const GRASP_TORQUE_COLOR: Color = Color { r: 1.0, g: 0.6, b: 0.1, a: 1.0 };
/// Arrows shorter than this are not drawn (m).
const MIN_ARROW_M: f64 = 1e-3;
/// Arrow shaft and head diameters, longest head (m).
const SHAFT_DIAMETER_M: f64 = 0.02;
const HEAD_DIAMETER_M: f64 = 0.05;
const MAX_HEAD_M: f64 = 0.1;

/// A force and a torque on the base, base-frame components, torque about the base origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct BaseWrench {
    /// Force, base axes (N).
    pub force_B_n: [f64; 3],
    /// Torque about the base origin, base axes (N m).
    pub torque_B_nm: [f64; 3],
}

/// The markers of one step (see [`super::McapLog::log_markers`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Markers {
    /// Grasp point on the target, LVLH (m); `None` draws none.
    pub grasp_point_L: Option<[f64; 3]>,
    /// End-effector position, LVLH (m): the next trail point; `None` adds none.
    pub end_effector_L: Option<[f64; 3]>,
    /// The commanded base force and torque (thrusters, reaction wheels); `None` draws none.
    pub commanded_B: Option<BaseWrench>,
    /// The arm's reaction on the base; `None` draws none.
    pub arm_reaction_B: Option<BaseWrench>,
}

/// Arrow lengths: a force of `force_n_per_m` N (a torque of `torque_nm_per_m` N m) is drawn
/// 1 m long.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArrowScale {
    /// Force per metre of arrow (N/m), > 0.
    pub force_n_per_m: f64,
    /// Torque per metre of arrow (N m/m), > 0.
    pub torque_nm_per_m: f64,
}

/// `x` rounded to a micrometre (m).
pub fn round_um(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// `p` with each coordinate rounded to a micrometre.
fn point_um(p: [f64; 3]) -> Vector3 {
    Vector3 { x: round_um(p[0]), y: round_um(p[1]), z: round_um(p[2]) }
}

/// The end-effector trail: points up to the last keyframe and since.
#[derive(Clone, Debug, Default)]
pub struct Trail {
    keyframe: Vec<[f64; 3]>,
    recent: Vec<[f64; 3]>,
}

impl Trail {
    /// Adds `p`; returns the trail from the start when a keyframe is due (then the recent
    /// points restart at `p`).
    pub fn push(&mut self, p: [f64; 3]) -> Option<&[[f64; 3]]> {
        self.recent.push(p);
        if self.recent.len() <= KEYFRAME_EVERY {
            return None;
        }
        let skip = usize::from(!self.keyframe.is_empty()); // the first recent point ends the keyframe
        self.keyframe.extend_from_slice(&self.recent[skip..]);
        while self.keyframe.len() > MAX_TRAIL_POINTS {
            let last = self.keyframe[self.keyframe.len() - 1];
            self.keyframe = self.keyframe.iter().step_by(2).copied().collect();
            if self.keyframe.last() != Some(&last) {
                self.keyframe.push(last);
            }
        }
        self.recent.clear();
        self.recent.push(p);
        Some(&self.keyframe)
    }

    /// The points since the last keyframe (starting at its last point).
    pub fn recent(&self) -> &[[f64; 3]] {
        &self.recent
    }
}

/// Entity `slot` of `entities`, ready to be filled for `id` in `frame` at `stamp`: the one
/// already there, reused in place (no allocation) when it has that id and frame, else a new
/// one (the entities from `slot` on dropped). Its primitive lists are what the caller left.
pub fn entity_at<'a>(
    entities: &'a mut Vec<SceneEntity>,
    slot: usize,
    stamp: Time,
    frame: &str,
    id: &str,
) -> &'a mut SceneEntity {
    if !entities.get(slot).is_some_and(|e| e.id == id && e.frame_id == frame) {
        entities.truncate(slot);
        entities.push(SceneEntity::new(stamp, frame, id));
    }
    let e = &mut entities[slot];
    e.timestamp = stamp;
    e
}

/// Makes `e`'s only primitive the line strip through `points` (LVLH, rounded to
/// micrometres), reusing its line and point list when it has one.
pub fn set_trail(e: &mut SceneEntity, points: &[[f64; 3]]) {
    e.lines.truncate(1);
    if e.lines.is_empty() {
        e.lines.push(LinePrimitive {
            line_type: 0,
            pose: Pose::at(Vector3 { x: 0.0, y: 0.0, z: 0.0 }),
            thickness: TRAIL_THICKNESS_PX,
            scale_invariant: true,
            points: Vec::with_capacity(points.len()),
            color: TRAIL_COLOR,
            colors: Vec::new(),
            indices: Vec::new(),
        });
    }
    let line = &mut e.lines[0];
    line.points.clear();
    line.points.extend(points.iter().map(|&p| point_um(p)));
}

/// Makes `e`'s only primitive the grasp-point sphere at `p` (LVLH).
pub fn set_grasp(e: &mut SceneEntity, p: [f64; 3]) -> Result<(), McapLogError> {
    check_finite("grasp point", &p)?;
    let d = GRASP_DIAMETER_M;
    e.spheres.clear();
    e.spheres.push(SpherePrimitive {
        pose: Pose::at(point_um(p)),
        size: Vector3 { x: d, y: d, z: d },
        color: GRASP_COLOR,
    });
    Ok(())
}

/// The orientation taking the local +x axis onto `d` (a half turn about z when `d` ∥ −x).
pub fn x_onto(d: &NVector3<f64>) -> Quaternion {
    let q = UnitQuaternion::rotation_between(&NVector3::x(), d)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&NVector3::z_axis(), std::f64::consts::PI));
    Quaternion::from_rotation(q.to_rotation_matrix().matrix())
}

/// An arrow from the frame origin along `v`, `v / per_m` metres long; `None` when shorter
/// than `MIN_ARROW_M`.
pub fn arrow(v: [f64; 3], per_m: f64, color: Color) -> Option<ArrowPrimitive> {
    let v = NVector3::from(v);
    let length = round_um(v.norm() / per_m);
    if length < MIN_ARROW_M {
        return None;
    }
    let head = round_um((0.2 * length).min(MAX_HEAD_M));
    Some(ArrowPrimitive {
        pose: Pose { position: Vector3 { x: 0.0, y: 0.0, z: 0.0 }, orientation: x_onto(&v) },
        shaft_length: round_um(length - head),
        shaft_diameter: SHAFT_DIAMETER_M,
        head_length: head,
        head_diameter: HEAD_DIAMETER_M,
        color,
    })
}

/// Makes `e`'s primitives the arrows of `wrench` at the origin of its frame: force then torque.
fn set_wrench(e: &mut SceneEntity, wrench: &BaseWrench, scale: &ArrowScale, colors: [Color; 2]) {
    e.arrows.clear();
    e.arrows.extend(arrow(wrench.force_B_n, scale.force_n_per_m, colors[0]));
    e.arrows.extend(arrow(wrench.torque_B_nm, scale.torque_nm_per_m, colors[1]));
}

/// Makes `entities` the commanded-wrench and arm-reaction entities of `markers` in the base
/// frame `frame`, reusing those already there ([`entity_at`]).
pub fn set_arrow_entities(
    entities: &mut Vec<SceneEntity>,
    stamp: Time,
    frame: &str,
    markers: &Markers,
    scale: &ArrowScale,
) -> Result<(), McapLogError> {
    let wrenches = [
        (&markers.commanded_B, BASE_WRENCH_ENTITY_ID, [BASE_FORCE_COLOR, BASE_TORQUE_COLOR]),
        (&markers.arm_reaction_B, ARM_REACTION_ENTITY_ID, [ARM_FORCE_COLOR, ARM_TORQUE_COLOR]),
    ];
    let mut n = 0;
    for (wrench, id, colors) in wrenches {
        if let Some(w) = wrench {
            check_finite("base force", &w.force_B_n)?;
            check_finite("base torque", &w.torque_B_nm)?;
            set_wrench(entity_at(entities, n, stamp, frame, id), w, scale, colors);
            n += 1;
        }
    }
    entities.truncate(n);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x_onto_maps_x_to_the_direction() {
        for d in [[0.0, 2.0, 0.0], [-3.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.0, 0.0, -0.5]] {
            let d = NVector3::from(d);
            let q = x_onto(&d);
            let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
            assert!((r * NVector3::x() - d.normalize()).norm() < 1e-12, "{d:?}");
        }
    }

    #[test]
    fn keyframe_and_recent_points_cover_the_whole_trail() {
        let mut trail = Trail::default();
        let n = 5 * KEYFRAME_EVERY + 7;
        let mut last_keyframe = Vec::new();
        for k in 0..n {
            if let Some(kf) = trail.push([k as f64, 0.0, 0.0]) {
                last_keyframe = kf.to_vec();
            }
        }
        // The keyframe runs from the first point to where the recent points start, which run
        // to the newest point: together, every point once (no decimation yet).
        let recent = trail.recent();
        assert_eq!(last_keyframe.first(), Some(&[0.0, 0.0, 0.0]));
        assert_eq!(last_keyframe.last(), recent.first());
        assert_eq!(recent.last(), Some(&[(n - 1) as f64, 0.0, 0.0]));
        let all: Vec<f64> = last_keyframe.iter().chain(&recent[1..]).map(|p| p[0]).collect();
        assert_eq!(all, (0..n).map(|k| k as f64).collect::<Vec<_>>());
        assert!(recent.len() <= KEYFRAME_EVERY);
    }

    #[test]
    fn long_trails_are_decimated_and_keep_their_ends() {
        let mut trail = Trail::default();
        let mut longest = 0;
        let mut last = Vec::new();
        for k in 0..20 * MAX_TRAIL_POINTS {
            if let Some(kf) = trail.push([k as f64, 1.0, 2.0]) {
                longest = longest.max(kf.len());
                last = kf.to_vec();
            }
        }
        assert!(longest <= MAX_TRAIL_POINTS, "{longest}");
        assert_eq!(last[0], [0.0, 1.0, 2.0]);
        assert_eq!(last.last(), trail.recent().first());
    }

    #[test]
    fn arrow_length_follows_the_scale() {
        let a = arrow([3.0, 4.0, 0.0], 10.0, BASE_FORCE_COLOR).unwrap();
        assert!((a.shaft_length + a.head_length - 0.5).abs() < 1e-12);
        assert!(arrow([1e-4, 0.0, 0.0], 1.0, BASE_FORCE_COLOR).is_none());
    }
}
