//! The simulator: a robot, an optional orbital environment, a clock and the RK4 integrator of
//! cfsr-core, with recording and stop conditions (docs/model.md#integrators).

mod clock;

pub use clock::Clock;

use crate::core::{
    actuation::{rk4_pulsed_period, PulseTrain, ThrusterLayout},
    config::check_vector,
    dynamics::{kinetic_energy, momentum},
    integrate::{dopri5_advance, rk4_step_sharing, ForceProvider, StageForces, Tolerances},
    kinematics::center_of_mass,
    kinematics::forward_kinematics,
    orbit::Environment,
    Data, Error, Model,
};

/// What a control law writes: `tau(t, q, v)` in the public layout.
pub type Control<'a> = dyn FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), Error> + 'a;

/// A control law `tau(t, q, v)` that may hand the integrator stage the environment's action
/// at the stage state (returns `true` when it wrote it into the [`StageForces`]; see
/// [`rk4_step_sharing`]).
pub type SharingControl<'a> = dyn FnMut(f64, &[f64], &[f64], &mut [f64], &mut StageForces) -> Result<bool, Error> + 'a;

/// How each `dt` is integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// One fixed RK4 step (docs/model.md#integrators).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) sub-steps with error control, for long coasts.
    Dopri5(Tolerances),
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The requested duration elapsed.
    Duration,
    /// The state became non-finite.
    NonFinite,
    /// The base origin came within the stop distance of the reference origin (the target).
    TargetDistance,
}

impl Stop {
    /// `"duration"`, `"non_finite"` or `"target_distance"` (the name the bindings report).
    pub fn name(self) -> &'static str {
        match self {
            Stop::Duration => "duration",
            Stop::NonFinite => "non_finite",
            Stop::TargetDistance => "target_distance",
        }
    }
}

/// Samples of a run, one entry per recorded step (reference-frame quantities).
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// Time (s).
    pub t: Vec<f64>,
    /// Configuration (nq each).
    pub q: Vec<Vec<f64>>,
    /// Velocity (nv each).
    pub v: Vec<Vec<f64>>,
    /// System centre of mass in the reference frame (m).
    pub com: Vec<[f64; 3]>,
    /// Spatial momentum relative to the reference frame: linear (kg m/s) then angular about
    /// the reference origin (kg m²/s), reference axes.
    pub momentum: Vec<[f64; 6]>,
    /// Kinetic energy relative to the reference frame (J).
    pub kinetic_energy: Vec<f64>,
    /// Generalized force the control law applies at the sample (public layout: base force
    /// and moment about the base origin in base axes, joint efforts).
    pub tau: Vec<Vec<f64>>,
    /// Inertial (ECI) position of the base origin (m); only with an environment.
    pub base_position_eci: Vec<[f64; 3]>,
    /// Inertial (ECI) velocity of the base origin (m/s); only with an environment.
    pub base_velocity_eci: Vec<[f64; 3]>,
    /// Inertial (ECI) position of the target (m); only with an environment.
    pub target_position_eci: Vec<[f64; 3]>,
    /// Each environment model's resultant wrench per sample, indexed by
    /// [`Disturbance`](crate::core::orbit::Disturbance): force (N) then moment about the
    /// system CoM (N m), LVLH components; only with an environment.
    pub disturbances: Vec<[[f64; 6]; 5]>,
    /// The Jacobi integral (J) where it is defined (see
    /// [`Environment::jacobi_integral`]); empty otherwise.
    pub jacobi_integral: Vec<f64>,
}

/// A deterministic fixed-step simulation of one robot.
pub struct Simulator {
    model: Model,
    data: Box<Data>,
    environment: Option<Environment>,
    clock: Clock,
    integrator: Integrator,
    /// Last adaptive sub-step (s), the first guess of the next one.
    adaptive_step: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    q_next: Vec<f64>,
    v_next: Vec<f64>,
    /// Stop when the base origin is closer than this to the reference origin (m).
    pub stop_distance: Option<f64>,
}

