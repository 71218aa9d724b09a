//! The table writer: Parquet round trip of every column type, row groups, CSV quoting
//! (RFC 4180), schema errors.

use cfsr::table::{read_parquet, Column, ColumnType, Format, TableError, TableFile, TableWriter, Value};

/// The columns of the test table, one per type.
fn columns() -> Vec<Column> {
    vec![
        Column::new("x[0]", ColumnType::F64),
        Column::new("n", ColumnType::I64),
        Column::new("run", ColumnType::U64),
        Column::new("ok", ColumnType::Bool),
        Column::new("note", ColumnType::Str),
    ]
}

/// Row `i` of the test table (covers NaN, ±inf, extreme integers, quotes and commas).
fn row(i: u64) -> Vec<Value> {
    let x = match i % 4 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => -1e-300,
        _ => i as f64 * 0.1,
    };
    let n = if i == 0 { i64::MIN } else { -(i as i64) };
    let run = if i == 1 { u64::MAX } else { i };
    vec![
        Value::F64(x),
        Value::I64(n),
        Value::U64(run),
        Value::Bool(i.is_multiple_of(3)),
        Value::Str(format!("a,\"b\" é{i}")),
    ]
}

#[test]
fn parquet_round_trips_every_type_across_row_groups() {
    let dir = tempdir("parquet");
    let path = dir.join("t.parquet");
    let mut file = TableFile::create(&path, Format::Parquet, &columns()).unwrap().with_row_group_rows(7);
    for i in 0..50 {
        file.push_row(&row(i)).unwrap();
    }
    assert!(!path.exists(), "the final path appears only once the table is finished");
    file.finish().unwrap();
    let rows = read_parquet(&path).unwrap();
    assert_eq!(rows.columns(), columns().as_slice());
    let read: Vec<Vec<Value>> = rows.map(Result::unwrap).collect();
    assert_eq!(read.len(), 50);
    for (i, got) in read.iter().enumerate() {
        let want = row(i as u64);
        match (&got[0], &want[0]) {
            (Value::F64(a), Value::F64(b)) => assert_eq!(a.to_bits(), b.to_bits(), "row {i}"),
            other => panic!("row {i}: {other:?}"),
        }
        assert_eq!(got[1..], want[1..], "row {i}");
    }
}

#[test]
fn csv_quotes_fields_and_prints_round_trip_floats() {
    let mut w = TableWriter::new(Vec::new(), Format::Csv, &columns()).unwrap();
    w.push_row(&row(0)).unwrap();
    w.push_row(&row(3)).unwrap();
    w.push_row(&[Value::F64(0.1 + 0.2), Value::I64(0), Value::U64(0), Value::Bool(false), Value::Str("x".into())])
        .unwrap();
    let text = String::from_utf8(w.finish().unwrap()).unwrap();
    let expected = "x[0],n,run,ok,note\n\
                    NaN,-9223372036854775808,0,true,\"a,\"\"b\"\" é0\"\n\
                    0.30000000000000004,-3,3,true,\"a,\"\"b\"\" é3\"\n\
                    0.30000000000000004,0,0,false,x\n";
    assert_eq!(text, expected);
}

#[test]
fn schema_errors_name_the_column() {
    let dup = [Column::new("a", ColumnType::F64), Column::new("a", ColumnType::I64)];
    let e = TableWriter::new(Vec::new(), Format::Csv, &dup).err().unwrap();
    assert!(matches!(&e, TableError::BadColumnName { name } if name == "a"), "{e}");
    let mut w = TableWriter::new(Vec::new(), Format::Parquet, &columns()).unwrap();
    let mut bad = row(1);
    bad[3] = Value::F64(1.0);
    let e = w.push_row(&bad).unwrap_err();
    assert!(e.to_string().contains("`ok`"), "{e}");
    let e = w.push_row(&row(1)[..2]).unwrap_err();
    assert!(matches!(e, TableError::RowLength { expected: 5, found: 2 }), "{e}");
    let e = Format::from_path("t.txt".as_ref()).unwrap_err();
    assert!(matches!(e, TableError::UnknownFormat { .. }));
    assert_eq!(Format::from_path("T.PARQUET".as_ref()).unwrap(), Format::Parquet);
}

#[test]
fn unfinished_table_leaves_no_file() {
    let dir = tempdir("unfinished");
    let path = dir.join("t.csv");
    let mut file = TableFile::create(&path, Format::Csv, &columns()).unwrap();
    file.push_row(&row(2)).unwrap();
    drop(file);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "temporary file removed, nothing at the path");
}

/// A fresh empty directory under the target directory for test `name`.
pub fn tempdir(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("campaign").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
