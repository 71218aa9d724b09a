//! `docs/scenario.md` is the generated reference, and the key table covers every field of the
//! scenario types.

use std::collections::BTreeSet;

use cfsr::core::control::OperationMode;
use cfsr::mission::{
    scenario_reference_markdown, BodyOverride, DragSpec, ModeSwitch, ReactionWheelSpec, Scenario, SrpSpec,
    TargetDynamics, ThrusterSpec, FIELDS,
};

/// `robot.bodies.NAME.LEAF` as the key table writes it, `robot.bodies.<name>.LEAF`.
fn named_table_key(key: &str) -> String {
    match key.strip_prefix("robot.bodies.").and_then(|rest| rest.split_once('.')) {
        Some((_, leaf)) => format!("robot.bodies.<name>.{leaf}"),
        None => key.to_owned(),
    }
}

/// Dotted keys of every leaf of `table` (`a.b[].c` for arrays of tables).
fn leaf_keys(prefix: &str, table: &toml::Table, out: &mut BTreeSet<String>) {
    for (name, value) in table {
        let key = if prefix.is_empty() { name.clone() } else { format!("{prefix}.{name}") };
        match value {
            toml::Value::Table(t) => leaf_keys(&key, t, out),
            toml::Value::Array(items) if items.iter().all(toml::Value::is_table) && !items.is_empty() => {
                for item in items {
                    leaf_keys(&format!("{key}[]"), item.as_table().unwrap(), out);
                }
            }
            _ => {
                out.insert(named_table_key(&key));
            }
        }
    }
}

#[test]
fn the_reference_page_is_the_generated_text() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.md");
    let generated = scenario_reference_markdown();
    if std::env::var_os("CFSR_WRITE_DOCS").is_some() {
        std::fs::write(path, &generated).unwrap();
    }
    let page = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        page == generated,
        "docs/scenario.md differs from scenario_reference_markdown(); regenerate it with \
         CFSR_WRITE_DOCS=1 cargo test --test validation the_reference_page"
    );
    for field in FIELDS {
        assert!(page.contains(&format!("| `{}` |", field.key)), "{} missing from the page", field.key);
    }
}

#[test]
fn every_field_of_the_scenario_types_has_exactly_one_descriptor() {
    // Every optional key set, one mode switch: the serialised scenario holds every key.
    let mut s = Scenario::default();
    s.robot.urdf = Some("robot.urdf".into());
    s.robot.end_effector = Some("tool".into());
    s.orbit.a = Some(7.0e6);
    s.arm.initial_joints = Some(vec![0.0; 7]);
    s.arm.joint_targets = Some(vec![0.1; 7]);
    s.limits.joint_torque = Some(10.0);
    s.output.mcap = Some("run.mcap".into());
    s.target.dynamics = TargetDynamics::Free;
    s.capture.close_time = Some(45.0);
    s.capture.load_limit_force = Some(20.0);
    s.environment.drag = Some(DragSpec::default());
    s.environment.srp = Some(SrpSpec::default());
    s.capture.load_limit_torque = Some(20.0);
    s.robot.bodies.insert(
        "base".into(),
        BodyOverride { mass: Some(500.0), com: Some([0.0; 3]), inertia: Some([100.0, 110.0, 120.0, 0.0, 0.0, 0.0]) },
    );
    s.mode.switches.push(ModeSwitch { t: 10.0, mode: OperationMode::FreeFloating });
    s.actuators.thruster.push(ThrusterSpec {
        position: [0.0; 3],
        direction: [1.0, 0.0, 0.0],
        max_thrust: 1.0,
        min_on_time: 0.0,
        isp: 220.0,
        magnitude_error: 0.0,
        misalignment: [0.0; 3],
    });
    s.actuators.reaction_wheel.push(ReactionWheelSpec {
        axis: [0.0, 0.0, 1.0],
        inertia: 0.1,
        max_torque: 0.1,
        max_speed: 100.0,
        viscous_friction: 0.0,
        coulomb_friction: 0.0,
    });
    s.actuators.dump_threshold_nms = Some(1.0);
    let table: toml::Table = toml::from_str(&s.to_toml()).unwrap();
    let mut serialised = BTreeSet::new();
    leaf_keys("", &table, &mut serialised);
    let described: BTreeSet<String> = FIELDS.iter().map(|f| f.key.to_owned()).collect();
    assert_eq!(described.len(), FIELDS.len(), "a key is described twice");
    assert_eq!(serialised, described, "serde fields vs key table");
    // The full scenario is valid and round-trips.
    assert_eq!(Scenario::from_toml(&s.to_toml(), None).unwrap(), s);
}

#[test]
fn the_example_scenarios_are_valid() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 1, "no example scenario in {dir}");
}
