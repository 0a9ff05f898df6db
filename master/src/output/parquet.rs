//! Results as Apache Parquet (`cosim run --format parquet`): one column per recorded variable,
//! typed as the FMI variable (Real → DOUBLE, Integer → INT32, Boolean → BOOLEAN, String →
//! UTF-8 BYTE_ARRAY), Snappy-compressed, with the units in the file's key–value metadata
//! (`cosim.units`: a JSON object from column name to unit) and the recording in row groups of
//! [`ROW_GROUP`] rows. Written on the recorder's writer thread, like the CSV. Read by pandas,
//! polars and Dask (`pandas.read_parquet`), and by `cosim plot`.
//!
//! Unlike the CSV, a Parquet file is readable only once its footer is written: a run that
//! ends, fails or is interrupted (Ctrl-C) closes it properly; a run killed outright (SIGKILL,
//! power loss) leaves a file no reader opens. The CSV stays the default for that reason.

use super::{Column, Kind, Rows};
use crate::algorithm::VarType;
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int32Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::sync::Arc;

/// Rows per row group (about 45 columns × 64 Ki rows × 8 bytes ≈ 23 MB before compression).
pub const ROW_GROUP: usize = 65_536;

/// The key of the units in the file's metadata.
pub const UNITS_KEY: &str = "cosim.units";

/// One column's buffered values.
enum Buf {
    F(Vec<f64>),
    I(Vec<i32>),
    B(Vec<bool>),
    S(Vec<ByteArray>),
}

impl Buf {
    fn len(&self) -> usize {
        match self {
            Buf::F(v) => v.len(),
            Buf::I(v) => v.len(),
            Buf::B(v) => v.len(),
            Buf::S(v) => v.len(),
        }
    }
}

/// Writes a column's buffered values into the row group's column and empties the buffer.
fn put<T: parquet::data_type::DataType>(col: &mut parquet::file::writer::SerializedColumnWriter<'_>, v: &mut Vec<T::T>) -> std::io::Result<()> {
    col.typed::<T>().write_batch(v, None, None).map_err(perr)?;
    v.clear();
    Ok(())
}

/// The writer thread's Parquet sink.
pub struct Sink {
    writer: Option<SerializedFileWriter<std::fs::File>>,
    bufs: Vec<Buf>,
}

fn perr(e: parquet::errors::ParquetError) -> std::io::Error {
    std::io::Error::other(format!("Parquet: {e}"))
}

/// The column kinds of a results file: time, the recorded columns, and the iteration count of
/// the iterated scheme.
#[derive(Clone, Debug)]
pub struct Layout {
    pub names: Vec<String>,
    pub types: Vec<VarType>,
    pub units: Vec<String>,
}

impl Layout {
    pub fn new(columns: &[Column], units: &[String], iterations_column: bool) -> Layout {
        let mut names = vec!["time".to_string()];
        let mut types = vec![VarType::Real];
        let mut u = vec!["s".to_string()];
        for (k, c) in columns.iter().enumerate() {
            names.push(c.header.clone());
            types.push(c.ty);
            u.push(units.get(k).cloned().unwrap_or_default());
        }
        if iterations_column {
            names.push("cosim.iterations".into());
            types.push(VarType::Integer);
            u.push("1".into());
        }
        Layout { names, types, units: u }
    }
}

