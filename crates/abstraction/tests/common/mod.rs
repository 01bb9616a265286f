//! Fixtures shared by the integration tests and the bench: random graphs,
//! decompositions and well-posed abstractions, a nonlinear coupling of the
//! general form (6.6), and the set-up of Section 6.6.
#![allow(dead_code)]

pub mod consistency;

use std::collections::{BTreeMap, BTreeSet};

use abstraction::{
    time_step_interval, Abstraction, Boundedness, Cells, Consensus, Constants, Coupling, Cuboid,
    Decomposition, Discretization, Graph, Region, TimeStep, MAX_GRID_CELLS,
};
use dynamics::SplitMix64;

/// `f_i(x_i, x_j) = Σ_j sin(x_j - x_i)` componentwise: a bounded nonlinear
/// coupling of the form (6.6) with `M = max N_i sqrt(n)`, `L1 = sqrt(max N_i)`,
/// `L2 = max N_i` (sin is 1-Lipschitz; Cauchy–Schwarz over the neighbours).
pub struct Sine {
    pub graph: Graph,
    pub dim: usize,
}

impl Coupling for Sine {
    fn graph(&self) -> &Graph {
        &self.graph
    }
    fn dim(&self) -> usize {
        self.dim
    }
    fn drift(&self, _agent: usize, x_i: &[f64], neighbours: &[f64], out: &mut [f64]) {
        for (a, o) in out.iter_mut().enumerate() {
            *o = neighbours
                .chunks_exact(self.dim)
                .map(|x_j| (x_j[a] - x_i[a]).sin())
                .sum();
        }
    }
}

impl Sine {
    pub fn constants(&self) -> Constants {
        let k = self.graph.max_degree() as f64;
        Constants::given(k * (self.dim as f64).sqrt(), k.sqrt(), k, &self.graph).expect("positive")
    }
}

/// A random connected graph on 2..=6 agents: path, star, cycle or complete.
pub fn random_graph(rng: &mut SplitMix64) -> Graph {
    let n = 2 + rng.below(5);
    let edges: Vec<(usize, usize)> = match rng.below(4) {
        0 => (1..n).map(|k| (k - 1, k)).collect(),
        1 => (1..n).map(|k| (0, k)).collect(),
        2 if n >= 3 => (0..n).map(|k| (k, (k + 1) % n)).collect(),
        _ => (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .collect(),
    };
    Graph::new(n, &edges).expect("connected")
}

/// A rectilinear partition of `roi` by 1-3 random cuts per axis, each piece
/// kept as a region with probability 0.7 (the rest is uncovered), labelled
/// with one service of a random agent.
pub fn random_decomposition(rng: &mut SplitMix64, roi: &Cuboid, agents: usize) -> Decomposition {
    let n = roi.dim();
    let cuts: Vec<Vec<f64>> = (0..n)
        .map(|a| {
            let (lo, hi) = (roi.lo()[a], roi.hi()[a]);
            let mut c: Vec<f64> = (0..1 + rng.below(3)).map(|_| rng.uniform(lo, hi)).collect();
            c.push(lo);
            c.push(hi);
            c.sort_by(f64::total_cmp);
            c.dedup();
            c
        })
        .collect();
    let mut regions = Vec::new();
    let mut index = vec![0usize; n];
    'pieces: loop {
        if rng.unit() < 0.7 {
            let lo: Vec<f64> = (0..n).map(|a| cuts[a][index[a]]).collect();
            let hi: Vec<f64> = (0..n).map(|a| cuts[a][index[a] + 1]).collect();
            let agent = rng.below(agents);
            let service = format!("s{}_{}", agent, regions.len());
            let services = BTreeMap::from([(agent, BTreeSet::from([service]))]);
            if let Ok(r) = Region::new(format!("r{}", regions.len()), lo, hi, services) {
                regions.push(r);
            }
        }
        for a in 0..n {
            index[a] += 1;
            if index[a] + 1 < cuts[a].len() {
                continue 'pieces;
            }
            index[a] = 0;
        }
        break;
    }
    Decomposition::new(agents, n, regions).expect("a partition")
}

