//! `marmot check`: one formula against one timed word, WTS run, or log
//! (CSV or MCAP, with propositions defined by predicates,
//! [`crate::input::log`]); with `--out DIR`, `word.svg` shows when each
//! atom of the formula holds on it, and `index.html` the word's letters,
//! one mark each, with the verdict.

use mitl::{TimedWord, Verdict};
use serde_json::json;

use crate::cli::CheckArgs;
use crate::input::formula_text::parse_formula;
use crate::input::log::word::{word, Proposition};
use crate::input::log::{Log, DEFAULT_MAX_SAMPLES};
use crate::input::word_file::word_to_json;
use crate::input::wts_file::RawWts;
use crate::input::Source;
use crate::report::header::InputFile;
use crate::report::junit::Case;
use crate::report::word_timeline::{word_timeline, Word};
use crate::report::{Answer, OutputFile, Report};

/// Checks `--formula` on `--word` or on `--wts` + `--run`.
pub fn run(args: &CheckArgs) -> anyhow::Result<Report> {
    refuse_unread_options(args)?;
    let text = args.formula.as_deref().unwrap_or_default();
    let formula = parse_formula(text).map_err(|e| anyhow::anyhow!("--formula: {e}"))?;
    let (target, word, input) = target(args)?;
    let verdict = mitl::check(&formula, &word, args.semantics)?;
    let summary = json!({
        "verdict": verdict.name(),
        "formula": formula.to_string(),
        "target": target,
        "word": word_to_json(&word),
    });
    let kind = if word.is_finite() { "finite" } else { "lasso" };
    let files = match &args.output.out {
        Some(_) => word_timeline(&format!("{formula} on {target}"), &word, &[&formula])
            .map(|t| OutputFile::timeline("word.svg", &t))
            .transpose()?
            .into_iter()
            .collect(),
        None => Vec::new(),
    };
    let answer = match verdict {
        Verdict::Satisfied => Answer::Positive,
        Verdict::Violated => Answer::Negative,
        Verdict::Inconclusive => Answer::Inconclusive,
    };
    let text = format!(
        "{verdict}: {formula} on {target} ({kind} word, {} semantics)",
        args.semantics
    );
    let verdict_words = format!("{} ({})", verdict.name(), args.semantics);
    let mut report = Report::new(answer, summary, text);
    if args.output.out.is_some() {
        report
            .words
            .extend(Word::new(&target, &word, &formula, &verdict_words));
    }
    report.files = files;
    report.facts.inputs.push(input);
    report.facts.use_semantics(args.semantics);
    report.cases.push(Case::new(
        "formulas",
        format!("{formula} on {target} ({})", args.semantics),
        (verdict != Verdict::Satisfied).then(|| format!("{verdict}: {formula} on {target}")),
    ));
    Ok(report)
}

/// The word checked, how to name it, and the file it came from.
fn target(args: &CheckArgs) -> anyhow::Result<(String, TimedWord, InputFile)> {
    if let Some(path) = &args.log {
        return log_word(args, path);
    }
    if let Some(path) = &args.word {
        let source = Source::read(path)?;
        let word: TimedWord = source.json_or_toml()?;
        let input = InputFile::new("word", &source.name, source.text.as_bytes());
        return Ok((source.name, word, input));
    }
    let (Some(path), Some(run)) = (&args.wts, &args.run) else {
        anyhow::bail!("give --word FILE, or --wts FILE with --run RUN");
    };
    let source = Source::read(path)?;
    let raw: RawWts = source.json_or_toml()?;
    let wts = raw.build().map_err(|e| source.error(e))?;
    let word = run_word(&raw, &wts, run, "--run")?;
    let input = InputFile::new("wts", &source.name, source.text.as_bytes());
    Ok((format!("run `{run}` of {}", source.name), word, input))
}

