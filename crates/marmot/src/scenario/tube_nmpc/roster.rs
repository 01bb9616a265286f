//! The `[team]` table and the `[[agents]]` entries: labels, initial states
//! and targets in the model's state, sensing and body radii, the position
//! components, and the neighbour sets `N_i` at `t = 0` (Section 4.2.2).

use std::ops::Range;

use control::decentralized::neighbour_sets;
use toml::Spanned;

use super::model::Order;
use super::raw::{RawScenario, RawTeam};
use crate::input::{Located, Source};

/// The agents as the file lists them, in priority (label) order.
pub(super) struct Roster {
    pub(super) labels: Vec<String>,
    pub(super) initial: Vec<Vec<f64>>,
    pub(super) targets: Vec<Vec<f64>>,
    pub(super) sensing: Vec<f64>,
    pub(super) bodies: Vec<Option<f64>>,
    pub(super) neighbours: Vec<Vec<usize>>,
    pub(super) position: Vec<usize>,
    pub(super) connectivity: bool,
    pub(super) collision: bool,
    pub(super) spans: Vec<Range<usize>>,
}

impl Roster {
    /// The position components of a state.
    pub(super) fn position_of(&self, x: &[f64]) -> Vec<f64> {
        self.position.iter().map(|&c| x[c]).collect()
    }
}

/// Reads `[team]` and `[[agents]]` for a model with `order` and `n` states.
pub(super) fn read_roster(
    source: &Source,
    raw: &RawScenario,
    order: Order,
    n: usize,
) -> Result<Roster, Located> {
    if raw.agents.is_empty() {
        return Err(source.error("the scenario needs at least one [[agents]] entry"));
    }
    let default = RawTeam::default();
    let team = raw.team.as_ref().map_or(&default, Spanned::get_ref);
    let position = read_position(source, raw.team.as_ref(), order, n)?;
    let mut initial = Vec::new();
    let mut targets = Vec::new();
    for a in &raw.agents {
        let (x0, xd) = agent_states(source, a, order, n)?;
        initial.push(x0);
        targets.push(xd);
    }
    let agents: Vec<_> = raw.agents.iter().map(Spanned::get_ref).collect();
    let sensing: Vec<f64> = agents
        .iter()
        .map(|a| a.sensing.or(team.sensing).unwrap_or(0.0))
        .collect();
    let positions: Vec<Vec<f64>> = initial
        .iter()
        .map(|x| position.iter().map(|&c| x[c]).collect())
        .collect();
    Ok(Roster {
        labels: agents
            .iter()
            .enumerate()
            .map(|(i, a)| a.label.clone().unwrap_or_else(|| (i + 1).to_string()))
            .collect(),
        neighbours: neighbour_sets(&positions, &sensing),
        bodies: agents
            .iter()
            .map(|a| a.body_radius.or(team.body_radius))
            .collect(),
        sensing,
        initial,
        targets,
        position,
        connectivity: team.connectivity.unwrap_or(true),
        collision: team.collision.unwrap_or(false),
        spans: raw.agents.iter().map(Spanned::span).collect(),
    })
}

/// `team.position` (from 1) or the default: every state of a first-order
/// model, the positions of a second-order one.
fn read_position(
    source: &Source,
    team: Option<&Spanned<RawTeam>>,
    order: Order,
    n: usize,
) -> Result<Vec<usize>, Located> {
    let given = team.and_then(|t| t.get_ref().position.as_ref().map(|p| (p, t.span())));
    match given {
        Some((p, _)) if !p.is_empty() && p.iter().all(|&c| (1..=n).contains(&c)) => {
            Ok(p.iter().map(|c| c - 1).collect())
        }
        Some((_, span)) => Err(source.error_at(
            span,
            format!("team.position: give state components between 1 and {n}"),
        )),
        None => Ok(match order {
            Order::First => (0..n).collect(),
            Order::Second(p) => (0..p).collect(),
        }),
    }
}

/// The initial state and target in the model's state: first order as
/// given; second order positions (and optionally velocities), with zero
/// target velocity.
fn agent_states(
    source: &Source,
    agent: &Spanned<super::raw::RawAgent>,
    order: Order,
    n: usize,
) -> Result<(Vec<f64>, Vec<f64>), Located> {
    let (initial, target) = (&agent.get_ref().initial, &agent.get_ref().target);
    let err =
        |what: &str, need: String| source.error_at(agent.span(), format!("{what} needs {need}"));
    match order {
        Order::First => {
            if initial.len() != n {
                return Err(err("initial", format!("{n} components")));
            }
            if target.len() != n {
                return Err(err("target", format!("{n} components")));
            }
            Ok((initial.clone(), target.clone()))
        }
        Order::Second(p) => {
            let x0 = match initial.len() {
                l if l == p => initial
                    .iter()
                    .copied()
                    .chain(std::iter::repeat_n(0.0, p))
                    .collect(),
                l if l == 2 * p => initial.clone(),
                _ => {
                    return Err(err(
                        "initial",
                        format!("{p} positions, or {} positions and velocities", 2 * p),
                    ))
                }
            };
            if target.len() != p {
                return Err(err("target", format!("{p} positions")));
            }
            let xd = target
                .iter()
                .copied()
                .chain(std::iter::repeat_n(0.0, p))
                .collect();
            Ok((x0, xd))
        }
    }
}
