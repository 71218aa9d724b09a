//! Scenario values: every key's range, generated from the key table, and the rules between
//! keys (orbit below the surface, step against the closed-loop rates, lengths).

use cfsr::mission::{Field, Kind, Limit, Mission, Scenario, ScenarioError, FIELDS};

/// The body named in the documents of `KEY.<name>.LEAF` fields (the default servicer's base).
const BODY: &str = "base";

/// The key of `field` as a document names it (`<name>` replaced by [`BODY`]).
fn concrete_key(field: &Field) -> String {
    field.key.replace("<name>", BODY)
}

/// A TOML document that sets only `field` to `value` (a mode switch gets a valid partner key).
fn document(field: &Field, value: &str) -> String {
    if let Some((table, leaf)) = field.key.split_once(".<name>.") {
        return format!("[{table}.{BODY}]\n{leaf} = {value}\n");
    }
    match field.key.split_once('.') {
        None => format!("{} = {value}\n", field.key),
        Some((section, leaf)) => match leaf.split_once("[].") {
            None => format!("[{section}]\n{leaf} = {value}\n"),
            Some((list, item)) => {
                // Valid values of the entry's other required keys.
                let required: &[(&str, &str)] = match list {
                    "switches" => &[("t", "1.0"), ("mode", "\"free_floating\"")],
                    "reaction_wheel" => &[
                        ("axis", "[0.0, 0.0, 1.0]"),
                        ("inertia", "0.1"),
                        ("max_torque", "0.1"),
                        ("max_speed", "100.0"),
                    ],
                    _ => &[("position", "[0.0, 0.0, 0.0]"), ("direction", "[1.0, 0.0, 0.0]"), ("max_thrust", "1.0")],
                };
                let partners: String =
                    required.iter().filter(|(k, _)| *k != item).map(|(k, v)| format!("{k} = {v}\n")).collect();
                format!("[[{section}.{list}]]\n{item} = {value}\n{partners}")
            }
        },
    }
}

/// A value just outside `limit` (below a lower bound when `lower`).
fn just_outside(limit: Limit, lower: bool) -> Option<f64> {
    let step = |m: f64| (m.abs() * 1e-9).max(1e-9);
    match (limit, lower) {
        (Limit::Unbounded, _) => None,
        (Limit::Inclusive(m), true) => Some(m - step(m)),
        (Limit::Inclusive(m), false) => Some(m + step(m)),
        (Limit::Exclusive(m), _) => Some(m),
    }
}

/// TOML text of a float that round-trips exactly.
fn float(x: f64) -> String {
    format!("{x:?}")
}

