//! The public state layout (docs/model.md#state-layout) and operations on it: validation, the base
//! placement, integration on the configuration manifold, neutral and random configurations,
//! and conversion to the paper's reference-aligned velocities.
//!
//! `q = [p (3, m), qx, qy, qz, qw (Hamilton, scalar last, base → reference), θ (n)]`,
//! `v = [v (3, m/s), ω (3, rad/s), θ̇ (n)]` — the base twist relative to the reference frame,
//! both parts in base axes — and `tau = [f (3, N), n (3, N m, about the base origin), τ (n)]`
//! in base axes: exactly Pinocchio's free-flyer layout.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::{
    spatial::{skew, unit_quaternion_xyzw, Se3},
    Error, JointKind, Model, Result,
};

pub use crate::QUATERNION_NORM_TOLERANCE;

/// Checks that `x` has length `expected` and finite entries.
pub fn check_vector(what: &'static str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(Error::WrongLength { what, expected, got: x.len() });
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Validates `q` against the model — length, finiteness, unit base quaternion and unit
/// `(cos θ, sin θ)` pairs of continuous joints, each within [`QUATERNION_NORM_TOLERANCE`] —
/// and returns the base placement (base relative to the reference frame): `R_TB = R(Q)` of
/// docs/model.md#state-layout, translation `p`.
pub fn base_placement(model: &Model, q: &[f64]) -> Result<Se3> {
    check_vector("q", q, model.nq())?;
    let attitude = base_rotation(q)?;
    for (k, j) in model.joints().iter().enumerate() {
        if j.kind == JointKind::Continuous {
            let n = match model.joint_q(k, q) {
                &[c, s] => crate::math::sqrt(c * c + s * s),
                _ => f64::NAN,
            };
            if n.is_nan() || (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
                let joint = model.joint_names().get(k).copied().unwrap_or_default();
                return Err(Error::ContinuousJointNotUnit { joint, norm: n });
            }
        }
    }
    Ok(Se3::new(
        rotation_from_quaternion_xyzw(attitude.i, attitude.j, attitude.k, attitude.w),
        Vector3::new(q[0], q[1], q[2]),
    ))
}

/// The base attitude `Q = q[3..7]` (base → reference) of a configuration `q` (at least 7
/// entries) as a unit quaternion, validated by [`unit_quaternion_xyzw`]: normalised within
/// [`QUATERNION_NORM_TOLERANCE`], an error beyond it.
pub fn base_rotation(q: &[f64]) -> Result<UnitQuaternion<f64>> {
    match q.get(3..7) {
        Some(&[x, y, z, w]) => unit_quaternion_xyzw("base quaternion q[3..7]", [x, y, z, w]),
        _ => Err(Error::WrongLength { what: "q", expected: 7, got: q.len() }),
    }
}

/// `R(Q)` of docs/model.md#state-layout for the Hamilton unit quaternion `(x, y, z, w)`.
pub fn rotation_from_quaternion_xyzw(x: f64, y: f64, z: f64, w: f64) -> Matrix3<f64> {
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// `q ⊕ v dt` written into `out` (length nq): the base moves along the SE(3) exponential of
/// its body twist (as Pinocchio's free-flyer `integrate`), joints by `θ + θ̇ dt`.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
    let base = base_placement(model, q)?;
    check_vector("v", v, model.nv())?;
    check_vector("dt", &[dt], 1)?;
    if out.len() != model.nq() {
        return Err(Error::WrongLength { what: "out", expected: model.nq(), got: out.len() });
    }
    let lin = Vector3::new(v[0], v[1], v[2]) * dt;
    let ang = Vector3::new(v[3], v[4], v[5]) * dt;
    let step = exp6(&lin, &ang);
    let p = base.translation + base.rotation * step.translation;
    let q0 = base_rotation(q)?;
    let q1 = q0 * UnitQuaternion::from_scaled_axis(ang);
    let c = q1.quaternion().coords; // [i, j, k, w]
    out[..3].copy_from_slice(p.as_slice());
    out[3..7].copy_from_slice(c.as_slice());
    for (k, j) in model.joints().iter().enumerate() {
        let i = model.q_index(k);
        let step = v[6 + k] * dt;
        if j.kind == JointKind::Continuous {
            let (c, s) = (q[i], q[i + 1]);
            let (cd, sd) = (libm::cos(step), libm::sin(step));
            out[i] = c * cd - s * sd;
            out[i + 1] = s * cd + c * sd;
        } else {
            out[i] = q[i] + step;
        }
    }
    Ok(())
}

/// SE(3) exponential of the body twist `(v, ω)` (displacement over unit time).
fn exp6(v: &Vector3<f64>, w: &Vector3<f64>) -> Se3 {
    let t2 = w.norm_squared();
    let t = crate::math::sqrt(t2);
    let wx = skew(w);
    let (a, b, c) = if t < 1e-4 {
        // Taylor series to beyond f64 precision at this angle.
        (1.0 - t2 / 6.0 + t2 * t2 / 120.0, 0.5 - t2 / 24.0 + t2 * t2 / 720.0, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0)
    } else {
        (libm::sin(t) / t, (1.0 - libm::cos(t)) / t2, (t - libm::sin(t)) / (t2 * t))
    };
    let rotation = Matrix3::identity() + wx * a + wx * wx * b;
    let vmap = Matrix3::identity() + wx * b + wx * wx * c;
    Se3::new(rotation, vmap * v)
}

/// The neutral configuration: base at the reference origin with identity attitude, every
/// joint at 0 (or the nearest limit if 0 is outside them).
pub fn neutral(model: &Model, out: &mut [f64]) -> Result<()> {
    if out.len() != model.nq() {
        return Err(Error::WrongLength { what: "out", expected: model.nq(), got: out.len() });
    }
    out[..7].copy_from_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    for (k, j) in model.joints().iter().enumerate() {
        set_joint_position(model, k, 0.0f64.clamp(j.limits.lower, j.limits.upper), out)?;
    }
    Ok(())
}

/// Writes joint `k`'s position `x` (rad or m) into `q` (length nq) in the joint's layout.
pub fn set_joint_position(model: &Model, k: usize, x: f64, q: &mut [f64]) -> Result<()> {
    if q.len() != model.nq() {
        return Err(Error::WrongLength { what: "q", expected: model.nq(), got: q.len() });
    }
    if k >= model.n_joints() {
        return Err(Error::UnknownJoint { index: k });
    }
    let i = model.q_index(k);
    if model.joints()[k].kind == JointKind::Continuous {
        q[i] = libm::cos(x);
        q[i + 1] = libm::sin(x);
    } else {
        q[i] = x;
    }
    Ok(())
}

/// A reproducible random configuration for `seed`: base position uniform in [-1, 1]³ m, a
/// uniformly distributed attitude, joints uniform within their limits (within [-π, π] where
/// a limit is infinite).
pub fn random_configuration(model: &Model, seed: u64, out: &mut [f64]) -> Result<()> {
    if out.len() != model.nq() {
        return Err(Error::WrongLength { what: "out", expected: model.nq(), got: out.len() });
    }
    let mut rng = SplitMix64(seed);
    for x in out[..3].iter_mut() {
        *x = 2.0 * rng.uniform() - 1.0;
    }
    // Shoemake's uniform random rotation.
    let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
    let tau = 2.0 * core::f64::consts::PI;
    let (a, b) = (crate::math::sqrt(1.0 - u1), crate::math::sqrt(u1));
    out[3] = a * libm::sin(tau * u2);
    out[4] = a * libm::cos(tau * u2);
    out[5] = b * libm::sin(tau * u3);
    out[6] = b * libm::cos(tau * u3);
    for (k, j) in model.joints().iter().enumerate() {
        let pi = core::f64::consts::PI;
        let lo = if j.limits.lower.is_finite() { j.limits.lower } else { -pi };
        let hi = if j.limits.upper.is_finite() { j.limits.upper } else { pi };
        set_joint_position(model, k, lo + (hi - lo) * rng.uniform(), out)?;
    }
    Ok(())
}

/// SplitMix64 (Steele, Lea & Flood 2014): tiny, fast, statistically sound for test states.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Converts the public velocity `v` into the paper's reference-aligned velocity
/// `ν_T = (ṗ, ω^T, θ̇)` (docs/model.md#state-layout: `ṗ = R v`, `ω^T = R ω`), written into `out` (nv).
pub fn to_reference_aligned_velocity(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) -> Result<()> {
    rotate_base_velocity(model, q, v, out, false)
}

/// Inverse of [`to_reference_aligned_velocity`]: `ν_T = (ṗ, ω^T, θ̇)` → public `v`.
pub fn from_reference_aligned_velocity(model: &Model, q: &[f64], nu_t: &[f64], out: &mut [f64]) -> Result<()> {
    rotate_base_velocity(model, q, nu_t, out, true)
}

fn rotate_base_velocity(model: &Model, q: &[f64], x: &[f64], out: &mut [f64], inverse: bool) -> Result<()> {
    let base = base_placement(model, q)?;
    check_vector("v", x, model.nv())?;
    if out.len() != model.nv() {
        return Err(Error::WrongLength { what: "out", expected: model.nv(), got: out.len() });
    }
    let r = if inverse { base.rotation.transpose() } else { base.rotation };
    let lin = r * Vector3::new(x[0], x[1], x[2]);
    let ang = r * Vector3::new(x[3], x[4], x[5]);
    out[..3].copy_from_slice(lin.as_slice());
    out[3..6].copy_from_slice(ang.as_slice());
    out[6..].copy_from_slice(&x[6..]);
    Ok(())
}
