//! Validation by simulation of the transitions of Def. 6.2 (docs/abstraction.md,
//! "Validation"): for random well-posed abstractions, random cell
//! configurations, every chosen successor, random initial points (corners
//! included) and random admissible neighbour motions (starting anywhere in
//! their cells, moving at speeds up to `M + v_max`, the most the coupled
//! dynamics allows on `X`), the feedback law applied to the true dynamics
//! `ẋ_i = f_i(x_i, x_j(t)) + u_i`, integrated by Dopri5 at `rtol = 1e-10`,
//! must land in the target cell at `δt` with `‖u_i(t)‖ <= v_max` throughout
//! (checked at 65 instants), and below the a priori bound of the docs.

mod common;

use abstraction::{input_bound, Abstraction, CellId, Coupling};
use dynamics::{Dopri5, SplitMix64, Stepping, System};

/// A neighbour's motion: `x_j(t) = x_j(0) + s (a sin(ωt)/ω + b (1 - cos ωt)/ω)`,
/// velocity `s (a cos ωt + b sin ωt)` with `‖a‖² + ‖b‖² <= 1`, so speed `<= s`
/// (constant velocity `s a` when `ω = 0`).
struct Motion {
    start: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    speed: f64,
    omega: f64,
}

impl Motion {
    fn random(rng: &mut SplitMix64, start: Vec<f64>, max_speed: f64, dt: f64) -> Motion {
        let n = start.len();
        let mut a: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let mut b: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let constant = rng.unit() < 0.4;
        if constant {
            b.iter_mut().for_each(|v| *v = 0.0);
        }
        let norm = (a.iter().chain(&b).map(|v| v * v).sum::<f64>())
            .sqrt()
            .max(1e-300);
        a.iter_mut().chain(b.iter_mut()).for_each(|v| *v /= norm);
        let full = rng.unit() < 0.6;
        Motion {
            start,
            a,
            b,
            speed: if full {
                max_speed
            } else {
                max_speed * rng.unit()
            },
            omega: if constant {
                0.0
            } else {
                rng.uniform(0.5, 30.0) / dt
            },
        }
    }

    fn at(&self, t: f64, out: &mut [f64]) {
        let (s, c) = if self.omega == 0.0 {
            (t, 0.0)
        } else {
            (
                (self.omega * t).sin() / self.omega,
                (1.0 - (self.omega * t).cos()) / self.omega,
            )
        };
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.start[k] + self.speed * (self.a[k] * s + self.b[k] * c);
        }
    }
}

/// Agent `i` under the law, its neighbours on prescribed motions.
struct ClosedLoop<'a, C: Coupling> {
    law: &'a abstraction::TransitionLaw<'a, C>,
    coupling: &'a C,
    agent: usize,
    motions: &'a [Motion],
}

impl<C: Coupling> ClosedLoop<'_, C> {
    fn neighbours(&self, t: f64) -> Vec<f64> {
        let n = self.coupling.dim();
        let mut x = vec![0.0; n * self.motions.len()];
        for (m, chunk) in self.motions.iter().zip(x.chunks_exact_mut(n)) {
            m.at(t, chunk);
        }
        x
    }

    fn input(&self, t: f64, x: &[f64]) -> Vec<f64> {
        let mut u = vec![0.0; x.len()];
        self.law.input(t, x, &self.neighbours(t), &mut u);
        u
    }
}

impl<C: Coupling> System for ClosedLoop<'_, C> {
    type Error = std::convert::Infallible;
    fn dim(&self) -> usize {
        self.coupling.dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let nb = self.neighbours(t);
        self.coupling.drift(self.agent, x, &nb, dx);
        let u = self.input(t, x);
        dx.iter_mut().zip(&u).for_each(|(d, u)| *d += u);
    }
}

/// A random point of `cell`: a corner (the largest offset from the
/// reference point) or uniform.
fn point_in<C: Coupling>(abs: &Abstraction<C>, rng: &mut SplitMix64, cell: CellId) -> Vec<f64> {
    let b = &abs.cells().cell(cell).bounds;
    let corner = rng.unit() < 0.4;
    (0..b.dim())
        .map(|a| {
            let (lo, hi) = (b.lo()[a], b.hi()[a]);
            if corner {
                if rng.unit() < 0.5 {
                    lo
                } else {
                    hi
                }
            } else {
                rng.uniform(lo, hi)
            }
        })
        .collect()
}

#[derive(Default, Debug)]
struct Tally {
    configurations: usize,
    without_successors: usize,
    transitions: usize,
    simulations: usize,
    max_ratio_to_v_max: f64,
    max_ratio_to_bound: f64,
}

