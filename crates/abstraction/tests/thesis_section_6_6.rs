//! The numbers of Section 6.6 (path graph of five agents, δt = 0.1,
//! λ = 0.1, d_max = 0.25, L1 = sqrt(2), L2 = 2) against (6.8)-(6.9), and one
//! consistent choice run through the abstraction and the coupled closed loop.

mod common;

use abstraction::{
    AbstractionError, Boundedness, CellId, Consensus, Constants, Coupling, Discretization, Graph,
    TransitionLaw,
};
use dynamics::{Dopri5, SplitMix64, Stepping, System};

/// K2 of (C.5) from the closed-form spectrum of the path, independently of
/// the crate's eigenvalue computation.
fn k2_of_path_of_five() -> f64 {
    let pi = std::f64::consts::PI;
    let lambda2 = 2.0 - 2.0 * (pi / 5.0).cos();
    let lambda_max = 2.0 - 2.0 * (4.0 * pi / 5.0).cos();
    2.0 * 5f64.sqrt() * 4.0 * lambda_max.sqrt() / (lambda2 * lambda2)
}

/// The thesis's δt = 0.1 violates (6.9) for every v_max: M > K2 v_max
/// makes τ+ <= (1-λ) v_max / (M L) < (1-λ) / (K2 L), independent of v_max.
#[test]
fn thesis_time_step_violates_6_9_for_every_v_max() {
    let graph = Graph::path(5).expect("path");
    let k2 = k2_of_path_of_five();
    assert!((k2 - 233.2).abs() < 0.1, "K2 = {k2}");
    let ceiling = 0.9 / (k2 * 14.0);
    assert!(ceiling < 3e-4);
    for v_max in [0.1, 1.0, 10.0, 100.0, 1e4, 1e6] {
        let bounds = Boundedness::with_margin(&graph, v_max, 1e-6).expect("bounds");
        let constants = Constants::consensus(&graph, &bounds);
        match Discretization::check(constants, 0.1, v_max, 0.25, 0.1) {
            Err(AbstractionError::TimeStepOutside { upper, .. }) => {
                assert!(upper < ceiling && upper < 0.1, "τ+ = {upper}");
            }
            Err(AbstractionError::DiameterTooLarge { largest, .. }) => {
                // (6.8): d_max <= (1-λ)² v_max / (4 sqrt(2) (1+m) K2 L) here.
                let expected = 0.81 * v_max / (4.0 * 2f64.sqrt() * (1.0 + 1e-6) * k2 * 14.0);
                assert!((largest - expected).abs() < 1e-6 * expected);
                assert!(largest < 0.25);
            }
            other => panic!("δt = 0.1 accepted or misdiagnosed for v_max = {v_max}: {other:?}"),
        }
    }
}

/// Our consistent choice: v_max = 10⁴, R̄ = 1.01 K2 v_max; then d_max = 0.25
/// satisfies (6.8) and δt must lie in [τ-, τ+] ≈ [3.4e-5, 1.6e-4]; δt = τ+.
#[test]
fn consistent_choice_for_section_6_6() {
    let abs = common::thesis_abstraction();
    let disc = *abs.discretization();
    let c = disc.constants;
    let k2 = k2_of_path_of_five();
    assert!((c.m - 2f64.sqrt() * 1.01 * k2 * 1e4).abs() < 1e-6 * c.m);
    assert_eq!((c.l1, c.l2), (2f64.sqrt(), 2.0));
    assert!((c.l() - 14.0).abs() < 1e-12);
    let (lo, hi) = abstraction::time_step_interval(&c, 0.1, 1e4, 0.25).expect("(6.8) holds");
    eprintln!(
        "K2 = {k2}, R̄ = {}, M = {}, L = {}, largest d_max = {}, [τ-, τ+] = [{lo:e}, {hi:e}], δt = {:e}, radius = {}",
        1.01 * k2 * 1e4,
        c.m,
        c.l(),
        abstraction::largest_diameter(&c, 0.1, 1e4).expect("ok"),
        disc.dt,
        disc.radius()
    );
    assert!(lo < disc.dt && disc.dt == hi && hi < 2e-4);
    // Independently: the effort λ v + d/δt + M L δt stays within v_max.
    let effort = 0.1 * 1e4 + 0.25 / disc.dt + c.m * 14.0 * disc.dt;
    assert!(effort <= 1e4 * (1.0 + 1e-12));
    assert!(abstraction::input_bound(&disc, 2) <= 1e4);
}

