//! Raw scenario to validated [`Scenario`]: the model, the sets and the tube
//! design, the roster, then per agent the DFHOCP (4.17) with the tightened
//! sets (4.18) and the coupling constraints (4.16) to its neighbours, with
//! errors located in the file.

use std::ops::Range;

use control::decentralized::{Agent, FeedbackUpdate, Link, LoopSettings, Team};
use control::nmpc::{
    equilibrium_input, terminal_ingredients, Bounds, Dfhocp, DfhocpData, Horizon, NmpcError,
    TerminalDesign,
};
use control::tube::{tighten_pair, PairDistances, Region, TubeDesign};
use dynamics::models::Plant;
use dynamics::{Dopri5, Model};
use nalgebra::{DMatrix, DVector};

use super::design::{read_designs, read_sets, Designs, Sets};
use super::model::{disturbance_fn, read_model, BuiltModel};
use super::raw::{
    RawFeedback, RawScenario, RawSimulation, RawTerminal, RawWeight, RawWeights, MAX_HORIZON,
    MAX_PERIODS, MAX_TRACE_MB,
};
use super::roster::{read_roster, Roster};
use super::Scenario;
use crate::input::number::{self, Need};
use crate::input::{Located, Source};

/// Builds the [`Scenario`].
pub(super) fn build(source: &Source, raw: &RawScenario) -> Result<Scenario, Located> {
    let model = read_model(source, &raw.model)?;
    let (n, m) = (model.plant.state_dim(), model.plant.input_dim());
    let mut timing_notes = Vec::new();
    let (horizon, periods) = read_timing(source, &raw.simulation, &mut timing_notes)?;
    check_numbers(source, raw)?;
    let sets = read_sets(source, &raw.sets, model.order, n, m)?;
    let designs = read_designs(source, &model.plant, model.order, &sets, &raw.tube)?;
    let mut notes = designs.notes.clone();
    notes.extend(timing_notes);
    let roster = read_roster(source, raw, model.order, n)?;
    check_trace_size(source, &raw.simulation, periods, roster.labels.len(), n, m)?;
    let weights = read_weights(source, raw, horizon.step, n, m)?;
    let own = own_models(source, raw, &model, &sets, &roster, &mut notes)?;
    let design_of = |i: usize| own[i].as_ref().map_or(&designs.used, |(_, d)| &d.used);
    let mut agents = Vec::new();
    let mut pairs = Vec::new();
    let mut state_bounds = Vec::new();
    for (i, agent_own) in own.iter().enumerate() {
        let at = |msg: String| {
            source.error_at(
                roster.spans[i].clone(),
                format!("agent {}: {msg}", roster.labels[i]),
            )
        };
        let agent_model = agent_own.as_ref().map_or(&model, |(m, _)| m);
        let mut agent_notes = Vec::new();
        let bounds = dfhocp_bounds(design_of(i), &mut agent_notes);
        if i == 0 || agent_own.is_some() {
            notes.extend(agent_notes);
        }
        let ocp = agent_ocp(&agent_model.plant, &weights, &bounds, horizon, &roster, i).map_err(
            |(msg, component)| {
                let raw_model = raw.agents[i].get_ref().model.as_ref().unwrap_or(&raw.model);
                match component.and_then(|c| expression_of(raw_model, model.order, c)) {
                    Some((span, text)) => source.error_at(
                        span,
                        format!(
                            "agent {}: {msg} (the expression `{text}`)",
                            roster.labels[i]
                        ),
                    ),
                    None => at(msg),
                }
            },
        )?;
        let radii: Vec<f64> = (0..roster.labels.len())
            .map(|j| design_of(j).radius)
            .collect();
        let links = agent_links(&roster, &radii, i, &mut pairs).map_err(at)?;
        agents.push(Agent {
            label: roster.labels[i].clone(),
            model: agent_model.plant.clone(),
            disturbance: disturbance_fn(agent_model),
            ocp,
            feedback: design_of(i).feedback.clone(),
            initial: roster.initial[i].clone(),
            links,
        });
        state_bounds.push(bounds.state);
    }
    check_data(&mut notes, &roster, &pairs, &state_bounds);
    let targets_outside = targets_outside(&sets, &roster);
    for &i in &targets_outside {
        notes.push(format!(
            "agent {}: the target {:?} lies outside the state set (sets.state): the state constraint keeps the agent from reaching it, so the result speaks of the constraints and the tube only, not of reaching the target",
            roster.labels[i], roster.targets[i]
        ));
    }
    let team = Team::new(agents).map_err(|e| source.error(e.to_string()))?;
    Ok(Scenario {
        name: raw.name.clone().unwrap_or_else(|| source.name.clone()),
        order: model.order,
        sets,
        designs,
        own_designs: own.into_iter().map(|o| o.map(|(_, d)| d)).collect(),
        team,
        settings: loop_settings(raw.simulation.get_ref(), periods),
        tolerance: raw.simulation.get_ref().tube_tolerance,
        disturbance_bound: *raw.tube.get_ref().disturbance_bound.get_ref(),
        roster,
        notes,
        targets_outside,
    })
}

