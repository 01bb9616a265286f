//! The deployment scale study (issue 13, `docs/benchmarks.md`): `marmot
//! deploy` of tube-NMPC teams of N robots, one `marmot agent` process per
//! robot over Zenoh on loopback, and the table of what the agents stamped
//! (`docs/runtime.md`, stamps): per sampling period the round of the
//! sequential priority procedure (Section 4.3.2), the latency of the
//! predictions, and the bytes per robot per second against the bandwidth
//! estimate of Remark 7.4.
//!
//! ```sh
//! cargo bench --profile dev -p marmot --bench deploy_scale          # N = 3, 10, 50
//! cargo bench --profile dev -p marmot --bench deploy_scale -- 20 30 # other sizes
//! ```
//!
//! Progress lines (the deployment or peer run under way) on standard error;
//! `-- --quiet` for none.
//!
//! The teams: single integrators `ẋ = u` with the disturbance
//! `[0.05 cos t, 0.05 sin t]`, on a square grid of spacing 2, labelled
//! (prioritised) row by row and, a second time, by a 4-colouring of the
//! grid (`Order`), each target the start moved by (1, 0.5): the formation
//! translates, no paths cross, neighbours (sensing radius 3: the 8 around)
//! stay in range, collisions avoided with bodies of radius 0.4;
//! `h = 0.1 s`, `N = 10`, 3 s. Every process is started by `marmot deploy`
//! and killed by it at the latest after `TIMEOUT_S`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// The sampling period `h`, seconds.
const STEP: f64 = 0.1;
/// The horizon `N` (`T = N h`).
const HORIZON: usize = 10;
/// The simulated time, seconds.
const DURATION: f64 = 3.0;
/// Grid spacing and sensing radius.
const SPACING: f64 = 2.0;
const SENSING: f64 = 3.0;
/// The state's numbers (Remark 7.4 counts 12 of 4 bytes; here 2).
const STATE_DIM: usize = 2;
/// The deployment's time limit, seconds (`marmot deploy --timeout-s`).
const TIMEOUT_S: u32 = 900;
/// The periods left out of the round statistics: 0 and 1 wait for every
/// robot's cold first solve (the start, see `PeerSettings::wait_for`).
const WARM_UP: usize = 2;

/// The priority (label) order of the grid's robots.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Order {
    /// Row by row: each robot reads its left and upper neighbours of the
    /// same period, so the chain grows with the grid.
    Rows,
    /// By the colour `(column mod 2) + 2 (row mod 2)` of a 4-colouring of
    /// the neighbour graph (the 8 around), then row by row: robots of one
    /// colour never sense each other, so the chain is at most 4.
    Colours,
}

impl Order {
    fn name(self) -> &'static str {
        match self {
            Order::Rows => "rows",
            Order::Colours => "colours",
        }
    }
}

/// A generated team: its start positions in priority order, and that order.
struct Team {
    starts: Vec<(f64, f64)>,
    order: Order,
}

/// The start positions of a grid of `n` robots, in priority order.
fn grid(n: usize, order: Order) -> Vec<(f64, f64)> {
    let width = (n as f64).sqrt().ceil() as usize;
    let rows = n.div_ceil(width);
    let mut cells: Vec<(usize, usize)> = (0..n).map(|i| (i % width, i / width)).collect();
    if order == Order::Colours {
        cells.sort_by_key(|&(c, r)| (c % 2 + 2 * (r % 2), r, c));
    }
    let centre = |k: usize, count: usize| (k as f64 - (count - 1) as f64 / 2.0) * SPACING;
    cells
        .into_iter()
        .map(|(c, r)| (centre(c, width), centre(r, rows)))
        .collect()
}

