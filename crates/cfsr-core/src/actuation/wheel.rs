//! Reaction wheels (docs/actuators.md#reaction-wheels): balanced, axisymmetric rotors spinning
//! about fixed axes of the base. Each wheel is a revolute joint of the base carrying its rotor,
//! so every algorithm of the core (ABA, RNEA, CRBA, momenta, Jacobians) handles the coupling
//! exactly; the wheel speed Ω is that joint's velocity, relative to the base, and the motor
//! torque is its joint effort, with the reaction on the base.
//!
//! The base's given mass properties are the locked-rotor ones (wheels included as if fixed to
//! the base). [`add_reaction_wheels`] moves each rotor out of the base: the rotor body has
//! the spin inertia `J` about the axis and `J / 2` about the transverse axes, at the base CoM
//! (a balanced rotor's position and transverse inertia do not change the motion; only the total
//! does), so the model at Ω = 0 has the locked-rotor mass properties, and its angular momentum
//! is the locked-rotor one plus `R_B Σ J Ω a` (docs/actuators.md#conventions).

use nalgebra::{Matrix3, Vector3};

use super::allocation::{bounded_least_squares, Actuators, AxisMask};
use crate::{Body, Error, Joint, JointKind, JointLimits, Model, Name, Result, MAX_JOINTS};

/// Largest number of reaction wheels of a [`WheelSet`].
pub const MAX_WHEELS: usize = 8;

/// Mass of each rotor body, as a fraction of the base mass: moved from the base to the rotor
/// at the base CoM, where it changes no motion (a moving body needs a mass > 0).
pub const ROTOR_MASS_FRACTION: f64 = 1e-6;

/// One reaction wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReactionWheel {
    /// Spin axis, unit vector in base axes.
    pub axis_b: Vector3<f64>,
    /// Rotor inertia about the spin axis (kg m²), > 0.
    pub inertia_kgm2: f64,
    /// Largest motor torque (N m), > 0.
    pub max_torque_nm: f64,
    /// Largest speed relative to the base (rad/s), > 0.
    pub max_speed_radps: f64,
    /// Viscous friction coefficient (N m s/rad), ≥ 0: friction torque `c_v Ω`.
    pub viscous_friction_nms: f64,
    /// Coulomb friction (N m), ≥ 0: friction torque `c_c sign(Ω)`.
    pub coulomb_friction_nm: f64,
}

impl ReactionWheel {
    /// A wheel without friction.
    pub fn new(axis_b: Vector3<f64>, inertia_kgm2: f64, max_torque_nm: f64, max_speed_radps: f64) -> Self {
        Self {
            axis_b,
            inertia_kgm2,
            max_torque_nm,
            max_speed_radps,
            viscous_friction_nms: 0.0,
            coulomb_friction_nm: 0.0,
        }
    }

    /// Checks every key of wheel `index`.
    pub fn validate(&self, index: usize) -> Result<()> {
        let bad = |key, reason| Err(Error::InvalidWheel { index, key, reason });
        let norm = self.axis_b.norm();
        if !(norm.is_finite() && (norm - 1.0).abs() <= super::thruster::DIRECTION_NORM_TOLERANCE) {
            return bad("axis", "a unit vector (norm 1 within 1e-6)");
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        if !positive(self.inertia_kgm2) {
            return bad("inertia", "finite and > 0 (kg m^2)");
        }
        if !positive(self.max_torque_nm) {
            return bad("max_torque", "finite and > 0 (N m)");
        }
        if !positive(self.max_speed_radps) {
            return bad("max_speed", "finite and > 0 (rad/s)");
        }
        if !non_negative(self.viscous_friction_nms) {
            return bad("viscous_friction", "finite and >= 0 (N m s/rad)");
        }
        if !non_negative(self.coulomb_friction_nm) {
            return bad("coulomb_friction", "finite and >= 0 (N m)");
        }
        Ok(())
    }

    /// Friction torque opposing the spin (N m) at speed `speed_radps`: `c_v Ω + c_c sign(Ω)`
    /// (zero at rest).
    pub fn friction_nm(&self, speed_radps: f64) -> f64 {
        let sign = if speed_radps > 0.0 {
            1.0
        } else if speed_radps < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.viscous_friction_nms * speed_radps + self.coulomb_friction_nm * sign
    }

    /// The motor torque (N m) the wheel applies for `command_nm` at speed `speed_radps`:
    /// within `±max_torque`, and none that would drive `|Ω|` beyond `max_speed` once there.
    /// Also returns whether a limit cut the command.
    pub fn motor_torque_nm(&self, command_nm: f64, speed_radps: f64) -> (f64, bool) {
        let mut u = command_nm.clamp(-self.max_torque_nm, self.max_torque_nm);
        let mut limited = u != command_nm;
        if speed_radps.abs() >= self.max_speed_radps && u * speed_radps > 0.0 {
            (u, limited) = (0.0, true);
        }
        (u, limited)
    }

    /// The rotor's inertia about its CoM (base axes): `J a aᵀ + J/2 (I − a aᵀ)`.
    fn rotor_inertia_b(&self) -> Matrix3<f64> {
        let a = self.axis_b.normalize();
        let aat = a * a.transpose();
        aat * self.inertia_kgm2 + (Matrix3::identity() - aat) * (0.5 * self.inertia_kgm2)
    }
}

/// The reaction wheels of a model, and which of its joints they are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSet {
    wheels: [ReactionWheel; MAX_WHEELS],
    len: usize,
    first_joint: usize,
}

