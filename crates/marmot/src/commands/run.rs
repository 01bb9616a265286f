//! `marmot run`: the main job.

use crate::cli::RunArgs;
use crate::input::{Located, Source};
use crate::report::header::InputFile;
use crate::report::Report;
use crate::scenario::{self, RunOptions};

/// Runs the given scenario, or the embedded default, with progress lines on
/// standard error unless `quiet`.
pub fn run(args: &RunArgs, quiet: bool) -> anyhow::Result<Report> {
    let source = match &args.scenario {
        Some(path) => Source::read(path)?,
        None => Source::embedded(scenario::DEFAULT.0, scenario::DEFAULT.1),
    };
    let options = RunOptions {
        semantics: args.semantics,
        write_files: args.output.out.is_some(),
        max_states: args.max_states,
        max_memory: args.max_memory,
        quiet,
    };
    let progress = progress::Printer::start(format!("marmot run {}", source.name), quiet);
    let report = run_source(&source, options)?;
    drop(progress);
    Ok(report)
}

/// Runs the scenario `source` with `options`, its text recorded as the
/// report's first input: what `marmot run` and the Python package's
/// `marmot.run` both do.
pub fn run_source(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let mut report = scenario::run(source, options)?;
    report.facts.inputs.insert(
        0,
        InputFile::new("scenario", &source.name, source.text.as_bytes()),
    );
    Ok(report)
}

/// The most scenario files `--list` reads under `scenarios/`.
const MAX_LISTED: usize = 10_000;

/// How deep `--list` descends into `scenarios/`.
const MAX_DEPTH: usize = 16;

/// What `--list` shows of a scenario: its kind and name (other keys ignored).
#[derive(serde::Deserialize)]
struct Listed {
    kind: Option<String>,
    name: Option<String>,
}

/// Prints the embedded default and every `.toml` under `scenarios/` in the
/// working directory: path, kind and name, one line each.
pub fn list() -> anyhow::Result<()> {
    let mut rows = vec![(
        format!("(default) {}", scenario::DEFAULT.0),
        describe(scenario::DEFAULT.1),
    )];
    let dir = std::path::Path::new("scenarios");
    let mut files = Vec::new();
    if dir.is_dir() {
        collect(dir, 0, &mut files)?;
    }
    files.sort();
    for path in files {
        let text = std::fs::read_to_string(&path)?;
        rows.push((path.display().to_string(), describe(&text)));
    }
    let width = rows.iter().map(|(p, _)| p.len()).max().unwrap_or(0);
    let mut out = String::new();
    for (path, what) in rows {
        out += &format!("{path:<width$}  {what}\n");
    }
    if !dir.is_dir() {
        out += "(no scenarios/ directory here: run from a Marmot checkout to list its scenarios)\n";
    }
    crate::report::print_stdout(&out)?;
    Ok(())
}

fn describe(text: &str) -> String {
    match toml::from_str::<Listed>(text) {
        Ok(l) => format!(
            "{:<20} {}",
            l.kind.as_deref().unwrap_or("?"),
            l.name.as_deref().unwrap_or("")
        ),
        Err(_) => "(not a scenario: unreadable TOML)".to_string(),
    }
}

/// Every `.toml` file under `dir`, at most [`MAX_LISTED`], at most
/// [`MAX_DEPTH`] directories down.
fn collect(
    dir: &std::path::Path,
    depth: usize,
    files: &mut Vec<std::path::PathBuf>,
) -> anyhow::Result<()> {
    anyhow::ensure!(
        depth <= MAX_DEPTH,
        "{}: deeper than {MAX_DEPTH} directories under scenarios/; --list goes no deeper",
        dir.display()
    );
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            collect(&path, depth + 1, files)?;
        } else if path.extension().is_some_and(|e| e == "toml") {
            anyhow::ensure!(
                files.len() < MAX_LISTED,
                "scenarios/ holds more than {MAX_LISTED} scenario files; --list reads no more"
            );
            files.push(path);
        }
    }
    Ok(())
}
