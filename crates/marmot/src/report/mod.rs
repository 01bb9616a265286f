//! The one report module every command goes through: a concise text summary
//! or JSON on standard output, and with `--out DIR` a `summary.json`, the
//! command's other files (traces as CSV, figures as SVG) and `index.html`,
//! all of it on one page ([`page`], `docs/report.md`); for a run that moves
//! robots, `run.mcap` too ([`mcap`]).

pub mod animation;
pub mod csv;
pub mod figure;
pub mod header;
pub mod junit;
pub mod mcap;
pub mod page;
pub mod plane;
pub mod word_timeline;

use std::path::{Path, PathBuf};

use anyhow::Context;
use serde_json::Value;

use crate::input::log::Log;
use animation::Animation;
use figure::{Figure, FigureError, Timeline};
use header::{Facts, Stamp};
use junit::Case;
use plane::Plane;
use word_timeline::Word;

/// How results are printed on standard output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A concise human summary.
    #[default]
    Text,
    /// The summary as JSON.
    Json,
}

/// The answer a command gives, and so its exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Answer {
    /// Success (for a check: satisfied): exit 0.
    Positive,
    /// A negative answer (violated, unsatisfiable, an expectation not met): exit 1.
    Negative,
    /// A finite trace too short to decide: exit 3.
    Inconclusive,
}

impl Answer {
    /// The process exit code.
    pub fn exit_code(self) -> u8 {
        match self {
            Answer::Positive => 0,
            Answer::Negative => 1,
            Answer::Inconclusive => 3,
        }
    }
}

/// A file a command writes into `--out DIR` besides `summary.json`.
#[derive(Clone, Debug)]
pub struct OutputFile {
    /// Path relative to the output directory.
    pub name: PathBuf,
    /// Contents.
    pub contents: String,
}

impl OutputFile {
    /// A figure, rendered now so that the command that made it reports a
    /// figure that cannot be drawn.
    pub fn svg(name: impl Into<PathBuf>, figure: &Figure) -> Result<OutputFile, FigureError> {
        Ok(OutputFile {
            name: name.into(),
            contents: figure.to_svg()?,
        })
    }

    /// A map of the plane, rendered now like [`OutputFile::svg`].
    pub fn plane(name: impl Into<PathBuf>, plane: &Plane) -> Result<OutputFile, FigureError> {
        Ok(OutputFile {
            name: name.into(),
            contents: plane.to_svg()?,
        })
    }

    /// A timeline, rendered now like [`OutputFile::svg`].
    pub fn timeline(
        name: impl Into<PathBuf>,
        timeline: &Timeline,
    ) -> Result<OutputFile, FigureError> {
        Ok(OutputFile {
            name: name.into(),
            contents: timeline.to_svg()?,
        })
    }

    /// A trace: see [`csv::csv`].
    pub fn csv(
        name: impl Into<PathBuf>,
        header: &[&str],
        rows: impl IntoIterator<Item = Vec<f64>>,
    ) -> OutputFile {
        OutputFile {
            name: name.into(),
            contents: csv::csv(header, rows),
        }
    }
}

/// What a command produced.
#[derive(Clone, Debug)]
pub struct Report {
    /// The answer, which fixes the exit code.
    pub answer: Answer,
    /// Machine-readable results: printed with `--format json`, written as `summary.json`.
    pub summary: Value,
    /// The human summary printed with `--format text`.
    pub text: String,
    /// Further files for `--out`.
    pub files: Vec<OutputFile>,
    /// The run in the plane, animated on `index.html` (kinds that move robots).
    pub animation: Option<Animation>,
    /// The timed words the formulas were checked on, with their verdicts:
    /// one mark per letter on `index.html`, under the animation's cursor.
    pub words: Vec<Word>,
    /// What the summary's header says besides the answer.
    pub facts: Facts,
    /// The checked formulas, guarantees and constraint families, for `--junit`.
    pub cases: Vec<Case>,
    /// Consequences of the data the user should know of (a target that
    /// cannot be reached, a thesis inconsistency): `warning:` lines on
    /// standard error, never in the text summary, so that the summary
    /// stays the same to compare and the warnings reach a script's log.
    pub warnings: Vec<String>,
    /// Confirmations (a number the thesis prints, reproduced) and what is
    /// only information: `note:` lines on standard error after the
    /// warnings, so that a script's `grep warning:` finds only what is wrong.
    pub notes: Vec<String>,
}

