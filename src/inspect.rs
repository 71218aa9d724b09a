//! `cfsr inspect`: a human-readable report of a robot and its dynamics at a sample state.

use std::fmt::Write;

use crate::core::{
    config::random_configuration,
    dynamics::{aba, crba, RootMotion},
    kinematics::{center_of_mass, forward_kinematics},
    Data, JointKind, Model,
};

/// The report for `model`: its bodies and joints, then mass matrix diagonal, CoM, frame
/// poses and the free-floating response to a unit torque on each joint at a sample state.
pub fn report(model: &Model, seed: u64) -> Result<String, crate::core::Error> {
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(
        w,
        "robot `{}`: {} bodies, {} joints, nq = {}, nv = {}, total mass {:.3} kg",
        model.name(),
        model.n_bodies(),
        model.n_joints(),
        model.nq(),
        model.nv(),
        model.total_mass()
    );
    let _ = writeln!(
        w,
        "\n{:<4} {:<20} {:<20} {:>10} {:>11} {:>11}",
        "body", "name", "joint (kind)", "mass kg", "lower", "upper"
    );
    for (i, (b, name)) in model.bodies().iter().zip(model.body_names()).enumerate() {
        let (joint, lo, hi) = if i == 0 {
            ("free flyer".to_string(), String::new(), String::new())
        } else {
            let j = &model.joints()[i - 1];
            let kind = match j.kind {
                JointKind::Revolute => "rev",
                JointKind::Continuous => "cont",
                JointKind::Prismatic => "prism",
            };
            (
                format!("{} ({kind})", model.joint_names()[i - 1]),
                format!("{:.3}", j.limits.lower),
                format!("{:.3}", j.limits.upper),
            )
        };
        let _ = writeln!(w, "{i:<4} {:<20} {joint:<20} {:>10.3} {lo:>11} {hi:>11}", name.as_str(), b.mass());
    }
    let mut q = vec![0.0; model.nq()];
    random_configuration(model, seed, &mut q)?;
    let mut data = Box::new(Data::new());
    let _ = writeln!(w, "\nsample state (seed {seed}): q = {}", fmt_vec(&q));
    let h = crba(model, &mut data, &q)?;
    let diag: Vec<f64> = (0..model.nv()).map(|k| h[(k, k)]).collect();
    let _ = writeln!(w, "mass matrix diagonal      = {}", fmt_vec(&diag));
    let com = center_of_mass(model, &mut data, &q)?;
    let _ = writeln!(w, "system CoM (reference, m) = {}", fmt_vec(com.as_slice()));
    forward_kinematics(model, &mut data, &q)?;
    if let Some((f, frame)) = model.frames().iter().enumerate().next_back() {
        let p = data.frame_placements[f].translation;
        let _ = writeln!(w, "frame `{}` position (m)  = {}", frame.name, fmt_vec(p.as_slice()));
    }
    let v = vec![0.0; model.nv()];
    let _ = writeln!(w, "\nfree-floating response at rest to 1 N m on one joint (ABA):");
    let _ = writeln!(w, "{:<20} {:>14} {:>14} {:>14}", "joint", "θ̈ (rad/s²)", "|v̇_lin| base", "|ω̇| base");
    for k in 0..model.n_joints() {
        let mut tau = vec![0.0; model.nv()];
        tau[6 + k] = 1.0;
        let a = aba(model, &mut data, &q, &v, &tau, &RootMotion::INERTIAL, None)?;
        let lin = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let ang = (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]).sqrt();
        let _ =
            writeln!(w, "{:<20} {:>14.6e} {:>14.6e} {:>14.6e}", model.joint_names()[k].as_str(), a[6 + k], lin, ang);
    }
    Ok(out)
}

fn fmt_vec(x: &[f64]) -> String {
    let parts: Vec<String> = x.iter().map(|v| format!("{v:.4}")).collect();
    format!("[{}]", parts.join(", "))
}
