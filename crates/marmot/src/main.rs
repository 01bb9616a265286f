//! The `marmot` command: parses arguments, runs the command through the
//! library ([`marmot::execute`]), and maps the outcome to the exit code
//! (0 success, 1 negative answer, 2 bad input or usage, 3 inconclusive).

use std::process::ExitCode;

use clap::Parser;

use marmot::cli::Cli;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match marmot::execute(&cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
