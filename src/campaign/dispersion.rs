//! Dispersions: a distribution over one numeric key or array of the scenario (dotted path),
//! checked against the scenario's key descriptors; quaternion keys take a small random
//! rotation of their nominal value (`docs/campaigns.md#dispersions`).

use nalgebra::{Unit, UnitQuaternion, Vector3};
use rand_chacha::ChaCha20Rng;
use toml::{Table, Value};

use super::file::{bad, number, only_keys, RawDispersion};
use super::sampling::{normal_mass, standard_normal, truncated_normal, uniform01};
use super::CampaignError;
use crate::mission::{Kind, FIELDS};

/// The distribution names accepted in `dispersion[k].distribution`.
pub const DISTRIBUTION_NAMES: [&str; 4] = ["normal", "uniform", "truncated_normal", "choice"];

/// A distribution of `n` components (parameters per component).
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Normal(mean, std) per component; two words each.
    Normal {
        /// Means.
        mean: Vec<f64>,
        /// Standard deviations (> 0).
        std: Vec<f64>,
    },
    /// Uniform on [low, high) per component; one word each.
    Uniform {
        /// Lower ends.
        low: Vec<f64>,
        /// Upper ends.
        high: Vec<f64>,
    },
    /// Normal(mean, std) truncated to [low, high] per component; one word each.
    TruncatedNormal {
        /// Means.
        mean: Vec<f64>,
        /// Standard deviations (> 0).
        std: Vec<f64>,
        /// Lower ends.
        low: Vec<f64>,
        /// Upper ends.
        high: Vec<f64>,
    },
    /// One of the listed values (each of `n` components), equally likely; one word.
    Choice {
        /// The values.
        values: Vec<Vec<f64>>,
    },
    /// A rotation of the nominal quaternion by `angle ~ normal(0, std_rad)` about an axis
    /// uniform on the sphere, applied on the left (`q = δq ⊗ q_nominal`); four words.
    Rotation {
        /// Standard deviation of the angle (rad).
        std_rad: f64,
        /// The nominal quaternion `[x, y, z, w]`.
        nominal: [f64; 4],
    },
}

/// What a dispersed key holds.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    /// A number.
    Scalar,
    /// An array of this many numbers.
    Array(usize),
    /// A unit quaternion.
    Quaternion,
}

/// One checked dispersion.
#[derive(Clone, Debug, PartialEq)]
pub struct Dispersion {
    /// The dotted scenario key.
    pub key: String,
    /// The distribution.
    pub distribution: Distribution,
    /// What the key holds.
    shape: Shape,
}

/// The descriptor of a scenario key: exact, `robot.bodies.<name>.LEAF`, or an entry of an
/// array of tables, `LIST[k].LEAF` (as `LIST[].LEAF`).
fn field_kind(key: &str) -> Option<Kind> {
    let pattern = match key.strip_prefix("robot.bodies.").and_then(|rest| rest.split_once('.')) {
        Some((_, leaf)) => format!("robot.bodies.<name>.{leaf}"),
        None => key
            .split('.')
            .map(|part| split_index(part).map_or(part.to_owned(), |(name, _)| format!("{name}[]")))
            .collect::<Vec<_>>()
            .join("."),
    };
    FIELDS.iter().find(|f| f.key == pattern).map(|f| f.kind)
}

/// `("name", k)` of a path segment `name[k]`.
fn split_index(part: &str) -> Option<(&str, usize)> {
    let (name, rest) = part.split_once('[')?;
    Some((name, rest.strip_suffix(']')?.parse().ok()?))
}

/// The value at dotted `key` in `table`, if present (`name[k]` segments index arrays of
/// tables).
pub(super) fn lookup<'t>(table: &'t Table, key: &str) -> Option<&'t Value> {
    let mut v: Option<&Value> = None;
    for part in key.split('.') {
        let t = match v {
            None => table,
            Some(value) => value.as_table()?,
        };
        v = Some(match split_index(part) {
            Some((name, k)) => t.get(name)?.as_array()?.get(k)?,
            None => t.get(part)?,
        });
    }
    v
}

/// Sets dotted `key` in `table` to `value`, creating the tables on the way (a `name[k]`
/// segment enters entry `k` of an array of tables, which must exist: [`Dispersion::resolve`]
/// checks it in the nominal scenario).
pub(super) fn set(table: &mut Table, key: &str, value: Value) {
    let parts: Vec<&str> = key.split('.').collect();
    let mut t = table;
    for p in &parts[..parts.len() - 1] {
        if let Some((name, k)) = split_index(p) {
            let Some(entry) = t.get_mut(name).and_then(Value::as_array_mut).and_then(|a| a.get_mut(k)) else { return };
            let Value::Table(inner) = entry else { return };
            t = inner;
            continue;
        }
        let entry = t.entry(p.to_string()).or_insert_with(|| Value::Table(Table::new()));
        if !entry.is_table() {
            *entry = Value::Table(Table::new());
        }
        let Value::Table(inner) = entry else { return };
        t = inner;
    }
    t.insert(parts[parts.len() - 1].to_owned(), value);
}

