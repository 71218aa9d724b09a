use nalgebra::{Matrix3, Vector3};

use super::{
    gravity::RelativeGravityField, gravity_gradient_torque, j2_acceleration, Drag, SolarRadiation, TargetOrbit,
    TargetState,
};
use crate::{
    dynamics::{kinetic_energy, ExternalForces, RootMotion},
    integrate::ForceProvider,
    Data, Error, Model, Result,
};

/// Which differential-gravity model acts on every body (docs/model.md#differential-gravity).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RelativeGravity {
    /// None: only the fictitious forces of the rotating frame (the paper's model, docs/paper-differences.md#differential-gravity).
    Off,
    /// Linearised, Clohessy–Wiltshire consistent; gravity gradient in its linear form
    /// `3n² x̂ × (I x̂)`.
    Linear,
    /// Exact two-body difference (Battin's cancellation-free form); exact gravity gradient.
    Nonlinear,
}

impl RelativeGravity {
    /// Every model, in the order of [`RelativeGravity::NAMES`].
    pub const ALL: [RelativeGravity; 3] = [RelativeGravity::Nonlinear, RelativeGravity::Linear, RelativeGravity::Off];
    /// The accepted names: `"nonlinear"`, `"linear"`, `"off"`.
    pub const NAMES: [&'static str; 3] = ["nonlinear", "linear", "off"];

    /// Snake-case name, as accepted by [`str::parse`] and used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            RelativeGravity::Nonlinear => "nonlinear",
            RelativeGravity::Linear => "linear",
            RelativeGravity::Off => "off",
        }
    }
}

crate::named_variants!(RelativeGravity, "relative gravity model");

/// The environment models whose wrenches are reported one by one (index into
/// [`Disturbances`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Disturbance {
    /// Differential point-mass gravity (docs/model.md#differential-gravity).
    RelativeGravity = 0,
    /// Gravity-gradient torques (docs/model.md#gravity-gradient).
    GravityGradient = 1,
    /// J2 difference between each body and the target (docs/model.md#j2).
    J2 = 2,
    /// Chaser drag minus the target's drag acceleration on every body (docs/model.md#drag).
    Drag = 3,
    /// Chaser SRP minus the target's SRP acceleration on every body (docs/model.md#srp).
    SolarRadiation = 4,
}

impl Disturbance {
    /// Every model, in index order.
    pub const ALL: [Disturbance; 5] = [
        Disturbance::RelativeGravity,
        Disturbance::GravityGradient,
        Disturbance::J2,
        Disturbance::Drag,
        Disturbance::SolarRadiation,
    ];

    /// The accepted names, in index order.
    pub const NAMES: [&'static str; 5] = ["relative_gravity", "gravity_gradient", "j2", "drag", "srp"];

    /// Snake-case name, as used in recordings and logs.
    pub fn name(self) -> &'static str {
        match self {
            Disturbance::RelativeGravity => "relative_gravity",
            Disturbance::GravityGradient => "gravity_gradient",
            Disturbance::J2 => "j2",
            Disturbance::Drag => "drag",
            Disturbance::SolarRadiation => "srp",
        }
    }
}

crate::named_variants!(Disturbance, "disturbance model");

/// Resultant of each disturbance model over all bodies: force (N) and moment about the
/// system centre of mass (N m), both in LVLH (T) components; indexed by [`Disturbance`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disturbances {
    /// Resultant force per model (N, T components).
    pub force_t: [Vector3<f64>; 5],
    /// Resultant moment about the system CoM per model (N m, T components).
    pub torque_about_com_t: [Vector3<f64>; 5],
}

/// Inertial state of the target at one time (propagation checkpoint).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Checkpoint {
    t: f64,
    position_eci: Vector3<f64>,
    velocity_eci: Vector3<f64>,
}

