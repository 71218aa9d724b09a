//! Resolved-motion-rate inverse kinematics with the whole CFSR Jacobian (base + arm): a
//! weighted, damped pseudo-inverse with a secondary motion in its (approximate) null space.

use nalgebra::{Matrix3, Vector3};

use crate::{
    dynamics::generalized_jacobian_from_placements,
    kinematics::{forward_kinematics, frame_jacobian_from_placements, ReferenceFrame},
    Data, Error, Model, Result, MAX_NV,
};

/// Weights and damping of the whole-body inverse kinematics: a larger weight makes a
/// coordinate move less (`J⁺ = W⁻¹Jᵀ(J W⁻¹ Jᵀ + λ² E)⁻¹`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkWeights {
    /// Base translation weight (per (m/s)²).
    pub base_linear: f64,
    /// Base rotation weight (per (rad/s)²).
    pub base_angular: f64,
    /// Joint weight (per (rad/s)²).
    pub joints: f64,
    /// Damping λ (m/s).
    pub damping: f64,
}

impl Default for IkWeights {
    fn default() -> Self {
        Self { base_linear: 4.0, base_angular: 50.0, joints: 1.0, damping: 0.02 }
    }
}

/// Which velocity coordinates the inverse kinematics may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkColumns {
    /// Base twist and joints (controlled-floating: the base helps the arm).
    BaseAndJoints,
    /// Joints only, the base held (free-flying).
    Joints,
    /// Joints only through the generalized Jacobian `J*` (free-floating: the base reacts,
    /// docs/model.md#generalized-jacobian).
    JointsFreeFloating,
}

/// Velocities `v_des` (public layout, into `out`) that move frame `frame`'s origin towards
/// `target_t` at `ẋ = target_velocity_t + gain (target_t − x)` (T frame):
/// `v_des = v_s + W⁻¹Jᵀ (J W⁻¹ Jᵀ + λ² E)⁻¹ (ẋ − J v_s)`, with `J` the origin's linear Jacobian
/// restricted to `columns` and `v_s` the `secondary` motion (its base entries are ignored and
/// the base rates of `out` zero unless the base is used). Returns `target_t − x` (m).
#[allow(clippy::too_many_arguments)]
pub fn resolved_rates(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    target_t: &Vector3<f64>,
    target_velocity_t: &Vector3<f64>,
    gain: f64,
    columns: IkColumns,
    weights: &IkWeights,
    secondary: &[f64],
    out: &mut [f64],
) -> Result<Vector3<f64>> {
    check_lengths(model, secondary, out)?;
    forward_kinematics(model, data, q)?;
    resolved_rates_from_placements(
        model,
        data,
        frame,
        target_t,
        target_velocity_t,
        gain,
        columns,
        weights,
        secondary,
        out,
    )
}

/// Checks that `secondary` and `out` have nv entries.
fn check_lengths(model: &Model, secondary: &[f64], out: &[f64]) -> Result<()> {
    let nv = model.nv();
    for (what, x) in [("secondary", secondary), ("v_des", out)] {
        if x.len() != nv {
            return Err(Error::WrongLength { what, expected: nv, got: x.len() });
        }
    }
    Ok(())
}

/// The velocities of [`resolved_rates`] from the forward kinematics already in `data` for the
/// configuration (`data.joint_placements`, `placements`, `frame_placements`): the controller's
/// algorithms share one placement pass.
#[allow(clippy::too_many_arguments)]
pub(crate) fn resolved_rates_from_placements(
    model: &Model,
    data: &mut Data,
    frame: usize,
    target_t: &Vector3<f64>,
    target_velocity_t: &Vector3<f64>,
    gain: f64,
    columns: IkColumns,
    weights: &IkWeights,
    secondary: &[f64],
    out: &mut [f64],
) -> Result<Vector3<f64>> {
    let nv = model.nv();
    check_lengths(model, secondary, out)?;
    let mut jac = [[0.0; MAX_NV]; 3];
    if columns == IkColumns::JointsFreeFloating {
        let j_star = generalized_jacobian_from_placements(model, data, frame)?;
        for (r, row) in jac.iter_mut().enumerate() {
            for k in 0..model.n_joints() {
                row[6 + k] = j_star[(r, k)];
            }
        }
    } else {
        let j = frame_jacobian_from_placements(model, data, frame, ReferenceFrame::Aligned)?;
        let first = if columns == IkColumns::BaseAndJoints { 0 } else { 6 };
        for (r, row) in jac.iter_mut().enumerate() {
            for (k, x) in row.iter_mut().enumerate().take(nv).skip(first) {
                // The Jacobian has nv columns: `get` states the bound to the optimiser.
                *x = j.get((r, k)).copied().unwrap_or(0.0);
            }
        }
    }
    let mut w_inv = [0.0; MAX_NV];
    for (k, w) in w_inv.iter_mut().enumerate().take(nv) {
        *w = match (k, columns) {
            (0..=2, IkColumns::BaseAndJoints) => 1.0 / weights.base_linear,
            (3..=5, IkColumns::BaseAndJoints) => 1.0 / weights.base_angular,
            (0..=5, _) => 0.0,
            _ => 1.0 / weights.joints,
        };
    }
    let error = target_t - data.frame_placements.get(frame).ok_or(Error::UnknownFrame { index: frame })?.translation;
    let x_dot = target_velocity_t + error * gain;
    let mut a = Matrix3::identity() * (weights.damping * weights.damping);
    let mut residual = x_dot;
    for r in 0..3 {
        residual[r] -= (0..nv).map(|k| jac[r][k] * secondary[k]).sum::<f64>();
        for c in 0..3 {
            a[(r, c)] += (0..nv).map(|k| jac[r][k] * w_inv[k] * jac[c][k]).sum::<f64>();
        }
    }
    let y = spd_inverse3(&a)? * residual;
    for k in 0..nv {
        out[k] = secondary[k] + w_inv[k] * (jac[0][k] * y[0] + jac[1][k] * y[1] + jac[2][k] * y[2]);
    }
    if columns != IkColumns::BaseAndJoints {
        // The base is held (or reacts freely): no base rates are commanded.
        out[..6].fill(0.0);
    }
    Ok(error)
}

/// `M⁻¹` of a symmetric positive-definite 3 × 3 matrix.
fn spd_inverse3(m: &Matrix3<f64>) -> Result<Matrix3<f64>> {
    m.cholesky().map(|c| c.inverse()).ok_or(Error::NotPositiveDefinite {
        what: "task-space matrix J W⁻¹ Jᵀ + λ² E of the inverse kinematics",
    })
}