/// `n` numbers from `dispersion[k].NAME`: one number for every component, or an array of `n`.
fn params(d: &RawDispersion, name: &str, n: usize) -> Result<Vec<f64>, CampaignError> {
    let key = format!("{}.{name}", d.prefix);
    let v = d.table.get(name).ok_or_else(|| CampaignError::Missing { key: key.clone() })?;
    match v {
        Value::Array(items) if items.len() == n => {
            items.iter().enumerate().map(|(i, x)| number(&format!("{key}[{i}]"), x)).collect()
        }
        Value::Array(_) => Err(bad(&key, v, format!("a number or an array of {n} numbers"))),
        _ => Ok(vec![number(&key, v)?; n]),
    }
}

impl Dispersion {
    /// Checks `d` against the scenario keys and the `nominal` scenario (as a TOML table).
    pub(super) fn resolve(d: &RawDispersion, nominal: &Table) -> Result<Dispersion, CampaignError> {
        let key_key = format!("{}.key", d.prefix);
        let key_value = Value::String(d.key.clone());
        let numeric = "a numeric key or array of the scenario (see docs/scenario.md)";
        if d.key.contains('[') && lookup(nominal, &d.key).is_none() {
            return Err(bad(&key_key, &key_value, "a key of an entry the scenario has (`LIST[k].KEY`, k from 0)"));
        }
        let shape = match field_kind(&d.key) {
            Some(Kind::Real { .. }) => Shape::Scalar,
            Some(Kind::Vector { len, .. }) => Shape::Array(len),
            Some(Kind::Quaternion) => Shape::Quaternion,
            Some(Kind::List { .. }) => match lookup(nominal, &d.key) {
                Some(Value::Array(items)) => Shape::Array(items.len()),
                _ => {
                    return Err(bad(
                        &key_key,
                        &key_value,
                        "a list key with a value in the scenario (its length is taken from it)",
                    ))
                }
            },
            Some(_) => return Err(bad(&key_key, &key_value, numeric)),
            None => return Err(bad(&key_key, &key_value, numeric)),
        };
        let n = match shape {
            Shape::Scalar => 1,
            Shape::Array(n) => n,
            Shape::Quaternion => 4,
        };
        let dist_key = format!("{}.distribution", d.prefix);
        let common = ["key", "distribution"];
        let keys = |extra: &[&str]| only_keys(&d.table, &format!("{}.", d.prefix), &[&common[..], extra].concat());
        let positive = |name: &str, v: &[f64]| -> Result<(), CampaignError> {
            match v.iter().position(|x| *x <= 0.0) {
                Some(i) => Err(bad(&format!("{}.{name}", d.prefix), &Value::Float(v[i]), "a standard deviation > 0")),
                None => Ok(()),
            }
        };
        let distribution = if shape == Shape::Quaternion {
            if d.distribution != "normal" {
                return Err(bad(
                    &dist_key,
                    &Value::String(d.distribution.clone()),
                    "\"normal\" (a quaternion key takes a rotation by a normal angle, `std` in rad)",
                ));
            }
            keys(&["std"])?;
            let std_rad = params(d, "std", 1)?[0];
            positive("std", &[std_rad])?;
            let nominal = match lookup(nominal, &d.key).and_then(Value::as_array) {
                Some(items) if items.len() == 4 => {
                    let q: Vec<f64> = items.iter().filter_map(|v| v.as_float()).collect();
                    [q[0], q[1], q[2], q[3]]
                }
                _ => return Err(bad(&key_key, &key_value, "a quaternion key with a value in the scenario")),
            };
            Distribution::Rotation { std_rad, nominal }
        } else {
            match d.distribution.as_str() {
                "normal" => {
                    keys(&["mean", "std"])?;
                    let (mean, std) = (params(d, "mean", n)?, params(d, "std", n)?);
                    positive("std", &std)?;
                    Distribution::Normal { mean, std }
                }
                "uniform" => {
                    keys(&["low", "high"])?;
                    let (low, high) = (params(d, "low", n)?, params(d, "high", n)?);
                    ordered(d, &low, &high)?;
                    Distribution::Uniform { low, high }
                }
                "truncated_normal" => {
                    keys(&["mean", "std", "low", "high"])?;
                    let (mean, std) = (params(d, "mean", n)?, params(d, "std", n)?);
                    let (low, high) = (params(d, "low", n)?, params(d, "high", n)?);
                    positive("std", &std)?;
                    ordered(d, &low, &high)?;
                    for i in 0..n {
                        let mass = normal_mass((low[i] - mean[i]) / std[i], (high[i] - mean[i]) / std[i]);
                        if mass.is_nan() || mass <= 1e-12 {
                            return Err(bad(
                                &format!("{}.low", d.prefix),
                                &Value::Float(low[i]),
                                format!(
                                    "an interval [low, high] holding probability (it holds {mass:e} of the normal)"
                                ),
                            ));
                        }
                    }
                    Distribution::TruncatedNormal { mean, std, low, high }
                }
                "choice" => {
                    keys(&["values"])?;
                    let key = format!("{}.values", d.prefix);
                    let v = d.table.get("values").ok_or_else(|| CampaignError::Missing { key: key.clone() })?;
                    let items = match v.as_array() {
                        Some(items) if !items.is_empty() => items,
                        _ => return Err(bad(&key, v, "a non-empty list of values")),
                    };
                    let values = items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| {
                            let k = format!("{key}[{i}]");
                            match (shape, item) {
                                (Shape::Scalar, _) => Ok(vec![number(&k, item)?]),
                                (_, Value::Array(xs)) if xs.len() == n => {
                                    xs.iter().enumerate().map(|(j, x)| number(&format!("{k}[{j}]"), x)).collect()
                                }
                                _ => Err(bad(&k, item, format!("an array of {n} numbers"))),
                            }
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    Distribution::Choice { values }
                }
                other => {
                    return Err(bad(
                        &dist_key,
                        &Value::String(other.to_owned()),
                        format!("one of {}", DISTRIBUTION_NAMES.map(|n| format!("\"{n}\"")).join(", ")),
                    ))
                }
            }
        };
        Ok(Dispersion { key: d.key.clone(), distribution, shape })
    }

    /// The column names of the dispersed values: `key` for a number, `key[i]` for arrays.
    pub fn columns(&self) -> Vec<String> {
        match self.shape {
            Shape::Scalar => vec![self.key.clone()],
            Shape::Array(n) => (0..n).map(|i| format!("{}[{i}]", self.key)).collect(),
            Shape::Quaternion => (0..4).map(|i| format!("{}[{i}]", self.key)).collect(),
        }
    }

    /// Draws the values from `rng` (a fixed number of words per distribution).
    pub fn sample(&self, rng: &mut ChaCha20Rng) -> Vec<f64> {
        match &self.distribution {
            Distribution::Normal { mean, std } => {
                mean.iter().zip(std).map(|(m, s)| m + s * standard_normal(rng)).collect()
            }
            Distribution::Uniform { low, high } => {
                low.iter().zip(high).map(|(l, h)| l + (h - l) * uniform01(rng)).collect()
            }
            Distribution::TruncatedNormal { mean, std, low, high } => {
                (0..mean.len()).map(|i| truncated_normal(rng, mean[i], std[i], low[i], high[i])).collect()
            }
            Distribution::Choice { values } => {
                let k = ((uniform01(rng) * values.len() as f64) as usize).min(values.len() - 1);
                values[k].clone()
            }
            Distribution::Rotation { std_rad, nominal } => {
                let z = 2.0 * uniform01(rng) - 1.0;
                let phi = core::f64::consts::TAU * uniform01(rng);
                let r = (1.0 - z * z).max(0.0).sqrt();
                let axis = Unit::new_unchecked(Vector3::new(r * phi.cos(), r * phi.sin(), z));
                let angle = std_rad * standard_normal(rng);
                let q0 = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    nominal[3], nominal[0], nominal[1], nominal[2],
                ));
                let q = UnitQuaternion::from_axis_angle(&axis, angle) * q0;
                vec![q.i, q.j, q.k, q.w]
            }
        }
    }

    /// The TOML value of drawn `values` for this key.
    pub(super) fn value(&self, values: &[f64]) -> Value {
        match self.shape {
            Shape::Scalar => Value::Float(values[0]),
            _ => Value::Array(values.iter().map(|x| Value::Float(*x)).collect()),
        }
    }
}

/// Checks `low < high` component by component.
fn ordered(d: &RawDispersion, low: &[f64], high: &[f64]) -> Result<(), CampaignError> {
    match low.iter().zip(high).position(|(l, h)| l >= h) {
        Some(i) => {
            Err(bad(&format!("{}.high", d.prefix), &Value::Float(high[i]), format!("more than `low` = {}", low[i])))
        }
        None => Ok(()),
    }
}
