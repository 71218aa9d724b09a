//! Monte Carlo campaigns from Python: the campaign's size and columns, run `i`'s scenario, the
//! rows of a chunk of runs `[start, stop)` computed with the GIL released (the unit of work of
//! `cfsr.campaign.run` on threads or Dask workers), and the output directory finished by the
//! local executor's code (`runs.parquet` merged in run order, `summary.json`, `report.html`).
//! Sampling, flying and the outputs are `cfsr::campaign`'s; this module converts the rows into
//! numpy columns.

use std::path::{Path, PathBuf};

use cfsr::campaign::local::{run_local, LocalOptions, PARTS_DIR};
use cfsr::campaign::{Campaign, CampaignError};
use cfsr::table::{ColumnType, Value};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A campaign error as a `ValueError` carrying the Rust message (which names the key).
fn campaign_err(e: CampaignError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The campaign of TOML `text`; relative scenario paths resolve against `base_dir`.
fn parse(text: &str, base_dir: &str) -> PyResult<Campaign> {
    Campaign::from_toml_str(text, Path::new(base_dir)).map_err(campaign_err)
}

/// The values of one column over the runs of a chunk.
enum ColumnValues {
    /// Floats.
    F64(Vec<f64>),
    /// Signed integers.
    I64(Vec<i64>),
    /// Unsigned integers.
    U64(Vec<u64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// Text.
    Str(Vec<String>),
}

impl ColumnValues {
    /// An empty column of type `ty` with room for `n` runs.
    fn new(ty: ColumnType, n: usize) -> Self {
        match ty {
            ColumnType::F64 => Self::F64(Vec::with_capacity(n)),
            ColumnType::I64 => Self::I64(Vec::with_capacity(n)),
            ColumnType::U64 => Self::U64(Vec::with_capacity(n)),
            ColumnType::Bool => Self::Bool(Vec::with_capacity(n)),
            ColumnType::Str => Self::Str(Vec::with_capacity(n)),
        }
    }

    /// Appends `value`; false if it is not of the column's type.
    fn push(&mut self, value: Value) -> bool {
        match (self, value) {
            (Self::F64(v), Value::F64(x)) => v.push(x),
            (Self::I64(v), Value::I64(x)) => v.push(x),
            (Self::U64(v), Value::U64(x)) => v.push(x),
            (Self::Bool(v), Value::Bool(x)) => v.push(x),
            (Self::Str(v), Value::Str(x)) => v.push(x),
            _ => return false,
        }
        true
    }

    /// The column as a numpy array (a list of str for text).
    fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
        Ok(match self {
            Self::F64(v) => v.into_pyarray(py).into_any(),
            Self::I64(v) => v.into_pyarray(py).into_any(),
            Self::U64(v) => v.into_pyarray(py).into_any(),
            Self::Bool(v) => v.into_pyarray(py).into_any(),
            Self::Str(v) => v.into_pyobject(py)?.into_any(),
        })
    }
}

/// The number of runs of the campaign ``text`` (relative scenario paths against ``base_dir``).
/// Raises ``ValueError`` naming the key of an invalid campaign.
#[pyfunction]
pub fn campaign_runs(text: &str, base_dir: &str) -> PyResult<u64> {
    Ok(parse(text, base_dir)?.runs())
}

/// The columns of the campaign's rows in order, as (name, type) pairs; type is one of
/// ``"f64"``, ``"i64"``, ``"u64"``, ``"bool"``, ``"str"``.
#[pyfunction]
pub fn campaign_columns(text: &str, base_dir: &str) -> PyResult<Vec<(String, &'static str)>> {
    Ok(parse(text, base_dir)?.columns().into_iter().map(|c| (c.name, c.ty.name())).collect())
}

/// The complete scenario TOML of run ``index`` (``cfsr campaign --materialize``).
#[pyfunction]
pub fn campaign_materialize(text: &str, base_dir: &str, index: u64) -> PyResult<String> {
    parse(text, base_dir)?.materialize(index).map_err(campaign_err)
}

/// Runs ``[start, stop)`` of the campaign one after the other with the GIL released and
/// returns the rows by column: name -> numpy array (float64, int64, uint64 or bool) or list
/// of str, in the order of ``campaign_columns``. A failed or diverged run is a row like the
/// others (its ``status`` and ``error``); a range outside ``[0, runs]`` raises ``ValueError``.
#[pyfunction]
pub fn campaign_chunk<'py>(
    py: Python<'py>,
    text: &str,
    base_dir: &str,
    start: u64,
    stop: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let campaign = parse(text, base_dir)?;
    if start > stop || stop > campaign.runs() {
        return Err(PyValueError::new_err(format!(
            "chunk [{start}, {stop}) is not a range of the campaign's runs [0, {})",
            campaign.runs()
        )));
    }
    let rows = py.detach(|| (start..stop).map(|i| campaign.run_one(i)).collect::<Vec<_>>());
    let columns = campaign.columns();
    let n = rows.len();
    let mut values: Vec<ColumnValues> = columns.iter().map(|c| ColumnValues::new(c.ty, n)).collect();
    for (k, row) in rows.into_iter().enumerate() {
        let index = start + k as u64;
        if row.values.len() != columns.len() {
            return Err(PyValueError::new_err(format!(
                "run {index}: {} values for {} columns",
                row.values.len(),
                columns.len()
            )));
        }
        for ((column, buffer), value) in columns.iter().zip(values.iter_mut()).zip(row.values) {
            if !buffer.push(value) {
                return Err(PyValueError::new_err(format!(
                    "run {index}: column `{}` expects {} values",
                    column.name,
                    column.ty.name()
                )));
            }
        }
    }
    let out = PyDict::new(py);
    for (column, buffer) in columns.into_iter().zip(values) {
        out.set_item(column.name, buffer.into_py(py)?)?;
    }
    Ok(out)
}

/// Finishes the output directory ``out_dir`` of a campaign whose rows are all in
/// ``out_dir/runs.parquet`` or in the part files of ``out_dir/CAMPAIGN_PARTS_DIR``: merges them
/// into ``runs.parquet`` in run order (each run once), removes the parts and writes
/// ``summary.json`` and ``report.html``, as ``cfsr campaign --out`` does; runs found in neither
/// are flown first. ``path``: the campaign file, for the ``--materialize`` commands of the
/// report (default: read the campaign from ``text``). Returns (rows, successes).
#[pyfunction]
#[pyo3(signature = (text, base_dir, out_dir, path=None))]
pub fn campaign_finish(
    py: Python<'_>,
    text: &str,
    base_dir: &str,
    out_dir: PathBuf,
    path: Option<PathBuf>,
) -> PyResult<(u64, u64)> {
    let campaign = match path {
        Some(p) => Campaign::from_file(&p).map_err(campaign_err)?,
        None => parse(text, base_dir)?,
    };
    let options = LocalOptions { out_dir, workers: 1, resume: true };
    let outcome = py.detach(|| run_local(&campaign, &options, &|| false, &mut |_| {})).map_err(campaign_err)?;
    Ok((outcome.rows, outcome.successes))
}

/// Registers the campaign functions in the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CAMPAIGN_PARTS_DIR", PARTS_DIR)?;
    m.add_function(wrap_pyfunction!(campaign_finish, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_runs, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_columns, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_materialize, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_chunk, m)?)?;
    Ok(())
}