impl Simulator {
    /// A simulator at the neutral configuration, at rest, t = 0. `environment: None` is an
    /// inertial reference frame without orbit (free space). `dt` in s.
    pub fn new(model: Model, environment: Option<Environment>, dt: f64) -> Result<Self, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::NonFinite { what: "dt", index: 0 });
        }
        let mut q = vec![0.0; model.nq()];
        crate::core::config::neutral(&model, &mut q)?;
        let v = vec![0.0; model.nv()];
        Ok(Self {
            data: Box::new(Data::new()),
            environment,
            clock: Clock::new(0.0, dt),
            integrator: Integrator::Rk4,
            adaptive_step: dt,
            q_next: q.clone(),
            v_next: v.clone(),
            q,
            v,
            model,
            stop_distance: None,
        })
    }

    /// Sets the state (validated) and the time: step 0 of the clock is `t`.
    pub fn reset(&mut self, q: &[f64], v: &[f64], t: f64) -> Result<(), Error> {
        check_vector("t", &[t], 1)?;
        self.restore(q, v, Clock::new(t, self.clock.dt()))
    }

    /// Sets the state (validated) and the clock (its step becomes the simulator's `dt`): e.g.
    /// a state the caller integrated over this step, with `self.clock().next()`, or the state
    /// and clock of another simulator.
    pub fn restore(&mut self, q: &[f64], v: &[f64], clock: Clock) -> Result<(), Error> {
        crate::core::config::base_placement(&self.model, q)?;
        check_vector("v", v, self.model.nv())?;
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        self.clock = clock;
        Ok(())
    }

    /// Chooses the integrator (RK4 by default).
    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.integrator = integrator;
    }

    /// The integrator in use.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Advances by `dt` under `control` (evaluated at the stage times): one RK4 step, or
    /// adaptive DP5(4) sub-steps meeting the tolerances.
    pub fn step(&mut self, control: &mut Control<'_>) -> Result<(), Error> {
        self.step_sharing(&mut |t, q, v, tau, _| control(t, q, v, tau).map(|()| false))
    }

    /// [`Simulator::step`] under a law that may hand each RK4 stage the environment's action it
    /// evaluated at the stage state ([`rk4_step_sharing`]; the adaptive integrator evaluates
    /// its own).
    pub fn step_sharing(&mut self, control: &mut SharingControl<'_>) -> Result<(), Error> {
        let env = self.environment.as_ref().map(|e| e as &dyn ForceProvider);
        if let Integrator::Dopri5(tolerances) = self.integrator {
            // Integrate a copy in place, so a failed step leaves the state unchanged.
            self.q_next.copy_from_slice(&self.q);
            self.v_next.copy_from_slice(&self.v);
            let stats = dopri5_advance(
                &self.model,
                &mut self.data,
                env,
                self.clock.t(),
                self.clock.next().t(),
                &mut self.q_next,
                &mut self.v_next,
                |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
                    control(t, q, v, tau, &mut StageForces::default()).map(|_| ())
                },
                tolerances,
                self.adaptive_step,
                1_000_000,
            );
            self.adaptive_step = stats?.last_step;
            self.commit_step();
            return Ok(());
        }
        rk4_step_sharing(
            &self.model,
            &mut self.data,
            env,
            self.clock.t(),
            self.clock.dt(),
            &self.q,
            &self.v,
            |t: f64, q: &[f64], v: &[f64], tau: &mut [f64], forces: &mut StageForces| control(t, q, v, tau, forces),
            &mut self.q_next,
            &mut self.v_next,
        )?;
        self.commit_step();
        Ok(())
    }

    /// Advances by `dt` with the thrusters of `layout` firing as `train` says (period `dt`,
    /// from the start of the step) on top of `control`: the step is split at the switch-off
    /// times and each piece is one RK4 step (docs/actuators.md#integration), whatever the
    /// integrator chosen.
    pub fn step_pulsed(
        &mut self,
        (layout, train): (&ThrusterLayout, &PulseTrain),
        control: &mut Control<'_>,
    ) -> Result<(), Error> {
        let env = self.environment.as_ref().map(|e| e as &dyn ForceProvider);
        rk4_pulsed_period(
            &self.model,
            &mut self.data,
            env,
            (layout, train),
            self.clock.t(),
            (&self.q, &self.v),
            |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| control(t, q, v, tau),
            (&mut self.q_next, &mut self.v_next),
        )?;
        self.commit_step();
        Ok(())
    }

    /// Accepts the integrated state and moves the clock (and a perturbed target's checkpoint).
    fn commit_step(&mut self) {
        std::mem::swap(&mut self.q, &mut self.q_next);
        std::mem::swap(&mut self.v, &mut self.v_next);
        self.clock = self.clock.next();
        if let Some(env) = &mut self.environment {
            env.advance_target(self.clock.t());
        }
    }

    /// Runs for `duration` s (rounded to whole steps), recording every `record_every` steps
    /// (and the initial state). Stops early on a non-finite state or the stop distance.
    pub fn run(
        &mut self,
        duration: f64,
        control: &mut Control<'_>,
        record_every: usize,
    ) -> Result<(Recording, Stop), Error> {
        let steps = (duration / self.clock.dt()).round() as usize;
        let every = record_every.max(1);
        let mut rec = Recording::default();
        self.record(&mut rec, control)?;
        for k in 1..=steps {
            self.step(control)?;
            if self.q.iter().chain(&self.v).any(|x| !x.is_finite()) {
                return Ok((rec, Stop::NonFinite));
            }
            if k % every == 0 || k == steps {
                self.record(&mut rec, control)?;
            }
            if let Some(d) = self.stop_distance {
                if (self.q[0] * self.q[0] + self.q[1] * self.q[1] + self.q[2] * self.q[2]).sqrt() < d {
                    return Ok((rec, Stop::TargetDistance));
                }
            }
        }
        Ok((rec, Stop::Duration))
    }

    fn record(&mut self, rec: &mut Recording, control: &mut Control<'_>) -> Result<(), Error> {
        let mut tau = vec![0.0; self.model.nv()];
        let t = self.clock.t();
        control(t, &self.q, &self.v, &mut tau)?;
        rec.tau.push(tau);
        if let Some(env) = &self.environment {
            let base = crate::core::config::base_placement(&self.model, &self.q)?;
            let p_dot = base.rotation * nalgebra::Vector3::new(self.v[0], self.v[1], self.v[2]);
            let target = env.target_state(t);
            let (r, v) = target.to_inertial(&base.translation, &p_dot);
            rec.base_position_eci.push(r.into());
            rec.base_velocity_eci.push(v.into());
            rec.target_position_eci.push(target.position_eci.into());
            forward_kinematics(&self.model, &mut self.data, &self.q)?;
            let d = env.disturbances(&self.model, &self.data, t, &self.v)?;
            rec.disturbances.push(core::array::from_fn(|k| {
                let (f, m) = (d.force_t[k], d.torque_about_com_t[k]);
                [f.x, f.y, f.z, m.x, m.y, m.z]
            }));
            if let Some(j) = env.jacobi_integral(&self.model, &mut self.data, &self.q, &self.v)? {
                rec.jacobi_integral.push(j);
            }
        }
        let com = center_of_mass(&self.model, &mut self.data, &self.q)?;
        let h = momentum(&self.model, &mut self.data, &self.q, &self.v)?;
        let e = kinetic_energy(&self.model, &mut self.data, &self.q, &self.v)?;
        rec.t.push(t);
        rec.q.push(self.q.clone());
        rec.v.push(self.v.clone());
        rec.com.push(com.into());
        rec.momentum.push([h.linear.x, h.linear.y, h.linear.z, h.angular.x, h.angular.y, h.angular.z]);
        rec.kinetic_energy.push(e);
        Ok(())
    }

    /// Current time (s): `t0 + k · dt` at step `k` since the last reset ([`Clock`]).
    pub fn t(&self) -> f64 {
        self.clock.t()
    }
    /// The clock.
    pub fn clock(&self) -> Clock {
        self.clock
    }
    /// Current configuration.
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    /// Current velocity.
    pub fn v(&self) -> &[f64] {
        &self.v
    }
    /// Step size (s).
    pub fn dt(&self) -> f64 {
        self.clock.dt()
    }
    /// The simulated robot.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The environment, if any.
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }
}
