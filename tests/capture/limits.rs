//! The limits of the compliant grasp (docs/capture.md#stability, docs/reliability.md#limits):
//! its work counted against the step limit at load, a stop request polled inside its substeps,
//! a substep too long for its springs refused at load and a failing substep ended as a named
//! divergence, and a capture summary that agrees with itself for every outcome.

use std::time::{Duration, Instant};

use cfsr::mission::{
    check_run_size, compliant_steps, compliant_substeps, integration_steps, step_count, CaptureSummary, Divergence,
    Mission, MissionError, MissionRun, Scenario, Summary, MAX_GRASP_STEP_TIMES_RATE,
};

/// `capture-detumble` cut to `duration` s (the grasp engages at 45 s, rigidifies at 47 s).
fn capture_until(duration: f64) -> Scenario {
    let mut s = Scenario::capture_detumble();
    s.simulation.duration = duration;
    s
}

/// Flies `s` without observer; its summary, with the capture metrics.
fn fly(s: &Scenario) -> (Summary, CaptureSummary) {
    let (summary, _) = Mission::new(s).unwrap().run(None, &mut |_| Ok(())).unwrap();
    let capture = summary.capture.clone().expect("capture metrics of a free target");
    (summary, capture)
}

/// The summary's fields agree with its outcome (docs/capture.md#summary), and the phase
/// propellants add up to the total exactly.
fn assert_consistent(s: &Scenario, summary: &Summary, c: &CaptureSummary) {
    let engaged = matches!(c.capture_outcome.as_str(), "captured" | "slipped" | "compliant_at_end");
    let refused = matches!(c.capture_outcome.as_str(), "refused_too_fast" | "refused_rotating_too_fast");
    assert!(engaged || refused || c.capture_outcome == "not_attempted", "{c:?}");
    assert_eq!(c.captured, c.capture_outcome == "captured", "{c:?}");
    assert_eq!(c.capture_time_s.is_some(), engaged, "{c:?}");
    assert_eq!(c.contact_speed_mps.is_some(), engaged || refused, "{c:?}");
    assert_eq!(c.peak_grasp_force_n > 0.0, engaged, "{c:?}");
    if !engaged {
        assert_eq!((c.peak_grasp_force_n, c.peak_grasp_torque_nm), (0.0, 0.0), "{c:?}");
        assert_eq!(c.propellant_capture_kg, 0.0, "{c:?}");
    }
    if let Some(t) = c.detumble_time_s {
        assert!(c.captured && t >= 0.0, "{c:?}");
        // Whole steps from rigidification.
        let steps = t / s.simulation.dt;
        assert!((steps - steps.round()).abs() < 1e-9, "{c:?}");
    }
    if !c.captured {
        assert_eq!(c.propellant_detumble_kg, 0.0, "{c:?}");
    }
    let phases = c.propellant_approach_kg + c.propellant_capture_kg + c.propellant_detumble_kg;
    assert_eq!(phases, summary.propellant_kg, "{c:?}");
    // ... and the total is the total impulse at the specific impulse, I / (Isp g0).
    let burnt = summary.base_force_impulse_ns / (s.propulsion.isp * 9.80665);
    assert!((summary.propellant_kg - burnt).abs() <= 1e-14 * burnt, "{} vs {burnt}", summary.propellant_kg);
    assert!([c.propellant_approach_kg, c.propellant_capture_kg, c.propellant_detumble_kg].iter().all(|p| *p >= 0.0));
}

/// Item 7a: the compliant grasp's substeps count against the step limit, which names the keys.
#[test]
fn compliant_work_over_the_step_limit_is_refused_by_name() {
    assert_eq!(compliant_substeps(0.005, 0.0005), Some(10));
    assert_eq!(compliant_substeps(0.005, 0.007), Some(1));
    assert_eq!(compliant_substeps(1.0, 1e-300), None);
    let nominal = capture_until(90.0);
    assert_eq!(compliant_steps(&nominal), 400.0);
    assert_eq!(integration_steps(&nominal), 18_000.0 - 400.0 + 400.0 * 10.0);
    // The duration bounds the compliant phase: 100 steps from 45 s to 45.5 s.
    assert_eq!(compliant_steps(&capture_until(45.5)), 100.0);
    let mut open = nominal.clone();
    open.capture.close_time = None;
    assert_eq!(integration_steps(&open), 18_000.0);

    let mut s = nominal.clone();
    s.capture.compliant_dt = 3e-9;
    let mission = Mission::new(&s).unwrap();
    let err = check_run_size(&s, mission.model()).unwrap_err();
    let MissionError::CompliantWorkTooLarge { substeps, compliant_steps, integration_steps, .. } = err else {
        panic!("{err:?}");
    };
    assert_eq!((substeps, compliant_steps), ((0.005f64 / 3e-9).ceil(), 400.0));
    assert_eq!(integration_steps, 18_000.0 - 400.0 + 400.0 * substeps);
    let text = err.to_string();
    for key in ["capture.compliant_dt", "capture.rigid_after", "simulation.dt"] {
        assert!(text.contains(key), "{text}");
    }
    // Under the limit with the same substep when the phase is short enough: 400 steps of
    // 5000 substeps.
    s.capture.compliant_dt = 1e-6;
    assert!(check_run_size(&s, mission.model()).is_ok());
    // A substep count that is not a number is refused however large runs are allowed.
    s.capture.compliant_dt = 1e-300;
    s.simulation.dt = 0.01;
    let err = step_count(&s).unwrap_err();
    assert!(matches!(err, MissionError::UncountableSubsteps { .. }), "{err:?}");
    assert!(err.to_string().contains("capture.compliant_dt"), "{err}");
}

