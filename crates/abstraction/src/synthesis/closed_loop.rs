//! Step 5 of Section 6.5.4 and its check: the synthesised runs realised in
//! continuous time. At every step `k` all agents switch together to the
//! feedback law of their transition `l_i(k) → l_i(k+1)` (Def. 6.2, law
//! (A.1) of `docs/abstraction.md`), started from where the coupled system
//! (6.2) actually is, and the team is integrated over `[kδt, (k+1)δt]`.
//!
//! The check, independent of the planner: each agent must land in its
//! planned cell at every step, no input may exceed `v_max`, and the timed
//! service word read off the *continuous* positions (the services of the
//! region of `S` that contains `x_i(kδt)`, at `τ = kδt`, Section 6.4) must
//! satisfy the agent's formula according to the monitor. The joint lasso is
//! simulated once through its cycle: the laws work from every point of a
//! cell, so every later pass lands in the same cells and yields the same
//! letters. Any failure is a bug and is returned as an error.

use std::collections::BTreeSet;

use dynamics::{Dopri5, Stepping, System};
use mitl::{Formula, Letter, Monitor, Semantics, TimedWord, Verdict};

use crate::coupling::Coupling;
use crate::synthesis::consistency::neighbour_cells;
use crate::synthesis::run::{CellRun, Horizon};
use crate::synthesis::{exact, SynthesisError};
use crate::transition::TransitionLaw;
use crate::wts::{Abstraction, ROUNDING};

/// The simulated closed loop.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    /// The sample times.
    pub times: Vec<f64>,
    /// The positions of all agents at each sample, flattened per agent.
    pub states: Vec<Vec<f64>>,
    /// The joint lasso simulated.
    pub horizon: Horizon,
    /// The largest `‖u_i‖` seen at any right-hand-side evaluation, per agent.
    pub max_input: Vec<f64>,
    /// The largest distance of a landing point to its planned cell, per agent.
    pub max_miss: Vec<f64>,
    /// Per agent, the service word read off the continuous positions.
    pub service_words: Vec<TimedWord>,
}

