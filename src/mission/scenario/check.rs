//! Validation of a scenario: every key against its [`Field`] descriptor (type, length,
//! finiteness, range), then the checks that involve several keys (orbit periapsis, step
//! against duration and the fastest closed-loop rate, time order).

use toml::{Table, Value};

use super::fields::{Field, Kind, Limit, FIELDS, MAX_STEP_TIMES_RATE};
use super::{ArmTaskKind, Scenario, ScenarioError, TargetDynamics};
use crate::input::{quote_number, quote_text};

/// Checks every key of `table` (a parsed scenario file or a serialised [`Scenario`]):
/// unknown keys, types, lengths and ranges. Integers given for number keys become floats.
pub fn check_table(table: &mut Table) -> Result<(), ScenarioError> {
    check_known_keys(table)?;
    for field in FIELDS {
        for (key, value) in values_mut(table, field) {
            match value {
                Some(v) => check_value(field, &key, v)?,
                None if field.absent.is_none() && field.key.contains("[]") => {
                    return Err(ScenarioError::WrongType {
                        key,
                        expected: expected_type(field.kind),
                        value: "nothing".into(),
                    })
                }
                None => {}
            }
        }
    }
    Ok(())
}

/// Every key of `table` names a [`Field`] (or a section or array of tables holding fields).
fn check_known_keys(table: &Table) -> Result<(), ScenarioError> {
    let has = |key: &str| FIELDS.iter().any(|f| f.key == key);
    let has_prefix = |prefix: &str| FIELDS.iter().any(|f| f.key.starts_with(prefix));
    for (name, value) in table {
        if has(name) {
            continue;
        }
        if !has_prefix(&format!("{name}.")) {
            return Err(ScenarioError::UnknownKey { key: name.clone() });
        }
        let Value::Table(section) = value else {
            return Err(ScenarioError::WrongType { key: name.clone(), expected: "a table", value: show(value) });
        };
        for (sub, value) in section {
            let key = format!("{name}.{sub}");
            if has(&key) {
                continue;
            }
            if has_prefix(&format!("{key}.<name>.")) {
                check_named_tables(&key, value)?;
                continue;
            }
            if has_prefix(&format!("{key}.")) {
                check_sub_section(&key, value)?;
                continue;
            }
            let list = format!("{key}[].");
            if !has_prefix(&list) {
                return Err(ScenarioError::UnknownKey { key });
            }
            let Value::Array(items) = value else {
                return Err(ScenarioError::WrongType { key, expected: "an array of tables", value: show(value) });
            };
            for (k, item) in items.iter().enumerate() {
                let Value::Table(entry) = item else {
                    return Err(ScenarioError::WrongType {
                        key: format!("{key}[{k}]"),
                        expected: "a table",
                        value: show(item),
                    });
                };
                if let Some(unknown) = entry.keys().find(|leaf| !has(&format!("{list}{leaf}"))) {
                    return Err(ScenarioError::UnknownKey { key: format!("{key}[{k}].{unknown}") });
                }
            }
        }
    }
    Ok(())
}

/// Checks a sub-section (`[environment.drag]`): a table whose keys are fields `KEY.LEAF`.
fn check_sub_section(key: &str, value: &Value) -> Result<(), ScenarioError> {
    let Value::Table(section) = value else {
        return Err(ScenarioError::WrongType { key: key.to_owned(), expected: "a table", value: show(value) });
    };
    match section.keys().find(|leaf| !FIELDS.iter().any(|f| f.key == format!("{key}.{leaf}"))) {
        Some(unknown) => Err(ScenarioError::UnknownKey { key: format!("{key}.{unknown}") }),
        None => Ok(()),
    }
}

/// Checks a table of named tables (`robot.bodies.<name>.mass`): each entry is a table whose
/// keys are fields `KEY.<name>.LEAF`.
fn check_named_tables(key: &str, value: &Value) -> Result<(), ScenarioError> {
    let Value::Table(named) = value else {
        return Err(ScenarioError::WrongType { key: key.to_owned(), expected: "a table", value: show(value) });
    };
    for (name, entry) in named {
        let Value::Table(entry) = entry else {
            return Err(ScenarioError::WrongType {
                key: format!("{key}.{name}"),
                expected: "a table",
                value: show(entry),
            });
        };
        if let Some(unknown) = entry.keys().find(|leaf| !FIELDS.iter().any(|f| f.key == format!("{key}.<name>.{leaf}")))
        {
            return Err(ScenarioError::UnknownKey { key: format!("{key}.{name}.{unknown}") });
        }
    }
    Ok(())
}

