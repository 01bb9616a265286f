//! Formulas as users write them, with errors that point into the text.

use mitl::Formula;

use super::location::{Located, Source};

/// Parses `text`; the error shows the formula with a caret under the problem.
pub fn parse_formula(text: &str) -> Result<Formula, String> {
    mitl::parse(text).map_err(|e| e.render(text))
}

/// Parses a formula written as a TOML string at byte `span` of `source`.
///
/// Where the string is written literally on one line, the error is located at
/// the exact character in the file; otherwise at the start of the string.
pub fn parse_formula_in(
    source: &Source,
    span: std::ops::Range<usize>,
    text: &str,
    what: &str,
) -> Result<Formula, Located> {
    mitl::parse(text).map_err(|e| {
        let raw = source.text.get(span.clone()).unwrap_or("");
        let literal = raw.len() == text.len() + 2
            && (raw == format!("\"{text}\"") || raw == format!("'{text}'"))
            && !text.contains('\n');
        let rendered = e.render(text);
        if literal {
            let at = span.start + 1 + e.span.start;
            let local = format!("{}:{}: ", e.line, e.column);
            let body = rendered.strip_prefix(&local).unwrap_or(&rendered);
            source.error_at(at..at, format!("{what}: {body}"))
        } else {
            source.error_at(span.clone(), format!("{what}: {rendered}"))
        }
    })
}
