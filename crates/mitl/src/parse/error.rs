//! Where and why a text is not an MITL formula, and how to show it to a user.

use std::ops::Range;

/// A syntax error in MITL text, located by byte span, line and column.
///
/// The `Display` form is `line:column: message`; [`ParseError::render`] adds
/// the offending source line with carets under the span.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct ParseError {
    /// What was expected and what was found, in plain words.
    pub message: String,
    /// The offending text, as byte offsets into the source.
    pub span: Range<usize>,
    /// The line of `span.start`, counted from 1.
    pub line: usize,
    /// The column of `span.start` in characters, counted from 1.
    pub column: usize,
}

impl ParseError {
    /// An error about `span` of `src`, with its line and column computed.
    pub(crate) fn new(src: &str, message: impl Into<String>, span: Range<usize>) -> ParseError {
        let start = char_floor(src, span.start);
        let before = src.get(..start).unwrap_or("");
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before.get(line_start..).unwrap_or("").chars().count() + 1;
        ParseError {
            message: message.into(),
            span,
            line: before.matches('\n').count() + 1,
            column,
        }
    }

    /// The error as a user should see it: `line:col: message`, then the source
    /// line, then carets (at least one) under the span.
    ///
    /// `src` must be the text that was parsed; any other text gives a
    /// misplaced caret but never a panic. A span running past the end of its
    /// line is underlined to the end of the line; tabs before the span are
    /// copied so that the caret lines up in a terminal.
    ///
    /// ```
    /// let src = "p && (q";
    /// let err = mitl::parse(src).unwrap_err();
    /// assert_eq!(err.render(src), "1:6: unclosed `(`: expected a matching `)` before the end of input\np && (q\n     ^");
    /// ```
    pub fn render(&self, src: &str) -> String {
        let start = char_floor(src, self.span.start);
        let line_start = src
            .get(..start)
            .and_then(|s| s.rfind('\n'))
            .map_or(0, |i| i + 1);
        let line_end = src
            .get(start..)
            .and_then(|s| s.find('\n'))
            .map_or(src.len(), |i| start + i);
        let end = char_floor(src, self.span.end.clamp(start, line_end));
        let text = src.get(line_start..line_end).unwrap_or("");
        let pad: String = src
            .get(line_start..start)
            .unwrap_or("")
            .chars()
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let width = src.get(start..end).unwrap_or("").chars().count().max(1);
        format!(
            "{self}\n{}\n{pad}{}",
            text.trim_end_matches('\r'),
            "^".repeat(width)
        )
    }
}

/// The largest char boundary of `src` at or before `i` (clamped to its length),
/// so that slicing never panics whatever span an error carries.
fn char_floor(src: &str, i: usize) -> usize {
    let mut i = i.min(src.len());
    while !src.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_lines_and_columns_in_chars() {
        let src = "p &&\n  ¬ # q";
        let at = src.find('#').unwrap_or(0);
        let e = ParseError::new(src, "bad", at..at + 1);
        assert_eq!((e.line, e.column), (2, 5));
        assert_eq!(e.render(src), "2:5: bad\n  ¬ # q\n    ^");
    }

    #[test]
    fn render_survives_foreign_spans() {
        let e = ParseError::new("¬¬¬", "bad", 1..100);
        assert_eq!(e.render("¬"), "1:1: bad\n¬\n^");
        assert_eq!(e.render(""), "1:1: bad\n\n^");
    }

    #[test]
    fn render_keeps_tabs_and_clips_to_the_line() {
        let src = "\tp U [2,\n2] q";
        let e = ParseError::new(src, "bad", 5..11);
        assert_eq!(e.render(src), "1:6: bad\n\tp U [2,\n\t    ^^^");
    }
}