/// The values of `field` in `table` with their dotted keys (one per array element for
/// `a.b[].c`; `None` where absent).
fn values_mut<'t>(table: &'t mut Table, field: &Field) -> Vec<(String, Option<&'t mut Value>)> {
    let (section, leaf) = match field.key.split_once('.') {
        None => return vec![(field.key.to_owned(), table.get_mut(field.key))],
        Some(parts) => parts,
    };
    let Some(Value::Table(section_table)) = table.get_mut(section) else {
        // No section: the key is absent (an array of tables is empty).
        let absent = if leaf.contains("[]") { Vec::new() } else { vec![(field.key.to_owned(), None)] };
        return absent;
    };
    if let Some((named, item_key)) = leaf.split_once(".<name>.") {
        let Some(Value::Table(entries)) = section_table.get_mut(named) else {
            return Vec::new();
        };
        return entries
            .iter_mut()
            .map(|(name, item)| {
                (format!("{section}.{named}.{name}.{item_key}"), item.as_table_mut().and_then(|t| t.get_mut(item_key)))
            })
            .collect();
    }
    match leaf.split_once("[].") {
        // A key of a sub-section (`environment.drag.cd`): absent with its sub-section.
        None => match leaf.split_once('.') {
            Some((sub, sub_leaf)) => match section_table.get_mut(sub) {
                Some(Value::Table(t)) => vec![(field.key.to_owned(), t.get_mut(sub_leaf))],
                _ => vec![(field.key.to_owned(), None)],
            },
            None => vec![(field.key.to_owned(), section_table.get_mut(leaf))],
        },
        Some((list, item_key)) => {
            let Some(Value::Array(items)) = section_table.get_mut(list) else {
                return Vec::new();
            };
            items
                .iter_mut()
                .enumerate()
                .map(|(k, item)| {
                    let key = format!("{section}.{list}[{k}].{item_key}");
                    (key, item.as_table_mut().and_then(|t| t.get_mut(item_key)))
                })
                .collect()
        }
    }
}

/// The TOML type a kind expects, in words.
fn expected_type(kind: Kind) -> &'static str {
    match kind {
        Kind::Real { .. } => "a number",
        Kind::Vector { .. } | Kind::List { .. } => "an array of numbers",
        Kind::Quaternion => "a unit quaternion [x, y, z, w]",
        Kind::Count { .. } => "a whole number",
        Kind::Flag => "true or false",
        Kind::Choice(_) | Kind::Text(_) => "a string",
        Kind::Path => "a file path (a string)",
        Kind::Epoch => "a UTC time (a string)",
    }
}

/// `[min, max] unit` in interval notation.
pub fn range_text(min: Limit, max: Limit, unit: &str) -> String {
    let low = match min {
        Limit::Unbounded => "(-inf".to_owned(),
        Limit::Inclusive(m) => format!("[{}", quote_number(m)),
        Limit::Exclusive(m) => format!("({}", quote_number(m)),
    };
    let high = match max {
        Limit::Unbounded => "inf)".to_owned(),
        Limit::Inclusive(m) => format!("{}]", quote_number(m)),
        Limit::Exclusive(m) => format!("{})", quote_number(m)),
    };
    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    format!("{low}, {high}{unit}")
}

/// `"a", "b", "c"`.
pub fn names_text(names: &[&str]) -> String {
    names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
}

/// A TOML value on one short line.
fn show(value: &Value) -> String {
    let text = match value {
        Value::Float(x) => quote_number(*x),
        Value::String(s) => format!("\"{}\"", quote_text(s)),
        Value::Array(items) => {
            let inner: Vec<String> = items.iter().take(8).map(show).collect();
            let more = if items.len() > 8 { ", …" } else { "" };
            format!("[{}{more}]", inner.join(", "))
        }
        Value::Table(_) => "a table".to_owned(),
        other => other.to_string(),
    };
    if text.chars().count() > 80 {
        format!("{}…", text.chars().take(80).collect::<String>())
    } else {
        text
    }
}

/// The number in `value` (integers become floats in place), or a type error.
fn number(key: &str, value: &mut Value, expected: &'static str) -> Result<f64, ScenarioError> {
    match *value {
        Value::Float(x) => Ok(x),
        Value::Integer(i) => {
            let x = i as f64;
            *value = Value::Float(x);
            Ok(x)
        }
        ref other => Err(ScenarioError::WrongType { key: key.to_owned(), expected, value: show(other) }),
    }
}

