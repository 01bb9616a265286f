//! Planning alone (Section 7.3.3): the 50-robot, 30-RoI team of
//! `scenarios/navigation-random-50.toml`, each robot planned on its own WTS
//! (Def. 7.3) with `navigation::synthesis::synthesize`, without the
//! Algorithm 2 simulations. Prints per robot the planning time, the
//! product states and the lasso-search states, then the total.
//!
//! The workspace is drawn as the scenario generator draws it
//! (`crates/marmot/src/scenario/navigation/generate.rs`: RoI radii uniform
//! in `[1, 1.5]`, centres uniform, 1 m apart, the last RoI unsafe `obs`;
//! robot `k` starts in the `k`-th safe RoI, cyclically; its task
//! `G[0, 100] !obs && F[0, b_1] visit1 && F[0, b_2] visit2` with two other
//! safe RoI and deadlines uniform in `[50, 100]` s), with the same seeded
//! generator, but robots sit at fixed offsets from their RoI's centre.
//!
//! **The transition table is a bench input, not a result**: instead of
//! the DFHOCP simulations of Algorithm 2, a pair `(R_s, R_d)` takes the
//! distance between the centres at 1 m/s plus 2 s of convergence, rounded
//! up to the sampling period `h = 0.2 s` (the computed transitions of the
//! 30-RoI scenario take 2-19 s); a pair whose straight segment meets the
//! unsafe RoI is blocked (the DFHOCP goes around the others), and no pair
//! enters it.
//!
//! `cargo bench -p navigation --bench planning` (harness = false: one run;
//! times are wall clock, so give the load, or count instructions with
//! callgrind). `PLANNING_ROBOTS=n` plans the first `n` robots only,
//! `PLANNING_THREADS=n` sets the worker threads (default: all cores),
//! `PLANNING_ROUTES=1` prints every route (to compare plans between
//! versions). Progress lines (robots planned) on standard error; `--
//! --quiet` for none.

use std::collections::BTreeSet;
use std::time::Instant;

use control::nmpc::{Bounds, Horizon, SolverSettings};
use dynamics::models::Omnidirectional;
use dynamics::random::SplitMix64;
use mitl::Time;
use nalgebra::DMatrix;
use navigation::synthesis::{synthesize, PlanStatus, SynthesisSettings};
use navigation::{distance, ClassId, Entry, Failure, Robot, RobotClass, Roi, RoiId, Team};
use navigation::{TransitionTable, Workspace};

const SEED: u64 = 11;
const ROIS: usize = 30;
const ROBOTS: usize = 50;
const HALF_WIDTH: f64 = 15.0;
const ROI_RADIUS: [f64; 2] = [1.0, 1.5];
const GAP: f64 = 1.0;
const HORIZON: f64 = 100.0;
const VISITS: usize = 2;
const ROBOT_RADIUS: f64 = 0.2;
/// `h` = 1/5 s.
const H_DENOM: u64 = 5;
/// Speed (m/s) and convergence time (s) of the bench's durations.
const SPEED: f64 = 1.0;
const SETTLE: f64 = 2.0;

fn env(name: &str) -> Option<usize> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// RoI centres and radii, drawn as the scenario generator draws them.
fn rois(rng: &mut SplitMix64) -> Vec<Roi> {
    let mut rois: Vec<Roi> = Vec::with_capacity(ROIS);
    while rois.len() < ROIS {
        let radius = rng.uniform(ROI_RADIUS[0], ROI_RADIUS[1]);
        let centre: Vec<f64> = (0..2)
            .map(|_| rng.uniform(-HALF_WIDTH + radius, HALF_WIDTH - radius))
            .collect();
        if rois
            .iter()
            .all(|r| distance(&r.centre, &centre) > r.radius + radius + GAP)
        {
            rois.push(Roi {
                name: format!("R{}", rois.len() + 1),
                centre,
                radius,
                unsafe_region: rois.len() == ROIS - 1,
            });
        }
    }
    rois
}

/// Robot `k` in the `k`-th safe RoI (two per RoI at most, either side of
/// its centre) with two other safe RoI to visit by random deadlines.
fn robot(rng: &mut SplitMix64, k: usize, rois: &[Roi]) -> Robot {
    let safe = ROIS - 1;
    let start = k % safe;
    let side = if (k / safe).is_multiple_of(2) {
        -0.35
    } else {
        0.35
    };
    let c = &rois[start].centre;
    let mut labels = vec![BTreeSet::new(); ROIS];
    labels[ROIS - 1].insert("obs".to_string());
    let mut formula = format!("G[0, {HORIZON}] !obs");
    let mut targets = Vec::new();
    while targets.len() < VISITS {
        let z = rng.below(safe);
        if z != start && !targets.contains(&z) {
            targets.push(z);
            labels[z].insert(format!("visit{}", targets.len()));
            let deadline = rng.uniform(HORIZON / 2.0, HORIZON).round().max(1.0);
            formula.push_str(&format!(" && F[0, {deadline}] visit{}", targets.len()));
        }
    }
    Robot {
        name: format!("robot{}", k + 1),
        class: ClassId(0),
        initial: vec![c[0] + side, c[1], 0.0],
        sensing: 1.0,
        labels,
        formula: mitl::parse(&formula).expect("the bench's formula parses"),
    }
}