/// The orbital environment of a robot working relative to a target: the reference frame `q`
/// lives in is the target's Hill LVLH frame, rotating with the orbit (docs/model.md#orbital-environment).
///
/// The target moves on its Keplerian orbit unless it is perturbed (J2, or its own drag or
/// SRP): then its state is integrated numerically (RK4, steps of at most
/// [`Environment::target_max_step`]) from a checkpoint that [`Environment::advance_target`]
/// moves forward; the LVLH rates follow docs/model.md#lvlh-rate with the perturbed acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    orbit: TargetOrbit,
    relative_gravity: RelativeGravity,
    gravity_gradient: bool,
    j2: bool,
    drag: Option<Drag>,
    srp: Option<SolarRadiation>,
    target_max_step: f64,
    checkpoint: Checkpoint,
}

/// Per-call quantities shared by all bodies.
struct Context {
    target: TargetState,
    mu: f64,
    /// `R_t` in T components: `[r, 0, 0]`.
    r_t_t: Vector3<f64>,
    /// The differential-gravity field about `R_t` (T components); `None` when it is off.
    relative_gravity: Option<RelativeGravityField>,
    /// `C_TI`.
    eci_to_lvlh: Matrix3<f64>,
    /// J2 acceleration of the target, ECI.
    a_j2_target_eci: Vector3<f64>,
    /// Target drag and SRP accelerations, T components.
    a_drag_target_t: Vector3<f64>,
    a_srp_target_t: Vector3<f64>,
    /// Chaser drag and SRP forces on the base (T components) and their point (T).
    drag_force_t: Vector3<f64>,
    srp_force_t: Vector3<f64>,
    drag_point_t: Vector3<f64>,
    srp_point_t: Vector3<f64>,
}

impl Environment {
    /// An environment on `orbit` with the given gravity models; J2, drag and SRP off.
    pub fn new(orbit: TargetOrbit, relative_gravity: RelativeGravity, gravity_gradient: bool) -> Self {
        let epoch = orbit.state(0.0);
        Self {
            orbit,
            relative_gravity,
            gravity_gradient,
            j2: false,
            drag: None,
            srp: None,
            target_max_step: 1.0,
            checkpoint: Checkpoint { t: 0.0, position_eci: epoch.position_eci, velocity_eci: epoch.velocity_eci },
        }
    }

    /// Switches the J2 difference on every body (and J2 in the target's propagation).
    pub fn with_j2(mut self, j2: bool) -> Self {
        self.j2 = j2;
        self
    }

    /// Sets the drag model (validated).
    pub fn with_drag(mut self, drag: Option<Drag>) -> Result<Self> {
        self.drag = drag.map(Drag::validated).transpose()?;
        Ok(self)
    }

    /// Sets the solar-radiation-pressure model (validated; the Sun direction is normalised).
    pub fn with_srp(mut self, srp: Option<SolarRadiation>) -> Result<Self> {
        self.srp = srp.map(SolarRadiation::validated).transpose()?;
        Ok(self)
    }

