//! The one saturation of the actuation stage: a commanded 3-vector (force or moment) scaled
//! down to a largest magnitude, keeping its direction.

/// Scales `x` down to magnitude `max` (same units), keeping its direction; true if it did.
/// `max = +∞` never scales; a NaN entry leaves `x` as it is.
pub fn clamp_norm(x: &mut [f64], max: f64) -> bool {
    let norm = crate::math::sqrt(x.iter().map(|a| a * a).sum::<f64>());
    if norm > max {
        x.iter_mut().for_each(|a| *a *= max / norm);
        return true;
    }
    false
}
