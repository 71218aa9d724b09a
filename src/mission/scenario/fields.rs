//! The scenario keys, one descriptor each: dotted key, kind and range, unit, meaning when
//! absent, and a one-line description. The same table drives validation ([`super::check`])
//! and the reference page ([`super::reference`]).

use cfsr_core::control::OperationMode;
use cfsr_core::orbit::RelativeGravity;

use super::{ActuatorModel, ArmTaskKind, TargetDynamics};

/// One end of a numeric range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// No bound on this side (values must still be finite).
    Unbounded,
    /// The bound itself is allowed.
    Inclusive(f64),
    /// The bound itself is not allowed.
    Exclusive(f64),
}

impl Limit {
    /// Whether `x` is on the allowed side of this lower bound.
    pub fn admits_from_below(self, x: f64) -> bool {
        match self {
            Self::Unbounded => true,
            Self::Inclusive(m) => x >= m,
            Self::Exclusive(m) => x > m,
        }
    }

    /// Whether `x` is on the allowed side of this upper bound.
    pub fn admits_from_above(self, x: f64) -> bool {
        match self {
            Self::Unbounded => true,
            Self::Inclusive(m) => x <= m,
            Self::Exclusive(m) => x < m,
        }
    }
}

/// What values a key takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A finite number in `[min, max]` (ends as given).
    Real {
        /// Lower end.
        min: Limit,
        /// Upper end.
        max: Limit,
    },
    /// An array of exactly `len` finite numbers, each in the range.
    Vector {
        /// Number of entries.
        len: usize,
        /// Lower end of every entry.
        min: Limit,
        /// Upper end of every entry.
        max: Limit,
    },
    /// A unit quaternion `[x, y, z, w]` (norm within 1e-6 of 1).
    Quaternion,
    /// An array of finite numbers, one per joint, each in the range.
    List {
        /// Lower end of every entry.
        min: Limit,
        /// Upper end of every entry.
        max: Limit,
    },
    /// A whole number in `[min, max]`.
    Count {
        /// Smallest value.
        min: i64,
        /// Largest value.
        max: i64,
    },
    /// `true` or `false`.
    Flag,
    /// One of the names.
    Choice(&'static [&'static str]),
    /// Free text of at most this many characters.
    Text(usize),
    /// A file path.
    Path,
    /// A UTC instant in ISO 8601 (`2026-01-01T00:00:00Z`), see [`crate::mcap_log::epoch`].
    Epoch,
}

/// One scenario key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// Dotted key; `[]` marks an array of tables (`mode.switches[].t`).
    pub key: &'static str,
    /// Values accepted.
    pub kind: Kind,
    /// SI unit (empty for dimensionless).
    pub unit: &'static str,
    /// `Some(meaning)` for keys that may be absent (then they have no default value).
    pub absent: Option<&'static str>,
    /// One-line description.
    pub doc: &'static str,
}

/// What an `[environment.drag]` key means when absent (after its default in the section).
const DRAG: &str = "in `[environment.drag]`; no drag without that section";
/// What an `[environment.srp]` key means when absent (after its default in the section).
const SRP: &str = "in `[environment.srp]`; no SRP without that section";

/// Largest closed-loop rate times the step, `dt · max(gains)`: the step must resolve the
/// fastest loop (checked when a scenario is loaded).
pub const MAX_STEP_TIMES_RATE: f64 = 0.5;

/// The largest `h |λ|` admitted for the compliant grasp's fastest mode `λ` at substep `h`
/// (docs/capture.md#stability, checked when a mission is built): RK4's stability region holds the half-disk `|z| <= 2.6` of the
/// left half-plane (its boundary is nearest the origin, at 2.62, about 122° from the positive real
/// axis), and 2 leaves a margin of 23 % for what the bound of `|λ|` leaves out.
pub const MAX_GRASP_STEP_TIMES_RATE: f64 = 2.0;

const fn real(min: Limit, max: Limit) -> Kind {
    Kind::Real { min, max }
}

