//! `index.html`: the report as one self-contained page, written into every
//! `--out DIR`. It shows, in order: the scenario's name and description,
//! the verdict, the data notes, the animation of the run (kinds that move
//! robots: [`super::animation`]), the timed words checked, one mark per
//! letter ([`super::word_timeline::Word`]), the summary as tables, every
//! figure inline, and links to the other files. It needs no network: the figures
//! are inline SVG, the animation's data inline JSON, its script and style
//! inline too.
//!
//! The tables are printed from the very JSON written as `summary.json`
//! ([`Report::summary`]): nothing is recomputed here.

use std::fmt::Write as _;

use serde_json::{Map, Value};

use super::animation::script_json;
use super::{Answer, Report};

/// The most rows a table prints; the rest is in `summary.json`.
const MAX_ROWS: usize = 200;
/// The most items of a list of numbers or words printed inline.
const MAX_ITEMS: usize = 40;
/// Tables nested deeper than this print their value as JSON text.
const MAX_DEPTH: usize = 5;

const STYLE: &str = include_str!("page.css");
const SCRIPT: &str = include_str!("page.js");

/// Summary keys shown above the tables rather than in them.
const HEADER_KEYS: [&str; 4] = ["name", "description", "data_notes", "notes"];

/// The page of `report`.
pub fn page(report: &Report) -> String {
    let s = &report.summary;
    let title = title(s);
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        escape(&title),
        escape(&title)
    );
    if let Some(d) = s.get("description").and_then(Value::as_str) {
        let _ = writeln!(html, "<p class=\"description\">{}</p>", escape(d));
    }
    verdict(&mut html, report);
    notes(&mut html, s);
    if let Some(a) = &report.animation {
        let _ = write!(
            html,
            "<section id=\"animation\">\n<h2>The run</h2>\n<div id=\"player\"></div>\n\
             <script type=\"application/json\" id=\"animation-data\">{}</script>\n</section>\n",
            script_json(a)
        );
    }
    if !report.words.is_empty() {
        let _ = write!(
            html,
            "<section id=\"timed-words\">\n<h2>Timed words</h2>\n<div id=\"word-strip\"></div>\n\
             <script type=\"application/json\" id=\"words-data\">{}</script>\n</section>\n",
            script_json(&report.words)
        );
    }
    summary(&mut html, s);
    figures(&mut html, report);
    let _ = write!(html, "<script>\n{SCRIPT}</script>\n</body>\n</html>\n");
    html
}

/// The summary's `name`, else what it reports on (`kind`, `formula`).
fn title(s: &Value) -> String {
    ["name", "kind", "formula"]
        .iter()
        .find_map(|k| s.get(*k).and_then(Value::as_str))
        .map_or_else(|| "Marmot report".into(), |t| format!("Marmot: {t}"))
}

/// The answer, as the exit code says it, then the summary's own words for
/// it (`passed`, `status`, `verdict`) where it has them.
fn verdict(html: &mut String, report: &Report) {
    let (class, word) = match report.answer {
        Answer::Positive => ("positive", "passed"),
        Answer::Negative => ("negative", "failed"),
        Answer::Inconclusive => ("inconclusive", "inconclusive"),
    };
    let own: Vec<String> = ["passed", "status", "verdict"]
        .iter()
        .filter_map(|k| {
            let v = report.summary.get(*k)?;
            (v.is_string() || v.is_boolean()).then(|| format!("{k}: {}", scalar(v)))
        })
        .collect();
    let own = if own.is_empty() {
        String::new()
    } else {
        format!(" <span class=\"own\">({})</span>", escape(&own.join(", ")))
    };
    let _ = writeln!(
        html,
        "<p id=\"verdict\" class=\"verdict {class}\">Verdict: <b>{word}</b> \
         (exit code {}){own}</p>",
        report.answer.exit_code()
    );
}

/// `data_notes` or `notes`: a list of sentences.
fn notes(html: &mut String, s: &Value) {
    let notes: Vec<&str> = ["data_notes", "notes"]
        .iter()
        .filter_map(|k| s.get(*k).and_then(Value::as_array))
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    if notes.is_empty() {
        return;
    }
    html.push_str("<section id=\"notes\">\n<h2>Data notes</h2>\n<ul>\n");
    for n in notes {
        let _ = writeln!(html, "<li>{}</li>", escape(n));
    }
    html.push_str("</ul>\n</section>\n");
}

