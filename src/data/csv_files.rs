//! The CSV catalogues: `parachutes.csv` and the two motor files, read into
//! [`Canopy`] and [`Motor`] rows. Every cell is checked with its line and column
//! name, so a bad one is refused as `FILE:LINE: COLUMN: what is wrong`.

use std::collections::BTreeMap;

use super::{
    kn_to_n, Canopy, DataError, Motor, MAX_CLUSTER_COUNT, MAX_MOTOR_SIZES, PARACHUTES_FILE,
};

/// A CSV file read as text: trimmed header names and rows with their line numbers.
struct CsvTable {
    file: &'static str,
    headers: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl CsvTable {
    fn read(file: &'static str, bytes: &[u8]) -> Result<CsvTable, DataError> {
        // Spreadsheets often save CSV with a UTF-8 byte-order mark.
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let mut reader = ::csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(bytes);
        // Lines from the byte a record starts at, past the line end the reader may
        // leave before it: after a CRLF its own line count (and its byte offset) stop
        // at the `\n`, one line short.
        let line_of = |p: &::csv::Position| {
            let at = (p.byte() as usize).min(bytes.len());
            let start = bytes[at..]
                .iter()
                .position(|b| !matches!(b, b'\r' | b'\n'))
                .map_or(bytes.len(), |skip| at + skip);
            super::line_at_byte(bytes, start)
        };
        let csv_err = |e: ::csv::Error| {
            let line = e.position().map_or(1, line_of);
            let message = match e.kind() {
                ::csv::ErrorKind::Utf8 { .. } => "not valid UTF-8".to_string(),
                ::csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("{len} fields, the header has {expected_len}"),
                _ => e.to_string(),
            };
            DataError::invalid(file, line, "row", message)
        };
        let headers: Vec<String> = reader
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(str::to_string)
            .collect();
        if headers.iter().all(String::is_empty) {
            return Err(DataError::invalid(file, 1, "header", "file is empty"));
        }
        let mut seen = Vec::new();
        for h in &headers {
            if seen.contains(&h) {
                return Err(DataError::invalid(file, 1, h, "column appears twice"));
            }
            seen.push(h);
        }
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(csv_err)?;
            let line = record.position().map_or(0, line_of);
            rows.push((line, record.iter().map(str::to_string).collect()));
        }
        if rows.is_empty() {
            return Err(DataError::invalid(
                file,
                1,
                "rows",
                "no data rows under the header",
            ));
        }
        Ok(CsvTable {
            file,
            headers,
            rows,
        })
    }

    fn column(&self, name: &str) -> Result<usize, DataError> {
        self.headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| DataError::invalid(self.file, 1, name, "required column missing"))
    }
}

/// One cell of a row, with what is needed to refuse it.
struct Cell<'a> {
    file: &'static str,
    line: usize,
    field: &'a str,
    text: &'a str,
}

impl Cell<'_> {
    fn err(&self, message: impl Into<String>) -> DataError {
        DataError::invalid(self.file, self.line, self.field, message)
    }

    fn text(&self) -> Result<String, DataError> {
        if self.text.is_empty() {
            return Err(self.err("empty"));
        }
        Ok(self.text.to_string())
    }

    fn number(&self) -> Result<f64, DataError> {
        if self.text.is_empty() {
            return Err(self.err("empty"));
        }
        match self.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(format!("not a number: {:?}", self.text))),
        }
    }

    /// A number inside `allowed`.
    fn number_in(&self, allowed: Interval) -> Result<f64, DataError> {
        let v = self.number()?;
        if allowed.contains(v) {
            Ok(v)
        } else {
            Err(self.err(format!("{v} is outside {allowed}")))
        }
    }
}

/// An interval of allowed values, printed as `(0, 3]` or `[0, 0.5)`.
#[derive(Clone, Copy)]
enum Interval {
    /// `lo < v ≤ hi`.
    OpenClosed(f64, f64),
    /// `lo ≤ v < hi`.
    ClosedOpen(f64, f64),
}

impl Interval {
    fn contains(self, v: f64) -> bool {
        match self {
            Interval::OpenClosed(lo, hi) => lo < v && v <= hi,
            Interval::ClosedOpen(lo, hi) => lo <= v && v < hi,
        }
    }
}

impl std::fmt::Display for Interval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Interval::OpenClosed(lo, hi) => write!(f, "({lo}, {hi}]"),
            Interval::ClosedOpen(lo, hi) => write!(f, "[{lo}, {hi})"),
        }
    }
}

fn cell<'a>(
    table: &CsvTable,
    line: usize,
    row: &'a [String],
    col: usize,
    field: &'a str,
) -> Cell<'a> {
    Cell {
        file: table.file,
        line,
        field,
        text: row.get(col).map_or("", String::as_str),
    }
}

