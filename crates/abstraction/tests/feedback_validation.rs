//! Validation by simulation of the transitions of Def. 6.2 (docs/abstraction.md,
//! "Validation"; the counts in docs/guarantees.md): for random well-posed
//! abstractions, random cell configurations, every chosen successor, random
//! initial points (corners included) and neighbours starting anywhere in
//! their cells and moving at speeds up to `M + v_max` (the most the coupled
//! dynamics allows on `X`), the feedback law applied to the true dynamics
//! `ẋ_i = f_i(x_i, x_j(t)) + u_i`, integrated by Dopri5 at `rtol = 1e-10`
//! together with the neighbours and with the reference `χ' = f_i(χ, x̂_j)`
//! (integrated here, not the library's), must
//! * follow `χ(t) + (1 − t/δt)(x_i(0) − x̂_i) + (t/δt)(p − χ(δt))` at each of
//!   65 instants (whatever the neighbours do),
//! * land in the target cell, at the law's endpoint `p`, at `δt`,
//! * keep `‖u_i(t)‖ <= v_max` and below the a priori bound of the docs.
//!
//! Neighbour motions (`Motion`): smooth (constant or sinusoidal velocity), bang-bang
//! (full speed along a random axis, the sign switching after random dwell
//! times), and the adversary: full speed along `−(∂f_i/∂x_j)ᵀ u_i`, the
//! direction that makes `‖u_i‖` grow fastest (pushing the input towards its
//! bound), with its sign reversed at a random instant (switching at the
//! worst time) in half of those runs.
//! Each seed builds one abstraction and its configurations; the seeds run on
//! every core (`control/tests/monte_carlo_runs.rs`).

mod common;

#[path = "../../control/tests/monte_carlo_runs.rs"]
mod monte_carlo_runs;

use abstraction::{input_bound, Abstraction, CellId, Coupling};
use dynamics::{Dopri5, SplitMix64, Stepping, System};
use monte_carlo_runs::{assert_no_failure, count_from_env, parallel, seeds, Worst};

/// How a neighbour moves, at speed `speed`.
#[derive(Clone, Debug)]
enum Motion {
    /// Velocity `s (a cos ωt + b sin ωt)` with `‖a‖² + ‖b‖² <= 1` (constant
    /// `s a` when `ω = 0`).
    Smooth {
        a: Vec<f64>,
        b: Vec<f64>,
        omega: f64,
    },
    /// `±s axis`, the sign switching at the instants `switches`.
    BangBang { axis: Vec<f64>, switches: Vec<f64> },
    /// `s` along `−(∂f_i/∂x_j)ᵀ u_i`, reversed from `reverse_at` on.
    Adversary { reverse_at: f64 },
}

/// The motion kinds, in the order of the tallies.
const MOTIONS: [&str; 3] = ["Smooth", "BangBang", "Adversary"];

fn unit(v: &mut [f64]) {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-300);
    v.iter_mut().for_each(|x| *x /= norm);
}

impl Motion {
    fn random(rng: &mut SplitMix64, n: usize, dt: f64) -> Motion {
        match rng.below(3) {
            0 => {
                let mut a: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let mut b: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let constant = rng.unit() < 0.4;
                if constant {
                    b.iter_mut().for_each(|v| *v = 0.0);
                }
                let mut ab = [a.clone(), b.clone()].concat();
                unit(&mut ab);
                a.copy_from_slice(&ab[..n]);
                b.copy_from_slice(&ab[n..]);
                let omega = if constant {
                    0.0
                } else {
                    rng.uniform(0.5, 30.0) / dt
                };
                Motion::Smooth { a, b, omega }
            }
            1 => {
                let mut axis: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                unit(&mut axis);
                let mut switches = vec![rng.uniform(0.0, 0.5) * dt];
                while switches[switches.len() - 1] < dt {
                    let last = switches[switches.len() - 1];
                    switches.push(last + rng.uniform(0.02, 0.5) * dt);
                }
                Motion::BangBang { axis, switches }
            }
            _ => Motion::Adversary {
                reverse_at: if rng.unit() < 0.5 {
                    rng.uniform(0.2, 0.9) * dt
                } else {
                    f64::INFINITY
                },
            },
        }
    }

    fn kind(&self) -> usize {
        match self {
            Motion::Smooth { .. } => 0,
            Motion::BangBang { .. } => 1,
            Motion::Adversary { .. } => 2,
        }
    }
}

/// A neighbour: where it starts, how fast and how it moves.
struct Neighbour {
    start: Vec<f64>,
    speed: f64,
    motion: Motion,
}

