//! `Robot`: a floating-base model and its workspace (the Python `cfsr.Robot`).

use cfsr_core::dynamics::{self, ExternalForces, RootMotion};
use cfsr_core::kinematics::{self, ReferenceFrame};
use cfsr_core::model::{link_radius_m, MIN_LINK_RADIUS_M};
use cfsr_core::spatial::{Force, Se3};
use cfsr_core::{config, Data, Error, JointKind, Model};
use nalgebra::Vector3;
use wasm_bindgen::prelude::*;

use crate::drawing::inertia_box_row;

/// A floating-base robot (spacecraft base + tree of arms) and a workspace to evaluate it.
///
/// Conventions (Pinocchio's free-flyer layout, SI units): `q` (nq) = [base origin (m) in the
/// reference frame, quaternion x y z w (base → reference), joints]; `v` and `tau` (nv) = [base
/// linear (m/s) / force (N), angular (rad/s) / moment about the base origin (N m), both in base
/// axes, joint rates / efforts]. 6-vectors and 6-row Jacobians are `[linear; angular]`. The
/// reference frame is treated as inertial, without gravity (free flight). Matrices are flat
/// row-major `Float64Array`s. Wrong lengths, NaN/Inf, a non-unit quaternion or an unknown
/// frame throw an `Error` with the core's message.
#[wasm_bindgen]
pub struct Robot {
    model: Box<Model>,
    data: Box<Data>,
}

/// 4 × 4 homogeneous transform `[[R, p], [0, 1]]`, row-major, appended to `out`.
pub(crate) fn push_transform(out: &mut Vec<f64>, x: &Se3) {
    for i in 0..3 {
        out.extend_from_slice(&[x.rotation[(i, 0)], x.rotation[(i, 1)], x.rotation[(i, 2)], x.translation[i]]);
    }
    out.extend_from_slice(&[0.0, 0.0, 0.0, 1.0]);
}

/// Writes `flat` (n_bodies × 6 row-major, per body `[force (N); moment about the body origin
/// (N m)]` in the body's axes) into the first n_bodies entries of `out`, after checking its
/// length and finiteness.
pub(crate) fn fill_external_forces(model: &Model, flat: &[f64], out: &mut ExternalForces) -> Result<(), Error> {
    config::check_vector("f_ext", flat, 6 * model.n_bodies())?;
    for (force, r) in out.forces.iter_mut().zip(flat.chunks_exact(6)) {
        *force = Force::new(Vector3::new(r[3], r[4], r[5]), Vector3::new(r[0], r[1], r[2]));
    }
    Ok(())
}

/// The first `rows × cols` block of a core matrix, row-major.
fn block(rows: usize, cols: usize, at: impl Fn(usize, usize) -> f64) -> Vec<f64> {
    (0..rows).flat_map(|r| (0..cols).map(move |c| (r, c))).map(|(r, c)| at(r, c)).collect()
}

impl Robot {
    pub(crate) fn new(model: Model) -> Self {
        Self { model: Box::new(model), data: Box::new(Data::new()) }
    }

    pub(crate) fn model(&self) -> &Model {
        &self.model
    }

    /// `f_ext` (n_bodies × 6, rows `[force; moment]` in body axes) → core external forces.
    fn external_forces(&self, f_ext: Option<Vec<f64>>) -> Result<Option<Box<ExternalForces>>, Error> {
        let Some(flat) = f_ext else { return Ok(None) };
        let mut out = Box::new(ExternalForces::zero());
        fill_external_forces(&self.model, &flat, &mut out)?;
        Ok(Some(out))
    }

    fn position_limits(&self, upper: bool) -> Vec<f64> {
        let mut out = vec![if upper { f64::INFINITY } else { f64::NEG_INFINITY }; self.model.nq()];
        for (k, j) in self.model.joints().iter().enumerate() {
            if j.kind != JointKind::Continuous {
                out[self.model.q_index(k)] = if upper { j.limits.upper } else { j.limits.lower };
            }
        }
        out
    }

    fn joint_limits(&self, limit: impl Fn(&cfsr_core::JointLimits) -> f64) -> Vec<f64> {
        let mut out = vec![f64::INFINITY; self.model.nv()];
        for (k, j) in self.model.joints().iter().enumerate() {
            out[6 + k] = limit(&j.limits);
        }
        out
    }
}

#[wasm_bindgen]
impl Robot {
    /// The built-in default servicer (500 kg bus, 7-DoF arm; no file needed).
    #[wasm_bindgen(js_name = default)]
    pub fn default_servicer() -> Result<Robot, JsError> {
        Ok(Self::new(cfsr_core::robots::default_servicer()?))
    }

