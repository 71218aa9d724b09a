//! The capture of a free target during a mission (docs/capture.md): the target body flown
//! beside the servicer, the gripper command against the capture envelope, the compliant grasp,
//! the rigidification into the servicer's model and the detumble bookkeeping.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;

use super::{Divergence, GraspFailure, Mission, MissionError, TargetDynamics};
use crate::core::{
    control::{Detumble, Limits, LoadLimit, Pd, TumblingTarget},
    integrate::ForceProvider,
    orbit::Environment,
    target::{
        assess_contact, coupled_rk4_step, rigidify, BodyState, CaptureEnvelope, ContactVerdict, Coupling, Grasp,
        GraspFixture, GraspSpring, GraspWrench, TargetBody,
    },
    Data, Error, Model, MAX_NQ, MAX_NV,
};
use crate::sim::{Clock, Simulator};

/// The servicer's control law `(t, q, v, tau)` during the compliant grasp.
pub(super) type ServicerLaw<'a> = dyn FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), Error> + 'a;

/// The run's stop poll at time `t` (s), called before every substep of the compliant grasp
/// ([`super::RunObserver::poll`]); an error stops the run with it.
pub(super) type StopPoll<'a> = dyn FnMut(f64) -> Result<(), MissionError> + 'a;

/// What the capture achieved (SI; rates in deg/s where the name says so).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct CaptureSummary {
    /// Whether the target ended fixed to the end effector.
    pub captured: bool,
    /// `captured`, `not_attempted` (no contact in the envelope), `refused_too_fast`,
    /// `refused_rotating_too_fast`, `slipped` or `compliant_at_end` (engaged, not yet rigid at
    /// the end); docs/capture.md#summary says which fields each one sets.
    pub capture_outcome: String,
    /// Time the grasp engaged (s); set exactly when it engaged.
    pub capture_time_s: Option<f64>,
    /// Relative speed at contact (m/s); set when a contact was engaged or refused.
    pub contact_speed_mps: Option<f64>,
    /// Peak grasp force (N); 0 unless the grasp engaged.
    pub peak_grasp_force_n: f64,
    /// Peak grasp torque (N m); 0 unless the grasp engaged.
    pub peak_grasp_torque_nm: f64,
    /// Time from rigidification until the stack rate fell below `capture.detumbled_rate` for
    /// good, staying below it to the end (s, whole steps, ≥ 0); set only once captured and
    /// while the final rate is below the threshold.
    pub detumble_time_s: Option<f64>,
    /// Angular rate of the stack (of the target before capture) relative to LVLH at the end (deg/s).
    pub final_stack_rate_deg_s: f64,
    /// Propellant before the grasp engaged (kg); the three phases add up to `propellant_kg`.
    pub propellant_approach_kg: f64,
    /// Propellant from the grasp's engagement to its rigidification (to the end if it never
    /// rigidified) (kg).
    pub propellant_capture_kg: f64,
    /// Propellant after rigidification (kg).
    pub propellant_detumble_kg: f64,
    /// Peak force of the arm on the base from the grasp's engagement on (N).
    pub peak_load_force_n: f64,
    /// Peak moment of the arm on the base about the base origin from the grasp's engagement on (N m).
    pub peak_load_torque_nm: f64,
    /// Whether both peaks are within `capture.load_limit_force` and `capture.load_limit_torque`
    /// (true without limits).
    pub within_load_limit: bool,
}

/// The summary-table rows of the capture metrics.
pub(super) fn summary_rows(c: &CaptureSummary) -> Vec<(&'static str, String)> {
    let time = |x: Option<f64>| x.map_or("-".to_owned(), |t| format!("{t:.2} s"));
    vec![
        ("capture", format!("{} ({})", if c.captured { "captured" } else { "not captured" }, c.capture_outcome)),
        ("capture time", time(c.capture_time_s)),
        ("contact speed", c.contact_speed_mps.map_or("-".to_owned(), |v| format!("{v:.4} m/s"))),
        ("peak grasp force / torque", format!("{:.3} N / {:.3} N m", c.peak_grasp_force_n, c.peak_grasp_torque_nm)),
        ("detumble time", time(c.detumble_time_s)),
        ("final stack rate", format!("{:.4} deg/s", c.final_stack_rate_deg_s)),
        (
            "propellant approach / capture / detumble",
            format!(
                "{:.4} / {:.4} / {:.4} kg",
                c.propellant_approach_kg, c.propellant_capture_kg, c.propellant_detumble_kg
            ),
        ),
        (
            "peak arm load after grasp",
            format!(
                "{:.3} N / {:.3} N m ({})",
                c.peak_load_force_n,
                c.peak_load_torque_nm,
                if c.within_load_limit { "within limit" } else { "over limit" }
            ),
        ),
    ]
}

