//! Bindings of the orbital environment (`cfsr_core::orbit`) and of the simulator facade
//! (`cfsr::sim`): `Orbit`, `Environment` and `Simulator`.
//!
//! Wrappers only: propagation, forces and integration are the core's. A Python control
//! callable runs inside the core's RK4 stages; an exception it raises is stored, the step is
//! stopped with a (never shown) core error, and the stored exception is raised again.

use std::time::{Duration, Instant};

use cfsr::core::integrate::Tolerances;
use cfsr::core::orbit::{
    Disturbance, Environment as CoreEnvironment, KeplerianElements, RelativeGravity, TargetOrbit, TargetState,
    EARTH_MU, EARTH_RADIUS,
};
use cfsr::core::{Error, MAX_NQ, MAX_NV};
use cfsr::mission::EnvironmentSpec;
use cfsr::sim::{Control, Integrator, Recording, Simulator as CoreSimulator, Stop};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{array1, array2, array2_from_vec, core_err, vector};
use crate::Robot;

// ---------------------------------------------------------------------------------------------
// Orbit

/// The target's Keplerian (two-body) orbit: the motion of the reference frame the robot lives
/// in. SI units, angles in rad, time in s from epoch (t = 0).
///
/// Build it with ``Orbit.circular(altitude=...)`` / ``Orbit.circular(radius=...)`` (circular
/// equatorial Earth orbit) or ``Orbit.keplerian(a, e, i, raan, argp, nu, mu=EARTH_MU)``.
/// Invalid elements (a <= 0, e outside [0, 1), mu <= 0, NaN/Inf) raise ``ValueError``.
#[pyclass(frozen, module = "cfsr", name = "Orbit")]
#[derive(Clone, Copy)]
pub struct Orbit {
    inner: TargetOrbit,
}

fn finite(what: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!("`{what}` must be finite, got {x}")))
    }
}

#[pymethods]
impl Orbit {
    /// A circular equatorial orbit about the Earth, given either its ``altitude`` above the
    /// equatorial radius ``EARTH_RADIUS`` (m) or its ``radius`` from the Earth's centre (m),
    /// not both. Earth's gravitational parameter ``EARTH_MU``.
    #[staticmethod]
    #[pyo3(signature = (altitude=None, radius=None))]
    fn circular(altitude: Option<f64>, radius: Option<f64>) -> PyResult<Self> {
        let radius = match (altitude, radius) {
            (Some(h), None) => EARTH_RADIUS + finite("altitude", h)?,
            (None, Some(r)) => finite("radius", r)?,
            _ => return Err(PyValueError::new_err("Orbit.circular takes exactly one of `altitude` or `radius` (m)")),
        };
        TargetOrbit::circular(radius).map(|inner| Self { inner }).map_err(core_err)
    }

