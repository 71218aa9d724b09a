//! Reaction wheels (docs/actuators.md#reaction-wheels): the closed-form spin-up of one wheel on
//! a free base, conservation of the total momentum (robot + wheel spin) of the servicer with a
//! moving arm and four wheels at RK4's fourth order, the momentum convention, the torque and
//! speed limits, and the errors naming their key.

use cfsr_core::{
    actuation::{add_reaction_wheels, ReactionWheel, MAX_WHEELS},
    dynamics::momentum,
    integrate::rk4_step,
    robots::default_servicer,
    Body, Data, Error, Model, Name,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// A rigid base of inertia diag(40, 45, 50) kg m² about its CoM at the origin.
fn rigid_base() -> Model {
    let inertia = Matrix3::from_diagonal(&Vector3::new(40.0, 45.0, 50.0));
    Model::new("hub", "hub", Body::new(&Name::new("hub").unwrap(), 300.0, Vector3::zeros(), inertia).unwrap()).unwrap()
}

/// The standard four-wheel pyramid: axes 54.7° from z (so every axis has the same share), one
/// per quadrant.
fn pyramid(inertia_kgm2: f64, max_torque_nm: f64, max_speed_radps: f64) -> Vec<ReactionWheel> {
    let (s, c) = (1.0 / 3f64.sqrt(), (2.0f64 / 3.0).sqrt());
    [0.0f64, 90.0, 180.0, 270.0]
        .iter()
        .map(|deg| {
            let a = deg.to_radians();
            ReactionWheel::new(Vector3::new(c * a.cos(), c * a.sin(), s), inertia_kgm2, max_torque_nm, max_speed_radps)
        })
        .collect()
}

#[test]
fn one_wheel_spinning_up_counter_rotates_a_free_base_in_closed_form() {
    // J (ω̇ + Ω̇) = u on the wheel, (I − J) ω̇ = −u on the base (about z, no gyroscopic term):
    // ω = −u t / (I − J), Ω = u I t / (J (I − J)); the total I ω + J Ω stays zero.
    let (izz, j, u, t_end, dt) = (50.0, 0.12, 0.05, 20.0, 0.05);
    let mut model = rigid_base();
    let wheels = add_reaction_wheels(&mut model, &[ReactionWheel::new(Vector3::z(), j, 0.2, 600.0)]).unwrap();
    assert_eq!((model.n_joints(), wheels.velocity_index()), (1, 6));
    let mut data = Box::new(Data::new());
    let (mut q, mut v) = (vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0], vec![0.0; 7]);
    let (mut q1, mut v1) = (q.clone(), v.clone());
    let steps = (t_end / dt) as usize;
    for _ in 0..steps {
        let control = |_: f64, _: &[f64], v: &[f64], tau: &mut [f64]| {
            tau.fill(0.0);
            wheels.apply(v, &[u], tau).map(|_| ())
        };
        rk4_step(&model, &mut data, None, 0.0, dt, &q, &v, control, &mut q1, &mut v1).unwrap();
        (q, v) = (q1.clone(), v1.clone());
    }
    let t = steps as f64 * dt;
    let omega = -u * t / (izz - j);
    let spin = u * izz * t / (j * (izz - j));
    assert!((v[5] - omega).abs() < 1e-13 && (v[6] - spin).abs() < 1e-10, "ω {} vs {omega}, Ω {} vs {spin}", v[5], v[6]);
    assert!(v[..5].iter().all(|x| x.abs() < 1e-15), "{v:?}");
    // The base turned by ½ ω̇ t² about z.
    let angle = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5])).angle();
    assert!((angle - 0.5 * u / (izz - j) * t * t).abs() < 1e-12, "{angle}");
    assert!((izz * v[5] + j * v[6]).abs() < 1e-12);
}