/// The grasp from its engagement on: when, how fast the contact, its peak wrench so far.
#[derive(Clone, Copy, Debug)]
struct Engagement {
    time_s: f64,
    contact_speed_mps: f64,
    peak_force_n: f64,
    peak_torque_nm: f64,
}

/// Where the capture stands; the summary's outcome, times and peaks are derived from it
/// ([`Capture::summary`]), so that they cannot contradict each other.
#[derive(Clone, Copy, Debug)]
enum Phase {
    /// Gripper open (or not yet closed), target free.
    Approach,
    /// A contact in reach was refused (`rotating`: for its rate): target free, gripper open.
    Refused { rotating: bool, contact_speed_mps: f64 },
    /// Compliant grasp engaged at step `since_step`.
    Compliant { grasp: Grasp, engaged: Engagement, since_step: usize },
    /// The grasp slipped: target free, gripper open.
    Slipped { engaged: Engagement },
    /// Target fixed to the end effector (frame `target_frame` of the servicer's model) from step
    /// `since_step` on; the stack rate has stayed below `capture.detumbled_rate` since
    /// `detumbled_step`.
    Rigid { target_frame: usize, engaged: Engagement, since_step: usize, detumbled_step: Option<usize> },
}

impl Phase {
    /// Index of the propellant phase of a step flown in this phase: approach, capture, detumble.
    fn propellant_phase(&self) -> usize {
        match self {
            Phase::Approach | Phase::Refused { .. } => 0,
            Phase::Compliant { .. } | Phase::Slipped { .. } => 1,
            Phase::Rigid { .. } => 2,
        }
    }

    /// Whether the target flies free (gripper open).
    fn is_free(&self) -> bool {
        matches!(self, Phase::Approach | Phase::Refused { .. } | Phase::Slipped { .. })
    }
}

/// The free target of a mission and its capture.
pub(super) struct Capture {
    body: TargetBody,
    state: BodyState,
    phase: Phase,
    fixture: GraspFixture,
    envelope: CaptureEnvelope,
    spring: GraspSpring,
    close_time: Option<f64>,
    rigid_after: f64,
    /// `simulation.dt` (s).
    dt: f64,
    /// Substeps of a compliant step, `ceil(simulation.dt / capture.compliant_dt)`.
    substeps: u64,
    detumble_gain: f64,
    detumbled_rate: f64,
    /// Load limit of the arm on the base once the grasp engaged.
    load_limit: LoadLimit,
    /// Propellant of the approach, capture and detumble phases (kg), from the same per-step
    /// increments as the run's `propellant_kg`.
    propellant_kg: [f64; 3],
    /// Index of the last recorded step.
    step: usize,
    data_t: Box<Data>,
    /// Workspace of the servicer in the compliant substeps.
    data_s: Box<Data>,
    /// The fields not derived from the phase (the final rate).
    summary: CaptureSummary,
}

/// The core value checked for `key`, or the error naming it.
fn keyed<T>(key: &'static str, r: Result<T, Error>) -> Result<T, MissionError> {
    r.map_err(|source| MissionError::Refused { key, source })
}

