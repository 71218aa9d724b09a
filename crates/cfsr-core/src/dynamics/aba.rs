use nalgebra::Vector6;

use crate::{
    config::check_vector,
    dynamics::{base_wrench, write_public6, ExternalForces, RootMotion},
    kinematics::{base_twist, update_placements},
    spatial::{Force, Motion},
    Data, Error, Model, Result,
};

/// Articulated-body algorithm (PHYSICS.md §8.4), O(n) forward dynamics: the acceleration
/// `v̇` (public layout) under generalized force `tau` (public layout: base force and moment
/// about the base origin in base axes, then joint efforts), external forces `fext` and the
/// reference frame moving as `root`. Result in `data.ddq` (first nv entries, returned).
pub fn aba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<&'d [f64]> {
    let base = update_placements(model, data, q)?;
    check_vector("v", v, model.nv())?;
    check_vector("tau", tau, model.nv())?;
    root.check()?;
    if let Some(f) = fext {
        f.check(model)?;
    }
    let bodies = model.bodies();
    let joints = model.joints();

    // Pass 1: velocities, velocity-product accelerations, rigid-body bias forces.
    let nub = base_twist(v);
    let v0 = base.act_inv_motion(&root.velocity) + nub;
    data.velocities[0] = v0;
    data.aba_c[0] = v0.cross_motion(&nub);
    for (k, joint) in joints.iter().enumerate() {
        let i = k + 1;
        let vj = joint.motion(v[6 + k]);
        let vi = data.joint_placements[i].act_inv_motion(&data.velocities[joint.parent]) + vj;
        data.velocities[i] = vi;
        data.aba_c[i] = vi.cross_motion(&vj);
    }
    for (i, body) in bodies.iter().enumerate() {
        let vi = &data.velocities[i];
        data.articulated[i] = body.inertia.to_articulated();
        let mut p = vi.cross_force(&body.inertia.mul_motion(vi));
        if let Some(f) = fext {
            p -= f.forces[i];
        }
        data.articulated_bias[i] = p;
    }

    // Pass 2: articulated inertias and bias forces, leaves to base.
    for (k, joint) in joints.iter().enumerate().rev() {
        let i = k + 1;
        let ia = data.articulated[i];
        let s = joint.motion_subspace();
        let u = ia.mul_motion(&s);
        let d = s.dot(&u);
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::NotPositiveDefinite { what: "articulated inertia along a joint axis" });
        }
        let d_inv = 1.0 / d;
        let u_scalar = tau[6 + k] - joint.project_force(&data.articulated_bias[i]);
        let mut ia_reduced = ia;
        ia_reduced.sub_rank_one(&u, d_inv);
        let pa = data.articulated_bias[i] + ia_reduced.mul_motion(&data.aba_c[i]) + u * (u_scalar * d_inv);
        let x = data.joint_placements[i];
        let ia_parent = ia_reduced.act(&x);
        data.articulated[joint.parent] += ia_parent;
        data.articulated_bias[joint.parent] += x.act_force(&pa);
        data.aba_u[i] = u;
        data.aba_d_inv[i] = d_inv;
        data.aba_u_scalar[i] = u_scalar;
    }

    // Base: a_0 = I_A0⁻¹ (Q_0 − p_A0) (PHYSICS.md §8.4 with S_0 = E6).
    let u0 = base_wrench(tau) - data.articulated_bias[0];
    let chol = data.articulated[0]
        .to_matrix()
        .cholesky()
        .ok_or(Error::NotPositiveDefinite { what: "articulated inertia of the base" })?;
    let a0v =
        chol.solve(&Vector6::new(u0.angular.x, u0.angular.y, u0.angular.z, u0.linear.x, u0.linear.y, u0.linear.z));
    let a0 = Motion::new(a0v.fixed_rows::<3>(0).into_owned(), a0v.fixed_rows::<3>(3).into_owned());
    let a0_bias = base.act_inv_motion(&root.acceleration) + data.aba_c[0];
    let nudot_b = a0 - a0_bias;
    data.accelerations[0] = a0;

    // Pass 3: accelerations, base to leaves.
    for (k, joint) in joints.iter().enumerate() {
        let i = k + 1;
        let a_bias = data.joint_placements[i].act_inv_motion(&data.accelerations[joint.parent]) + data.aba_c[i];
        let u: &Force = &data.aba_u[i];
        let qdd = data.aba_d_inv[i] * (data.aba_u_scalar[i] - a_bias.dot(u));
        data.ddq[6 + k] = qdd;
        data.accelerations[i] = a_bias + joint.motion(qdd);
    }
    write_public6(&mut data.ddq.as_mut_slice()[..6], &nudot_b.angular, &nudot_b.linear);
    Ok(&data.ddq.as_slice()[..model.nv()])
}
