//! Raw scenario to validated [`Scenario`]: the model, the sets and the tube
//! design, then per agent the DFHOCP (4.17) with the tightened sets (4.18),
//! the neighbour sets (Section 4.2.2) and the coupling constraints, with
//! errors located in the file.

use std::ops::Range;

use control::decentralized::{neighbour_sets, Agent, FeedbackUpdate, Link, LoopSettings, Team};
use control::nmpc::{
    equilibrium_input, terminal_ingredients, Bounds, Dfhocp, DfhocpData, Horizon, TerminalDesign,
};
use control::tube::{tighten_pair, BoxSet, Region};
use dynamics::{Dopri5, Model};
use nalgebra::DMatrix;

use super::design::{read_designs, read_sets};
use super::model::{disturbance_fn, read_model, Order};
use super::raw::{RawFeedback, RawScenario, RawTerminal, RawWeight};
use super::Scenario;
use crate::input::{Located, Source};

/// Builds the [`Scenario`].
pub(super) fn build(source: &Source, raw: &RawScenario) -> Result<Scenario, Located> {
    let model = read_model(source, &raw.model)?;
    let (n, m) = (model.plant.state_dim(), model.plant.input_dim());
    let sets = read_sets(source, &raw.sets, model.order, n, m)?;
    let designs = read_designs(source, &model.plant, model.order, &sets, &raw.tube)?;
    let mut notes = designs.notes.clone();
    let sim = raw.simulation.get_ref();
    let h = *sim.sampling.get_ref();
    let duration = *sim.duration.get_ref();
    if !(h.is_finite() && h > 0.0) {
        return Err(source.error_at(
            sim.sampling.span(),
            format!("sampling must be positive, got {h}"),
        ));
    }
    if !(duration.is_finite() && duration >= h) {
        return Err(source.error_at(
            sim.duration.span(),
            format!("duration must be at least one period, got {duration}"),
        ));
    }
    let periods = (duration / h).round() as usize;
    if (periods as f64 * h - duration).abs() > 1e-9 * duration {
        notes.push(format!(
            "duration {duration} is not a multiple of h = {h}: {periods} periods run"
        ));
    }
    if *sim.horizon.get_ref() == 0 || sim.substeps == 0 {
        return Err(source.error_at(
            sim.horizon.span(),
            "horizon and substeps must be at least 1",
        ));
    }
    let design = &designs.used;
    let positions = match model.order {
        Order::First => n,
        Order::Second(p) => p,
    };
    let position: Vec<usize> = match &raw.team.position {
        Some(p) if !p.is_empty() && p.iter().all(|&c| (1..=n).contains(&c)) => {
            p.iter().map(|c| c - 1).collect()
        }
        Some(_) => {
            return Err(source.error_at(
                raw.model.span(),
                format!("team.position: components between 1 and {n}"),
            ))
        }
        None => (0..positions).collect(),
    };
    let (input_bounds, input_note) = inscribed(&design.tightened_input);
    notes.extend(input_note.map(|s| format!("tightened input set {s}")));
    let mut state_box = design.tightened_state.clone();
    if let Some(v) = &design.tightened_velocity {
        let (b, note) = inscribed(v);
        notes.extend(note.map(|s| format!("tightened velocity set {s}")));
        state_box.lo.extend(b.lower);
        state_box.hi.extend(b.upper);
    }
    let state_bounds = Bounds::new(state_box.lo.clone(), state_box.hi.clone());
    if raw.agents.is_empty() {
        return Err(source.error("the scenario needs at least one [[agents]] entry"));
    }
    let agents_raw: Vec<_> = raw.agents.iter().map(|a| a.get_ref()).collect();
    let mut initial = Vec::new();
    let mut targets = Vec::new();
    for a in &raw.agents {
        let (x0, xd) = agent_states(
            source,
            a.span(),
            &a.get_ref().initial,
            &a.get_ref().target,
            model.order,
            n,
        )?;
        initial.push(x0);
        targets.push(xd);
    }
    let labels: Vec<String> = agents_raw
        .iter()
        .enumerate()
        .map(|(i, a)| a.label.clone().unwrap_or_else(|| (i + 1).to_string()))
        .collect();
    let sensing: Vec<f64> = agents_raw
        .iter()
        .map(|a| a.sensing.or(raw.team.sensing).unwrap_or(0.0))
        .collect();
    let bodies: Vec<Option<f64>> = agents_raw
        .iter()
        .map(|a| a.body_radius.or(raw.team.body_radius))
        .collect();
    let pos = |x: &[f64]| position.iter().map(|&c| x[c]).collect::<Vec<f64>>();
    let initial_positions: Vec<Vec<f64>> = initial.iter().map(|x| pos(x)).collect();
    let neighbours = neighbour_sets(&initial_positions, &sensing);
    let connectivity = raw.team.connectivity.unwrap_or(true);
    let collision = raw.team.collision.unwrap_or(false);
    let horizon = Horizon {
        steps: *sim.horizon.get_ref(),
        step: h,
        substeps: sim.substeps,
    };
    let w = raw.weights.get_ref();
    let scale = if w.integral { h } else { 1.0 };
    let weight =
        |rw: &RawWeight, dim: usize, what: &str| matrix(source, raw.weights.span(), rw, dim, what);
    let q = weight(&w.q, n, "q")? * scale;
    let r = weight(&w.r, m, "r")? * scale;
    let p_given = match &w.p {
        Some(p) => weight(p, n, "p")?,
        None => weight(&w.q, n, "q")?,
    };
    let mut agents = Vec::new();
    let mut pairs = Vec::new();
    for (i, a) in raw.agents.iter().enumerate() {
        let at = |msg: String| source.error_at(a.span(), format!("agent {}: {msg}", labels[i]));
        let u_ref = match &w.input_reference {
            Some(u) if u.len() == m => u.clone(),
            Some(u) => {
                return Err(source.error_at(
                    raw.weights.span(),
                    format!(
                        "weights.input_reference has {} components, the model {m} inputs",
                        u.len()
                    ),
                ))
            }
            None => equilibrium_input(&model.plant, &targets[i], &vec![0.0; m]).map_err(|e| {
                at(format!(
                    "no equilibrium input at the target ({e}); give weights.input_reference"
                ))
            })?,
        };
        let (p, level) = match w.terminal {
            RawTerminal::None => (p_given.clone(), None),
            RawTerminal::QuasiInfinite => {
                let td = TerminalDesign {
                    horizon,
                    q: &q,
                    r: &r,
                    scaling: w.terminal_scaling,
                    input_bounds: &input_bounds,
                    state_bounds: Some(&state_bounds),
                };
                let t = terminal_ingredients(&model.plant, &td, &targets[i], &u_ref)
                    .map_err(|e| at(format!("terminal ingredients: {e}")))?;
                (t.p, Some(t.level))
            }
        };
        let ocp = Dfhocp::new(
            n,
            m,
            DfhocpData {
                horizon,
                target: targets[i].clone(),
                input_reference: u_ref,
                q: q.clone(),
                r: r.clone(),
                p,
                input_bounds: input_bounds.clone(),
                state_bounds: Some(state_bounds.clone()),
                terminal_level: level,
                position: position.clone(),
            },
        )
        .map_err(|e| at(format!("DFHOCP: {e}")))?;
        let mut links = Vec::new();
        for &j in &neighbours[i] {
            let body = |k: usize| bodies[k].unwrap_or(0.0);
            if collision && (bodies[i].is_none() || bodies[j].is_none()) {
                return Err(at("collision avoidance needs body_radius".into()));
            }
            let d = tighten_pair(sensing[i], body(i) + body(j), design.radius, design.radius)
                .map_err(|e| at(format!("neighbour {}: {e}", labels[j])))?;
            pairs.push((i, j, d));
            links.push(Link {
                neighbour: j,
                min_distance: collision.then_some(d.collision),
                max_distance: connectivity.then_some(d.connectivity),
            });
        }
        agents.push(Agent {
            label: labels[i].clone(),
            model: model.plant.clone(),
            disturbance: disturbance_fn(&model),
            ocp,
            feedback: design.feedback.clone(),
            initial: initial[i].clone(),
            links,
        });
    }
    check_data(
        &mut notes,
        &labels,
        &initial,
        &targets,
        &neighbours,
        &pairs,
        &position,
        &state_box,
        &sensing,
        &bodies,
    );
    let team = Team::new(agents).map_err(|e| source.error(e.to_string()))?;
    let settings = LoopSettings {
        periods,
        outputs_per_period: sim.outputs_per_period.max(1),
        integrator: Dopri5 {
            rtol: sim.rtol,
            atol: sim.atol,
            ..Dopri5::default()
        },
        feedback: match sim.feedback {
            RawFeedback::Continuous => FeedbackUpdate::Continuous,
            RawFeedback::Sampled => FeedbackUpdate::Sampled,
        },
        solver: Default::default(),
    };
    Ok(Scenario {
        name: raw.name.clone().unwrap_or_else(|| source.name.clone()),
        order: model.order,
        sets,
        designs,
        team,
        labels,
        neighbours,
        sensing,
        bodies,
        collision,
        connectivity,
        position,
        targets,
        settings,
        tolerance: sim.tube_tolerance,
        disturbance_bound: *raw.tube.get_ref().disturbance_bound.get_ref(),
        agent_spans: raw.agents.iter().map(|a| a.span()).collect(),
        notes,
    })
}