    /// Builds the robot from URDF text on a free-flying base, as Pinocchio's
    /// `buildModelFromUrdf(path, JointModelFreeFlyer())` (same body, joint, frame and `q`
    /// order; fixed joints merged). Throws an `Error` naming the offending link or joint.
    pub fn from_urdf_string(text: &str) -> Result<Robot, JsError> {
        Ok(Self::new(cfsr::urdf::load_str(text, None)?))
    }

    /// Robot name (the URDF `<robot name>`).
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.model.name().to_owned()
    }

    /// Configuration dimension: 7 + one entry per joint (two per continuous joint).
    #[wasm_bindgen(getter)]
    pub fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Velocity dimension: 6 + number of joints.
    #[wasm_bindgen(getter)]
    pub fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Number of moving joints n (= nv − 6).
    #[wasm_bindgen(getter)]
    pub fn n_joints(&self) -> usize {
        self.model.n_joints()
    }

    /// Number of bodies, base included (= n + 1).
    #[wasm_bindgen(getter)]
    pub fn n_bodies(&self) -> usize {
        self.model.n_bodies()
    }

    /// Total mass (kg).
    #[wasm_bindgen(getter)]
    pub fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Joint names in velocity order: joint k drives `v[6 + k]` and moves body k + 1.
    #[wasm_bindgen(getter)]
    pub fn joint_names(&self) -> Vec<String> {
        self.model.joint_names().iter().map(|n| n.as_str().to_owned()).collect()
    }

    /// Body names, base first (the row order of `f_ext` and of `body_placements`).
    #[wasm_bindgen(getter)]
    pub fn body_names(&self) -> Vec<String> {
        self.model.body_names().iter().map(|n| n.as_str().to_owned()).collect()
    }

    /// Names of all frames, accepted by `frame_pose` / `frame_jacobian`.
    #[wasm_bindgen(getter)]
    pub fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.as_str().to_owned()).collect()
    }

    /// Kind of every joint: `"revolute"` (rad, N m), `"continuous"` (unbounded revolute, two
    /// `q` entries cos θ, sin θ) or `"prismatic"` (m, N).
    #[wasm_bindgen(getter)]
    pub fn joint_kinds(&self) -> Vec<String> {
        let name = |k: JointKind| match k {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        };
        self.model.joints().iter().map(|j| name(j.kind).to_owned()).collect()
    }

    /// Parent body of every body (n_bodies), −1 for the base.
    #[wasm_bindgen(getter)]
    pub fn body_parents(&self) -> Vec<i32> {
        (0..self.model.n_bodies()).map(|b| self.model.parent_of(b).map_or(-1, |p| p as i32)).collect()
    }

    /// Lower position limit of every `q` entry (nq): −∞ for the base and continuous joints.
    #[wasm_bindgen(getter)]
    pub fn lower_limits(&self) -> Vec<f64> {
        self.position_limits(false)
    }

    /// Upper position limit of every `q` entry (nq): +∞ for the base and continuous joints.
    #[wasm_bindgen(getter)]
    pub fn upper_limits(&self) -> Vec<f64> {
        self.position_limits(true)
    }

    /// Velocity limit of every `v` entry (nv), +∞ for the base and where the URDF gives none.
    #[wasm_bindgen(getter)]
    pub fn velocity_limits(&self) -> Vec<f64> {
        self.joint_limits(|l| l.velocity)
    }

    /// Effort limit of every `tau` entry (nv), +∞ for the base and where the URDF gives none.
    #[wasm_bindgen(getter)]
    pub fn effort_limits(&self) -> Vec<f64> {
        self.joint_limits(|l| l.effort)
    }

    /// Index in `q` of joint k's first entry (a continuous joint takes two: cos, sin).
    pub fn q_index(&self, joint: usize) -> Result<usize, JsError> {
        if joint >= self.model.n_joints() {
            return Err(Error::UnknownJoint { index: joint }.into());
        }
        Ok(self.model.q_index(joint))
    }

    /// The neutral configuration (nq): base at the reference origin, identity attitude,
    /// every joint at 0 (or the nearest limit).
    pub fn neutral(&self) -> Result<Vec<f64>, JsError> {
        let mut out = vec![0.0; self.model.nq()];
        config::neutral(&self.model, &mut out)?;
        Ok(out)
    }

    /// A reproducible random configuration (nq) for `seed` (the core's generator: base in
    /// [−1, 1]³ m, uniform attitude, joints uniform within their limits or [−π, π]).
    pub fn random_configuration(&self, seed: u32) -> Result<Vec<f64>, JsError> {
        let mut out = vec![0.0; self.model.nq()];
        config::random_configuration(&self.model, u64::from(seed), &mut out)?;
        Ok(out)
    }

    /// Writes joint k's position `x` (rad or m) into `q` (nq) in the joint's layout and
    /// returns the new `q`.
    pub fn set_joint_position(&self, q: &[f64], joint: usize, x: f64) -> Result<Vec<f64>, JsError> {
        let mut out = q.to_vec();
        config::set_joint_position(&self.model, joint, x, &mut out)?;
        Ok(out)
    }

    /// q ⊕ v dt (nq): the configuration reached from `q` at constant `v` after `dt` s.
    pub fn integrate(&self, q: &[f64], v: &[f64], dt: f64) -> Result<Vec<f64>, JsError> {
        let mut out = vec![0.0; self.model.nq()];
        config::integrate(&self.model, q, v, dt, &mut out)?;
        Ok(out)
    }

    /// Joint-space inertia H(q) (nv × nv, row-major), composite-rigid-body algorithm.
    pub fn mass_matrix(&mut self, q: &[f64]) -> Result<Vec<f64>, JsError> {
        let nv = self.model.nv();
        let h = dynamics::crba(&self.model, &mut self.data, q)?;
        Ok(block(nv, nv, |r, c| h[(r, c)]))
    }

    /// Bias forces b(q, v) = C(q, v) v (nv), zero gravity.
    pub fn bias_forces(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, JsError> {
        Ok(dynamics::bias_forces(&self.model, &mut self.data, q, v, &RootMotion::INERTIAL)?.to_vec())
    }

    /// Forward dynamics v̇ (nv) solving H v̇ + b = tau + Σ Jᵢᵀ f_extᵢ (articulated-body
    /// algorithm). `f_ext` (optional, n_bodies × 6 row-major): per body `[force (N); moment
    /// about the body origin (N m)]` in the body's axes. Each call copies its arguments and
    /// returns a new array (≈ 1–3 µs from JavaScript, as much as the ABA itself); for one call
    /// per state in a loop use a `DynamicsWorkspace`, which does neither.
    pub fn forward_dynamics(
        &mut self,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        f_ext: Option<Vec<f64>>,
    ) -> Result<Vec<f64>, JsError> {
        let fext = self.external_forces(f_ext)?;
        Ok(dynamics::aba(&self.model, &mut self.data, q, v, tau, &RootMotion::INERTIAL, fext.as_deref())?.to_vec())
    }

    /// `forward_dynamics` for N states in one call (N × nv, row-major): `Q` (N × nq), `V` and
    /// `TAU` (N × nv), row-major, no external forces. Equals a loop over `forward_dynamics`
    /// exactly and saves its per-call cost of crossing into JavaScript. A bad row throws an
    /// `Error` naming it.
    #[allow(non_snake_case)]
    pub fn forward_dynamics_batch(&mut self, Q: &[f64], V: &[f64], TAU: &[f64]) -> Result<Vec<f64>, JsError> {
        let (nq, nv) = (self.model.nq(), self.model.nv());
        if !Q.len().is_multiple_of(nq) {
            return Err(JsError::new(&format!("`Q` has length {}, not a multiple of nq = {nq}", Q.len())));
        }
        let n = Q.len() / nq;
        config::check_vector("V", V, n * nv)?;
        config::check_vector("TAU", TAU, n * nv)?;
        let mut out = Vec::with_capacity(n * nv);
        for (i, ((q, v), tau)) in Q.chunks_exact(nq).zip(V.chunks_exact(nv)).zip(TAU.chunks_exact(nv)).enumerate() {
            let a = dynamics::aba(&self.model, &mut self.data, q, v, tau, &RootMotion::INERTIAL, None)
                .map_err(|e| JsError::new(&format!("forward_dynamics_batch: row {i}: {e}")))?;
            out.extend_from_slice(a);
        }
        Ok(out)
    }

    /// Inverse dynamics tau (nv) = H a + b − Σ Jᵢᵀ f_extᵢ (recursive Newton–Euler); `f_ext`
    /// as in `forward_dynamics`.
    pub fn inverse_dynamics(
        &mut self,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        f_ext: Option<Vec<f64>>,
    ) -> Result<Vec<f64>, JsError> {
        let fext = self.external_forces(f_ext)?;
        Ok(dynamics::rnea(&self.model, &mut self.data, q, v, a, &RootMotion::INERTIAL, fext.as_deref())?.to_vec())
    }

    /// System centre of mass (3) in the reference frame (m).
    pub fn center_of_mass(&mut self, q: &[f64]) -> Result<Vec<f64>, JsError> {
        Ok(kinematics::center_of_mass(&self.model, &mut self.data, q)?.as_slice().to_vec())
    }

    /// Spatial momentum (6) relative to the reference frame, reference axes: [linear
    /// (kg m/s); angular about the reference origin (kg m²/s)].
    pub fn momentum(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, JsError> {
        let h = dynamics::momentum(&self.model, &mut self.data, q, v)?;
        Ok(vec![h.linear.x, h.linear.y, h.linear.z, h.angular.x, h.angular.y, h.angular.z])
    }

    /// Kinetic energy ½ vᵀ H v (J) relative to the reference frame.
    pub fn kinetic_energy(&mut self, q: &[f64], v: &[f64]) -> Result<f64, JsError> {
        Ok(dynamics::kinetic_energy(&self.model, &mut self.data, q, v)?)
    }

    /// Placement of frame `name` (4 × 4 row-major): frame → reference, `[[R, p], [0, 1]]`.
    pub fn frame_pose(&mut self, q: &[f64], name: &str) -> Result<Vec<f64>, JsError> {
        let frame = self.model.frame_index(name)?;
        kinematics::forward_kinematics(&self.model, &mut self.data, q)?;
        let mut out = Vec::with_capacity(16);
        push_transform(&mut out, &self.data.frame_placements[frame]);
        Ok(out)
    }

    /// Jacobian of frame `name` (6 × nv row-major), rows [linear (m/s); angular (rad/s)] per
    /// unit of each `v` entry. `reference`: `"aligned"` (default; reference axes at the frame
    /// origin, Pinocchio's LOCAL_WORLD_ALIGNED) or `"local"` (the frame's axes).
    pub fn frame_jacobian(&mut self, q: &[f64], name: &str, reference: Option<String>) -> Result<Vec<f64>, JsError> {
        let rf = match reference.as_deref().unwrap_or("aligned") {
            "aligned" => ReferenceFrame::Aligned,
            "local" => ReferenceFrame::Local,
            other => return Err(JsError::new(&format!("`reference` must be \"aligned\" or \"local\", got {other:?}"))),
        };
        let frame = self.model.frame_index(name)?;
        let nv = self.model.nv();
        let j = kinematics::frame_jacobian(&self.model, &mut self.data, q, frame, rf)?;
        Ok(block(6, nv, |r, c| j[(r, c)]))
    }

    /// Placement of every body (n_bodies × 16): consecutive 4 × 4 row-major transforms body →
    /// reference, base first.
    pub fn body_placements(&mut self, q: &[f64]) -> Result<Vec<f64>, JsError> {
        kinematics::forward_kinematics(&self.model, &mut self.data, q)?;
        let mut out = Vec::with_capacity(16 * self.model.n_bodies());
        for x in &self.data.placements[..self.model.n_bodies()] {
            push_transform(&mut out, x);
        }
        Ok(out)
    }

    /// The links as segments for drawing (k × 7, reference frame, m): `[a; b; radius]` from each
    /// moving body's origin to each child body's origin and to each other frame on it (tool
    /// frames, merged fixed links; the base is drawn as its box), of the core's display radius (`cfsr_core::model::link_radius_m`, as
    /// the PNG renderer and the Foxglove scene draw links); zero-length segments left out.
    pub fn link_segments(&mut self, q: &[f64]) -> Result<Vec<f64>, JsError> {
        kinematics::forward_kinematics(&self.model, &mut self.data, q)?;
        let d = &self.data;
        let children = (1..self.model.n_bodies()).map(|b| (self.model.parent_of(b).unwrap_or(0), d.placements[b]));
        let frames = self.model.frames().iter().enumerate().map(|(f, frame)| (frame.body, d.frame_placements[f]));
        let mut out = Vec::new();
        for (body, end) in children.chain(frames) {
            let a = d.placements[body].translation;
            let b = end.translation;
            if body != 0 && (b - a).norm() > 1e-9 {
                let end_b = d.placements[body].act_inv_point(&b);
                let radius = self.model.bodies().get(body).map_or(MIN_LINK_RADIUS_M, |x| link_radius_m(x, &end_b));
                out.extend_from_slice(&[a.x, a.y, a.z, b.x, b.y, b.z, radius]);
            }
        }
        Ok(out)
    }

    /// Inertia-equivalent box of every body (n_bodies × 15, body coordinates): centre (3, m),
    /// a row-major rotation box → body (9), half edge lengths (3, m); all zero for a massless
    /// body. The core's display box (`cfsr_core::model::inertia_box`), as the PNG renderer and
    /// the Foxglove scene draw it.
    pub fn inertia_boxes(&self) -> Vec<f64> {
        self.model.bodies().iter().flat_map(inertia_box_row).collect()
    }
}
