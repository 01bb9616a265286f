//! The online DFHOCP solves of the Section 7.4 execution (three Nexus
//! robots, `navigation::nexus`), measured: the transition tables
//! (Algorithm 2), the plans (Section 7.3.3) and Algorithm 3 as in
//! `marmot run scenarios/thesis/ch7-nexus.toml`, with the real-time
//! solver ([`navigation::execution::real_time_solver`]). Prints, for every
//! execution Algorithm 3 ran, the solve-time median, p99 and maximum, the
//! largest inner-iteration count and the fallbacks, and each fallback's
//! robot, period and status.
//!
//! `cargo bench -p navigation --bench online` (harness = false: one run,
//! not a statistical benchmark; solve times are wall clock, so measure on
//! a quiet machine, or count instructions with callgrind). Progress lines
//! on standard error; `-- --quiet` for none.

use std::time::Instant;

use control::decentralized::InProcess;
use mitl::{Semantics, Time};
use navigation::pipeline::{run, PipelineSettings};
use navigation::{execute, nexus, transition_tables, Execution, ExecutionSettings, Route};
use navigation::{RobotId, TransitionSettings};

/// The tasks of Section 7.4, as printed.
const FORMULAS: [&str; 3] = [
    "G[0,120] !obs && F[10,25] mission13 && F[30,45] mission11",
    "G[0,120] !obs && F[25,45] mission22 && F[50,80] mission24",
    "G[0,120] !obs && F[30,45] mission33 && F[60,75] mission32",
];

fn report(label: &str, exec: &Execution) {
    let mut ms: Vec<f64> = exec
        .robots
        .iter()
        .flat_map(|r| r.solves.iter().map(|s| s.time.as_secs_f64() * 1e3))
        .collect();
    ms.sort_by(f64::total_cmp);
    let at = |q: f64| ms[((ms.len() as f64 - 1.0) * q).round() as usize];
    let solves = || exec.robots.iter().flat_map(|r| r.solves.iter());
    let fallbacks = solves().filter(|s| s.fallback()).count();
    let iterations = solves().map(|s| s.iterations).max().unwrap_or(0);
    println!(
        "{label}: {} solves, median {:.3} ms, p99 {:.3} ms, max {:.3} ms, \
         max {iterations} inner iterations, {fallbacks} fallback(s)",
        ms.len(),
        at(0.5),
        at(0.99),
        ms[ms.len() - 1],
    );
    for (i, r) in exec.robots.iter().enumerate() {
        for s in r.solves.iter().filter(|s| s.fallback()) {
            let leg = r
                .legs
                .iter()
                .find(|l| l.start <= s.period && l.arrival.is_none_or(|a| s.period < a));
            let leg = leg.map_or(String::from("-"), |l| {
                format!("{} -> {} from period {}", l.from, l.to, l.start)
            });
            println!(
                "  fallback: robot {} period {} ({} neighbours, leg {leg}): {:?}, \
                 violation {:.2e} at {:?}",
                RobotId(i).0 + 1,
                s.period,
                s.neighbours,
                s.status,
                s.violation.max,
                s.violation.worst
            );
        }
    }
    let mut slowest: Vec<(usize, &navigation::SolveStat)> = exec
        .robots
        .iter()
        .enumerate()
        .flat_map(|(i, r)| r.solves.iter().map(move |s| (i, s)))
        .collect();
    slowest.sort_by_key(|(_, s)| std::cmp::Reverse(s.time));
    for (i, s) in slowest.iter().take(if verbose() { 8 } else { 0 }) {
        println!(
            "  slow: robot {} period {}: {:.3} ms, {} inner, {:?}, status {:?}",
            i + 1,
            s.period,
            s.time.as_secs_f64() * 1e3,
            s.iterations,
            s.work,
            s.status
        );
    }
    let most = |f: fn(&control::nmpc::SolveWork) -> usize| {
        exec.robots
            .iter()
            .flat_map(|r| r.solves.iter().map(|s| f(&s.work)))
            .max()
            .unwrap_or(0)
    };
    println!(
        "  most work in one solve: {} simulations, {} with Jacobians, {} Riccati recursions",
        most(|w| w.simulations),
        most(|w| w.jacobian_simulations),
        most(|w| w.riccati_recursions)
    );
}