impl Capture {
    /// The free target of `mission` (`None` with a prescribed target), at rest at the LVLH
    /// origin with the scenario's attitude and angular velocity.
    pub(super) fn new(mission: &Mission) -> Result<Option<Self>, MissionError> {
        let s = &mission.scenario;
        if s.target.dynamics != TargetDynamics::Free {
            return Ok(None);
        }
        let (m, [ixx, iyy, izz], [ixy, ixz, iyz]) = (s.target.mass, s.target.inertia, s.target.inertia_products);
        let inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        let body = keyed("`target.inertia`", TargetBody::new(m, &inertia, mission.environment()))?;
        let q_tc = keyed(
            "`target.attitude`",
            crate::core::spatial::unit_quaternion_xyzw("target.attitude", s.target.attitude),
        )?;
        let state =
            BodyState::from_lvlh(&Vector3::zeros(), &q_tc, &Vector3::zeros(), &s.target.angular_velocity.into());
        let c = &s.capture;
        let envelope = keyed(
            "`capture`",
            CaptureEnvelope {
                position_m: c.position_tolerance,
                speed_mps: c.speed_tolerance,
                rate_radps: c.rate_tolerance,
            }
            .validated(),
        )?;
        let spring = keyed(
            "`capture`",
            GraspSpring {
                stiffness_n_per_m: c.stiffness,
                damping_n_s_per_m: c.damping,
                angular_stiffness_nm_per_rad: c.angular_stiffness,
                angular_damping_nm_s_per_rad: c.angular_damping,
                max_force_n: c.max_force,
                max_torque_nm: c.max_torque,
            }
            .validated(),
        )?;
        let dt = s.simulation.dt;
        let substeps = match super::limits::compliant_substeps(dt, c.compliant_dt) {
            Some(n) => n,
            // Never used: the gripper does not close.
            None if super::limits::compliant_steps(s) == 0.0 => 1,
            None => {
                return Err(MissionError::UncountableSubsteps {
                    dt_s: dt,
                    compliant_dt_s: c.compliant_dt,
                    ceiling: super::limits::STEP_CEILING,
                })
            }
        };
        Ok(Some(Self {
            body,
            state,
            phase: Phase::Approach,
            fixture: GraspFixture { point_c: s.target.grasp_point.into() },
            envelope,
            spring,
            close_time: c.close_time,
            rigid_after: c.rigid_after,
            dt,
            substeps,
            detumble_gain: c.detumble_gain,
            detumbled_rate: c.detumbled_rate,
            load_limit: LoadLimit {
                force_n: c.load_limit_force.unwrap_or(f64::INFINITY),
                torque_nm: c.load_limit_torque.unwrap_or(f64::INFINITY),
            },
            propellant_kg: [0.0; 3],
            step: 0,
            data_t: Box::new(Data::new()),
            data_s: Box::new(Data::new()),
            summary: CaptureSummary { within_load_limit: true, ..CaptureSummary::default() },
        }))
    }

