use nalgebra::{Matrix3, Vector3};

/// Exact point-mass differential gravity `g(R_t + r) − g(R_t)` (m/s²) without cancellation
/// (Encke/Battin form, docs/model.md#differential-gravity): `(μ/|R_t|³) [−r + F(q)(R_t + r)]` with
/// `q = r·(r + 2R_t)/|R_t|²`, `F(q) = q(3 + 3q + q²)/((1 + s)s)`, `s = (1 + q)^{3/2}`. `r_t` and
/// `r` in the same (any) axes.
pub fn differential_gravity(mu: f64, r_t: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    RelativeGravityField::nonlinear(mu, r_t).at(r)
}

/// Linearised differential gravity `(μ/|R_t|³)(3 x̂ x̂ᵀ − E3) r` (m/s²), x̂ = R_t/|R_t|: the
/// Clohessy–Wiltshire-consistent model (`n² [2x, −y, −z]` in Hill axes on a circular orbit).
pub fn differential_gravity_linear(mu: f64, r_t: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    RelativeGravityField::linear(mu, r_t).at(r)
}

/// The differential-gravity field of one target position, with its per-target constants
/// (`|R_t|²`, `x̂`, `μ/|R_t|³`) computed once for all the bodies of a force evaluation; the
/// same operations as [`differential_gravity`] and [`differential_gravity_linear`], bit for bit.
#[derive(Clone, Copy, Debug)]
pub(crate) enum RelativeGravityField {
    /// Exact two-body difference about `r_t` (`rt2 = |R_t|²`, `scale = μ/|R_t|³`).
    Nonlinear { r_t: Vector3<f64>, rt2: f64, scale: f64 },
    /// Linearised about `x_hat = R_t/|R_t|` (`scale = μ/|R_t|³`).
    Linear { x_hat: Vector3<f64>, scale: f64 },
}

impl RelativeGravityField {
    /// The exact field of a target at `r_t` (m) about a body of parameter `mu` (m³/s²).
    pub(crate) fn nonlinear(mu: f64, r_t: &Vector3<f64>) -> Self {
        let rt2 = r_t.norm_squared();
        Self::Nonlinear { r_t: *r_t, rt2, scale: mu / (rt2 * crate::math::sqrt(rt2)) }
    }

    /// The linearised field of a target at `r_t` (m) about a body of parameter `mu` (m³/s²).
    pub(crate) fn linear(mu: f64, r_t: &Vector3<f64>) -> Self {
        let rt = r_t.norm();
        Self::Linear { x_hat: r_t / rt, scale: mu / (rt * rt * rt) }
    }

    /// The differential acceleration (m/s²) at `r` from the target (m, the axes of `r_t`).
    pub(crate) fn at(&self, r: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::Nonlinear { r_t, rt2, scale } => {
                let q = r.dot(&(r + r_t * 2.0)) / rt2;
                // (1 + q)^{3/2} as w·√w: a square root instead of `pow` (the costliest call of a step).
                let w = 1.0 + q;
                let s = w * crate::math::sqrt(w);
                let f = q * (3.0 + 3.0 * q + q * q) / ((1.0 + s) * s);
                (-r + (r_t + r) * f) * *scale
            }
            Self::Linear { x_hat, scale } => (x_hat * (3.0 * x_hat.dot(r)) - r) * *scale,
        }
    }
}

/// Gravity-gradient torque on a rigid body (N m, docs/model.md#gravity-gradient) about its CoM at `r_com`
/// from the Earth's centre, `inertia` about the CoM in the same axes:
/// `(3μ/|R|⁵) R × (I R)`.
pub fn gravity_gradient_torque(mu: f64, r_com: &Vector3<f64>, inertia: &Matrix3<f64>) -> Vector3<f64> {
    let r2 = r_com.norm_squared();
    r_com.cross(&(inertia * r_com)) * (3.0 * mu / (r2 * r2 * crate::math::sqrt(r2)))
}