/// The top-level scalars in one table, then a table per other key.
fn summary(html: &mut String, s: &Value) {
    let Some(map) = s.as_object() else {
        let _ = writeln!(html, "<pre>{}</pre>", escape(&s.to_string()));
        return;
    };
    html.push_str("<section id=\"summary\">\n<h2>Summary</h2>\n");
    let shown = |k: &String| !HEADER_KEYS.contains(&k.as_str());
    let scalars: Map<String, Value> = map
        .iter()
        .filter(|(k, v)| shown(k) && is_inline(v))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    if !scalars.is_empty() {
        object_table(html, &scalars, 0);
    }
    for (k, v) in map.iter().filter(|(k, v)| shown(k) && !is_inline(v)) {
        let _ = writeln!(html, "<h3>{}</h3>", escape(k));
        value(html, v, 0);
    }
    html.push_str("</section>\n");
}

/// A value printed in a cell as text: a scalar, or a list of scalars.
fn is_inline(v: &Value) -> bool {
    match v {
        Value::Array(items) => items.iter().all(|i| !i.is_object() && !i.is_array()),
        Value::Object(_) => false,
        _ => true,
    }
}

fn value(html: &mut String, v: &Value, depth: usize) {
    if depth > MAX_DEPTH {
        let _ = write!(html, "<code>{}</code>", escape(&v.to_string()));
        return;
    }
    match v {
        Value::Object(map) => object_table(html, map, depth),
        Value::Array(items) if !is_inline(v) => array_table(html, items, depth),
        _ => html.push_str(&escape(&inline(v))),
    }
}

/// Key | value rows.
fn object_table(html: &mut String, map: &Map<String, Value>, depth: usize) {
    html.push_str("<table class=\"keys\">\n");
    for (k, v) in map.iter().take(MAX_ROWS) {
        let _ = write!(html, "<tr><th>{}</th><td>", escape(k));
        value(html, v, depth + 1);
        html.push_str("</td></tr>\n");
    }
    more(html, map.len(), 2);
    html.push_str("</table>\n");
}

/// A list of objects as one table with a column per key (in first-seen
/// order); other lists as one row per item.
fn array_table(html: &mut String, items: &[Value], depth: usize) {
    let mut columns: Vec<&str> = Vec::new();
    for item in items.iter().take(MAX_ROWS) {
        for k in item.as_object().into_iter().flat_map(Map::keys) {
            if !columns.contains(&k.as_str()) {
                columns.push(k);
            }
        }
    }
    html.push_str("<table class=\"rows\">\n");
    if items.iter().all(Value::is_object) {
        html.push_str("<tr>");
        for c in &columns {
            let _ = write!(html, "<th>{}</th>", escape(c));
        }
        html.push_str("</tr>\n");
        for item in items.iter().take(MAX_ROWS) {
            html.push_str("<tr>");
            for c in &columns {
                html.push_str("<td>");
                if let Some(v) = item.get(*c) {
                    value(html, v, depth + 1);
                }
                html.push_str("</td>");
            }
            html.push_str("</tr>\n");
        }
    } else {
        for item in items.iter().take(MAX_ROWS) {
            html.push_str("<tr><td>");
            value(html, item, depth + 1);
            html.push_str("</td></tr>\n");
        }
    }
    more(html, items.len(), columns.len().max(1));
    html.push_str("</table>\n");
}

/// The row saying how many rows past [`MAX_ROWS`] were left out.
fn more(html: &mut String, len: usize, span: usize) {
    if len > MAX_ROWS {
        let _ = writeln!(
            html,
            "<tr><td colspan=\"{span}\" class=\"more\">… {} more in summary.json</td></tr>",
            len - MAX_ROWS
        );
    }
}

/// A scalar or a list of scalars as text, long lists cut at [`MAX_ITEMS`].
fn inline(v: &Value) -> String {
    match v {
        Value::Array(items) => {
            let mut text: Vec<String> = items.iter().take(MAX_ITEMS).map(scalar).collect();
            if items.len() > MAX_ITEMS {
                text.push(format!("… ({} in all)", items.len()));
            }
            format!("[{}]", text.join(", "))
        }
        _ => scalar(v),
    }
}

