//! Columnar tables (feature `table`): a schema of named, typed columns, rows appended one at
//! a time and streamed to Apache Parquet (in row groups, so memory stays bounded whatever the
//! number of rows) or CSV; and a reader of such Parquet files. Campaign results
//! (`cfsr campaign`) and time series (`cfsr run --series`) are written with it
//! (`docs/campaigns.md#runs-table`).
//!
//! ```no_run
//! use cfsr::table::{Column, ColumnType, Format, TableFile, Value};
//! let columns = [Column::new("t_s", ColumnType::F64), Column::new("mode", ColumnType::Str)];
//! let mut file = TableFile::create("out.parquet".as_ref(), Format::Parquet, &columns)?;
//! file.push_row(&[Value::F64(0.0), Value::Str("controlled_floating".into())])?;
//! file.finish()?;
//! # Ok::<(), cfsr::table::TableError>(())
//! ```

mod csv;
mod error;
mod parquet_file;
mod reader;
mod schema;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use error::TableError;
pub use reader::{read_parquet, ParquetRows};
pub use schema::{Column, ColumnType, Value};

use crate::output_file;

/// Rows per Parquet row group unless [`TableWriter::with_row_group_rows`] says otherwise.
pub const DEFAULT_ROW_GROUP_ROWS: usize = 4096;

/// The file format of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Apache Parquet, Snappy-compressed, one row group per [`DEFAULT_ROW_GROUP_ROWS`] rows.
    Parquet,
    /// Comma-separated values with a header line (RFC 4180 quoting; floats in shortest
    /// round-trip form, `NaN`, `inf`).
    Csv,
}

impl Format {
    /// The format named by a path's extension: `.parquet` or `.csv` (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Format, TableError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("parquet") => Ok(Format::Parquet),
            Some("csv") => Ok(Format::Csv),
            _ => Err(TableError::UnknownFormat { path: path.to_owned() }),
        }
    }
}

/// The encoder behind a [`TableWriter`].
enum Sink<W: Write + Send> {
    /// Parquet row groups.
    Parquet(parquet_file::ParquetSink<W>),
    /// CSV lines.
    Csv(csv::CsvSink<W>),
}

/// A streaming table writer over any byte sink: rows are checked against the schema and
/// encoded as they come (Parquet buffers at most one row group).
pub struct TableWriter<W: Write + Send> {
    /// The columns, in row order.
    columns: Vec<Column>,
    /// The encoder.
    sink: Sink<W>,
}

impl<W: Write + Send> TableWriter<W> {
    /// A writer of `columns` in `format` to `out`; column names must be unique and non-empty.
    pub fn new(out: W, format: Format, columns: &[Column]) -> Result<Self, TableError> {
        check_columns(columns)?;
        let sink = match format {
            Format::Parquet => Sink::Parquet(parquet_file::ParquetSink::new(out, columns, DEFAULT_ROW_GROUP_ROWS)?),
            Format::Csv => Sink::Csv(csv::CsvSink::new(out, columns)?),
        };
        Ok(Self { columns: columns.to_vec(), sink })
    }

    /// Sets the number of rows per Parquet row group (at least 1; no effect on CSV).
    pub fn with_row_group_rows(mut self, rows: usize) -> Self {
        if let Sink::Parquet(p) = &mut self.sink {
            p.set_row_group_rows(rows.max(1));
        }
        self
    }

    /// The columns, in row order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Appends one row: one value per column, of the column's type.
    pub fn push_row(&mut self, row: &[Value]) -> Result<(), TableError> {
        check_row(&self.columns, row)?;
        match &mut self.sink {
            Sink::Parquet(p) => p.push_row(row),
            Sink::Csv(c) => c.push_row(row),
        }
    }

    /// Writes the buffered rows out now (a Parquet row group, or flushes the CSV sink).
    pub fn flush(&mut self) -> Result<(), TableError> {
        match &mut self.sink {
            Sink::Parquet(p) => p.flush_row_group(),
            Sink::Csv(c) => c.flush(),
        }
    }