/// Integrates the servicer with four wheels for `t_end` at step `dt` (free space): the arm
/// driven by sinusoidal joint torques, the wheels by varying motor commands (with friction);
/// returns the largest change of the spatial momentum relative to its size, and the state.
fn fly_servicer_with_wheels(dt: f64, t_end: f64) -> (f64, Vec<f64>, Vec<f64>) {
    let mut model = default_servicer().unwrap();
    let mut wheels = pyramid(0.2, 0.2, 600.0);
    wheels[1].viscous_friction_nms = 1e-4;
    wheels[2].coulomb_friction_nm = 2e-3;
    let set = add_reaction_wheels(&mut model, &wheels).unwrap();
    let arm = model.n_joints() - set.len();
    let mut data = Box::new(Data::new());
    let mut q = vec![0.0; model.nq()];
    cfsr_core::config::neutral(&model, &mut q).unwrap();
    let mut v = vec![0.0; model.nv()];
    v[..6].copy_from_slice(&[0.01, -0.02, 0.005, 0.003, -0.002, 0.004]);
    v[6 + arm..].copy_from_slice(&[50.0, -30.0, 20.0, 10.0]);
    let h0 = momentum(&model, &mut data, &q, &v).unwrap();
    let (mut q1, mut v1) = (q.clone(), v.clone());
    let mut worst = 0.0f64;
    let steps = (t_end / dt).round() as usize;
    for k in 0..steps {
        let control = |t: f64, _: &[f64], v: &[f64], tau: &mut [f64]| {
            tau.fill(0.0);
            for j in 0..arm {
                tau[6 + j] = 0.05 * (0.7 * t + j as f64).sin();
            }
            let command: Vec<f64> = (0..4).map(|w| 0.15 * (0.4 * t + w as f64).cos()).collect();
            set.apply(v, &command, tau).map(|_| ())
        };
        rk4_step(&model, &mut data, None, k as f64 * dt, dt, &q, &v, control, &mut q1, &mut v1).unwrap();
        (q, v) = (q1.clone(), v1.clone());
        let h = momentum(&model, &mut data, &q, &v).unwrap();
        worst = worst.max((h.angular - h0.angular).norm()).max((h.linear - h0.linear).norm());
    }
    (worst / (h0.angular.norm() + h0.linear.norm()), q, v)
}

#[test]
fn total_momentum_with_wheels_and_a_moving_arm_is_conserved_at_fourth_order() {
    let (coarse, _, v) = fly_servicer_with_wheels(0.04, 20.0);
    let (fine, _, _) = fly_servicer_with_wheels(0.02, 20.0);
    let ratio = coarse / fine;
    eprintln!("relative momentum drift: {coarse:.2e} at dt = 0.04 s, {fine:.2e} at 0.02 s, ratio {ratio:.1}");
    assert!(fine < 1e-5, "{fine}");
    assert!(ratio > 12.0, "convergence ratio {ratio} (fourth order: 16)");
    // The arm and the wheels really moved.
    assert!(v[6..13].iter().any(|x| x.abs() > 0.1) && v[13..].iter().all(|x| x.is_finite()), "{v:?}");
}

#[test]
fn the_momentum_is_the_locked_rotor_one_plus_the_wheels_relative_spin() {
    // H = H_locked(q, v) + R_B Σ J Ω a (docs/actuators.md#conventions).
    let locked = default_servicer().unwrap();
    let mut model = locked.clone();
    let wheels = pyramid(0.3, 0.2, 600.0);
    let set = add_reaction_wheels(&mut model, &wheels).unwrap();
    let mut data = Box::new(Data::new());
    let mut q = vec![0.0; model.nq()];
    cfsr_core::config::neutral(&model, &mut q).unwrap();
    q[..3].copy_from_slice(&[1.0, -2.0, 0.5]);
    let att = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.9);
    q[3..7].copy_from_slice(&[att.i, att.j, att.k, att.w]);
    for k in 0..7 {
        q[7 + k] = 0.2 * k as f64 - 0.5;
    }
    let mut v: Vec<f64> = (0..model.nv()).map(|i| 0.05 * (i as f64 + 1.0).sin()).collect();
    v[13..].copy_from_slice(&[120.0, -80.0, 40.0, 200.0]);
    let h = momentum(&model, &mut data, &q, &v).unwrap();
    let h_locked = momentum(&locked, &mut data, &q[..locked.nq()], &v[..locked.nv()]).unwrap();
    let spin = att * set.momentum_b(&v).unwrap();
    assert!((h.angular - h_locked.angular - spin).norm() < 1e-11, "{:?} vs {:?}", h.angular, h_locked.angular + spin);
    assert!((h.linear - h_locked.linear).norm() < 1e-11);
    // At rest in the wheels the model has the locked-rotor mass.
    assert!((model.total_mass() - locked.total_mass()).abs() < 1e-9);
}

