//! The post-capture law within its limits (docs/capture.md#detumbling, #load-limit): the
//! forward dynamics (ABA) of the force it returns realises the commanded acceleration on every
//! coordinate left free of a limit, the arm's reaction on the base stays within the load limit,
//! and `capture-detumble` flies stably at a 20 ms step with the loads it reports.

use cfsr::core::{
    config::neutral,
    control::{joint_angle, Detumble, Limits, LoadLimit, Pd},
    dynamics::{aba, arm_reaction_on_base, RootMotion},
    target::{rigidify, BodyState, TargetBody},
    Data, Model,
};
use cfsr::mission::{Mission, Scenario};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::common::servicer;

/// The servicer of [`servicer`] holding a 300 kg target at its tool, in a bent pose, with a
/// velocity `v` that makes every actuator work.
fn stack() -> (Model, Vec<f64>, Vec<f64>) {
    let (model, tool) = servicer();
    let mut q = vec![0.0; model.nq()];
    neutral(&model, &mut q).unwrap();
    q[3..7].copy_from_slice(UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4).coords.as_slice());
    q[7..10].copy_from_slice(&[0.3, -0.6, 1.2]);
    let target = TargetBody::new(300.0, &Matrix3::from_diagonal(&Vector3::new(120.0, 150.0, 170.0)), None).unwrap();
    let mut data = Data::new();
    cfsr::core::kinematics::forward_kinematics(&model, &mut data, &q).unwrap();
    let x = data.frame_placements[tool];
    let s = BodyState::from_lvlh(
        &x.translation,
        &UnitQuaternion::from_matrix(&x.rotation),
        &Vector3::zeros(),
        &Vector3::zeros(),
    );
    let stack = rigidify(&model, &mut data, &q, &vec![0.0; model.nv()], tool, &target, &s).unwrap();
    let v = vec![0.05, -0.03, 0.02, 0.04, -0.05, 0.06, 0.15, -0.2, 0.25];
    (stack.model, q, v)
}

/// Commanded accelerations of `d` at `(q, v)`: `−k ν` for the base, the PD hold for the joints.
fn commanded(model: &Model, d: &Detumble, q: &[f64], v: &[f64]) -> Vec<f64> {
    let mut a: Vec<f64> = v[..6].iter().map(|x| -d.rate_gain * x).collect();
    for k in 0..model.n_joints() {
        a.push(d.joints.kp * (d.joint_hold[k] - joint_angle(model, q, k)) - d.joints.kd * v[6 + k]);
    }
    a
}

#[test]
fn the_forward_dynamics_of_a_limited_detumble_realise_its_command_on_the_free_coordinates() {
    let (model, mut q, v) = stack();
    let hold = q.clone();
    q[7..10].copy_from_slice(&[0.35, -0.66, 1.1]);
    let nv = model.nv();
    let mut data = Data::new();
    // From no limit to every actuator limited, through the cases in between.
    for (base_force, base_torque, joint_torque) in
        [(1e9, 1e9, 1e9), (2.0, 1e9, 1e9), (1e9, 0.5, 1e9), (2.0, 0.5, 1e9), (2.0, 0.5, 40.0), (0.3, 0.1, 5.0)]
    {
        let limits = Limits { base_force, base_torque, joint_torque, joint_rate: 1.0 };
        let d = Detumble::holding(&model, &hold, 0.5, Pd::critical(4.0), limits).unwrap();
        let out = d.compute(&model, &mut data, None, 0.0, &q, &v).unwrap();
        let tau = &out.tau[..nv];
        let a = aba(&model, &mut data, &q, &v, tau, &RootMotion::INERTIAL, None).unwrap().to_vec();
        let asked = commanded(&model, &d, &q, &v);
        let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
        let mut free = Vec::new();
        for (group, limit) in [(0..3, base_force), (3..6, base_torque)] {
            let n = norm(&tau[group.clone()]);
            assert!(n <= limit * (1.0 + 1e-12), "base group {group:?}: {n} over {limit}");
            if n < limit * (1.0 - 1e-9) {
                free.extend(group);
            }
        }
        for k in 0..model.n_joints() {
            let cap = joint_torque.min(model.joints()[k].limits.effort);
            assert!(tau[6 + k].abs() <= cap * (1.0 + 1e-12));
            if tau[6 + k].abs() < cap * (1.0 - 1e-9) {
                free.push(6 + k);
            }
        }
        let scale = asked.iter().fold(1e-3f64, |m, x| m.max(x.abs()));
        for &i in &free {
            assert!(
                (a[i] - asked[i]).abs() <= 1e-9 * scale,
                "limits {limits:?}: coordinate {i} accelerates at {} for {} commanded",
                a[i],
                asked[i]
            );
        }
        assert_eq!(out.saturated, free.len() < nv, "limits {limits:?}: free {free:?}");
    }
}