/// Refuses the options that the input checked does not read, rather than
/// ignoring them.
pub fn refuse_unread_options(args: &CheckArgs) -> anyhow::Result<()> {
    let no_log = args.log.is_none();
    let unread = [
        (
            "--prop",
            !args.prop.is_empty() && no_log,
            "applies to --log only; this check reads none",
        ),
        (
            "--max-samples",
            args.max_samples.is_some() && no_log,
            "applies to --log only; this check reads none",
        ),
        (
            "--run",
            args.run.is_some() && args.wts.is_none(),
            "applies to --wts only; this check reads no WTS",
        ),
    ];
    match unread.iter().find(|(_, given, _)| *given) {
        Some((option, _, why)) => anyhow::bail!("{option} {why}"),
        None => Ok(()),
    }
}

/// Whether `path` is read as an MCAP log (by its extension).
fn is_mcap(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|e| e == "mcap")
}

/// The timed word of the run `run` of `wts` (named in `raw`, or inline);
/// messages name the run as `option` (`--run`).
///
/// # Errors
/// A run that is neither named in `raw` nor an inline run, or that is no
/// run of `wts`.
pub fn run_word(
    raw: &RawWts,
    wts: &mitl::Wts,
    run: &str,
    option: &str,
) -> anyhow::Result<TimedWord> {
    let (prefix, cycle) = raw
        .run(run)
        .map_err(|e| anyhow::anyhow!("{option}: {e}"))?
        .steps();
    wts.timed_run(&prefix, &cycle)
        .and_then(|r| Ok(r.word(wts)?))
        .map_err(|e| anyhow::anyhow!("{option} `{run}`: {e}"))
}

/// The timed word of the log at `path` under `--prop`.
fn log_word(
    args: &CheckArgs,
    path: &std::path::Path,
) -> anyhow::Result<(String, TimedWord, InputFile)> {
    let name = path.display().to_string();
    let max_samples = args.max_samples.unwrap_or(DEFAULT_MAX_SAMPLES);
    let (log, input) = read_log(
        path,
        args.topic.as_deref(),
        args.time.as_deref(),
        max_samples,
    )?;
    let props = args
        .prop
        .iter()
        .map(|d| Proposition::parse(d, &log.columns).map_err(|e| anyhow::anyhow!("--prop {e}")))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let word = word(&log, &props).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    let shown = match &args.topic {
        Some(topic) => format!("{name} topic {topic}"),
        None => name,
    };
    Ok((shown, word, input))
}

/// The log at `path`: CSV, timed by its column `time` (default `t`), or
/// topic `topic` of an MCAP file (by the extension `.mcap`), timed by its
/// log times; at most `max_samples` samples. Returns it and the file as
/// the report names it. Messages name the options of `marmot check`.
///
/// # Errors
/// A file that cannot be read or is no such log, an MCAP file without a
/// topic, a topic for a CSV file, or a time column for an MCAP file.
pub fn read_log(
    path: &std::path::Path,
    topic: Option<&str>,
    time: Option<&str>,
    max_samples: usize,
) -> anyhow::Result<(Log, InputFile)> {
    let name = path.display().to_string();
    if is_mcap(path) {
        let Some(topic) = topic else {
            anyhow::bail!("{name}: an MCAP log needs --topic TOPIC");
        };
        if time.is_some() {
            anyhow::bail!(
                "--time names a CSV log's time column; an MCAP log's samples are timed by their log times"
            );
        }
        let bytes = std::fs::read(path).map_err(|e| anyhow::anyhow!("{name}: cannot read: {e}"))?;
        let log = Log::from_mcap(&name, &bytes, topic, max_samples)?;
        Ok((log, InputFile::new("log", &name, &bytes)))
    } else {
        if topic.is_some() {
            anyhow::bail!("--topic is for MCAP logs (`.mcap`); {name} is read as CSV");
        }
        let source = Source::read(path)?;
        let log = Log::from_csv(&source, time.unwrap_or("t"), max_samples)?;
        Ok((log, InputFile::new("log", &name, source.text.as_bytes())))
    }
}