/// The agents whose target (its first-order state, or its positions) lies
/// outside `sets.state`.
fn targets_outside(sets: &Sets, roster: &Roster) -> Vec<usize> {
    let b = &sets.state;
    (0..roster.targets.len())
        .filter(|&i| {
            let t = &roster.targets[i];
            !(t.iter()
                .zip(b.lo.iter().zip(&b.hi))
                .all(|(x, (l, h))| l <= x && x <= h))
        })
        .collect()
}

/// Range checks of the numbers the other readers take as given: the
/// model's parameters, the tube's constants, the team's radii, the agents'
/// states, the weights' input reference.
fn check_numbers(source: &Source, raw: &RawScenario) -> Result<(), Located> {
    let models = std::iter::once(&raw.model)
        .chain(raw.agents.iter().filter_map(|a| a.get_ref().model.as_ref()));
    for model in models {
        for (name, &v) in &model.get_ref().params {
            number::check(
                source,
                model.span(),
                &format!("params.{name}"),
                v,
                Need::Finite,
            )?;
        }
    }
    let tubes = std::iter::once(&raw.tube)
        .chain(raw.agents.iter().filter_map(|a| a.get_ref().tube.as_ref()));
    for tube in tubes {
        let (t, span) = (tube.get_ref(), tube.span());
        let bound = &t.disturbance_bound;
        number::check(
            source,
            bound.span(),
            "tube.disturbance_bound",
            *bound.get_ref(),
            Need::NonNegative,
        )?;
        for (key, value) in [
            ("gain", t.gain),
            ("rho", t.rho),
            ("radius", t.radius),
            ("lipschitz", t.lipschitz),
            ("j_lower", t.j_lower),
            ("lipschitz_position", t.lipschitz_position),
            ("lipschitz_velocity", t.lipschitz_velocity),
            ("g_lower", t.g_lower),
        ] {
            number::check_opt(
                source,
                span.clone(),
                &format!("tube.{key}"),
                value,
                Need::Positive,
            )?;
        }
        if let Some(s) = &t.feedback_directions {
            number::check_all(
                source,
                span.clone(),
                "tube.feedback_directions",
                s,
                Need::Finite,
            )?;
        }
    }
    if let Some(team) = &raw.team {
        let (t, span) = (team.get_ref(), team.span());
        number::check_opt(
            source,
            span.clone(),
            "team.sensing",
            t.sensing,
            Need::Positive,
        )?;
        number::check_opt(
            source,
            span,
            "team.body_radius",
            t.body_radius,
            Need::Positive,
        )?;
    }
    for (i, agent) in raw.agents.iter().enumerate() {
        let (a, span) = (agent.get_ref(), agent.span());
        let key = |k: &str| format!("agents[{}].{k}", i + 1);
        number::check_opt(
            source,
            span.clone(),
            &key("sensing"),
            a.sensing,
            Need::Positive,
        )?;
        number::check_opt(
            source,
            span.clone(),
            &key("body_radius"),
            a.body_radius,
            Need::Positive,
        )?;
        number::check_all(
            source,
            span.clone(),
            &key("initial"),
            &a.initial,
            Need::Finite,
        )?;
        number::check_all(source, span, &key("target"), &a.target, Need::Finite)?;
    }
    if let Some(u) = &raw.weights.get_ref().input_reference {
        number::check_all(
            source,
            raw.weights.span(),
            "weights.input_reference",
            u,
            Need::Finite,
        )?;
    }
    Ok(())
}

