//! Numeric CSV tables of run folders, written and read back through the `csv` crate.

use std::path::Path;

use crate::{ReportError, write_atomic};

/// Write `rows` under `header` to `path` (atomically): numbers in shortest round-trip form.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<(), ReportError> {
    let bad = |why: String| ReportError::BadCsv {
        path: path.to_owned(),
        line: None,
        why,
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(|e| bad(e.to_string()))?;
    for r in rows {
        if r.len() != header.len() {
            return Err(bad(format!(
                "a row of {} values for {} columns",
                r.len(),
                header.len()
            )));
        }
        w.write_record(r.iter().map(|v| v.to_string()))
            .map_err(|e| bad(e.to_string()))?;
    }
    let data = w.into_inner().map_err(|e| bad(e.to_string()))?;
    write_atomic(path, &data)
}

/// Read a numeric CSV whose header must be exactly `header`: every row must have one
/// number per column. Errors name the file, the line and what is wrong; a missing file is
/// an error too.
pub fn read_csv(path: &Path, header: &[&str]) -> Result<Vec<Vec<f64>>, ReportError> {
    let bad = |line: Option<u64>, why: String| ReportError::BadCsv {
        path: path.to_owned(),
        line,
        why,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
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
    for record in reader.records() {
        let record = record.map_err(|e| bad(None, e.to_string()))?;
        let line = record.position().map(|p| p.line());
        if record.len() != header.len() {
            return Err(bad(
                line,
                format!("{} cells, the header has {}", record.len(), header.len()),
            ));
        }
        let row = record
            .iter()
            .zip(header)
            .map(|(cell, column)| {
                cell.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(line, format!("{column} = '{cell}' is not a number")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(row);
    }
    Ok(rows)
}