/// The scenario of the robots starting at `starts`.
fn scenario(starts: &[(f64, f64)]) -> String {
    let n = starts.len();
    let half = (n as f64).sqrt().ceil() * SPACING / 2.0 + 3.0;
    let mut s = format!(
        "kind = \"tube-nmpc\"\nname = \"deployment scale, {n} robots\"\n\
         [simulation]\nsampling = {STEP}\nduration = {DURATION}\nhorizon = {HORIZON}\noutputs_per_period = 2\n\
         [model]\nf = [\"u1\", \"u2\"]\nw = [\"0.05*cos(t)\", \"0.05*sin(t)\"]\n\
         [sets]\nstate = {{ lower = [{lo}, {lo}], upper = [{half}, {half}] }}\n\
         input = {{ lower = [-1.0, -1.0], upper = [1.0, 1.0] }}\n\
         [tube]\ndisturbance_bound = 0.05\ngain = 1.0\n\
         [weights]\nq = 0.5\nr = 0.5\np = 0.5\n\
         [team]\nsensing = {SENSING}\nbody_radius = 0.4\ncollision = true\n",
        lo = -half
    );
    for (x, y) in starts {
        s.push_str(&format!(
            "[[agents]]\ninitial = [{x}, {y}]\ntarget = [{}, {}]\n",
            x + 1.0,
            y + 0.5
        ));
    }
    s
}

/// Whether robots `i` and `j` sense each other at `t = 0`.
fn senses(starts: &[(f64, f64)], i: usize, j: usize) -> bool {
    let ((xi, yi), (xj, yj)) = (starts[i], starts[j]);
    i != j && (xi - xj).hypot(yi - yj) < SENSING
}

/// `|N_i|`: the robots within the sensing radius of robot `i` at `t = 0`.
fn neighbour_count(starts: &[(f64, f64)], i: usize) -> usize {
    (0..starts.len()).filter(|&j| senses(starts, i, j)).count()
}

/// The longest chain of the sequential procedure at a period: robots that
/// must solve one after the other, each reading the previous one's
/// trajectory of the same period (a higher-priority neighbour, Section
/// 4.3.2).
fn chain(starts: &[(f64, f64)]) -> usize {
    let mut depth = vec![1; starts.len()];
    for i in 0..starts.len() {
        for j in (0..i).filter(|&j| senses(starts, i, j)) {
            depth[i] = depth[i].max(depth[j] + 1);
        }
    }
    depth.into_iter().max().unwrap_or(0)
}

/// Remark 7.4's downstream bandwidth, bytes per second: the state's
/// numbers of 4 bytes × `|N_i|` × `T / h` × `f`.
fn thesis_bandwidth(neighbours: usize) -> f64 {
    (STATE_DIM * 4 * neighbours * HORIZON) as f64 / STEP
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn u64_of(v: &Value, key: &str) -> u64 {
    v[key]
        .as_u64()
        .unwrap_or_else(|| panic!("`{key}` missing in {v}"))
}

/// The `q` quantile (nearest rank) of `v`, sorted here.
fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len().max(1));
    v.get(rank - 1).copied().unwrap_or(f64::NAN)
}

/// One deployment's figures.
struct Row {
    robots: usize,
    order: Order,
    chain: usize,
    periods: usize,
    round_median_ms: f64,
    round_max_ms: f64,
    interval_median_ms: f64,
    latency_median_ms: f64,
    latency_p99_ms: f64,
    solve_median_ms: f64,
    down_bps: f64,
    up_bps: f64,
    thesis_bps: f64,
    late: usize,
    wall_s: f64,
    /// The in-process run's wall time per period.
    in_process_ms: f64,
}