impl Report {
    /// A report with no files, animation, words, facts or cases yet.
    pub fn new(answer: Answer, summary: Value, text: String) -> Report {
        Report {
            answer,
            summary,
            text,
            files: Vec::new(),
            animation: None,
            words: Vec::new(),
            facts: Facts::default(),
            cases: Vec::new(),
            warnings: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Puts the header in front of the summary ([`header::stamped`]).
    pub fn stamp(&mut self, stamp: Stamp<'_>) {
        self.summary = header::stamped(&self.summary, &self.facts, self.answer, stamp);
    }

    /// Writes the cases as JUnit XML ([`junit::junit`]) to `path`.
    pub fn write_junit(&self, path: &Path, stamp: Stamp<'_>) -> anyhow::Result<()> {
        let suite = self
            .summary
            .get("kind")
            .and_then(Value::as_str)
            .unwrap_or(stamp.command);
        let xml = junit::junit(suite, &self.cases, stamp.wall);
        std::fs::write(path, xml).with_context(|| format!("cannot write {}", path.display()))
    }

    /// Prints the warnings and notes on standard error, the report on
    /// standard output, and writes the output directory, if any.
    pub fn emit(&self, format: Format, out: Option<&Path>) -> anyhow::Result<()> {
        for warning in &self.warnings {
            eprintln!("warning: {warning}");
        }
        for note in &self.notes {
            eprintln!("note: {note}");
        }
        let printed = match format {
            Format::Text => with_newline(&self.text),
            Format::Json => serde_json::to_string_pretty(&self.summary)? + "\n",
        };
        print_stdout(&printed)?;
        if let Some(dir) = out {
            self.write(dir)?;
        }
        Ok(())
    }

    /// Writes `summary.json`, `index.html`, the other files and, for an
    /// animated run, `run.mcap` into `dir` (what `--out DIR` writes).
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
        let summary = serde_json::to_string_pretty(&self.summary)? + "\n";
        let index = page::page(self);
        let all = [
            (Path::new("summary.json"), summary.as_str()),
            (Path::new("index.html"), index.as_str()),
        ]
        .into_iter()
        .chain(
            self.files
                .iter()
                .map(|f| (f.name.as_path(), f.contents.as_str())),
        );
        for (name, contents) in all {
            let path = dir.join(name);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)?;
            }
            std::fs::write(&path, contents)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        if let Some(animation) = &self.animation {
            let path = dir.join("run.mcap");
            std::fs::write(&path, self.mcap(animation)?)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        Ok(())
    }

    /// `run.mcap`: the animation's samples and every CSV trace timed by a
    /// `t` column (the others are not time series).
    fn mcap(&self, animation: &Animation) -> anyhow::Result<Vec<u8>> {
        let mut logs = Vec::new();
        for file in &self.files {
            let name = file.name.to_string_lossy();
            if let Some(stem) = name.strip_suffix(".csv") {
                let source = crate::input::Source::embedded(&name, &file.contents);
                if let Ok(log) = Log::from_csv(&source, "t", usize::MAX) {
                    logs.push((stem.replace('\\', "/"), log));
                }
            }
        }
        let traces: Vec<mcap::Trace<'_>> = logs
            .iter()
            .map(|(name, log)| mcap::Trace { name, log })
            .collect();
        mcap::mcap(animation, &traces).context("run.mcap")
    }
}

/// Writes `text` to standard output. A reader that closed the pipe early
/// (`marmot … | head`) has all it wanted: that is not an error.
pub fn print_stdout(text: &str) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other,
    }
}

fn with_newline(text: &str) -> String {
    if text.ends_with('\n') || text.is_empty() {
        text.to_string()
    } else {
        format!("{text}\n")
    }
}

#[cfg(test)]
mod tests {
    use super::figure::{Panel, Series};
    use super::*;

    #[test]
    fn figures_and_traces_land_under_the_output_directory() {
        let figure = Figure {
            title: "x".into(),
            x_label: "t".into(),
            panels: vec![Panel {
                series: vec![Series {
                    label: "x".into(),
                    points: vec![(0.0, 1.0), (1.0, 2.0)],
                }],
                ..Panel::default()
            }],
        };
        let mut report = Report::new(Answer::Positive, serde_json::json!({}), String::new());
        report.files = vec![
            OutputFile::svg("figures/x.svg", &figure).expect("draws"),
            OutputFile::csv("traces/x.csv", &["t", "x"], [vec![0.0, 1.0]]),
        ];
        let dir = std::env::temp_dir().join(format!("marmot-report-{}", std::process::id()));
        report.write(&dir).expect("writes");
        let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect("written");
        assert!(read("figures/x.svg").starts_with("<svg"));
        assert_eq!(read("traces/x.csv"), "t,x\n0,1\n");
        assert_eq!(read("summary.json"), "{}\n");
        assert!(read("index.html").contains("<figcaption><a href=\"figures/x.svg\">"));
        std::fs::remove_dir_all(&dir).expect("cleaned up");
    }
}