    /// A Keplerian orbit from its classical elements at epoch (t = 0): semi-major axis ``a``
    /// (m, > 0), eccentricity ``e`` (0 <= e < 1), inclination ``i``, right ascension of the
    /// ascending node ``raan``, argument of periapsis ``argp``, true anomaly ``nu`` (rad), about
    /// a body of gravitational parameter ``mu`` (m^3/s^2, the Earth's by default).
    #[staticmethod]
    #[pyo3(
        signature = (a, e=0.0, i=0.0, raan=0.0, argp=0.0, nu=0.0, mu=EARTH_MU),
        text_signature = "(a, e=0.0, i=0.0, raan=0.0, argp=0.0, nu=0.0, mu=398600441800000.0)"
    )]
    fn keplerian(a: f64, e: f64, i: f64, raan: f64, argp: f64, nu: f64, mu: f64) -> PyResult<Self> {
        let elements = KeplerianElements::new(a, e, i, raan, argp, nu);
        TargetOrbit::keplerian(elements, mu).map(|inner| Self { inner }).map_err(core_err)
    }

    /// Mean motion n = sqrt(mu / a^3) (rad/s).
    #[getter]
    fn mean_motion(&self) -> f64 {
        self.inner.mean_motion()
    }

    /// Orbital period 2 pi / n (s).
    #[getter]
    fn period(&self) -> f64 {
        self.inner.period()
    }

    /// Gravitational parameter mu of the central body (m^3/s^2).
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }

    /// The elements at epoch: dict with ``a`` (m), ``e``, ``i``, ``raan``, ``argp``, ``nu``
    /// (rad).
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let el = self.inner.elements();
        let d = PyDict::new(py);
        d.set_item("a", el.semi_major_axis)?;
        d.set_item("e", el.eccentricity)?;
        d.set_item("i", el.inclination)?;
        d.set_item("raan", el.raan)?;
        d.set_item("argp", el.argument_of_periapsis)?;
        d.set_item("nu", el.true_anomaly)?;
        Ok(d)
    }

    /// The target's state ``t`` seconds after epoch, as a dict:
    ///
    /// * ``position_eci`` (3,): target CoM from the Earth's centre, ECI (m);
    /// * ``velocity_eci`` (3,): its velocity, ECI (m/s);
    /// * ``lvlh_to_eci`` (3, 3): C_IT = [x y z], columns the Hill LVLH axes (x radial out,
    ///   y along-track, z orbit normal) in ECI;
    /// * ``omega`` (3,): angular velocity of the LVLH frame relative to inertial space, LVLH
    ///   axes (rad/s), [0, 0, h / r^2];
    /// * ``omega_dot`` (3,): its time derivative, LVLH axes (rad/s^2);
    /// * ``radius``: orbit radius r = |R_t| (m).
    fn state<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        target_state_dict(py, &self.inner.state(finite("t", t)?))
    }

    fn __repr__(&self) -> String {
        let el = self.inner.elements();
        format!(
            "Orbit(a={} m, e={}, i={}, raan={}, argp={}, nu={}, mu={}, period={} s)",
            el.semi_major_axis,
            el.eccentricity,
            el.inclination,
            el.raan,
            el.argument_of_periapsis,
            el.true_anomaly,
            self.inner.mu(),
            self.inner.period()
        )
    }
}

fn py_bool(b: bool) -> &'static str {
    if b {
        "True"
    } else {
        "False"
    }
}

fn target_state_dict<'py>(py: Python<'py>, s: &TargetState) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("position_eci", array1(py, s.position_eci.as_slice()))?;
    d.set_item("velocity_eci", array1(py, s.velocity_eci.as_slice()))?;
    d.set_item("acceleration_eci", array1(py, s.acceleration_eci.as_slice()))?;
    d.set_item("lvlh_to_eci", array2(py, 3, 3, |i, j| s.lvlh_to_eci[(i, j)]))?;
    d.set_item("omega", array1(py, s.omega.as_slice()))?;
    d.set_item("omega_dot", array1(py, s.omega_dot.as_slice()))?;
    d.set_item("radius", s.radius)?;
    Ok(d)
}

// ---------------------------------------------------------------------------------------------
// Environment

/// The keys of `drag` and `srp` dicts before they carried their units, and their names now
/// (docs/python.md#orbit-environment-and-simulator): accepted with a `DeprecationWarning`.
const DEPRECATED_KEYS: [(&str, &str, &str); 11] = [
    ("drag", "area", "area_m2"),
    ("drag", "center_of_pressure", "center_of_pressure_b_m"),
    ("drag", "target_ballistic_coefficient", "target_ballistic_coefficient_m2_per_kg"),
    ("drag", "rho0", "rho0_kg_per_m3"),
    ("drag", "h0", "h0_m"),
    ("drag", "scale_height", "scale_height_m"),
    ("srp", "area", "area_m2"),
    ("srp", "center_of_pressure", "center_of_pressure_b_m"),
    ("srp", "sun_direction", "sun_direction_eci"),
    ("srp", "sun_distance", "sun_distance_m"),
    ("srp", "target_area_to_mass", "target_area_to_mass_m2_per_kg"),
];

/// A Python value as the TOML value of scenario key `key` (bool, int, float, str, sequences of
/// them); the scenario's checks then judge it.
fn toml_value(key: &str, x: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = x.cast::<pyo3::types::PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if let Ok(i) = x.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = x.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    if let Ok(text) = x.extract::<String>() {
        return Ok(toml::Value::String(text));
    }
    if let Ok(items) = x.try_iter() {
        return items.map(|item| toml_value(key, &item?)).collect::<PyResult<Vec<_>>>().map(toml::Value::Array);
    }
    Err(PyValueError::new_err(format!(
        "`{key}` must be a number, a bool, a string or a sequence, not {}",
        x.get_type()
    )))
}