/// Agent `i` under the law, with its neighbours and the reference `χ`:
/// the state is `[x_i, χ, x_j…]`.
struct ClosedLoop<'a, C: Coupling> {
    law: &'a abstraction::TransitionLaw<'a, C>,
    coupling: &'a C,
    agent: usize,
    neighbours: &'a [Neighbour],
    /// The neighbours' reference points `x̂_j`, flattened.
    frozen: &'a [f64],
    v_max: f64,
    /// A time inside the segment being integrated: the switched motions
    /// take their sign there, constant up to both ends of the segment.
    segment: f64,
}

impl<C: Coupling> ClosedLoop<'_, C> {
    fn input(&self, t: f64, x: &[f64], neighbours: &[f64]) -> Vec<f64> {
        let mut u = vec![0.0; x.len()];
        self.law.input(t, x, neighbours, &mut u);
        u
    }

    /// `−(∂f_i/∂x_j)ᵀ u` for neighbour `j` (central differences).
    fn ascent(&self, x: &[f64], nb: &[f64], u: &[f64], j: usize) -> Vec<f64> {
        let n = x.len();
        let h = 1e-6 * (1.0 + nb.iter().fold(0.0_f64, |a, v| a.max(v.abs())));
        let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
        let mut moved = nb.to_vec();
        (0..n)
            .map(|c| {
                let k = n * j + c;
                moved[k] = nb[k] + h;
                self.coupling.drift(self.agent, x, &moved, &mut plus);
                moved[k] = nb[k] - h;
                self.coupling.drift(self.agent, x, &moved, &mut minus);
                moved[k] = nb[k];
                -(0..n)
                    .map(|r| (plus[r] - minus[r]) / (2.0 * h) * u[r])
                    .sum::<f64>()
            })
            .collect()
    }

    /// Neighbour `j`'s velocity at `t`.
    fn velocity(&self, t: f64, x: &[f64], nb: &[f64], u: &[f64], j: usize) -> Vec<f64> {
        let m = &self.neighbours[j];
        let mut v: Vec<f64> = match &m.motion {
            Motion::Smooth { a, b, omega } => (0..x.len())
                .map(|k| a[k] * (omega * t).cos() + b[k] * (omega * t).sin())
                .collect(),
            Motion::BangBang { axis, switches } => {
                let flips = switches.partition_point(|s| *s <= self.segment);
                let sign = if flips.is_multiple_of(2) { 1.0 } else { -1.0 };
                axis.iter().map(|a| sign * a).collect()
            }
            Motion::Adversary { reverse_at } => {
                // Full speed unless `‖g‖ < 1 % v_max` (near `u = 0` the
                // direction is undefined and a unit vector chatters).
                let g = self.ascent(x, nb, u, j);
                let size = g.iter().map(|v| v * v).sum::<f64>().sqrt();
                let scale = size.max(0.01 * self.v_max);
                let sign = if self.segment < *reverse_at {
                    1.0
                } else {
                    -1.0
                };
                g.iter().map(|v| sign * v / scale).collect()
            }
        };
        v.iter_mut().for_each(|c| *c *= m.speed);
        v
    }
}

impl<C: Coupling> System for ClosedLoop<'_, C> {
    type Error = std::convert::Infallible;
    fn dim(&self) -> usize {
        self.coupling.dim() * (2 + self.neighbours.len())
    }
    fn rhs(&mut self, t: f64, z: &[f64], dz: &mut [f64]) {
        let n = self.coupling.dim();
        let (x, rest) = z.split_at(n);
        let (chi, nb) = rest.split_at(n);
        let (dx, rest) = dz.split_at_mut(n);
        let (dchi, dnb) = rest.split_at_mut(n);
        self.coupling.drift(self.agent, x, nb, dx);
        let u = self.input(t, x, nb);
        dx.iter_mut().zip(&u).for_each(|(d, u)| *d += u);
        self.coupling.drift(self.agent, chi, self.frozen, dchi);
        for (j, d) in dnb.chunks_exact_mut(n).enumerate() {
            d.copy_from_slice(&self.velocity(t, x, nb, &u, j));
        }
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
    /// Simulations per neighbour motion kind of their first neighbour, in
    /// the order of `MOTIONS`.
    per_motion: [usize; 3],
    max_ratio_to_v_max: f64,
    max_ratio_to_bound: f64,
    /// The largest distance from the closed-form trajectory over `d_max`.
    max_track_error: f64,
    /// The first broken guarantee.
    failure: Option<String>,
}

impl Tally {
    fn add(&mut self, other: &Tally) {
        self.configurations += other.configurations;
        self.without_successors += other.without_successors;
        self.transitions += other.transitions;
        self.simulations += other.simulations;
        for k in 0..3 {
            self.per_motion[k] += other.per_motion[k];
        }
        self.max_ratio_to_v_max = self.max_ratio_to_v_max.max(other.max_ratio_to_v_max);
        self.max_ratio_to_bound = self.max_ratio_to_bound.max(other.max_ratio_to_bound);
        self.max_track_error = self.max_track_error.max(other.max_track_error);
    }
}

