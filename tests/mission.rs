//! Missions (issue 5): the default controlled-floating approach and capture, the three-mode
//! comparison, mode switches, scenario error paths and the MCAP log of a failing run.

use cfsr::core::control::OperationMode;
use cfsr::mission::{Mission, MissionError, Scenario};

fn fly(scenario: &Scenario, mode: Option<OperationMode>) -> cfsr::mission::Summary {
    Mission::new(scenario).unwrap().run(mode, &mut |_| Ok(())).unwrap().0
}

#[test]
fn default_scenario_captures_the_grasp_point_within_one_centimetre() {
    let s = fly(&Scenario::default(), None);
    eprintln!("{}", cfsr::mission::summary_table(&s));
    assert_eq!((s.mode.as_str(), s.stop.as_str()), ("controlled_floating", "duration"));
    assert!((s.duration_s - 150.0).abs() < 1e-9);
    assert!(s.final_ee_error_m < 0.01, "final end-effector error {} m", s.final_ee_error_m);
    assert!(s.max_ee_error_after_reach_m < 0.01);
    // The base flew ~5 m to its stand-off point; tracking stays within 0.2 m while the IK
    // lets it help the arm, and thrust stayed within the 20 N / 5 N m limits.
    assert!((s.base_displacement_m - 5.1).abs() < 0.3, "{}", s.base_displacement_m);
    assert!(s.max_base_position_error_m < 0.2 && s.max_base_attitude_error_rad < 0.05);
    assert!(s.max_base_force_n <= 20.0 + 1e-9 && s.max_base_torque_nm <= 5.0 + 1e-9);
    // Δv = ∫|F| dt / m and the propellant I / (Isp g0), recomputed from the reported impulse;
    // the rocket equation of that Δv is below it by the fraction Δv / (2 Isp g0) to first order.
    let (mass, c) = (550.0, 220.0 * 9.80665);
    assert!((s.base_delta_v_mps - s.base_force_impulse_ns / mass).abs() < 1e-12);
    let propellant = s.base_force_impulse_ns / c;
    assert!((s.propellant_kg - propellant).abs() <= 1e-15 * propellant && s.propellant_kg > 0.0);
    let rocket = mass * (1.0 - (-s.base_delta_v_mps / c).exp());
    let gap = (propellant - rocket) / propellant;
    assert!((gap - s.base_delta_v_mps / (2.0 * c)).abs() < 1e-3 * gap, "{gap}");
    assert!(s.max_arm_reaction_force_n > 0.0 && s.max_joint_torque_nm > 0.0);
}

#[test]
fn mode_comparison_free_floating_uses_no_thrust_and_drifts_free_flying_holds() {
    let capture = Scenario::default_capture();
    let floating = fly(&capture, Some(OperationMode::FreeFloating));
    let flying = fly(&capture, Some(OperationMode::FreeFlying));
    let controlled = fly(&capture, Some(OperationMode::ControlledFloating));
    assert_eq!(floating.base_delta_v_mps, 0.0);
    assert_eq!(floating.max_base_force_n, 0.0);
    assert!(floating.base_attitude_change_rad.to_degrees() > 1.0, "the base reacts to the arm");
    assert!(floating.base_displacement_m > 1e-3);
    assert!(flying.base_displacement_m < 1e-3 && flying.base_attitude_change_rad.to_degrees() < 0.1);
    assert!(flying.base_delta_v_mps > 0.0);
    for s in [&floating, &flying, &controlled] {
        assert!(s.final_ee_error_m < 0.01, "{}: {} m", s.mode, s.final_ee_error_m);
    }
}