impl Sink {
    pub fn create(file: std::fs::File, layout: &Layout) -> std::io::Result<Sink> {
        let mut fields = Vec::with_capacity(layout.names.len());
        for (name, ty) in layout.names.iter().zip(&layout.types) {
            let b = match ty {
                VarType::Real => Type::primitive_type_builder(name, PhysicalType::DOUBLE),
                VarType::Integer => Type::primitive_type_builder(name, PhysicalType::INT32),
                VarType::Boolean => Type::primitive_type_builder(name, PhysicalType::BOOLEAN),
                VarType::String => Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY).with_logical_type(Some(LogicalType::String)),
            };
            fields.push(Arc::new(b.with_repetition(Repetition::REQUIRED).build().map_err(perr)?));
        }
        let schema = Arc::new(Type::group_type_builder("results").with_fields(fields).build().map_err(perr)?);
        let units: serde_json::Map<String, serde_json::Value> =
            layout.names.iter().zip(&layout.units).map(|(n, u)| (n.clone(), serde_json::Value::String(u.clone()))).collect();
        // No dictionary for the DOUBLE columns: a simulated signal has few repeated values, so the
        // encoder fills its hash table only to fall back to plain encoding (a profile of full
        // recording had the dictionary's put and rehash at two thirds of the writer thread's
        // own samples).
        let mut props = WriterProperties::builder();
        for (name, ty) in layout.names.iter().zip(&layout.types) {
            if *ty == VarType::Real {
                props = props.set_column_dictionary_enabled(parquet::schema::types::ColumnPath::from(name.as_str()), false);
            }
        }
        let props = props
            .set_compression(Compression::SNAPPY)
            .set_created_by(format!("cosim {}", env!("CARGO_PKG_VERSION")))
            .set_key_value_metadata(Some(vec![KeyValue::new(UNITS_KEY.to_string(), serde_json::Value::Object(units).to_string())]))
            .build();
        let writer = SerializedFileWriter::new(file, schema, Arc::new(props)).map_err(perr)?;
        let bufs = layout
            .types
            .iter()
            .map(|t| match t {
                VarType::Real => Buf::F(Vec::new()),
                VarType::Integer => Buf::I(Vec::new()),
                VarType::Boolean => Buf::B(Vec::new()),
                VarType::String => Buf::S(Vec::new()),
            })
            .collect();
        Ok(Sink { writer: Some(writer), bufs })
    }

    /// Buffers whole rows (`rows` is left empty); writes a row group once [`ROW_GROUP`] rows are
    /// buffered.
    pub(crate) fn push(&mut self, rows: &mut Rows) -> std::io::Result<()> {
        let kinds: Vec<Kind> = self.bufs.iter().map(|b| match b {
            Buf::F(_) => Kind::F,
            Buf::I(_) | Buf::B(_) => Kind::I,
            Buf::S(_) => Kind::S,
        }).collect();
        if !rows.fits(&kinds) {
            return Err(std::io::Error::other(format!("rows that do not fit the {} columns", self.bufs.len())));
        }
        let (mut f, mut i, mut s) = (rows.f.iter(), rows.i.iter(), rows.s.iter());
        for _ in 0..rows.n {
            // `fits` holds enough values of each kind
            for b in self.bufs.iter_mut() {
                match b {
                    Buf::F(v) => v.push(f.next().copied().unwrap_or_default()),
                    Buf::I(v) => v.push(i.next().copied().unwrap_or_default()),
                    Buf::B(v) => v.push(i.next().is_some_and(|&x| x != 0)),
                    Buf::S(v) => v.push(ByteArray::from(s.next().map_or(&[][..], |t| t.as_bytes()).to_vec())),
                }
            }
        }
        rows.clear();
        if self.bufs.first().map_or(0, Buf::len) >= ROW_GROUP {
            self.write_group()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as one row group (nothing when none are buffered).
    pub fn write_group(&mut self) -> std::io::Result<()> {
        if self.bufs.first().map_or(0, Buf::len) == 0 {
            return Ok(());
        }
        let writer = self.writer.as_mut().ok_or_else(|| std::io::Error::other("the Parquet file is closed"))?;
        let mut rg = writer.next_row_group().map_err(perr)?;
        for b in &mut self.bufs {
            let mut col = rg.next_column().map_err(perr)?.ok_or_else(|| std::io::Error::other("fewer Parquet columns than recorded"))?;
            match b {
                Buf::F(v) => put::<DoubleType>(&mut col, v)?,
                Buf::I(v) => put::<Int32Type>(&mut col, v)?,
                Buf::B(v) => put::<BoolType>(&mut col, v)?,
                Buf::S(v) => put::<ByteArrayType>(&mut col, v)?,
            }
            col.close().map_err(perr)?;
        }
        rg.close().map_err(perr)?;
        Ok(())
    }

    /// Writes what is buffered and the footer.
    pub fn close(&mut self) -> std::io::Result<()> {
        self.write_group()?;
        if let Some(w) = self.writer.take() {
            w.close().map_err(perr)?;
        }
        Ok(())
    }
}

/// Writes a table of text cells (a header and rows, as a CSV holds them) as Parquet, each column
/// typed from its cells: DOUBLE when every cell is a number written as Rust writes an f64 (so
/// that "0001", a case id, stays text) or empty (empty → NaN), BOOLEAN when
/// every cell is `true` or `false`, else UTF-8 text. For tables such as a sweep's summary, which
/// a reader (pandas, Dask) should get typed.
pub fn write_table(path: &std::path::Path, headers: &[String], rows: &[Vec<String>]) -> std::io::Result<()> {
    let col = |k: usize| rows.iter().map(move |r| r.get(k).map(String::as_str).unwrap_or(""));
    let types: Vec<VarType> = (0..headers.len())
        .map(|k| {
            if rows.is_empty() {
                VarType::String
            } else if col(k).all(|c| c.is_empty() || c.parse::<f64>().is_ok_and(|x| x.to_string() == c)) && col(k).any(|c| !c.is_empty()) {
                VarType::Real
            } else if col(k).all(|c| c == "true" || c == "false") {
                VarType::Boolean
            } else {
                VarType::String
            }
        })
        .collect();
    let layout = Layout { names: headers.to_vec(), types: types.clone(), units: vec![String::new(); headers.len()] };
    let file = std::fs::File::create(path)?;
    let mut sink = Sink::create(file, &layout)?;
    let mut cells = Rows { n: rows.len(), ..Rows::default() };
    for r in rows {
        for (k, t) in types.iter().enumerate() {
            let c = r.get(k).map(String::as_str).unwrap_or("");
            match t {
                VarType::Real => cells.f.push(c.parse().unwrap_or(f64::NAN)),
                VarType::Boolean => cells.i.push((c == "true") as i32),
                _ => cells.s.push(c.into()),
            }
        }
    }
    sink.push(&mut cells)?;
    sink.close()
}

/// Reads a results file written by [`Sink`] (or any Parquet file of flat numeric and Boolean
/// columns) into headers and numeric columns; the units from the metadata, when present.
/// What [`read`] gives: the headers, one numeric column per header, the units (if recorded).
pub type Table = (Vec<String>, Vec<Vec<f64>>, Option<serde_json::Map<String, serde_json::Value>>);

pub fn read(path: &std::path::Path) -> Result<Table, String> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let f = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let reader = SerializedFileReader::new(f).map_err(|e| format!("{}: not a readable Parquet file ({e}); a run killed outright leaves no footer", path.display()))?;
    let meta = reader.metadata().file_metadata();
    let headers: Vec<String> = meta.schema_descr().columns().iter().map(|c| c.name().to_string()).collect();
    let units = meta
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == UNITS_KEY))
        .and_then(|k| k.value.as_deref())
        .and_then(|v| serde_json::from_str::<serde_json::Value>(v).ok())
        .and_then(|v| v.as_object().cloned());
    let mut cols = vec![Vec::with_capacity(meta.num_rows().max(0) as usize); headers.len()];
    for row in reader.get_row_iter(None).map_err(|e| format!("{}: {e}", path.display()))? {
        let row = row.map_err(|e| format!("{}: {e}", path.display()))?;
        for (k, (_, field)) in row.get_column_iter().enumerate() {
            let x = match field {
                Field::Double(x) => *x,
                Field::Float(x) => *x as f64,
                Field::Int(i) => *i as f64,
                Field::Long(i) => *i as f64,
                Field::Bool(b) => *b as i32 as f64,
                _ => f64::NAN,
            };
            if k < cols.len() {
                cols[k].push(x);
            }
        }
    }
    Ok((headers, cols, units))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A text table is written with each column typed from its cells.
    #[test]
    fn text_table_columns_are_typed_from_their_cells() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.parquet");
        let h: Vec<String> = ["case", "x", "pass", "msg"].map(String::from).to_vec();
        let rows = vec![["0001", "0.5", "true", ""].map(String::from).to_vec(), ["0002", "", "false", "a, b"].map(String::from).to_vec()];
        write_table(&p, &h, &rows).unwrap();
        use parquet::file::reader::{FileReader, SerializedFileReader};
        let r = SerializedFileReader::new(std::fs::File::open(&p).unwrap()).unwrap();
        let schema = r.metadata().file_metadata().schema_descr();
        let kinds: Vec<PhysicalType> = schema.columns().iter().map(|c| c.physical_type()).collect();
        // the case ids stay text (their leading zeros are part of them)
        assert_eq!(kinds, [PhysicalType::BYTE_ARRAY, PhysicalType::DOUBLE, PhysicalType::BOOLEAN, PhysicalType::BYTE_ARRAY]);
        let (_, cols, _) = read(&p).unwrap();
        assert_eq!(cols[1][0], 0.5);
        assert!(cols[1][1].is_nan());
        assert_eq!(cols[2], [1.0, 0.0]);
    }

    /// Every type round-trips through a file, across row groups, with the units in the
    /// metadata.
    #[test]
    fn results_round_trip_with_units_across_row_groups() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.parquet");
        let layout = Layout {
            names: vec!["time".into(), "a.x".into(), "a.n".into(), "a.on".into()],
            types: vec![VarType::Real, VarType::Real, VarType::Integer, VarType::Boolean],
            units: vec!["s".into(), "m".into(), "".into(), "".into()],
        };
        let mut sink = Sink::create(std::fs::File::create(&p).unwrap(), &layout).unwrap();
        let n = ROW_GROUP + 10;
        let mut rows = Rows { n, ..Rows::default() };
        for k in 0..n {
            rows.f.extend([k as f64 * 1e-3, (k as f64).sin()]);
            rows.i.extend([k as i32, (k % 2) as i32]);
        }
        sink.push(&mut rows).unwrap();
        assert!(rows.n == 0 && rows.f.is_empty() && rows.i.is_empty(), "the sink empties the rows");
        sink.close().unwrap();
        let (h, cols, units) = read(&p).unwrap();
        assert_eq!(h, layout.names);
        assert_eq!(cols[0].len(), n);
        for k in [0, 1, ROW_GROUP - 1, ROW_GROUP, n - 1] {
            assert_eq!(cols[0][k], k as f64 * 1e-3);
            assert_eq!(cols[1][k], (k as f64).sin(), "bit for bit");
            assert_eq!(cols[2][k], k as f64);
            assert_eq!(cols[3][k], (k % 2) as f64);
        }
        let units = units.unwrap();
        assert_eq!(units["a.x"], "m");
        assert_eq!(units["time"], "s");
    }
}
