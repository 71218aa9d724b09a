//! Monte Carlo campaigns from Python: the campaign's size and columns, run `i`'s scenario, the
//! part of a chunk of runs `[start, stop)` computed with the GIL released (the unit of work of
//! `cfsr.campaign.run` on threads or Dask workers), and the output directory
//! ([`CampaignOutput`]: lock, checked parts, `runs.parquet` merged in run order,
//! `summary.json`, `report.html`). Sampling, flying, the part format and the outputs are
//! `cfsr::campaign`'s.

use std::path::{Path, PathBuf};

use cfsr::campaign::{encode_part, Campaign, CampaignDir, CampaignError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// A campaign error as a `ValueError` carrying the Rust message (which names the key).
fn campaign_err(e: CampaignError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The campaign of TOML `text`; relative scenario paths resolve against `base_dir`.
fn parse(text: &str, base_dir: &str) -> PyResult<Campaign> {
    Campaign::from_toml_str(text, Path::new(base_dir)).map_err(campaign_err)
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
/// returns its rows as a campaign part: the bytes of a Parquet table with the columns of
/// ``campaign_columns``, the campaign identity and the row checksum in its footer (the one
/// table format of a campaign directory). A failed or diverged run is a row like the others
/// (its ``status`` and ``error``); a range outside ``[0, runs]`` raises ``ValueError``.
#[pyfunction]
pub fn campaign_part<'py>(
    py: Python<'py>,
    text: &str,
    base_dir: &str,
    start: u64,
    stop: u64,
) -> PyResult<Bound<'py, PyBytes>> {
    let campaign = parse(text, base_dir)?;
    if start > stop || stop > campaign.runs() {
        return Err(PyValueError::new_err(format!(
            "chunk [{start}, {stop}) is not a range of the campaign's runs [0, {})",
            campaign.runs()
        )));
    }
    let bytes = py
        .detach(|| {
            let rows: Vec<_> = (start..stop).filter_map(|i| campaign.run_one(i, &|| false)).collect();
            encode_part(&campaign, &rows)
        })
        .map_err(campaign_err)?;
    Ok(PyBytes::new(py, &bytes))
}

/// The output directory of a campaign, owned (locked) by this object from its creation to
/// ``finish``: ``cfsr.campaign.run(..., out=DIR)`` stores every chunk's part through it, in the
/// format and with the checks of ``cfsr campaign --out`` (the same Rust code).
#[pyclass(module = "cfsr._cfsr")]
pub struct CampaignOutput {
    /// The campaign.
    campaign: Campaign,
    /// The locked directory (`None` once finished).
    dir: Option<CampaignDir>,
}

#[pymethods]
impl CampaignOutput {
    /// Opens ``out_dir`` for the campaign ``text``: takes its lock (``ValueError`` if another
    /// campaign writes there), then with ``resume`` checks every table there (identity,
    /// checksum; ``ValueError`` naming the file), else removes an earlier campaign's tables.
    /// ``path``: the campaign file, for the ``--materialize`` commands of the report.
    #[new]
    #[pyo3(signature = (text, base_dir, out_dir, path=None, resume=false))]
    fn new(text: &str, base_dir: &str, out_dir: PathBuf, path: Option<PathBuf>, resume: bool) -> PyResult<Self> {
        let campaign = match path {
            Some(p) => Campaign::from_file(&p).map_err(campaign_err)?,
            None => parse(text, base_dir)?,
        };
        let dir = CampaignDir::open(&campaign, &out_dir, resume).map_err(campaign_err)?;
        Ok(Self { campaign, dir: Some(dir) })
    }

    /// Whether run ``index`` is already written in the directory.
    fn is_written(&self, index: u64) -> bool {
        self.dir.as_ref().is_some_and(|d| d.is_written(index))
    }

    /// Stores a part made by ``campaign_part`` (after checking its identity and checksum);
    /// returns its number of rows.
    fn add_part(&mut self, py: Python<'_>, part: &[u8]) -> PyResult<u64> {
        let dir = self.dir.as_mut().ok_or_else(|| PyValueError::new_err("the campaign output is finished"))?;
        py.detach(|| dir.add_part(part)).map_err(campaign_err)
    }

    /// Releases the directory without finishing it (a no-op once finished): its parts stay,
    /// for ``cfsr campaign --resume`` or ``run(..., resume=True)``.
    fn close(&mut self) {
        self.dir = None;
    }

    /// Merges the parts into ``runs.parquet`` in run order, writes ``summary.json`` and
    /// ``report.html`` and releases the directory. Returns (rows, successes).
    #[pyo3(signature = (interrupted=false))]
    fn finish(&mut self, py: Python<'_>, interrupted: bool) -> PyResult<(u64, u64)> {
        let dir = self.dir.take().ok_or_else(|| PyValueError::new_err("the campaign output is finished"))?;
        let campaign = &self.campaign;
        let outcome = py.detach(|| dir.finish(campaign, interrupted)).map_err(campaign_err)?;
        Ok((outcome.rows, outcome.successes))
    }
}

/// Registers the campaign functions in the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CampaignOutput>()?;
    m.add_function(wrap_pyfunction!(campaign_runs, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_columns, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_materialize, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_part, m)?)?;
    Ok(())
}