/// Item 7b: a stop request polled inside a compliant step of 5 million substeps (minutes of
/// work) ends it within seconds, with the state of the step's start.
#[test]
fn a_stop_request_ends_a_long_compliant_step() {
    let mut s = capture_until(46.0);
    s.capture.compliant_dt = 1e-9;
    let mut run = MissionRun::new(Mission::new(&s).unwrap(), None).unwrap();
    while run.step_index() < 9000 {
        run.evaluate(None).unwrap();
        run.advance(None).unwrap();
    }
    run.evaluate(None).unwrap();
    let (t0, q0) = (run.t(), run.q().to_vec());
    let start = Instant::now();
    let (mut polls, mut last_t) = (0usize, f64::NEG_INFINITY);
    let err = run
        .advance_polled(None, &mut |t| {
            assert!(t >= last_t && t < t0 + 0.005, "poll at t = {t} s");
            last_t = t;
            polls += 1;
            if polls < 200 {
                Ok(())
            } else {
                Err(MissionError::Stopped { by: "the test".into() })
            }
        })
        .unwrap_err();
    let elapsed = start.elapsed();
    assert!(matches!(err, MissionError::Stopped { .. }), "{err:?}");
    assert_eq!(polls, 200);
    assert!(last_t > t0, "the stop came inside the substeps");
    assert!(elapsed < Duration::from_secs(10), "stopped after {elapsed:?}");
    assert_eq!((run.t(), run.q()), (t0, &q0[..]));
    // The run was compliant at the stop.
    assert_eq!(run.summary().0.capture.unwrap().capture_outcome, "compliant_at_end");
}

/// Item 8a: a substep too long for the grasp's fastest mode is refused when the mission is
/// built, naming the keys that set the mode and the largest stable `capture.compliant_dt`;
/// below that bound the grasp flies without diverging. The target's floors are key ranges.
#[test]
fn an_unstable_grasp_is_refused_by_name_at_load() {
    assert!(Mission::new(&Scenario::capture_detumble()).is_ok());
    type Change = fn(&mut Scenario);
    let cases: [(Change, &str); 5] = [
        (|s| s.capture.stiffness = 5e8, "capture.stiffness"),
        (|s| s.capture.damping = 3e8, "capture.damping"),
        (|s| s.capture.angular_stiffness = 2e6, "capture.angular_stiffness"),
        (|s| s.target.mass = 0.005, "target.mass"),
        (|s| s.target.inertia = [2e-9, 2e-9, 2e-9], "target.inertia"),
    ];
    for (change, key) in cases {
        let mut s = capture_until(45.05);
        // A grasp that holds any load: a slip would end the compliant phase.
        (s.capture.max_force, s.capture.max_torque) = (1e9, 1e9);
        change(&mut s);
        let err = Mission::new(&s).err().unwrap_or_else(|| panic!("{key}: accepted"));
        let MissionError::UnstableGrasp { ref keys, substep_s, rate_per_s, max_compliant_dt_s, .. } = err else {
            panic!("{key}: {err:?}");
        };
        assert!(keys.contains(&key) && keys.contains(&"capture.compliant_dt"), "{key}: {keys:?}");
        assert_eq!(substep_s, s.capture.compliant_dt);
        assert!(substep_s * rate_per_s > MAX_GRASP_STEP_TIMES_RATE);
        let text = err.to_string();
        assert!(text.contains(&format!("`{key}`")) && text.contains("capture.compliant_dt"), "{text}");
        // The largest stable substep is accepted, and flies 10 compliant steps (where they
        // take at most a few thousand substeps).
        s.capture.compliant_dt = max_compliant_dt_s;
        let mission = Mission::new(&s).unwrap_or_else(|e| panic!("{key}: {e}"));
        if max_compliant_dt_s < 1e-6 {
            continue;
        }
        let (summary, _) = mission.run(None, &mut |_| Ok(())).unwrap();
        let c = summary.capture.clone().unwrap();
        assert_eq!(c.capture_outcome, "compliant_at_end", "{key}: {c:?}");
        assert!(c.peak_grasp_force_n.is_finite() && summary.stop == "duration", "{key}: {c:?}");
    }
    for (text, key) in
        [("[target]\nmass = 0.0002\n", "target.mass"), ("[target]\ninertia = [1.0, 1.0, 5e-10]\n", "target.inertia")]
    {
        let err = Scenario::from_toml(text, None).unwrap_err().to_string();
        assert!(err.contains(key), "{text:?}: {err}");
    }
}