#[test]
fn the_load_limit_keeps_the_arm_reaction_on_the_base_within_it() {
    let (model, mut q, mut v) = stack();
    let hold = q.clone();
    q[7..10].copy_from_slice(&[0.301, -0.602, 1.199]);
    // The stack turning and drifting, its joints nearly at rest: the detumble loads the arm.
    v[6..].copy_from_slice(&[0.01, -0.005, 0.008]);
    let nv = model.nv();
    let mut data = Data::new();
    let limits = Limits { base_force: 20.0, base_torque: 5.0, joint_torque: 100.0, joint_rate: 1.0 };
    let free = Detumble::holding(&model, &hold, 0.5, Pd::critical(4.0), limits).unwrap();
    let reaction = |d: &Detumble, data: &mut Data| {
        let out = d.compute(&model, data, None, 0.0, &q, &v).unwrap();
        let a = aba(&model, data, &q, &v, &out.tau[..nv], &RootMotion::INERTIAL, None).unwrap().to_vec();
        let r = arm_reaction_on_base(&model, data, &q, &v, &a, &RootMotion::INERTIAL, None).unwrap();
        let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
        (norm(&r[..3]), norm(&r[3..]))
    };
    let (f_free, n_free) = reaction(&free, &mut data);
    // The joint hold alone (base thrusters and wheels off): the law never gives it up.
    let hold_only = Limits { base_force: 0.0, base_torque: 0.0, ..limits };
    let hold_only = Detumble::holding(&model, &hold, 0.5, Pd::critical(4.0), hold_only).unwrap();
    let (f_hold, n_hold) = reaction(&hold_only, &mut data);
    let fractions: Vec<f64> = [0.9, 0.7, 0.5, 0.3, 0.1]
        .into_iter()
        .filter(|x| x * f_free > f_hold * 1.01 && x * n_free > n_hold * 1.01)
        .collect();
    assert!(fractions.len() >= 3, "hold {f_hold} N, {n_hold} N m of {f_free} N, {n_free} N m");
    for fraction in fractions {
        let limit = LoadLimit { force_n: fraction * f_free, torque_nm: fraction * n_free };
        let d = free.with_load_limit(limit).unwrap();
        let (f, n) = reaction(&d, &mut data);
        assert!(
            f <= limit.force_n * (1.0 + 1e-9) && n <= limit.torque_nm * (1.0 + 1e-9),
            "{f} N, {n} N m over {limit:?}"
        );
        // The limit binds: the law goes as far as it allows.
        let binds = (f / limit.force_n).max(n / limit.torque_nm);
        assert!(binds > 1.0 - 1e-6, "{f} N, {n} N m well inside {limit:?}");
    }
    for bad in [LoadLimit { force_n: 0.0, torque_nm: 1.0 }, LoadLimit { force_n: 1.0, torque_nm: f64::NAN }] {
        assert!(free.with_load_limit(bad).is_err());
    }
}

/// `capture-detumble` at `dt` (s), with the load limit `limit` (N, N m) if given.
fn fly(dt: f64, limit: Option<(f64, f64)>) -> cfsr::mission::Summary {
    let mut s = Scenario::capture_detumble();
    s.simulation.dt = dt;
    s.capture.load_limit_force = limit.map(|l| l.0);
    s.capture.load_limit_torque = limit.map(|l| l.1);
    Mission::new(&s).unwrap().run(None, &mut |_| Ok(())).unwrap().0
}

#[test]
fn capture_detumble_is_stable_at_a_20_ms_step_and_its_figures_converge_with_the_step() {
    let coarse = fly(0.02, None);
    let fine = fly(0.01, None);
    for summary in [&coarse, &fine] {
        let c = summary.capture.as_ref().unwrap();
        assert!(c.captured && c.detumble_time_s.is_some(), "{c:?}");
        assert!(c.final_stack_rate_deg_s < 0.01, "{c:?}");
    }
    let (a, b) = (coarse.capture.unwrap(), fine.capture.unwrap());
    let close = |x: f64, y: f64, tol: f64| (x - y).abs() <= tol * y.abs().max(1e-9);
    assert!(close(a.peak_grasp_force_n, b.peak_grasp_force_n, 0.05), "{a:?} vs {b:?}");
    assert!(close(a.propellant_detumble_kg, b.propellant_detumble_kg, 0.05), "{a:?} vs {b:?}");
    assert!(close(a.peak_load_force_n, b.peak_load_force_n, 0.05), "{a:?} vs {b:?}");
}

#[test]
fn a_load_limit_bounds_the_reported_arm_load_and_the_stack_still_detumbles() {
    let unlimited = fly(0.02, None).capture.unwrap();
    let (force_n, torque_nm) = (0.25 * unlimited.peak_load_force_n, 0.25 * unlimited.peak_load_torque_nm);
    let limited = fly(0.02, Some((force_n, torque_nm))).capture.unwrap();
    assert!(limited.within_load_limit, "{limited:?}");
    assert!(limited.peak_load_force_n <= force_n * (1.0 + 1e-6), "{limited:?}");
    assert!(limited.peak_load_torque_nm <= torque_nm * (1.0 + 1e-6), "{limited:?}");
    assert!(limited.captured && limited.detumble_time_s.is_some(), "{limited:?}");
    // An unmeetable limit is reported, not hidden.
    let tight = fly(0.02, Some((1e-3, 1e-3))).capture.unwrap();
    assert!(!tight.within_load_limit && tight.peak_load_force_n > 1e-3, "{tight:?}");
}