/// Values of the wrong type, length or range for `field`.
fn bad_values(field: &Field) -> Vec<String> {
    let mut bad = Vec::new();
    let numbers = ["nan".to_owned(), "inf".to_owned(), "-inf".to_owned()];
    let outside = |min: Limit, max: Limit| -> Vec<String> {
        [just_outside(min, true), just_outside(max, false)].into_iter().flatten().map(float).collect()
    };
    match field.kind {
        Kind::Real { min, max } => {
            bad.extend(numbers.iter().cloned());
            bad.extend(outside(min, max));
            bad.extend(["\"1.0\"".to_owned(), "[1.0]".to_owned(), "true".to_owned()]);
        }
        Kind::Vector { len, min, max } => {
            bad.push(format!("[{}]", vec!["0.5"; len + 1].join(", ")));
            bad.push(format!("[{}]", vec!["0.5"; len - 1].join(", ")));
            bad.push("[0.5, 0.5, 0.5, 99, 12345]".to_owned());
            for k in 0..len {
                for x in numbers.iter().cloned().chain(outside(min, max)) {
                    let mut v = vec!["0.5".to_owned(); len];
                    v[k] = x;
                    bad.push(format!("[{}]", v.join(", ")));
                }
            }
            bad.extend(["0.5".to_owned(), "[\"a\", 0.5, 0.5]".to_owned()]);
        }
        Kind::Quaternion => {
            bad.extend(
                ["[0.0, 0.0, 0.0, 2.0]", "[0.0, 0.0, 1.0]", "[0.0, 0.0, 0.0, 1.0, 0.0]", "[nan, 0.0, 0.0, 1.0]"]
                    .map(str::to_owned),
            );
            bad.extend(["[0.0, 0.0, 0.0, inf]", "[0.0, 0.0, 0.0, 1.000002]", "1.0"].map(str::to_owned));
        }
        Kind::List { min, max } => {
            for x in numbers.iter().cloned().chain(outside(min, max)) {
                bad.push(format!("[{x}, 0.0]"));
                bad.push(format!("[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, {x}]"));
            }
            bad.extend(["0.0".to_owned(), "[\"a\"]".to_owned()]);
        }
        Kind::Count { min, max } => {
            bad.extend([(min - 1).to_string(), (max + 1).to_string(), "1.5".into(), "\"5\"".into()]);
        }
        Kind::Flag => bad.extend(["1", "\"true\"", "nan"].map(str::to_owned)),
        Kind::Choice(names) => {
            bad.extend(["\"bogus\"", "\"\"", "3", "[\"off\"]"].map(str::to_owned));
            bad.push(format!("\"{}\"", names[0].to_uppercase()));
            bad.push(format!("\" {}\"", names[0]));
        }
        Kind::Text(max) => bad.extend([format!("\"{}\"", "n".repeat(max + 1)), "5".into()]),
        Kind::Path => bad.extend(["\"\"".to_owned(), "5".to_owned()]),
        Kind::Epoch => bad.extend(
            ["\"2026-01-01\"", "\"2026-02-30T00:00:00Z\"", "\"2026-01-01T00:00:00\"", "\"1969-12-31T23:59:59Z\"", "5"]
                .map(str::to_owned),
        ),
    }
    bad
}

/// The key an error names, with any `[k]` index removed (`a.b[3]` → `a.b`, `a.b[0].c` → `a.b[].c`).
fn base_key(e: &ScenarioError) -> String {
    let key = e.key().unwrap_or_default();
    let mut out = String::new();
    let mut skipping = false;
    for c in key.chars() {
        match c {
            '[' => {
                skipping = true;
                out.push('[');
            }
            ']' => {
                skipping = false;
                out.push(']');
            }
            _ if skipping => {}
            c => out.push(c),
        }
    }
    out.strip_suffix("[]").map(str::to_owned).unwrap_or(out)
}