impl WheelSet {
    /// The wheels, in order.
    pub fn wheels(&self) -> &[ReactionWheel] {
        &self.wheels[..self.len]
    }

    /// Number of wheels.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no wheel.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Index (among the model's joints) of wheel `k`'s joint: the wheels are the last joints.
    pub fn joint(&self, k: usize) -> usize {
        self.first_joint + k
    }

    /// Index in `v` (public layout) of wheel 0's speed; wheel `k` is at this plus `k`.
    pub fn velocity_index(&self) -> usize {
        6 + self.first_joint
    }

    /// Wheel speeds relative to the base (rad/s), from `v` (public layout, nv entries).
    pub fn speeds_radps<'v>(&self, v: &'v [f64]) -> Result<&'v [f64]> {
        let i = self.velocity_index();
        v.get(i..i + self.len).ok_or(Error::WrongLength { what: "v", expected: i + self.len, got: v.len() })
    }

    /// The wheels' angular momentum relative to the base, `h_w = Σ J Ω a` (N m s, base axes),
    /// from `v`.
    pub fn momentum_b(&self, v: &[f64]) -> Result<Vector3<f64>> {
        let speeds = self.speeds_radps(v)?;
        Ok(self.wheels().iter().zip(speeds).map(|(w, &s)| w.axis_b * (w.inertia_kgm2 * s)).sum())
    }

    /// Writes each wheel's joint effort into `tau` (public layout): the motor torque for
    /// `command_nm` (one per wheel, N m) within the wheel's limits at the speeds of `v`, less
    /// its friction. Returns whether a limit cut a command.
    pub fn apply(&self, v: &[f64], command_nm: &[f64], tau: &mut [f64]) -> Result<bool> {
        if command_nm.len() != self.len {
            return Err(Error::WrongLength { what: "wheel command", expected: self.len, got: command_nm.len() });
        }
        if let Some(index) = command_nm.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { what: "wheel command", index });
        }
        let speeds = self.speeds_radps(v)?;
        let i = self.velocity_index();
        let got = tau.len();
        let out =
            tau.get_mut(i..i + self.len).ok_or(Error::WrongLength { what: "tau", expected: i + self.len, got })?;
        let mut limited = false;
        for (((x, w), &u), &s) in out.iter_mut().zip(self.wheels()).zip(command_nm).zip(speeds) {
            let (torque, cut) = w.motor_torque_nm(u, s);
            limited |= cut;
            *x = torque - w.friction_nm(s);
        }
        Ok(limited)
    }
}

/// The wheels' answer to a commanded base moment ([`WheelSet::allocate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelAllocation {
    /// Motor torque command of each wheel (N m), first `n` entries.
    pub command_nm: [f64; MAX_WHEELS],
    /// Their reaction on the base, `−Σ u a` (N m, base axes).
    pub moment_b: Vector3<f64>,
    /// Whether the limits kept the wheels from the moment asked for (beyond 10⁻⁶ relative).
    pub limited: bool,
}