#[test]
fn mode_switch_to_free_floating_hands_over_smoothly_then_stops_the_thrusters() {
    let mut s = Scenario::default_capture();
    s.simulation.duration = 20.0;
    s.simulation.log_every = 1;
    s.mode.switches.push(cfsr::mission::ModeSwitch { t: 10.0, mode: OperationMode::FreeFloating });
    let wrenches = |s: &Scenario| {
        let mut out = Vec::new();
        Mission::new(s)
            .unwrap()
            .run(None, &mut |x| {
                out.push((x.t, x.mode, x.control.tau[..6].iter().map(|f| f.abs()).fold(0.0, f64::max)));
                Ok(())
            })
            .unwrap();
        out
    };
    // Over `mode.handover_time_s` (5 s) the base wrench blends to zero with the minimum-jerk
    // weight: no step at the switch, zero from the end of the handover on.
    let blended = wrenches(&s);
    assert!(blended.iter().filter(|(t, _, _)| *t < 10.0).any(|(_, _, f)| *f > 0.0));
    let switch = blended.iter().position(|(t, _, _)| *t >= 10.0).unwrap();
    let (before, at_switch) = (blended[switch - 1].2, blended[switch].2);
    assert!(at_switch > 0.0 && (at_switch - before).abs() < 0.05 * before, "{before} → {at_switch}");
    assert!(blended.iter().filter(|(t, _, _)| *t >= 10.0).all(|(_, m, _)| *m == "free_floating"));
    assert!(blended.iter().filter(|(t, _, _)| *t >= 15.0).all(|(_, _, f)| *f == 0.0));
    // Without a handover the thrusters stop at the switch.
    s.mode.handover_time_s = 0.0;
    let sudden = wrenches(&s);
    assert!(sudden.iter().filter(|(t, _, _)| *t >= 10.0).all(|(_, m, f)| *m == "free_floating" && *f == 0.0));
}

#[test]
fn scenario_errors_name_the_key() {
    let cases = [
        ("[simulation]\ndt = 0.0\n", "simulation.dt"),
        ("[simulation]\nstep = 0.1\n", "unknown key `simulation.step`"),
        ("colour = 1\n", "unknown key `colour`"),
        ("[mode]\ninitial = \"hovering\"\n", "mode.initial"),
        ("[[mode.switches]]\nt = 3.0\nmode = \"drifting\"\n", "mode.switches[0].mode"),
        ("[base]\nstart_attitude = [0.0, 0.0, 0.0, 2.0]\n", "base.start_attitude"),
        ("[environment]\nrelative_gravity = \"quadratic\"\n", "environment.relative_gravity"),
        ("[arm]\ntask = \"wave\"\n", "arm.task"),
        ("[arm]\ntask = \"joints\"\n", "arm.joint_targets"),
        ("[limits]\nbase_force = -1.0\n", "limits.base_force"),
        ("[target]\nsize = [1.0, 0.0, 1.0]\n", "target.size"),
        ("[simulation]\nduration = \"long\"\n", "duration"),
    ];
    for (text, key) in cases {
        let err = Scenario::from_toml(text, None).unwrap_err().to_string();
        assert!(err.contains(key), "{text:?}: {err}");
    }
    let mut s = Scenario::default();
    s.arm.initial_joints = Some(vec![0.0; 3]);
    assert!(Mission::new(&s).err().unwrap().to_string().contains("arm.initial_joints"));
    s = Scenario::default();
    s.robot.end_effector = Some("gripper".into());
    assert!(Mission::new(&s).err().unwrap().to_string().contains("robot.end_effector"));
    s = Scenario::default();
    s.robot.urdf = Some("/nonexistent/robot.urdf".into());
    assert!(Mission::new(&s).is_err());
    // The defaults round-trip through TOML.
    let again = Scenario::from_toml(&Scenario::default().to_toml(), None).unwrap();
    assert_eq!(again, Scenario::default());
}

/// An observer that watches nothing.
struct Quiet;

impl cfsr::mission::RunObserver for Quiet {
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        Ok(())
    }

    fn sample(&mut self, _sample: &cfsr::mission::StepSample) -> Result<(), MissionError> {
        Ok(())
    }
}

/// An observer that stops the run at step `.0`.
struct FailAtStep(usize);

impl cfsr::mission::RunObserver for FailAtStep {
    fn step(&mut self, k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        if k >= self.0 {
            Err(MissionError::Stopped { by: format!("the observer at step {k}") })
        } else {
            Ok(())
        }
    }

    fn sample(&mut self, _sample: &cfsr::mission::StepSample) -> Result<(), MissionError> {
        Ok(())
    }
}

/// An observer that asks for the per-step series.
struct WantsSeries;

impl cfsr::mission::RunObserver for WantsSeries {
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        Ok(())
    }

    fn sample(&mut self, _sample: &cfsr::mission::StepSample) -> Result<(), MissionError> {
        Ok(())
    }

    fn wants_series(&self) -> bool {
        true
    }
}

