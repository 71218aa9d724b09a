//! `Orbit` and `Environment`: the target's orbit and the orbital environment
//! (`cfsr_core::orbit`, docs/model.md#orbital-environment), as in the Python package.

use cfsr::mission::EnvironmentSpec;
use cfsr_core::orbit::{Environment as CoreEnvironment, KeplerianElements, TargetOrbit, EARTH_MU, EARTH_RADIUS};
use wasm_bindgen::prelude::*;

/// The target's Keplerian (two-body) orbit: the motion of the reference frame the robot
/// lives in. SI units, angles in rad, time in s from epoch (t = 0).
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct Orbit {
    inner: TargetOrbit,
}

/// A `drag` or `srp` object as the TOML value of `[environment.SECTION]` (through its JSON).
fn section_value(section: &str, value: &JsValue) -> Result<toml::Value, JsError> {
    let not_object = || JsError::new(&format!("`{section}` must be an object of `[environment.{section}]` keys"));
    let json: String = js_sys::JSON::stringify(value).map_err(|_| not_object())?.into();
    let parsed: serde_json::Value = serde_json::from_str(&json).map_err(|_| not_object())?;
    if !parsed.is_object() {
        return Err(not_object());
    }
    toml::Value::try_from(parsed).map_err(|e| JsError::new(&format!("`{section}`: {e}")))
}

fn finite(what: &str, x: f64) -> Result<f64, JsError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(JsError::new(&format!("`{what}` must be finite, got {x}")))
    }
}

#[wasm_bindgen]
impl Orbit {
    /// A circular equatorial Earth orbit `altitude` m above the equatorial radius
    /// (`EARTH_RADIUS`), Earth's μ (`EARTH_MU`).
    pub fn circular(altitude: f64) -> Result<Orbit, JsError> {
        Self::circular_radius(EARTH_RADIUS + finite("altitude", altitude)?)
    }

    /// A circular equatorial Earth orbit of radius `radius` m from the Earth's centre.
    pub fn circular_radius(radius: f64) -> Result<Orbit, JsError> {
        Ok(Self { inner: TargetOrbit::circular(finite("radius", radius)?)? })
    }

    /// A Keplerian orbit from its elements at epoch: semi-major axis `a` (m, > 0),
    /// eccentricity `e` (0 ≤ e < 1), inclination `i`, `raan`, argument of periapsis `argp`,
    /// true anomaly `nu` (rad), about a body of gravitational parameter `mu` (m³/s²; the
    /// Earth's if omitted).
    pub fn keplerian(a: f64, e: f64, i: f64, raan: f64, argp: f64, nu: f64, mu: Option<f64>) -> Result<Orbit, JsError> {
        let elements = KeplerianElements::new(a, e, i, raan, argp, nu);
        Ok(Self { inner: TargetOrbit::keplerian(elements, mu.unwrap_or(EARTH_MU))? })
    }

    /// Mean motion n = √(μ / a³) (rad/s).
    #[wasm_bindgen(getter)]
    pub fn mean_motion(&self) -> f64 {
        self.inner.mean_motion()
    }

    /// Orbital period 2π / n (s).
    #[wasm_bindgen(getter)]
    pub fn period(&self) -> f64 {
        self.inner.period()
    }

    /// Gravitational parameter μ of the central body (m³/s²).
    #[wasm_bindgen(getter)]
    pub fn mu(&self) -> f64 {
        self.inner.mu()
    }
}

/// The orbital environment of a robot working relative to a target on `orbit`: `q` and `v`
/// then live in the target's Hill LVLH frame (x radial out, y along-track, z orbit normal),
/// whose fictitious forces always act.
#[wasm_bindgen]
#[derive(Clone, Copy)]
pub struct Environment {
    inner: CoreEnvironment,
}

impl Environment {
    pub(crate) fn core(&self) -> CoreEnvironment {
        self.inner
    }

    pub(crate) fn from_core(inner: CoreEnvironment) -> Self {
        Self { inner }
    }
}

#[wasm_bindgen]
impl Environment {
    /// The description of a scenario's `[environment]` (docs/scenario.md), with its defaults
    /// and checks; an omitted argument takes its default. `relative_gravity`: differential
    /// gravity on every body, `"nonlinear"` (exact two-body difference, the default),
    /// `"linear"` (Clohessy–Wiltshire consistent) or `"off"` (none: only the rotating frame's
    /// fictitious forces). `gravity_gradient` (default true): gravity-gradient torque on every
    /// body. `j2` (default false): the J2 difference on every body, the target then propagated
    /// with J2. `drag`, `srp`: an object of the keys of `[environment.drag]`,
    /// `[environment.srp]` (e.g. `{cd: 2.2, area_m2: 4}`), or omitted for none. Throws naming
    /// the key on an unknown key or a value out of range.
    #[wasm_bindgen(constructor)]
    pub fn new(
        orbit: &Orbit,
        relative_gravity: Option<String>,
        gravity_gradient: Option<bool>,
        j2: Option<bool>,
        drag: JsValue,
        srp: JsValue,
    ) -> Result<Environment, JsError> {
        let mut table = toml::Table::new();
        if let Some(name) = relative_gravity {
            table.insert("relative_gravity".into(), toml::Value::String(name));
        }
        for (key, flag) in [("gravity_gradient", gravity_gradient), ("j2", j2)] {
            if let Some(f) = flag {
                table.insert(key.into(), toml::Value::Boolean(f));
            }
        }
        for (section, value) in [("drag", drag), ("srp", srp)] {
            if !value.is_undefined() && !value.is_null() {
                table.insert(section.into(), section_value(section, &value)?);
            }
        }
        let spec = EnvironmentSpec::from_table(table).map_err(|e| JsError::new(&e.to_string()))?;
        let inner = spec.build(orbit.inner).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Self { inner })
    }

    /// The target's orbit.
    #[wasm_bindgen(getter)]
    pub fn orbit(&self) -> Orbit {
        Orbit { inner: *self.inner.orbit() }
    }

    /// `"nonlinear"`, `"linear"` or `"off"`.
    #[wasm_bindgen(getter)]
    pub fn relative_gravity(&self) -> String {
        self.inner.relative_gravity().name().to_owned()
    }

    /// Whether gravity-gradient torques act.
    #[wasm_bindgen(getter)]
    pub fn gravity_gradient(&self) -> bool {
        self.inner.gravity_gradient()
    }

    /// Whether J2 acts (on every body and on the target).
    #[wasm_bindgen(getter)]
    pub fn j2(&self) -> bool {
        self.inner.j2()
    }
}
