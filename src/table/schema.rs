//! Columns, their types and the values of a row.

use super::TableError;

/// The type of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnType {
    /// 64-bit float (Parquet DOUBLE).
    F64,
    /// Signed 64-bit integer (Parquet INT64).
    I64,
    /// Unsigned 64-bit integer (Parquet INT64, logical type UINT_64).
    U64,
    /// Boolean (Parquet BOOLEAN).
    Bool,
    /// UTF-8 text (Parquet BYTE_ARRAY, logical type STRING).
    Str,
}

impl ColumnType {
    /// The lower-case name used in messages: `f64`, `i64`, `u64`, `bool`, `str`.
    pub fn name(self) -> &'static str {
        match self {
            ColumnType::F64 => "f64",
            ColumnType::I64 => "i64",
            ColumnType::U64 => "u64",
            ColumnType::Bool => "bool",
            ColumnType::Str => "str",
        }
    }
}

/// A named column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// The column name (unique in a table).
    pub name: String,
    /// Its type.
    pub ty: ColumnType,
}

impl Column {
    /// A column named `name` of type `ty`.
    pub fn new(name: impl Into<String>, ty: ColumnType) -> Column {
        Column { name: name.into(), ty }
    }
}

/// One cell of a row.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A float.
    F64(f64),
    /// A signed integer.
    I64(i64),
    /// An unsigned integer.
    U64(u64),
    /// A boolean.
    Bool(bool),
    /// Text.
    Str(String),
}

impl Value {
    /// The column type this value belongs to.
    pub fn ty(&self) -> ColumnType {
        match self {
            Value::F64(_) => ColumnType::F64,
            Value::I64(_) => ColumnType::I64,
            Value::U64(_) => ColumnType::U64,
            Value::Bool(_) => ColumnType::Bool,
            Value::Str(_) => ColumnType::Str,
        }
    }

    /// The value as a float (integers converted, booleans 0/1); `None` for text.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::F64(x) => Some(*x),
            Value::I64(x) => Some(*x as f64),
            Value::U64(x) => Some(*x as f64),
            Value::Bool(b) => Some(f64::from(u8::from(*b))),
            Value::Str(_) => None,
        }
    }
}

/// Checks that the column names are non-empty and unique.
pub(super) fn check_columns(columns: &[Column]) -> Result<(), TableError> {
    for (k, c) in columns.iter().enumerate() {
        if c.name.is_empty() || columns[..k].iter().any(|o| o.name == c.name) {
            return Err(TableError::BadColumnName { name: c.name.clone() });
        }
    }
    Ok(())
}

/// Checks that `row` has one value of the right type per column.
pub(super) fn check_row(columns: &[Column], row: &[Value]) -> Result<(), TableError> {
    if row.len() != columns.len() {
        return Err(TableError::RowLength { expected: columns.len(), found: row.len() });
    }
    match columns.iter().zip(row).find(|(c, v)| c.ty != v.ty()) {
        Some((c, v)) => Err(TableError::ValueType { column: c.name.clone(), expected: c.ty, found: v.ty() }),
        None => Ok(()),
    }
}
