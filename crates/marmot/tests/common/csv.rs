//! Marmot's CSV files read on their own, not by the code that wrote them:
//! a header of names, then rows of numbers (`NaN` where a value is none).

use std::collections::BTreeMap;
use std::path::Path;

/// A CSV file's header and rows.
pub struct Table {
    /// The column names, in order.
    pub header: Vec<String>,
    /// The rows, one number per column.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`; panics, naming it, on a file that is not such a table.
    pub fn read(path: &Path) -> Table {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap_or_else(|| panic!("{}: no header", path.display()))
            .split(',')
            .map(String::from)
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|v| {
                        v.parse()
                            .unwrap_or_else(|e| panic!("{}: `{v}`: {e}", path.display()))
                    })
                    .collect()
            })
            .collect();
        Table { header, rows }
    }

    /// The index of the column `name`.
    pub fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    /// The columns by name.
    pub fn columns(&self) -> BTreeMap<String, Vec<f64>> {
        self.header
            .iter()
            .enumerate()
            .map(|(j, h)| (h.clone(), self.rows.iter().map(|r| r[j]).collect()))
            .collect()
    }

    /// The one row within `resolution` of time `t` (the first column).
    pub fn row_at(&self, t: f64, resolution: f64, what: &str) -> &[f64] {
        let mut near = self.rows.iter().filter(|r| (r[0] - t).abs() <= resolution);
        let row = near.next().unwrap_or_else(|| panic!("{what}: no sample"));
        assert!(
            near.next().is_none(),
            "{what}: two samples within {resolution}"
        );
        row
    }
}