/// `x` is finite and within `[min, max]`, else an error naming `key`.
fn in_range(key: &str, x: f64, min: Limit, max: Limit, unit: &str) -> Result<(), ScenarioError> {
    if x.is_finite() && min.admits_from_below(x) && max.admits_from_above(x) {
        return Ok(());
    }
    Err(ScenarioError::OutOfRange {
        key: key.to_owned(),
        value: quote_number(x),
        expected: format!("a finite number in {}", range_text(min, max, unit)),
    })
}

/// The numbers of an array value (integers become floats), with a length check.
fn numbers(key: &str, value: &mut Value, len: Option<usize>) -> Result<Vec<f64>, ScenarioError> {
    let Value::Array(items) = value else {
        return Err(ScenarioError::WrongType {
            key: key.to_owned(),
            expected: "an array of numbers",
            value: show(value),
        });
    };
    if let Some(len) = len {
        if items.len() != len {
            return Err(ScenarioError::WrongLength {
                key: key.to_owned(),
                expected: len.to_string(),
                got: items.len(),
            });
        }
    }
    items.iter_mut().enumerate().map(|(k, item)| number(&format!("{key}[{k}]"), item, "a number")).collect()
}

/// Checks one value against its field.
fn check_value(field: &Field, key: &str, value: &mut Value) -> Result<(), ScenarioError> {
    let wrong_type = |value: &Value| ScenarioError::WrongType {
        key: key.to_owned(),
        expected: expected_type(field.kind),
        value: show(value),
    };
    match field.kind {
        Kind::Real { min, max } => in_range(key, number(key, value, "a number")?, min, max, field.unit),
        Kind::Vector { len, min, max } => {
            for (k, x) in numbers(key, value, Some(len))?.into_iter().enumerate() {
                in_range(&format!("{key}[{k}]"), x, min, max, field.unit)?;
            }
            Ok(())
        }
        Kind::List { min, max } => {
            for (k, x) in numbers(key, value, None)?.into_iter().enumerate() {
                in_range(&format!("{key}[{k}]"), x, min, max, field.unit)?;
            }
            Ok(())
        }
        Kind::Quaternion => {
            let q = numbers(key, value, Some(4))?;
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm.is_finite() && (norm - 1.0).abs() < 1e-6 {
                return Ok(());
            }
            Err(ScenarioError::OutOfRange {
                key: key.to_owned(),
                value: show(value),
                expected: format!(
                    "a unit quaternion [x, y, z, w] (norm 1 within 1e-6; norm is {})",
                    quote_number(norm)
                ),
            })
        }
        Kind::Count { min, max } => match *value {
            Value::Integer(n) if (min..=max).contains(&n) => Ok(()),
            Value::Integer(n) => Err(ScenarioError::OutOfRange {
                key: key.to_owned(),
                value: n.to_string(),
                expected: format!("a whole number in [{min}, {max}]"),
            }),
            ref other => Err(wrong_type(other)),
        },
        Kind::Flag => match value {
            Value::Boolean(_) => Ok(()),
            other => Err(wrong_type(other)),
        },
        Kind::Choice(names) => match value {
            Value::String(s) if names.contains(&s.as_str()) => Ok(()),
            Value::String(_) => Err(ScenarioError::OutOfRange {
                key: key.to_owned(),
                value: show(value),
                expected: format!("one of {}", names_text(names)),
            }),
            other => Err(wrong_type(other)),
        },
        Kind::Text(max_chars) => match value {
            Value::String(s) if s.chars().count() <= max_chars => Ok(()),
            Value::String(_) => Err(ScenarioError::OutOfRange {
                key: key.to_owned(),
                value: show(value),
                expected: format!("at most {max_chars} characters"),
            }),
            other => Err(wrong_type(other)),
        },
        Kind::Path => match value {
            Value::String(s) if !s.is_empty() && s.len() <= 4096 && !s.contains('\0') => Ok(()),
            Value::String(_) => Err(ScenarioError::OutOfRange {
                key: key.to_owned(),
                value: show(value),
                expected: "a non-empty path of at most 4096 bytes without NUL".into(),
            }),
            other => Err(wrong_type(other)),
        },
        Kind::Epoch => match value {
            Value::String(s) => crate::mcap_log::epoch::parse_epoch_unix_ns(s).map(|_| ()).map_err(|e| {
                let expected = format!("a UTC time, e.g. {} ({})", crate::mcap_log::epoch::DEFAULT_EPOCH, e.reason);
                ScenarioError::OutOfRange { key: key.to_owned(), value: show(value), expected }
            }),
            other => Err(wrong_type(other)),
        },
    }
}

