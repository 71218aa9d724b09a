use crate::{
    config::check_vector,
    dynamics::{base_wrench, write_public6, ExternalForces, RootMotion},
    kinematics::{base_twist, compose_base_relative, subspace_in, update_joint_placements},
    Data, Error, Model, Result,
};

/// Articulated-body algorithm (docs/model.md#aba), O(n) forward dynamics: the acceleration
/// `v̇` (public layout) under generalized force `tau` (public layout: base force and moment
/// about the base origin in base axes, then joint efforts), external forces `fext` and the
/// reference frame moving as `root`. Result in `data.ddq` (first nv entries, returned).
///
/// The recursion of docs/model.md#aba is evaluated in base coordinates: `crm`/`crf` are covariant, so it
/// is the same algorithm with every quantity mapped by `X_{B←i}`; articulated inertias then
/// accumulate into the parent without a Plücker transform, and no large reference-frame
/// translation enters (the result is as accurate far from the reference origin as near it).
pub fn aba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<&'d [f64]> {
    update_joint_placements(model, data, q)?;
    aba_from_joint_placements(model, data, v, tau, root, fext)
}

/// The ABA of [`aba`] from the `data.joint_placements` of a configuration already validated
/// and placed (a forward kinematics pass on the same model and `q`, as an integrator stage
/// makes for the environment forces): the stage's algorithms share one placement pass.
pub(crate) fn aba_from_joint_placements<'d>(
    model: &Model,
    data: &'d mut Data,
    v: &[f64],
    tau: &[f64],
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<&'d [f64]> {
    let base = data.joint_placements[0];
    compose_base_relative(model, data);
    check_vector("v", v, model.nv())?;
    check_vector("tau", tau, model.nv())?;
    root.check()?;
    if let Some(f) = fext {
        f.check(model)?;
    }
    let bodies = model.bodies();
    let joints = model.joints();

    // Pass 1: velocities, velocity-product accelerations, rigid-body inertias and bias forces
    // (the base's inertia is already in base coordinates).
    let nub = base_twist(v);
    let v0 = base.act_inv_motion(&root.velocity) + nub;
    data.aba_v[0] = v0;
    data.aba_c[0] = v0.cross_motion(&nub);
    let inertia0 = &bodies[0].inertia;
    data.articulated[0] = inertia0.to_articulated();
    data.articulated_bias[0] = v0.cross_force(&inertia0.mul_motion(&v0));
    for ((k, (joint, &direction)), body) in
        joints.iter().zip(model.axis_directions()).enumerate().zip(bodies.iter().skip(1))
    {
        let i = k + 1;
        let x = &data.base_relative[i];
        let s = subspace_in(joint, direction, x);
        let vj = s * v.get(6 + k).copied().unwrap_or(0.0);
        let vi = data.aba_v[model.parent(i)] + vj;
        data.aba_s[i] = s;
        data.aba_v[i] = vi;
        data.aba_c[i] = vi.cross_motion(&vj);
        let inertia = body.inertia.act(x);
        data.articulated[i] = inertia.to_articulated();
        data.articulated_bias[i] = vi.cross_force(&inertia.mul_motion(&vi));
    }
    if let Some(f) = fext {
        let forces = data.articulated_bias.iter_mut().zip(&f.forces).zip(&data.base_relative);
        for ((p, fi), x) in forces.take(model.n_bodies()) {
            *p -= x.act_force(fi);
        }
    }

    // Pass 2: articulated inertias and bias forces, leaves to base.
    for k in (0..joints.len()).rev() {
        let (i, parent) = (k + 1, model.parent(k + 1));
        let s = data.aba_s[i];
        let mut ia = data.articulated[i];
        let u = ia.mul_motion(&s);
        let d = s.dot(&u);
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::NotPositiveDefinite { what: "articulated inertia along a joint axis" });
        }
        let d_inv = 1.0 / d;
        let u_scalar = tau.get(6 + k).copied().unwrap_or(0.0) - s.dot(&data.articulated_bias[i]);
        ia.sub_rank_one(&u, d_inv);
        let pa = data.articulated_bias[i] + ia.mul_motion(&data.aba_c[i]) + u * (u_scalar * d_inv);
        data.articulated[parent] += ia;
        data.articulated_bias[parent] += pa;
        data.aba_u[i] = u;
        data.aba_d_inv[i] = d_inv;
        data.aba_u_scalar[i] = u_scalar;
    }

    // Base: a_0 = I_A0⁻¹ (Q_0 − p_A0) (docs/model.md#aba with S_0 = E6).
    let u0 = base_wrench(tau) - data.articulated_bias[0];
    let a0 =
        data.articulated[0].solve(&u0).ok_or(Error::NotPositiveDefinite { what: "articulated inertia of the base" })?;
    let nudot_b = a0 - base.act_inv_motion(&root.acceleration) - data.aba_c[0];
    data.aba_a[0] = a0;

    // Pass 3: accelerations, base to leaves.
    for k in 0..joints.len() {
        let i = k + 1;
        let a_bias = data.aba_a[model.parent(i)] + data.aba_c[i];
        let qdd = data.aba_d_inv[i] * (data.aba_u_scalar[i] - a_bias.dot(&data.aba_u[i]));
        data.ddq[6 + k] = qdd;
        data.aba_a[i] = a_bias + data.aba_s[i] * qdd;
    }
    write_public6(&mut data.ddq.as_mut_slice()[..6], &nudot_b.angular, &nudot_b.linear);
    Ok(&data.ddq.as_slice()[..model.nv()])
}
