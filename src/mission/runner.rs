//! A scenario made ready to fly: the robot, environment, references, initial state and the
//! controller in force at each time ([`super::MissionRun`] steps it, [`super::flight`] loops).

use nalgebra::{UnitQuaternion, Vector3};

use super::{ArmTaskKind, MissionError, Scenario, ScenarioError, TargetDynamics};
use crate::core::{
    actuation::{ThrusterLayout, WheelSet},
    control::{
        ApproachStart, ArmTask, BaseTrajectory, Controller, Gains, GraspTask, IkWeights, JointTrajectory, Limits,
        OperationMode, Pd, Pose, TumblingTarget,
    },
    kinematics::forward_kinematics,
    orbit::{Environment, KeplerianElements, TargetOrbit, EARTH_MU, EARTH_RADIUS},
    robots::default_servicer,
    Data, Model,
};

/// The servicer's folded arm: clear of the target during the approach.
const SERVICER_FOLDED: [f64; 7] = [0.0, 1.0, 0.0, -2.2, 0.0, 1.0, 0.0];

/// A scenario made ready to run.
#[derive(Clone)]
pub struct Mission {
    /// The scenario.
    pub scenario: Scenario,
    model: Model,
    environment: Option<Environment>,
    end_effector: usize,
    base: BaseTrajectory,
    target: TumblingTarget,
    q0: Vec<f64>,
    thrusters: Option<ThrusterLayout>,
    /// The robot with its reaction wheels, the model the simulation integrates (`model` is
    /// the controller's: wheels locked).
    plant: Option<Box<(Model, WheelSet)>>,
}

/// The unit quaternion of a scenario's `[x, y, z, w]` attitude `key`.
fn quat(key: &'static str, q: [f64; 4]) -> Result<UnitQuaternion<f64>, MissionError> {
    crate::core::spatial::unit_quaternion_xyzw(key, q).map_err(MissionError::Attitude)
}

impl Mission {
    /// Builds the model (`robot.urdf`, else the default servicer with its arm folded unless
    /// `arm.initial_joints` says otherwise), environment, references and initial state.
    pub fn new(scenario: &Scenario) -> Result<Self, MissionError> {
        scenario.validate()?;
        match &scenario.robot.urdf {
            Some(path) => Self::with_model(scenario, crate::urdf::load_file(path)?),
            None => {
                let mut folded = scenario.clone();
                folded.arm.initial_joints.get_or_insert_with(|| SERVICER_FOLDED.to_vec());
                Self::with_model(&folded, default_servicer()?)
            }
        }
    }

    /// [`Mission::new`] flying `model` instead of the scenario's robot (`robot.urdf` is
    /// ignored; `robot.bodies` overrides apply; the joints start at `arm.initial_joints`, else
    /// at zero).
    pub fn with_model(scenario: &Scenario, mut model: Model) -> Result<Self, MissionError> {
        scenario.validate()?;
        super::apply_body_overrides(&mut model, &scenario.robot.bodies)?;
        let end_effector = match &scenario.robot.end_effector {
            Some(name) => model
                .frame_index(name)
                .map_err(|source| MissionError::Refused { key: "`robot.end_effector`", source })?,
            None => match model.frame_index("end_effector") {
                Ok(i) => i,
                Err(_) => model.frames().len().checked_sub(1).ok_or(MissionError::NoFrames)?,
            },
        };
        let environment = if scenario.environment.enabled {
            let o = &scenario.orbit;
            let orbit = match o.a {
                None => TargetOrbit::circular(EARTH_RADIUS + o.altitude),
                Some(a) => TargetOrbit::keplerian(KeplerianElements::new(a, o.e, o.i, o.raan, o.argp, o.nu), EARTH_MU),
            }
            .map_err(|source| MissionError::Refused { key: "`orbit`", source })?;
            let environment = scenario.environment.build(orbit);
            Some(environment.map_err(|source| MissionError::Refused { key: "`environment`", source })?)
        } else {
            None
        };
        let b = &scenario.base;
        let start = Pose { r_bt_t: b.start_position.into(), q_tb: quat("`base.start_attitude`", b.start_attitude)? };
        let end = Pose { r_bt_t: b.end_position.into(), q_tb: quat("`base.end_attitude`", b.end_attitude)? };
        let base = BaseTrajectory::new(start, end, b.start_time, b.end_time)
            .map_err(|source| MissionError::Refused { key: "`base`", source })?;
        let t = &scenario.target;
        let target = TumblingTarget {
            r_ct_t: Vector3::zeros(),
            q_tc0: quat("`target.attitude`", t.attitude)?,
            omega_ct_t: t.angular_velocity.into(),
            r_gc_c: t.grasp_point.into(),
        };
        let mut q0 = vec![0.0; model.nq()];
        crate::core::config::neutral(&model, &mut q0)?;
        q0[..3].copy_from_slice(&b.start_position);
        q0[3..7].copy_from_slice(start.q_tb.coords.as_slice());
        let n = model.n_joints();
        let joints = scenario.arm.initial_joints.clone().unwrap_or_else(|| vec![0.0; n]);
        if joints.len() != n {
            return Err(MissionError::JointCount { key: "arm.initial_joints", expected: n, got: joints.len() });
        }
        for (k, x) in joints.iter().enumerate() {
            crate::core::config::set_joint_position(&model, k, *x, &mut q0)?;
        }
        if let Some(targets) = &scenario.arm.joint_targets {
            if targets.len() != n {
                return Err(MissionError::JointCount { key: "arm.joint_targets", expected: n, got: targets.len() });
            }
        }
        super::grasp_stability::check_grasp_stability(scenario, &model, end_effector)?;
        let thrusters = scenario.actuators.thruster_layout(scenario.simulation.dt)?;
        let mut plant = model.clone();
        let plant = match scenario.actuators.add_wheels(&mut plant)? {
            Some(_) if scenario.target.dynamics == TargetDynamics::Free => {
                return Err(MissionError::Scenario(ScenarioError::Inconsistent {
                    keys: vec!["actuators.reaction_wheel", "target.dynamics"],
                    message: "a capture of a free target (`target.dynamics` = \"free\") flies on thrusters or the \
                              ideal wrench: remove the `[[actuators.reaction_wheel]]`"
                        .into(),
                }))
            }
            Some(wheels) => Some(Box::new((plant, wheels))),
            None => None,
        };
        Ok(Self { scenario: scenario.clone(), model, environment, end_effector, base, target, q0, thrusters, plant })
    }

