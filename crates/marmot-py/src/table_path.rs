//! Errors of a scenario given as a table, located by key path.
//!
//! A table (a Python dict) is run as the TOML text it converts to, so the
//! scenario's messages are located at a line and column of a text the user
//! never sees. This module turns such a position back into the path of the
//! entry under it, e.g. `agents[0].formula`, by parsing that text with its
//! spans.

use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// The path of the entry of `text` (TOML) at 1-based `line` and `column`:
/// of the entries (keys and array elements, at every depth) the one that
/// starts last at or before the position, which is the innermost one holding
/// it. `None` when the text does not parse or no entry starts before.
pub fn key_path(text: &str, line: usize, column: usize) -> Option<String> {
    let offset = byte_offset(text, line, column)?;
    let document = DeTable::parse(text).ok()?;
    let mut best: Option<(usize, String)> = None;
    visit_table(document.get_ref(), "", offset, &mut best);
    best.map(|(_, path)| path)
}

/// The byte offset of a 1-based position (columns count characters).
fn byte_offset(text: &str, line: usize, column: usize) -> Option<usize> {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.checked_sub(1)?)
        .map(str::len)
        .sum();
    let rest = text.get(start..)?;
    let within = rest
        .char_indices()
        .nth(column.saturating_sub(1))
        .map_or(rest.len(), |(i, _)| i);
    Some(start + within)
}

/// Records in `best` the entry of `table` (at `prefix`) nearest before
/// `offset`, going into the one that covers it.
fn visit_table(
    table: &DeTable<'_>,
    prefix: &str,
    offset: usize,
    best: &mut Option<(usize, String)>,
) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        visit_entry(key.span().start, &path, value, offset, best);
    }
}

/// One entry starting at `start`: a candidate if it starts before `offset`,
/// and its parts visited.
fn visit_entry(
    start: usize,
    path: &str,
    value: &Spanned<DeValue<'_>>,
    offset: usize,
    best: &mut Option<(usize, String)>,
) {
    if start <= offset && best.as_ref().is_none_or(|(s, _)| start >= *s) {
        *best = Some((start, path.to_string()));
    }
    match value.get_ref() {
        DeValue::Table(table) => visit_table(table, path, offset, best),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                visit_entry(
                    item.span().start,
                    &format!("{path}[{i}]"),
                    item,
                    offset,
                    best,
                );
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "kind = \"timed-plan\"\nsemantics = \"strict\"\n\n[[agents]]\nname = \"a\"\nformula = \"G F green\"\n\n[[agents]]\nname = \"b\"\nformula = \"G F[0,10 green\"\ninitial = [\"p1\", \"p2\"]\n\n[[agents.states]]\nname = \"p1\"\n";

    /// The 1-based line and column of the first occurrence of `needle`.
    fn position(needle: &str) -> (usize, usize) {
        let at = TEXT.find(needle).expect("in the text");
        let line = TEXT[..at].matches('\n').count() + 1;
        let column = TEXT[..at]
            .rsplit('\n')
            .next()
            .map_or(0, |l| l.chars().count())
            + 1;
        (line, column)
    }

    #[test]
    fn positions_map_back_to_key_paths() {
        for (needle, path) in [
            ("semantics", "semantics"),
            ("\"strict\"", "semantics"),
            ("\"G F green\"", "agents[0].formula"),
            ("F[0,10", "agents[1].formula"),
            ("\"p2\"", "agents[1].initial[1]"),
            ("name = \"p1\"", "agents[1].states[0].name"),
        ] {
            let (line, column) = position(needle);
            assert_eq!(
                key_path(TEXT, line, column).as_deref(),
                Some(path),
                "{needle}"
            );
        }
    }

    #[test]
    fn text_that_does_not_parse_or_positions_before_any_key_give_none() {
        assert_eq!(key_path("a = [", 1, 1), None);
        assert_eq!(key_path("\n\na = 1", 1, 1), None);
        assert_eq!(key_path("a = 1", 0, 1), None);
    }
}
