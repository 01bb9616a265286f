//! The Rust side of the monitor-batch overhead benchmark
//! (bench/python/batch.py, docs/benchmarks.md): the words of a `marmot check
//! --batch` file, already in memory as JSON values, checked by
//! [`marmot_py::monitor::Checker::check_all`], the call `marmot.check_batch`
//! makes after converting its Python objects; `--repeat` times, each timed
//! around the call. Prints one JSON line with the median and the verdicts,
//! which the Python side compares.
//!
//! Usage: `cargo run --release -p marmot-py --example monitor_batch -- FILE [--repeat 7]`

use std::time::Instant;

use marmot_py::monitor::{Checker, MAX_WORDS};
use mitl::Semantics;
use serde_json::Value;

/// The most repetitions one run times (`--repeat`).
const MAX_REPEAT: usize = 1000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().ok_or("give the batch file")?;
    let repeat: usize = match args.iter().position(|a| a == "--repeat") {
        Some(i) => args.get(i + 1).ok_or("--repeat needs a number")?.parse()?,
        None => 7,
    };
    if repeat == 0 || repeat > MAX_REPEAT {
        return Err(format!("--repeat: between 1 and {MAX_REPEAT}").into());
    }
    let lines: Vec<Value> = std::fs::read_to_string(path)?
        .lines()
        .map(serde_json::from_str)
        .collect::<Result<_, _>>()?;
    let formula = lines
        .first()
        .and_then(|l| l["formula"].as_str())
        .ok_or("the first line names no formula")?;
    if lines.iter().any(|l| l["formula"].as_str() != Some(formula)) {
        return Err("every line must check the same formula".into());
    }
    let checker = Checker::new(&mitl::parse(formula)?, Semantics::Weak);
    let words: Vec<Value> = lines.into_iter().map(|mut l| l["word"].take()).collect();
    let mut times = Vec::with_capacity(repeat);
    let mut verdicts = Vec::new();
    for _ in 0..repeat {
        // A copy made before the clock starts: the call takes the values.
        let batch = words.clone();
        let start = Instant::now();
        verdicts = checker.check_all(batch.into_iter().map(Ok), MAX_WORDS)?;
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let names: Vec<&str> = verdicts.iter().map(|v| v.name()).collect();
    println!(
        "{}",
        serde_json::json!({"median_s": times[times.len() / 2], "verdicts": names})
    );
    Ok(())
}
