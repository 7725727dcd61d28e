//! Parquet tables (`--format parquet`): the rows snet writes as CSV, as typed columns with
//! metadata (a sweep's design), readable by pandas, polars, DuckDB and Spark.
//!
//! A table is a header and rows of serde values (each row type serialised field by field, in
//! the CSV's column order). A column's type comes from its values: text → UTF-8 `BYTE_ARRAY`,
//! booleans → `BOOLEAN`, reals (a Rust `f64` stays a real even when it holds 2.0) → `DOUBLE`,
//! integers → unsigned `INT64` (`UINT_64`; seeds use the whole range) or signed `INT64` when a
//! value is negative; a column with a missing value (`None`, the CSV's empty field) is
//! `OPTIONAL`, one with no value at all an optional `DOUBLE`. Pages are Snappy-compressed.

use anyhow::{Context, Result, bail};
use parquet::basic::{Compression, IntType, LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::Field;
use parquet::schema::types::Type;
use serde::Serialize;
use serde_json::{Map, Number, Value};
use std::sync::Arc;

/// Which files a table is written as (`--format`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// CSV only (`runs.csv`, `summary.csv`).
    #[default]
    Csv,
    /// Parquet only (`runs.parquet`, `summary.parquet`).
    Parquet,
    /// Both, side by side.
    Both,
}

impl Format {
    /// Whether CSV files are written.
    #[must_use]
    pub fn csv(self) -> bool {
        matches!(self, Self::Csv | Self::Both)
    }

    /// Whether Parquet files are written.
    #[must_use]
    pub fn parquet(self) -> bool {
        matches!(self, Self::Parquet | Self::Both)
    }
}

/// One row: column name → value.
pub(crate) type Row = Map<String, Value>;

/// A table read back: its columns in order, its rows, its key–value metadata.
pub(crate) type Table = (Vec<String>, Vec<Row>, Vec<(String, String)>);

/// A column's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Text,
    Bool,
    Real,
    UInt,
    Int,
}

/// The kind of a column's values, and whether one is missing.
fn kind_of<'a>(cells: impl Iterator<Item = &'a Value>) -> Result<(Kind, bool)> {
    let (mut text, mut boolean, mut real, mut int, mut negative, mut null) =
        (false, false, false, false, false, false);
    for v in cells {
        match v {
            Value::Null => null = true,
            Value::String(_) => text = true,
            Value::Bool(_) => boolean = true,
            Value::Number(n) if n.is_f64() => real = true,
            Value::Number(n) => {
                int = true;
                negative |= n.is_i64() && !n.is_u64();
            }
            other => bail!("a nested value ({other}) has no column type"),
        }
    }
    let kinds = [text, boolean, real || (!text && !boolean && !int), int];
    Ok(match kinds {
        [true, false, false, false] => (Kind::Text, null),
        [false, true, false, false] => (Kind::Bool, null),
        [false, false, true, _] => (Kind::Real, null),
        [false, false, false, true] if negative => (Kind::Int, null),
        [false, false, false, true] => (Kind::UInt, null),
        _ => bail!("values of several types"),
    })
}

/// `rows` serialised field by field (each must serialise to a map of scalars).
pub(crate) fn rows_of<T: Serialize>(rows: &[T]) -> Result<Vec<Row>> {
    rows.iter()
        .map(|r| match serde_json::to_value(r)? {
            Value::Object(m) => Ok(m),
            other => bail!("a row is not a record: {other}"),
        })
        .collect()
}

