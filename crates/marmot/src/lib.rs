//! Marmot as a library: the scenario kinds, the commands, the input readers
//! and the report that the `marmot` binary (`src/main.rs`) and the Python
//! package (`crates/marmot-py`) both call, so that the two cannot drift
//! apart.
//!
//! [`execute`] runs one parsed command line and returns its exit code
//! (0 success, 1 negative answer, 3 inconclusive); an error is bad input or
//! usage (exit 2).

pub mod cli;
pub mod commands;
pub mod input;
pub mod report;
pub mod scenario;

use std::time::Instant;

use cli::{Cli, Command};

/// Runs the command `cli` names, prints and writes its report, and returns
/// the exit code of its answer.
pub fn execute(cli: &Cli) -> anyhow::Result<u8> {
    let started = Instant::now();
    let (mut report, output, junit) = match &cli.command {
        Command::Run(args) if args.list => {
            commands::run::list()?;
            return Ok(0);
        }
        Command::Run(args) => (
            commands::run::run(args, cli.quiet)?,
            &args.output,
            args.junit.junit.as_deref(),
        ),
        Command::New(args) => {
            commands::new::run(args)?;
            return Ok(0);
        }
        Command::Formula(args) => (commands::formula::run(args)?, &args.output, None),
        Command::Translate(args) => (commands::translate::run(args)?, &args.output, None),
        Command::Collective(args) => (commands::collective::run(args)?, &args.output, None),
        Command::Deploy(args) => (
            commands::deploy::run(args, cli.quiet)?,
            &args.output,
            args.junit.junit.as_deref(),
        ),
        Command::Agent(args) => {
            commands::agent::run(args)?;
            return Ok(0);
        }
        Command::Check(args) => match &args.batch {
            Some(path) => {
                commands::check::refuse_unread_options(args)?;
                let format = args.output.format.unwrap_or(report::Format::Json);
                return Ok(commands::batch::run(path, args.semantics, format)?.exit_code());
            }
            None => (
                commands::check::run(args)?,
                &args.output,
                args.junit.junit.as_deref(),
            ),
        },
    };
    let stamp = report::header::Stamp {
        command: cli.command.name(),
        wall: started.elapsed(),
    };
    report.stamp(stamp);
    report.emit(output.format(), output.out.as_deref())?;
    if let Some(path) = junit {
        report.write_junit(path, stamp)?;
    }
    Ok(report.answer.exit_code())
}