/// The checks that involve several keys of a scenario whose keys are each valid.
pub fn check_together(s: &Scenario) -> Result<(), ScenarioError> {
    let fail = |keys: Vec<&'static str>, message: String| Err(ScenarioError::Inconsistent { keys, message });
    if let Some(a) = s.orbit.a {
        let periapsis = a * (1.0 - s.orbit.e);
        if periapsis <= cfsr_core::orbit::EARTH_RADIUS {
            return fail(
                vec!["orbit.a", "orbit.e"],
                format!(
                    "the periapsis `orbit.a` (1 - `orbit.e`) = {} m is not above the Earth's surface \
                     (equatorial radius {} m)",
                    quote_number(periapsis),
                    quote_number(cfsr_core::orbit::EARTH_RADIUS)
                ),
            );
        }
    }
    let sim = &s.simulation;
    if sim.dt > sim.duration {
        return fail(
            vec!["simulation.dt", "simulation.duration"],
            format!(
                "`simulation.dt` = {} s exceeds `simulation.duration` = {} s",
                quote_number(sim.dt),
                quote_number(sim.duration)
            ),
        );
    }
    let g = &s.gains;
    let rates = [
        ("gains.base_position_wn", g.base_position_wn, "rad/s"),
        ("gains.base_attitude_wn", g.base_attitude_wn, "rad/s"),
        ("gains.joints_wn", g.joints_wn, "rad/s"),
        ("gains.velocity", g.velocity, "1/s"),
        ("gains.task", g.task, "1/s"),
    ];
    let (fastest, rate, unit) = rates.iter().copied().fold(rates[0], |a, b| if b.1 > a.1 { b } else { a });
    let max_dt = MAX_STEP_TIMES_RATE / rate;
    if sim.dt > max_dt {
        return fail(
            vec!["simulation.dt", fastest],
            format!(
                "`simulation.dt` = {} s is too long for the fastest closed loop, `{fastest}` = {} {unit}: \
                 the step must be at most {MAX_STEP_TIMES_RATE} / {} = {} s",
                quote_number(sim.dt),
                quote_number(rate),
                quote_number(rate),
                quote_number(max_dt)
            ),
        );
    }
    if s.arm.reach_end < s.arm.reach_start {
        return fail(
            vec!["arm.reach_end", "arm.reach_start"],
            format!(
                "`arm.reach_end` = {} s is before `arm.reach_start` = {} s",
                quote_number(s.arm.reach_end),
                quote_number(s.arm.reach_start)
            ),
        );
    }
    if s.base.end_time < s.base.start_time {
        return fail(
            vec!["base.end_time", "base.start_time"],
            format!(
                "`base.end_time` = {} s is before `base.start_time` = {} s",
                quote_number(s.base.end_time),
                quote_number(s.base.start_time)
            ),
        );
    }
    if s.capture.close_time.is_some() && (s.target.dynamics != TargetDynamics::Free || s.arm.task != ArmTaskKind::Grasp)
    {
        return fail(
            vec!["capture.close_time", "target.dynamics", "arm.task"],
            "`capture.close_time` needs `target.dynamics` = \"free\" and `arm.task` = \"grasp\"".into(),
        );
    }
    for (k, pair) in s.mode.switches.windows(2).enumerate() {
        if pair[1].t < pair[0].t {
            return fail(
                vec!["mode.switches[].t"],
                format!(
                    "`mode.switches[{}].t` = {} s is before `mode.switches[{k}].t` = {} s (switches go in time order)",
                    k + 1,
                    quote_number(pair[1].t),
                    quote_number(pair[0].t)
                ),
            );
        }
    }
    match (&s.arm.joint_targets, &s.arm.initial_joints) {
        (None, _) if s.arm.task == ArmTaskKind::Joints => fail(
            vec!["arm.joint_targets", "arm.task"],
            "`arm.joint_targets` is required with `arm.task` = \"joints\"".into(),
        ),
        (Some(targets), Some(initial)) if targets.len() != initial.len() => Err(ScenarioError::WrongLength {
            key: "arm.joint_targets".into(),
            expected: format!("as many as `arm.initial_joints` ({})", initial.len()),
            got: targets.len(),
        }),
        _ => Ok(()),
    }
}