/// The agents' own models and tube designs (Remark 4.9), where given: the
/// same dimensions and order as `[model]`, the same sets, the agent's
/// `tube` or the shared one.
fn own_models(
    source: &Source,
    raw: &RawScenario,
    shared: &BuiltModel,
    sets: &Sets,
    roster: &Roster,
    notes: &mut Vec<String>,
) -> Result<Vec<Option<(BuiltModel, Designs)>>, Located> {
    let dims = |m: &BuiltModel| (m.order, m.plant.state_dim(), m.plant.input_dim());
    let mut out = Vec::new();
    for (i, a) in raw.agents.iter().enumerate() {
        let a = a.get_ref();
        if a.model.is_none() && a.tube.is_none() {
            out.push(None);
            continue;
        }
        let model = match &a.model {
            Some(m) => read_model(source, m)?,
            None => read_model(source, &raw.model)?,
        };
        if dims(&model) != dims(shared) {
            let span = a
                .model
                .as_ref()
                .map_or(roster.spans[i].clone(), |m| m.span());
            let msg = format!(
                "agent {}: its model has {} states and {} inputs (order {:?}), [model] has {} and {} (order {:?}): the sets are shared",
                roster.labels[i], model.plant.state_dim(), model.plant.input_dim(), model.order,
                shared.plant.state_dim(), shared.plant.input_dim(), shared.order
            );
            return Err(source.error_at(span, msg));
        }
        let tube = a.tube.as_ref().unwrap_or(&raw.tube);
        let designs = read_designs(source, &model.plant, model.order, sets, tube)?;
        notes.extend(
            designs
                .notes
                .iter()
                .map(|n| format!("agent {}: {n}", roster.labels[i])),
        );
        out.push(Some((model, designs)));
    }
    Ok(out)
}

/// `h`, `N`, substeps and the number of periods of `[simulation]`.
fn read_timing(
    source: &Source,
    simulation: &toml::Spanned<RawSimulation>,
    notes: &mut Vec<String>,
) -> Result<(Horizon, usize), Located> {
    let sim = simulation.get_ref();
    let (h, duration) = (*sim.sampling.get_ref(), *sim.duration.get_ref());
    if !(h.is_finite() && h > 0.0) {
        let msg = format!("sampling must be positive, got {h}");
        return Err(source.error_at(sim.sampling.span(), msg));
    }
    if !(duration.is_finite() && duration >= h) {
        let msg = format!("duration must be at least one period, got {duration}");
        return Err(source.error_at(sim.duration.span(), msg));
    }
    let span = simulation.span();
    if *sim.horizon.get_ref() == 0 || sim.substeps == 0 {
        let msg = "horizon and substeps must be at least 1";
        return Err(source.error_at(sim.horizon.span(), msg));
    }
    let steps = sim.horizon.get_ref().saturating_mul(sim.substeps);
    if steps > sim.max_horizon {
        let msg = format!(
            "horizon {} x substeps {} = {steps} RK4 steps per horizon exceeds the limit of {} (simulation.max_horizon raises it; default {MAX_HORIZON})",
            sim.horizon.get_ref(), sim.substeps, sim.max_horizon
        );
        return Err(source.error_at(sim.horizon.span(), msg));
    }
    let ratio = (duration / h).round();
    if ratio > sim.max_periods as f64 {
        let msg = format!(
            "duration {duration} / sampling {h} = {ratio} periods exceeds the limit of {} (simulation.max_periods raises it; default {MAX_PERIODS})",
            sim.max_periods
        );
        return Err(source.error_at(sim.duration.span(), msg));
    }
    number::check(
        source,
        span.clone(),
        "simulation.rtol",
        sim.rtol,
        Need::Positive,
    )?;
    number::check(
        source,
        span.clone(),
        "simulation.atol",
        sim.atol,
        Need::Positive,
    )?;
    number::check(
        source,
        span.clone(),
        "simulation.tube_tolerance",
        sim.tube_tolerance,
        Need::NonNegative,
    )?;
    if sim.outputs_per_period == 0 {
        return Err(source.error_at(span, "`simulation.outputs_per_period` must be at least 1"));
    }
    let periods = ratio as usize;
    if (periods as f64 * h - duration).abs() > 1e-9 * duration {
        notes.push(format!(
            "duration {duration} is not a multiple of h = {h}: {periods} periods run"
        ));
    }
    let horizon = Horizon {
        steps: *sim.horizon.get_ref(),
        step: h,
        substeps: sim.substeps,
    };
    Ok((horizon, periods))
}

