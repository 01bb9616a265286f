//! The one report module every command goes through: a concise text summary
//! or JSON on standard output, and with `--out DIR` a `summary.json` plus the
//! command's other files (traces as CSV, figures as SVG).

use std::path::{Path, PathBuf};

use anyhow::Context;
use serde_json::Value;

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
}

impl Report {
    /// Prints the report and writes the output directory, if any.
    pub fn emit(&self, format: Format, out: Option<&Path>) -> anyhow::Result<()> {
        match format {
            Format::Text => print!("{}", with_newline(&self.text)),
            Format::Json => println!("{}", serde_json::to_string_pretty(&self.summary)?),
        }
        if let Some(dir) = out {
            self.write(dir)?;
        }
        Ok(())
    }

    fn write(&self, dir: &Path) -> anyhow::Result<()> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
        let summary = serde_json::to_string_pretty(&self.summary)? + "\n";
        let all = std::iter::once((Path::new("summary.json"), summary.as_str())).chain(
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
        Ok(())
    }
}

fn with_newline(text: &str) -> String {
    if text.ends_with('\n') || text.is_empty() {
        text.to_string()
    } else {
        format!("{text}\n")
    }
}