/// A `drag` or `srp` dict as its `[environment.SECTION]` table, deprecated keys renamed.
fn section_table(py: Python<'_>, section: &str, dict: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (key, value) in dict.iter() {
        let mut key: String =
            key.extract().map_err(|_| PyValueError::new_err(format!("{section} keys must be strings")))?;
        if let Some((_, old, new)) = DEPRECATED_KEYS.iter().find(|(s, old, _)| *s == section && *old == key) {
            if dict.contains(*new)? {
                return Err(PyValueError::new_err(format!(
                    "{section}: give `{new}` or its old name `{old}`, not both"
                )));
            }
            let message = std::ffi::CString::new(format!("{section} key `{old}` is deprecated: use `{new}`"))?;
            PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyDeprecationWarning>(), &message, 1)?;
            key = (*new).to_owned();
        }
        let value = toml_value(&format!("environment.{section}.{key}"), &value)?;
        table.insert(key, value);
    }
    Ok(table)
}

/// The orbital environment of a robot working relative to a target on ``orbit``: ``q`` and
/// ``v`` then live in the target's Hill LVLH frame (x radial out, y along-track, z orbit
/// normal), rotating with the orbit; its fictitious forces always act.
///
/// The same description as a scenario's ``[environment]`` (docs/scenario.md), with the same
/// defaults, checks and builder:
///
/// * ``relative_gravity``: differential gravity on every body: ``"nonlinear"`` (exact
///   two-body difference, the default), ``"linear"`` (Clohessy-Wiltshire consistent) or
///   ``"off"`` (none: only the rotating frame's fictitious forces; ``None``, deprecated, is
///   ``"off"``).
/// * ``gravity_gradient``: gravity-gradient torque on every body (linear form with
///   ``"linear"``, exact otherwise).
/// * ``j2``: the J2 difference on every body; the target is then propagated with J2.
/// * ``drag``: None or a dict of the keys of ``[environment.drag]`` (all optional): ``cd``
///   (2.2), ``area_m2`` (0), ``center_of_pressure_b_m`` (base frame), ``target_ballistic_coefficient_m2_per_kg``
///   (Cd A / m of the target, 0), exponential atmosphere ``rho0_kg_per_m3`` (5e-13), ``h0_m``
///   (500e3), ``scale_height_m`` (60e3). Drag on the base at the centre of pressure minus the
///   target's drag acceleration on every body (docs/model.md#drag).
/// * ``srp``: None or a dict of the keys of ``[environment.srp]``: ``cr`` (1.5), ``area_m2``
///   (0), ``center_of_pressure_b_m`` (base frame), ``sun_direction_eci`` (Earth -> Sun,
///   [1, 0, 0]), ``sun_distance_m`` (1 AU), ``target_area_to_mass_m2_per_kg`` (Cr A / m of the
///   target, 0); cylindrical Earth shadow (docs/model.md#srp).
///
/// The keys without units (``area``, ``rho0``, ...) are deprecated aliases.
#[pyclass(frozen, module = "cfsr", name = "Environment")]
pub struct Environment {
    inner: CoreEnvironment,
}

