//! Logs as CSV: a header row of column names, then one row of numbers per
//! sample, one column holding the time. Marmot's own traces
//! (`trajectories.csv`, `traces/*.csv`) are such logs, and so is what a
//! robot's logger writes once its columns are numbers.
//!
//! The time column is read exactly ([`Time`]: `0.1` is 1/10) and must
//! increase strictly; every other cell is read as an `f64` (`NaN`, `inf`,
//! `-inf` accepted, as Marmot writes them). Errors name `file:line:column`,
//! the column counted in characters.

use mitl::Time;

use super::Log;
use crate::input::location::{Located, Source};

impl Log {
    /// Reads `source` with the time in column `time`, at most `max_samples` rows.
    ///
    /// # Errors
    /// A located error for an empty file, a repeated column name, a missing
    /// time column, a row with too few or too many cells, a cell that is not
    /// a number, a time that is negative, not a decimal or fraction, or not
    /// larger than the one before, and more than `max_samples` rows.
    pub fn from_csv(source: &Source, time: &str, max_samples: usize) -> Result<Log, Located> {
        let mut lines = lines(&source.text);
        let (_, header) = lines
            .next()
            .ok_or_else(|| source.error("empty log: no header row"))?;
        let columns: Vec<String> = cells(header).map(|(_, c)| unquoted(c)).collect();
        for (k, name) in columns.iter().enumerate() {
            if columns[..k].contains(name) {
                return Err(source.error_at(
                    cell_at(0, header, k),
                    format!("column `{name}` appears twice"),
                ));
            }
        }
        let time_column = columns.iter().position(|c| c == time).ok_or_else(|| {
            source.error_at(
                0..0,
                format!(
                    "no time column `{time}` (columns: {}); name it with --time",
                    columns.join(", ")
                ),
            )
        })?;
        let mut log = Log {
            columns,
            time_column: Some(time_column),
            times: Vec::new(),
            rows: Vec::new(),
        };
        for (start, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
            if log.rows.len() == max_samples {
                return Err(source.error_at(
                    start..start,
                    format!("more than {max_samples} samples; raise the limit with --max-samples"),
                ));
            }
            log.push_row(source, start, line)?;
        }
        Ok(log)
    }

    /// Reads `line`, at byte `start` of `source`, and appends it.
    fn push_row(&mut self, source: &Source, start: usize, line: &str) -> Result<(), Located> {
        let width = self.columns.len();
        let mut row = Vec::with_capacity(width);
        for (k, (_, cell)) in cells(line).enumerate() {
            let at = cell_at(start, line, k);
            if k == width {
                return Err(source.error_at(at, format!("more than {width} cells")));
            }
            let text = cell.trim();
            if Some(k) == self.time_column {
                let t: Time = text
                    .parse()
                    .map_err(|e| source.error_at(at.clone(), format!("time `{text}`: {e}")))?;
                if let Some(before) = self.times.last().filter(|&&b| b >= t) {
                    return Err(source.error_at(
                        at,
                        format!("time {t} does not increase (the row before is at {before})"),
                    ));
                }
                self.times.push(t);
            }
            let value: f64 = text.parse().map_err(|_| {
                source.error_at(
                    at,
                    format!("`{text}` in column `{}` is not a number", self.columns[k]),
                )
            })?;
            row.push(value);
        }
        if row.len() < width {
            let end = start + line.len();
            return Err(
                source.error_at(end..end, format!("{} cells for {width} columns", row.len()))
            );
        }
        self.rows.push(row);
        Ok(())
    }
}

/// The cells of a line with their byte offsets: split at commas outside
/// double quotes.
fn cells(line: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut start = 0;
    let mut quoted = false;
    let mut bounds = Vec::new();
    for (i, b) in line.bytes().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b',' if !quoted => {
                bounds.push((start, &line[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    bounds.push((start, line[start..].trim_end_matches('\r')));
    bounds.into_iter()
}

/// A header cell without its quotes (`""` inside read as `"`).
fn unquoted(cell: &str) -> String {
    let cell = cell.trim();
    match cell.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) => inner.replace("\"\"", "\""),
        None => cell.to_string(),
    }
}

/// The lines of `text` (without their line ends), each with the byte
/// offset where it starts.
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split_inclusive('\n').scan(0, |start, line| {
        let at = *start;
        *start += line.len();
        Some((at, line.trim_end_matches(['\n', '\r'])))
    })
}

/// The span (empty) of the first non-blank character of cell `k` of `line`,
/// which starts at byte `start`.
fn cell_at(start: usize, line: &str, k: usize) -> std::ops::Range<usize> {
    let (at, cell) = cells(line).nth(k).unwrap_or((line.len(), ""));
    let at = start + at + cell.len() - cell.trim_start().len();
    at..at
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Log, String> {
        Log::from_csv(&Source::embedded("log.csv", text), "t", 10).map_err(|e| e.to_string())
    }

    #[test]
    fn reads_times_exactly_and_values_as_numbers() {
        let log = read("t,\"a, b\",c\n0,1,NaN\n0.1,-2.5,inf\n\n0.30000000000000004,1e-7,3\n")
            .expect("valid");
        assert_eq!(log.columns, ["t", "a, b", "c"]);
        assert_eq!(log.times[1], Time::from_fraction(1, 10).expect("time"));
        assert!(log.times[2] > Time::from_fraction(3, 10).expect("time"));
        let column: Vec<f64> = log.rows.iter().map(|r| r[1]).collect();
        assert_eq!(column, [1.0, -2.5, 1e-7]);
        assert!(log.rows[0][2].is_nan() && log.rows[1][2] == f64::INFINITY);
    }

    #[test]
    fn bad_logs_are_located() {
        let e = |text: &str| read(text).expect_err("bad");
        assert!(e("x,y\n1,2\n").starts_with("<embedded: log.csv>:1:1: no time column `t`"));
        assert_eq!(
            e("t,x\n0,1\n1, oops\n"),
            "<embedded: log.csv>:3:4: `oops` in column `x` is not a number"
        );
        assert_eq!(
            e("t,x\n0,1\n0,2\n"),
            "<embedded: log.csv>:3:1: time 0 does not increase (the row before is at 0)"
        );
        assert_eq!(
            e("t,x\n0\n"),
            "<embedded: log.csv>:2:2: 1 cells for 2 columns"
        );
        assert_eq!(
            e("t,x\n0,1,2\n"),
            "<embedded: log.csv>:2:5: more than 2 cells"
        );
        assert!(e("t,x\n-1,1\n").starts_with("<embedded: log.csv>:2:1: time `-1`"));
        assert!(e("t,x,x\n").contains("1:5: column `x` appears twice"));
        let many = format!(
            "t\n{}",
            (0..11).map(|k| format!("{k}\n")).collect::<String>()
        );
        assert!(e(&many).contains("12:1: more than 10 samples; raise the limit with --max-samples"));
    }
}