/// Simulates (6.2) under the laws of `runs` from the positions `x0`
/// (flattened), with `samples` output instants per step.
///
/// # Errors
/// An integration failure, a law that cannot be built, an agent that
/// misses its planned cell by more than the rounding tolerance or an input
/// above `v_max`: all [`SynthesisError::Bug`] except the integrator's.
pub fn simulate<C: Coupling>(
    abstraction: &Abstraction<C>,
    x0: &[f64],
    runs: &[CellRun],
    samples: usize,
) -> Result<ClosedLoop, SynthesisError> {
    let n = runs.len();
    let dim = abstraction.coupling().dim();
    let disc = abstraction.discretization();
    let horizon = Horizon::of(runs);
    let mut x = x0.to_vec();
    let mut out = ClosedLoop {
        times: vec![0.0],
        states: vec![x.clone()],
        horizon,
        max_input: vec![0.0; n],
        max_miss: vec![0.0; n],
        service_words: Vec::new(),
    };
    let solver = Dopri5 {
        rtol: 1e-11,
        atol: 1e-12 * disc.d_max,
        stepping: Stepping::Exact,
        ..Dopri5::default()
    };
    let local: Vec<f64> = (1..=samples)
        .map(|s| disc.dt * s as f64 / samples as f64)
        .collect();
    for k in 0..horizon.steps() {
        let next = horizon.next(k);
        let laws = (0..n)
            .map(|i| {
                let nb = neighbour_cells(abstraction, i, runs, k);
                abstraction
                    .transition(
                        i,
                        runs[i].at(k),
                        &nb,
                        runs[i].at(next),
                        &x[i * dim..(i + 1) * dim],
                    )
                    .map_err(|e| SynthesisError::Bug(format!("step {k}, agent {}: {e}", i + 1)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut team = Team {
            coupling: abstraction.coupling(),
            laws: &laws,
            max_input: vec![0.0; n],
        };
        let start = k as f64 * disc.dt;
        let mut end = x.clone();
        solver
            .integrate(&mut team, 0.0, &x, &local, |t, s| {
                out.times.push(start + t);
                out.states.push(s.to_vec());
                end = s.to_vec();
            })
            .map_err(|e| SynthesisError::Integration(format!("step {k}: {e:?}")))?;
        for i in 0..n {
            out.max_input[i] = out.max_input[i].max(team.max_input[i]);
            let miss = abstraction
                .cells()
                .cell(runs[i].at(next))
                .bounds
                .distance(&end[i * dim..(i + 1) * dim]);
            out.max_miss[i] = out.max_miss[i].max(miss);
            if miss > ROUNDING * disc.d_max {
                return Err(SynthesisError::Bug(format!(
                    "agent {} misses its planned cell {} at step {} by {miss:e}",
                    i + 1,
                    runs[i].at(next).0,
                    k + 1
                )));
            }
            if team.max_input[i] > disc.v_max {
                return Err(SynthesisError::Bug(format!(
                    "agent {} needs ‖u‖ = {} > v_max = {} in step {k}",
                    i + 1,
                    team.max_input[i],
                    disc.v_max
                )));
            }
        }
        x = end;
    }
    out.service_words = (0..n)
        .map(|i| service_word(abstraction, &out, samples, i))
        .collect::<Result<_, _>>()?;
    Ok(out)
}

/// The services of the region of `S` containing `x` for `agent`.
fn services_at<C: Coupling>(
    abstraction: &Abstraction<C>,
    agent: usize,
    x: &[f64],
) -> BTreeSet<String> {
    abstraction
        .cells()
        .decomposition()
        .regions()
        .iter()
        .find(|r| r.bounds.contains(x))
        .and_then(|r| r.services.get(&agent).cloned())
        .unwrap_or_default()
}

/// Agent `i`'s service word: at `kδt`, the services where the agent is.
fn service_word<C: Coupling>(
    abstraction: &Abstraction<C>,
    lp: &ClosedLoop,
    samples: usize,
    i: usize,
) -> Result<TimedWord, SynthesisError> {
    let dim = abstraction.coupling().dim();
    let dt = exact(abstraction.discretization().dt)?;
    let letters: Vec<Letter> = (0..lp.horizon.steps())
        .map(|k| {
            let x = &lp.states[k * samples][i * dim..(i + 1) * dim];
            let time = dt
                .checked_mul_int(k as u64)
                .ok_or(SynthesisError::Overflow)?;
            Ok(Letter {
                props: services_at(abstraction, i, x),
                time,
            })
        })
        .collect::<Result<_, SynthesisError>>()?;
    let mut prefix = letters;
    let cycle = prefix.split_off(lp.horizon.prefix);
    let period = dt
        .checked_mul_int(lp.horizon.period as u64)
        .ok_or(SynthesisError::Overflow)?;
    TimedWord::lasso(prefix, cycle, period).map_err(|e| SynthesisError::Bug(e.to_string()))
}

/// Checks every agent's service word against its formula with the monitor.
///
/// # Errors
/// [`SynthesisError::Bug`] naming the first agent whose word does not
/// satisfy its formula (or that the monitor cannot decide).
pub fn verify(
    closed_loop: &ClosedLoop,
    formulas: &[Formula],
    semantics: Semantics,
) -> Result<(), SynthesisError> {
    for (i, (word, f)) in closed_loop.service_words.iter().zip(formulas).enumerate() {
        let verdict = Monitor::new(f, semantics).check(word);
        if verdict != Ok(Verdict::Satisfied) {
            let said = verdict.map_or_else(|e| e.to_string(), |v| v.name().to_string());
            return Err(SynthesisError::Bug(format!(
                "agent {}: the monitor says `{said}` for the service word of the continuous trajectory",
                i + 1
            )));
        }
    }
    Ok(())
}

/// The coupled team (6.2) with every agent under its law.
struct Team<'a, 'b, C: Coupling> {
    coupling: &'a C,
    laws: &'a [TransitionLaw<'b, C>],
    max_input: Vec<f64>,
}

impl<C: Coupling> System for Team<'_, '_, C> {
    type Error = std::convert::Infallible;

    fn dim(&self) -> usize {
        self.laws.len() * self.coupling.dim()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.coupling.dim();
        let graph = self.coupling.graph();
        let mut u = vec![0.0; n];
        let mut f = vec![0.0; n];
        for (i, law) in self.laws.iter().enumerate() {
            let nb: Vec<f64> = graph
                .neighbours(i)
                .iter()
                .flat_map(|&j| x[j * n..(j + 1) * n].iter().copied())
                .collect();
            let own = &x[i * n..(i + 1) * n];
            law.input(t, own, &nb, &mut u);
            self.coupling.drift(i, own, &nb, &mut f);
            let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
            self.max_input[i] = self.max_input[i].max(norm);
            for a in 0..n {
                dx[i * n + a] = f[a] + u[a];
            }
        }
    }
}
