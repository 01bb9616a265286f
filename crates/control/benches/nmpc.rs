//! Solve times of the DFHOCP solver on the three benchmark problems of
//! `docs/nmpc.md`, along a receding-horizon run, cold and warm started.
//!
//! (i) agent 1 of Section 4.4 (N = 25); (ii) the 4-state drag vehicle, N = 30,
//! collision constraints with 3 moving neighbours; (iii) the same vehicle
//! with an active connectivity bound to a slower leader. Each problem is run
//! in closed loop (nominal model, the warm solution's first input applied);
//! at every sampling instant the same instance is solved cold
//! (`WarmStart::Cold`), warm (shifted previous solution) and cold without
//! its distance constraints (the yardstick of the iterations), each `REPS`
//! times from the same state, keeping the minimum time. Both inner solvers
//! are run (the measurement behind the default, see docs/nmpc.md). Prints a
//! Markdown table and writes every instance of the default solver (data,
//! costs, times, statuses) as JSON for `bench/nmpc/compare.sh`, which solves
//! the same instances with CasADi/IPOPT.
//!
//! `cargo bench -p control --bench nmpc -- [--out FILE] [--quiet]`: progress
//! lines (inner solver, problem, sampling instants done) on standard error
//! unless `--quiet`.

#[path = "../tests/nmpc/fixtures.rs"]
mod fixtures;

use std::fmt::Write as _;
use std::time::Duration;

use control::nmpc::*;
use dynamics::Model;
use fixtures::*;

const REPS: usize = 3;
const RUN_I: usize = 50;
const RUN_II: usize = 60;
/// The three problems, as the table names them.
const NAMES: [&str; 3] = [
    "(i) Section 4.4 agent, N = 25",
    "(ii) 4 states, N = 30, 3 neighbours",
    "(iii) 4 states, N = 30, connectivity to a leader",
];

/// One solve as recorded.
struct Record {
    cost: f64,
    time: Duration,
    iterations: usize,
    status: SolveStatus,
}

/// One sampling instant of a run.
struct Instance {
    t0: f64,
    x0: Vec<f64>,
    neighbours: Vec<Vec<f64>>,
    cold: Record,
    warm: Record,
    /// The cold solve of the same instance without its distance
    /// constraints (boxes and terminal set kept): the yardstick for
    /// the iterations of cold solves with active distance constraints.
    free: Record,
}

fn timed<M: Model>(cache: &mut Cache, problem: &Problem<'_, M>, start: WarmStart<'_>) -> Record {
    let mut best: Option<(SolveReport, Cache)> = None;
    for _ in 0..REPS {
        let mut trial = cache.clone();
        let report = solve(&mut trial, problem, start);
        if best.as_ref().is_none_or(|(b, _)| report.time < b.time) {
            best = Some((report, trial));
        }
    }
    let (report, solved) = best.expect("REPS > 0");
    *cache = solved;
    Record {
        cost: report.cost,
        time: report.time,
        iterations: report.inner_iterations,
        status: report.status,
    }
}