fn class() -> RobotClass<Omnidirectional> {
    let h = 1.0 / H_DENOM as f64;
    RobotClass {
        name: "omni".into(),
        model: Omnidirectional { body_frame: false },
        position: vec![0, 1],
        radius: ROBOT_RADIUS,
        rest: vec![0.0; 3],
        horizon: Horizon {
            steps: 10,
            step: h,
            substeps: 2,
        },
        q: DMatrix::identity(3, 3) * 0.5,
        r: DMatrix::identity(3, 3) * 0.5,
        p: DMatrix::identity(3, 3) * 0.5,
        input_bounds: Bounds::symmetric(3, 1.0),
        state_bounds: None,
        solver: SolverSettings::default(),
    }
}

/// Whether the segment `a`-`b` comes within `r` of `c`.
fn segment_meets(a: &[f64], b: &[f64], c: &[f64], r: f64) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = (((c[0] - a[0]) * d[0] + (c[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0);
    distance(&[a[0] + t * d[0], a[1] + t * d[1]], c) < r
}

/// The bench's durations (see the module docs).
fn table(rois: &[Roi]) -> TransitionTable {
    let h = 1.0 / H_DENOM as f64;
    let entries = (0..rois.len())
        .map(|s| {
            (0..rois.len())
                .map(|d| {
                    if s == d {
                        return None;
                    }
                    let (a, b) = (&rois[s].centre, &rois[d].centre);
                    let blocker = (0..rois.len()).find(|&z| {
                        rois[z].unsafe_region
                            && z != s
                            && segment_meets(a, b, &rois[z].centre, rois[z].radius)
                    });
                    Some(if rois[d].unsafe_region {
                        Entry::Unreachable(Failure::UnsafeTarget)
                    } else if let Some(z) = blocker {
                        Entry::Unreachable(Failure::Blocked {
                            roi: RoiId(z),
                            period: 1,
                        })
                    } else {
                        let seconds = distance(a, b) / SPEED + SETTLE;
                        Entry::Reached {
                            periods: (seconds / h).ceil() as u64,
                        }
                    })
                })
                .collect()
        })
        .collect();
    TransitionTable {
        class: ClassId(0),
        h: Time::from_fraction(1, H_DENOM).expect("h"),
        entries,
    }
}

fn main() {
    let _progress = progress::BenchArgs::from_env().printer("bench planning");
    let mut rng = SplitMix64::new(SEED);
    let rois = rois(&mut rng);
    let table = table(&rois);
    let robots = (0..env("PLANNING_ROBOTS").unwrap_or(ROBOTS).min(ROBOTS))
        .map(|k| robot(&mut rng, k, &rois))
        .collect();
    let ws = Workspace::new(vec![-HALF_WIDTH; 2], vec![HALF_WIDTH; 2], rois).expect("workspace");
    let team = Team::new(ws, vec![class()], robots).expect("team");
    let settings = SynthesisSettings {
        threads: env("PLANNING_THREADS").unwrap_or(SynthesisSettings::default().threads),
        ..SynthesisSettings::default()
    };
    println!(
        "{} RoI, {} transitions, {} robots, {} thread(s)",
        ROIS,
        table.transitions().count(),
        team.robots().len(),
        settings.threads
    );
    progress::stage("planning each robot on its WTS (Section 7.3.3)");
    let began = Instant::now();
    let plans = synthesize(&team, &[table], &settings).expect("plans");
    let total = began.elapsed();
    let mut ms: Vec<f64> = Vec::new();
    let show_routes = std::env::var_os("PLANNING_ROUTES").is_some();
    for p in &plans {
        let cost = match &p.status {
            PlanStatus::Planned { route, .. } => {
                let prefix = route.times[route.cycle_start];
                let cost = prefix.checked_add(&route.period).expect("small times");
                let mut text = format!("prefix + cycle {} s", cost.to_f64());
                if show_routes {
                    let visits: Vec<String> = (route.visits.iter().zip(&route.times))
                        .map(|(z, t)| format!("R{}@{t}", z.0 + 1))
                        .collect();
                    text += &format!(
                        ", route {} (cycle from {})",
                        visits.join(" "),
                        route.cycle_start
                    );
                }
                text
            }
            PlanStatus::Unsatisfiable(_) => "unsatisfiable".to_string(),
        };
        ms.push(p.time.as_secs_f64() * 1e3);
        println!(
            "{}: {:.1} ms, {} product states, {} transitions, {} search states, {} TBA locations, {cost}",
            team.robot(p.robot).name,
            p.time.as_secs_f64() * 1e3,
            p.product_states,
            p.product_transitions,
            p.search_states,
            p.tba_locations,
        );
    }
    ms.sort_by(f64::total_cmp);
    println!(
        "all {} robots: {:.3} s wall; per robot median {:.1} ms, max {:.1} ms",
        plans.len(),
        total.as_secs_f64(),
        ms[ms.len() / 2],
        ms[ms.len() - 1]
    );
}