/// Refuses a run whose recorded trace would exceed `simulation.max_trace_mb`:
/// per sample and agent five vectors (states, nominal states, inputs,
/// nominal inputs, disturbances), per period and agent one solve record.
fn check_trace_size(
    source: &Source,
    simulation: &toml::Spanned<RawSimulation>,
    periods: usize,
    agents: usize,
    n: usize,
    m: usize,
) -> Result<(), Located> {
    let sim = simulation.get_ref();
    let samples = periods as f64 * sim.outputs_per_period as f64 + 1.0;
    let per_sample = 8.0 + agents as f64 * (5.0 * 40.0 + 8.0 * (3 * n + 2 * m) as f64);
    let bytes = samples * per_sample + (periods * agents) as f64 * 64.0;
    let mib = bytes / (1024.0 * 1024.0);
    if mib > sim.max_trace_mb as f64 {
        let msg = format!(
            "the traces of {periods} periods x {} outputs_per_period x {agents} agents would take about {mib:.0} MiB, above the limit of {} MiB (simulation.max_trace_mb raises it; default {MAX_TRACE_MB})",
            sim.outputs_per_period, sim.max_trace_mb
        );
        return Err(source.error_at(simulation.span(), msg));
    }
    Ok(())
}

fn loop_settings(sim: &RawSimulation, periods: usize) -> LoopSettings {
    LoopSettings {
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
    }
}

/// The boxes the DFHOCP imposes: the tightened input set and the tightened
/// state (and velocity) set of (4.18) / (D.15).
pub(super) struct DfhocpBounds {
    pub(super) input: Bounds,
    pub(super) state: Bounds,
}

fn dfhocp_bounds(design: &TubeDesign, notes: &mut Vec<String>) -> DfhocpBounds {
    let (input, note) = inscribed(&design.tightened_input);
    notes.extend(note.map(|s| format!("tightened input set {s}")));
    let mut state = Bounds::new(
        design.tightened_state.lo.clone(),
        design.tightened_state.hi.clone(),
    );
    if let Some(v) = &design.tightened_velocity {
        let (b, note) = inscribed(v);
        notes.extend(note.map(|s| format!("tightened velocity set {s}")));
        state.lower.extend(b.lower);
        state.upper.extend(b.upper);
    }
    DfhocpBounds { input, state }
}

/// The box the DFHOCP uses for a tightened region: the region itself, or
/// for a ball of radius `R` in `m` dimensions the inscribed box `|z_j| ≤ R/√m`
/// (the solver takes boxes; a note says so).
fn inscribed(region: &Region) -> (Bounds, Option<String>) {
    match region {
        Region::Box(b) => (Bounds::new(b.lo.clone(), b.hi.clone()), None),
        Region::Ball { dim, radius } => {
            let half = radius / (*dim as f64).sqrt();
            let note = format!(
                "is the ball of radius {radius:.6}; the DFHOCP uses its inscribed box |z_j| <= {half:.6}"
            );
            (Bounds::symmetric(*dim, half), Some(note))
        }
    }
}

/// `[weights]` as matrices: `Q`, `R` (times `h` for the integral), `P`.
struct Weights<'a> {
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    p: DMatrix<f64>,
    raw: &'a RawWeights,
}

fn read_weights<'a>(
    source: &Source,
    raw: &'a RawScenario,
    h: f64,
    n: usize,
    m: usize,
) -> Result<Weights<'a>, Located> {
    let w = raw.weights.get_ref();
    let span = raw.weights.span();
    let scale = if w.integral { h } else { 1.0 };
    let weight =
        |rw: &RawWeight, dim: usize, what: &str| matrix(source, span.clone(), rw, dim, what);
    if let Some(u) = w.input_reference.as_ref().filter(|u| u.len() != m) {
        let msg = format!(
            "weights.input_reference has {} components, the model {m} inputs",
            u.len()
        );
        return Err(source.error_at(span, msg));
    }
    Ok(Weights {
        q: weight(&w.q, n, "q")? * scale,
        r: weight(&w.r, m, "r")? * scale,
        p: weight(w.p.as_ref().unwrap_or(&w.q), n, "p")?,
        raw: w,
    })
}

