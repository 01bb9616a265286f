//! Section 6.6 with the choices of `scenarios/thesis/ch6-five-agents.toml`
//! (v_max = 1e4, δt = 1e-4, time bounds × 1e-3, our regions): the
//! synthesised runs are checked for consistency by recomputing every
//! successor set here, their words by the monitor, and the coupled closed
//! loop (6.2) under the laws lands every agent in its planned cell.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use abstraction::synthesis::{self, CellRun, Horizon, Options, Problem};
use abstraction::{
    Abstraction, Boundedness, Cells, Consensus, Constants, Cuboid, Decomposition, Discretization,
    Graph, Region, MAX_GRID_CELLS,
};
use common::consistency::assert_consistent;
use mitl::{parse, Monitor, Semantics, Verdict};

const START: [[f64; 2]; 5] = [[-2.0, 4.0], [0.0, 5.0], [4.7, 5.0], [6.0, 3.0], [4.0, -5.0]];

const TASKS: [&str; 5] = [
    "F[0.0012,0.0017] meet12 && G[0,0.002] !obs1",
    "F[0.0012,0.0017] meet21",
    "F[0.0015,0.0018] meet35",
    "F[0.0001,0.0005] grey1 && F[0.0007,0.0012] grey2",
    "F[0.0012,0.0018] meet53 && G[0,0.002] !obs2",
];

fn section_6_6() -> Abstraction<Consensus> {
    let graph = Graph::path(5).expect("path");
    let bounds = Boundedness::with_margin(&graph, 1e4, 0.01).expect("bounds");
    let constants = Constants::consensus(&graph, &bounds);
    let disc = Discretization::check(constants, 0.1, 1e4, 0.25, 1e-4).expect("(6.9)");
    let region = |name: &str, lo: [f64; 2], hi: [f64; 2], services: &[(usize, &str)]| {
        let mut m: BTreeMap<usize, BTreeSet<String>> = BTreeMap::new();
        for (a, s) in services {
            m.entry(*a).or_default().insert(s.to_string());
        }
        Region::new(name, lo.to_vec(), hi.to_vec(), m).expect("box")
    };
    let regions = vec![
        region(
            "light green",
            [-1.4, 4.2],
            [-0.4, 5.2],
            &[(0, "meet12"), (1, "meet21")],
        ),
        region(
            "dark green",
            [3.6, -3.0],
            [5.4, 2.8],
            &[(2, "meet35"), (4, "meet53")],
        ),
        region("grey 1", [6.3, 2.6], [7.0, 3.4], &[(3, "grey1")]),
        region("grey 2", [6.2, 1.2], [7.2, 1.8], &[(3, "grey2")]),
        region("obstacle 1", [-1.8, 3.0], [-1.5, 4.4], &[(0, "obs1")]),
        region("obstacle 2", [3.7, -4.5], [4.6, -4.2], &[(4, "obs2")]),
    ];
    let s = Decomposition::new(5, 2, regions).expect("S");
    let roi = Cuboid::new(vec![-4.0, -7.0], vec![8.0, 7.0]).expect("box");
    let cells = Cells::compliant(roi, 0.25, &s, MAX_GRID_CELLS).expect("cells");
    Abstraction::new(Consensus::new(graph, 2), cells, disc).expect("abstraction")
}

#[test]
fn section_6_6_runs_are_consistent_satisfy_their_tasks_and_are_realised() {
    let abs = section_6_6();
    let problem = Problem {
        abstraction: &abs,
        initial: START
            .iter()
            .map(|p| abs.cell_of(p).expect("inside"))
            .collect(),
        formulas: TASKS.iter().map(|f| parse(f).expect("formula")).collect(),
        semantics: Semantics::Weak,
    };
    let result = synthesis::synthesize(&problem, &Options::default()).expect("synthesis");
    let (runs, words) = result.runs.expect("satisfiable");
    assert_consistent(&abs, &runs);
    let h = Horizon::of(&runs);
    let at = |r: &CellRun, k: usize| {
        if k < r.prefix.len() {
            r.prefix[k]
        } else {
            r.cycle[(k - r.prefix.len()) % r.cycle.len()]
        }
    };
    for (w, f) in words.iter().zip(&problem.formulas) {
        assert_eq!(
            Monitor::new(f, Semantics::Weak).check(w),
            Ok(Verdict::Satisfied)
        );
    }
    let x0: Vec<f64> = START.iter().flatten().copied().collect();
    let lp = synthesis::simulate(&abs, &x0, &runs, 4).expect("closed loop");
    for k in 0..=h.steps() {
        for (i, run) in runs.iter().enumerate() {
            let x = &lp.states[k * 4][2 * i..2 * i + 2];
            let gap = abs.cells().cell(at(run, k)).bounds.distance(x);
            assert!(
                gap <= 1e-9 * 0.25,
                "agent {i} misses its cell at step {k} by {gap}"
            );
        }
    }
    assert!(lp.max_input.iter().all(|&u| u <= 1e4));
    synthesis::verify(&lp, &problem.formulas, Semantics::Weak).expect("service words hold");
}
