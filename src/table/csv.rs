//! The CSV encoder: a header line, then one line per row (RFC 4180).

use std::io::{BufWriter, Write};

use super::{Column, TableError, Value};

/// CSV lines to a buffered sink.
pub(super) struct CsvSink<W: Write> {
    /// The buffered sink.
    out: BufWriter<W>,
}

impl<W: Write> CsvSink<W> {
    /// Writes the header line of `columns`.
    pub(super) fn new(out: W, columns: &[Column]) -> Result<Self, TableError> {
        let mut out = BufWriter::new(out);
        let names: Vec<String> = columns.iter().map(|c| quote(&c.name)).collect();
        writeln!(out, "{}", names.join(","))?;
        Ok(Self { out })
    }

    /// Writes one row.
    pub(super) fn push_row(&mut self, row: &[Value]) -> Result<(), TableError> {
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                self.out.write_all(b",")?;
            }
            match v {
                Value::F64(x) => write!(self.out, "{x:?}")?,
                Value::I64(x) => write!(self.out, "{x}")?,
                Value::U64(x) => write!(self.out, "{x}")?,
                Value::Bool(b) => write!(self.out, "{b}")?,
                Value::Str(s) => self.out.write_all(quote(s).as_bytes())?,
            }
        }
        self.out.write_all(b"\n")?;
        Ok(())
    }

    /// Flushes the buffered lines.
    pub(super) fn flush(&mut self) -> Result<(), TableError> {
        Ok(self.out.flush()?)
    }

    /// Flushes and returns the sink.
    pub(super) fn finish(self) -> Result<W, TableError> {
        self.out.into_inner().map_err(|e| TableError::Io(e.into_error()))
    }
}

/// `text` as one CSV field: quoted (quotes doubled) when it holds a comma, quote or line break.
fn quote(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}