#[pymethods]
impl Environment {
    #[new]
    #[pyo3(
        signature = (orbit, relative_gravity=Some("nonlinear".to_owned()), gravity_gradient=true, j2=false, drag=None, srp=None),
        text_signature = "(orbit, relative_gravity='nonlinear', gravity_gradient=True, j2=False, drag=None, srp=None)"
    )]
    fn py_new(
        py: Python<'_>,
        orbit: &Bound<'_, Orbit>,
        relative_gravity: Option<String>,
        gravity_gradient: bool,
        j2: bool,
        drag: Option<&Bound<'_, PyDict>>,
        srp: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let relative_gravity = match relative_gravity {
            Some(name) => name,
            None => {
                let message = c"relative_gravity=None is deprecated: use \"off\"";
                PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyDeprecationWarning>(), message, 1)?;
                RelativeGravity::Off.name().to_owned()
            }
        };
        let mut table = toml::Table::new();
        table.insert("relative_gravity".into(), toml::Value::String(relative_gravity));
        table.insert("gravity_gradient".into(), toml::Value::Boolean(gravity_gradient));
        table.insert("j2".into(), toml::Value::Boolean(j2));
        for (section, dict) in [("drag", drag), ("srp", srp)] {
            if let Some(d) = dict {
                table.insert(section.into(), toml::Value::Table(section_table(py, section, d)?));
            }
        }
        let spec = EnvironmentSpec::from_table(table).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self { inner: spec.build(orbit.get().inner).map_err(core_err)? })
    }

    /// The target's state and LVLH frame ``t`` seconds after epoch (propagated with J2, drag
    /// and SRP when they act on the target), as the dict of :meth:`Orbit.state` (plus
    /// ``acceleration_eci``, the target's total inertial acceleration, m/s^2).
    fn target_state<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        target_state_dict(py, &self.inner.target_state(finite("t", t)?))
    }

    /// Whether J2 acts (on every body and on the target).
    #[getter]
    fn j2(&self) -> bool {
        self.inner.j2()
    }

    /// The target's orbit.
    #[getter]
    fn orbit(&self) -> Orbit {
        Orbit { inner: *self.inner.orbit() }
    }

    /// ``"nonlinear"``, ``"linear"`` or ``"off"`` (no differential gravity).
    #[getter]
    fn relative_gravity(&self) -> &'static str {
        self.inner.relative_gravity().name()
    }

    /// Whether gravity-gradient torques act.
    #[getter]
    fn gravity_gradient(&self) -> bool {
        self.inner.gravity_gradient()
    }

    fn __repr__(&self) -> String {
        format!(
            "Environment(orbit={}, relative_gravity={:?}, gravity_gradient={}, j2={}, drag={}, srp={})",
            self.orbit().__repr__(),
            self.inner.relative_gravity().name(),
            py_bool(self.inner.gravity_gradient()),
            py_bool(self.inner.j2()),
            self.inner.drag().map_or("None".to_owned(), |d| format!("{d:?}")),
            self.inner.srp().map_or("None".to_owned(), |s| format!("{s:?}")),
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Simulator

/// What drives `tau`: nothing, a held array, or a Python callable `f(t, q, v)`. Lives on the
/// stack for one call, so the held array is inline (no allocation).
#[allow(clippy::large_enum_variant)]
enum Input<'py> {
    Zero,
    Held([f64; MAX_NV]),
    Callable(Bound<'py, PyAny>),
}

/// Interval between two polls of Python's signal handlers in `Simulator.run`.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Placeholder core error that stops a step after a Python control raised; the stored Python
/// exception is raised instead of it.
const CALLBACK_FAILED: Error = Error::NonFinite { what: "tau returned by control", index: 0 };

/// A deterministic fixed-step simulation of one robot (a copy of ``robot``'s model), with an
/// optional orbital ``environment`` (None: free space, an inertial reference frame, no
/// gravity). Integrator: classical RK4 with step ``dt`` (s); the base quaternion (and every
/// continuous joint's (cos, sin) pair) is projected back to unit norm after each step.
///
/// State layout as ``Robot`` (``help(cfsr.Robot)``): ``q`` (nq,) = [base origin p (m),
/// quaternion x y z w (base -> reference), joints]; ``v`` (nv,) = [base linear (m/s) and
/// angular (rad/s) velocity relative to the reference frame in base axes, joint rates];
/// ``tau`` (nv,) = [base force (N) and moment about the base origin (N m) in base axes, joint
/// efforts]. With an environment the reference frame is the target's Hill LVLH frame (x
/// radial out, y along-track, z orbit normal; origin at the target), so q and v are relative
/// to the target; without one it is inertial.
///
/// Starts at the neutral configuration, at rest, t = 0. ``integrator``: ``"rk4"`` (one
/// fixed RK4 step per ``dt``) or ``"rk45"`` (adaptive Dormand–Prince 5(4) sub-steps per ``dt``
/// meeting ``rtol``/``atol``, for long coasts).
#[pyclass(module = "cfsr", name = "Simulator")]
pub struct Simulator {
    sim: CoreSimulator,
}

impl Simulator {
    fn nv(&self) -> usize {
        self.sim.model().nv()
    }

    fn input<'py>(&self, control: Option<&Bound<'py, PyAny>>) -> PyResult<Input<'py>> {
        let Some(ob) = control.filter(|c| !c.is_none()) else { return Ok(Input::Zero) };
        if ob.is_callable() {
            return Ok(Input::Callable(ob.clone()));
        }
        let mut buf = [0.0; MAX_NV];
        vector(ob, "tau", self.nv(), &mut buf)?;
        Ok(Input::Held(buf))
    }

    /// `f(sim, control)` with `control` built from `input`; a Python exception raised by a
    /// callable wins over the core error it caused. Without a callable the GIL is released.
    fn with_control<R: Send>(
        &mut self,
        py: Python<'_>,
        input: &Input<'_>,
        f: impl FnOnce(&mut CoreSimulator, &mut Control<'_>) -> Result<R, Error> + Send,
    ) -> PyResult<R> {
        let nv = self.nv();
        let sim = &mut self.sim;
        match input {
            Input::Zero => py
                .detach(move || {
                    f(sim, &mut |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
                        tau.fill(0.0);
                        Ok(())
                    })
                })
                .map_err(core_err),
            Input::Held(held) => {
                let held = &held[..nv];
                py.detach(move || {
                    f(sim, &mut |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
                        tau.copy_from_slice(held);
                        Ok(())
                    })
                })
                .map_err(core_err)
            }
            Input::Callable(callable) => {
                let mut raised: Option<PyErr> = None;
                let result = {
                    let mut control = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| -> Result<(), Error> {
                        match call_control(py, callable, t, q, v, tau) {
                            Ok(()) => Ok(()),
                            Err(e) => {
                                raised = Some(e);
                                Err(CALLBACK_FAILED)
                            }
                        }
                    };
                    f(sim, &mut control)
                };
                match raised {
                    Some(e) => Err(e),
                    None => result.map_err(core_err),
                }
            }
        }
    }
}

