//! The scenario reference page (`docs/scenario.md`), generated from the key table so that
//! the page and the validation cannot disagree.

use std::fmt::Write;

use toml::Value;

use super::check::{names_text, range_text};
use super::fields::{Field, Kind, FIELDS, MAX_STEP_TIMES_RATE};
use super::{DragSpec, Scenario, SrpSpec, MAX_SCENARIO_BYTES};
use crate::mission::MAX_GRASP_STEP_TIMES_RATE;

/// The default value of `key` in the built-in scenario, as TOML text.
fn default_text(defaults: &Value, field: &Field) -> String {
    let found = field.key.split('.').try_fold(defaults, |v, part| v.get(part));
    match (found, field.absent) {
        // A key of a section that is absent by default (`[environment.drag]`).
        (Some(v), Some(meaning)) => format!("`{v}` {meaning}"),
        (None, Some(meaning)) => format!("absent: {meaning}"),
        (Some(v), None) => format!("`{v}`"),
        (None, None) => "required".to_owned(),
    }
}

/// Type and accepted values of a kind, in words.
fn kind_text(field: &Field) -> String {
    let unit = "";
    match field.kind {
        Kind::Real { min, max } => format!("number in {}", range_text(min, max, unit)),
        Kind::Vector { len, min, max } => format!("{len} numbers, each in {}", range_text(min, max, unit)),
        Kind::Quaternion => "unit quaternion `[x, y, z, w]` (norm 1 within 1e-6)".to_owned(),
        Kind::List { min, max } => format!("numbers, one per joint, each in {}", range_text(min, max, unit)),
        Kind::Count { min, max } => format!("whole number in [{min}, {max}]"),
        Kind::Flag => "`true` or `false`".to_owned(),
        Kind::Choice(names) => format!("one of {}", names_text(names).replace('"', "`")),
        Kind::Text(max) => format!("text, at most {max} characters"),
        Kind::Path => "file path".to_owned(),
        Kind::Epoch => "UTC time, ISO 8601 (`YYYY-MM-DDTHH:MM:SS[.f]Z` or `±HH:MM`), 1970 to 2100".to_owned(),
    }
}

/// The Markdown of `docs/scenario.md`: every key with its type, range, unit, default and
/// meaning, then the rules that involve several keys.
pub fn scenario_reference_markdown() -> String {
    // The defaults, with those of the sections that are absent by default.
    let mut scenario = Scenario::default();
    scenario.environment.drag = Some(DragSpec::default());
    scenario.environment.srp = Some(SrpSpec::default());
    let defaults = Value::try_from(scenario).unwrap_or(Value::Table(Default::default()));
    let mut out = String::new();
    out.push_str(
        "# Scenario files\n\n\
         A scenario is a TOML file given to `cfsr run`, `cfsr compare-modes`, `cfsr.run_scenario` (Python) or \
         the browser page. `cfsr scenario` prints the built-in scenario with every key. Every key is optional: an \
         absent key takes the default below. Units are SI, angles in rad, quaternions `[x, y, z, w]`; positions \
         and velocities are in the target's Hill LVLH frame (x radial out, y along-track, z orbit normal).\n\n",
    );
    let _ = writeln!(
        out,
        "Every value is checked when the file is read: a key that is not listed here, a value of the wrong type, \
         an array of the wrong length, a number that is NaN, infinite or out of its range, and a name that is not \
         accepted are errors that name the key and the value (see [validation](validation.md)). A scenario file \
         must be a regular file of at most {MAX_SCENARIO_BYTES} bytes.\n\n\
         This page is generated from the key table in `src/mission/scenario/fields.rs` by \
         `cfsr::mission::scenario_reference_markdown()`; a test fails when the two differ."
    );
    let mut section = "";
    for field in FIELDS {
        let this = field.key.split_once('.').map_or("", |(s, _)| s);
        if this != section || field.key == FIELDS[0].key {
            section = this;
            if this.is_empty() {
                out.push_str("\n## Top level\n\n");
            } else {
                let _ = writeln!(out, "\n## `[{this}]`\n");
            }
            out.push_str("| Key | Accepted values | Unit | Default | Meaning |\n|---|---|---|---|---|\n");
        }
        let unit = if field.unit.is_empty() { "-" } else { field.unit };
        let _ = writeln!(
            out,
            "| `{}` | {} | {unit} | {} | {} |",
            field.key,
            kind_text(field),
            default_text(&defaults, field),
            field.doc
        );
    }
    let _ = write!(
        out,
        "\n## Rules between keys\n\n\
         - With `orbit.a`, the periapsis `orbit.a` (1 - `orbit.e`) must be above the Earth's equatorial radius.\n\
         - `simulation.dt` must not exceed `simulation.duration`.\n\
         - `simulation.dt` must resolve the fastest closed loop: `simulation.dt` <= {MAX_STEP_TIMES_RATE} / \
         max(`gains.base_position_wn`, `gains.base_attitude_wn`, `gains.joints_wn`, `gains.velocity`, \
         `gains.task`).\n\
         - `arm.reach_end` >= `arm.reach_start`; `base.end_time` >= `base.start_time`; mode switches in time order.\n\
         - `arm.task = \"joints\"` needs `arm.joint_targets`, with as many entries as `arm.initial_joints` when both \
         are given; the robot's joint count is checked when the mission is built.\n\
         - With a free target and `capture.close_time`, the compliant grasp's substep must resolve its fastest mode, \
         set by `capture.stiffness`, `capture.damping`, `capture.angular_stiffness`, `capture.angular_damping`, \
         `target.mass`, `target.inertia` and the end-effector body: `capture.compliant_dt` <= \
         {MAX_GRASP_STEP_TIMES_RATE} / the bound of that mode's rate, checked when the mission is built \
         ([capture](capture.md#stability)); the substeps count against the step limit \
         ([reliability](reliability.md#limits)).\n"
    );
    out
}
