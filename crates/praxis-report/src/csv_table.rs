//! Typed CSV records of run folders (a serde struct per row, its field names the header),
//! written and read back through the `csv` crate.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::{ReportError, write_atomic};

/// The column names of a record type: its serde field names, in order.
pub fn header_of<T: DeserializeOwned>() -> &'static [&'static str] {
    /// A deserializer that only records the struct's field names.
    struct Fields(&'static [&'static str]);
    #[derive(Debug)]
    struct Stop;
    impl std::fmt::Display for Stop {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("header probe")
        }
    }
    impl std::error::Error for Stop {}
    impl serde::de::Error for Stop {
        fn custom<M: std::fmt::Display>(_: M) -> Self {
            Stop
        }
    }
    impl<'de> serde::Deserializer<'de> for &mut Fields {
        type Error = Stop;
        fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
            Err(Stop)
        }
        fn deserialize_struct<V: serde::de::Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Stop> {
            self.0 = fields;
            Err(Stop)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }
    let mut probe = Fields(&[]);
    let _ = T::deserialize(&mut probe);
    probe.0
}

/// The CSV text of `rows` (with the header line first when `header`); errors name `path`.
fn encode<T: Serialize + DeserializeOwned>(
    path: &Path,
    rows: &[T],
    header: bool,
) -> Result<Vec<u8>, ReportError> {
    let bad = |why: String| ReportError::BadCsv {
        path: path.to_owned(),
        line: None,
        why,
    };
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    if header {
        w.write_record(header_of::<T>())
            .map_err(|e| bad(e.to_string()))?;
    }
    for r in rows {
        w.serialize(r).map_err(|e| bad(e.to_string()))?;
    }
    w.into_inner().map_err(|e| bad(e.to_string()))
}

/// Write typed records (a serde struct per row; its field names are the header) to `path`
/// atomically.
pub fn write_records<T: Serialize + DeserializeOwned>(
    path: &Path,
    rows: &[T],
) -> Result<(), ReportError> {
    write_atomic(path, &encode(path, rows, true)?)
}

/// Append typed records to `path` (made with the header when it does not exist or is
/// empty), flushed to disk before returning. A kill during the append can leave a torn
/// last line, which [`read_records_torn_tail`] drops.
pub fn append_records<T: Serialize + DeserializeOwned>(
    path: &Path,
    rows: &[T],
) -> Result<(), ReportError> {
    use std::io::Write;
    let io = |e: std::io::Error| ReportError::Io {
        path: path.to_owned(),
        source: e,
    };
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(io)?;
    let fresh = file.metadata().map_err(io)?.len() == 0;
    let data = encode(path, rows, fresh)?;
    file.write_all(&data).map_err(io)?;
    file.sync_data().map_err(io)
}

/// Read typed records written by [`write_records`]: the header must be exactly the
/// record's field names and every row must parse. Errors name the file, the line and the
/// column; a missing file is an error too.
pub fn read_records<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, ReportError> {
    read_records_with(path, false)
}

/// [`read_records`] for a file grown by [`append_records`]: a last line that does not
/// parse (an append cut short by a kill) is dropped; anything else that does not parse is
/// an error as there.
pub fn read_records_torn_tail<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, ReportError> {
    read_records_with(path, true)
}

fn read_records_with<T: DeserializeOwned>(
    path: &Path,
    torn_tail: bool,
) -> Result<Vec<T>, ReportError> {
    let bad = |line: Option<u64>, why: String| ReportError::BadCsv {
        path: path.to_owned(),
        line,
        why,
    };
    let header = header_of::<T>();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .map_err(|e| bad(None, e.to_string()))?;
    let found = reader
        .headers()
        .map_err(|e| bad(Some(1), e.to_string()))?
        .clone();
    if found.iter().ne(header.iter().copied()) {
        return Err(bad(
            Some(1),
            format!(
                "expected the columns '{}', got '{}'",
                header.join(","),
                found.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let mut rows = Vec::new();
    let mut records = reader.records().peekable();
    while let Some(record) = records.next() {
        let last = records.peek().is_none();
        let record = match record {
            Err(_) if torn_tail && last => break,
            r => r.map_err(|e| bad(None, e.to_string()))?,
        };
        let line = record.position().map(|p| p.line());
        let row = record.deserialize(Some(&found));
        if row.is_err() && torn_tail && last {
            break;
        }
        let row = row.map_err(|e| {
            let why = match e.kind() {
                csv::ErrorKind::Deserialize { err, .. } => match err.field() {
                    Some(f) => format!(
                        "column {}: '{}' is not a valid value ({})",
                        header.get(f as usize).unwrap_or(&"?"),
                        record.get(f as usize).unwrap_or(""),
                        err.kind()
                    ),
                    None => err.to_string(),
                },
                _ => e.to_string(),
            };
            bad(line, why)
        })?;
        rows.push(row);
    }
    Ok(rows)
}

/// One row of a table of numbers ([`read_number_rows`]), with its line in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct NumberRow {
    /// The row's line (1-based).
    pub line: usize,
    /// Its values, one per column.
    pub values: Vec<f64>,
}

/// Read a table of numbers a person wrote (joint vectors, actions, targets): one
/// comma-separated row per line, blank lines and lines starting with `#` skipped.
///
/// The header rule: the first row is a header when one of its cells is not a number, or
/// when `is_header(cells)` says so (a row of the columns' names, say), so a file without a
/// header loses no row. Every other row must hold one finite number per name in `columns`
/// (the names appear in the messages). Refused, naming the file and the line: a row of
/// another width, a cell that is not a finite number, rows separated by `;` or tabs, and a
/// table without rows.
pub fn read_number_rows(
    path: &Path,
    columns: &[String],
    is_header: impl Fn(&[&str]) -> bool,
) -> Result<Vec<NumberRow>, ReportError> {
    let bad = |line: Option<usize>, why: String| ReportError::BadCsv {
        path: path.to_owned(),
        line: line.map(|l| l as u64),
        why,
    };
    let bytes = std::fs::read(path).map_err(|e| ReportError::Io {
        path: path.to_owned(),
        source: e,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let line = 1 + e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        bad(Some(line), "not UTF-8 text".into())
    })?;
    let mut rows = Vec::new();
    let mut first = true;
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let row = raw.trim();
        if row.is_empty() || row.starts_with('#') {
            continue;
        }
        if !row.contains(',') && (row.contains(';') || row.contains('\t')) && columns.len() > 1 {
            return Err(bad(
                Some(line),
                "rows are comma-separated; this one uses ';' or tabs".into(),
            ));
        }
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if std::mem::take(&mut first)
            && (cells.iter().any(|c| c.parse::<f64>().is_err()) || is_header(&cells))
        {
            continue;
        }
        if cells.len() != columns.len() {
            return Err(bad(
                Some(line),
                format!(
                    "expected {} values ({}), got {}",
                    columns.len(),
                    columns.join(", "),
                    cells.len()
                ),
            ));
        }
        let values = cells
            .iter()
            .zip(columns)
            .enumerate()
            .map(|(k, (c, name))| match c.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad(
                    Some(line),
                    format!("value {} ({name}): '{c}' is not a finite number", k + 1),
                )),
            })
            .collect::<Result<Vec<f64>, ReportError>>()?;
        rows.push(NumberRow { line, values });
    }
    if rows.is_empty() {
        return Err(bad(
            None,
            format!(
                "no rows of {} (only a header, or empty)",
                columns.join(", ")
            ),
        ));
    }
    Ok(rows)
}