/// Runs `RUN` instants in closed loop; `neighbours(t0, out)` fills the predictions.
fn run<M: Model>(
    settings: SolverSettings,
    model: &M,
    ocp: &Dfhocp,
    x0: &[f64],
    instants: usize,
    mut predictions: impl FnMut(f64, &mut Vec<Vec<f64>>),
    constraints: impl Fn(&[Vec<f64>]) -> Vec<Neighbour<'_>>,
) -> Vec<Instance> {
    let capacity = 3;
    let mut warm = Cache::new(ocp, capacity, settings);
    let mut x = x0.to_vec();
    let mut preds = Vec::new();
    let mut out = Vec::new();
    progress::expect(Some(instants as u64), "sampling instants");
    for s in 0..instants {
        let t0 = s as f64 * H;
        predictions(t0, &mut preds);
        let neighbours = constraints(&preds);
        let problem = Problem {
            model,
            ocp,
            t0,
            x0: &x,
            neighbours: &neighbours,
        };
        let mut cold_cache = Cache::new(ocp, capacity, settings);
        let cold = timed(&mut cold_cache, &problem, WarmStart::Cold);
        let free = timed(
            &mut Cache::new(ocp, capacity, settings),
            &Problem {
                neighbours: &[],
                ..problem
            },
            WarmStart::Cold,
        );
        let start = if s == 0 {
            WarmStart::Cold
        } else {
            WarmStart::Previous
        };
        let warm_record = timed(&mut warm, &problem, start);
        out.push(Instance {
            t0,
            x0: x.clone(),
            neighbours: preds.clone(),
            cold,
            warm: warm_record,
            free,
        });
        let u0 = warm.inputs()[..ocp.input_dim()].to_vec();
        advance(model, t0, &mut x, &u0);
        warm.shift();
        progress::advance(1);
    }
    out
}

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn summary(name: &str, inner: InnerSolver, runs: &[Instance]) {
    for (label, pick) in [("cold", 0), ("warm", 1)] {
        fn pick_of(i: &Instance, pick: usize) -> &Record {
            if pick == 0 {
                &i.cold
            } else {
                &i.warm
            }
        }
        let rec = |i| pick_of(i, pick);
        let times: Vec<f64> = runs
            .iter()
            .map(|i| rec(i).time.as_secs_f64() * 1e3)
            .collect();
        let iters: Vec<f64> = runs.iter().map(|i| rec(i).iterations as f64).collect();
        let converged = runs
            .iter()
            .filter(|i| rec(i).status == SolveStatus::Converged)
            .count();
        println!(
            "| {name} | {inner:?} | {label} | {} | {converged} | {:.3} | {:.3} | {:.3} | {:.0} | {:.0} |",
            runs.len(),
            quantile(times.clone(), 0.5),
            quantile(times.clone(), 0.95),
            quantile(times, 1.0),
            quantile(iters.clone(), 0.5),
            quantile(iters, 0.95),
        );
    }
    let free: Vec<f64> = runs.iter().map(|i| i.free.iterations as f64).collect();
    let ratios: Vec<f64> = runs
        .iter()
        .map(|i| i.cold.iterations as f64 / i.free.iterations.max(1) as f64)
        .collect();
    println!(
        "| {name} | {inner:?} | cold without distance constraints | {} | | | | | {:.0} | {:.0} |",
        runs.len(),
        quantile(free.clone(), 0.5),
        quantile(free, 0.95),
    );
    println!(
        "|   | | cold iterations / without: median {:.2}, p95 {:.2}, max {:.2} |",
        quantile(ratios.clone(), 0.5),
        quantile(ratios.clone(), 0.95),
        quantile(ratios, 1.0),
    );
}

fn matrix(m: &nalgebra::DMatrix<f64>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            format!(
                "[{}]",
                (0..m.ncols())
                    .map(|j| format!("{:?}", m[(i, j)]))
                    .collect::<Vec<_>>()
                    .join(",")
            )
        })
        .collect();
    format!("[{}]", rows.join(","))
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(",")
    )
}

fn status(s: &SolveStatus) -> String {
    match s {
        SolveStatus::Converged => "converged".into(),
        SolveStatus::MaxIterations => "max_iterations".into(),
        SolveStatus::Infeasible { worst, .. } => format!("infeasible: {worst}"),
        SolveStatus::NotFinite => "not_finite".into(),
    }
}

fn record(r: &Record) -> String {
    format!(
        "{{\"cost\":{:?},\"time_ms\":{:?},\"iterations\":{},\"status\":\"{}\"}}",
        r.cost,
        r.time.as_secs_f64() * 1e3,
        r.iterations,
        status(&r.status)
    )
}

fn problem_json(
    name: &str,
    model: &str,
    ocp: &Dfhocp,
    min_d: Option<f64>,
    max_d: Option<f64>,
    runs: &[Instance],
) -> String {
    let d = ocp.data();
    let sb = d
        .state_bounds
        .as_ref()
        .expect("both problems have a state box");
    let opt = |v: Option<f64>| v.map_or("null".to_string(), |x| format!("{x:?}"));
    let mut s = String::new();
    write!(
        s,
        "{{\"name\":\"{name}\",\"model\":\"{model}\",\"n\":{},\"m\":{},\"steps\":{},\"h\":{:?},\"substeps\":{},\
         \"q\":{},\"r\":{},\"p\":{},\"target\":{},\"input_reference\":{},\"u_lower\":{},\"u_upper\":{},\
         \"x_lower\":{},\"x_upper\":{},\"terminal_level\":{},\"position\":[{}],\"min_distance\":{},\"max_distance\":{},\
         \"tolerance\":{:?},\"instances\":[",
        ocp.state_dim(),
        ocp.input_dim(),
        d.horizon.steps,
        d.horizon.step,
        d.horizon.substeps,
        matrix(&d.q),
        matrix(&d.r),
        matrix(&d.p),
        list(&d.target),
        list(&d.input_reference),
        list(&d.input_bounds.lower),
        list(&d.input_bounds.upper),
        list(&sb.lower),
        list(&sb.upper),
        opt(d.terminal_level),
        d.position.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(","),
        opt(min_d),
        opt(max_d),
        SolverSettings::default().tolerance,
    )
    .expect("write to string");
    let items: Vec<String> = runs
        .iter()
        .map(|i| {
            format!(
                "{{\"t0\":{:?},\"x0\":{},\"neighbours\":[{}],\"cold\":{},\"warm\":{},\"free\":{}}}",
                i.t0,
                list(&i.x0),
                i.neighbours
                    .iter()
                    .map(|n| list(n))
                    .collect::<Vec<_>>()
                    .join(","),
                record(&i.cold),
                record(&i.warm),
                record(&i.free)
            )
        })
        .collect();
    s.push_str(&items.join(","));
    s.push_str("]}");
    s
}

