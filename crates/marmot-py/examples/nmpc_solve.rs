//! The Rust side of the NMPC overhead benchmark (bench/python/nmpc.py,
//! docs/benchmarks.md): the Section 4.4 agent's DFHOCP (4.17) built by
//! [`marmot_py::nmpc::Nmpc`], the object `marmot.Nmpc` wraps, solved cold
//! `--repeat` times, each solve timed around the call; prints one JSON line
//! with the median and the first input, which the Python side compares.
//!
//! Usage: `cargo run -p marmot-py --example nmpc_solve -- [--repeat 2000]`

use std::time::Instant;

use marmot_py::nmpc::{Nmpc, Spec, Weight};

/// The Section 4.4 agent of the tube-nmpc template (its third), with the
/// tightened boxes its run reports: bench/python/nmpc.py builds the same.
fn section_4_4() -> Spec {
    Spec {
        f: vec![
            "(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1".into(),
            "0.25*x1^2 + u2 + 0.1*u2^3".into(),
        ],
        params: Vec::new(),
        horizon: 10,
        dt: 0.1,
        substeps: 1,
        q: Weight::Scalar(0.5),
        r: Weight::Scalar(0.5),
        p: Some(Weight::Scalar(0.5)),
        integral: true,
        u_min: vec![-1.075; 2],
        u_max: vec![1.075; 2],
        x_bounds: Some((vec![-4.7; 2], vec![4.7; 2])),
        target: Some(vec![0.9, -2.8]),
        input_reference: None,
        terminal_scaling: None,
        position: None,
        neighbours: 0,
        solver: Vec::new(),
    }
}

/// The most solves one run times (`--repeat`).
const MAX_REPEAT: usize = 1_000_000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let repeat = match args.iter().position(|a| a == "--repeat") {
        Some(i) => args.get(i + 1).ok_or("--repeat needs a number")?.parse()?,
        None => 2000,
    };
    if repeat == 0 || repeat > MAX_REPEAT {
        return Err(format!("--repeat: between 1 and {MAX_REPEAT}").into());
    }
    let mut nmpc = Nmpc::new(&section_4_4())?;
    let x0 = [-2.9, -4.0];
    let mut times = Vec::with_capacity(repeat);
    let mut first = None;
    for _ in 0..repeat {
        let start = Instant::now();
        let s = nmpc.solve(&x0, None, 0.0, &[])?;
        times.push(start.elapsed().as_secs_f64());
        first.get_or_insert(s);
    }
    times.sort_by(f64::total_cmp);
    let s = first.ok_or("no solve")?;
    println!(
        "{{\"median_s\": {}, \"u0\": [{}, {}], \"iterations\": {}, \"status\": \"{}\"}}",
        times[times.len() / 2],
        s.inputs[0],
        s.inputs[1],
        s.iterations,
        s.status
    );
    Ok(())
}