    /// The target's state now (with the servicer's velocity kinematics of `(q, v)` once rigid).
    pub(super) fn state(&self, model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<BodyState, Error> {
        match self.phase {
            Phase::Rigid { target_frame, .. } => {
                let twist = crate::core::kinematics::frame_velocity(
                    model,
                    data,
                    q,
                    v,
                    target_frame,
                    crate::core::kinematics::ReferenceFrame::Aligned,
                )?;
                let x = data.frame_placements[target_frame];
                let q_tc = UnitQuaternion::from_matrix(&x.rotation);
                let (lin, ang) =
                    (Vector3::new(twist[0], twist[1], twist[2]), Vector3::new(twist[3], twist[4], twist[5]));
                Ok(BodyState::from_lvlh(&x.translation, &q_tc, &lin, &ang))
            }
            _ => Ok(self.state),
        }
    }

    /// The grasp point's motion extrapolated from the present state at `t` (for the
    /// approach controller): constant rate about the present axis.
    pub(super) fn tumbling(&self, t: f64) -> TumblingTarget {
        let w = self.state.angular_velocity_t();
        TumblingTarget {
            r_ct_t: self.state.position_t(),
            q_tc0: UnitQuaternion::from_scaled_axis(-w * t) * self.state.attitude_tc(),
            omega_ct_t: w,
            r_gc_c: self.fixture.point_c,
        }
    }

    /// Grasp point (m, LVLH) now.
    pub(super) fn grasp_point_t(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
    ) -> Result<Vector3<f64>, Error> {
        Ok(self.state(model, data, q, v)?.placement().act_point(&self.fixture.point_c))
    }

    /// The summary so far: the outcome, times, peaks and propellants derived from the phase.
    pub(super) fn summary(&self) -> CaptureSummary {
        let mut c = self.summary.clone();
        let engaged = match self.phase {
            Phase::Approach => {
                c.capture_outcome = "not_attempted".into();
                None
            }
            Phase::Refused { rotating, contact_speed_mps } => {
                c.capture_outcome = if rotating { "refused_rotating_too_fast" } else { "refused_too_fast" }.into();
                c.contact_speed_mps = Some(contact_speed_mps);
                None
            }
            Phase::Compliant { engaged, .. } => {
                c.capture_outcome = "compliant_at_end".into();
                Some(engaged)
            }
            Phase::Slipped { engaged } => {
                c.capture_outcome = "slipped".into();
                Some(engaged)
            }
            Phase::Rigid { engaged, since_step, detumbled_step, .. } => {
                c.capture_outcome = "captured".into();
                // Whole steps from rigidification: never negative.
                c.detumble_time_s = detumbled_step.map(|k| k.saturating_sub(since_step) as f64 * self.dt);
                Some(engaged)
            }
        };
        c.captured = matches!(self.phase, Phase::Rigid { .. });
        if let Some(e) = engaged {
            c.capture_time_s = Some(e.time_s);
            c.contact_speed_mps = Some(e.contact_speed_mps);
            c.peak_grasp_force_n = e.peak_force_n;
            c.peak_grasp_torque_nm = e.peak_torque_nm;
        }
        // Each phase's propellant: they add up to the run's total (`Summary::set_capture`).
        [c.propellant_approach_kg, c.propellant_capture_kg, c.propellant_detumble_kg] = self.propellant_kg;
        c
    }

    /// The detumble controller once the grasp is engaged (`None` before).
    pub(super) fn detumble(
        &self,
        model: &Model,
        q: &[f64],
        joints: Pd,
        limits: Limits,
    ) -> Result<Option<Detumble>, Error> {
        match self.phase {
            Phase::Compliant { .. } | Phase::Rigid { .. } => {
                Detumble::holding(model, q, self.detumble_gain, joints, limits)?
                    .with_load_limit(self.load_limit)
                    .map(Some)
            }
            Phase::Approach | Phase::Refused { .. } | Phase::Slipped { .. } => Ok(None),
        }
    }

    /// Closes the gripper at `t` if commanded and the end effector is in the envelope: engages
    /// the compliant grasp, or refuses a contact too fast for it (reported, gripper open).
    pub(super) fn command_gripper(
        &mut self,
        t: f64,
        model: &Model,
        data: &mut Data,
        (q, v): (&[f64], &[f64]),
        end_effector: usize,
    ) -> Result<(), Error> {
        if !matches!(self.phase, Phase::Approach) || self.close_time.is_none_or(|c| t < c) {
            return Ok(());
        }
        let contact = assess_contact(model, data, q, v, end_effector, &self.state, &self.fixture)?;
        match contact.verdict(&self.envelope) {
            ContactVerdict::TooFar => {}
            ContactVerdict::Accepted => {
                let grasp = Grasp::engage(model, data, q, end_effector, &self.state, self.fixture, self.spring)?;
                let engaged = Engagement {
                    time_s: t,
                    contact_speed_mps: contact.relative_velocity_t.norm(),
                    peak_force_n: 0.0,
                    peak_torque_nm: 0.0,
                };
                self.phase = Phase::Compliant { grasp, engaged, since_step: self.step_of(t) };
            }
            verdict => {
                self.phase = Phase::Refused {
                    rotating: !matches!(verdict, ContactVerdict::TooFast),
                    contact_speed_mps: contact.relative_velocity_t.norm(),
                };
            }
        }
        Ok(())
    }

    /// Records the step at `t` (the propellant `propellant_kg` it burns, stack or target rate).
    pub(super) fn record(
        &mut self,
        t: f64,
        propellant_kg: f64,
        model: &Model,
        data: &mut Data,
        (q, v): (&[f64], &[f64]),
    ) -> Result<(), Error> {
        // The increment the run's metrics add to `propellant_kg` for this step.
        self.propellant_kg[self.phase.propellant_phase()] += propellant_kg;
        self.step = self.step_of(t);
        let rate = self.state(model, data, q, v)?.angular_velocity_t().norm();
        self.summary.final_stack_rate_deg_s = rate.to_degrees();
        // Detumbled from the first step of the last stretch below the threshold: a rate that
        // only crosses it (the hold's arrest right after the latch turns the target frame
        // through zero) does not count, and the time agrees with the final rate.
        if let Phase::Rigid { detumbled_step: ref mut done, .. } = self.phase {
            if rate >= self.detumbled_rate {
                *done = None;
            } else if done.is_none() {
                *done = Some(self.step);
            }
        }
        Ok(())
    }

    /// Index of the step at `t` (s), a whole multiple of `simulation.dt`.
    fn step_of(&self, t: f64) -> usize {
        // Bounded by the step count (`limits::step_count`).
        (t / self.dt).round() as usize
    }

    /// The grasp wrench at the servicer's `(q, v)` and the target's present state while the
    /// grasp is compliant (`None` otherwise): the force on the target, T axes; the end
    /// effector `end_effector` of `model` takes its opposite.
    pub(super) fn grasp_wrench_now(
        &self,
        model: &Model,
        data: &mut Data,
        (q, v): (&[f64], &[f64]),
        end_effector: usize,
    ) -> Result<Option<GraspWrench>, Error> {
        match &self.phase {
            Phase::Compliant { grasp, .. } => {
                crate::core::target::grasp_wrench(model, data, q, v, end_effector, &self.state, grasp).map(Some)
            }
            _ => Ok(None),
        }
    }

    /// Records the arm's reaction on the base at a step (`[f (N); n (N m)]`, base axes) against
    /// the load limit, from the grasp's engagement on.
    pub(super) fn record_load(&mut self, reaction_b: &[f64; 6]) {
        if matches!(self.phase, Phase::Compliant { .. } | Phase::Rigid { .. }) {
            let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
            let s = &mut self.summary;
            s.peak_load_force_n = s.peak_load_force_n.max(norm(&reaction_b[..3]));
            s.peak_load_torque_nm = s.peak_load_torque_nm.max(norm(&reaction_b[3..]));
            // A relative margin absorbs the rounding of the law's own scaling.
            let within = |peak: f64, limit: f64| peak <= limit * (1.0 + 1e-9);
            s.within_load_limit = within(s.peak_load_force_n, self.load_limit.force_n)
                && within(s.peak_load_torque_nm, self.load_limit.torque_nm);
        }
    }

    /// Whether the servicer is stepped by the caller ([`Simulator::step`]); otherwise
    /// [`Capture::step_compliant`] steps both bodies.
    pub(super) fn is_compliant(&self) -> bool {
        matches!(self.phase, Phase::Compliant { .. })
    }

    /// Steps the free target over the step the servicer just took from `clock`.
    pub(super) fn step_free(&mut self, clock: Clock) -> Result<(), Error> {
        if self.phase.is_free() {
            self.state = self.body.step(&mut self.data_t, clock.t(), clock.dt(), &self.state)?;
        }
        self.body.advance_environment(clock.next().t());
        Ok(())
    }

    /// One coupled step of the compliant grasp from `sim`'s state under `law`, in substeps of
    /// at most `capture.compliant_dt`, calling `poll` before each (a stop request ends the step
    /// at once with its error); then a slip (a wrench over the limits) releases the target, and
    /// after `capture.rigid_after` the target is fixed to the end effector and `sim` rebuilt on
    /// the stack's model with the momentum-conserving velocity (returns true then).
    ///
    /// A substep that the core refuses, or whose state is not finite or crosses a bound of
    /// docs/reliability.md#divergence, is [`MissionError::Diverged`] with
    /// [`Divergence::Grasp`]; an error of `law` on a state within the bounds is
    /// [`MissionError::Step`]. On any error the servicer, the target and the summary keep the
    /// state of the step's start.
    pub(super) fn step_compliant(
        &mut self,
        sim: &mut Simulator,
        environment: Option<&Environment>,
        end_effector: usize,
        law: &mut ServicerLaw<'_>,
        poll: &mut StopPoll<'_>,
    ) -> Result<bool, MissionError> {
        let Phase::Compliant { grasp, mut engaged, since_step } = self.phase else {
            return Ok(false);
        };
        let (clock, t, dt) = (sim.clock(), sim.t(), sim.dt());
        let step_error = |source| MissionError::Step { t_s: t, source };
        let (nq, nv) = (sim.model().nq(), sim.model().nv());
        // The joint state on the stack: no allocation per step.
        let (mut q, mut v) = ([0.0; MAX_NQ], [0.0; MAX_NV]);
        q[..nq].copy_from_slice(sim.q());
        v[..nv].copy_from_slice(sim.v());
        let (mut q_next, mut v_next) = (q, v);
        let mut target = self.state;
        // Substeps resolve the stiff grasp on the light wrist (`substeps` is countable,
        // `limits::step_count`).
        let h = dt / self.substeps as f64;
        let mut slipped = false;
        {
            let model = sim.model();
            let provider = environment.map(|e| e as &dyn ForceProvider);
            let coupling =
                Coupling { servicer: model, environment: provider, end_effector, target: &self.body, grasp: &grasp };
            for k in 0..self.substeps {
                let t_k = t + k as f64 * h;
                poll(t_k)?;
                // An error of the law on a state within the bounds is the law's own.
                let mut law_error = None;
                let control = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
                    law(t, q, v, tau).inspect_err(|e| {
                        if grasp_failure(q, v, None).is_none() {
                            law_error = Some(*e);
                        }
                    })
                };
                let (qs, vs) = (&q[..nq], &v[..nv]);
                let outs = (&mut q_next[..nq], &mut v_next[..nv]);
                let substep = coupled_rk4_step(
                    &coupling,
                    &mut self.data_s,
                    &mut self.data_t,
                    t_k,
                    h,
                    (qs, vs),
                    &target,
                    control,
                    outs,
                );
                let diverged = |failure| MissionError::Diverged { t_s: t_k + h, cause: Divergence::Grasp { failure } };
                let (next, w) = match substep {
                    Ok(r) => r,
                    Err(source) => {
                        return Err(match law_error {
                            Some(e) => step_error(e),
                            None => diverged(GraspFailure::Refused(source)),
                        })
                    }
                };
                if let Some(failure) = grasp_failure(&q_next[..nq], &v_next[..nv], Some(&next)) {
                    return Err(diverged(failure));
                }
                (q, v, target) = (q_next, v_next, next);
                engaged.peak_force_n = engaged.peak_force_n.max(w.force_t.norm());
                engaged.peak_torque_nm = engaged.peak_torque_nm.max(w.torque_t.norm());
                // A slip releases the target at the end of this step.
                slipped |= w.exceeds(&self.spring);
            }
        }
        let (q, v) = (&q[..nq], &v[..nv]);
        self.state = target;
        self.body.advance_environment(clock.next().t());
        if slipped {
            sim.restore(q, v, clock.next()).map_err(step_error)?;
            self.phase = Phase::Slipped { engaged };
            return Ok(false);
        }
        // Whole compliant steps flown, this one included.
        let flown = (self.step + 1).saturating_sub(since_step) as f64 * dt;
        if flown >= self.rigid_after - 1e-9 * dt {
            let stack = rigidify(sim.model(), &mut self.data_s, q, v, end_effector, &self.body, &self.state)
                .map_err(step_error)?;
            let mut rigid = Simulator::new(stack.model, environment.copied(), dt).map_err(step_error)?;
            rigid.set_integrator(sim.integrator());
            rigid.restore(q, &stack.v[..nv], clock.next()).map_err(step_error)?;
            *sim = rigid;
            let since_step = self.step + 1;
            self.phase = Phase::Rigid { target_frame: stack.target_frame, engaged, since_step, detumbled_step: None };
            return Ok(true);
        }
        sim.restore(q, v, clock.next()).map_err(step_error)?;
        self.phase = Phase::Compliant { grasp, engaged, since_step };
        Ok(false)
    }
}

