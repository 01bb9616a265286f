//! Property tests of the pieces the thesis states: the compliant cells of
//! Section 6.5.2 tile the region of interest, the a priori input bound of the
//! transition law stays within v_max under (6.9), the Lyapunov function of
//! Theorem 6.1 decreases outside ‖x̃‖ = K2 v_max, and the WTS of Def. 6.2
//! carries exactly the successors with weight δt.

mod common;

use abstraction::{
    input_bound, time_step_interval, Boundedness, CellId, Cells, Constants, Cuboid, Discretization,
    Graph, MAX_GRID_CELLS,
};
use dynamics::SplitMix64;
use proptest::prelude::*;

fn roi(rng: &mut SplitMix64, dim: usize) -> Cuboid {
    let lo: Vec<f64> = (0..dim).map(|_| rng.uniform(-5.0, 5.0)).collect();
    let hi: Vec<f64> = lo.iter().map(|l| l + rng.uniform(0.5, 3.0)).collect();
    Cuboid::new(lo, hi).expect("box")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn compliant_cells_tile_the_region_of_interest(seed in any::<u64>(), dim in 1usize..=3) {
        let mut rng = SplitMix64::new(seed);
        let roi = roi(&mut rng, dim);
        let agents = 1 + rng.below(3);
        let s = common::random_decomposition(&mut rng, &roi, agents);
        let cells_per_axis = if dim == 3 { 4.0 } else { 8.0 };
        let d = roi.diameter() / cells_per_axis * rng.uniform(0.7, 1.3);
        let cells = Cells::compliant(roi.clone(), d, &s, MAX_GRID_CELLS).expect("cells");
        let volume: f64 = cells.iter().map(|(_, c)| c.bounds.volume()).sum();
        prop_assert!((volume - roi.volume()).abs() <= 1e-9 * roi.volume());
        let all: Vec<_> = cells.iter().collect();
        for (k, (id, c)) in all.iter().enumerate() {
            prop_assert!(c.bounds.diameter() <= d * (1.0 + 1e-12));
            prop_assert!(roi.contains(c.bounds.lo()) && roi.contains(c.bounds.hi()));
            match c.region {
                Some(r) => {
                    let region = &s.regions()[r];
                    prop_assert!(region.bounds.contains(c.bounds.lo()) && region.bounds.contains(c.bounds.hi()));
                    for agent in 0..agents {
                        let expected = region.services.get(&agent).cloned().unwrap_or_default();
                        prop_assert_eq!(cells.services(agent, *id), &expected);
                    }
                }
                None => {
                    let centre = c.bounds.centre();
                    prop_assert!(s.regions().iter().all(|r| !r.bounds.contains(&centre)));
                    prop_assert!((0..agents).all(|a| cells.services(a, *id).is_empty()));
                }
            }
            for (_, other) in &all[k + 1..] {
                prop_assert!(c.bounds.intersection(&other.bounds).is_none(), "{:?} and {:?} overlap", c.bounds, other.bounds);
            }
        }
        for _ in 0..20 {
            let x: Vec<f64> = (0..dim).map(|a| rng.uniform(roi.lo()[a], roi.hi()[a])).collect();
            let found = cells.locate(&x).expect("inside");
            prop_assert!(cells.cell(found).bounds.contains(&x));
            let r = rng.uniform(0.0, 0.5 * roi.diameter());
            let brute: Vec<CellId> = cells.iter().filter(|(_, c)| c.bounds.distance(&x) < r).map(|(id, _)| id).collect();
            prop_assert_eq!(cells.within(&x, r), brute);
        }
    }

    /// (6.9) ⇒ the bound (A.3) of docs/abstraction.md is at most v_max, for
    /// any constants with M > v_max and any degree up to the largest.
    #[test]
    fn input_bound_stays_within_v_max_under_6_9(
        seed in any::<u64>(),
        max_degree in 1usize..=8,
        lambda in 0.01f64..0.99,
        v_fraction in 0.01f64..0.999,
        d_fraction in 0.0001f64..=1.0,
        dt_position in 0.0f64..=1.0,
    ) {
        let mut rng = SplitMix64::new(seed);
        let n = max_degree + 1;
        let star: Vec<(usize, usize)> = (1..n).map(|k| (0, k)).collect();
        let graph = Graph::new(n, &star).expect("star");
        let m = 10f64.powf(rng.uniform(-2.0, 4.0));
        let c = Constants::given(m, rng.uniform(0.01, 10.0), rng.uniform(0.01, 10.0), &graph).expect("constants");
        let v_max = m * v_fraction;
        let d = abstraction::largest_diameter(&c, lambda, v_max).expect("valid") * d_fraction;
        let (lo, hi) = time_step_interval(&c, lambda, v_max, d).expect("feasible");
        let dt = lo + dt_position * (hi - lo);
        if let Ok(disc) = Discretization::check(c, lambda, v_max, d, dt) {
            for degree in 1..=max_degree {
                let b = input_bound(&disc, degree);
                prop_assert!(b <= v_max, "bound {} > v_max {} (degree {})", b, v_max, degree);
            }
        }
    }

    /// Theorem 6.1 (C.5): with the worst inputs ‖v_i‖ <= v_max, d‖x̃‖²/dt < 0
    /// wherever ‖x̃‖ >= K2 v_max; computed edge by edge, not from L(G).
    #[test]
    fn lyapunov_function_decreases_outside_k2_v_max(seed in any::<u64>(), stretch in 1.0f64..10.0) {
        let mut rng = SplitMix64::new(seed);
        let graph = common::random_graph(&mut rng);
        let (agents, dim) = (graph.agents(), 1 + rng.below(3));
        let v_max = rng.uniform(0.1, 10.0);
        let k2 = Boundedness::with_margin(&graph, v_max, 0.5).expect("bounds").k2;
        let mut x: Vec<Vec<f64>> = (0..agents).map(|_| (0..dim).map(|_| rng.uniform(-1.0, 1.0)).collect()).collect();
        let rel = |x: &[Vec<f64>]| -> f64 {
            graph.edges().iter().map(|&(a, b)| (0..dim).map(|k| (x[a][k] - x[b][k]).powi(2)).sum::<f64>()).sum::<f64>().sqrt()
        };
        let norm = rel(&x);
        prop_assume!(norm > 1e-9);
        let scale = stretch * k2 * v_max / norm;
        x.iter_mut().flatten().for_each(|v| *v *= scale);
        // g_i = Σ_{j ∈ N_i} (x_i - x_j); ẋ_i = -g_i + v_i; d‖x̃‖²/dt = 2 Σ_i g_i·ẋ_i.
        let g: Vec<Vec<f64>> = (0..agents)
            .map(|i| (0..dim).map(|k| graph.neighbours(i).iter().map(|&j| x[i][k] - x[j][k]).sum()).collect())
            .collect();
        let derivative: f64 = g.iter().map(|gi| {
            let len = gi.iter().map(|v| v * v).sum::<f64>().sqrt();
            // The worst input v_i = v_max g_i / ‖g_i‖.
            -2.0 * len * len + 2.0 * v_max * len
        }).sum();
        prop_assert!(derivative < 0.0, "d‖x̃‖²/dt = {} at ‖x̃‖ = {} K2 v_max", derivative, stretch);
    }
}

