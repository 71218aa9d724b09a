//! The grasp between the free-floating servicer and the free target, without environment and
//! without actuation: total momentum through the compliant phase and the rigidification,
//! dissipation, the impulse-free zero-relative-velocity contact and the refused fast contact.

use cfsr::core::{
    config::neutral,
    integrate::rk4_step,
    kinematics::{forward_kinematics, frame_velocity, ReferenceFrame},
    target::{
        assess_contact, coupled_rk4_step, grasp_wrench, rigidify, BodyState, CaptureEnvelope, ContactVerdict, Coupling,
        Grasp, GraspFixture, GraspSpring, TargetBody,
    },
    Data, Model,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::common::{multibody_energy, multibody_momentum, servicer, target_momentum};

const FIXTURE: GraspFixture = GraspFixture { point_c: Vector3::new(-0.8, 0.1, 0.05) };

fn spring() -> GraspSpring {
    GraspSpring {
        stiffness_n_per_m: 400.0,
        damping_n_s_per_m: 80.0,
        angular_stiffness_nm_per_rad: 150.0,
        angular_damping_nm_s_per_rad: 40.0,
        max_force_n: f64::INFINITY,
        max_torque_nm: f64::INFINITY,
    }
}

fn target() -> TargetBody {
    let inertia = Matrix3::new(90.0, 2.0, -1.0, 2.0, 120.0, 3.0, -1.0, 3.0, 140.0);
    TargetBody::new(250.0, &inertia, None).unwrap()
}

/// Servicer state (arm bent, moving) and a target whose grasp point sits on the tool frame
/// origin; `relative` = target velocity and rate relative to the tool's rigid motion.
fn setup(relative: (Vector3<f64>, Vector3<f64>)) -> (Model, usize, Vec<f64>, Vec<f64>, BodyState) {
    let (model, tool) = servicer();
    let mut q = vec![0.0; model.nq()];
    neutral(&model, &mut q).unwrap();
    q[7..10].copy_from_slice(&[0.3, -0.5, 0.9]);
    let v = vec![0.01, -0.02, 0.005, 0.01, 0.02, -0.015, 0.05, -0.03, 0.04];
    let mut data = Data::new();
    let ee = frame_velocity(&model, &mut data, &q, &v, tool, ReferenceFrame::Aligned).unwrap();
    let (v_e, w_e) = (Vector3::new(ee[0], ee[1], ee[2]), Vector3::new(ee[3], ee[4], ee[5]));
    let x_e = data.frame_placements[tool];
    let q_tc = UnitQuaternion::from_euler_angles(0.2, 0.4, -0.3);
    let r_c = x_e.translation - q_tc * FIXTURE.point_c;
    let w_c = w_e + relative.1;
    let v_c = v_e + w_c.cross(&(r_c - x_e.translation)) + relative.0;
    (model, tool, q, v, BodyState::from_lvlh(&r_c, &q_tc, &v_c, &w_c))
}

/// Largest relative momentum error over a compliant phase of `t_grasp` s then a rigid phase
/// of 1 s, at step `h`; also the energy checks.
fn fly(h: f64, t_grasp: f64) -> f64 {
    let target = target();
    let (model, tool, mut q, mut v, mut s) = setup((Vector3::new(0.02, -0.01, 0.015), Vector3::new(0.02, 0.01, -0.03)));
    let (mut data, mut data_t) = (Data::new(), Data::new());
    let grasp = Grasp::engage(&model, &mut data, &q, tool, &s, FIXTURE, spring()).unwrap();
    let total = |model: &Model, q: &[f64], v: &[f64], s: Option<&BodyState>| {
        let (mut p, mut l) = multibody_momentum(model, q, v);
        if let Some(s) = s {
            let (pt, lt) = target_momentum(&target, s);
            p += pt;
            l += lt;
        }
        (p, l)
    };
    let (p0, l0) = total(&model, &q, &v, Some(&s));
    let scale_l = l0.norm() + p0.norm() * 2.0;
    let error = |(p, l): (Vector3<f64>, Vector3<f64>)| ((p - p0).norm() / p0.norm()).max((l - l0).norm() / scale_l);
    let energy0 = multibody_energy(&model, &q, &v) + target.kinetic_energy_j(&s);
    let mut energy_prev = energy0;
    let coupling = Coupling { servicer: &model, environment: None, end_effector: tool, target: &target, grasp: &grasp };
    let mut worst = 0.0f64;
    let (mut qn, mut vn) = (q.clone(), v.clone());
    let steps = (t_grasp / h).round() as usize;
    for k in 0..steps {
        let no_control = |_: f64, _: &[f64], _: &[f64], _: &mut [f64]| Ok(());
        let (next, _) = coupled_rk4_step(
            &coupling,
            &mut data,
            &mut data_t,
            k as f64 * h,
            h,
            (&q, &v),
            &s,
            no_control,
            (&mut qn, &mut vn),
        )
        .unwrap();
        (q, v, s) = (qn.clone(), vn.clone(), next);
        worst = worst.max(error(total(&model, &q, &v, Some(&s))));
        let potential = grasp_wrench(&model, &mut data, &q, &v, tool, &s, &grasp).unwrap().potential_j;
        let energy = multibody_energy(&model, &q, &v) + target.kinetic_energy_j(&s) + potential;
        assert!(energy <= energy_prev + 1e-9 * energy0, "kinetic + spring energy rose at step {k}");
        energy_prev = energy;
    }
    let before = multibody_energy(&model, &q, &v) + target.kinetic_energy_j(&s);
    let stack = rigidify(&model, &mut data, &q, &v, tool, &target, &s).unwrap();
    let nv = model.nv();
    v.copy_from_slice(&stack.v[..nv]);
    let after = multibody_energy(&stack.model, &q, &v);
    assert!(stack.energy_loss_j >= 0.0 && (before - after - stack.energy_loss_j).abs() < 1e-9 * before);
    assert!(after <= energy0, "the grasp gained kinetic energy: {after} J after, {energy0} J before contact");
    worst = worst.max(error(total(&stack.model, &q, &v, None)));
    for k in 0..(1.0 / h).round() as usize {
        let no_control = |_: f64, _: &[f64], _: &[f64], _: &mut [f64]| Ok(());
        let t = t_grasp + k as f64 * h;
        rk4_step(&stack.model, &mut data, None, t, h, &q, &v, no_control, &mut qn, &mut vn).unwrap();
        (q, v) = (qn.clone(), vn.clone());
        worst = worst.max(error(total(&stack.model, &q, &v, None)));
    }
    worst
}

/// Momentum of servicer + target, summed from per-body CoM velocities, is conserved through
/// the compliant phase and the rigidification; the error converges at RK4's fourth order.
#[test]
fn momentum_is_conserved_through_the_grasp_and_converges_with_dt() {
    let errors: Vec<f64> = [0.02, 0.01, 0.005].iter().map(|&h| fly(h, 3.0)).collect();
    eprintln!("momentum errors at dt = 0.02, 0.01, 0.005 s: {errors:?}");
    assert!(errors[2] < 1e-9, "momentum error {:e} at dt = 0.005 s", errors[2]);
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(ratio > 8.0 || pair[1] < 1e-13, "halving dt shrinks the error only {ratio}× ({errors:?})");
    }
}