/// The benchmark runs with the given solver settings: (i), (ii) and, if
/// `leader`, (iii).
fn runs(
    settings: SolverSettings,
    agent: &Dfhocp,
    vehicle: &Dfhocp,
    leader: bool,
) -> Vec<Vec<Instance>> {
    let stage = |k: usize| progress::stage(&format!("{:?}, {}", settings.inner_solver, NAMES[k]));
    stage(0);
    let runs_i = run(
        settings,
        &Agent44,
        agent,
        &X0[0],
        RUN_I,
        |t0, preds| {
            preds.resize(1, Vec::new());
            agent2_prediction(t0, AGENT_STEPS, &mut preds[0]);
        },
        |preds| vec![agent_neighbour(&preds[0])],
    );
    stage(1);
    let runs_ii = run(
        settings,
        &VEHICLE,
        vehicle,
        &VEHICLE_X0,
        RUN_II,
        |t0, preds| {
            let mut three: [Vec<f64>; 3] = Default::default();
            vehicle_predictions(t0, VEHICLE_STEPS, &mut three);
            *preds = three.to_vec();
        },
        |preds| {
            preds
                .iter()
                .map(|p| Neighbour {
                    positions: p,
                    min_distance: Some(COLLISION),
                    max_distance: None,
                })
                .collect()
        },
    );
    if !leader {
        return vec![runs_i, runs_ii];
    }
    stage(2);
    let runs_iii = run(
        settings,
        &VEHICLE,
        vehicle,
        &VEHICLE_X0,
        RUN_II,
        |t0, preds| {
            preds.resize(1, Vec::new());
            leader_prediction(t0, VEHICLE_STEPS, &mut preds[0]);
        },
        |preds| vec![leader_neighbour(&preds[0])],
    );
    vec![runs_i, runs_ii, runs_iii]
}

fn main() {
    let args = progress::BenchArgs::from_env();
    let _progress = args.printer("bench nmpc");
    let out = args
        .rest
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.rest.get(i + 1))
        .cloned();
    let agent = agent_ocp(AGENT_STEPS);
    let vehicle = vehicle_ocp(VEHICLE_STEPS);
    println!("| problem | inner solver | start | solves | converged | median ms | p95 ms | max ms | median inner iterations | p95 inner iterations |");
    println!("|---|---|---|---:|---:|---:|---:|---:|---:|---:|");
    let mut default_runs = None;
    for inner in [InnerSolver::ProjectedGaussNewton, InnerSolver::Panoc] {
        let settings = SolverSettings {
            inner_solver: inner,
            ..SolverSettings::default()
        };
        // PANOC runs (i) and (ii), the measurement behind the default; on
        // (iii) it exhausts its budget (docs/nmpc.md).
        let all = runs(settings, &agent, &vehicle, inner != InnerSolver::Panoc);
        for (name, runs) in NAMES.iter().zip(&all) {
            summary(name, inner, runs);
        }
        if settings.inner_solver == SolverSettings::default().inner_solver {
            default_runs = Some(all);
        }
    }
    let Some([runs_i, runs_ii, runs_iii]) =
        default_runs.and_then(|all| <[_; 3]>::try_from(all).ok())
    else {
        unreachable!("the default inner solver runs all three problems")
    };
    if let Some(path) = out {
        let json = format!(
            "{{\"problems\":[{},{},{}]}}",
            problem_json(
                "agent44",
                "agent44",
                &agent,
                None,
                Some(SENSING - 2.0 * TUBE),
                &runs_i
            ),
            problem_json(
                "vehicle",
                "drag_vehicle",
                &vehicle,
                Some(COLLISION),
                None,
                &runs_ii
            ),
            problem_json(
                "vehicle_leader",
                "drag_vehicle",
                &vehicle,
                None,
                Some(CONNECTIVITY),
                &runs_iii
            )
        );
        if let Some(dir) = std::path::Path::new(&path).parent() {
            std::fs::create_dir_all(dir).expect("create output directory");
        }
        std::fs::write(&path, json).expect("write bench output");
        println!("\ninstances written to {path}");
    }
}