#[test]
fn every_key_rejects_values_outside_its_range_naming_the_key() {
    let mut checked = 0;
    for field in FIELDS {
        for value in bad_values(field) {
            let text = document(field, &value);
            let err = match Scenario::from_toml(&text, None) {
                Ok(_) => panic!("accepted {text:?}"),
                Err(e) => e,
            };
            let message = err.to_string();
            let key = concrete_key(field);
            assert_eq!(base_key(&err), key, "{text:?}: {message}");
            assert!(message.contains(key.split("[]").next().unwrap()), "{text:?}: {message}");
            assert!(!message.contains('\n') && message.len() < 400, "{text:?}: {message}");
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked}");
}

#[test]
fn the_defaults_are_valid_and_values_just_inside_a_range_are_accepted() {
    Scenario::default().validate().unwrap();
    Scenario::default_capture().validate().unwrap();
    for text in [
        "[orbit]\naltitude = 1.0\n",
        "[orbit]\na = 7.0e6\ne = 0.05\ni = 3.141592653589793\nraan = -6.283185307179586\n",
        "[simulation]\ndt = 0.1\n",
        "[simulation]\nlog_every = 1\n",
        "[gains]\njoint_limit = 0.0\n",
        "[arm]\ninitial_joints = [0, 0, 0, 0, 0, 0, 0]\n",
        "[target]\nangular_velocity = [0, 0, 1]\n",
    ] {
        Scenario::from_toml(text, None).unwrap_or_else(|e| panic!("{text:?}: {e}"));
    }
}

/// The error for `text`, which must name every key of `keys`.
fn rejected(text: &str, keys: &[&str]) -> String {
    let message = Scenario::from_toml(text, None).expect_err(text).to_string();
    for key in keys {
        assert!(message.contains(key), "{text:?}: {message}");
    }
    message
}

#[test]
fn a_step_longer_than_the_fastest_closed_loop_allows_is_an_error_before_the_run() {
    let m = rejected("[simulation]\ndt = 150.0\nduration = 150.0\n", &["simulation.dt", "gains.velocity"]);
    assert!(m.contains("at most 0.5 / 5 = 0.1 s"), "{m}");
    rejected("[simulation]\ndt = 0.2\n", &["simulation.dt", "gains.velocity", "0.1 s"]);
    rejected("[simulation]\ndt = 0.05\n[gains]\njoints_wn = 40.0\n", &["simulation.dt", "gains.joints_wn"]);
    rejected("[simulation]\ndt = 0.01\n[gains]\nbase_attitude_wn = 100.0\n", &["gains.base_attitude_wn"]);
    rejected("[simulation]\ndt = 1.0\nduration = 0.5\n[gains]\nvelocity = 0.1\njoints_wn = 0.1\ntask = 0.1\nbase_position_wn = 0.1\nbase_attitude_wn = 0.1\n", &["simulation.dt", "simulation.duration"]);
    // Slower gains admit a longer step.
    Scenario::from_toml("[simulation]\ndt = 0.2\n[gains]\nvelocity = 2.0\njoints_wn = 2.0\n", None).unwrap();
    // The programmatic path checks the same rule.
    let mut s = Scenario::default();
    s.simulation.dt = 1.0;
    assert!(s.validate().unwrap_err().to_string().contains("simulation.dt"));
}

#[test]
fn orbits_below_the_surface_open_or_with_non_finite_elements_are_errors() {
    for alt in ["-100.0", "0.0", "-7.0e6", "nan", "inf"] {
        rejected(&format!("[orbit]\naltitude = {alt}\n"), &["orbit.altitude"]);
    }
    rejected("[orbit]\na = 6.0e6\n", &["orbit.a"]);
    rejected("[orbit]\na = 7.0e6\ne = 0.5\n", &["orbit.a", "orbit.e", "periapsis"]);
    rejected("[orbit]\na = 7.0e6\ne = 1.0\n", &["orbit.e"]);
    rejected("[orbit]\na = 7.0e6\ne = 1.5\n", &["orbit.e"]);
    // Elements are checked even when `a` is absent (they would be ignored).
    for key in ["e", "i", "raan", "argp", "nu"] {
        for x in ["nan", "inf", "-inf"] {
            rejected(&format!("[orbit]\n{key} = {x}\n"), &[&format!("orbit.{key}")]);
        }
    }
}

#[test]
fn arrays_of_the_wrong_length_and_non_finite_entries_name_the_key_and_entry() {
    let m = rejected("[target]\ngrasp_point = [0, -0.95, 0, 99, 12345]\n", &["target.grasp_point", "5 entries"]);
    assert!(m.contains("expected 3"), "{m}");
    rejected("[target]\nangular_velocity = [0.0, nan, 0.0]\n", &["target.angular_velocity[1]", "NaN"]);
    rejected("[arm]\ninitial_joints = [0, 0, 0, 0, 0, 0, 0, nan]\n", &["arm.initial_joints[7]", "NaN"]);
    rejected("[arm]\nreach_start = nan\n", &["arm.reach_start"]);
    rejected("[arm]\ninitial_joints = [0, 0]\njoint_targets = [0, 0, 0]\n", &["arm.joint_targets", "2"]);
    rejected("[base]\nstart_position = [1.0, 2.0]\n", &["base.start_position"]);
    rejected(
        "[[mode.switches]]\nt = 5.0\nmode = \"free_floating\"\n[[mode.switches]]\nt = 2.0\nmode = \"free_flying\"\n",
        &["mode.switches[1].t"],
    );
    rejected("[[mode.switches]]\nt = 5.0\n", &["mode.switches[0].mode"]);
    rejected("[[mode.switches]]\nt = 5.0\nmode = \"free_floating\"\nspeed = 2\n", &["mode.switches[0].speed"]);
    rejected("[arm]\nreach_start = 10.0\nreach_end = 5.0\n", &["arm.reach_end", "arm.reach_start"]);
}

#[test]
fn messages_are_one_short_line_with_short_numbers_and_names() {
    let long = "n".repeat(50_000);
    for text in [
        format!("name = \"{long}\"\n"),
        format!("{long} = 1\n"),
        format!("[simulation]\n{long} = 1\n"),
        format!("[mode]\ninitial = \"{long}\"\n"),
        format!("[robot]\nend_effector = \"{long}\"\n"),
    ] {
        let m = Scenario::from_toml(&text, None).unwrap_err().to_string();
        assert!(m.len() < 300 && !m.contains('\n') && m.contains('…'), "{} chars: {}", m.len(), &m[..300.min(m.len())]);
    }
    let m = rejected("[simulation]\ndt = 1e300\n", &["simulation.dt", "1e300"]);
    assert!(m.len() < 200, "{m}");
    let m = rejected("[simulation]\nduration = 0.30000000000000004e300\n", &["simulation.duration"]);
    assert!(m.len() < 200 && m.contains("e299"), "{m}");
    let m = rejected("[orbit]\ne = 1.0000000000000002\n", &["orbit.e"]);
    assert!(m.len() < 200, "{m}");
    // A name with a newline stays on one line.
    let m = rejected("[mode]\ninitial = \"a\\nb\"\n", &["mode.initial"]);
    assert!(!m.contains('\n'), "{m}");
}

#[test]
fn the_drag_and_srp_sections_reach_the_mission_environment_with_their_defaults() {
    let text = "[environment.drag]\narea_m2 = 4.0\nrho0_kg_per_m3 = 1e-12\n\n[environment.srp]\nsun_direction_eci = [0.0, 2.0, 0.0]\n";
    let s = Scenario::from_toml(text, None).unwrap();
    let mission = Mission::new(&s).unwrap();
    let env = mission.environment().unwrap();
    let drag = env.drag().unwrap();
    // The given keys, and the documented defaults for the others (docs/scenario.md).
    assert_eq!((drag.area, drag.atmosphere.reference_density, drag.drag_coefficient), (4.0, 1e-12, 2.2));
    assert_eq!((drag.atmosphere.reference_altitude, drag.atmosphere.scale_height), (500e3, 60e3));
    let srp = env.srp().unwrap();
    assert_eq!((srp.sun_direction_eci.y, srp.reflectivity, srp.sun_distance), (1.0, 1.5, 149_597_870_700.0));
    assert!(Mission::new(&Scenario::default()).unwrap().environment().unwrap().drag().is_none());
    // Keys of a sub-section are checked as any other.
    rejected("[environment.drag]\ncdd = 1.0\n", &["unknown key `environment.drag.cdd`"]);
    rejected("[environment.drag]\narea_m2 = -1.0\n", &["`environment.drag.area_m2` = -1"]);
    rejected("[environment]\ndrag = 3.0\n", &["`environment.drag`", "a table"]);
    let zero_sun = Scenario::from_toml("[environment.srp]\nsun_direction_eci = [0.0, 0.0, 0.0]\n", None).unwrap();
    let refused = Mission::new(&zero_sun).map(|_| ()).unwrap_err().to_string();
    assert!(refused.contains("environment") && refused.contains("sun direction"), "{refused}");
}