/// [`nexus::online_solver`], with `ONLINE_INNER`, `ONLINE_OUTER`,
/// `ONLINE_PASSES`, `ONLINE_BACKTRACKS` overriding its budget (to compare
/// budgets without rebuilding).
fn solver() -> control::nmpc::SolverSettings {
    let mut s = nexus::online_solver();
    let var = |name: &str| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
    };
    if let Some(v) = var("ONLINE_INNER") {
        s.max_inner_iterations = v;
    }
    if let Some(v) = var("ONLINE_OUTER") {
        s.max_outer_iterations = v;
    }
    if let Some(v) = var("ONLINE_PASSES") {
        s.model_passes = v;
    }
    if let Some(v) = var("ONLINE_BACKTRACKS") {
        s.max_backtracks = v;
    }
    s
}

/// `ONLINE_CSV=path`: every solve of the final execution as
/// `robot,period,ms,inner,simulations,jacobian_simulations,riccati_recursions`.
fn write_csv(exec: &Execution) {
    let Some(path) = std::env::var_os("ONLINE_CSV") else {
        return;
    };
    let mut out =
        String::from("robot,period,ms,inner,simulations,jacobian_simulations,riccati_recursions\n");
    for (i, r) in exec.robots.iter().enumerate() {
        for s in &r.solves {
            out += &format!(
                "{},{},{},{},{},{},{}\n",
                i + 1,
                s.period,
                s.time.as_secs_f64() * 1e3,
                s.iterations,
                s.work.simulations,
                s.work.jacobian_simulations,
                s.work.riccati_recursions
            );
        }
    }
    std::fs::write(path, out).expect("ONLINE_CSV is writable");
}

/// `ONLINE_VERBOSE=1`: the slowest solves too.
fn verbose() -> bool {
    std::env::var_os("ONLINE_VERBOSE").is_some()
}

fn main() {
    let formulas: Vec<mitl::Formula> = FORMULAS
        .iter()
        .map(|f| mitl::parse::parse(f).expect("the Section 7.4 tasks parse"))
        .collect();
    let team = nexus::team(formulas.clone());
    let transitions = TransitionSettings {
        roi_reach: Some(nexus::REACH),
        max_periods: 1500,
        ..TransitionSettings::default()
    };
    let _progress = progress::BenchArgs::from_env().printer("bench online");
    progress::stage("transition times (Algorithm 2)");
    let tables = transition_tables(&team, &transitions).expect("tables");
    let h = Time::from_fraction(1, 10).expect("h");
    let refs: Vec<&mitl::Formula> = formulas.iter().collect();
    let mut round = 0;
    let executor = |routes: &[Route]| {
        let periods = navigation::duration::execution_periods(routes, &refs, h, 0.25, 36_000)?;
        let settings = ExecutionSettings {
            roi_reach: Some(nexus::REACH),
            solver: Some(solver()),
            ..ExecutionSettings::new(periods as usize)
        };
        progress::stage(&format!("execution {} (Algorithm 3)", round + 1));
        let begun = Instant::now();
        let exec = execute(&team, routes, &mut InProcess::new(3), &settings)?;
        round += 1;
        report(
            &format!(
                "execution {round} ({periods} periods, {:.2} s)",
                begun.elapsed().as_secs_f64()
            ),
            &exec,
        );
        Ok(exec)
    };
    let settings = PipelineSettings {
        semantics: Semantics::Weak,
        ..PipelineSettings::default()
    };
    let outcome = run(&team, tables, executor, &settings).expect("the flow runs");
    report("final execution", outcome.execution());
    write_csv(outcome.execution());
    println!(
        "checks: {}",
        if outcome.passed() {
            "all passed"
        } else {
            "FAILED"
        }
    );
    for f in &outcome.verification.failures {
        println!("  {f}");
    }
}