/// Reads `parachutes.csv`.
///
/// # Errors
/// The first bad cell, row or header.
pub fn parachutes(bytes: &[u8]) -> Result<Vec<Canopy>, DataError> {
    let table = CsvTable::read(PARACHUTES_FILE, bytes)?;
    let name_col = table.column("name")?;
    let diameter_col = table.column("diameter_m")?;
    let cd_col = table.column("drag_coefficient")?;
    let mut factor_cols = Vec::new();
    for (col, header) in table.headers.iter().enumerate() {
        if [name_col, diameter_col, cd_col].contains(&col) {
            continue;
        }
        let count = header
            .strip_prefix("factor_")
            .and_then(|n| n.parse::<u32>().ok())
            .filter(|n| (1..=MAX_CLUSTER_COUNT).contains(n));
        match count {
            Some(n) => {
                // `factor_3` and `factor_03` are one column twice: the last would win.
                if let Some(&(_, _, first)) = factor_cols.iter().find(|&&(_, k, _)| k == n) {
                    return Err(DataError::invalid(
                        PARACHUTES_FILE,
                        1,
                        header,
                        format!("the factor of {n} canopies is given twice (`{first}` and `{header}`)"),
                    ));
                }
                factor_cols.push((col, n, header.as_str()));
            }
            None => {
                return Err(DataError::invalid(
                    PARACHUTES_FILE,
                    1,
                    header,
                    format!("unknown column (expected name, diameter_m, drag_coefficient, factor_1 … factor_{MAX_CLUSTER_COUNT})"),
                ))
            }
        }
    }
    if factor_cols.is_empty() {
        return Err(DataError::invalid(
            PARACHUTES_FILE,
            1,
            "factor_N",
            "no cluster-factor column",
        ));
    }
    let mut canopies: Vec<Canopy> = Vec::new();
    for (line, row) in &table.rows {
        let line = *line;
        let name = cell(&table, line, row, name_col, "name").text()?;
        let diameter_m = cell(&table, line, row, diameter_col, "diameter_m")
            .number_in(Interval::OpenClosed(0.0, 100.0))?;
        let drag_coefficient = cell(&table, line, row, cd_col, "drag_coefficient")
            .number_in(Interval::OpenClosed(0.0, 3.0))?;
        let mut cluster_factors = BTreeMap::new();
        for &(col, count, header) in &factor_cols {
            let c = cell(&table, line, row, col, header);
            if !c.text.is_empty() {
                cluster_factors.insert(count, c.number_in(Interval::OpenClosed(0.0, 1.0))?);
            }
        }
        if cluster_factors.is_empty() {
            return Err(DataError::invalid(
                PARACHUTES_FILE,
                line,
                "factor_N",
                "no cluster count allowed (every factor cell is empty)",
            ));
        }
        if canopies.iter().any(|c| c.name == name) {
            return Err(DataError::invalid(
                PARACHUTES_FILE,
                line,
                "name",
                format!("duplicate canopy {name:?}"),
            ));
        }
        if canopies.iter().any(|c| c.diameter_m == diameter_m) {
            return Err(DataError::invalid(
                PARACHUTES_FILE,
                line,
                "diameter_m",
                format!("duplicate diameter {diameter_m} m"),
            ));
        }
        canopies.push(Canopy {
            name,
            diameter_m,
            drag_coefficient,
            cluster_factors,
        });
    }
    Ok(canopies)
}

/// Reads a motor file (`file` names it), ascending by thrust.
///
/// # Errors
/// The first bad cell, row or header.
pub fn motors(file: &'static str, bytes: &[u8]) -> Result<Vec<Motor>, DataError> {
    const COLUMNS: [&str; 4] = ["name", "thrust_kn", "burn_time_s", "thrust_sigma_frac"];
    let table = CsvTable::read(file, bytes)?;
    if let Some(extra) = table
        .headers
        .iter()
        .find(|h| !COLUMNS.contains(&h.as_str()))
    {
        return Err(DataError::invalid(
            file,
            1,
            extra,
            "unknown column (expected name, thrust_kn, burn_time_s, thrust_sigma_frac)",
        ));
    }
    let name_col = table.column("name")?;
    let thrust_col = table.column("thrust_kn")?;
    let burn_col = table.column("burn_time_s")?;
    let sigma_col = table.column("thrust_sigma_frac")?;
    let mut motors: Vec<Motor> = Vec::new();
    for (line, row) in &table.rows {
        let line = *line;
        let name = cell(&table, line, row, name_col, "name").text()?;
        let thrust = cell(&table, line, row, thrust_col, "thrust_kn");
        let thrust_kn = thrust.number_in(Interval::OpenClosed(0.0, 1e6))?;
        let thrust_n = kn_to_n(thrust_kn).ok_or_else(|| {
            thrust.err(format!(
                "{} is not a whole number of newtons (at least 1 N)",
                crate::output::wording::echo(thrust_kn)
            ))
        })?;
        let burn_time_s = cell(&table, line, row, burn_col, "burn_time_s")
            .number_in(Interval::OpenClosed(0.0, 100.0))?;
        let thrust_sigma_frac = cell(&table, line, row, sigma_col, "thrust_sigma_frac")
            .number_in(Interval::ClosedOpen(0.0, 0.5))?;
        if motors.iter().any(|m| m.name == name) {
            return Err(DataError::invalid(
                file,
                line,
                "name",
                format!("duplicate motor {name:?}"),
            ));
        }
        if motors.iter().any(|m| m.thrust_n == thrust_n) {
            return Err(DataError::invalid(
                file,
                line,
                "thrust_kn",
                format!("duplicate thrust {thrust_kn} kN"),
            ));
        }
        if motors.len() == MAX_MOTOR_SIZES {
            return Err(DataError::invalid(
                file,
                line,
                "name",
                format!("more than {MAX_MOTOR_SIZES} motor sizes"),
            ));
        }
        motors.push(Motor {
            name,
            thrust_n,
            burn_time_s,
            thrust_sigma_frac,
            line,
        });
    }
    motors.sort_by_key(|m| m.thrust_n);
    Ok(motors)
}
