//! The capture of a free target during a mission (docs/capture.md): the target body flown
//! beside the servicer, the gripper command against the capture envelope, the compliant grasp,
//! the rigidification into the servicer's model and the detumble bookkeeping.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;

use super::{Mission, MissionError};
use crate::core::{
    control::{Detumble, Limits, Pd, TumblingTarget},
    integrate::ForceProvider,
    orbit::Environment,
    target::{
        assess_contact, coupled_rk4_step, rigidify, BodyState, CaptureEnvelope, ContactVerdict, Coupling, Grasp,
        GraspFixture, GraspSpring, GraspWrench, TargetBody,
    },
    Data, Error, Model,
};
use crate::sim::Simulator;

/// The servicer's control law `(t, q, v, tau)` during the compliant grasp.
pub(super) type ServicerLaw<'a> = dyn FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), Error> + 'a;

/// Standard gravity for the propellant of each phase (m/s²).
const G0: f64 = 9.80665;

/// What the capture achieved (SI; rates in deg/s where the name says so).
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct CaptureSummary {
    /// Whether the target ended fixed to the end effector.
    pub captured: bool,
    /// `captured`, `not_attempted` (no contact in the envelope), `refused_too_fast`,
    /// `refused_rotating_too_fast` or `slipped`.
    pub capture_outcome: String,
    /// Time the grasp engaged (s).
    pub capture_time_s: Option<f64>,
    /// Relative speed at contact (m/s).
    pub contact_speed_mps: Option<f64>,
    /// Peak grasp force (N).
    pub peak_grasp_force_n: f64,
    /// Peak grasp torque (N m).
    pub peak_grasp_torque_nm: f64,
    /// Time from rigidification until the stack rate fell below `capture.detumbled_rate` (s).
    pub detumble_time_s: Option<f64>,
    /// Angular rate of the stack (of the target before capture) relative to LVLH at the end (deg/s).
    pub final_stack_rate_deg_s: f64,
    /// Propellant before contact, `∫|F_b| dt / (Isp g0)` (kg).
    pub propellant_approach_kg: f64,
    /// Propellant during the compliant grasp (kg).
    pub propellant_capture_kg: f64,
    /// Propellant after rigidification (kg).
    pub propellant_detumble_kg: f64,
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
    ]
}

