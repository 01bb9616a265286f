//! `marmot collective`: the collective timed word (Defs. 5.2-5.3) of the
//! agents' individual timed words, for users checking their own plans.

use std::collections::BTreeMap;

use mitl::collective::{compose_within, CollectiveError};
use mitl::TimedWord;
use serde_json::json;

use crate::cli::CollectiveArgs;
use crate::input::word_file::word_to_json;
use crate::input::Source;
use crate::report::header::InputFile;
use crate::report::{Answer, Report};

/// Reads `{"agent": word, ...}`, composes the words in the file's order of
/// names (sorted), and reports the collective word in the word format.
pub fn run(args: &CollectiveArgs) -> anyhow::Result<Report> {
    let source = Source::read(&args.words)?;
    let raw: BTreeMap<String, TimedWord> = source.json_or_toml()?;
    anyhow::ensure!(
        !raw.is_empty(),
        "{}: no words: give an object mapping agent names to words",
        source.name
    );
    let (agents, words): (Vec<String>, Vec<TimedWord>) = raw.into_iter().unzip();
    let collective = compose_within(&words, args.max_positions).map_err(|e| match e {
        CollectiveError::TooLong(_) => anyhow::anyhow!(
            "{}: the words do not compose: {e} (--max-positions raises the limit)",
            source.name
        ),
        e => anyhow::Error::new(e).context(format!("{}: the words do not compose", source.name)),
    })?;
    let word = word_to_json(&collective);
    let text = serde_json::to_string_pretty(&word)? + "\n";
    let summary = json!({"agents": agents, "collective_word": word});
    let mut report = Report::new(Answer::Positive, summary, text);
    report.facts.inputs.push(InputFile::new(
        "words",
        &source.name,
        source.text.as_bytes(),
    ));
    Ok(report)
}