/// A random time step of (6.9): an end of the interval, the chosen one, or
/// uniform inside.
pub fn random_discretization(
    rng: &mut SplitMix64,
    constants: Constants,
    v_max: f64,
) -> Discretization {
    let lambda = rng.uniform(0.05, 0.95);
    let largest = abstraction::largest_diameter(&constants, lambda, v_max).expect("valid");
    let d_max = largest * rng.uniform(0.2, 1.0);
    let (lo, hi) = time_step_interval(&constants, lambda, v_max, d_max).expect("feasible");
    let dt = match rng.below(4) {
        0 => lo,
        1 => hi,
        2 => (d_max / constants.ml()).sqrt(),
        _ => rng.uniform(lo, hi),
    };
    Discretization::check(constants, lambda, v_max, d_max, dt).expect("inside [τ-, τ+]")
}

/// Cells of a random decomposition of a box of 8-14 cell diameters per
/// side, in dimension `dim`.
pub fn random_cells(
    rng: &mut SplitMix64,
    disc: &Discretization,
    dim: usize,
    agents: usize,
) -> Cells {
    let side = disc.d_max * rng.uniform(8.0, 14.0);
    let offset = rng.uniform(-side, side);
    let roi = Cuboid::new(vec![offset; dim], vec![offset + side; dim]).expect("box");
    let s = random_decomposition(rng, &roi, agents);
    // Sometimes cells smaller than d_max (Remark 6.4).
    let d = disc.d_max
        * if rng.unit() < 0.3 {
            rng.uniform(0.5, 1.0)
        } else {
            1.0
        };
    Cells::compliant(roi, d, &s, MAX_GRID_CELLS).expect("cells")
}

/// A random consensus abstraction (6.2) with the constants of Theorem 6.1.
pub fn random_consensus(rng: &mut SplitMix64) -> Abstraction<Consensus> {
    let graph = random_graph(rng);
    let dim = 1 + rng.below(3);
    let v_max = rng.uniform(0.5, 20.0);
    let bounds = Boundedness::with_margin(&graph, v_max, rng.uniform(0.01, 1.0)).expect("bounds");
    let constants = Constants::consensus(&graph, &bounds);
    let disc = random_discretization(rng, constants, v_max);
    let cells = random_cells(rng, &disc, dim, graph.agents());
    Abstraction::new(Consensus::new(graph, dim), cells, disc).expect("abstraction")
}

/// A random abstraction of the sine coupling (6.6) with user-given constants.
pub fn random_sine(rng: &mut SplitMix64) -> Abstraction<Sine> {
    let graph = random_graph(rng);
    let dim = 1 + rng.below(2);
    let coupling = Sine { graph, dim };
    let constants = coupling.constants();
    let v_max = constants.m * rng.uniform(0.2, 0.95);
    let disc = random_discretization(rng, constants, v_max);
    let cells = random_cells(rng, &disc, dim, coupling.graph.agents());
    Abstraction::new(coupling, cells, disc).expect("abstraction")
}

/// The initial positions of Section 6.6.
pub const THESIS_START: [[f64; 2]; 5] =
    [[-2.0, 4.0], [0.0, 5.0], [4.7, 5.0], [6.0, 3.0], [4.0, -5.0]];

/// Section 6.6: the path of five agents, λ = 0.1, d_max = 0.25, with our
/// v_max = 10⁴, R̄ = 1.01 K2 v_max, δt = τ+ (the most reach), over the region
/// of interest [-4, 8] × [-7, 7] without services.
pub fn thesis_abstraction() -> Abstraction<Consensus> {
    thesis_abstraction_with(0.1, 1e4)
}

/// The set-up of [`thesis_abstraction`] with another λ and v_max.
pub fn thesis_abstraction_with(lambda: f64, v_max: f64) -> Abstraction<Consensus> {
    let graph = Graph::path(5).expect("path");
    let bounds = Boundedness::with_margin(&graph, v_max, 0.01).expect("bounds");
    let constants = Constants::consensus(&graph, &bounds);
    let disc = Discretization::choose(constants, lambda, v_max, 0.25, TimeStep::Largest)
        .expect("feasible");
    let roi = Cuboid::new(vec![-4.0, -7.0], vec![8.0, 7.0]).expect("box");
    let s = Decomposition::new(5, 2, Vec::new()).expect("empty S");
    let cells = Cells::compliant(roi, 0.25, &s, MAX_GRID_CELLS).expect("cells");
    Abstraction::new(Consensus::new(graph, 2), cells, disc).expect("abstraction")
}
