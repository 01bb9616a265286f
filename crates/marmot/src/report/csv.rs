//! Traces as CSV: one header row, then one row of numbers per sample, each
//! written in the shortest form that parses back to the same `f64`.

use std::fmt::Write;

/// The CSV text of `rows` under `header`.
///
/// Numbers use the shortest digits that round-trip (Rust's `Display`), in
/// exponent form outside `[1e-6, 1e21)` where plain digits would be long;
/// NaN and infinities are written `NaN`, `inf`, `-inf`, which `f64::from_str`
/// reads back. Header fields are quoted when they hold `,`, `"` or a newline.
///
/// # Panics
///
/// When a row's length differs from the header's: a trace with misaligned
/// columns is a bug of its writer.
pub fn csv(header: &[&str], rows: impl IntoIterator<Item = Vec<f64>>) -> String {
    let fields: Vec<String> = header.iter().map(|h| quoted(h)).collect();
    let mut out = fields.join(",") + "\n";
    for (i, row) in rows.into_iter().enumerate() {
        assert_eq!(
            row.len(),
            header.len(),
            "CSV row {i} has {} values for {} columns",
            row.len(),
            header.len()
        );
        for (j, value) in row.iter().enumerate() {
            let sep = if j == 0 { "" } else { "," };
            let _ = write!(out, "{sep}{}", number(*value));
        }
        out.push('\n');
    }
    out
}

fn number(x: f64) -> String {
    let magnitude = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-6..1e21).contains(&magnitude) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

fn quoted(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_through_parsing() {
        let values = [
            0.0,
            -0.0,
            1.0,
            0.1,
            -2.5,
            1.0 / 3.0,
            1e-300,
            6.02e23,
            f64::MIN_POSITIVE,
            f64::MAX,
            123456.789,
        ];
        let rows = values.chunks(1).map(|c| vec![c[0], -c[0]]);
        let text = csv(&["t", "x, y"], rows);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,\"x, y\""));
        for (line, &v) in lines.zip(&values) {
            let parsed: Vec<f64> = line
                .split(',')
                .map(|f| f.parse().expect("a number"))
                .collect();
            assert_eq!(parsed[0].to_bits(), v.to_bits(), "{line}");
            assert_eq!(parsed[1].to_bits(), (-v).to_bits(), "{line}");
        }
        assert!(
            text.contains("\n0.1,-0.1\n") && text.contains("1e-300"),
            "{text}"
        );
    }

    #[test]
    fn non_finite_values_read_back() {
        let text = csv(
            &["a", "b", "c"],
            [vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]],
        );
        let row: Vec<f64> = text
            .lines()
            .nth(1)
            .expect("row")
            .split(',')
            .map(|f| f.parse().expect("number"))
            .collect();
        assert!(row[0].is_nan() && row[1] == f64::INFINITY && row[2] == f64::NEG_INFINITY);
    }
}
