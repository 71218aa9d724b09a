use crate::{
    config::check_vector,
    dynamics::{write_public6, ExternalForces, RootMotion},
    kinematics::{base_twist, cross_joint_motion, joint_motion, project_force, update_joint_placements},
    Data, Model, Result,
};

/// Recursive Newton–Euler inverse dynamics (docs/model.md#rnea): the generalized force
/// `tau = H v̇ + b − Σ J_iᵀ f_i^ext` (public layout) that produces acceleration `a` at state
/// `(q, v)`, with the reference frame moving as `root` relative to inertial space.
/// Result in `data.tau` (first nv entries, returned). Fills `data.joint_placements`,
/// `velocities`, `accelerations` and `forces` (body coordinates), not `data.placements`.
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<&'d [f64]> {
    check_vector("a", a, model.nv())?;
    update_joint_placements(model, data, q)?;
    rnea_from_joint_placements(model, data, v, Some(a), root, fext)
}

/// Bias forces `b(q, v) = rnea(q, v, 0)` (docs/model.md#equations-of-motion): Coriolis and centrifugal terms of
/// the chain plus all fictitious terms of the root motion. In `data.tau` (returned).
pub fn bias_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    root: &RootMotion,
) -> Result<&'d [f64]> {
    update_joint_placements(model, data, q)?;
    rnea_from_joint_placements(model, data, v, None, root, None)
}

/// The RNEA of [`rnea`] (acceleration `a`) or of [`bias_forces`] (`None`) from the
/// `data.joint_placements` of a configuration already validated and placed (by
/// `update_joint_placements` or a forward kinematics pass on the same model): algorithms run
/// back to back on one `q` share that pass.
pub(crate) fn rnea_from_joint_placements<'d>(
    model: &Model,
    data: &'d mut Data,
    v: &[f64],
    a: Option<&[f64]>,
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<&'d [f64]> {
    let base = data.joint_placements[0];
    check_vector("v", v, model.nv())?;
    root.check()?;
    if let Some(f) = fext {
        f.check(model)?;
    }
    let bodies = model.bodies();
    let nub = base_twist(v);
    let v0 = base.act_inv_motion(&root.velocity) + nub;
    let mut a0 = base.act_inv_motion(&root.acceleration) + v0.cross_motion(&nub);
    if let Some(a) = a {
        a0 += base_twist(a);
    }
    data.velocities[0] = v0;
    data.accelerations[0] = a0;
    let inertia0 = &bodies[0].inertia;
    data.forces[0] = inertia0.mul_motion(&a0) + v0.cross_force(&inertia0.mul_motion(&v0));
    let joints = model.joints().iter().zip(model.axis_directions());
    for ((k, (joint, &direction)), body) in joints.enumerate().zip(bodies.iter().skip(1)) {
        let i = k + 1;
        let x = &data.joint_placements[i];
        let (parent, rate) = (model.parent(i), v.get(6 + k).copied().unwrap_or(0.0));
        let vj = joint_motion(joint, direction, rate);
        let vi = x.act_inv_motion(&data.velocities[parent]) + vj;
        let mut ai = x.act_inv_motion(&data.accelerations[parent]) + cross_joint_motion(joint, direction, &vi, rate);
        if let Some(a) = a {
            ai += joint_motion(joint, direction, a.get(6 + k).copied().unwrap_or(0.0));
        }
        let inertia = &body.inertia;
        data.forces[i] = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        data.velocities[i] = vi;
        data.accelerations[i] = ai;
    }
    if let Some(f) = fext {
        for i in 0..model.n_bodies() {
            data.forces[i] -= f.forces[i];
        }
    }
    for (k, (joint, &direction)) in model.joints().iter().zip(model.axis_directions()).enumerate().rev() {
        let i = k + 1;
        // Always present (k < n_joints < MAX_BODIES): the `get` states it to the optimiser.
        let Some(&fi) = data.forces.get(i) else { continue };
        data.tau[6 + k] = project_force(joint, direction, &fi);
        let to_parent = data.joint_placements[i].act_force(&fi);
        data.forces[model.parent(i)] += to_parent;
    }
    let f0 = data.forces[0];
    write_public6(&mut data.tau.as_mut_slice()[..6], &f0.angular, &f0.linear);
    Ok(&data.tau.as_slice()[..model.nv()])
}
