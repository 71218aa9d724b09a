use crate::{Error, JointKind, Model, Result};

/// `q̇` for the public layout (kinematic ODE of docs/model.md#state-layout): `ṗ = R(Q) v`, `Q̇ = ½ Q ⊗ (0, ω)`
/// (x, y, z, w order), `θ̇` per joint, and `(−sin θ, cos θ) θ̇` for a continuous joint's
/// `(cos θ, sin θ)` pair. `q` may be slightly off the unit sphere (RK stages): `R` is built
/// from `Q/|Q|`.
pub fn configuration_rate(model: &Model, q: &[f64], v: &[f64], qdot: &mut [f64]) -> Result<()> {
    for (what, x, n) in [("q", q, model.nq()), ("v", v, model.nv()), ("qdot", &*qdot, model.nq())] {
        if x.len() != n {
            return Err(Error::WrongLength { what, expected: n, got: x.len() });
        }
    }
    let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
    let norm = crate::math::sqrt(x * x + y * y + z * z + w * w);
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(Error::QuaternionNotUnit { what: "base quaternion q[3..7]", norm });
    }
    let r = crate::config::rotation_from_quaternion_xyzw(x / norm, y / norm, z / norm, w / norm);
    let pdot = r * nalgebra::Vector3::new(v[0], v[1], v[2]);
    qdot[..3].copy_from_slice(pdot.as_slice());
    let (wx, wy, wz) = (v[3], v[4], v[5]);
    // ½ Q ⊗ (0, ω): vector part w ω + q_v × ω, scalar part −q_v · ω.
    qdot[3] = 0.5 * (w * wx + (y * wz - z * wy));
    qdot[4] = 0.5 * (w * wy + (z * wx - x * wz));
    qdot[5] = 0.5 * (w * wz + (x * wy - y * wx));
    qdot[6] = -0.5 * (x * wx + y * wy + z * wz);
    for (k, (j, &rate)) in model.joints().iter().zip(v.iter().skip(6)).enumerate() {
        let i = model.q_index(k);
        match (j.kind, q.get(i..i + j.nq()), qdot.get_mut(i..i + j.nq())) {
            (JointKind::Continuous, Some(&[c, s]), Some([c_dot, s_dot])) => (*c_dot, *s_dot) = (-s * rate, c * rate),
            (_, _, Some([x_dot])) => *x_dot = rate,
            _ => return Err(Error::WrongLength { what: "q", expected: model.nq(), got: q.len() }),
        }
    }
    Ok(())
}

/// Projects `q` back onto its manifold: the base quaternion and each continuous joint's
/// `(cos θ, sin θ)` pair to unit norm (docs/model.md#integrators).
pub fn normalize_configuration(model: &Model, q: &mut [f64]) -> Result<()> {
    if q.len() != model.nq() {
        return Err(Error::WrongLength { what: "q", expected: model.nq(), got: q.len() });
    }
    // The length check above makes every `get_mut` succeed.
    if let Some(attitude) = q.get_mut(3..7) {
        normalize(attitude);
    }
    for (k, j) in model.joints().iter().enumerate() {
        if j.kind == JointKind::Continuous {
            let i = model.q_index(k);
            if let Some(cs) = q.get_mut(i..i + 2) {
                normalize(cs);
            }
        }
    }
    Ok(())
}

fn normalize(x: &mut [f64]) {
    let n = crate::math::sqrt(x.iter().map(|v| v * v).sum::<f64>());
    if n > 0.0 {
        x.iter_mut().for_each(|v| *v /= n);
    }
}