fn scalar(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => "–".into(),
        other => other.to_string(),
    }
}

/// Every SVG file inline, under its name; links to the other files.
fn figures(html: &mut String, report: &Report) {
    let (svgs, others): (Vec<_>, Vec<_>) = report
        .files
        .iter()
        .partition(|f| f.name.extension().is_some_and(|e| e == "svg"));
    if !svgs.is_empty() {
        html.push_str("<section id=\"figures\">\n<h2>Figures</h2>\n");
        for f in svgs {
            let name = f.name.display().to_string();
            let _ = write!(
                html,
                "<figure>\n{}\n<figcaption><a href=\"{}\">{}</a></figcaption>\n</figure>\n",
                f.contents.trim_end(),
                escape(&name),
                escape(&name)
            );
        }
        html.push_str("</section>\n");
    }
    html.push_str("<section id=\"files\">\n<h2>Files</h2>\n<ul>\n<li><a href=\"summary.json\">summary.json</a></li>\n");
    if report.animation.is_some() {
        html.push_str("<li><a href=\"run.mcap\">run.mcap</a> (for Foxglove)</li>\n");
    }
    for f in others {
        let name = escape(&f.name.display().to_string());
        let _ = writeln!(html, "<li><a href=\"{name}\">{name}</a></li>");
    }
    html.push_str("</ul>\n</section>\n");
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML text and attributes.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;
    use crate::report::OutputFile;

    fn report(summary: Value, files: Vec<OutputFile>) -> Report {
        let mut report = Report::new(Answer::Negative, summary, String::new());
        report.files = files;
        report
    }

    #[test]
    fn header_verdict_and_notes_come_first_then_tables() {
        let html = page(&report(
            json!({"name": "a <b>", "description": "d & e", "passed": false,
                   "data_notes": ["note one"], "agents": [{"label": "1", "error": 0.5}, {"label": "2", "error": 0.25}]}),
            Vec::new(),
        ));
        let at = |s: &str| html.find(s).unwrap_or_else(|| panic!("{s} in {html}"));
        assert!(html.contains("<h1>Marmot: a &lt;b&gt;</h1>"));
        assert!(at("d &amp; e") < at("id=\"verdict\""));
        assert!(at("Verdict: <b>failed</b> (exit code 1)") < at("note one"));
        assert!(at("note one") < at("<h3>agents</h3>"));
        // Columns in the order the summary writes its keys (serde_json's preserve_order).
        assert!(html.contains("<tr><th>label</th><th>error</th></tr>"));
        assert!(html.contains("<tr><td>2</td><td>0.25</td></tr>"));
        assert!(
            !html.contains("src=") && !html.contains("href=\"http"),
            "no network"
        );
    }

    #[test]
    fn long_lists_are_cut_with_a_count() {
        let rows: Vec<Value> = (0..MAX_ROWS + 5).map(|k| json!({"k": k})).collect();
        let numbers: Vec<usize> = (0..MAX_ITEMS + 1).collect();
        let html = page(&report(
            json!({"rows": rows, "numbers": numbers}),
            Vec::new(),
        ));
        assert!(html.contains("… 5 more in summary.json"));
        assert!(html.contains(&format!("… ({} in all)", MAX_ITEMS + 1)));
        assert_eq!(html.matches("<tr><td>").count(), MAX_ROWS);
    }

    #[test]
    fn figures_are_inline_and_other_files_linked() {
        let svg = OutputFile {
            name: "figures/f.svg".into(),
            contents: "<svg viewBox=\"0 0 1 1\"></svg>\n".into(),
        };
        let csv = OutputFile::csv("traces/t.csv", &["t"], [vec![0.0]]);
        let html = page(&report(json!({}), vec![svg, csv]));
        assert!(html.contains("<svg viewBox=\"0 0 1 1\"></svg>\n<figcaption>"));
        assert!(html.contains("<a href=\"traces/t.csv\">"));
        assert!(!html.contains("id=\"animation-data\""));
    }
}
