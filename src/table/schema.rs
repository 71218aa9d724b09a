//! Columns, their types and the values of a row.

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