/// The box the DFHOCP uses for a tightened region: the region itself, or
/// for a ball of radius `R` in `m` dimensions the inscribed box `|z_j| ≤ R/√m`
/// (the solver takes boxes; a note says so).
fn inscribed(region: &Region) -> (Bounds, Option<String>) {
    match region {
        Region::Box(b) => (Bounds::new(b.lo.clone(), b.hi.clone()), None),
        Region::Ball { dim, radius } => {
            let half = radius / (*dim as f64).sqrt();
            (Bounds::symmetric(*dim, half), Some(format!("is the ball of radius {radius:.6}; the DFHOCP uses its inscribed box |z_j| <= {half:.6}")))
        }
    }
}

/// The initial state and target in the model's state: first order as
/// given; second order positions (and optionally velocities) with zero
/// target velocity.
fn agent_states(
    source: &Source,
    span: Range<usize>,
    initial: &[f64],
    target: &[f64],
    order: Order,
    n: usize,
) -> Result<(Vec<f64>, Vec<f64>), Located> {
    let err =
        |what: &str, need: String| source.error_at(span.clone(), format!("{what} needs {need}"));
    match order {
        Order::First => {
            if initial.len() != n {
                return Err(err("initial", format!("{n} components")));
            }
            if target.len() != n {
                return Err(err("target", format!("{n} components")));
            }
            Ok((initial.to_vec(), target.to_vec()))
        }
        Order::Second(p) => {
            let x0 = match initial.len() {
                l if l == p => initial
                    .iter()
                    .copied()
                    .chain(std::iter::repeat_n(0.0, p))
                    .collect(),
                l if l == 2 * p => initial.to_vec(),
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
            Ok((
                x0,
                target
                    .iter()
                    .copied()
                    .chain(std::iter::repeat_n(0.0, p))
                    .collect(),
            ))
        }
    }
}

/// A weight as a matrix: a number times `I`, a diagonal, or a full matrix.
fn matrix(
    source: &Source,
    span: Range<usize>,
    w: &RawWeight,
    dim: usize,
    what: &str,
) -> Result<DMatrix<f64>, Located> {
    let bad = |msg: String| source.error_at(span.clone(), format!("weights.{what}: {msg}"));
    match w {
        RawWeight::Scalar(s) => Ok(DMatrix::identity(dim, dim) * *s),
        RawWeight::Diagonal(d) if d.len() == dim => Ok(DMatrix::from_diagonal(
            &nalgebra::DVector::from_vec(d.clone()),
        )),
        RawWeight::Matrix(rows) if rows.len() == dim && rows.iter().all(|r| r.len() == dim) => Ok(
            DMatrix::from_row_iterator(dim, dim, rows.iter().flatten().copied()),
        ),
        _ => Err(bad(format!(
            "need a number, {dim} diagonal entries or a {dim} x {dim} matrix"
        ))),
    }
}

/// Notes on data the thesis's assumptions need: (4.6), Definition 4.1 for
/// the tightened distances, initial states inside the tightened set.
#[allow(clippy::too_many_arguments)]
fn check_data(
    notes: &mut Vec<String>,
    labels: &[String],
    initial: &[Vec<f64>],
    targets: &[Vec<f64>],
    neighbours: &[Vec<usize>],
    pairs: &[(usize, usize, control::tube::PairDistances)],
    position: &[usize],
    state: &BoxSet,
    sensing: &[f64],
    bodies: &[Option<f64>],
) {
    let pos = |x: &[f64]| position.iter().map(|&c| x[c]).collect::<Vec<f64>>();
    for (i, x0) in initial.iter().enumerate() {
        if !state.contains(x0, 1e-12) {
            notes.push(format!(
                "agent {}: the initial state {x0:?} lies outside the tightened state set",
                labels[i]
            ));
        }
        let widest = bodies
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, b)| b.unwrap_or(0.0) + bodies[i].unwrap_or(0.0))
            .fold(0.0, f64::max);
        if sensing[i] > 0.0 && bodies[i].is_some() && sensing[i] <= widest {
            notes.push(format!("agent {}: sensing radius {} does not exceed the largest r_i + r_j = {widest} (4.6)", labels[i], sensing[i]));
        }
        if neighbours[i].is_empty() && sensing[i] > 0.0 && initial.len() > 1 {
            notes.push(format!(
                "agent {} has no neighbour within its sensing radius at t = 0",
                labels[i]
            ));
        }
    }
    for &(i, j, d) in pairs {
        let dist = control::decentralized::distance(&pos(&targets[i]), &pos(&targets[j]));
        if dist >= d.connectivity {
            notes.push(format!("targets of agents {} and {} are {dist:.4} apart, not below the tightened connectivity distance {:.4} (Definition 4.1 with the tubes)", labels[i], labels[j], d.connectivity));
        }
    }
}