/// Why the servicer's `(q, v)` and the `target`'s state (if given) after a compliant substep
/// end the run: not finite, or across a bound of docs/reliability.md#divergence (the base's
/// for the target's CoM).
fn grasp_failure(q: &[f64], v: &[f64], target: Option<&BodyState>) -> Option<GraspFailure> {
    let (tq, tv): (&[f64], &[f64]) = target.map_or((&[], &[]), |s| (&s.q, &s.v));
    if !q.iter().chain(v).chain(tq).chain(tv).all(|x| x.is_finite()) {
        return Some(GraspFailure::NonFinite);
    }
    let bound = |of_target: bool, d: Divergence| {
        let (quantity, value, limit, unit) = match d {
            Divergence::BaseDistance { distance_m, limit_m } => {
                let what = if of_target {
                    "target's distance from the LVLH origin"
                } else {
                    "base's distance from the target"
                };
                (what, distance_m, limit_m, "m")
            }
            Divergence::BaseSpeed { speed_mps, limit_mps } => {
                (if of_target { "target's speed" } else { "base's speed" }, speed_mps, limit_mps, "m/s")
            }
            Divergence::BaseRate { rate_radps, limit_radps } => {
                (if of_target { "target's rate" } else { "base's rate" }, rate_radps, limit_radps, "rad/s")
            }
            Divergence::JointRate { rate, limit, .. } => ("rate of a joint", rate, limit, "rad/s"),
            Divergence::Grasp { failure } => return failure,
        };
        GraspFailure::Bound { quantity, value, limit, unit }
    };
    if let Some(d) = super::limits::divergence(q, v) {
        return Some(bound(false, d));
    }
    target.and_then(|s| super::limits::divergence(&s.q, &s.v)).map(|d| bound(true, d))
}
