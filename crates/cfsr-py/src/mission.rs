//! Scenario runs from Python: the same missions as `cfsr run`, with an optional Python
//! control law layered on the built-in controller.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use cfsr::core::control::OperationMode;
use cfsr::core::Error;
use cfsr::mission::{Mission, MissionError, RunObserver, RunRecord, Scenario, StepSample};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{array1, array2_from_vec, vector};

/// Placeholder core error after the Python controller raised (its exception is re-raised).
const CONTROLLER_FAILED: Error = Error::NonFinite { what: "tau returned by controller", index: 0 };

/// Interval between two polls of Python's signal handlers during a run.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Polls Python's signal handlers during a run (Ctrl-C raises `KeyboardInterrupt` within
/// [`SIGNAL_POLL`] plus one step); the exception stops the run and is re-raised.
struct SignalCheck<'py> {
    py: Python<'py>,
    raised: Option<PyErr>,
    checked: Instant,
    /// Every sample, for ``dataframe=True`` (the columns of ``cfsr run --series``).
    record: Option<RunRecord>,
    /// The time of every sample (s).
    t: Vec<f64>,
    /// The servicer's `q` of every sample, row after row (public layout).
    q: Vec<f64>,
    /// The servicer's `v` of every sample, row after row (public layout).
    v: Vec<f64>,
}

impl RunObserver for SignalCheck<'_> {
    /// Runs the pending signal handlers every [`SIGNAL_POLL`]; their exception stops the run.
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        if self.checked.elapsed() < SIGNAL_POLL {
            return Ok(());
        }
        self.checked = Instant::now();
        self.py.check_signals().map_err(|e| {
            self.raised = Some(e);
            MissionError::Stopped { by: "a Python signal handler".to_owned() }
        })
    }

    /// The same signal check inside a step (the compliant grasp's substeps).
    fn poll(&mut self, t: f64) -> Result<(), MissionError> {
        self.step(0, 0, t)
    }

    /// Keeps the servicer state of the sample, and the sample when a table was asked for.
    fn sample(&mut self, sample: &StepSample) -> Result<(), MissionError> {
        self.t.push(sample.t);
        self.q.extend_from_slice(sample.q);
        self.v.extend_from_slice(sample.v);
        if let Some(record) = self.record.as_mut() {
            record.push(sample);
        }
        Ok(())
    }

    /// The per-step series is returned unless a table of the logged steps replaces it.
    fn wants_series(&self) -> bool {
        self.record.is_none()
    }
}

/// Refuses a run above the step limit, or with a log (`logged`) above the log-size limit.
fn check_size(scenario: &Scenario, logged: bool) -> PyResult<()> {
    let too_large = |e: MissionError| PyValueError::new_err(format!("{e} (pass allow_large=True to run it anyway)"));
    cfsr::mission::step_count(scenario).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mission = Mission::new(scenario).map_err(|e| PyValueError::new_err(e.to_string()))?;
    match cfsr::mission::check_run_size(scenario, mission.model()) {
        Err(MissionError::LogTooLarge { .. }) if !logged => {}
        Err(e) => return Err(too_large(e)),
        Ok(_) => {}
    }
    Ok(())
}