/// Def. 6.2 as a `mitl::Wts`: one transition per successor of each action,
/// of weight δt, labelled by the agent's services.
#[test]
fn wts_carries_exactly_the_successors() {
    let abs = common::thesis_abstraction();
    let wts_of = abs.agent(2);
    let mut rng = SplitMix64::new(7);
    let actions: Vec<(CellId, Vec<CellId>)> = (0..50)
        .map(|_| {
            let pick = |rng: &mut SplitMix64| CellId(rng.below(abs.cells().len()));
            (pick(&mut rng), vec![pick(&mut rng), pick(&mut rng)])
        })
        .collect();
    let wts = wts_of.to_wts(&[actions[0].0], &actions).expect("a WTS");
    let expected: usize = actions
        .iter()
        .map(|(own, nb)| abs.successors(2, *own, nb).len())
        .sum();
    assert!(expected > 0);
    assert_eq!(wts.transitions().len(), expected);
    assert_eq!(wts.num_states(), abs.cells().len());
    let dt = abs.discretization().dt;
    assert!(wts
        .transitions()
        .iter()
        .all(|t| (t.weight.to_f64() - dt).abs() <= 1e-15 * dt));
    let (own, nb) = &actions[3];
    let action = format!("({},{},{})", own.0, nb[0].0, nb[1].0);
    let from = wts.state(&format!("c{}", own.0)).expect("state");
    let targets: Vec<String> = wts
        .outgoing(from)
        .filter(|t| t.action.as_deref() == Some(action.as_str()))
        .map(|t| wts.name(t.to).to_string())
        .collect();
    let direct: Vec<String> = abs
        .successors(2, *own, nb)
        .iter()
        .map(|l| format!("c{}", l.0))
        .collect();
    assert_eq!(targets, direct);
    assert!(matches!(
        wts_of.to_wts(&[], &actions),
        Err(abstraction::AbstractionError::Wts(
            mitl::WtsError::NoInitialState
        ))
    ));
}