#[test]
fn the_per_step_series_is_kept_only_when_asked_for_and_the_summary_is_the_same() {
    let mut s = Scenario::default_capture();
    s.simulation.duration = 10.0;
    s.arm.reach_end = 8.0;
    let mission = Mission::new(&s).unwrap();
    let (plain, none) = mission.run_observed(None, None, &mut Quiet).unwrap();
    assert!(none.is_none(), "a run keeps no series unless asked");
    assert!(mission.run(None, &mut |_| Ok(())).unwrap().1.is_none());
    let (kept, series) = mission.run_observed(None, None, &mut WantsSeries).unwrap();
    let series = series.expect("the series asked for");
    assert_eq!(plain, kept);
    assert_eq!(series.t.len(), cfsr::mission::step_count(&s).unwrap() + 1);
    // The post-reach peak, kept as a running maximum, is that of the series.
    let after = series.t.iter().zip(&series.ee_error_m).filter(|(t, _)| **t >= s.arm.reach_end);
    let peak = after.fold(0.0, |a: f64, (_, e)| a.max(*e));
    assert!(peak > 0.0 && kept.max_ee_error_after_reach_m == peak, "{} vs {peak}", kept.max_ee_error_after_reach_m);
}

#[test]
fn a_run_that_fails_still_leaves_a_finished_mcap_file() {
    let mut s = Scenario::default_capture();
    s.simulation.duration = 5.0;
    s.simulation.log_every = 1;
    // A step longer than the closed loops allow is refused before the run (and before the log).
    let path = std::env::temp_dir().join(format!("cfsr_failed_run_{}.mcap", std::process::id()));
    let mut coarse = s.clone();
    coarse.simulation.dt = 0.1;
    coarse.gains.joints_wn = 1e3;
    assert!(cfsr::mission::run_logged(&coarse, &path, None, &mut Quiet).is_err());
    // A run stopped by its observer (as by a closed output) still finishes the log.
    let result = cfsr::mission::run_logged(&s, &path, None, &mut FailAtStep(3));
    assert!(result.is_err(), "the run must stop: {result:?}");
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a finished file has a summary section");
    assert!(summary.channels.values().any(|c| c.topic == "/state"));
    let messages = mcap::MessageStream::new(&bytes).unwrap().count();
    assert!(messages > 0);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn a_live_run_steps_switches_mode_and_ends_like_the_batch_run() {
    use cfsr::mission::MissionRun;
    let mut s = Scenario::default_capture();
    s.simulation.duration = 20.0;
    let mission = Mission::new(&s).unwrap();
    // Set before the first step, a mode is that of the whole run (and of its summary).
    let mut run = MissionRun::new(mission.clone(), None).unwrap();
    run.set_mode(Some(OperationMode::FreeFloating));
    while !run.is_finished() {
        run.evaluate(None).unwrap();
        if !run.is_finished() {
            run.advance(None).unwrap();
        }
    }
    assert_eq!(run.step_index(), run.steps());
    assert_eq!(run.finish().0, fly(&s, Some(OperationMode::FreeFloating)));
    // Switched live at step 500 (t = 10 s): the base wrench hands over to zero over
    // `mode.handover_time_s` from the one before (no step), and is zero after it.
    let mut run = MissionRun::new(mission, None).unwrap();
    for _ in 0..500 {
        run.evaluate(None).unwrap();
        run.advance(None).unwrap();
    }
    let largest = |tau: &[f64]| tau[..6].iter().map(|f| f.abs()).fold(0.0, f64::max);
    let before = largest(&run.evaluate(None).unwrap().control.tau);
    assert!(before > 1e-6);
    run.advance(None).unwrap();
    run.set_mode(Some(OperationMode::FreeFloating));
    let sample = run.evaluate(None).unwrap();
    let at_switch = largest(&sample.control.tau);
    assert_eq!(sample.mode, "free_floating");
    assert!((at_switch - before).abs() < 0.05 * before, "{before} → {at_switch}");
    let mut last = at_switch;
    for _ in 0..(s.mode.handover_time_s / s.simulation.dt).round() as usize {
        run.advance(None).unwrap();
        last = largest(&run.evaluate(None).unwrap().control.tau);
    }
    assert_eq!(last, 0.0, "the base wrench after the handover");
    let unknown = "drifting".parse::<OperationMode>().unwrap_err().to_string();
    assert_eq!(
        unknown,
        "unknown operation mode: expected one of \"controlled_floating\", \"free_flying\", \"free_floating\""
    );
    run.advance(None).unwrap();
    assert!(run.advance(None).unwrap_err().to_string().contains("evaluated step"), "advance needs an evaluation first");
}

/// Runs `run` to its end; the first error.
fn fly_live(run: &mut cfsr::mission::MissionRun) -> Result<(), MissionError> {
    while !run.is_finished() {
        run.evaluate(None)?;
        if !run.is_finished() {
            run.advance(None)?;
        }
    }
    Ok(())
}

#[test]
fn a_step_past_a_physical_bound_stops_the_run_naming_the_time_and_the_cause() {
    use cfsr::mission::{Divergence, MissionRun, MAX_BASE_DISTANCE_M, MAX_BASE_SPEED_MPS, MAX_JOINT_RATE};
    let mut s = Scenario::default();
    s.simulation.duration = 2.0;
    let mission = Mission::new(&s).unwrap();
    let dt = s.simulation.dt;
    // The default scenario stays inside every bound.
    fly_live(&mut MissionRun::new(mission.clone(), None).unwrap()).unwrap();
    // A base thrown at twice the speed bound along x: the first step leaves the envelope.
    let mut run = MissionRun::new(mission.clone(), Some(OperationMode::FreeFloating)).unwrap();
    let (q0, mut v) = (run.q().to_vec(), run.v().to_vec());
    v[0] = 2.0 * MAX_BASE_SPEED_MPS;
    run.set_state(&q0, &v).unwrap();
    let err = fly_live(&mut run).unwrap_err();
    match &err {
        MissionError::Diverged { t_s, cause: Divergence::BaseSpeed { speed_mps, limit_mps } } => {
            assert!((t_s - dt).abs() < 1e-12, "{err}");
            // Free floating with no environment: the base keeps (about) its speed over one step.
            assert!((speed_mps / (2.0 * MAX_BASE_SPEED_MPS) - 1.0).abs() < 0.05, "{err}");
            assert_eq!(*limit_mps, MAX_BASE_SPEED_MPS);
        }
        other => panic!("expected a base-speed divergence, got {other:?}"),
    }
    let text = err.to_string();
    assert!(text.contains(&format!("t = {dt:.3} s")) && text.contains("reduce simulation.dt or the gains"), "{text}");
    // The failed step left the state it started from.
    assert_eq!((run.t(), run.q(), run.v()), (0.0, &q0[..], &v[..]));
    // A base beyond the distance bound (at rest) and a joint beyond the rate bound.
    let mut far = q0.clone();
    far[0] = 1.5 * MAX_BASE_DISTANCE_M;
    let mut run = MissionRun::new(mission.clone(), Some(OperationMode::FreeFloating)).unwrap();
    run.set_state(&far, &vec![0.0; v.len()]).unwrap();
    let err = fly_live(&mut run).unwrap_err();
    assert!(matches!(err, MissionError::Diverged { cause: Divergence::BaseDistance { .. }, .. }), "{err:?}");
    // (The joint turns 2e3 rad/s: steps of 1e-5 s keep each step's rotation small.)
    s.simulation.dt = 1e-5;
    s.simulation.duration = 1e-3;
    let mut spin = vec![0.0; v.len()];
    spin[6 + 2] = 2.0 * MAX_JOINT_RATE;
    let mut run = MissionRun::new(Mission::new(&s).unwrap(), Some(OperationMode::FreeFloating)).unwrap();
    run.set_state(&q0, &spin).unwrap();
    let err = fly_live(&mut run).unwrap_err();
    assert!(matches!(err, MissionError::Diverged { cause: Divergence::JointRate { joint: 2, .. }, .. }), "{err:?}");
    assert!(std::error::Error::source(&err).is_none());
}

/// The actuator example (docs/actuators.md#missions): 12 thrusters and a 4-wheel pyramid.
const ACTUATORS: &str = include_str!("../examples/scenarios/actuators.toml");

/// The example without its wheels (thrusters only) or without its thrusters (wheels only).
fn without(kind: &str) -> String {
    let mut parts = ACTUATORS.split("\n[[").map(str::to_owned).collect::<Vec<_>>();
    parts.retain(|p| !p.starts_with(&format!("actuators.{kind}]]")));
    parts.join("\n[[")
}

fn scenario(text: &str) -> Scenario {
    Scenario::from_toml(text, None).unwrap()
}

#[test]
fn the_default_task_flies_on_thrusters_and_wheels_and_free_floating_fires_none() {
    let both = fly(&scenario(ACTUATORS), None);
    let thrusters = fly(&scenario(&without("reaction_wheel")), None);
    for s in [&both, &thrusters] {
        assert!(s.final_ee_error_m < 0.01 && s.max_ee_error_after_reach_m < 0.01, "{s:?}");
        assert!(s.thruster_firings > 0);
        // Each step's net force is at most the sum of its firings' thrusts (all at one Isp), so
        // the thrusters burn at least the propellant of the net force impulse.
        let net = s.base_force_impulse_ns / (220.0 * 9.80665);
        assert!(s.propellant_kg >= net && s.propellant_kg < 3.0 * net, "{} vs {net}", s.propellant_kg);
        // Each thruster pushes at most 10 N for the whole step: no more than two per axis and sign.
        assert!(s.max_base_force_n <= 2.0 * 10.0 * 3f64.sqrt() + 1e-9, "{}", s.max_base_force_n);
    }
    // The wheels take the moments the thruster pairs made: less propellant, fewer firings.
    assert!(both.propellant_kg < thrusters.propellant_kg, "{} vs {}", both.propellant_kg, thrusters.propellant_kg);
    assert!(both.thruster_firings < thrusters.thruster_firings);
    assert!(both.peak_wheel_speed_rad_s > 1.0 && both.peak_wheel_speed_rad_s <= 600.0 + 1.0);
    assert_eq!((thrusters.peak_wheel_speed_rad_s, thrusters.wheel_saturated_s), (0.0, 0.0));
    let free = fly(&scenario(ACTUATORS), Some(OperationMode::FreeFloating));
    assert_eq!((free.thruster_firings, free.propellant_kg, free.max_base_force_n), (0, 0.0, 0.0));
    // No motor torque: a wheel's speed relative to the base only follows the base's turn.
    assert!(free.peak_wheel_speed_rad_s < 0.2, "{}", free.peak_wheel_speed_rad_s);
}

#[test]
fn wheels_alone_hold_the_attitude_and_leave_the_translation_free() {
    // Free-flying with the wheels only: the base turns far less than free-floating while the arm
    // reaches (the wheels' 0.2 N m are below the arm's peak reaction, so not zero), and its
    // translation is free: it drifts, where the thrusters hold it.
    let flying = |text: &str| text.replace("[actuators]", "[mode]\ninitial = \"free_flying\"\n\n[actuators]");
    let wheels = fly(&scenario(&flying(&without("thruster"))), None);
    let free = fly(&scenario(&flying(&without("thruster"))), Some(OperationMode::FreeFloating));
    let held = fly(&scenario(&flying(ACTUATORS)), None);
    eprintln!(
        "base rotation {:.4} (wheels) vs {:.4} rad (free-floating), displacement {:.3} (wheels) vs {:.4} m (thrusters too)",
        wheels.base_attitude_change_rad, free.base_attitude_change_rad, wheels.base_displacement_m, held.base_displacement_m
    );
    assert_eq!((wheels.thruster_firings, wheels.propellant_kg), (0, 0.0));
    assert!(wheels.base_attitude_change_rad < 0.25 * free.base_attitude_change_rad);
    assert!(wheels.base_displacement_m > 10.0 * held.base_displacement_m);
    assert!(wheels.peak_wheel_speed_rad_s > 1.0 && wheels.wheel_saturated_s > 0.0);
}

#[test]
fn actuator_errors_name_the_key() {
    let text = ACTUATORS;
    let cases = [
        (
            text.replacen("direction = [1.0, 0.0, 0.0]", "direction = [1.0, 1.0, 0.0]", 1),
            "actuators.thruster[0].direction",
        ),
        (
            text.replacen("direction = [1.0, 0.0, 0.0]", "direction = [0.0, 0.0, 0.0]", 1),
            "actuators.thruster[0].direction",
        ),
        (text.replacen("min_on_time = 0.01", "min_on_time = 0.5", 1), "actuators.thruster[0].min_on_time"),
        (text.replacen("max_thrust = 10.0", "max_thrust = -1.0", 1), "actuators.thruster[0].max_thrust"),
        (text.replacen("max_thrust = 10.0\n", "", 1), "actuators.thruster[0].max_thrust"),
        (text.replacen("isp = 220.0", "isp = 0.0", 1), "actuators.thruster[0].isp"),
        (text.replacen("model = \"layout\"", "model = \"ideal\"", 1), "actuators.model"),
        (text.replacen("model = \"layout\"", "model = \"jets\"", 1), "actuators.model"),
        (text.split("\n[[").next().unwrap().to_owned(), "actuators.thruster"),
        (text.replacen("inertia = 0.05", "inertia = -0.05", 1), "actuators.reaction_wheel[0].inertia"),
        (text.replacen("inertia = 0.05", "inertia = 500.0", 1), "actuators.reaction_wheel[0].inertia"),
        (text.replacen("axis = [0.816", "axis = [0.9", 1), "actuators.reaction_wheel[0].axis"),
        (text.replacen("max_speed = 600.0\n", "", 1), "actuators.reaction_wheel[0].max_speed"),
        (text.replacen("max_torque = 0.2", "max_torque = 0.0", 1), "actuators.reaction_wheel[0].max_torque"),
        // No z force (only the x and y thrusters); without wheels, no moment about x or y either.
        (
            ACTUATORS.split("\n[[").filter(|p| !p.contains("direction = [0.0, 0.0,")).collect::<Vec<_>>().join("\n[["),
            "actuators.thruster",
        ),
        (
            without("reaction_wheel").replacen(
                "\n[[actuators.thruster]]\nposition = [-0.6, 0.6, 0.0]",
                "\n[[actuators.x]]\n",
                0,
            ),
            "actuators.thruster",
        ),
        // Wheels do not fly a free-target capture.
        (text.replacen("[actuators]", "[target]\ndynamics = \"free\"\n\n[actuators]", 1), "actuators.reaction_wheel"),
    ];
    for (k, (toml, key)) in cases.into_iter().enumerate() {
        let e = Scenario::from_toml(&toml, None).and_then(|s| {
            Mission::new(&s).map(|_| s).map_err(|e| match e {
                MissionError::Scenario(s) => s,
                other => panic!("{key}: {other}"),
            })
        });
        if k == 15 {
            // The thruster-only layout itself is valid.
            assert!(e.is_ok(), "{e:?}");
            continue;
        }
        let e = e.expect_err(key);
        assert_eq!(e.key(), Some(key), "{e}");
    }
}

#[test]
fn the_reach_starts_without_a_step_in_the_base_wrench() {
    // The reach starts (t = 70 s) from the end effector as the base carries it, and the command
    // hands over from the approach law over `mode.handover_time_s`: the base force and moment
    // change by a small amount per step there and stay off their 20 N / 5 N m limits.
    let mut s = Scenario::default();
    (s.simulation.duration, s.simulation.log_every) = (80.0, 1);
    let mut wrenches = Vec::new();
    Mission::new(&s)
        .unwrap()
        .run(None, &mut |x| {
            let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
            wrenches.push((x.t, norm(&x.control.tau[..3]), norm(&x.control.tau[3..6])));
            Ok(())
        })
        .unwrap();
    let window: Vec<_> = wrenches.iter().filter(|(t, _, _)| (69.0..80.0).contains(t)).collect();
    let jump_f = window.windows(2).map(|w| (w[1].1 - w[0].1).abs()).fold(0.0, f64::max);
    let jump_m = window.windows(2).map(|w| (w[1].2 - w[0].2).abs()).fold(0.0, f64::max);
    let (peak_f, peak_m) = window.iter().fold((0.0f64, 0.0f64), |(f, m), w| (f.max(w.1), m.max(w.2)));
    eprintln!("reach start: peak {peak_f:.2} N / {peak_m:.2} N m, largest step {jump_f:.3} N / {jump_m:.3} N m");
    assert!(peak_f < 15.0 && peak_m < 3.0, "{peak_f} N, {peak_m} N m");
    assert!(jump_f < 1.0 && jump_m < 0.2, "{jump_f} N, {jump_m} N m per step");
}
