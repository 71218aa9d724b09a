//! The built-in `capture-detumble` mission: it captures the free target, detumbles the stack
//! within the actuator limits, and every capture key is validated with errors naming it.

use cfsr::core::control::Limits;
use cfsr::mission::{Mission, MissionError, RunObserver, Scenario, StepSample};

/// The free target's angular rate at every logged sample (time, rad/s); asks for the per-step
/// series.
struct TargetRates(Vec<(f64, f64)>);

impl RunObserver for TargetRates {
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        Ok(())
    }

    fn sample(&mut self, sample: &StepSample) -> Result<(), MissionError> {
        if let Some(t) = sample.target {
            self.0.push((sample.t, t.angular_velocity_t().norm()));
        }
        Ok(())
    }

    fn wants_series(&self) -> bool {
        true
    }
}

/// Captures at the commanded time within the envelope, keeps the grasp wrench under its limits,
/// detumbles below the threshold rate within the base force and torque limits.
#[test]
fn capture_detumble_captures_and_detumbles_within_its_limits() {
    let s = Scenario::capture_detumble();
    let mission = Mission::new(&s).unwrap();
    let mut observer = TargetRates(Vec::new());
    let (summary, series) = mission.run_observed(None, None, &mut observer).unwrap();
    let (rates, series) = (observer.0, series.expect("the series the observer asked for"));
    let c = summary.capture.as_ref().expect("capture metrics of a free target");
    assert!(c.captured, "not captured: {}", c.capture_outcome);
    let close = s.capture.close_time.unwrap();
    let t_capture = c.capture_time_s.unwrap();
    assert!((close..close + 1.0).contains(&t_capture), "captured at {t_capture} s");
    assert!(c.contact_speed_mps.unwrap() <= s.capture.speed_tolerance);
    assert!(c.peak_grasp_force_n > 0.0 && c.peak_grasp_force_n <= s.capture.max_force);
    assert!(c.peak_grasp_torque_nm <= s.capture.max_torque);
    let detumble = c.detumble_time_s.expect("the stack was not detumbled");
    assert!(detumble > 0.0 && t_capture + s.capture.rigid_after + detumble < s.simulation.duration);
    assert!(c.final_stack_rate_deg_s < s.capture.detumbled_rate.to_degrees());
    // The target tumbled at 3 deg/s before the grasp.
    let before = rates.iter().find(|(t, _)| *t > 1.0).unwrap().1;
    assert!((before.to_degrees() - 3.0).abs() < 0.01, "target rate {} deg/s before capture", before.to_degrees());
    assert!(c.propellant_detumble_kg > 0.0 && c.propellant_approach_kg > 0.0);
    // Per-step target series, and the grasp wrench only while the grasp is compliant.
    assert_eq!(series.target_position_m.len(), series.t.len());
    assert_eq!(series.target_quaternion_xyzw.len(), series.t.len());
    let norm = |f: &[f64; 3]| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    let engaged: Vec<f64> =
        series.t.iter().zip(&series.grasp_force_n).filter(|(_, f)| norm(f) > 0.0).map(|(t, _)| *t).collect();
    assert!(!engaged.is_empty(), "no grasp wrench in the series");
    assert!(engaged.iter().all(|t| (t_capture..=t_capture + s.capture.rigid_after).contains(t)));
    let sampled = series.grasp_force_n.iter().map(norm).fold(0.0, f64::max);
    assert!(sampled <= c.peak_grasp_force_n * (1.0 + 1e-12));
    let l = &s.limits;
    let limits = Limits { base_force: l.base_force.unwrap(), base_torque: l.base_torque.unwrap(), ..Limits::default() };
    assert!(summary.max_base_force_n <= limits.base_force * (1.0 + 1e-12));
    assert!(summary.max_base_torque_nm <= limits.base_torque * (1.0 + 1e-12));
}

/// Every new key is checked and the error names it.
#[test]
fn capture_keys_are_validated_by_name() {
    let cases = [
        ("[target]\ndynamics = \"floating\"\n", "target.dynamics"),
        ("[target]\nmass = -3.0\n", "target.mass"),
        ("[target]\ninertia = [1.0, 2.0]\n", "target.inertia"),
        ("[target]\ninertia_products = [1.0, 2.0, \"x\"]\n", "target.inertia_products"),
        ("[capture]\nclose_time = -1.0\n", "capture.close_time"),
        ("[capture]\nposition_tolerance = 0.0\n", "capture.position_tolerance"),
        ("[capture]\nspeed_tolerance = -0.1\n", "capture.speed_tolerance"),
        ("[capture]\nrate_tolerance = 100.0\n", "capture.rate_tolerance"),
        ("[capture]\nstiffness = -1.0\n", "capture.stiffness"),
        ("[capture]\ndamping = -1.0\n", "capture.damping"),
        ("[capture]\nangular_stiffness = -1.0\n", "capture.angular_stiffness"),
        ("[capture]\nangular_damping = -1.0\n", "capture.angular_damping"),
        ("[capture]\nmax_force = 0.0\n", "capture.max_force"),
        ("[capture]\nmax_torque = 0.0\n", "capture.max_torque"),
        ("[capture]\nrigid_after = 0.0\n", "capture.rigid_after"),
        ("[capture]\ncompliant_dt = 0.0\n", "capture.compliant_dt"),
        ("[capture]\ndetumble_gain = 0.0\n", "capture.detumble_gain"),
        ("[capture]\ndetumbled_rate = 0.0\n", "capture.detumbled_rate"),
        ("[capture]\ngrip = 1.0\n", "capture.grip"),
        ("[capture]\nclose_time = 10.0\n", "capture.close_time"),
    ];
    for (text, key) in cases {
        let err = Scenario::from_toml(text, None).unwrap_err().to_string();
        assert!(err.contains(key), "{text:?}: {err}");
    }
    // A valid file whose inertia violates the triangle inequality is refused by name.
    let text = "[target]\ndynamics = \"free\"\ninertia = [1.0, 1.0, 5.0]\n";
    let s = Scenario::from_toml(text, None).unwrap();
    let err = Mission::new(&s).unwrap().run(None, &mut |_| Ok(())).unwrap_err().to_string();
    assert!(err.contains("target.inertia"), "{err}");
}
