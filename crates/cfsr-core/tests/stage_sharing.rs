//! The RK4 stage reuses the environment forces a controller evaluated at the stage state
//! (`integrate::rk4_step_sharing`, docs/model.md#integrators): bit for bit what the stage
//! evaluates itself.

use cfsr_core::{
    config::neutral,
    control::{ArmTask, BaseTrajectory, Controller, Gains, IkWeights, Limits, Mode, Pose},
    integrate::{rk4_step, rk4_step_sharing, ForceProvider, StageForces},
    orbit::{Environment, RelativeGravity, TargetOrbit, EARTH_RADIUS},
    robots::default_servicer,
    Data, MAX_JOINTS, MAX_NQ, MAX_NV,
};
use nalgebra::{UnitQuaternion, Vector3};

/// The stages of a controlled-floating step in LEO use the controller's forces bit for bit
/// as the forces they would evaluate, and do use them (zero forces handed on change the step).
#[test]
fn handing_the_controllers_forces_to_the_stages_changes_no_bit() {
    let model = default_servicer().unwrap();
    let orbit = TargetOrbit::circular(EARTH_RADIUS + 500e3).unwrap();
    let env = Environment::new(orbit, RelativeGravity::Nonlinear, true).with_j2(true);
    let provider = &env as &dyn ForceProvider;
    let start = Pose { r_bt_t: Vector3::new(-8.0, 0.5, 0.3), q_tb: UnitQuaternion::from_euler_angles(0.1, 0.2, -0.3) };
    let end = Pose { r_bt_t: Vector3::new(-3.0, 0.0, 0.0), q_tb: UnitQuaternion::identity() };
    let controller = Controller {
        mode: Mode::ControlledFloating,
        base: BaseTrajectory::new(start, end, 0.0, 150.0).unwrap(),
        arm: ArmTask::Torque,
        gains: Gains::default(),
        limits: Limits::default(),
        ik: IkWeights::default(),
    };
    let (nq, nv, n) = (model.nq(), model.nv(), model.n_joints());
    let mut q = [0.0; MAX_NQ];
    neutral(&model, &mut q[..nq]).unwrap();
    q[..3].copy_from_slice(&[-7.5, 0.4, 0.2]);
    q[3..7].copy_from_slice(start.q_tb.coords.as_slice());
    for (k, x) in q[7..nq].iter_mut().enumerate() {
        *x += 0.1 * k as f64 - 0.3;
    }
    let v: [f64; MAX_NV] = core::array::from_fn(|k| 0.01 * k as f64 - 0.02);
    let arm: [f64; MAX_JOINTS] = core::array::from_fn(|k| 0.05 * k as f64);
    let (q, v, arm) = (&q[..nq], &v[..nv], &arm[..n]);
    let (t, h) = (2.0, 0.05);
    let step = |share: Option<bool>| {
        let (mut data, mut control_data) = (Data::new(), Data::new());
        let (mut q_next, mut v_next) = ([0.0; MAX_NQ], [0.0; MAX_NV]);
        let (qn, vn) = (&mut q_next[..nq], &mut v_next[..nv]);
        match share {
            None => {
                let law = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
                    let out = controller.compute(&model, &mut control_data, Some(provider), t, q, v, arm)?;
                    tau.copy_from_slice(&out.tau[..tau.len()]);
                    Ok(())
                };
                rk4_step(&model, &mut data, Some(provider), t, h, q, v, law, qn, vn).unwrap();
            }
            Some(real_forces) => {
                let law = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64], forces: &mut StageForces| {
                    let out =
                        controller.compute_sharing(&model, &mut control_data, Some(provider), t, q, v, arm, forces)?;
                    tau.copy_from_slice(&out.tau[..tau.len()]);
                    if !real_forces {
                        *forces = StageForces::default();
                    }
                    Ok(true)
                };
                rk4_step_sharing(&model, &mut data, Some(provider), t, h, q, v, law, qn, vn).unwrap();
            }
        }
        (q_next, v_next)
    };
    let (own, shared, zero) = (step(None), step(Some(true)), step(Some(false)));
    assert!(own.0[..nq] != q[..] && own.1[..nv] != v[..], "the step moves the state");
    assert_eq!(own, shared);
    assert!(own.1 != zero.1, "the stages use the forces handed to them");
}