/// Evaluates `callable(t, q, v)` (numpy copies) into `tau`.
fn call_control(
    py: Python<'_>,
    callable: &Bound<'_, PyAny>,
    t: f64,
    q: &[f64],
    v: &[f64],
    tau: &mut [f64],
) -> PyResult<()> {
    let out = callable.call1((t, array1(py, q), array1(py, v)))?;
    let mut buf = [0.0; MAX_NV];
    let got = vector(&out, "tau returned by control", tau.len(), &mut buf)?;
    tau.copy_from_slice(got);
    Ok(())
}

fn rows<'py, const N: usize>(py: Python<'py>, rows: &[[f64; N]]) -> Bound<'py, PyArray2<f64>> {
    array2_from_vec(py, rows.len(), N, rows.iter().flatten().copied().collect())
}

fn vec_rows<'py>(py: Python<'py>, rows: &[Vec<f64>], cols: usize) -> Bound<'py, PyArray2<f64>> {
    array2_from_vec(py, rows.len(), cols, rows.iter().flatten().copied().collect())
}

fn check_stop_distance(d: Option<f64>) -> PyResult<Option<f64>> {
    match d {
        Some(x) if !(x.is_finite() && x >= 0.0) => {
            Err(PyValueError::new_err(format!("`stop_distance` must be None or a finite distance >= 0 m, got {x}")))
        }
        _ => Ok(d),
    }
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(
        signature = (robot, environment=None, dt=0.01, integrator="rk4".to_owned(), rtol=1e-10, atol=1e-12),
        text_signature = "(robot, environment=None, dt=0.01, integrator='rk4', rtol=1e-10, atol=1e-12)"
    )]
    fn py_new(
        robot: &Bound<'_, Robot>,
        environment: Option<&Bound<'_, Environment>>,
        dt: f64,
        integrator: String,
        rtol: f64,
        atol: f64,
    ) -> PyResult<Self> {
        let integrator = match integrator.as_str() {
            "rk4" => Integrator::Rk4,
            "rk45" => {
                if !(rtol.is_finite() && atol.is_finite() && rtol >= 0.0 && atol >= 0.0 && rtol + atol > 0.0) {
                    return Err(PyValueError::new_err(format!(
                        "`rtol` and `atol` must be finite, >= 0 and not both 0, got {rtol}, {atol}"
                    )));
                }
                Integrator::Dopri5(Tolerances { relative: rtol, absolute: atol })
            }
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown integrator {other:?}: use \"rk4\" (fixed step) or \"rk45\" (adaptive Dormand-Prince 5(4))"
                )))
            }
        };
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PyValueError::new_err(format!("`dt` must be a finite step > 0 s, got {dt}")));
        }
        let model = (*robot.get().model).clone();
        let environment = environment.map(|e| e.get().inner);
        let mut sim = CoreSimulator::new(model, environment, dt).map_err(core_err)?;
        sim.set_integrator(integrator);
        Ok(Self { sim })
    }

    /// Sets the state and the clock: ``q`` (nq,), ``v`` (nv,; zeros if None), ``t`` (s).
    /// Validated (lengths, finiteness, unit quaternion) before anything changes.
    #[pyo3(signature = (q, v=None, t=0.0))]
    fn reset(&mut self, q: &Bound<'_, PyAny>, v: Option<&Bound<'_, PyAny>>, t: f64) -> PyResult<()> {
        let (nq, nv) = (self.sim.model().nq(), self.nv());
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", nq, &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = match v.filter(|v| !v.is_none()) {
            Some(v) => vector(v, "v", nv, &mut v_buf)?,
            None => &v_buf[..nv],
        };
        self.sim.reset(q, v, t).map_err(core_err)
    }

    /// Advances by ``dt`` (one RK4 step, or adaptive DP5(4) sub-steps with ``"rk45"``). ``tau``: None (zero input), an array (nv,) held over the step,
    /// or a callable ``f(t, q, v) -> (nv,)`` evaluated at the four RK4 stage times (t, t +
    /// dt/2 twice, t + dt) with the stage states. An exception raised by the callable
    /// propagates and leaves the state unchanged; wrong lengths and NaN/Inf raise
    /// ``ValueError``.
    #[pyo3(signature = (tau=None))]
    fn step(&mut self, py: Python<'_>, tau: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let input = self.input(tau)?;
        self.with_control(py, &input, |sim, control| sim.step(control))
    }

    /// Runs for ``duration`` s (rounded to whole steps) under ``control`` (as ``tau`` of
    /// ``step``; None: zero input), recording the initial state and every ``record_every``-th
    /// step (and the last one). Stops early when the state becomes non-finite or, if
    /// ``stop_distance`` is set, when the base origin comes closer than it to the reference
    /// origin (the target).
    ///
    /// Returns a dict of numpy arrays, N samples, reference-frame quantities: ``t`` (N,) s;
    /// ``q`` (N, nq); ``v`` (N, nv); ``com`` (N, 3) system CoM (m); ``momentum`` (N, 6)
    /// [linear (kg m/s); angular about the reference origin (kg m^2/s)], reference axes,
    /// relative to the reference frame; ``kinetic_energy`` (N,) relative to the reference frame
    /// (J); ``tau`` (N, nv) the generalized force applied at each sample; with an environment
    /// ``base_position_eci`` and ``base_velocity_eci`` (N, 3) of the base origin (m, m/s),
    /// ``target_position_eci`` (N, 3) (m), ``disturbances``: a dict model name
    /// (``relative_gravity``, ``gravity_gradient``, ``j2``, ``drag``, ``srp``) -> (N, 6)
    /// [force (N); moment about the system CoM (N m)] in LVLH axes, and, where it is defined
    /// (circular orbit, linear gravity, no J2/drag/SRP), ``jacobi_integral`` (N,) (J); and
    /// ``stop``: ``"duration"``, ``"non_finite"`` or ``"target_distance"``. The
    /// simulator keeps the final state (a callable's exception propagates and leaves the
    /// state of the last completed step).
    #[pyo3(signature = (duration, control=None, record_every=1))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        duration: f64,
        control: Option<&Bound<'py, PyAny>>,
        record_every: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(PyValueError::new_err(format!("`duration` must be finite and >= 0 s, got {duration}")));
        }
        if record_every == 0 {
            return Err(PyValueError::new_err("`record_every` must be >= 1"));
        }
        let input = self.input(control)?;
        let mut interrupted: Option<PyErr> = None;
        let raised = &mut interrupted;
        let result = self.with_control(py, &input, move |sim, control| {
            // Python's signal handlers run every SIGNAL_POLL: Ctrl-C stops the run.
            let mut checked = Instant::now();
            let mut polled = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| -> Result<(), Error> {
                if checked.elapsed() >= SIGNAL_POLL {
                    checked = Instant::now();
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        *raised = Some(e);
                        return Err(CALLBACK_FAILED);
                    }
                }
                control(t, q, v, tau)
            };
            sim.run(duration, &mut polled, record_every)
        });
        if let Some(e) = interrupted {
            return Err(e);
        }
        let (rec, stop): (Recording, Stop) = result?;
        let (nq, nv) = (self.sim.model().nq(), self.nv());
        let d = PyDict::new(py);
        d.set_item("t", array1(py, &rec.t))?;
        d.set_item("q", vec_rows(py, &rec.q, nq))?;
        d.set_item("v", vec_rows(py, &rec.v, nv))?;
        d.set_item("com", rows(py, &rec.com))?;
        d.set_item("momentum", rows(py, &rec.momentum))?;
        d.set_item("kinetic_energy", array1(py, &rec.kinetic_energy))?;
        d.set_item("tau", vec_rows(py, &rec.tau, nv))?;
        if self.sim.environment().is_some() {
            d.set_item("base_position_eci", rows(py, &rec.base_position_eci))?;
            d.set_item("base_velocity_eci", rows(py, &rec.base_velocity_eci))?;
            d.set_item("target_position_eci", rows(py, &rec.target_position_eci))?;
            let by_model = PyDict::new(py);
            for model in Disturbance::ALL {
                let wrenches: Vec<f64> = rec.disturbances.iter().flat_map(|w| w[model as usize]).collect();
                by_model.set_item(model.name(), array2_from_vec(py, rec.disturbances.len(), 6, wrenches))?;
            }
            d.set_item("disturbances", by_model)?;
            if !rec.jacobi_integral.is_empty() {
                d.set_item("jacobi_integral", array1(py, &rec.jacobi_integral))?;
            }
        }
        d.set_item("stop", stop.name())?;
        Ok(d)
    }

    /// Current time (s).
    #[getter]
    fn t(&self) -> f64 {
        self.sim.t()
    }

    /// Current configuration (nq,), a copy.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.sim.q())
    }

    /// Current velocity (nv,), a copy.
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.sim.v())
    }

    /// Step size (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt()
    }

    /// The integrator's name (``"rk4"`` or ``"rk45"``).
    #[getter]
    fn integrator(&self) -> &'static str {
        match self.sim.integrator() {
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5(_) => "rk45",
        }
    }

    /// Configuration dimension of the simulated robot.
    #[getter]
    fn nq(&self) -> usize {
        self.sim.model().nq()
    }

    /// Velocity dimension of the simulated robot.
    #[getter(nv)]
    fn py_nv(&self) -> usize {
        self.nv()
    }

    /// The environment, or None (free space).
    #[getter]
    fn environment(&self) -> Option<Environment> {
        self.sim.environment().map(|e| Environment { inner: *e })
    }

    /// ``run`` stops when the base origin is closer than this to the reference origin (m);
    /// None (the default) disables the check.
    #[getter]
    fn get_stop_distance(&self) -> Option<f64> {
        self.sim.stop_distance
    }

    #[setter]
    fn set_stop_distance(&mut self, d: Option<f64>) -> PyResult<()> {
        self.sim.stop_distance = check_stop_distance(d)?;
        Ok(())
    }

    fn __repr__(&self) -> String {
        let m = self.sim.model();
        format!(
            "Simulator(robot={:?}, nq={}, nv={}, environment={}, dt={} s, integrator=\"{}\", t={} s)",
            m.name(),
            m.nq(),
            m.nv(),
            self.environment().map_or("None".to_owned(), |e| e.__repr__()),
            self.sim.dt(),
            self.integrator(),
            self.sim.t()
        )
    }
}

/// Adds the classes and the Earth constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Orbit>()?;
    m.add_class::<Environment>()?;
    m.add_class::<Simulator>()?;
    m.add("EARTH_MU", EARTH_MU)?;
    m.add("EARTH_RADIUS", EARTH_RADIUS)?;
    Ok(())
}