/// Where the capture stands.
#[derive(Clone, Copy, Debug)]
enum Phase {
    /// Gripper open (or not yet closed), target free.
    Approach,
    /// Compliant grasp engaged at `since_s`.
    Compliant { grasp: Grasp, since_s: f64 },
    /// Target fixed to the end effector (frame `target_frame` of the servicer's model) at `since_s`.
    Rigid { target_frame: usize, since_s: f64 },
    /// The grasp was refused or slipped: target free, gripper open.
    Released,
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
    compliant_dt: f64,
    detumble_gain: f64,
    detumbled_rate: f64,
    isp: f64,
    data_t: Box<Data>,
    wrench: Option<GraspWrench>,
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
        if s.target.dynamics != "free" {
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
        Ok(Some(Self {
            body,
            state,
            phase: Phase::Approach,
            fixture: GraspFixture { point_c: s.target.grasp_point.into() },
            envelope,
            spring,
            close_time: c.close_time,
            rigid_after: c.rigid_after,
            compliant_dt: c.compliant_dt,
            detumble_gain: c.detumble_gain,
            detumbled_rate: c.detumbled_rate,
            isp: s.propulsion.isp,
            data_t: Box::new(Data::new()),
            wrench: None,
            summary: CaptureSummary { capture_outcome: "not_attempted".into(), ..CaptureSummary::default() },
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

    /// The last grasp wrench on the target (point, force, torque; T axes), while engaged.
    pub(super) fn wrench(&self) -> Option<&GraspWrench> {
        self.wrench.as_ref()
    }

    /// The summary so far.
    pub(super) fn summary(&self) -> &CaptureSummary {
        &self.summary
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
                Detumble::holding(model, q, self.detumble_gain, joints, limits).map(Some)
            }
            Phase::Approach | Phase::Released => Ok(None),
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
                self.phase = Phase::Compliant { grasp, since_s: t };
                self.summary.capture_time_s = Some(t);
                self.summary.contact_speed_mps = Some(contact.relative_velocity_t.norm());
            }
            verdict => {
                self.phase = Phase::Released;
                self.summary.contact_speed_mps = Some(contact.relative_velocity_t.norm());
                self.summary.capture_outcome = match verdict {
                    ContactVerdict::TooFast => "refused_too_fast",
                    _ => "refused_rotating_too_fast",
                }
                .into();
            }
        }
        Ok(())
    }

    /// Records the step at `t` (base force `force_n` held over `dt`, stack or target rate).
    pub(super) fn record(
        &mut self,
        (t, dt): (f64, f64),
        force_n: f64,
        model: &Model,
        data: &mut Data,
        (q, v): (&[f64], &[f64]),
    ) -> Result<(), Error> {
        let propellant = force_n * dt / (self.isp * G0);
        match self.phase {
            Phase::Approach | Phase::Released => self.summary.propellant_approach_kg += propellant,
            Phase::Compliant { .. } => self.summary.propellant_capture_kg += propellant,
            Phase::Rigid { .. } => self.summary.propellant_detumble_kg += propellant,
        }
        let rate = self.state(model, data, q, v)?.angular_velocity_t().norm();
        self.summary.final_stack_rate_deg_s = rate.to_degrees();
        if let Phase::Rigid { since_s, .. } = self.phase {
            if self.summary.detumble_time_s.is_none() && rate < self.detumbled_rate {
                self.summary.detumble_time_s = Some(t - since_s);
            }
        }
        Ok(())
    }

    /// Whether the servicer is stepped by the caller ([`Simulator::step`]); otherwise
    /// [`Capture::step_compliant`] steps both bodies.
    pub(super) fn is_compliant(&self) -> bool {
        matches!(self.phase, Phase::Compliant { .. })
    }

    /// Steps the free target over the step the servicer just took from `t` (s).
    pub(super) fn step_free(&mut self, t: f64, dt: f64) -> Result<(), Error> {
        if matches!(self.phase, Phase::Approach | Phase::Released) {
            self.state = self.body.step(&mut self.data_t, t, dt, &self.state)?;
        }
        self.body.advance_environment(t + dt);
        Ok(())
    }

    /// One coupled step of the compliant grasp from `sim`'s state under `law`; then a slip
    /// (a wrench over the limits) releases the target, and after `capture.rigid_after` the
    /// target is fixed to the end effector and `sim` rebuilt on the stack's model with the
    /// momentum-conserving velocity (returns true then).
    pub(super) fn step_compliant(
        &mut self,
        sim: &mut Simulator,
        environment: Option<&Environment>,
        end_effector: usize,
        law: &mut ServicerLaw<'_>,
    ) -> Result<bool, Error> {
        let Phase::Compliant { grasp, since_s } = self.phase else {
            return Ok(false);
        };
        let (t, dt) = (sim.t(), sim.dt());
        let model = sim.model().clone();
        let provider = environment.map(|e| e as &dyn ForceProvider);
        let coupling =
            Coupling { servicer: &model, environment: provider, end_effector, target: &self.body, grasp: &grasp };
        let (mut q, mut v) = (sim.q().to_vec(), sim.v().to_vec());
        let (mut q_next, mut v_next) = (q.clone(), v.clone());
        let mut data = Data::new();
        // Substeps resolve the stiff grasp on the light wrist.
        let substeps = (dt / self.compliant_dt).ceil().max(1.0) as usize;
        let h = dt / substeps as f64;
        let mut slipped = false;
        for k in 0..substeps {
            let (next, wrench) = coupled_rk4_step(
                &coupling,
                &mut data,
                &mut self.data_t,
                t + k as f64 * h,
                h,
                (&q, &v),
                &self.state,
                |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| law(t, q, v, tau),
                (&mut q_next, &mut v_next),
            )?;
            q.copy_from_slice(&q_next);
            v.copy_from_slice(&v_next);
            self.state = next;
            self.summary.peak_grasp_force_n = self.summary.peak_grasp_force_n.max(wrench.force_t.norm());
            self.summary.peak_grasp_torque_nm = self.summary.peak_grasp_torque_nm.max(wrench.torque_t.norm());
            self.wrench = Some(wrench);
            // A slip releases the target at the end of this step.
            slipped |= wrench.exceeds(&self.spring);
        }
        self.body.advance_environment(t + dt);
        sim.reset(&q, &v, t + dt)?;
        if slipped {
            self.phase = Phase::Released;
            self.wrench = None;
            self.summary.capture_outcome = "slipped".into();
            return Ok(false);
        }
        if t + dt - since_s >= self.rigid_after - 1e-9 * dt {
            let stack = rigidify(&model, &mut data, &q, &v, end_effector, &self.body, &self.state)?;
            let mut rigid = Simulator::new(stack.model, environment.copied(), dt)?;
            rigid.set_integrator(sim.integrator());
            rigid.reset(&q, &stack.v[..v.len()], t + dt)?;
            *sim = rigid;
            self.phase = Phase::Rigid { target_frame: stack.target_frame, since_s: t + dt };
            self.summary.captured = true;
            self.summary.capture_outcome = "captured".into();
            self.wrench = None;
            return Ok(true);
        }
        Ok(false)
    }
}
