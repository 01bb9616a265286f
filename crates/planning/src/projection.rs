//! Projection of an accepting lasso of the global Büchi WTS onto the
//! agents' individual timed runs (Section 5.3.5) and onto the collective
//! timed word.
//!
//! Walking the lasso from its initial state at time 0, each step lets
//! `t_min` elapse; the agents whose transitions complete arrive at the
//! WTS states of their local targets. The anchor of the cycle is reached at
//! `T0` (the prefix duration) and again at `T0 + C`: an agent's arrivals in
//! `[T0, T0 + C)` form its cycle, with period `C`, and the arrivals at
//! `T0 + C` are the first ones of the next repetition. Every agent arrives in
//! every cycle (see [`crate::global`]), so no cycle is empty.

use std::collections::BTreeSet;

use mitl::word::{Letter, TimedWord, WordError};
use mitl::wts::{StateId, TimedRun, Wts};

use crate::global::GlobalProduct;
use crate::lasso::{normalise_lasso, Lasso};
use crate::local::LocalProduct;
use crate::scale::TickScale;

/// The projected plan: one timed run per agent and the collective word.
pub(crate) struct Projection {
    /// Each agent's timed run.
    pub runs: Vec<TimedRun>,
    /// The collective timed word as the product sees it.
    pub team_word: TimedWord,
    /// The prefix duration after normalisation, in ticks.
    pub prefix_ticks: u64,
    /// The cycle duration after normalisation, in ticks.
    pub cycle_ticks: u64,
}

/// What the agents are doing at one collective position: per agent, its
/// WTS state, the WTS transition under way and the ticks elapsed in it;
/// with the duration of the step that follows.
type Config = (Vec<(StateId, usize, u64)>, u64);

/// Projects `lasso` of `global` (times in ticks of `1/scale`), normalised:
/// the automata's states are dropped, then the cycle is rotated back over
/// prefix steps it repeats and cut to its shortest period, so that the
/// reported plan is the same set of runs in its shortest lasso form.
///
/// # Errors
/// A [`WordError`] only on time overflow.
pub(crate) fn project(
    global: &GlobalProduct,
    locals: &[&LocalProduct],
    systems: &[&Wts],
    lasso: &Lasso,
    scale: TickScale,
) -> Result<Projection, WordError> {
    let config = |&(v, a): &(u32, usize)| -> Config {
        let agents = (0..global.agents())
            .map(|i| {
                let part = global.agent(v, i);
                let origin = locals[i].move_origin(part.state, part.arc);
                (
                    locals[i].wts_state(part.state),
                    origin.transition,
                    part.elapsed,
                )
            })
            .collect();
        (agents, global.graph.succ[v as usize][a].delay)
    };
    let mut prefix: Vec<Config> = lasso.prefix.iter().map(config).collect();
    let mut cycle: Vec<Config> = lasso.cycle.iter().map(config).collect();
    normalise_lasso(&mut prefix, &mut cycle);
    let prefix_ticks = prefix.iter().map(|c| c.1).sum();
    let cycle_ticks = cycle.iter().map(|c| c.1).sum();
    let configs: Vec<Config> = prefix.into_iter().chain(cycle).collect();
    let weight = |i: usize, t: usize| {
        let w = systems[i].transitions()[t].weight;
        scale.whole_ticks(&w).ok_or(WordError::Overflow)
    };
    let n = global.agents();
    let mut visits: Vec<Vec<(StateId, u64)>> =
        (0..n).map(|i| vec![(configs[0].0[i].0, 0)]).collect();
    let mut positions: Vec<(usize, u64)> = vec![(0, 0)];
    let mut now = 0u64;
    for (k, (agents, delay)) in configs.iter().enumerate() {
        now += delay;
        if k + 1 == configs.len() {
            break;
        }
        for (i, &(_, t, elapsed)) in agents.iter().enumerate() {
            if weight(i, t)? - elapsed == *delay {
                visits[i].push((systems[i].transitions()[t].to, now));
            }
        }
        positions.push((k + 1, now));
    }
    let runs = visits
        .into_iter()
        .map(|v| {
            let cycle_start = v.partition_point(|&(_, t)| t < prefix_ticks);
            let timed = v.into_iter().map(|(s, t)| (s, scale.time(t))).collect();
            TimedRun::from_visits(timed, cycle_start, Some(scale.time(cycle_ticks)))
        })
        .collect();
    let mut letters: Vec<Letter> = positions
        .iter()
        .map(|&(k, t)| {
            let props: BTreeSet<String> = (0..n)
                .flat_map(|i| systems[i].label(configs[k].0[i].0).iter().cloned())
                .collect();
            Letter {
                props,
                time: scale.time(t),
            }
        })
        .collect();
    let split = positions.partition_point(|&(_, t)| t < prefix_ticks);
    let cycle_letters = letters.split_off(split);
    let team_word = TimedWord::lasso(letters, cycle_letters, scale.time(cycle_ticks))?;
    Ok(Projection {
        runs,
        team_word,
        prefix_ticks,
        cycle_ticks,
    })
}
