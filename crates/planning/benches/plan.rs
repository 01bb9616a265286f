//! Cost of cooperative planning (Chapter 5) on grid worlds: translation of
//! the task formulas, the local Büchi WTS of one agent (Def. 5.4), and the
//! global Büchi WTS of 2 to 6 agents (Defs. 5.6, 5.8) with the optimal lasso
//! search, through [`planning::solve`].
//!
//! `cargo bench -p planning --bench plan` runs the criterion groups (whole
//! `solve` calls, and `translate` alone). With `PLAN_TABLE=1` the binary
//! instead solves every case of the tables (larger ones included) and prints
//! the sizes and per-phase times of [`planning::Stats`], the best of
//! `PLAN_REPS` runs (default 3); `PLAN_GROUP=translate|local|global` to one
//! table and `PLAN_CASE=<name>` to one case,
//! for measuring its peak RSS with `/usr/bin/time -f %M`; `-- --quiet` for
//! no progress lines on standard error (criterion reads it too). The results are in
//! `docs/benchmarks.md` ("Planning (Chapter 5)").

#![allow(missing_docs)]

mod fixtures;

use std::time::{Duration, Instant};

use criterion::{black_box, BenchmarkId, Criterion, Throughput};
use fixtures::{agent_task, all_meet, formula_of, meet_window, recharge, safe, single, Grid};
use mitl::tba::translate;
use mitl::Semantics;
use planning::{solve, Options, Outcome, Problem, Progress, Stats};

/// One planning problem of the tables.
struct Case {
    /// Unique name (for `PLAN_CASE`).
    name: String,
    /// The problem.
    problem: Problem,
    /// Whether criterion times it too (small enough for 10 samples).
    timed: bool,
}

/// Formula families for the translation: `(name, formula)`.
fn formulas() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for t in [5, 10, 20, 40, 80] {
        out.push((format!("recharge T={t}"), recharge(1, t)));
    }
    out.push(("safe".into(), safe(1)));
    for (a, b) in [(2, 5), (10, 25), (40, 100)] {
        out.push((format!("meet [{a},{b}]"), meet_window(1, a, b)));
    }
    out.push(("task T=12".into(), agent_task(1, 12)));
    out.push((
        "task T=12 && meet [10,25]".into(),
        format!("{} && {}", agent_task(1, 12), meet_window(1, 10, 25)),
    ));
    for k in 1..=3 {
        let parts: Vec<String> = (1..=k).map(|j| recharge(j, 10)).collect();
        out.push((format!("{k} x recharge T=10"), parts.join(" && ")));
    }
    for n in [2, 4, 6] {
        out.push((
            format!("team G F meet n={n}"),
            format!("G F {}", all_meet(n)),
        ));
        out.push((
            format!("team G F[0,20] meet n={n}"),
            format!("G F[0,20] {}", all_meet(n)),
        ));
    }
    out
}

/// One agent alone, four families: square grids with the recharge period
/// growing with the side (the reachable part grows with both), and 300 x 300
/// with period 20; a 20 x 20 grid with growing periods (the clock's range
/// grows); the untimed task `G F meet1 && G !obs1` on large grids (up to
/// 90,000 regions); and `G F[0,100005] g` on a ring of 100,000 states (one
/// long cycle).
fn local_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (side, timed) in [
        (5, true),
        (10, false),
        (15, false),
        (20, false),
        (25, false),
    ] {
        let t = 2 * side as u64;
        out.push(Case {
            name: format!("local {side}x{side} T={t}"),
            problem: single(Grid::new(side, side), &agent_task(1, t)),
            timed,
        });
    }
    for t in [5, 10, 20] {
        out.push(Case {
            name: format!("local 20x20 T={t}"),
            problem: single(Grid::new(20, 20), &agent_task(1, t)),
            timed: false,
        });
    }
    for (side, timed) in [
        (10, true),
        (30, true),
        (60, false),
        (100, false),
        (300, false),
    ] {
        out.push(Case {
            name: format!("local {side}x{side} untimed"),
            problem: single(Grid::new(side, side), &format!("G F meet1 && {}", safe(1))),
            timed,
        });
    }
    out.push(Case {
        name: "local 300x300 T=20".into(),
        problem: single(Grid::new(300, 300), &agent_task(1, 20)),
        timed: false,
    });
    out.push(Case {
        name: "ring 100000 T=100005".into(),
        problem: fixtures::ring(100_000, 100_005),
        timed: false,
    });
    out
}

