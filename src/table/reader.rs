//! Reading the Parquet tables the writer produces (flat columns of the five [`ColumnType`]s),
//! one row at a time.

use std::fs::File;
use std::path::Path;

use parquet::basic::{IntType, LogicalType, Type as PhysicalType};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::reader::RowIter;
use parquet::record::Field;

use super::{Column, ColumnType, TableError, Value};

/// The rows of a Parquet file, in file order.
pub struct ParquetRows {
    /// The file's columns.
    columns: Vec<Column>,
    /// The footer's key-value metadata.
    metadata: Vec<(String, String)>,
    /// The record iterator.
    rows: RowIter<'static>,
}

/// Opens the Parquet table at `path`: its columns and an iterator over its rows.
pub fn read_parquet(path: &Path) -> Result<ParquetRows, TableError> {
    let reader = SerializedFileReader::new(File::open(path)?)?;
    let descr = reader.metadata().file_metadata().schema_descr_ptr();
    let columns = descr
        .columns()
        .iter()
        .map(|c| {
            let ty = match (c.physical_type(), c.logical_type_ref()) {
                (PhysicalType::DOUBLE, _) => ColumnType::F64,
                (PhysicalType::INT64, Some(LogicalType::Integer(IntType { is_signed: false, .. }))) => ColumnType::U64,
                (PhysicalType::INT64, _) => ColumnType::I64,
                (PhysicalType::BOOLEAN, _) => ColumnType::Bool,
                (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)) => ColumnType::Str,
                _ => return Err(TableError::UnsupportedColumn { name: c.name().to_owned() }),
            };
            if c.path().parts().len() != 1 {
                return Err(TableError::UnsupportedColumn { name: c.name().to_owned() });
            }
            Ok(Column::new(c.name(), ty))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let metadata = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| kv.iter().map(|e| (e.key.clone(), e.value.clone().unwrap_or_default())).collect())
        .unwrap_or_default();
    let rows = RowIter::from_file_into(Box::new(reader));
    Ok(ParquetRows { columns, metadata, rows })
}

impl ParquetRows {
    /// The file's columns, in row order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The value of `key` in the footer's key-value metadata.
    pub fn metadata(&self, key: &str) -> Option<&str> {
        self.metadata.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

impl Iterator for ParquetRows {
    type Item = Result<Vec<Value>, TableError>;

    /// The next row, one value per column.
    fn next(&mut self) -> Option<Self::Item> {
        let row = match self.rows.next()? {
            Ok(row) => row,
            Err(e) => return Some(Err(e.into())),
        };
        let values = row
            .get_column_iter()
            .map(|(name, field)| match field {
                Field::Double(x) => Ok(Value::F64(*x)),
                Field::Long(x) => Ok(Value::I64(*x)),
                Field::ULong(x) => Ok(Value::U64(*x)),
                Field::Bool(b) => Ok(Value::Bool(*b)),
                Field::Str(s) => Ok(Value::Str(s.clone())),
                _ => Err(TableError::UnsupportedColumn { name: name.clone() }),
            })
            .collect();
        Some(values)
    }
}