/// Runs the simulations of one random configuration of `abs`; the first
/// broken guarantee goes to `tally.failure`.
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
    if bound > disc.v_max {
        tally.failure = Some(format!("a priori bound {bound} > v_max {}", disc.v_max));
        return;
    }
    let n = abs.coupling().dim();
    let centre = abs.cells().cell(own).bounds.centre();
    let frozen: Vec<f64> = neighbours
        .iter()
        .flat_map(|&l| abs.cells().cell(l).bounds.centre())
        .collect();
    for _ in 0..2 {
        let target = successors[rng.below(successors.len())];
        tally.transitions += 1;
        for _ in 0..2 {
            let x0 = point_in(abs, rng, own);
            let law = abs
                .transition(agent, own, &neighbours, target, &x0)
                .expect("a successor from a point of the cell");
            let movers: Vec<Neighbour> = neighbours
                .iter()
                .map(|&l| {
                    let start = point_in(abs, rng, l);
                    let full = rng.unit() < 0.6;
                    let top = disc.constants.m + disc.v_max;
                    Neighbour {
                        start,
                        speed: if full { top } else { top * rng.unit() },
                        motion: Motion::random(rng, n, disc.dt),
                    }
                })
                .collect();
            if let Some(first) = movers.first() {
                tally.per_motion[first.motion.kind()] += 1;
            }
            if let Err(e) = simulate(
                abs,
                &law,
                agent,
                (&centre, &frozen),
                &x0,
                &movers,
                target,
                bound,
                tally,
            ) {
                tally.failure = Some(e);
                return;
            }
            tally.simulations += 1;
        }
    }
}

