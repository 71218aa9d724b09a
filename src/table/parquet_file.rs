//! The Parquet encoder: rows buffered column by column and written as one row group every
//! `row_group_rows` rows, through the `parquet` crate's low-level column writers.

use std::io::Write;
use std::sync::Arc;

use parquet::basic::{Compression, IntType, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::{Column, ColumnType, TableError, Value};

/// The values of one column in the current row group.
enum Buffer {
    /// Floats.
    F64(Vec<f64>),
    /// Signed and unsigned integers (unsigned stored as their two's-complement bits).
    I64(Vec<i64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// Text.
    Str(Vec<ByteArray>),
}

impl Buffer {
    /// An empty buffer for a column of type `ty`.
    fn new(ty: ColumnType) -> Buffer {
        match ty {
            ColumnType::F64 => Buffer::F64(Vec::new()),
            ColumnType::I64 | ColumnType::U64 => Buffer::I64(Vec::new()),
            ColumnType::Bool => Buffer::Bool(Vec::new()),
            ColumnType::Str => Buffer::Str(Vec::new()),
        }
    }

    /// Appends `value` (already checked against the column type).
    fn push(&mut self, value: &Value) {
        match (self, value) {
            (Buffer::F64(v), Value::F64(x)) => v.push(*x),
            (Buffer::I64(v), Value::I64(x)) => v.push(*x),
            (Buffer::I64(v), Value::U64(x)) => v.push(i64::from_ne_bytes(x.to_ne_bytes())),
            (Buffer::Bool(v), Value::Bool(b)) => v.push(*b),
            (Buffer::Str(v), Value::Str(s)) => v.push(ByteArray::from(s.as_str())),
            _ => {}
        }
    }
}

/// The Parquet schema of `columns`: a flat message of required columns.
fn schema(columns: &[Column]) -> Result<Type, TableError> {
    let fields = columns
        .iter()
        .map(|c| {
            let (physical, logical) = match c.ty {
                ColumnType::F64 => (PhysicalType::DOUBLE, None),
                ColumnType::I64 => (PhysicalType::INT64, None),
                ColumnType::U64 => {
                    (PhysicalType::INT64, Some(LogicalType::Integer(IntType { bit_width: 64, is_signed: false })))
                }
                ColumnType::Bool => (PhysicalType::BOOLEAN, None),
                ColumnType::Str => (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)),
            };
            Type::primitive_type_builder(&c.name, physical)
                .with_repetition(Repetition::REQUIRED)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Type::group_type_builder("schema").with_fields(fields).build()?)
}

/// Row groups to a Parquet file being written.
pub(super) struct ParquetSink<W: Write + Send> {
    /// The file writer.
    writer: SerializedFileWriter<W>,
    /// One buffer per column.
    buffers: Vec<Buffer>,
    /// Rows in the buffers.
    rows: usize,
    /// Rows per row group.
    row_group_rows: usize,
}

impl<W: Write + Send> ParquetSink<W> {
    /// Writes the file header of `columns` to `out`.
    pub(super) fn new(out: W, columns: &[Column], row_group_rows: usize) -> Result<Self, TableError> {
        let properties = WriterProperties::builder().set_compression(Compression::SNAPPY).build();
        let writer = SerializedFileWriter::new(out, Arc::new(schema(columns)?), Arc::new(properties))?;
        let buffers = columns.iter().map(|c| Buffer::new(c.ty)).collect();
        Ok(Self { writer, buffers, rows: 0, row_group_rows })
    }

    /// Sets the rows per row group.
    pub(super) fn set_row_group_rows(&mut self, rows: usize) {
        self.row_group_rows = rows;
    }

    /// Buffers one row, writing a row group when it is full.
    pub(super) fn push_row(&mut self, row: &[Value]) -> Result<(), TableError> {
        for (buffer, value) in self.buffers.iter_mut().zip(row) {
            buffer.push(value);
        }
        self.rows += 1;
        if self.rows >= self.row_group_rows {
            self.flush_row_group()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as one row group (nothing if none).
    pub(super) fn flush_row_group(&mut self) -> Result<(), TableError> {
        if self.rows == 0 {
            return Ok(());
        }
        let mut group = self.writer.next_row_group()?;
        for buffer in &mut self.buffers {
            let Some(mut column) = group.next_column()? else { break };
            match buffer {
                Buffer::F64(v) => column.typed::<DoubleType>().write_batch(v, None, None)?,
                Buffer::I64(v) => column.typed::<Int64Type>().write_batch(v, None, None)?,
                Buffer::Bool(v) => column.typed::<BoolType>().write_batch(v, None, None)?,
                Buffer::Str(v) => column.typed::<ByteArrayType>().write_batch(v, None, None)?,
            };
            column.close()?;
            match buffer {
                Buffer::F64(v) => v.clear(),
                Buffer::I64(v) => v.clear(),
                Buffer::Bool(v) => v.clear(),
                Buffer::Str(v) => v.clear(),
            }
        }
        group.close()?;
        self.writer.flush()?;
        self.rows = 0;
        Ok(())
    }

    /// Writes the last row group and the footer with the key-value `metadata`; returns the sink.
    pub(super) fn finish(mut self, metadata: &[(String, String)]) -> Result<W, TableError> {
        self.flush_row_group()?;
        for (key, value) in metadata {
            self.writer.append_key_value_metadata(KeyValue::new(key.clone(), value.clone()));
        }
        Ok(self.writer.into_inner()?)
    }
}