const fn vec3(min: Limit, max: Limit) -> Kind {
    Kind::Vector { len: 3, min, max }
}

const fn field(key: &'static str, kind: Kind, unit: &'static str, doc: &'static str) -> Field {
    Field { key, kind, unit, absent: None, doc }
}

const fn optional(key: &'static str, kind: Kind, unit: &'static str, absent: &'static str, doc: &'static str) -> Field {
    Field { key, kind, unit, absent: Some(absent), doc }
}

use Limit::{Exclusive as Gt, Inclusive as Ge};

/// Largest distance from the target, m.
const FAR_M: f64 = 1.0e6;
/// Largest gain or rate, 1/s.
const MAX_RATE: f64 = 1.0e3;
/// Largest duration or time, s (about 116 days).
const MAX_TIME_S: f64 = 1.0e7;
/// Largest joint position, rad or m.
const MAX_JOINT: f64 = 1.0e3;
/// Largest target angular velocity component, rad/s.
const MAX_SPIN: f64 = 10.0;
/// Lightest free target (kg): 1 g, below any object a gripper captures (docs/capture.md#stability).
const MIN_TARGET_MASS_KG: f64 = 1.0e-3;
/// Smallest moment of a free target (kg m²): a 1 g body 1 cm across has about 2e-8.
const MIN_TARGET_MOMENT_KG_M2: f64 = 1.0e-9;
/// Full turn, rad.
const TURN: f64 = core::f64::consts::TAU;