/// Deploys `n` robots in `dir` and reads the agents' stamps back.
fn measure(n: usize, order: Order, dir: &Path) -> Row {
    progress::stage(&format!(
        "marmot deploy, {n} robots, {} order",
        order.name()
    ));
    let starts = grid(n, order);
    let file = dir.join(format!("scale-{n}-{}.toml", order.name()));
    std::fs::write(&file, scenario(&starts)).expect("scenario written");
    let out = dir.join(format!("deploy-{n}-{}", order.name()));
    let _ = std::fs::remove_dir_all(&out);
    let started = std::time::Instant::now();
    let run = Command::new(env!("CARGO_BIN_EXE_marmot"))
        .arg("deploy")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--timeout-s", &TIMEOUT_S.to_string()])
        .args(["--deadline-ms", "60000", "--format", "json"])
        .output()
        .expect("marmot deploy starts");
    let wall_s = started.elapsed().as_secs_f64();
    assert!(
        run.status.success(),
        "deploy of {n} robots failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(
        summary["passed"], true,
        "the deployed run of {n} robots failed its checks"
    );
    let parts: Vec<Value> = (1..=n)
        .map(|l| read_json(&out.join(format!("agents/robot-{l}.json"))))
        .collect();
    progress::stage(&format!("marmot run (the peer), {n} robots"));
    let peer = in_process_ms(&file);
    figures(Team { starts, order }, &parts, wall_s, peer)
}

/// The peer run: the same team in one process (`marmot run`, over
/// `InProcess`), its closed loop's wall time in milliseconds.
fn in_process_ms(file: &Path) -> f64 {
    let run = Command::new(env!("CARGO_BIN_EXE_marmot"))
        .arg("run")
        .arg(file)
        .args(["--format", "json"])
        .output()
        .expect("marmot run starts");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: Value = serde_json::from_slice(&run.stdout).expect("a JSON summary");
    assert_eq!(
        summary["passed"], true,
        "the in-process run failed its checks"
    );
    summary["wall_time_s"].as_f64().expect("wall_time_s") * 1e3
}

/// Per robot, its rounds as (period → (ready, published)) in nanoseconds.
fn rounds(part: &Value) -> Vec<(usize, u64, u64, u64)> {
    part["timing"]["rounds"]
        .as_array()
        .expect("timing.rounds")
        .iter()
        .map(|r| {
            (
                u64_of(r, "period") as usize,
                u64_of(r, "ready_ns"),
                u64_of(r, "published_ns"),
                u64_of(r, "bytes"),
            )
        })
        .collect()
}

/// The row of `n` robots from the agents' trace files; `in_process_ms`:
/// the in-process run's closed loop.
fn figures(team: Team, parts: &[Value], wall_s: f64, in_process_ms: f64) -> Row {
    let (starts, n) = (&team.starts, team.starts.len());
    let stamps: Vec<Vec<(usize, u64, u64, u64)>> = parts.iter().map(rounds).collect();
    let periods = stamps[0].len();
    let ms = |ns: u64| ns as f64 / 1e6;
    let (mut round, mut interval) = (Vec::new(), Vec::new());
    let mut last_end = None;
    for k in 0..periods {
        let start = stamps.iter().map(|s| s[k].1).min().expect("robots");
        let end = stamps.iter().map(|s| s[k].2).max().expect("robots");
        assert!(stamps.iter().all(|s| s[k].0 == k), "period {k} missing");
        if k >= WARM_UP {
            round.push(ms(end.saturating_sub(start)));
            if let Some(prev) = last_end {
                interval.push(ms(end.saturating_sub(prev)));
            }
        }
        last_end = Some(end);
    }
    let mut latency = Vec::new();
    let (mut down, mut up, mut thesis) = (0.0, 0.0, 0.0);
    let seconds = periods as f64 * STEP;
    for (i, part) in parts.iter().enumerate() {
        let receipts = part["timing"]["receipts"].as_array().expect("receipts");
        let mut bytes = 0;
        for r in receipts {
            let (j, k) = (u64_of(r, "from") as usize, u64_of(r, "period") as usize);
            latency.push(ms(u64_of(r, "received_ns").saturating_sub(stamps[j][k].2)));
            bytes += u64_of(r, "bytes");
        }
        down += bytes as f64 / seconds;
        up += stamps[i].iter().map(|s| s.3).sum::<u64>() as f64 / seconds;
        thesis += thesis_bandwidth(neighbour_count(starts, i));
    }
    let mut solves: Vec<f64> = parts
        .iter()
        .flat_map(|p| p["solves"].as_array().expect("solves").iter())
        .map(|s| s["solve_time_s"].as_f64().expect("solve time") * 1e3)
        .collect();
    let late = parts
        .iter()
        .map(|p| p["faults"]["late_periods"].as_array().map_or(0, Vec::len))
        .sum();
    let robots = n as f64;
    Row {
        robots: n,
        order: team.order,
        chain: chain(starts),
        periods,
        round_median_ms: quantile(&mut round.clone(), 0.5),
        round_max_ms: quantile(&mut round, 1.0),
        interval_median_ms: quantile(&mut interval, 0.5),
        latency_median_ms: quantile(&mut latency.clone(), 0.5),
        latency_p99_ms: quantile(&mut latency, 0.99),
        solve_median_ms: quantile(&mut solves, 0.5),
        down_bps: down / robots,
        up_bps: up / robots,
        thesis_bps: thesis / robots,
        late,
        wall_s,
        in_process_ms: in_process_ms / periods as f64,
    }
}

