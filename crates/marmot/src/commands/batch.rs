//! `marmot check --batch`: JSON lines in, one verdict line out per input line.
//!
//! Monitors are compiled once per distinct (formula, semantics) and reused,
//! so scripts that check one formula against many words pay for parsing once.

use std::collections::HashMap;
use std::io::{BufRead, BufWriter, Write};
use std::path::Path;

use mitl::{Monitor, Semantics};
use serde::Deserialize;
use serde_json::json;

use crate::input::word_file::RawWord;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    formula: String,
    word: RawWord,
    semantics: Option<String>,
}

/// Reads `path` (`-` for standard input), writes verdicts to standard output.
/// Blank lines are skipped and produce no output.
pub fn run(path: &Path, default: Semantics) -> anyhow::Result<()> {
    let input: Box<dyn BufRead> = if path.as_os_str() == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(path)
            .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))?;
        Box::new(std::io::BufReader::new(file))
    };
    let mut out = BufWriter::new(std::io::stdout().lock());
    let mut monitors: HashMap<(String, Semantics), Result<Monitor, String>> = HashMap::new();
    for (n, line) in input.lines().enumerate() {
        let line = line.map_err(|e| anyhow::anyhow!("{}: line {}: {e}", path.display(), n + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        let answer = match answer(&line, default, &mut monitors) {
            Ok(verdict) => json!({ "verdict": verdict }),
            Err(error) => json!({ "error": format!("line {}: {error}", n + 1) }),
        };
        if let Err(e) = writeln!(out, "{answer}") {
            return closed_pipe_is_the_end(e);
        }
    }
    out.flush().or_else(closed_pipe_is_the_end)
}

/// A reader that closed the pipe (`… | head`) wants no more verdicts.
fn closed_pipe_is_the_end(e: std::io::Error) -> anyhow::Result<()> {
    match e.kind() {
        std::io::ErrorKind::BrokenPipe => Ok(()),
        _ => Err(e.into()),
    }
}

type Cache = HashMap<(String, Semantics), Result<Monitor, String>>;

fn answer(line: &str, default: Semantics, monitors: &mut Cache) -> Result<&'static str, String> {
    let line: Line = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let semantics = match &line.semantics {
        Some(s) => s
            .parse()
            .map_err(|e: mitl::semantics::UnknownSemantics| e.to_string())?,
        None => default,
    };
    let word = line.word.build()?;
    let monitor = monitors
        .entry((line.formula.clone(), semantics))
        .or_insert_with(|| {
            mitl::parse(&line.formula)
                .map(|f| Monitor::new(&f, semantics))
                .map_err(|e| format!("formula: {e}"))
        })
        .as_ref()
        .map_err(Clone::clone)?;
    monitor
        .check(&word)
        .map(|v| v.name())
        .map_err(|e| e.to_string())
}