/// A target moving rigidly with the end effector, its grasp point on the tool origin: no
/// grasp wrench, and rigidification changes no velocity and loses no energy.
#[test]
fn zero_relative_velocity_contact_gives_no_impulse() {
    let target = target();
    let (model, tool, q, v, s) = setup((Vector3::zeros(), Vector3::zeros()));
    let mut data = Data::new();
    let contact = assess_contact(&model, &mut data, &q, &v, tool, &s, &FIXTURE).unwrap();
    assert!(contact.offset_t.norm() < 1e-12 && contact.relative_velocity_t.norm() < 1e-12);
    let grasp = Grasp::engage(&model, &mut data, &q, tool, &s, FIXTURE, spring()).unwrap();
    let w = grasp_wrench(&model, &mut data, &q, &v, tool, &s, &grasp).unwrap();
    assert!(w.force_t.norm() < 1e-9 && w.torque_t.norm() < 1e-9, "wrench {:?} {:?}", w.force_t, w.torque_t);
    let stack = rigidify(&model, &mut data, &q, &v, tool, &target, &s).unwrap();
    let jump = v.iter().zip(&stack.v).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(jump < 1e-12, "velocity jump {jump:e}");
    let energy = multibody_energy(&model, &q, &v) + target.kinetic_energy_j(&s);
    assert!(stack.energy_loss_j.abs() < 1e-12 * energy, "energy loss {:e} J", stack.energy_loss_j);
    // The target frame of the stack sits where the target is.
    forward_kinematics(&stack.model, &mut data, &q).unwrap();
    let x = data.frame_placements[stack.target_frame];
    assert!((x.translation - s.position_t()).norm() < 1e-12);
}

/// A contact faster than the envelope is refused (and a slow one accepted).
#[test]
fn too_fast_contact_is_refused() {
    let envelope = CaptureEnvelope { position_m: 0.05, speed_mps: 0.05, rate_radps: 0.1 }.validated().unwrap();
    let mut data = Data::new();
    for (speed, verdict) in [(0.2, ContactVerdict::TooFast), (0.01, ContactVerdict::Accepted)] {
        let (model, tool, q, v, s) = setup((Vector3::new(speed, 0.0, 0.0), Vector3::zeros()));
        let contact = assess_contact(&model, &mut data, &q, &v, tool, &s, &FIXTURE).unwrap();
        assert!((contact.relative_velocity_t.norm() - speed).abs() < 1e-12);
        assert_eq!(contact.verdict(&envelope), verdict);
    }
    let (model, tool, q, v, s) = setup((Vector3::zeros(), Vector3::new(0.0, 0.3, 0.0)));
    let contact = assess_contact(&model, &mut data, &q, &v, tool, &s, &FIXTURE).unwrap();
    assert_eq!(contact.verdict(&envelope), ContactVerdict::RotatingTooFast);
    let bad = CaptureEnvelope { speed_mps: -1.0, ..envelope }.validated().unwrap_err();
    assert!(bad.to_string().contains("speed tolerance"), "{bad}");
}