/// Runs the simulations of one random configuration of `abs`.
fn configuration<C: Coupling>(abs: &Abstraction<C>, rng: &mut SplitMix64, tally: &mut Tally) {
    let graph = abs.coupling().graph();
    let agent = rng.below(graph.agents());
    let pick = |rng: &mut SplitMix64| CellId(rng.below(abs.cells().len()));
    let own = pick(rng);
    let neighbours: Vec<CellId> = graph.neighbours(agent).iter().map(|_| pick(rng)).collect();
    tally.configurations += 1;
    let successors = abs.successors(agent, own, &neighbours);
    if successors.is_empty() {
        tally.without_successors += 1;
        return;
    }
    let disc = *abs.discretization();
    let bound = input_bound(&disc, neighbours.len());
    assert!(
        bound <= disc.v_max,
        "a priori bound {bound} > v_max {}",
        disc.v_max
    );
    let speed = disc.constants.m + disc.v_max;
    for _ in 0..2 {
        let target = successors[rng.below(successors.len())];
        tally.transitions += 1;
        for _ in 0..2 {
            let x0 = point_in(abs, rng, own);
            let law = abs
                .transition(agent, own, &neighbours, target, &x0)
                .expect("a successor from a point of the cell");
            let motions: Vec<Motion> = neighbours
                .iter()
                .map(|&l| {
                    let start = point_in(abs, rng, l);
                    Motion::random(rng, start, speed, disc.dt)
                })
                .collect();
            let mut sys = ClosedLoop {
                law: &law,
                coupling: abs.coupling(),
                agent,
                motions: &motions,
            };
            let times: Vec<f64> = (0..=64).map(|k| disc.dt * k as f64 / 64.0).collect();
            let mut states = Vec::new();
            let scale = abs.cells().roi().diameter();
            let solver = Dopri5 {
                rtol: 1e-10,
                atol: 1e-12 * scale,
                stepping: Stepping::Exact,
                ..Dopri5::default()
            };
            solver
                .integrate(&mut sys, 0.0, &x0, &times, |t, x| {
                    states.push((t, x.to_vec()))
                })
                .expect("integrates");
            for (t, x) in &states {
                let u = sys.input(*t, x);
                let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(
                    norm <= disc.v_max && norm <= bound * (1.0 + 1e-9),
                    "‖u({t})‖ = {norm} > v_max = {} or bound {bound}",
                    disc.v_max
                );
                tally.max_ratio_to_v_max = tally.max_ratio_to_v_max.max(norm / disc.v_max);
                tally.max_ratio_to_bound = tally.max_ratio_to_bound.max(norm / bound);
            }
            let end = &states.last().expect("the end").1;
            let cell = &abs.cells().cell(target).bounds;
            let tol = 1e-8 * disc.d_max;
            let inside = (0..end.len())
                .all(|a| cell.lo()[a] - tol <= end[a] && end[a] <= cell.hi()[a] + tol);
            assert!(
                inside,
                "x(δt) = {end:?} is not in target {target:?} = {cell:?}"
            );
            let miss = end
                .iter()
                .zip(law.endpoint())
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(miss <= tol, "x(δt) misses the endpoint by {miss}");
            tally.simulations += 1;
        }
    }
}

fn run(seed: u64, abstractions: usize, configurations: usize) -> Tally {
    let mut rng = SplitMix64::new(seed);
    let mut tally = Tally::default();
    for k in 0..abstractions {
        if k % 2 == 0 {
            let abs = common::random_consensus(&mut rng);
            for _ in 0..configurations {
                configuration(&abs, &mut rng, &mut tally);
            }
        } else {
            let abs = common::random_sine(&mut rng);
            for _ in 0..configurations {
                configuration(&abs, &mut rng, &mut tally);
            }
        }
    }
    tally
}

#[test]
fn transitions_land_in_their_successor_with_bounded_input() {
    let tally = run(0x6d61_726d_6f74, 12, 5);
    eprintln!("{tally:?}");
    assert!(tally.simulations >= 150, "too few simulations: {tally:?}");
}

/// The larger run counted in docs/abstraction.md:
/// `cargo test -p abstraction --release --test feedback_validation -- --ignored --nocapture`.
#[test]
#[ignore]
fn transitions_land_in_their_successor_with_bounded_input_long() {
    let tally = run(0x0a62_7374_7261_6374, 2000, 10);
    eprintln!("{tally:?}");
    assert!(
        tally.simulations >= 20_000,
        "too few simulations: {tally:?}"
    );
}