    /// Writes the remaining rows and the file footer; returns the sink.
    pub fn finish(self) -> Result<W, TableError> {
        self.finish_with_metadata(&[])
    }

    /// [`TableWriter::finish`] with key-value `metadata` in the Parquet footer (ignored by CSV).
    pub fn finish_with_metadata(self, metadata: &[(String, String)]) -> Result<W, TableError> {
        match self.sink {
            Sink::Parquet(p) => p.finish(metadata),
            Sink::Csv(c) => c.finish(),
        }
    }
}

/// A table written to a file whole or not at all: it is written to `.NAME.partial` next to
/// the path and renamed into place by [`TableFile::finish`] (`docs/reliability.md#output-paths`);
/// dropped unfinished, the temporary file is removed.
pub struct TableFile {
    /// The writer over the temporary file (`None` once finished).
    writer: Option<TableWriter<std::fs::File>>,
    /// The temporary file.
    partial: PathBuf,
    /// The final path.
    path: PathBuf,
}

impl TableFile {
    /// Starts writing `columns` to `path` in `format` (checks the path like every output).
    pub fn create(path: &Path, format: Format, columns: &[Column]) -> Result<TableFile, TableError> {
        let (file, partial) = output_file::create_partial(path)?;
        match TableWriter::new(file, format, columns) {
            Ok(writer) => Ok(TableFile { writer: Some(writer), partial, path: path.to_owned() }),
            Err(e) => {
                let _ = std::fs::remove_file(&partial);
                Err(e)
            }
        }
    }

    /// Sets the number of rows per Parquet row group (see [`TableWriter::with_row_group_rows`]).
    pub fn with_row_group_rows(mut self, rows: usize) -> Self {
        self.writer = self.writer.take().map(|w| w.with_row_group_rows(rows));
        self
    }

    /// Appends one row (see [`TableWriter::push_row`]).
    pub fn push_row(&mut self, row: &[Value]) -> Result<(), TableError> {
        self.writer.as_mut().map_or(Ok(()), |w| w.push_row(row))
    }

    /// Writes the buffered rows to the temporary file now.
    pub fn flush(&mut self) -> Result<(), TableError> {
        self.writer.as_mut().map_or(Ok(()), TableWriter::flush)
    }

    /// Completes the file and renames it to its final path.
    pub fn finish(self) -> Result<(), TableError> {
        self.finish_with_metadata(&[])
    }

    /// [`TableFile::finish`] with key-value `metadata` in the Parquet footer.
    pub fn finish_with_metadata(mut self, metadata: &[(String, String)]) -> Result<(), TableError> {
        let Some(writer) = self.writer.take() else { return Ok(()) };
        let file = writer.finish_with_metadata(metadata).inspect_err(|_| {
            // The last row group or the footer could not be written (e.g. a full disk).
            let _ = std::fs::remove_file(&self.partial);
        })?;
        output_file::commit(file, &self.partial, &self.path)?;
        Ok(())
    }
}

impl Drop for TableFile {
    /// Removes the temporary file of a table that was not finished.
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

/// Checks that the column names are non-empty and unique.
fn check_columns(columns: &[Column]) -> Result<(), TableError> {
    for (k, c) in columns.iter().enumerate() {
        if c.name.is_empty() || columns[..k].iter().any(|o| o.name == c.name) {
            return Err(TableError::BadColumnName { name: c.name.clone() });
        }
    }
    Ok(())
}

/// Checks that `row` has one value of the right type per column.
fn check_row(columns: &[Column], row: &[Value]) -> Result<(), TableError> {
    if row.len() != columns.len() {
        return Err(TableError::RowLength { expected: columns.len(), found: row.len() });
    }
    match columns.iter().zip(row).find(|(c, v)| c.ty != v.ty()) {
        Some((c, v)) => Err(TableError::ValueType { column: c.name.clone(), expected: c.ty, found: v.ty() }),
        None => Ok(()),
    }
}