/// Runs a scenario and returns its metrics and time series as a dict.
///
/// * ``scenario``: TOML text (None: the built-in default, the controlled-floating approach
///   and capture; ``"capture"``: the capture from stand-off used by ``cfsr compare-modes``);
/// * ``path``: read the scenario from this TOML file instead;
/// * ``mode``: force ``"controlled_floating"``, ``"free_flying"`` or ``"free_floating"``;
/// * ``mcap``: also write the Foxglove MCAP log there;
/// * ``allow_large``: run even above the limits of docs/reliability.md (10^7 steps and, with
///   ``mcap``, an estimated 2 GB log), like ``cfsr run --allow-large``;
/// * ``controller``: a callable ``controller(t, q, v, tau)`` returning the generalized force
///   to apply (nv,), given the built-in controller's ``tau`` (public layout, see
///   ``help(cfsr.Simulator)``); evaluated at the RK4 stage times.
///
/// Returns the summary keys of ``cfsr run --summary`` (``mode``, ``duration_s``,
/// ``final_ee_error_m``, ``base_delta_v_mps``, ``propellant_kg``, ``max_base_force_n``,
/// ``max_joint_torque_nm``, ...) plus ``series``: a dict of numpy arrays ``t`` (s),
/// ``ee_error_m``, ``base_displacement_m``, ``base_force_n`` per step; ``t_logged`` (s), ``q``
/// (logged, nq) and ``v`` (logged, nv): the servicer's state at every logged step (the first,
/// every ``simulation.log_every`` steps and the last; public layout, relative to
/// LVLH; after rigidification the layout is unchanged, the target being fixed to the end
/// effector and moving with it); with a free target
/// (``"capture-detumble"``, docs/capture.md) also ``target_position``, ``target_quaternion``
/// (xyzw), ``target_velocity``, ``target_angular_velocity``, ``grasp_force`` and
/// ``grasp_torque`` (one row per step, LVLH axes) and the capture metrics.
///
/// With ``dataframe=True`` ``series`` is instead a ``pandas.DataFrame`` with one row per
/// logged step and the columns of ``cfsr run --series`` (``t_s``, ``mode``, ``saturated``,
/// ``base_r_T_x_m``, ..., docs/cli.md#run-outputs), in the same order.
#[pyfunction]
#[pyo3(signature = (scenario=None, *, path=None, mode=None, mcap=None, controller=None, allow_large=false, dataframe=false))]
#[allow(clippy::too_many_arguments)]
pub fn run_scenario<'py>(
    py: Python<'py>,
    scenario: Option<&str>,
    path: Option<PathBuf>,
    mode: Option<&str>,
    mcap: Option<PathBuf>,
    controller: Option<&Bound<'py, PyAny>>,
    allow_large: bool,
    dataframe: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = match (scenario, &path) {
        (Some(_), Some(_)) => return Err(PyValueError::new_err("give `scenario` text or `path`, not both")),
        (None, Some(p)) => Scenario::from_file(p),
        (Some("capture"), None) => Ok(Scenario::default_capture()),
        (Some("capture-detumble"), None) => Ok(Scenario::capture_detumble()),
        (Some(text), None) => Scenario::from_toml(text, None),
        (None, None) => Ok(Scenario::default()),
    }
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mode = match mode {
        None => None,
        Some(name) => Some(
            name.parse::<OperationMode>().map_err(|e| PyValueError::new_err(format!("`mode` = {name:.60?}: {e}")))?,
        ),
    };
    if !allow_large {
        check_size(&scenario, mcap.is_some())?;
    }
    let record = if dataframe {
        Some(RunRecord::new(Mission::new(&scenario).map_err(|e| PyValueError::new_err(e.to_string()))?.model()))
    } else {
        None
    };
    let mut signals =
        SignalCheck { py, raised: None, checked: Instant::now(), record, t: Vec::new(), q: Vec::new(), v: Vec::new() };
    let result = match (controller, mcap) {
        (None, Some(file)) => cfsr::mission::run_logged(&scenario, &file, mode, &mut signals),
        (None, None) => Mission::new(&scenario).and_then(|m| m.run_observed(mode, None, &mut signals)),
        (Some(_), Some(_)) => return Err(PyValueError::new_err("`mcap` is not supported with a Python `controller`")),
        (Some(callable), None) => {
            let mission = Mission::new(&scenario).map_err(|e| PyValueError::new_err(e.to_string()))?;
            let mut raised: Option<PyErr> = None;
            let mut hook = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| -> Result<(), Error> {
                let result = callable.call1((t, array1(py, q), array1(py, v), array1(py, tau))).and_then(|out| {
                    let mut buf = [0.0; cfsr::core::MAX_NV];
                    vector(&out, "tau returned by controller", tau.len(), &mut buf).map(|x| tau.copy_from_slice(x))
                });
                result.map_err(|e| {
                    raised = Some(e);
                    CONTROLLER_FAILED
                })
            };
            let result = mission.run_observed(mode, Some(&mut hook), &mut signals);
            if let Some(e) = raised {
                return Err(e);
            }
            result
        }
    };
    if let Some(e) = signals.raised {
        return Err(e);
    }
    let (summary, series) = result.map_err(|e| PyValueError::new_err(e.to_string()))?;
    // Not kept with `dataframe=True`, whose table of the logged steps is returned instead.
    let series = series.unwrap_or_default();
    let d = PyDict::new(py);
    let value = serde_json::to_value(&summary).map_err(|e| PyValueError::new_err(e.to_string()))?;
    for (k, v) in value.as_object().into_iter().flatten() {
        match v {
            serde_json::Value::String(s) => d.set_item(k, s)?,
            serde_json::Value::Bool(b) => d.set_item(k, *b)?,
            other => d.set_item(k, other.as_f64())?,
        }
    }
    let s = PyDict::new(py);
    s.set_item("t", array1(py, &series.t))?;
    s.set_item("ee_error_m", array1(py, &series.ee_error_m))?;
    s.set_item("base_displacement_m", array1(py, &series.base_displacement_m))?;
    s.set_item("base_force_n", array1(py, &series.base_force_n))?;
    let steps = signals.t.len();
    s.set_item("t_logged", array1(py, &signals.t))?;
    if let (Some(nq), Some(nv)) = (signals.q.len().checked_div(steps), signals.v.len().checked_div(steps)) {
        if nq * steps != signals.q.len() || nv * steps != signals.v.len() {
            return Err(PyValueError::new_err("the run's samples do not match its series"));
        }
        s.set_item("q", array2_from_vec(py, steps, nq, std::mem::take(&mut signals.q)))?;
        s.set_item("v", array2_from_vec(py, steps, nv, std::mem::take(&mut signals.v)))?;
    }
    // The free target (docs/capture.md): one row per step, LVLH axes.
    let rows = |x: &[[f64; 3]]| array2_from_vec(py, x.len(), 3, x.iter().flatten().copied().collect());
    if !series.target_position_m.is_empty() {
        s.set_item("target_position", rows(&series.target_position_m))?;
        let q: Vec<f64> = series.target_quaternion_xyzw.iter().flatten().copied().collect();
        s.set_item("target_quaternion", array2_from_vec(py, series.target_quaternion_xyzw.len(), 4, q))?;
        s.set_item("target_velocity", rows(&series.target_velocity_mps))?;
        s.set_item("target_angular_velocity", rows(&series.target_angular_velocity_radps))?;
        s.set_item("grasp_force", rows(&series.grasp_force_n))?;
        s.set_item("grasp_torque", rows(&series.grasp_torque_nm))?;
    }
    match signals.record.take() {
        Some(record) => d.set_item("series", table(py, &record)?)?,
        None => d.set_item("series", s)?,
    }
    Ok(d)
}

/// The steps of `record` as a ``pandas.DataFrame``: ``t_s``, ``mode``, ``saturated``, then the
/// numeric columns, the columns of ``cfsr run --series``.
fn table<'py>(py: Python<'py>, record: &RunRecord) -> PyResult<Bound<'py, PyAny>> {
    let columns = PyDict::new(py);
    let t: Vec<f64> = record.steps.iter().map(|s| s.t_s).collect();
    columns.set_item("t_s", array1(py, &t))?;
    columns.set_item("mode", record.steps.iter().map(|s| s.mode).collect::<Vec<_>>())?;
    columns.set_item("saturated", record.steps.iter().map(|s| s.saturated).collect::<Vec<_>>())?;
    for name in record.column_names().skip(1) {
        columns.set_item(name, array1(py, &record.column(name).unwrap_or_default()))?;
    }
    py.import("pandas")?.getattr("DataFrame")?.call1((columns,))
}

/// The built-in default scenario as TOML text (every key).
#[pyfunction]
pub fn default_scenario() -> String {
    Scenario::default().to_toml()
}