    /// The robot.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The environment (None: free space).
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }

    /// The initial configuration.
    pub fn initial_configuration(&self) -> &[f64] {
        &self.q0
    }

    /// The grasped target's motion.
    pub fn target(&self) -> &TumblingTarget {
        &self.target
    }

    /// End-effector position (m, reference frame) at `q`; leaves its kinematics in `data`.
    pub(super) fn end_effector_position(&self, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>, crate::core::Error> {
        forward_kinematics(&self.model, data, q)?;
        Ok(self.end_effector_of(data))
    }

    /// End-effector position (m, reference frame) in the forward kinematics held by `data`.
    pub(super) fn end_effector_of(&self, data: &Data) -> Vector3<f64> {
        data.frame_placements[self.end_effector].translation
    }

    /// The mode of the schedule at time `t` (`mode_override` replaces the schedule).
    pub(super) fn mode_at(&self, t: f64, mode_override: Option<OperationMode>) -> OperationMode {
        let schedule = &self.scenario.mode;
        let scheduled = schedule.switches.iter().rfind(|s| s.t <= t).map_or(schedule.initial, |s| s.mode);
        mode_override.unwrap_or(scheduled)
    }

    /// The controller in force from time `t` on (modes and arm phases switch only at step
    /// boundaries; `hold` is the base pose a free-flying phase keeps, `reach_from` where the
    /// end effector was when the reach began).
    pub(super) fn controller(
        &self,
        t: f64,
        mode: OperationMode,
        hold: Pose,
        reach_from: ApproachStart,
        joints0: &[f64],
        target: &TumblingTarget,
    ) -> Result<Controller, crate::core::Error> {
        let s = &self.scenario;
        let arm_start = s.arm.reach_start;
        let arm = match s.arm.task {
            ArmTaskKind::Grasp if t >= arm_start => ArmTask::Grasp(GraspTask {
                target: *target,
                frame: self.end_effector,
                approach_from: reach_from,
                approach_start: arm_start,
                approach_end: s.arm.reach_end,
            }),
            ArmTaskKind::Joints => ArmTask::Joints(JointTrajectory::new(
                joints0,
                s.arm.joint_targets.as_deref().unwrap_or(joints0),
                arm_start,
                s.arm.reach_end,
            )?),
            _ => ArmTask::Joints(JointTrajectory::new(joints0, joints0, 0.0, 0.0)?),
        };
        Ok(Controller {
            mode: mode.with_hold(hold),
            base: self.base,
            arm,
            gains: self.gains(),
            limits: self.limits(),
            ik: IkWeights {
                base_linear: s.ik.base_linear_weight,
                base_angular: s.ik.base_angular_weight,
                joints: s.ik.joint_weight,
                damping: s.ik.damping,
            },
        })
    }

    /// The scenario's feedback gains.
    pub(super) fn gains(&self) -> Gains {
        let g = &self.scenario.gains;
        Gains {
            base_position: Pd::critical(g.base_position_wn),
            base_attitude: Pd::critical(g.base_attitude_wn),
            joints: Pd::critical(g.joints_wn),
            velocity: g.velocity,
            task: g.task,
            joint_limit: g.joint_limit,
        }
    }

    /// The scenario's actuator limits (absent = unlimited).
    pub(super) fn limits(&self) -> Limits {
        let l = &self.scenario.limits;
        Limits {
            base_force: l.base_force.unwrap_or(f64::INFINITY),
            base_torque: l.base_torque.unwrap_or(f64::INFINITY),
            joint_torque: l.joint_torque.unwrap_or(f64::INFINITY),
            joint_rate: l.joint_rate.unwrap_or(f64::INFINITY),
        }
    }

    /// The model the simulation integrates: the robot with its reaction wheels as its last
    /// joints, or [`Mission::model`] without wheels.
    pub fn plant_model(&self) -> &Model {
        self.plant.as_deref().map_or(&self.model, |(m, _)| m)
    }

    /// The reaction wheels (`None`: none), the last joints of [`Mission::plant_model`].
    pub fn wheels(&self) -> Option<&WheelSet> {
        self.plant.as_deref().map(|(_, w)| w)
    }

    /// The initial configuration of [`Mission::plant_model`]: the robot's, then each wheel's
    /// angle, 0.
    pub fn plant_initial_configuration(&self) -> Vec<f64> {
        let mut q = self.q0.clone();
        q.resize(self.plant_model().nq(), 0.0);
        q
    }

    /// The thruster layout driving the base (`None`: the ideal wrench), docs/actuators.md.
    pub fn thrusters(&self) -> Option<&ThrusterLayout> {
        self.thrusters.as_ref()
    }

    /// Index of the end-effector frame.
    pub(super) fn end_effector(&self) -> usize {
        self.end_effector
    }
}