/// Every scenario key, in file order.
pub const FIELDS: &[Field] = &[
    field("name", Kind::Text(200), "", "Free-text name shown in the summary."),
    optional(
        "robot.urdf",
        Kind::Path,
        "",
        "the built-in servicer",
        "URDF file of the robot (a free-flyer root is added); relative to the scenario file.",
    ),
    optional(
        "robot.end_effector",
        Kind::Text(200),
        "",
        "`end_effector`, else the model's last frame",
        "Frame the grasp task moves.",
    ),
    optional(
        "robot.bodies.<name>.mass",
        real(Gt(0.0), Ge(1.0e9)),
        "kg",
        "the model's mass",
        "Mass of body `<name>` (a link of the robot; `base` is the free-flying base).",
    ),
    optional(
        "robot.bodies.<name>.com",
        vec3(Limit::Unbounded, Limit::Unbounded),
        "m",
        "the model's centre of mass",
        "Centre of mass of the body, body frame.",
    ),
    optional(
        "robot.bodies.<name>.inertia",
        Kind::Vector { len: 6, min: Limit::Unbounded, max: Limit::Unbounded },
        "kg m²",
        "the model's inertia",
        "Inertia about the centre of mass, body axes, `[ixx, iyy, izz, ixy, ixz, iyz]`; checked positive definite with principal moments obeying the triangle inequality.",
    ),
    field(
        "orbit.altitude",
        real(Gt(0.0), Ge(1.0e9)),
        "m",
        "Altitude of the circular target orbit above the equatorial radius (used when `orbit.a` is absent).",
    ),
    optional(
        "orbit.a",
        real(Gt(cfsr_core::orbit::EARTH_RADIUS), Ge(1.0e9)),
        "m",
        "circular orbit at `orbit.altitude`",
        "Semi-major axis; selects a Keplerian orbit with the elements below (periapsis above the surface).",
    ),
    field("orbit.e", real(Ge(0.0), Gt(1.0)), "", "Eccentricity (closed orbits only)."),
    field("orbit.i", real(Ge(0.0), Ge(core::f64::consts::PI)), "rad", "Inclination."),
    field("orbit.raan", real(Ge(-TURN), Ge(TURN)), "rad", "Right ascension of the ascending node."),
    field("orbit.argp", real(Ge(-TURN), Ge(TURN)), "rad", "Argument of periapsis."),
    field("orbit.nu", real(Ge(-TURN), Ge(TURN)), "rad", "True anomaly at t = 0."),
    field(
        "orbit.epoch",
        Kind::Epoch,
        "",
        "UTC instant of t = 0 (ISO 8601, `Z` or `±HH:MM`): the time base of the MCAP log (Foxglove shows it).",
    ),
    field(
        "environment.enabled",
        Kind::Flag,
        "",
        "Orbit and environment on; `false` simulates free space (inertial frame).",
    ),
    field(
        "environment.relative_gravity",
        Kind::Choice(&RelativeGravity::NAMES),
        "",
        "Differential gravity: exact two-body difference, linearised (Clohessy-Wiltshire) or none.",
    ),
    field("environment.gravity_gradient", Kind::Flag, "", "Gravity-gradient torques."),
    field("environment.j2", Kind::Flag, "", "J2 difference between each body and the target (and J2 on the target)."),
    optional("environment.drag.cd", real(Ge(0.0), Ge(10.0)), "", DRAG, "Drag coefficient `C_d` of the base."),
    optional("environment.drag.area_m2", real(Ge(0.0), Ge(1e4)), "m^2", DRAG, "Reference area of the base."),
    optional(
        "environment.drag.center_of_pressure_b_m",
        vec3(Ge(-100.0), Ge(100.0)),
        "m",
        DRAG,
        "Centre of pressure of the base, base frame: the drag force acts there.",
    ),
    optional(
        "environment.drag.target_ballistic_coefficient_m2_per_kg",
        real(Ge(0.0), Ge(10.0)),
        "m^2/kg",
        DRAG,
        "The target's `C_d A / m`: its drag moves the LVLH frame (only the difference acts on the servicer).",
    ),
    optional(
        "environment.drag.rho0_kg_per_m3",
        real(Gt(0.0), Ge(1.0)),
        "kg/m^3",
        DRAG,
        "Density of the exponential atmosphere at `h0_m` (5e-13: moderate solar activity at 500 km).",
    ),
    optional("environment.drag.h0_m", real(Ge(0.0), Ge(1e8)), "m", DRAG, "Reference altitude above the equatorial radius."),
    optional("environment.drag.scale_height_m", real(Gt(0.0), Ge(1e8)), "m", DRAG, "Scale height of the atmosphere."),
    optional("environment.srp.cr", real(Ge(0.0), Ge(2.0)), "", SRP, "Reflectivity coefficient `C_r` of the base (1 absorbing, 2 mirror)."),
    optional("environment.srp.area_m2", real(Ge(0.0), Ge(1e4)), "m^2", SRP, "Area of the base facing the Sun."),
    optional(
        "environment.srp.center_of_pressure_b_m",
        vec3(Ge(-100.0), Ge(100.0)),
        "m",
        SRP,
        "Centre of pressure of the base, base frame.",
    ),
    optional(
        "environment.srp.sun_direction_eci",
        vec3(Limit::Unbounded, Limit::Unbounded),
        "",
        SRP,
        "Direction from the Earth to the Sun, ECI (normalised; not zero), fixed over the run.",
    ),
    optional("environment.srp.sun_distance_m", real(Ge(1e9), Ge(1e13)), "m", SRP, "Sun distance (1 AU by default)."),
    optional(
        "environment.srp.target_area_to_mass_m2_per_kg",
        real(Ge(0.0), Ge(10.0)),
        "m^2/kg",
        SRP,
        "The target's `C_r A / m`.",
    ),
    field("target.attitude", Kind::Quaternion, "", "Target attitude at t = 0, target body to LVLH, `[x, y, z, w]`."),
    field(
        "target.angular_velocity",
        vec3(Ge(-MAX_SPIN), Ge(MAX_SPIN)),
        "rad/s",
        "Constant angular velocity of the target relative to LVLH, LVLH axes.",
    ),
    field("target.grasp_point", vec3(Ge(-100.0), Ge(100.0)), "m", "Grasp point in the target body frame."),
    field("target.size", vec3(Gt(0.0), Ge(100.0)), "m", "Box size of the target, for drawing."),
    field(
        "target.dynamics",
        Kind::Choice(&TargetDynamics::NAMES),
        "",
        "Kinematic tumble at the constant `target.angular_velocity`, or a free rigid body under the environment.",
    ),
    field("target.mass", real(Ge(MIN_TARGET_MASS_KG), Ge(1.0e7)), "kg", "Mass of the free target."),
    field(
        "target.inertia",
        vec3(Ge(MIN_TARGET_MOMENT_KG_M2), Ge(1.0e9)),
        "kg m^2",
        "Moments `[Ixx, Iyy, Izz]` about the target CoM, body axes.",
    ),
    field(
        "target.inertia_products",
        vec3(Ge(-1.0e9), Ge(1.0e9)),
        "kg m^2",
        "Products `[Ixy, Ixz, Iyz]` of the inertia about the target CoM, body axes.",
    ),
    optional(
        "capture.close_time",
        real(Ge(0.0), Ge(MAX_TIME_S)),
        "s",
        "the gripper stays open",
        "Time the gripper is commanded closed (needs a free target and the grasp task).",
    ),
    field("capture.position_tolerance", real(Gt(0.0), Ge(10.0)), "m", "Capture envelope: end effector to grasp point."),
    field("capture.speed_tolerance", real(Gt(0.0), Ge(10.0)), "m/s", "Capture envelope: relative speed at contact."),
    field("capture.rate_tolerance", real(Gt(0.0), Ge(MAX_SPIN)), "rad/s", "Capture envelope: relative angular rate."),
    field("capture.stiffness", real(Ge(0.0), Ge(1.0e9)), "N/m", "Translational stiffness of the compliant grasp."),
    field("capture.damping", real(Ge(0.0), Ge(1.0e9)), "N s/m", "Translational damping of the compliant grasp."),
    field("capture.angular_stiffness", real(Ge(0.0), Ge(1.0e9)), "N m/rad", "Rotational stiffness of the grasp."),
    field("capture.angular_damping", real(Ge(0.0), Ge(1.0e9)), "N m s/rad", "Rotational damping of the grasp."),
    field("capture.max_force", real(Gt(0.0), Ge(1.0e9)), "N", "Largest grasp force; above it the grasp slips."),
    field("capture.max_torque", real(Gt(0.0), Ge(1.0e9)), "N m", "Largest grasp torque; above it the grasp slips."),
    field("capture.rigid_after", real(Gt(0.0), Ge(MAX_TIME_S)), "s", "Duration of the compliant phase before the grasp is rigid."),
    field("capture.compliant_dt", real(Gt(0.0), Ge(1.0)), "s", "Largest integration substep of the compliant grasp."),
    field("capture.detumble_gain", real(Gt(0.0), Ge(MAX_RATE)), "1/s", "Base velocity gain of the controlled-floating detumble."),
    field("capture.detumbled_rate", real(Gt(0.0), Ge(MAX_SPIN)), "rad/s", "Stack angular rate below which it counts as detumbled."),
    optional(
        "capture.load_limit_force",
        real(Gt(0.0), Ge(1.0e9)),
        "N",
        "unlimited",
        "Largest force of the arm on the base once the grasp engaged; the post-grasp law scales its motion to stay within it.",
    ),
    optional(
        "capture.load_limit_torque",
        real(Gt(0.0), Ge(1.0e9)),
        "N m",
        "unlimited",
        "Largest moment of the arm on the base (about the base origin) once the grasp engaged.",
    ),
    field("mode.initial", Kind::Choice(&OperationMode::NAMES), "", "Operation mode at t = 0."),
    field(
        "mode.handover_time_s",
        real(Ge(0.0), Ge(MAX_TIME_S)),
        "s",
        "Time over which the command blends (minimum jerk) from the law before a mode switch or the reach start to the law after it; 0: at once.",
    ),
    field("mode.switches[].t", real(Ge(0.0), Ge(MAX_TIME_S)), "s", "Time of a mode switch (switches in time order)."),
    field("mode.switches[].mode", Kind::Choice(&OperationMode::NAMES), "", "Mode from that time on."),
    field(
        "base.start_position",
        vec3(Ge(-FAR_M), Ge(FAR_M)),
        "m",
        "Base position at t = 0 and start of the base trajectory, LVLH.",
    ),
    field("base.start_attitude", Kind::Quaternion, "", "Base attitude at t = 0, base to LVLH, `[x, y, z, w]`."),
    field("base.end_position", vec3(Ge(-FAR_M), Ge(FAR_M)), "m", "End of the base trajectory, LVLH."),
    field("base.end_attitude", Kind::Quaternion, "", "End attitude of the base trajectory, `[x, y, z, w]`."),
    field("base.start_time", real(Ge(0.0), Ge(MAX_TIME_S)), "s", "Start of the minimum-jerk base motion."),
    field("base.end_time", real(Ge(0.0), Ge(MAX_TIME_S)), "s", "End of the base motion (at least `base.start_time`)."),
    optional(
        "arm.initial_joints",
        Kind::List { min: Ge(-MAX_JOINT), max: Ge(MAX_JOINT) },
        "rad or m",
        "folded (built-in servicer) or zero",
        "Initial joint positions, one per joint.",
    ),
    field(
        "arm.task",
        Kind::Choice(&ArmTaskKind::NAMES),
        "",
        "Grasp the grasp point, hold the initial joints, or move to `arm.joint_targets`.",
    ),
    field("arm.reach_start", real(Ge(0.0), Ge(MAX_TIME_S)), "s", "Start of the reach."),
    field("arm.reach_end", real(Ge(0.0), Ge(MAX_TIME_S)), "s", "End of the reach (at least `arm.reach_start`)."),
    optional(
        "arm.joint_targets",
        Kind::List { min: Ge(-MAX_JOINT), max: Ge(MAX_JOINT) },
        "rad or m",
        "none (required with `arm.task = \"joints\"`)",
        "Joint targets of the `joints` task, one per joint.",
    ),
    field(
        "gains.base_position_wn",
        real(Gt(0.0), Ge(MAX_RATE)),
        "rad/s",
        "Natural frequency of the critically damped base position loop.",
    ),
    field(
        "gains.base_attitude_wn",
        real(Gt(0.0), Ge(MAX_RATE)),
        "rad/s",
        "Natural frequency of the base attitude loop.",
    ),
    field("gains.joints_wn", real(Gt(0.0), Ge(MAX_RATE)), "rad/s", "Natural frequency of the joint trajectory loop."),
    field("gains.velocity", real(Gt(0.0), Ge(MAX_RATE)), "1/s", "Resolved-rate velocity loop gain."),
    field("gains.task", real(Gt(0.0), Ge(MAX_RATE)), "1/s", "Task-space position gain."),
    field("gains.joint_limit", real(Ge(0.0), Ge(MAX_RATE)), "rad/s", "Joint-limit avoidance gain."),
    optional("limits.base_force", real(Gt(0.0), Ge(1.0e9)), "N", "unlimited", "Largest base force."),
    optional("limits.base_torque", real(Gt(0.0), Ge(1.0e9)), "N m", "unlimited", "Largest base torque."),
    optional("limits.joint_torque", real(Gt(0.0), Ge(1.0e9)), "N m", "unlimited", "Largest joint torque."),
    optional("limits.joint_rate", real(Gt(0.0), Ge(MAX_RATE)), "rad/s", "unlimited", "Largest commanded joint rate."),
    field(
        "actuators.model",
        Kind::Choice(&ActuatorModel::NAMES),
        "",
        "What drives the base: `ideal` (the commanded wrench within `limits`) or `layout` (the `[[actuators.thruster]]` and `[[actuators.reaction_wheel]]` listed, docs/actuators.md).",
    ),
    optional(
        "actuators.dump_threshold_nms",
        real(Gt(0.0), Ge(1.0e6)),
        "N m s",
        "half the largest wheel's `inertia` times `max_speed`",
        "Wheel momentum above which the thrusters unload the wheels (a layout with both).",
    ),
    field(
        "actuators.dump_gain_per_s",
        real(Gt(0.0), Ge(10.0)),
        "1/s",
        "Rate at which the thrusters unload the wheels above the threshold.",
    ),
    field("actuators.reaction_wheel[].axis", vec3(Ge(-1.0), Ge(1.0)), "", "Unit spin axis of the wheel, base axes."),
    field("actuators.reaction_wheel[].inertia", real(Gt(0.0), Ge(1.0e3)), "kg m²", "Rotor inertia about the spin axis."),
    field("actuators.reaction_wheel[].max_torque", real(Gt(0.0), Ge(1.0e3)), "N m", "Largest motor torque."),
    field(
        "actuators.reaction_wheel[].max_speed",
        real(Gt(0.0), Ge(MAX_RATE)),
        "rad/s",
        "Largest wheel speed relative to the base; a wheel there cannot be driven further.",
    ),
    optional(
        "actuators.reaction_wheel[].viscous_friction",
        real(Ge(0.0), Ge(1.0e3)),
        "N m s/rad",
        "0",
        "Viscous friction torque per unit wheel speed.",
    ),
    optional(
        "actuators.reaction_wheel[].coulomb_friction",
        real(Ge(0.0), Ge(1.0e3)),
        "N m",
        "0",
        "Coulomb friction torque.",
    ),
    field("actuators.thruster[].position", vec3(Ge(-FAR_M), Ge(FAR_M)), "m", "Thruster position, base frame."),
    field(
        "actuators.thruster[].direction",
        vec3(Ge(-1.0), Ge(1.0)),
        "",
        "Unit direction of the thruster's force on the base, base axes.",
    ),
    field("actuators.thruster[].max_thrust", real(Gt(0.0), Ge(1.0e6)), "N", "Thrust while firing."),
    optional(
        "actuators.thruster[].min_on_time",
        real(Ge(0.0), Ge(MAX_TIME_S)),
        "s",
        "0 s",
        "Shortest firing; at most `simulation.dt`.",
    ),
    optional("actuators.thruster[].isp", real(Gt(0.0), Ge(1.0e5)), "s", "220 s", "Specific impulse."),
    optional(
        "actuators.thruster[].magnitude_error",
        real(Gt(-1.0), Ge(1.0)),
        "",
        "0",
        "Relative thrust error: the thruster delivers (1 + this) times `max_thrust`; unknown to the allocation.",
    ),
    optional(
        "actuators.thruster[].misalignment",
        vec3(Ge(-1.5), Ge(1.5)),
        "rad",
        "none",
        "Misalignment rotation vector (base axes) of the delivered direction; unknown to the allocation.",
    ),
    field(
        "ik.base_linear_weight",
        real(Gt(0.0), Ge(1.0e6)),
        "",
        "Base translation weight of the whole-body pseudo-inverse (larger moves less).",
    ),
    field("ik.base_angular_weight", real(Gt(0.0), Ge(1.0e6)), "", "Base rotation weight."),
    field("ik.joint_weight", real(Gt(0.0), Ge(1.0e6)), "", "Joint weight."),
    field("ik.damping", real(Gt(0.0), Ge(1.0e3)), "m/s", "Damping of the pseudo-inverse."),
    field(
        "propulsion.isp",
        real(Gt(0.0), Ge(1.0e5)),
        "s",
        "Specific impulse of the base thrusters, for propellant accounting.",
    ),
    field("simulation.duration", real(Gt(0.0), Ge(MAX_TIME_S)), "s", "Duration of the run."),
    field(
        "simulation.dt",
        real(Gt(0.0), Ge(MAX_TIME_S)),
        "s",
        "RK4 step; at most `simulation.duration` and 0.5 / (the largest of the gains).",
    ),
    field("simulation.log_every", Kind::Count { min: 1, max: 1_000_000 }, "", "Log one sample every this many steps."),
    optional("output.mcap", Kind::Path, "", "`cfsr_run.mcap` in the working directory", "MCAP log path."),
];
