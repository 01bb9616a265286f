//! The `marmot` command: parses arguments, dispatches to a command, reports,
//! and maps the outcome to the exit code (0 success, 1 negative answer,
//! 2 bad input or usage, 3 inconclusive).

mod cli;
mod commands;
mod input;
mod progress;
mod report;
mod scenario;

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;

use cli::{Cli, Command};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(&cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn execute(cli: &Cli) -> anyhow::Result<u8> {
    let started = Instant::now();
    let (mut report, output) = match &cli.command {
        Command::Run(args) if args.list => {
            commands::run::list()?;
            return Ok(0);
        }
        Command::Run(args) => (commands::run::run(args, cli.quiet)?, &args.output),
        Command::New(args) => {
            commands::new::run(args)?;
            return Ok(0);
        }
        Command::Formula(args) => (commands::formula::run(args)?, &args.output),
        Command::Translate(args) => (commands::translate::run(args)?, &args.output),
        Command::Collective(args) => (commands::collective::run(args)?, &args.output),
        Command::Deploy(args) => (commands::deploy::run(args)?, &args.output),
        Command::Agent(args) => {
            commands::agent::run(args)?;
            return Ok(0);
        }
        Command::Check(args) => match &args.batch {
            Some(path) => {
                let format = args.output.format.unwrap_or(report::Format::Json);
                return Ok(commands::batch::run(path, args.semantics, format)?.exit_code());
            }
            None => (commands::check::run(args)?, &args.output),
        },
    };
    let stamp = report::header::Stamp {
        command: cli.command.name(),
        wall: started.elapsed(),
    };
    report.stamp(stamp);
    report.emit(output.format(), output.out.as_deref())?;
    if let Some(path) = &output.junit {
        report.write_junit(path, stamp)?;
    }
    Ok(report.answer.exit_code())
}
