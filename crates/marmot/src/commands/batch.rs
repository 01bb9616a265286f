//! `marmot check --batch`: JSON lines in, one verdict line out per input line,
//! each echoing the `id` its input line passed; the exit code is the worst
//! answer of all lines.
//!
//! Monitors are compiled once per distinct (formula, semantics) and reused,
//! so scripts that check one formula against many words pay for parsing once.

use std::collections::HashMap;
use std::io::{BufRead, BufWriter, Write};
use std::path::Path;

use mitl::{Monitor, Semantics, Verdict};
use serde::Deserialize;
use serde_json::{json, Value};

use crate::report::Format;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    /// Read from the raw value before the line is parsed.
    #[serde(rename = "id", default)]
    _id: serde::de::IgnoredAny,
    formula: String,
    word: mitl::TimedWord,
    semantics: Option<String>,
}

/// How a whole batch ended: the worst of its lines' answers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    /// Every line satisfied (or no line at all): exit 0.
    #[default]
    Satisfied,
    /// Some line inconclusive, none violated or bad: exit 3.
    Inconclusive,
    /// Some line violated, none bad: exit 1.
    Violated,
    /// Some line could not be checked: exit 2.
    Bad,
}

impl Outcome {
    /// The process exit code, as for a single `marmot check`.
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Satisfied => 0,
            Outcome::Violated => 1,
            Outcome::Bad => 2,
            Outcome::Inconclusive => 3,
        }
    }
}

/// Reads `path` (`-` for standard input), writes one verdict per line to
/// standard output in `format`. Blank lines are skipped and produce no output.
///
/// # Errors
/// When the input cannot be read or standard output cannot be written
/// (a closed pipe ends the batch quietly).
pub fn run(path: &Path, default: Semantics, format: Format) -> anyhow::Result<Outcome> {
    let input: Box<dyn BufRead> = if path.as_os_str() == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(path)
            .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))?;
        Box::new(std::io::BufReader::new(file))
    };
    let mut out = BufWriter::new(std::io::stdout().lock());
    let mut monitors = Cache::new();
    let mut outcome = Outcome::default();
    for (n, line) in input.lines().enumerate() {
        let line = line.map_err(|e| anyhow::anyhow!("{}: line {}: {e}", path.display(), n + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        let (id, answer) = answer(&line, default, &mut monitors);
        outcome = outcome.max(match &answer {
            Ok(Verdict::Satisfied) => Outcome::Satisfied,
            Ok(Verdict::Inconclusive) => Outcome::Inconclusive,
            Ok(Verdict::Violated) => Outcome::Violated,
            Err(_) => Outcome::Bad,
        });
        let printed = printed(format, n + 1, &id, &answer);
        if let Err(e) = writeln!(out, "{printed}") {
            return closed_pipe_is_the_end(e).map(|()| outcome);
        }
    }
    out.flush().or_else(closed_pipe_is_the_end)?;
    Ok(outcome)
}

/// The output line for input line `n`.
fn printed(format: Format, n: usize, id: &Value, answer: &Result<Verdict, String>) -> String {
    match format {
        Format::Json => {
            let mut line = match answer {
                Ok(verdict) => json!({ "verdict": verdict.name() }),
                Err(error) => json!({ "error": format!("line {n}: {error}") }),
            };
            if !id.is_null() {
                line["id"] = id.clone();
            }
            line.to_string()
        }
        Format::Text => {
            let who = match id {
                Value::Null => format!("line {n}"),
                Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            match answer {
                Ok(verdict) => format!("{who}: {}", verdict.name()),
                Err(error) => format!("{who}: error: line {n}: {error}"),
            }
        }
    }
}

/// A reader that closed the pipe (`… | head`) wants no more verdicts.
fn closed_pipe_is_the_end(e: std::io::Error) -> anyhow::Result<()> {
    match e.kind() {
        std::io::ErrorKind::BrokenPipe => Ok(()),
        _ => Err(e.into()),
    }
}

type Cache = HashMap<(String, Semantics), Result<Monitor, String>>;

/// The line's `id` (null when absent or unreadable) and its verdict.
fn answer(
    line: &str,
    default: Semantics,
    monitors: &mut Cache,
) -> (Value, Result<Verdict, String>) {
    let value: Value = match serde_json::from_str(line) {
        Ok(v) => v,
        Err(e) => return (Value::Null, Err(e.to_string())),
    };
    let id = value.get("id").cloned().unwrap_or(Value::Null);
    (id, verdict(value, default, monitors))
}

fn verdict(value: Value, default: Semantics, monitors: &mut Cache) -> Result<Verdict, String> {
    let line = Line::deserialize(value).map_err(|e| e.to_string())?;
    let semantics = match &line.semantics {
        Some(s) => s
            .parse()
            .map_err(|e: mitl::semantics::UnknownSemantics| e.to_string())?,
        None => default,
    };
    let monitor = monitors
        .entry((line.formula.clone(), semantics))
        .or_insert_with(|| {
            mitl::parse(&line.formula)
                .map(|f| Monitor::new(&f, semantics))
                .map_err(|e| format!("formula: {e}"))
        })
        .as_ref()
        .map_err(Clone::clone)?;
    monitor.check(&line.word).map_err(|e| e.to_string())
}
