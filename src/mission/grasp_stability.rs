//! The stability check of the compliant grasp's substep (docs/capture.md#stability), made when
//! a mission is built.

use nalgebra::{Matrix3, Vector3};

use super::limits::{compliant_steps, compliant_substeps};
use super::{MissionError, Scenario, MAX_GRASP_STEP_TIMES_RATE};
use crate::core::Model;
use crate::input::quote_number;

/// A derived value in at most about ten characters.
fn short(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() <= 10 {
        plain
    } else {
        format!("{x:.3e}")
    }
}

/// Refuses a compliant grasp whose substep `h` is too long for its fastest mode
/// (docs/capture.md#stability): `h · max(ω, γ) <= MAX_GRASP_STEP_TIMES_RATE` with
/// `ω² = k a + k_r b` and `γ = c a + c_r b`, where `a` and `b` bound the translational and
/// rotational mobility of the grasp point (the relative acceleration per unit force or torque):
/// `a = 1/m_T + |r_T|²/I_T + 1/m_E + |r_E|²/I_E`, `b = 1/I_T + 1/I_E`, with `m`, `I` the
/// mass and smallest principal moment of the target (T) and of the end-effector body (E) alone,
/// and `r` the grasp point's offset from each one's CoM. The gripper never closing, nothing is
/// checked; an end-effector body without mass or with a singular inertia adds nothing.
pub(super) fn check_grasp_stability(s: &Scenario, model: &Model, end_effector: usize) -> Result<(), MissionError> {
    let steps = compliant_steps(s);
    let Some(substeps) = compliant_substeps(s.simulation.dt, s.capture.compliant_dt) else {
        return Ok(()); // refused by `limits::step_count`
    };
    if steps == 0.0 {
        return Ok(());
    }
    let smallest_moment = |i: &Matrix3<f64>| i.symmetric_eigenvalues().min();
    let t = &s.target;
    let ([ixx, iyy, izz], [ixy, ixz, iyz]) = (t.inertia, t.inertia_products);
    let i_t = smallest_moment(&Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz));
    if i_t.is_nan() || i_t <= 0.0 {
        return Ok(()); // refused with `target.inertia` by `TargetBody::new`
    }
    let r_t = Vector3::from(t.grasp_point).norm_squared();
    let (lin_mass, lin_inertia, ang_t) = (1.0 / t.mass, r_t / i_t, 1.0 / i_t);
    let frame = &model.frames()[end_effector];
    let body = &model.bodies()[frame.body];
    let (m_e, i_e) = (body.mass(), smallest_moment(&body.inertia_com()));
    let (lin_e, ang_e) = if m_e > 0.0 && i_e > 0.0 {
        let r_e = (frame.placement.translation - body.com()).norm_squared();
        (1.0 / m_e + r_e / i_e, 1.0 / i_e)
    } else {
        (0.0, 0.0)
    };
    let c = &s.capture;
    let a = lin_mass + lin_inertia + lin_e;
    let b = ang_t + ang_e;
    let (omega, gamma) = ((c.stiffness * a + c.angular_stiffness * b).sqrt(), c.damping * a + c.angular_damping * b);
    let rate = omega.max(gamma);
    let dt = s.simulation.dt;
    let substep = dt / substeps as f64;
    let stiffness = substep * rate;
    if stiffness.is_nan() || stiffness <= MAX_GRASP_STEP_TIMES_RATE {
        return Ok(());
    }
    // The keys of the terms that make at least a tenth of the fastest mode's bound.
    let (lin_gain, ang_gain, lin_key, ang_key, total) = if omega >= gamma {
        (c.stiffness, c.angular_stiffness, "capture.stiffness", "capture.angular_stiffness", omega * omega)
    } else {
        (c.damping, c.angular_damping, "capture.damping", "capture.angular_damping", gamma)
    };
    let large = |term: f64| term >= 0.1 * total;
    let mut keys = vec!["capture.compliant_dt"];
    if c.compliant_dt > dt {
        keys.push("simulation.dt");
    }
    for (key, term) in [
        (lin_key, lin_gain * a),
        (ang_key, ang_gain * b),
        ("target.mass", lin_gain * lin_mass),
        ("target.inertia", lin_gain * lin_inertia + ang_gain * ang_t),
    ] {
        if large(term) {
            keys.push(key);
        }
    }
    let detail = format!(
        "`capture.stiffness` = {} N/m, `capture.damping` = {} N s/m, `capture.angular_stiffness` = {} N m/rad, \
         `capture.angular_damping` = {} N m s/rad; `target.mass` = {} kg, smallest principal moment {} kg m^2; \
         end-effector body `{}`: {} kg, smallest principal moment {} kg m^2",
        quote_number(c.stiffness),
        quote_number(c.damping),
        quote_number(c.angular_stiffness),
        quote_number(c.angular_damping),
        quote_number(t.mass),
        short(i_t),
        model.body_names()[frame.body],
        short(m_e),
        short(i_e),
    );
    Err(MissionError::UnstableGrasp {
        keys,
        substep_s: substep,
        rate_per_s: rate,
        max_compliant_dt_s: MAX_GRASP_STEP_TIMES_RATE / rate,
        detail,
    })
}