/// The instants in `(0, dt)` where a neighbour's velocity jumps, ascending.
fn breaks(movers: &[Neighbour], dt: f64) -> Vec<f64> {
    let mut out: Vec<f64> = movers
        .iter()
        .flat_map(|m| match &m.motion {
            Motion::BangBang { switches, .. } => switches.clone(),
            Motion::Adversary { reverse_at } => vec![*reverse_at],
            Motion::Smooth { .. } => Vec::new(),
        })
        .filter(|&t| 0.0 < t && t < dt)
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// The states at `times` (from `times[0] = 0`), integrated segment by
/// segment between the `breaks` (an error-controlled step cannot cross a
/// jump of the velocity: it shrinks to nothing).
fn integrate_piecewise<C: Coupling>(
    solver: &Dopri5,
    sys: &mut ClosedLoop<'_, C>,
    z0: &[f64],
    times: &[f64],
    breaks: &[f64],
) -> Result<Vec<(f64, Vec<f64>)>, String> {
    let end = times[times.len() - 1];
    let (mut start, mut z) = (0.0, z0.to_vec());
    let mut states = Vec::with_capacity(times.len());
    for stop in breaks.iter().copied().chain([end]) {
        let mut outputs: Vec<f64> = times
            .iter()
            .copied()
            .filter(|&t| (t > start || (t == 0.0 && start == 0.0)) && t < stop)
            .collect();
        outputs.push(stop);
        let mut last = z.clone();
        sys.segment = 0.5 * (start + stop);
        solver
            .integrate(sys, start, &z, &outputs, |t, x| {
                if times.contains(&t) {
                    states.push((t, x.to_vec()));
                }
                last = x.to_vec();
            })
            .map_err(|e| format!("integration from t = {start}: {e:?}"))?;
        (start, z) = (stop, last);
    }
    Ok(states)
}

/// One closed loop of the transition `law` from `x0`; an error names the
/// broken guarantee.
#[allow(clippy::too_many_arguments)]
fn simulate<C: Coupling>(
    abs: &Abstraction<C>,
    law: &abstraction::TransitionLaw<'_, C>,
    agent: usize,
    (centre, frozen): (&[f64], &[f64]),
    x0: &[f64],
    movers: &[Neighbour],
    target: CellId,
    bound: f64,
    tally: &mut Tally,
) -> Result<(), String> {
    let disc = *abs.discretization();
    let n = x0.len();
    let mut sys = ClosedLoop {
        law,
        coupling: abs.coupling(),
        agent,
        neighbours: movers,
        frozen,
        v_max: disc.v_max,
        segment: 0.0,
    };
    let z0: Vec<f64> = x0
        .iter()
        .chain(centre)
        .chain(movers.iter().flat_map(|m| &m.start))
        .copied()
        .collect();
    let times: Vec<f64> = (0..=64).map(|k| disc.dt * k as f64 / 64.0).collect();
    let scale = abs.cells().roi().diameter();
    let solver = Dopri5 {
        rtol: 1e-10,
        atol: 1e-12 * scale,
        stepping: Stepping::Exact,
        ..Dopri5::default()
    };
    let states = integrate_piecewise(&solver, &mut sys, &z0, &times, &breaks(movers, disc.dt))?;
    let tol = 1e-8 * disc.d_max;
    let p = law.endpoint();
    let chi_end = states.last().ok_or("no samples")?.1[n..2 * n].to_vec();
    for (t, z) in &states {
        let (x, rest) = z.split_at(n);
        let (chi, nb) = rest.split_at(n);
        let u = sys.input(*t, x, nb);
        let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm > disc.v_max || norm > bound * (1.0 + 1e-9) {
            return Err(format!(
                "‖u({t})‖ = {norm} > v_max = {} or bound {bound}",
                disc.v_max
            ));
        }
        tally.max_ratio_to_v_max = tally.max_ratio_to_v_max.max(norm / disc.v_max);
        tally.max_ratio_to_bound = tally.max_ratio_to_bound.max(norm / bound);
        let s = t / disc.dt;
        let track = (0..n)
            .map(|a| {
                let expected = chi[a] + (1.0 - s) * (x0[a] - centre[a]) + s * (p[a] - chi_end[a]);
                (x[a] - expected).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        tally.max_track_error = tally.max_track_error.max(track / disc.d_max);
        if track > tol {
            return Err(format!(
                "x_i({t}) is {track} from the closed-form trajectory"
            ));
        }
    }
    let end = &states.last().ok_or("no samples")?.1[..n];
    let cell = &abs.cells().cell(target).bounds;
    let inside = (0..n).all(|a| cell.lo()[a] - tol <= end[a] && end[a] <= cell.hi()[a] + tol);
    if !inside {
        return Err(format!(
            "x(δt) = {end:?} is not in target {target:?} = {cell:?}"
        ));
    }
    let miss = end
        .iter()
        .zip(p)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    if miss > tol {
        return Err(format!("x(δt) misses the endpoint by {miss}"));
    }
    Ok(())
}

/// One seed: one random abstraction (consensus for even seeds, the sine
/// coupling for odd ones) and `configurations` random configurations of it.
fn one_seed(seed: u64, configurations: usize) -> Tally {
    let mut rng = SplitMix64::new(seed);
    let mut tally = Tally::default();
    if seed.is_multiple_of(2) {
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
    tally
}

/// Every seed on every core; fails listing the seeds that broke a guarantee.
fn run(seeds: &[u64], configurations: usize) -> Tally {
    let tallies = parallel(seeds, |seed| one_seed(seed, configurations));
    let mut total = Tally::default();
    tallies.iter().for_each(|t| total.add(t));
    let kinds: Vec<&str> = seeds
        .iter()
        .map(|s| {
            if s.is_multiple_of(2) {
                "consensus"
            } else {
                "sine"
            }
        })
        .collect();
    let worst = |f: fn(&Tally) -> f64| {
        Worst::largest(
            tallies
                .iter()
                .zip(seeds)
                .zip(&kinds)
                .map(|((t, &s), k)| (f(t), s, *k)),
        )
        .unwrap_or_else(|| panic!("an empty batch"))
    };
    eprintln!(
        "{} abstractions: {total:?}; motions {MOTIONS:?}; largest ‖u‖/v_max {}, ‖u‖/B_i {}, tracking error/d_max {}",
        seeds.len(),
        worst(|t| t.max_ratio_to_v_max),
        worst(|t| t.max_ratio_to_bound),
        worst(|t| t.max_track_error),
    );
    let failures: Vec<Option<String>> = tallies.into_iter().map(|t| t.failure).collect();
    assert_no_failure("transitions", seeds, &failures);
    total
}

#[test]
fn transitions_land_in_their_successor_with_bounded_input() {
    let tally = run(&seeds(0x6d61_726d_6f74, 12), 5);
    assert!(tally.simulations >= 150, "too few simulations: {tally:?}");
    assert!(tally.per_motion.iter().all(|&k| k > 0), "{tally:?}");
}

/// The long run counted in docs/guarantees.md (`TRANSITION_RUNS`
/// abstractions of 10 configurations each, default 1000):
/// `TRANSITION_RUNS=1000 nice -n 19 cargo test -p abstraction --release --test feedback_validation -- --ignored --nocapture`.
#[test]
#[ignore = "long: TRANSITION_RUNS=1000 nice -n 19 cargo test -p abstraction --release --test feedback_validation -- --ignored --nocapture"]
fn transitions_land_in_their_successor_with_bounded_input_long() {
    let abstractions = count_from_env("TRANSITION_RUNS", 1000);
    let tally = run(&seeds(0x0a62_7374_7261_6374, abstractions), 10);
    assert!(
        tally.simulations >= 10 * abstractions,
        "too few simulations: {tally:?}"
    );
}
