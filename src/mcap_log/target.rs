//! The free target in the log (docs/capture.md#in-the-log): its grasp frame on `/tf`, its
//! inertia box in the scene and the grasp wrench as arrows on `/arrows`.
//!
//! The target's CoM frame [`super::TARGET_FRAME`] is written by [`McapLog::log_frames`] from
//! the free target's pose; [`McapLog::log_free_target`] adds `target → grasp` (the grasp point,
//! target axes) and, while the compliant grasp is engaged, the force and moment on the target at
//! the end-effector origin (entity [`GRASP_WRENCH_ENTITY_ID`], in `lvlh`; an empty entity
//! otherwise, so the arrows disappear). Arrow lengths use the log's [`ArrowScale`].

use nalgebra::{Matrix3, Vector3 as NVector3};

use super::foxglove::{FrameTransform, FrameTransforms, KeyValuePair, SceneEntity, SceneUpdate, Time, Vector3};
use super::markers::{arrow, GRASP_FORCE_COLOR, GRASP_TORQUE_COLOR};
use super::{check_finite, write, ArrowScale, McapLog, McapLogError, LVLH_FRAME, TARGET_FRAME};
use crate::core::{model::inertia_box, spatial::Se3, Body, Name};

/// The grasp frame: at the grasp point, target axes, child of [`TARGET_FRAME`].
pub const GRASP_FRAME: &str = "grasp";
/// Entity id of the grasp force and moment arrows, on `/arrows`.
pub const GRASP_WRENCH_ENTITY_ID: &str = "grasp_wrench";

/// The compliant grasp's wrench on the target, LVLH axes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct GraspArrows {
    /// Application point: the end-effector origin, LVLH (m).
    pub point_L_m: [f64; 3],
    /// Force on the target, LVLH axes (N).
    pub force_L_n: [f64; 3],
    /// Moment on the target about `point_L_m`, LVLH axes (N m).
    pub torque_L_nm: [f64; 3],
}

/// Edges of the inertia-equivalent box of a target of `mass_kg` (kg) and inertia
/// `inertia_com_kgm2` about its CoM (kg m², target axes), as for the servicer's base
/// ([`inertia_box`]); `None` if the mass properties are not a valid body.
pub fn target_box_m(mass_kg: f64, inertia_com_kgm2: &Matrix3<f64>) -> Option<[f64; 3]> {
    let name = Name::new(TARGET_FRAME).ok()?;
    let body = Body::new(&name, mass_kg, NVector3::zeros(), *inertia_com_kgm2).ok()?;
    inertia_box(&body).map(|b| b.edges_m.into())
}

/// The grasp wrench entity in `lvlh` (no arrows for `None`); the full-precision force and
/// moment magnitudes in its metadata (`force_n`, `torque_nm`).
fn grasp_wrench_entity(
    stamp: Time,
    wrench: Option<&GraspArrows>,
    scale: &ArrowScale,
) -> Result<SceneEntity, McapLogError> {
    let mut e = SceneEntity::new(stamp, LVLH_FRAME, GRASP_WRENCH_ENTITY_ID);
    let Some(w) = wrench else { return Ok(e) };
    check_finite("grasp point", &w.point_L_m)?;
    check_finite("grasp force", &w.force_L_n)?;
    check_finite("grasp torque", &w.torque_L_nm)?;
    let at = Vector3 { x: w.point_L_m[0], y: w.point_L_m[1], z: w.point_L_m[2] };
    for (v, per_m, color) in [
        (w.force_L_n, scale.force_n_per_m, GRASP_FORCE_COLOR),
        (w.torque_L_nm, scale.torque_nm_per_m, GRASP_TORQUE_COLOR),
    ] {
        e.arrows.extend(arrow(v, per_m, color).map(|mut a| {
            a.pose.position = at;
            a
        }));
    }
    let norm = |v: [f64; 3]| NVector3::from(v).norm();
    e.metadata = vec![
        KeyValuePair { key: "force_n".into(), value: format!("{}", norm(w.force_L_n)) },
        KeyValuePair { key: "torque_nm".into(), value: format!("{}", norm(w.torque_L_nm)) },
    ];
    Ok(e)
}

impl McapLog {
    /// Writes the free target's step at time `t` (s): `target → grasp` on `/tf` for the grasp
    /// point `r_GC_C` (m, from the target CoM, target axes) and the grasp wrench on `/arrows`
    /// (`None`: the grasp is not engaged). Fails if the model has a frame named `grasp`.
    #[allow(non_snake_case)]
    pub fn log_free_target(
        &mut self,
        t: f64,
        r_GC_C: [f64; 3],
        wrench: Option<&GraspArrows>,
    ) -> Result<(), McapLogError> {
        if self.model.frames().iter().any(|f| f.name.as_str() == GRASP_FRAME) {
            return Err(McapLogError::Invalid(format!(
                "frame `{GRASP_FRAME}` of the model collides with the grasp frame"
            )));
        }
        check_finite("grasp point r_GC_C", &r_GC_C)?;
        let ns = self.stamp_ns(t)?;
        let stamp = Time::from_nanos(ns);
        let grasp = Se3::new(Matrix3::identity(), r_GC_C.into());
        let transforms = vec![FrameTransform::from_placement(stamp, TARGET_FRAME, GRASP_FRAME, &grasp)];
        let batch = FrameTransforms { transforms };
        write(&mut self.writer, &self.path, &mut self.buf, &mut self.tf, ns, &batch)?;
        let entities = vec![grasp_wrench_entity(stamp, wrench, &self.arrow_scale)?];
        write(
            &mut self.writer,
            &self.path,
            &mut self.buf,
            &mut self.arrows,
            ns,
            &SceneUpdate { deletions: super::foxglove::EmptyList, entities },
        )
    }
}