/// The Parquet file of `rows` with the columns `header` (in that order) and the key–value
/// file metadata `metadata`.
pub(crate) fn to_parquet(
    header: &[String],
    rows: &[Row],
    metadata: &[(&str, String)],
) -> Result<Vec<u8>> {
    let null = Value::Null;
    let cell = |r: &'_ Row, name: &str| r.get(name).unwrap_or(&null).clone();
    let mut kinds = Vec::with_capacity(header.len());
    let mut fields = Vec::with_capacity(header.len());
    for name in header {
        let (kind, nullable) = kind_of(rows.iter().map(|r| r.get(name.as_str()).unwrap_or(&null)))
            .with_context(|| format!("column {name}"))?;
        let (physical, logical) = match kind {
            Kind::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
            Kind::Bool => (Physical::BOOLEAN, None),
            Kind::Real => (Physical::DOUBLE, None),
            Kind::UInt => (
                Physical::INT64,
                Some(LogicalType::Integer(IntType {
                    bit_width: 64,
                    is_signed: false,
                })),
            ),
            Kind::Int => (Physical::INT64, None),
        };
        let repetition = if nullable {
            Repetition::OPTIONAL
        } else {
            Repetition::REQUIRED
        };
        fields.push(Arc::new(
            Type::primitive_type_builder(name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()?,
        ));
        kinds.push((kind, nullable));
    }
    let schema = Arc::new(
        Type::group_type_builder("snet")
            .with_fields(fields)
            .build()?,
    );
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("snet {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new((*k).to_string(), v.clone()))
                .collect(),
        ))
        .build();
    let mut writer = SerializedFileWriter::new(Vec::new(), schema, Arc::new(props))?;
    let mut group = writer.next_row_group()?;
    let mut k = 0;
    while let Some(mut col) = group.next_column()? {
        let (kind, nullable) = kinds[k];
        let cells: Vec<Value> = rows.iter().map(|r| cell(r, &header[k])).collect();
        let defs: Vec<i16> = cells.iter().map(|v| i16::from(!v.is_null())).collect();
        let defs = nullable.then_some(defs.as_slice());
        let present = cells.iter().filter(|v| !v.is_null());
        match kind {
            Kind::Text => {
                let v: Vec<ByteArray> = present
                    .map(|v| ByteArray::from(v.as_str().unwrap_or_default()))
                    .collect();
                col.typed::<ByteArrayType>().write_batch(&v, defs, None)?;
            }
            Kind::Bool => {
                let v: Vec<bool> = present.map(|v| v.as_bool().unwrap_or_default()).collect();
                col.typed::<BoolType>().write_batch(&v, defs, None)?;
            }
            Kind::Real => {
                let v: Vec<f64> = present.map(|v| v.as_f64().unwrap_or(f64::NAN)).collect();
                col.typed::<DoubleType>().write_batch(&v, defs, None)?;
            }
            Kind::UInt => {
                // UINT_64 is stored in INT64's bits.
                let v: Vec<i64> = present
                    .map(|v| v.as_u64().unwrap_or_default().cast_signed())
                    .collect();
                col.typed::<Int64Type>().write_batch(&v, defs, None)?;
            }
            Kind::Int => {
                let v: Vec<i64> = present.map(|v| v.as_i64().unwrap_or_default()).collect();
                col.typed::<Int64Type>().write_batch(&v, defs, None)?;
            }
        }
        col.close()?;
        k += 1;
    }
    group.close()?;
    Ok(writer.into_inner()?)
}

/// A Parquet file's columns, rows and key–value metadata (what [`to_parquet`] wrote).
pub(crate) fn from_parquet(bytes: Vec<u8>) -> Result<Table> {
    let reader = SerializedFileReader::new(bytes::Bytes::from(bytes))?;
    let meta = reader.metadata().file_metadata();
    let header: Vec<String> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let metadata = meta
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let mut rows = Vec::new();
    for row in reader.get_row_iter(None)? {
        let row = row?;
        let mut m = Map::new();
        for (name, field) in row.get_column_iter() {
            let v = match field {
                Field::Null => Value::Null,
                Field::Bool(b) => Value::Bool(*b),
                Field::Long(x) => Value::Number((*x).into()),
                Field::ULong(x) => Value::Number((*x).into()),
                Field::Double(x) => Number::from_f64(*x).map_or(Value::Null, Value::Number),
                Field::Str(s) => Value::String(s.clone()),
                other => bail!("column {name}: a {other:?} value is not one snet writes"),
            };
            m.insert(name.clone(), v);
        }
        rows.push(m);
    }
    Ok((header, rows, metadata))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct R {
        name: String,
        seed: u64,
        offset: i64,
        time: f64,
        limit: Option<f64>,
        done: bool,
    }

    /// What goes in comes out, typed: u64 seeds above i64::MAX, signed values, reals that
    /// hold whole numbers, missing values, text with commas, the metadata.
    #[test]
    fn a_table_round_trips_with_its_types_and_metadata() {
        let rows = rows_of(&[
            R {
                name: "a, b".into(),
                seed: u64::MAX - 1,
                offset: -3,
                time: 2.0,
                limit: None,
                done: true,
            },
            R {
                name: "ü".into(),
                seed: 7,
                offset: 4,
                time: 0.1,
                limit: Some(1.5),
                done: false,
            },
        ])
        .unwrap_or_else(|e| panic!("{e}"));
        let header: Vec<String> = ["name", "seed", "offset", "time", "limit", "done"]
            .map(String::from)
            .to_vec();
        let bytes = to_parquet(&header, &rows, &[("snet.design", "{\"x\":1}".into())])
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(&bytes[..4], b"PAR1");
        let (h, back, meta) = from_parquet(bytes).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(h, header);
        assert_eq!(back, rows);
        assert!(back[0]["time"].is_f64() && back[0]["seed"].is_u64());
        assert_eq!(
            meta,
            vec![("snet.design".to_string(), "{\"x\":1}".to_string())]
        );
    }

    #[test]
    fn mixed_and_nested_columns_are_refused() {
        let rows = vec![
            Map::from_iter([("a".to_string(), Value::from(1u64))]),
            Map::from_iter([("a".to_string(), Value::from("x"))]),
        ];
        assert!(to_parquet(&["a".into()], &rows, &[]).is_err());
        let nested = vec![Map::from_iter([("a".to_string(), serde_json::json!([1]))])];
        assert!(to_parquet(&["a".into()], &nested, &[]).is_err());
    }
}
