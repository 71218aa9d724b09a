//! Errors of the table writer and reader.

use std::fmt;
use std::path::PathBuf;

use super::ColumnType;
use crate::output_file::OutputError;

/// Why a table could not be written or read.
#[derive(Debug)]
pub enum TableError {
    /// A column name is empty or repeated.
    BadColumnName {
        /// The name.
        name: String,
    },
    /// A row has the wrong number of values.
    RowLength {
        /// The number of columns.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// A value does not have its column's type.
    ValueType {
        /// The column.
        column: String,
        /// The column's type.
        expected: ColumnType,
        /// The value's type.
        found: ColumnType,
    },
    /// A path's extension names no table format.
    UnknownFormat {
        /// The path.
        path: PathBuf,
    },
    /// A Parquet file to read has a column of a type tables do not hold (nested, decimal, ...).
    UnsupportedColumn {
        /// The column.
        name: String,
    },
    /// Writing or reading bytes.
    Io(std::io::Error),
    /// Creating or committing the output file.
    Output(OutputError),
    /// The Parquet encoder or decoder.
    Parquet(parquet::errors::ParquetError),
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TableError::BadColumnName { name } => write!(f, "table column name `{name}` is empty or repeated"),
            TableError::RowLength { expected, found } => {
                write!(f, "table row has {found} values for {expected} columns")
            }
            TableError::ValueType { column, expected, found } => {
                write!(f, "table column `{column}` holds {} values, got a {} value", expected.name(), found.name())
            }
            TableError::UnknownFormat { path } => {
                write!(f, "{}: unknown table format (use a .parquet or .csv extension)", path.display())
            }
            TableError::UnsupportedColumn { name } => write!(f, "Parquet column `{name}` has an unsupported type"),
            TableError::Io(e) => write!(f, "table I/O: {e}"),
            TableError::Output(e) => write!(f, "{e}"),
            TableError::Parquet(e) => write!(f, "Parquet: {e}"),
        }
    }
}

impl std::error::Error for TableError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TableError::Io(e) => Some(e),
            TableError::Output(e) => Some(e),
            TableError::Parquet(e) => Some(e),
            _ => None,
        }
    }
}

impl From<std::io::Error> for TableError {
    /// An I/O error.
    fn from(e: std::io::Error) -> Self {
        TableError::Io(e)
    }
}

impl From<OutputError> for TableError {
    /// An output-file error.
    fn from(e: OutputError) -> Self {
        TableError::Output(e)
    }
}

impl From<parquet::errors::ParquetError> for TableError {
    /// A Parquet error.
    fn from(e: parquet::errors::ParquetError) -> Self {
        TableError::Parquet(e)
    }
}