impl WheelSet {
    /// The motor torques whose reaction on the base `−Σ u_k a_k` best matches `moment_b` (N m,
    /// base axes): the bounded least squares of docs/actuators.md#allocation, each `u_k` within
    /// `±max_torque` and, for a wheel at its speed limit in `v`, of the sign that slows it.
    pub fn allocate(&self, v: &[f64], moment_b: &Vector3<f64>) -> Result<WheelAllocation> {
        let speeds = self.speeds_radps(v)?;
        let mut actuators = Actuators {
            columns: [[0.0; 6]; super::MAX_THRUSTERS],
            lower: [0.0; super::MAX_THRUSTERS],
            upper: [0.0; super::MAX_THRUSTERS],
            len: self.len,
        };
        for (k, (w, &speed)) in self.wheels().iter().zip(speeds).enumerate() {
            let a = w.axis_b.normalize();
            actuators.columns[k] = [0.0, 0.0, 0.0, -a.x, -a.y, -a.z];
            actuators.lower[k] = if speed <= -w.max_speed_radps { 0.0 } else { -w.max_torque_nm };
            actuators.upper[k] = if speed >= w.max_speed_radps { 0.0 } else { w.max_torque_nm };
        }
        let target = [0.0, 0.0, 0.0, moment_b.x, moment_b.y, moment_b.z];
        let solution = bounded_least_squares(&actuators, &target, AxisMask::MOMENT)?;
        let mut out = WheelAllocation { command_nm: [0.0; MAX_WHEELS], moment_b: Vector3::zeros(), limited: false };
        out.command_nm[..self.len].copy_from_slice(&solution.thrust_n[..self.len]);
        out.moment_b = Vector3::new(solution.wrench_b[3], solution.wrench_b[4], solution.wrench_b[5]);
        out.limited = (out.moment_b - moment_b).norm() > 1e-6 * (1.0 + moment_b.norm());
        Ok(out)
    }
}

/// Adds `wheels` (each validated) to `model` as its last joints: revolute joints of the base
/// along each axis, at the base CoM, with their rotors' mass properties moved out of the base
/// (see the module docs). The base without the rotors must keep a physical inertia.
pub fn add_reaction_wheels(model: &mut Model, wheels: &[ReactionWheel]) -> Result<WheelSet> {
    if wheels.len() > MAX_WHEELS {
        return Err(Error::CapacityExceeded { what: "reaction wheels", max: MAX_WHEELS });
    }
    if model.n_joints() + wheels.len() > MAX_JOINTS {
        return Err(Error::CapacityExceeded { what: "joints", max: MAX_JOINTS });
    }
    for (k, w) in wheels.iter().enumerate() {
        w.validate(k)?;
    }
    let base = model.bodies()[0];
    let rotor_mass = ROTOR_MASS_FRACTION * base.mass();
    let removed: Matrix3<f64> = wheels.iter().map(ReactionWheel::rotor_inertia_b).sum();
    let base_name = model.body_names()[0];
    let base_mass = base.mass() - rotor_mass * wheels.len() as f64;
    let reduced = Body::new(&base_name, base_mass, base.com(), base.inertia_com() - removed).map_err(|_| {
        Error::InvalidWheel {
            index: 0,
            key: "inertia",
            reason: "small enough that the base without the rotors keeps a physical inertia",
        }
    })?;
    let first_joint = model.n_joints();
    // Built on a copy: a failure leaves `model` as it was.
    let mut staged = model.clone();
    staged.set_body(0, reduced)?;
    for (k, w) in wheels.iter().enumerate() {
        let body_name = numbered(k, "_rotor")?;
        let rotor = Body::new(&body_name, rotor_mass, Vector3::zeros(), w.rotor_inertia_b())?;
        let joint = Joint {
            kind: JointKind::Revolute,
            parent: 0,
            placement: crate::spatial::Se3::new(Matrix3::identity(), base.com()),
            axis: w.axis_b.normalize(),
            limits: JointLimits { velocity: w.max_speed_radps, effort: w.max_torque_nm, ..JointLimits::UNBOUNDED },
            damping: w.viscous_friction_nms,
        };
        staged.add_joint(numbered(k, "")?.as_str(), joint, body_name.as_str(), rotor)?;
    }
    *model = staged;
    let mut all = [ReactionWheel::new(Vector3::z(), 1.0, 1.0, 1.0); MAX_WHEELS];
    all[..wheels.len()].copy_from_slice(wheels);
    Ok(WheelSet { wheels: all, len: wheels.len(), first_joint })
}

/// `reaction_wheel_{k}{suffix}` (k < [`MAX_WHEELS`] < 10, `suffix` at most 8 bytes).
fn numbered(k: usize, suffix: &str) -> Result<Name> {
    const PREFIX: &[u8] = b"reaction_wheel_";
    let mut buffer = [0u8; 24];
    let n = PREFIX.len();
    let end = n + 1 + suffix.len();
    let slot = buffer.get_mut(n + 1..end).ok_or(Error::NameTooLong { len: end })?;
    slot.copy_from_slice(suffix.as_bytes());
    buffer[..n].copy_from_slice(PREFIX);
    buffer[n] = b'0' + (k % 10) as u8;
    let text = core::str::from_utf8(&buffer[..end]).map_err(|_| Error::NameTooLong { len: end })?;
    Ok(Name::new(text)?)
}