#[test]
fn torque_and_speed_limits_hold() {
    let w = ReactionWheel::new(Vector3::x(), 0.1, 0.2, 100.0);
    assert_eq!(w.motor_torque_nm(0.5, 0.0), (0.2, true));
    assert_eq!(w.motor_torque_nm(-0.5, 0.0), (-0.2, true));
    assert_eq!(w.motor_torque_nm(0.1, 50.0), (0.1, false));
    // At the speed limit it cannot be driven further, only back.
    assert_eq!(w.motor_torque_nm(0.1, 100.0), (0.0, true));
    assert_eq!(w.motor_torque_nm(-0.1, 100.0), (-0.1, false));
    assert_eq!(w.motor_torque_nm(-0.1, -100.0), (0.0, true));
    // Driven flat out on a free base, the wheel stops accelerating at its limit.
    let mut model = rigid_base();
    let set = add_reaction_wheels(&mut model, &[w]).unwrap();
    let mut data = Box::new(Data::new());
    let (mut q, mut v) = (vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0], vec![0.0; 7]);
    let (mut q1, mut v1) = (q.clone(), v.clone());
    let (dt, mut peak) = (0.01, 0.0f64);
    for k in 0..8000 {
        // The command is held over each step, the limit read at its start (zero-order hold).
        let mut held = vec![0.0; 7];
        set.apply(&v, &[1.0], &mut held).unwrap();
        let control = |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
            tau.copy_from_slice(&held);
            Ok(())
        };
        rk4_step(&model, &mut data, None, k as f64 * dt, dt, &q, &v, control, &mut q1, &mut v1).unwrap();
        (q, v) = (q1.clone(), v1.clone());
        peak = peak.max(v[6].abs());
    }
    // One step of full torque past the limit at most: 0.2 N m × 0.01 s / J (J_eff < J).
    assert!(peak >= 100.0 && peak < 100.0 + 0.2 * dt / 0.1 * 1.01, "peak wheel speed {peak}");
}

#[test]
fn bad_wheels_get_an_error_naming_the_key() {
    let ok = ReactionWheel::new(Vector3::z(), 0.1, 0.2, 600.0);
    let cases: [(ReactionWheel, &str); 8] = [
        (ReactionWheel { axis_b: Vector3::zeros(), ..ok }, "axis"),
        (ReactionWheel { axis_b: Vector3::new(0.0, 0.5, 0.5), ..ok }, "axis"),
        (ReactionWheel { inertia_kgm2: -0.1, ..ok }, "inertia"),
        (ReactionWheel { max_torque_nm: 0.0, ..ok }, "max_torque"),
        (ReactionWheel { max_speed_radps: f64::NAN, ..ok }, "max_speed"),
        (ReactionWheel { viscous_friction_nms: -1e-3, ..ok }, "viscous_friction"),
        (ReactionWheel { coulomb_friction_nm: f64::INFINITY, ..ok }, "coulomb_friction"),
        // A rotor heavier than the base's own inertia leaves no physical base.
        (ReactionWheel { inertia_kgm2: 60.0, ..ok }, "inertia"),
    ];
    for (bad, key) in cases {
        let mut model = rigid_base();
        let before = model.clone();
        match add_reaction_wheels(&mut model, &[ok, bad]) {
            Err(Error::InvalidWheel { key: k, .. }) => assert_eq!(k, key),
            other => panic!("{key}: {other:?}"),
        }
        assert_eq!(model.nq(), before.nq(), "a refused wheel leaves the model as it was");
    }
    let e = add_reaction_wheels(&mut rigid_base(), &[ok; MAX_WHEELS + 1]).unwrap_err();
    assert_eq!(e, Error::CapacityExceeded { what: "reaction wheels", max: MAX_WHEELS });
    let mut model = rigid_base();
    let set = add_reaction_wheels(&mut model, &[ok]).unwrap();
    assert!(set.apply(&[0.0; 7], &[f64::NAN], &mut [0.0; 7]).is_err());
    assert!(set.apply(&[0.0; 7], &[0.0, 0.0], &mut [0.0; 7]).is_err());
    assert!(set.apply(&[0.0; 6], &[0.0], &mut [0.0; 7]).is_err());
}