/// A weight as a matrix: a number times `I`, a diagonal, or a full matrix.
fn matrix(
    source: &Source,
    span: Range<usize>,
    w: &RawWeight,
    dim: usize,
    what: &str,
) -> Result<DMatrix<f64>, Located> {
    match w {
        RawWeight::Scalar(s) => Ok(DMatrix::identity(dim, dim) * *s),
        RawWeight::Diagonal(d) if d.len() == dim => {
            Ok(DMatrix::from_diagonal(&DVector::from_vec(d.clone())))
        }
        RawWeight::Matrix(rows) if rows.len() == dim && rows.iter().all(|r| r.len() == dim) => Ok(
            DMatrix::from_row_iterator(dim, dim, rows.iter().flatten().copied()),
        ),
        _ => Err(source.error_at(
            span,
            format!(
                "weights.{what}: need a number, {dim} diagonal entries or a {dim} x {dim} matrix"
            ),
        )),
    }
}

/// The expression of `[model]` that gives state equation `component`: `f`'s
/// entry (first order) or `field`'s (second order, the velocity equations);
/// `None` for built-in models and the position equations `ẋ = v`.
fn expression_of(
    raw: &toml::Spanned<super::raw::RawModel>,
    order: super::model::Order,
    component: usize,
) -> Option<(Range<usize>, String)> {
    let m = raw.get_ref();
    let entry = match order {
        super::model::Order::First => m.f.as_ref()?.get_ref().get(component)?,
        super::model::Order::Second(n) => {
            m.field.as_ref()?.get_ref().get(component.checked_sub(n)?)?
        }
    };
    Some((entry.span(), entry.get_ref().clone()))
}

/// Agent `i`'s DFHOCP (4.17): the cost centred on the target and the input
/// reference, the tightened boxes, the terminal ingredients if asked.
fn agent_ocp(
    plant: &Plant,
    w: &Weights<'_>,
    bounds: &DfhocpBounds,
    horizon: Horizon,
    roster: &Roster,
    i: usize,
) -> Result<Dfhocp, (String, Option<usize>)> {
    let spec = OcpSpec {
        horizon,
        target: &roster.targets[i],
        input_reference: w.raw.input_reference.as_deref(),
        q: &w.q,
        r: &w.r,
        p: &w.p,
        input_bounds: &bounds.input,
        state_bounds: Some(&bounds.state),
        terminal_scaling: match w.raw.terminal {
            RawTerminal::None => None,
            RawTerminal::QuasiInfinite => Some(w.raw.terminal_scaling),
        },
        position: roster.position.clone(),
    };
    dfhocp(plant, &spec)
}

/// What one DFHOCP (4.17) is made of besides its plant, as a tube-nmpc
/// scenario states it (`[weights]`, the tightened sets (4.18), the target).
#[derive(Clone, Debug)]
pub struct OcpSpec<'a> {
    /// `N`, `h` and the RK4 substeps.
    pub horizon: Horizon,
    /// The desired state `x_d`.
    pub target: &'a [f64],
    /// The input the stage cost is centred on; `None`: the equilibrium input
    /// at the target (`weights.input_reference`).
    pub input_reference: Option<&'a [f64]>,
    /// `Q` and `R` as the cost uses them (the scenario multiplies them by
    /// `h` when `weights.integral`), and `P`.
    pub q: &'a DMatrix<f64>,
    /// The stage input weight.
    pub r: &'a DMatrix<f64>,
    /// The terminal weight (replaced by the quasi-infinite one when asked).
    pub p: &'a DMatrix<f64>,
    /// The input box `Ū`.
    pub input_bounds: &'a Bounds,
    /// The state box of `Ē`, if any.
    pub state_bounds: Option<&'a Bounds>,
    /// `Some(scaling)`: quasi-infinite terminal ingredients
    /// (`weights.terminal = "quasi-infinite"`, `terminal_scaling`).
    pub terminal_scaling: Option<f64>,
    /// The state components of the position (distance constraints).
    pub position: Vec<usize>,
}