/// `n` agents on one grid size, each recharging every `t` and avoiding
/// obstacles, meeting in the centre infinitely often (`G F (meet1 && ...)`),
/// or without a team task. `2x2 T=4 n=7 no team` (over 500,000 global
/// states) is large enough to measure the exploration rate.
fn global_cases() -> Vec<Case> {
    let mut out = Vec::new();
    let mut case = |rows, cols, t, n, team: bool| {
        let task = format!("G F {}", all_meet(n));
        let label = if team { "meet" } else { "no team" };
        out.push(Case {
            name: format!("global {rows}x{cols} T={t} n={n} {label}"),
            problem: fixtures::team_problem(
                Grid::new(rows, cols),
                n,
                t,
                team.then_some(task.as_str()),
            ),
            timed: n <= 3 && rows * cols <= 6,
        });
    };
    for n in 2..=4 {
        case(2, 2, 4, n, true);
    }
    for n in 2..=4 {
        case(2, 3, 6, n, true);
    }
    for n in 2..=7 {
        case(2, 2, 4, n, false);
    }
    for n in 2..=3 {
        case(3, 3, 8, n, false);
    }
    out
}

/// The progress reports of each product: the largest count (for the cases
/// that stop at the limit) and the exploration rate between the first and
/// the last report (reports come every 65,536 states, so this rate excludes
/// the liveness check and the quotient that the phase timings include).
#[derive(Default)]
struct Reports(Vec<Report>);

struct Report {
    product: String,
    first: (Instant, usize),
    last: (Instant, usize),
}

impl Report {
    /// States per second between the first and the last report.
    fn rate(&self) -> Option<f64> {
        let secs = (self.last.0 - self.first.0).as_secs_f64();
        (self.last.1 > self.first.1 && secs > 0.0)
            .then(|| (self.last.1 - self.first.1) as f64 / secs)
    }
}

impl Progress for Reports {
    fn explored(&mut self, product: &str, states: usize) {
        let now = (Instant::now(), states);
        match self.0.iter_mut().find(|r| r.product == product) {
            Some(r) => r.last = now,
            None => self.0.push(Report {
                product: product.to_string(),
                first: now,
                last: now,
            }),
        }
    }
}

impl Reports {
    /// The best exploration rate of the local products and of the global one.
    fn rates(&self) -> (Option<f64>, Option<f64>) {
        let best = |global: bool| {
            self.0
                .iter()
                .filter(|r| r.product.starts_with("global") == global)
                .filter_map(Report::rate)
                .reduce(f64::max)
        };
        (best(false), best(true))
    }
}

fn options() -> Options {
    Options::default()
}

fn stats(outcome: &Outcome) -> &Stats {
    match outcome {
        Outcome::Satisfiable(_, s) | Outcome::Unsatisfiable(_, s) => s,
    }
}

fn verdict(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Satisfiable(plan, _) => format!("sat {}+{}", plan.prefix, plan.cycle),
        Outcome::Unsatisfiable(..) => "unsat".into(),
    }
}

fn bench_translate(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan/translate");
    for (name, src) in formulas() {
        let f = formula_of(&src);
        let clock = std::time::Instant::now();
        // Criterion times the ones that take well under a second.
        if translate(&f, Semantics::Weak).is_err() || clock.elapsed() > Duration::from_millis(100) {
            continue;
        }
        group.bench_function(BenchmarkId::from_parameter(&name), |b| {
            b.iter(|| translate(black_box(&f), Semantics::Weak).expect("translates"))
        });
    }
    group.finish();
}

fn bench_solve(c: &mut Criterion, group: &str, cases: Vec<Case>) {
    let mut group = c.benchmark_group(group);
    for case in cases.into_iter().filter(|c| c.timed) {
        let outcome = solve(&case.problem, &options(), &mut ()).expect("within the limits");
        let s = stats(&outcome);
        let states = s.local_products.iter().map(|p| p.states).sum::<usize>()
            + s.global_product.map_or(0, |g| g.states);
        group.throughput(Throughput::Elements(states as u64));
        group.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| solve(black_box(&case.problem), &options(), &mut ()).expect("solves"))
        });
    }
    group.finish();
}

/// What the table shows of one case: the best of `reps` runs of each phase
/// and of each exploration rate, with the sizes and verdict of the first.
struct Measured {
    stats: Stats,
    verdict: String,
    rates: (Option<f64>, Option<f64>),
}

fn measure(problem: &Problem, reps: usize) -> Result<Measured, String> {
    let mut best: Option<Measured> = None;
    let max = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    };
    for _ in 0..reps {
        let mut seen = Reports::default();
        let outcome = solve(problem, &options(), &mut seen).map_err(|e| {
            let reached: Vec<String> = seen
                .0
                .iter()
                .map(|r| format!("{}: {}", r.product, r.last.1))
                .collect();
            if reached.is_empty() {
                e.to_string()
            } else {
                format!("{e} [last progress report: {}]", reached.join(", "))
            }
        })?;
        let (s, rates) = (stats(&outcome).clone(), seen.rates());
        best = Some(match best {
            None => Measured {
                stats: s,
                verdict: verdict(&outcome),
                rates,
            },
            Some(mut b) => {
                let (t, n) = (&mut b.stats.timings, s.timings);
                t.translate = t.translate.min(n.translate);
                t.local = t.local.min(n.local);
                t.global = t.global.min(n.global);
                t.search = t.search.min(n.search);
                t.recheck = t.recheck.min(n.recheck);
                b.rates = (max(b.rates.0, rates.0), max(b.rates.1, rates.1));
                b
            }
        });
    }
    best.ok_or_else(|| "no run".into())
}

