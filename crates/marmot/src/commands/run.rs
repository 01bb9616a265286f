//! `marmot run`: the main job.

use crate::cli::RunArgs;
use crate::input::Source;
use crate::report::Report;
use crate::scenario::{self, RunOptions};

/// Runs the given scenario, or the embedded default.
pub fn run(args: &RunArgs) -> anyhow::Result<Report> {
    let source = match &args.scenario {
        Some(path) => Source::read(path)?,
        None => Source::embedded(scenario::DEFAULT.0, scenario::DEFAULT.1),
    };
    let options = RunOptions {
        semantics: args.semantics,
        write_files: args.output.out.is_some(),
        max_states: args.max_states,
        max_memory: args.max_memory,
    };
    Ok(scenario::run(&source, options)?)
}