    /// Sets the largest RK4 step (s, > 0) of the perturbed target's propagation (default 1 s).
    pub fn with_target_max_step(mut self, h: f64) -> Result<Self> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidEnvironment { what: "target propagation step", index: 0 });
        }
        self.target_max_step = h;
        Ok(self)
    }

    /// The target's orbit at epoch (osculating elements when the target is perturbed).
    pub fn orbit(&self) -> &TargetOrbit {
        &self.orbit
    }
    /// The differential-gravity model.
    pub fn relative_gravity(&self) -> RelativeGravity {
        self.relative_gravity
    }
    /// Whether gravity-gradient torques act.
    pub fn gravity_gradient(&self) -> bool {
        self.gravity_gradient
    }
    /// Whether J2 acts.
    pub fn j2(&self) -> bool {
        self.j2
    }
    /// The drag model, if any.
    pub fn drag(&self) -> Option<&Drag> {
        self.drag.as_ref()
    }
    /// The SRP model, if any.
    pub fn srp(&self) -> Option<&SolarRadiation> {
        self.srp.as_ref()
    }
    /// Largest RK4 step of the perturbed target's propagation (s).
    pub fn target_max_step(&self) -> f64 {
        self.target_max_step
    }

    /// Whether the target leaves its Keplerian orbit (J2, target drag or target SRP).
    pub fn target_is_perturbed(&self) -> bool {
        self.j2
            || self.drag.is_some_and(|d| d.target_ballistic_coefficient > 0.0)
            || self.srp.is_some_and(|s| s.target_area_to_mass > 0.0)
    }

    /// The target's acceleration other than central gravity at `(r, v)` (ECI, SI).
    pub fn target_perturbing_acceleration(&self, r_eci: &Vector3<f64>, v_eci: &Vector3<f64>) -> Vector3<f64> {
        let mut a = Vector3::zeros();
        if self.j2 {
            a += j2_acceleration(r_eci);
        }
        if let Some(drag) = &self.drag {
            a += drag.specific_force(r_eci, v_eci) * drag.target_ballistic_coefficient;
        }
        if let Some(srp) = &self.srp {
            a += srp.specific_force(r_eci) * srp.target_area_to_mass;
        }
        a
    }

    fn target_acceleration(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        r * (-self.orbit.mu() / (r.norm_squared() * r.norm())) + self.target_perturbing_acceleration(r, v)
    }

    /// Propagates the checkpoint to `t` in equal RK4 steps no longer than the maximum step.
    fn propagate(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let Checkpoint { t: t0, position_eci: mut r, velocity_eci: mut v } = self.checkpoint;
        let span = t - t0;
        let steps = libm::ceil(span.abs() / self.target_max_step).min(1e9) as u64;
        let h = if steps == 0 { 0.0 } else { span / steps as f64 };
        for _ in 0..steps {
            let a1 = self.target_acceleration(&r, &v);
            let (r2, v2) = (r + v * (h / 2.0), v + a1 * (h / 2.0));
            let a2 = self.target_acceleration(&r2, &v2);
            let (r3, v3) = (r + v2 * (h / 2.0), v + a2 * (h / 2.0));
            let a3 = self.target_acceleration(&r3, &v3);
            let (r4, v4) = (r + v3 * h, v + a3 * h);
            let a4 = self.target_acceleration(&r4, &v4);
            r += (v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
            v += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
        }
        (r, v)
    }

    /// The target state and its LVLH frame at time `t` (s after epoch).
    pub fn target_state(&self, t: f64) -> TargetState {
        if !self.target_is_perturbed() {
            return self.orbit.state(t);
        }
        let (r, v) = self.propagate(t);
        let a_p = self.target_perturbing_acceleration(&r, &v);
        let a = r * (-self.orbit.mu() / (r.norm_squared() * r.norm())) + a_p;
        // Rate of a_p along the trajectory by a central difference over ±δ (δ = 1 s keeps the
        // truncation error ~(nδ)² ≈ 1e-6 relative in LEO on a term of ~1e-12 rad/s²).
        let delta = 1.0;
        let forward = self.target_perturbing_acceleration(&(r + v * delta), &(v + a * delta));
        let backward = self.target_perturbing_acceleration(&(r - v * delta), &(v - a * delta));
        TargetState::from_inertial(&r, &v, &a, &a_p, &((forward - backward) / (2.0 * delta)))
    }

    /// Moves the perturbed target's propagation checkpoint to `t` (the simulator does this at
    /// every step boundary, so stages only propagate within one step). No effect on a
    /// Keplerian target.
    pub fn advance_target(&mut self, t: f64) {
        if self.target_is_perturbed() && t.is_finite() {
            let (position_eci, velocity_eci) = self.propagate(t);
            self.checkpoint = Checkpoint { t, position_eci, velocity_eci };
        }
    }

    fn context(&self, data: &Data, t: f64, v: &[f64]) -> Result<Context> {
        let target = self.target_state(t);
        let eci_to_lvlh = target.lvlh_to_eci.transpose();
        let base = &data.placements[0];
        let mut ctx = Context {
            mu: self.orbit.mu(),
            r_t_t: Vector3::new(target.radius, 0.0, 0.0),
            relative_gravity: None,
            eci_to_lvlh,
            a_j2_target_eci: if self.j2 { j2_acceleration(&target.position_eci) } else { Vector3::zeros() },
            a_drag_target_t: Vector3::zeros(),
            a_srp_target_t: Vector3::zeros(),
            drag_force_t: Vector3::zeros(),
            srp_force_t: Vector3::zeros(),
            drag_point_t: Vector3::zeros(),
            srp_point_t: Vector3::zeros(),
            target,
        };
        ctx.relative_gravity = match self.relative_gravity {
            RelativeGravity::Off => None,
            RelativeGravity::Linear => Some(RelativeGravityField::linear(ctx.mu, &ctx.r_t_t)),
            RelativeGravity::Nonlinear => Some(RelativeGravityField::nonlinear(ctx.mu, &ctx.r_t_t)),
        };
        let target = &ctx.target;
        if let Some(drag) = &self.drag {
            if v.len() < 6 {
                return Err(Error::WrongLength { what: "v", expected: 6, got: v.len() });
            }
            let a_t =
                drag.specific_force(&target.position_eci, &target.velocity_eci) * drag.target_ballistic_coefficient;
            ctx.a_drag_target_t = eci_to_lvlh * a_t;
            // The centre of pressure's LVLH velocity ṗ = R_TB (v_B + ω_B × s_cp), then
            // V = V_t + C_IT (ṗ + Ω × p) (docs/model.md#state-layout).
            let cop = &drag.center_of_pressure_b;
            let (v_b, w_b) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
            ctx.drag_point_t = base.act_point(cop);
            let p_dot = base.rotation * (v_b + w_b.cross(cop));
            let (r, v) = target.to_inertial(&ctx.drag_point_t, &p_dot);
            ctx.drag_force_t = eci_to_lvlh * drag.specific_force(&r, &v) * (drag.drag_coefficient * drag.area);
        }
        if let Some(srp) = &self.srp {
            ctx.a_srp_target_t = eci_to_lvlh * srp.specific_force(&target.position_eci) * srp.target_area_to_mass;
            ctx.srp_point_t = base.act_point(&srp.center_of_pressure_b);
            let r = target.position_eci + target.lvlh_to_eci * ctx.srp_point_t;
            ctx.srp_force_t = eci_to_lvlh * srp.specific_force(&r) * (srp.reflectivity * srp.area);
        }
        Ok(ctx)
    }

    /// Hands `add` each active model's force (N) at body `i`'s CoM `com` (m, T components) and
    /// moment (N m) about it, T components, in [`Disturbance`] index order.
    fn body_wrenches(
        &self,
        ctx: &Context,
        model: &Model,
        data: &Data,
        i: usize,
        com: &Vector3<f64>,
        mut add: impl FnMut(Disturbance, Vector3<f64>, Vector3<f64>),
    ) {
        let zero = Vector3::zeros();
        let body = &model.bodies()[i];
        let placement = &data.placements[i];
        let com = *com;
        let m = body.mass();
        if let Some(field) = &ctx.relative_gravity {
            add(Disturbance::RelativeGravity, field.at(&com) * m, zero);
        }
        if self.gravity_gradient {
            // In body axes, r × (R I Rᵀ r) = R (r_b × (I r_b)) with r_b = Rᵀ r: no 3×3 sandwich
            // (equal to rounding, ~1e-16 relative).
            let at = if self.relative_gravity == RelativeGravity::Linear { ctx.r_t_t } else { ctx.r_t_t + com };
            let at_b = placement.rotation.tr_mul(&at);
            let torque = placement.rotation * gravity_gradient_torque(ctx.mu, &at_b, &body.inertia_com());
            add(Disturbance::GravityGradient, zero, torque);
        }
        if self.j2 {
            let r_eci = ctx.target.position_eci + ctx.target.lvlh_to_eci * com;
            add(Disturbance::J2, ctx.eci_to_lvlh * (j2_acceleration(&r_eci) - ctx.a_j2_target_eci) * m, zero);
        }
        let on_base = |force: &Vector3<f64>, point: &Vector3<f64>| {
            if i == 0 {
                (*force, (point - com).cross(force))
            } else {
                (zero, zero)
            }
        };
        if self.drag.is_some() {
            let (f, tau) = on_base(&ctx.drag_force_t, &ctx.drag_point_t);
            add(Disturbance::Drag, f - ctx.a_drag_target_t * m, tau);
        }
        if self.srp.is_some() {
            let (f, tau) = on_base(&ctx.srp_force_t, &ctx.srp_point_t);
            add(Disturbance::SolarRadiation, f - ctx.a_srp_target_t * m, tau);
        }
    }

    /// Each model's resultant wrench on the robot (force, and moment about the system CoM; T
    /// components) at time `t` and velocity `v`. Uses `data.placements`: call after the
    /// forward kinematics.
    pub fn disturbances(&self, model: &Model, data: &Data, t: f64, v: &[f64]) -> Result<Disturbances> {
        let ctx = self.context(data, t, v)?;
        let mut total_mass = 0.0;
        let mut first_moment = Vector3::zeros();
        for (i, body) in model.bodies().iter().enumerate() {
            total_mass += body.mass();
            first_moment += data.placements[i].act_point(&body.com()) * body.mass();
        }
        let system_com = first_moment / total_mass;
        let mut out = Disturbances { force_t: [Vector3::zeros(); 5], torque_about_com_t: [Vector3::zeros(); 5] };
        for (i, body) in model.bodies().iter().enumerate() {
            let com = data.placements[i].act_point(&body.com());
            let arm = com - system_com;
            self.body_wrenches(&ctx, model, data, i, &com, |k, f, tau| {
                out.force_t[k as usize] += f;
                out.torque_about_com_t[k as usize] += tau + arm.cross(&f);
            });
        }
        Ok(out)
    }

    /// The Jacobi integral (J) where it exists — circular Keplerian target, linear relative
    /// gravity, no J2/drag/SRP (docs/verification.md#t7):
    /// `½ νᵀHν + Σ m_i n² (−3/2 x_i² + 1/2 z_i²) + [gravity gradient] Σ ½ n² (3 I_i,xx − I_i,zz)`,
    /// CoM coordinates and inertias in T components, velocities relative to T. `None` otherwise.
    pub fn jacobi_integral(&self, model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<Option<f64>> {
        let defined = self.orbit.elements().eccentricity == 0.0
            && self.relative_gravity == RelativeGravity::Linear
            && !self.j2
            && self.drag.is_none()
            && self.srp.is_none();
        if !defined {
            return Ok(None);
        }
        let n2 = self.orbit.mean_motion() * self.orbit.mean_motion();
        let mut jacobi = kinetic_energy(model, data, q, v)?;
        for (i, body) in model.bodies().iter().enumerate() {
            let placement = &data.placements[i];
            let c = placement.act_point(&body.com());
            jacobi += body.mass() * n2 * (-1.5 * c.x * c.x + 0.5 * c.z * c.z);
            if self.gravity_gradient {
                let inertia = placement.rotation * body.inertia_com() * placement.rotation.transpose();
                jacobi += 0.5 * n2 * (3.0 * inertia[(0, 0)] - inertia[(2, 2)]);
            }
        }
        Ok(Some(jacobi))
    }
}

impl ForceProvider for Environment {
    /// The motion of the LVLH frame at time `t` (`v_root = [Ω; 0]`, `a_root = [Ω̇; 0]`,
    /// docs/model.md#equations-of-motion) and the environmental force on every body, added to `fext` (body
    /// coordinates). Uses `data.placements`: call after the forward kinematics of the
    /// configuration.
    fn forces(&self, model: &Model, data: &Data, t: f64, v: &[f64], fext: &mut ExternalForces) -> Result<RootMotion> {
        let ctx = self.context(data, t, v)?;
        for (i, body) in model.bodies().iter().enumerate() {
            let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
            let com = data.placements[i].act_point(&body.com());
            self.body_wrenches(&ctx, model, data, i, &com, |_, f, tau| {
                force += f;
                torque += tau;
            });
            fext.add_in_reference_frame(model, data, i, &com, &force, &torque)?;
        }
        Ok(RootMotion::rotating(ctx.target.omega, ctx.target.omega_dot))
    }
}