/// A rate in millions of states per second (`-` below two progress reports).
fn mega(rate: Option<f64>) -> String {
    rate.map_or("-".into(), |r| format!("{:.2}", r / 1e6))
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Microseconds per state (`-` without states).
fn per_state(d: Duration, states: usize) -> String {
    if states == 0 {
        "-".into()
    } else {
        format!("{:.2}", d.as_secs_f64() * 1e6 / states as f64)
    }
}

fn print_translations(only: Option<&str>) {
    println!("| formula | locations | edges | clocks | sets | translate (µs) |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (name, src) in formulas() {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        progress::stage(&format!("translating {name}"));
        let f = formula_of(&src);
        let mut best = Duration::MAX;
        let (mut tba, mut runs) = (None, 0);
        // Repeated only while cheap: the largest take seconds.
        while tba.is_none() || best < Duration::from_millis(100) && runs < 5 {
            let clock = std::time::Instant::now();
            let t = translate(&f, Semantics::Weak);
            best = best.min(clock.elapsed());
            tba = Some(t);
            runs += 1;
        }
        let tba = match tba.expect("translated") {
            Ok(tba) => tba,
            Err(e) => {
                println!("| `{src}` | {e} (after {:.0} ms) | | | | |", ms(best));
                continue;
            }
        };
        println!(
            "| `{src}` | {} | {} | {} | {} | {:.0} |",
            tba.locations().len(),
            tba.edges().len(),
            tba.clocks().len(),
            tba.acceptance().len(),
            best.as_secs_f64() * 1e6
        );
    }
}

fn print_cases(cases: Vec<Case>, only: Option<&str>, reps: usize) {
    println!(
        "| case | local states | local trans | live | reduced | local (ms) | local µs/state | \
         local explore (M states/s) | global states | global trans | reduced | global (ms) | \
         global µs/state | global explore (M states/s) | search expanded | search (ms) | \
         recheck (ms) | result |"
    );
    println!(
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for case in cases {
        if only.is_some_and(|o| o != case.name) {
            continue;
        }
        progress::stage(&format!("planning {}", case.name));
        match measure(&case.problem, reps) {
            Err(e) => println!("| {} | {e} |", case.name),
            Ok(m) => {
                let s = &m.stats;
                let sum = |f: fn(&planning::ProductStats) -> usize| {
                    s.local_products.iter().map(f).sum::<usize>()
                };
                let (ls, lt) = (sum(|p| p.states), sum(|p| p.transitions));
                let g = s.global_product.unwrap_or_default();
                let t = s.timings;
                println!(
                    "| {} | {ls} | {lt} | {} | {} | {:.1} | {} | {} | {} | {} | {} | {:.1} | {} | {} | {} | {:.1} | {:.1} | {} |",
                    case.name,
                    sum(|p| p.live),
                    sum(|p| p.reduced),
                    ms(t.local),
                    per_state(t.local, ls),
                    mega(m.rates.0),
                    g.states,
                    g.transitions,
                    g.reduced,
                    ms(t.global),
                    per_state(t.global, g.states),
                    mega(m.rates.1),
                    s.search_expanded,
                    ms(t.search),
                    ms(t.recheck),
                    m.verdict,
                );
            }
        }
    }
}

fn tables() {
    let only = std::env::var("PLAN_CASE").ok();
    let reps = std::env::var("PLAN_REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(3);
    let only = only.as_deref();
    let group = std::env::var("PLAN_GROUP").ok();
    let wanted = |g: &str| group.as_deref().is_none_or(|w| w == g);
    if wanted("translate") {
        println!("### Translation\n");
        print_translations(only);
    }
    if wanted("local") {
        println!("\n### Local Büchi WTS (one agent)\n");
        print_cases(local_cases(), only, reps);
    }
    if wanted("global") {
        println!("\n### Global Büchi WTS and search\n");
        print_cases(global_cases(), only, reps);
    }
}

fn main() {
    if std::env::var_os("PLAN_TABLE").is_some() {
        let _progress = progress::BenchArgs::from_env().printer("bench plan");
        tables();
        return;
    }
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    bench_translate(&mut c);
    bench_solve(&mut c, "plan/local", local_cases());
    bench_solve(&mut c, "plan/global", global_cases());
    c.final_summary();
}