/// Item 8b: a compliant substep that fails (here a joint torque of 1e200 N m from the control
/// hook) ends the run as diverged, naming the grasp keys; the hook's own error on a sound state
/// stays the step's error.
#[test]
fn a_diverging_compliant_step_names_the_grasp_keys() {
    let s = capture_until(45.1);
    let mission = Mission::new(&s).unwrap();
    for torque in [1e200, f64::NAN] {
        let mut hook = |t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]| {
            // Inside the first compliant step (the steps before end at 45 s to rounding).
            if t > 45.001 {
                tau[8] = torque;
            }
            Ok(())
        };
        let err = mission.run_with_hook(None, Some(&mut hook), &mut |_| Ok(())).unwrap_err();
        let MissionError::Diverged { t_s, cause: Divergence::Grasp { .. } } = err else {
            panic!("{torque}: {err:?}");
        };
        assert!(t_s > 45.001 && t_s <= 45.005 + 1e-9, "{t_s}");
        let text = err.to_string();
        for key in ["capture.compliant_dt", "capture.stiffness", "capture.damping", "target.mass", "target.inertia"] {
            assert!(text.contains(key), "{text}");
        }
    }
    let mut failing = |t: f64, _q: &[f64], _v: &[f64], _tau: &mut [f64]| {
        if t > 45.001 {
            Err(cfsr::core::Error::InvalidCapture { what: "a test hook" })
        } else {
            Ok(())
        }
    };
    let err = mission.run_with_hook(None, Some(&mut failing), &mut |_| Ok(())).unwrap_err();
    assert!(matches!(err, MissionError::Step { .. }), "{err:?}");
}

/// Item 9: every outcome's summary agrees with itself; the detumble time is whole steps from
/// rigidification, never negative; the phase propellants add up to `propellant_kg` exactly.
#[test]
fn capture_summaries_agree_with_themselves() {
    // Captured, already below a 1 rad/s detumble threshold at rigidification (47 s).
    let mut s = capture_until(47.1);
    s.capture.detumbled_rate = 1.0;
    let (summary, c) = fly(&s);
    assert_eq!(c.capture_outcome, "captured");
    assert_eq!(c.detumble_time_s, Some(0.0));
    assert!(c.propellant_detumble_kg > 0.0 && c.propellant_capture_kg > 0.0);
    assert_consistent(&s, &summary, &c);
    // Engaged and still compliant at the end.
    let mut s = capture_until(45.5);
    s.capture.rigid_after = 5e5;
    let (summary, c) = fly(&s);
    assert_eq!((c.capture_outcome.as_str(), c.capture_time_s), ("compliant_at_end", Some(45.0)));
    assert_consistent(&s, &summary, &c);
    // Slipped: the grasp force exceeds a 0.5 N hold.
    let mut s = capture_until(45.5);
    s.capture.max_force = 0.5;
    let (summary, c) = fly(&s);
    assert_eq!(c.capture_outcome, "slipped");
    assert!(c.peak_grasp_force_n > 0.5 && c.detumble_time_s.is_none());
    assert_consistent(&s, &summary, &c);
    // Refused: the contact is faster than a 1 µm/s envelope.
    let mut s = capture_until(45.1);
    s.capture.speed_tolerance = 1e-6;
    let (summary, c) = fly(&s);
    assert_eq!(c.capture_outcome, "refused_too_fast");
    assert_consistent(&s, &summary, &c);
    // Not attempted: the gripper never closes.
    let mut s = capture_until(2.0);
    s.capture.close_time = None;
    let (summary, c) = fly(&s);
    assert_eq!(c.capture_outcome, "not_attempted");
    assert!(summary.propellant_kg > 0.0);
    assert_consistent(&s, &summary, &c);
}
