//! The `*_batch` methods' row loop: rows spread over rayon's persistent worker pool with the GIL
//! released, each task evaluating on a workspace taken from the robot's own pool.
//!
//! A batch call neither starts threads nor builds a `Data` once its robot has run a batch (a
//! workspace is a few hundred kilobytes, tens of microseconds to construct), so a batch of a
//! few rows costs about as much as the same calls in a loop. Workspaces stay with one robot:
//! an algorithm may leave entries it never writes for that model (structural zeros) as they
//! were when the workspace was built.

use std::sync::Mutex;

use cfsr_core::Data;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

/// Rows per task below which a batch is split into fewer tasks (one row is about a microsecond;
/// handing a task to another thread costs a few).
const MIN_ROWS_PER_TASK: usize = 32;

/// A robot's spare workspaces for its batch tasks.
#[derive(Default)]
pub struct Workspaces(Mutex<Vec<Box<Data>>>);

impl Workspaces {
    /// `n` workspaces: the spare ones first, new ones for the rest.
    fn take(&self, n: usize) -> Vec<Box<Data>> {
        let mut spare = self.0.lock().unwrap_or_else(|e| e.into_inner());
        let kept = spare.len().saturating_sub(n);
        let mut out = spare.split_off(kept);
        drop(spare);
        out.resize_with(n, || Box::new(Data::new()));
        out
    }

    /// Returns workspaces to the spares.
    fn put_back(&self, done: Vec<Box<Data>>) {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).extend(done);
    }
}

/// Runs `f(data, first + k, row_k)` over the rows of `chunk`; the first failing row is reported.
fn run_chunk<F>(
    f: &F,
    data: &mut Data,
    first: usize,
    chunk: &mut [f64],
    out_cols: usize,
) -> Result<(), (usize, cfsr_core::Error)>
where
    F: Fn(&mut Data, usize, &mut [f64]) -> cfsr_core::Result<()>,
{
    for (k, row) in chunk.chunks_exact_mut(out_cols).enumerate() {
        f(data, first + k, row).map_err(|e| (first + k, e))?;
    }
    Ok(())
}

/// Evaluates `f(data, row, out_row)` for rows `0..n` on all cores, on workspaces of
/// `workspaces`; the first failing row (the lowest index) is reported.
fn parallel_rows<F>(
    workspaces: &Workspaces,
    n: usize,
    out_cols: usize,
    f: F,
) -> Result<Vec<f64>, (usize, cfsr_core::Error)>
where
    F: Fn(&mut Data, usize, &mut [f64]) -> cfsr_core::Result<()> + Sync,
{
    let mut out = vec![0.0; n * out_cols];
    if n == 0 {
        return Ok(out);
    }
    let tasks = rayon::current_num_threads().min(n.div_ceil(MIN_ROWS_PER_TASK)).max(1);
    let rows_per = n.div_ceil(tasks);
    let mut datas = workspaces.take(out.chunks(rows_per * out_cols).len());
    let results: Vec<_> = if let [data] = datas.as_mut_slice() {
        vec![run_chunk(&f, data, 0, &mut out, out_cols)]
    } else {
        out.par_chunks_mut(rows_per * out_cols)
            .zip(datas.par_iter_mut())
            .enumerate()
            .map(|(t, (chunk, data))| run_chunk(&f, data, t * rows_per, chunk, out_cols))
            .collect()
    };
    workspaces.put_back(datas);
    // Chunks are collected in row order, so the first error is the lowest failing row.
    match results.into_iter().find_map(|r| r.err()) {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// Row `i` of the row-major matrix `s` with `w` columns.
#[inline]
pub fn row_of(s: &[f64], i: usize, w: usize) -> &[f64] {
    &s[i * w..(i + 1) * w]
}

/// `parallel_rows(workspaces, n, out_cols, f)` with the GIL released; a failing row becomes a
/// `ValueError` naming `method` and the row.
pub fn detached_rows<F>(
    py: Python<'_>,
    workspaces: &Workspaces,
    method: &str,
    n: usize,
    out_cols: usize,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(&mut Data, usize, &mut [f64]) -> cfsr_core::Result<()> + Sync,
{
    let f = &f;
    py.detach(move || parallel_rows(workspaces, n, out_cols, f))
        .map_err(|(row, e)| PyValueError::new_err(format!("{method}: row {row}: {e}")))
}