/// All five agents apply their laws at once in the coupled dynamics (6.2)
/// for five steps from the initial positions of Section 6.6, each step to a
/// random successor of its configuration: every agent lands in its chosen
/// cell and no input exceeds v_max.
#[test]
fn five_agents_follow_chosen_successors_in_the_coupled_closed_loop() {
    let abs = common::thesis_abstraction();
    let coupling = abs.coupling();
    let graph = coupling.graph();
    let disc = *abs.discretization();
    let mut rng = SplitMix64::new(66);
    let mut x: Vec<f64> = common::THESIS_START.iter().flatten().copied().collect();
    let mut cells: Vec<CellId> = common::THESIS_START
        .iter()
        .map(|p| {
            abs.cells()
                .locate(p)
                .expect("inside the region of interest")
        })
        .collect();
    for _ in 0..5 {
        let mut targets = Vec::new();
        let mut laws: Vec<TransitionLaw<'_, _>> = Vec::new();
        for i in 0..5 {
            let nb: Vec<CellId> = graph.neighbours(i).iter().map(|&j| cells[j]).collect();
            let succ = abs.successors(i, cells[i], &nb);
            assert!(!succ.is_empty(), "agent {i} has no successor");
            let target = succ[rng.below(succ.len())];
            laws.push(
                abs.transition(i, cells[i], &nb, target, &x[2 * i..2 * i + 2])
                    .expect("law"),
            );
            targets.push(target);
        }
        let mut team = Team {
            coupling,
            laws: &laws,
            max_input: 0.0,
        };
        let times: Vec<f64> = (0..=32).map(|k| disc.dt * k as f64 / 32.0).collect();
        let mut end = Vec::new();
        let solver = Dopri5 {
            rtol: 1e-11,
            atol: 1e-12,
            stepping: Stepping::Exact,
            ..Dopri5::default()
        };
        solver
            .integrate(&mut team, 0.0, &x, &times, |t, s| {
                if t == disc.dt {
                    end = s.to_vec();
                }
            })
            .expect("integrates");
        assert!(team.max_input <= disc.v_max, "max ‖u‖ = {}", team.max_input);
        for i in 0..5 {
            let p = &end[2 * i..2 * i + 2];
            let gap = abs.cells().cell(targets[i]).bounds.distance(p);
            assert!(
                gap <= 1e-9 * disc.d_max,
                "agent {i} misses its cell by {gap}"
            );
        }
        x = end;
        cells = targets;
    }
}

/// The five agents together, each under its law (the coupled system (6.2)).
struct Team<'a, 'b> {
    coupling: &'a Consensus,
    laws: &'a [TransitionLaw<'b, Consensus>],
    max_input: f64,
}

impl System for Team<'_, '_> {
    type Error = std::convert::Infallible;
    fn dim(&self) -> usize {
        10
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let graph = self.coupling.graph();
        for (i, law) in self.laws.iter().enumerate() {
            let nb: Vec<f64> = graph
                .neighbours(i)
                .iter()
                .flat_map(|&j| [x[2 * j], x[2 * j + 1]])
                .collect();
            let (mut u, mut f) = ([0.0; 2], [0.0; 2]);
            law.input(t, &x[2 * i..2 * i + 2], &nb, &mut u);
            self.coupling.drift(i, &x[2 * i..2 * i + 2], &nb, &mut f);
            self.max_input = self.max_input.max((u[0] * u[0] + u[1] * u[1]).sqrt());
            dx[2 * i] = f[0] + u[0];
            dx[2 * i + 1] = f[1] + u[1];
        }
    }
}

/// With δt at the least-effort point sqrt(d_max/(M L)) the reachable ball
/// (radius 0.073) stays inside the starting cell (half-side 0.088): every
/// agent of Section 6.6 has only its own cell as successor. With δt = τ+
/// (radius 0.159) the agents can move.
#[test]
fn least_effort_time_step_freezes_the_agents_of_section_6_6() {
    let moving = common::thesis_abstraction();
    let graph = Graph::path(5).expect("path");
    let bounds = Boundedness::with_margin(&graph, 1e4, 0.01).expect("bounds");
    let constants = Constants::consensus(&graph, &bounds);
    let disc = Discretization::choose(
        constants,
        0.1,
        1e4,
        0.25,
        abstraction::TimeStep::LeastEffort,
    )
    .expect("ok");
    let frozen =
        abstraction::Abstraction::new(moving.coupling().clone(), moving.cells().clone(), disc)
            .expect("ok");
    let cells: Vec<CellId> = common::THESIS_START
        .iter()
        .map(|p| moving.cells().locate(p).expect("inside"))
        .collect();
    let mut moves = 0;
    for i in 0..5 {
        let nb: Vec<CellId> = graph.neighbours(i).iter().map(|&j| cells[j]).collect();
        assert_eq!(frozen.successors(i, cells[i], &nb), vec![cells[i]]);
        let succ = moving.successors(i, cells[i], &nb);
        assert!(succ.contains(&cells[i]));
        moves += succ.len() - 1;
    }
    assert!(moves >= 5 * 8, "{moves} moves");
}
