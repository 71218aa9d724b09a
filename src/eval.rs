//! The `cfsr eval` contract: dynamics quantities for given states, for cross-checking with
//! other tools (zero gravity, the reference frame treated as inertial).
//!
//! ```text
//! states.json:  {"states": [{"q": [...], "v": [...], "tau": [...]}, ...]}
//! results.json: {"nq", "nv", "total_mass", "results": [{"mass_matrix", "bias", "acceleration",
//!                "com", "momentum": {"linear", "angular"}, "kinetic_energy",
//!                "frame": {"name", "position", "rotation", "jacobian"}}]}
//! ```
//! Momentum is about the reference origin in reference axes; the frame Jacobian is 6 × nv,
//! rows `[linear; angular]`, reference-aligned axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).

use serde::{Deserialize, Serialize};

use crate::core::{
    dynamics::{aba, bias_forces, crba, kinetic_energy, momentum, RootMotion},
    kinematics::{center_of_mass, frame_jacobian, ReferenceFrame},
    Data, Model,
};

/// One input state, public layout.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Configuration (nq).
    pub q: Vec<f64>,
    /// Velocity (nv).
    pub v: Vec<f64>,
    /// Generalized force (nv) for the forward dynamics.
    pub tau: Vec<f64>,
}

/// The input document.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct States {
    /// The states to evaluate.
    pub states: Vec<State>,
}

/// Spatial momentum about the reference origin, reference axes.
#[derive(Debug, Serialize)]
pub struct Momentum {
    /// Linear momentum (kg m/s).
    pub linear: [f64; 3],
    /// Angular momentum about the reference origin (kg m²/s).
    pub angular: [f64; 3],
}

/// Pose and Jacobian of the requested frame.
#[derive(Debug, Serialize)]
pub struct FrameResult {
    /// Frame name.
    pub name: String,
    /// Origin in the reference frame (m).
    pub position: [f64; 3],
    /// Rotation frame → reference, rows.
    pub rotation: [[f64; 3]; 3],
    /// 6 × nv Jacobian, rows `[linear; angular]`, reference-aligned axes.
    pub jacobian: Vec<Vec<f64>>,
}

/// Results for one state.
#[derive(Debug, Serialize)]
pub struct StateResult {
    /// H(q), nv × nv, rows.
    pub mass_matrix: Vec<Vec<f64>>,
    /// C(q, v) v.
    pub bias: Vec<f64>,
    /// Forward dynamics v̇ for `tau`.
    pub acceleration: Vec<f64>,
    /// System centre of mass (m).
    pub com: [f64; 3],
    /// Spatial momentum.
    pub momentum: Momentum,
    /// Kinetic energy (J).
    pub kinetic_energy: f64,
    /// The requested frame.
    pub frame: FrameResult,
}

/// The output document.
#[derive(Debug, Serialize)]
pub struct Results {
    /// Configuration dimension.
    pub nq: usize,
    /// Velocity dimension.
    pub nv: usize,
    /// Total mass (kg).
    pub total_mass: f64,
    /// One entry per input state.
    pub results: Vec<StateResult>,
}

/// Evaluates every state; the first failure is returned as one line naming the state.
pub fn evaluate(model: &Model, frame_name: &str, input: &States) -> Result<Results, String> {
    let frame = model.frame_index(frame_name).map_err(|e| e.to_string())?;
    let mut data = Box::new(Data::new());
    let nv = model.nv();
    let root = RootMotion::INERTIAL;
    let mut results = Vec::with_capacity(input.states.len());
    for (i, s) in input.states.iter().enumerate() {
        let fail = |e: crate::core::Error| format!("state {i}: {e}");
        let (q, v) = (&s.q[..], &s.v[..]);
        let h = crba(model, &mut data, q).map_err(fail)?;
        let mass_matrix = (0..nv).map(|r| (0..nv).map(|c| h[(r, c)]).collect()).collect();
        let bias = bias_forces(model, &mut data, q, v, &root).map_err(fail)?.to_vec();
        let acceleration = aba(model, &mut data, q, v, &s.tau, &root, None).map_err(fail)?.to_vec();
        let com = center_of_mass(model, &mut data, q).map_err(fail)?;
        let h = momentum(model, &mut data, q, v).map_err(fail)?;
        let kinetic_energy = kinetic_energy(model, &mut data, q, v).map_err(fail)?;
        let j = frame_jacobian(model, &mut data, q, frame, ReferenceFrame::Aligned).map_err(fail)?;
        let jacobian = (0..6).map(|r| (0..nv).map(|c| j[(r, c)]).collect()).collect();
        let placement = data.frame_placements[frame];
        let r = placement.rotation;
        results.push(StateResult {
            mass_matrix,
            bias,
            acceleration,
            com: com.into(),
            momentum: Momentum { linear: h.linear.into(), angular: h.angular.into() },
            kinetic_energy,
            frame: FrameResult {
                name: frame_name.to_string(),
                position: placement.translation.into(),
                rotation: [0, 1, 2].map(|row| [r[(row, 0)], r[(row, 1)], r[(row, 2)]]),
                jacobian,
            },
        });
    }
    Ok(Results { nq: model.nq(), nv, total_mass: model.total_mass(), results })
}