fn print(rows: &[Row]) {
    println!(
        "| robots | order | chain | periods | round median (ms) | round max (ms) | team period median (ms) | latency median (ms) | latency p99 (ms) | solve median (ms) | received B/s per robot | Remark 7.4 B/s | ratio | sent B/s per robot | late | wall (s) | in-process ms per period |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        println!(
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | {:.3} | {:.0} | {:.0} | {:.1} | {:.0} | {} | {:.1} | {:.1} |",
            r.robots,
            r.order.name(),
            r.chain,
            r.periods,
            r.round_median_ms,
            r.round_max_ms,
            r.interval_median_ms,
            r.latency_median_ms,
            r.latency_p99_ms,
            r.solve_median_ms,
            r.down_bps,
            r.thesis_bps,
            r.down_bps / r.thesis_bps,
            r.up_bps,
            r.late,
            r.wall_s,
            r.in_process_ms
        );
    }
    let h_ms = STEP * 1e3;
    for order in [Order::Rows, Order::Colours] {
        let name = order.name();
        match rows
            .iter()
            .filter(|r| r.order == order && r.round_max_ms <= h_ms)
            .map(|r| r.robots)
            .max()
        {
            Some(n) => println!(
                "{name}: largest team measured whose every round (periods >= {WARM_UP}) fits in h = {h_ms} ms: {n} robots"
            ),
            None => println!("{name}: no team measured keeps every round inside h = {h_ms} ms"),
        }
    }
    println!(
        "machine: {} logical CPU(s)",
        std::thread::available_parallelism().map_or(0, usize::from)
    );
}

/// The most robots of one deployment (one process each).
const MAX_ROBOTS: usize = 200;

/// The team sizes among `args` (other flags skipped); exits 2 on anything
/// else than sizes from 2 to [`MAX_ROBOTS`].
fn sizes(args: &progress::BenchArgs) -> Vec<usize> {
    let mut sizes = Vec::new();
    for a in args.rest.iter().filter(|a| !a.starts_with("--")) {
        match a.parse::<usize>() {
            Ok(n) if (2..=MAX_ROBOTS).contains(&n) => sizes.push(n),
            _ => {
                eprintln!("error: `{a}`: give team sizes from 2 to {MAX_ROBOTS} (MAX_ROBOTS)");
                std::process::exit(2);
            }
        }
    }
    sizes
}

fn main() {
    let args = progress::BenchArgs::from_env();
    let _progress = args.printer("bench deploy_scale");
    let sizes = sizes(&args);
    let sizes = if sizes.is_empty() {
        vec![3, 10, 50]
    } else {
        sizes
    };
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("deploy-scale");
    std::fs::create_dir_all(&dir).expect("scratch directory");
    let rows: Vec<Row> = [Order::Rows, Order::Colours]
        .into_iter()
        .flat_map(|order| sizes.iter().map(move |&n| (n, order)))
        .map(|(n, order)| measure(n, order, &dir))
        .collect();
    print(&rows);
}