/// The DFHOCP (4.17) of `spec` for `plant`, as the tube-nmpc kind builds
/// every agent's; the error names the state equation it concerns when a
/// value is not finite there.
///
/// # Errors
/// No equilibrium input at the target (without an input reference), failed
/// terminal ingredients, or data [`Dfhocp::new`] refuses.
pub fn dfhocp(plant: &Plant, spec: &OcpSpec<'_>) -> Result<Dfhocp, (String, Option<usize>)> {
    let (n, m) = (plant.state_dim(), plant.input_dim());
    let non_finite = |e: &NmpcError| match e {
        NmpcError::NonFinite { component, .. } => Some(*component),
        _ => None,
    };
    let u_ref = match spec.input_reference {
        Some(u) => u.to_vec(),
        None => {
            equilibrium_input(plant, spec.target, &vec![0.0; m]).map_err(|e| {
                match non_finite(&e) {
                    Some(c) => (format!("at the target: {e}"), Some(c)),
                    None => (
                        format!(
                        "no equilibrium input at the target ({e}); give weights.input_reference"
                    ),
                        None,
                    ),
                }
            })?
        }
    };
    let (p, level) = match spec.terminal_scaling {
        None => (spec.p.clone(), None),
        Some(scaling) => {
            let design = TerminalDesign {
                horizon: spec.horizon,
                q: spec.q,
                r: spec.r,
                scaling,
                input_bounds: spec.input_bounds,
                state_bounds: spec.state_bounds,
            };
            let t = terminal_ingredients(plant, &design, spec.target, &u_ref)
                .map_err(|e| (format!("terminal ingredients: {e}"), non_finite(&e)))?;
            (t.p, Some(t.level))
        }
    };
    let data = DfhocpData {
        horizon: spec.horizon,
        target: spec.target.to_vec(),
        input_reference: u_ref,
        q: spec.q.clone(),
        r: spec.r.clone(),
        p,
        input_bounds: spec.input_bounds.clone(),
        state_bounds: spec.state_bounds.cloned(),
        terminal_level: level,
        position: spec.position.clone(),
    };
    Dfhocp::new(n, m, data).map_err(|e| (format!("DFHOCP: {e}"), None))
}

/// Agent `i`'s coupling constraints to each `j ∈ N_i`, tightened by both
/// tubes; the pairs are collected for the data checks.
fn agent_links(
    roster: &Roster,
    radii: &[f64],
    i: usize,
    pairs: &mut Vec<(usize, usize, PairDistances)>,
) -> Result<Vec<Link>, String> {
    let body = |k: usize| roster.bodies[k].unwrap_or(0.0);
    let mut links = Vec::new();
    for &j in &roster.neighbours[i] {
        if roster.collision && (roster.bodies[i].is_none() || roster.bodies[j].is_none()) {
            return Err("collision avoidance needs body_radius".into());
        }
        let d = tighten_pair(roster.sensing[i], body(i) + body(j), radii[i], radii[j])
            .map_err(|e| format!("neighbour {}: {e}", roster.labels[j]))?;
        pairs.push((i, j, d));
        links.push(Link {
            neighbour: j,
            min_distance: roster.collision.then_some(d.collision),
            max_distance: roster.connectivity.then_some(d.connectivity),
        });
    }
    Ok(links)
}

/// Notes on data the thesis's assumptions need: initial states inside the
/// tightened set, (4.6), neighbours at `t = 0`, Definition 4.1 for the
/// tightened connectivity distances.
fn check_data(
    notes: &mut Vec<String>,
    roster: &Roster,
    pairs: &[(usize, usize, PairDistances)],
    states: &[Bounds],
) {
    let labels = &roster.labels;
    for (i, x0) in roster.initial.iter().enumerate() {
        let state = &states[i];
        let inside = x0
            .iter()
            .zip(state.lower.iter().zip(&state.upper))
            .all(|(x, (l, h))| l <= x && x <= h);
        if !inside {
            notes.push(format!(
                "agent {}: the initial state {x0:?} lies outside the tightened state set",
                labels[i]
            ));
        }
        let widest = (0..labels.len())
            .filter(|&j| j != i)
            .map(|j| roster.bodies[i].unwrap_or(0.0) + roster.bodies[j].unwrap_or(0.0))
            .fold(0.0, f64::max);
        let sensing = roster.sensing[i];
        if sensing > 0.0 && roster.bodies[i].is_some() && sensing <= widest {
            notes.push(format!(
                "agent {}: sensing radius {sensing} does not exceed the largest r_i + r_j = {widest} (4.6)",
                labels[i]
            ));
        }
        if roster.neighbours[i].is_empty() && sensing > 0.0 && labels.len() > 1 {
            notes.push(format!(
                "agent {} has no neighbour within its sensing radius at t = 0",
                labels[i]
            ));
        }
    }
    for &(i, j, d) in pairs {
        let dist = control::decentralized::distance(
            &roster.position_of(&roster.targets[i]),
            &roster.position_of(&roster.targets[j]),
        );
        if dist >= d.connectivity {
            notes.push(format!(
                "targets of agents {} and {} are {dist:.4} apart, not below the tightened connectivity distance {:.4} (Definition 4.1 with the tubes)",
                labels[i], labels[j], d.connectivity
            ));
        }
    }
}
