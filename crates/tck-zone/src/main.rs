//! `tck-zone FILE --labels a,b [--max-states N] [--max-memory MIB]`: prints
//! `empty` (exit 0) or `non-empty` (exit 1), with the zone graph's size on
//! stderr; bad input, or a zone graph beyond the limits (by default 2 GiB of
//! stored states, no state limit), is reported with its location, exit 2.

use std::process::ExitCode;

const USAGE: &str =
    "usage: tck-zone FILE [--labels L1,L2,...] [--max-states N] [--max-memory MIB (default 2048)]";

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(tck_zone::Verdict::Empty) => {
            println!("empty");
            ExitCode::from(0)
        }
        Ok(tck_zone::Verdict::NonEmpty) => {
            println!("non-empty");
            ExitCode::from(1)
        }
        Err(message) => {
            eprintln!("tck-zone: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(args: Vec<String>) -> Result<tck_zone::Verdict, String> {
    let mut file = None;
    let mut labels = Vec::new();
    let mut budget = tck_zone::Budget::default();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--labels" | "-l" => {
                let v = it.next().ok_or(USAGE)?;
                labels = v
                    .split(',')
                    .filter(|l| !l.is_empty())
                    .map(str::to_string)
                    .collect();
            }
            "--max-states" => {
                budget.states = number(it.next(), "--max-states")?;
            }
            "--max-memory" => {
                let mib = number(it.next(), "--max-memory")?;
                budget.bytes = mib
                    .checked_mul(1 << 20)
                    .ok_or(format!("--max-memory: {mib} MiB is too large"))?;
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            _ if file.is_none() && !a.starts_with('-') => file = Some(a),
            _ => return Err(format!("unexpected argument `{a}`\n{USAGE}")),
        }
    }
    let file = file.ok_or(USAGE)?;
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{file}: {e}"))?;
    let report = tck_zone::check(&text, &labels, budget).map_err(|e| format!("{file}: {e}"))?;
    eprintln!(
        "{} abstract states, {} transitions",
        report.states, report.transitions
    );
    Ok(report.verdict)
}

/// The value of `option`, a non-negative integer.
fn number(value: Option<String>, option: &str) -> Result<usize, String> {
    let v = value.ok_or(USAGE)?;
    v.parse()
        .map_err(|_| format!("{option}: `{v}` is not a number"))
}
