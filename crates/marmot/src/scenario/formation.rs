//! `kind = "formation"`: prescribed-performance formation control of rigid
//! bodies (thesis Chapter 3), simulated on random plants and verified against
//! Theorem 3.1. See `docs/formation.md` for every key; in short:
//!
//! ```toml
//! kind = "formation"
//! [simulation]                       # duration, output_rate, rtol, atol, ...
//! duration = 10.0
//! [plant]                            # ranges drawn from `seed`, or explicit `bodies`
//! seed = 2019
//! [team]                             # agents (position, orientation), radius, sensing, edges
//! agents = [{ position = [0, 0, 0] }, { position = [2, 2, 2] }]
//! [formation]                        # d_des, q_des (numbers or "pi/4"), optional d_col, d_con, C_col, C_con
//! d_des = 2.5
//! [performance]                      # rho_p_inf, l_p, rho_q0, rho_q_inf, l_q
//! [velocity]                         # rho0 (a number, or { times, plus }), rho_inf, l
//! [control]                          # gamma
//! ```

use std::fmt;
use std::ops::Range;
use std::time::Instant;

use control::formation::generate::{random_team, TeamShape};
use control::formation::graph::{distance, Graph};
use control::formation::performance::{c_col, c_con};
use control::formation::verify::{EdgeCheck, Verification};
use control::formation::{
    simulate, verify, AgentInit, EdgeSpec, Formation, Problem, Rho0, Trace, ValidationError,
    VelocitySpec,
};
use dynamics::rigid_body::{BodyRanges, Disturbance, STANDARD_GRAVITY, STATE_LEN};
use dynamics::{Dopri5, RigidBody, SplitMix64, Stepping};
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use serde_json::{json, Value};
use toml::Spanned;

use super::RunOptions;
use crate::input::{Located, Source};
use crate::report::figure::{Band, Figure, FigureError, Level, Panel, Series};
use crate::report::{Answer, OutputFile, Report};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    #[allow(dead_code)]
    kind: String,
    name: Option<String>,
    description: Option<String>,
    simulation: Spanned<RawSimulation>,
    plant: Spanned<RawPlant>,
    team: Option<Spanned<RawTeam>>,
    random_team: Option<Spanned<RawRandomTeam>>,
    formation: Spanned<RawFormation>,
    performance: Spanned<RawPerformance>,
    velocity: Spanned<RawVelocity>,
    control: Spanned<RawControl>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    duration: Spanned<f64>,
    #[serde(default = "default_rate")]
    output_rate: Spanned<f64>,
    #[serde(default = "default_rtol")]
    rtol: f64,
    #[serde(default = "default_atol")]
    atol: f64,
    #[serde(default = "default_min_step")]
    min_step: f64,
    max_step: Option<f64>,
    #[serde(default)]
    stepping: RawStepping,
    #[serde(default = "default_pitch_margin")]
    pitch_margin: f64,
    #[serde(default = "default_bound")]
    bound: f64,
}

fn default_rate() -> Spanned<f64> {
    Spanned::new(0..0, 100.0)
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-8
}
fn default_min_step() -> f64 {
    1e-12
}
fn default_pitch_margin() -> f64 {
    0.01
}
fn default_bound() -> f64 {
    1e6
}

#[derive(Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
enum RawStepping {
    #[default]
    Dense,
    Exact,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlant {
    seed: Option<u64>,
    #[serde(default = "default_gravity")]
    gravity: f64,
    #[serde(default = "positive_unit")]
    mass: Spanned<[f64; 2]>,
    #[serde(default = "positive_unit")]
    inertia: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    amplitude: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    frequency: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    a1: Spanned<[f64; 2]>,
    #[serde(default = "unit")]
    a2: Spanned<[f64; 2]>,
    bodies: Option<Vec<Spanned<RawBody>>>,
}

fn default_gravity() -> f64 {
    STANDARD_GRAVITY
}
fn positive_unit() -> Spanned<[f64; 2]> {
    Spanned::new(0..0, [0.1, 1.0])
}
fn unit() -> Spanned<[f64; 2]> {
    Spanned::new(0..0, [0.0, 1.0])
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    mass: f64,
    inertia: [f64; 3],
    #[serde(default)]
    amplitude: f64,
    #[serde(default)]
    frequency: f64,
    #[serde(default)]
    a1: f64,
    #[serde(default)]
    a2: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTeam {
    radius: Option<f64>,
    sensing: Option<f64>,
    agents: Vec<Spanned<RawAgent>>,
    edges: Option<Spanned<Vec<Spanned<RawEdge>>>>,
}

/// `[l, m]`, or `{ edge = [l, m], d_des = ..., q_des = [...] }` overriding [formation].
#[derive(Deserialize)]
#[serde(untagged)]
enum RawEdge {
    Pair([usize; 2]),
    Table(RawEdgeTable),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEdgeTable {
    edge: [usize; 2],
    d_des: Option<f64>,
    q_des: Option<[Angle; 3]>,
}

/// An edge given in the file, with its overrides.
struct GivenEdge {
    pair: [usize; 2],
    span: Range<usize>,
    d_des: Option<f64>,
    q_des: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAgent {
    position: [f64; 3],
    #[serde(default)]
    orientation: [Angle; 3],
    #[serde(default)]
    velocity: [f64; 6],
    radius: Option<f64>,
    sensing: Option<f64>,
    gamma: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRandomTeam {
    agents: usize,
    seed: u64,
    radius: f64,
    sensing: f64,
    #[serde(default = "default_gap")]
    gap: f64,
    #[serde(default)]
    q_max: Angle,
}

fn default_gap() -> f64 {
    0.1
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFormation {
    d_des: f64,
    q_des: [Angle; 3],
    d_col: Option<f64>,
    d_con: Option<f64>,
    #[serde(rename = "C_col")]
    c_col: Option<f64>,
    #[serde(rename = "C_con")]
    c_con: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPerformance {
    rho_p_inf: f64,
    l_p: f64,
    rho_q0: Angle,
    rho_q_inf: Angle,
    l_q: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVelocity {
    rho0: RawRho0,
    rho_inf: f64,
    l: f64,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawRho0 {
    Fixed(f64),
    Scaled { times: f64, plus: f64 },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawControl {
    gamma: f64,
}

/// An angle: a number (radians) or a string `"pi/4"`, `"-2*pi/3"`, `"pi"`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Angle(f64);

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Angle, D::Error> {
        d.deserialize_any(AngleVisitor)
    }
}

struct AngleVisitor;

impl Visitor<'_> for AngleVisitor {
    type Value = Angle;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an angle in radians: a number, or a string like \"pi/4\" or \"-2*pi/3\"")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Angle, E> {
        Ok(Angle(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Angle, E> {
        Ok(Angle(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Angle, E> {
        Ok(Angle(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Angle, E> {
        parse_angle(v).map(Angle).ok_or_else(|| {
            E::custom(format!(
                "`{v}` is not an angle: write a number, or `[-][a*]pi[/b]` like \"pi/4\""
            ))
        })
    }
}

/// `[-][a*]pi[/b]`, or a plain number.
fn parse_angle(text: &str) -> Option<f64> {
    let t = text.trim();
    if let Ok(x) = t.parse::<f64>() {
        return Some(x);
    }
    let (sign, t) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest.trim()),
        None => (1.0, t),
    };
    let (factor, t) = match t.split_once('*') {
        Some((a, rest)) => (a.trim().parse::<f64>().ok()?, rest.trim()),
        None => (1.0, t),
    };
    let (pi, divisor) = match t.split_once('/') {
        Some((p, b)) => (p.trim(), b.trim().parse::<f64>().ok()?),
        None => (t, 1.0),
    };
    (pi == "pi" && divisor != 0.0).then(|| sign * factor * std::f64::consts::PI / divisor)
}

/// Where in the file each edge and agent was written, for error messages.
struct Spans {
    team: Range<usize>,
    edges_key: Range<usize>,
    edges: Option<Vec<Range<usize>>>,
    pairs: Vec<[usize; 2]>,
    agents: Vec<Range<usize>>,
    formation: Range<usize>,
    velocity: Range<usize>,
    control: Range<usize>,
}

/// A validated scenario: the problem, the plant, the solver settings.
struct Scenario {
    name: String,
    problem: Problem,
    bodies: Vec<RigidBody>,
    solver: Dopri5,
    outputs: Vec<f64>,
    radii: Vec<f64>,
    bound: f64,
    notes: Vec<String>,
}

/// Reads, validates, simulates, verifies and reports a formation scenario.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let (scenario, spans) = build(source, &raw)?;
    let formation = scenario
        .problem
        .validate()
        .map_err(|errors| invalid(source, &spans, &errors))?;
    let started = Instant::now();
    let result = simulate(
        &formation,
        &scenario.bodies,
        &scenario.problem.initial_state(),
        &scenario.solver,
        &scenario.outputs,
        scenario.problem.pitch_margin,
    );
    let wall = started.elapsed().as_secs_f64();
    let (trace, stopped) = match result {
        Ok(trace) => (trace, None),
        Err(e) => (e.trace.clone(), Some(e.to_string())),
    };
    let rho_v: Vec<_> = formation.agents().iter().map(|a| a.rho_v).collect();
    let check = verify(
        scenario.problem.graph.edges(),
        &scenario.problem.edges,
        &rho_v,
        &trace,
        scenario.bound,
    );
    let outcome = Outcome {
        scenario: &scenario,
        formation: &formation,
        trace: &trace,
        check: &check,
        stopped,
        wall,
    };
    let mut report = outcome.report(raw.description.as_deref());
    if options.write_files && !trace.times.is_empty() {
        report.files = outcome.files().map_err(|e| source.error(e.to_string()))?;
    }
    Ok(report)
}

/// Every validation error at the entry it concerns (the first one's position).
fn invalid(source: &Source, spans: &Spans, errors: &[ValidationError]) -> Located {
    let span = errors.first().map_or(0..0, |e| error_span(spans, e));
    let lines: Vec<String> = errors.iter().map(|e| format!("  {e}")).collect();
    source.error_at(
        span,
        format!(
            "the formation problem is invalid ({} violation{}):\n{}",
            errors.len(),
            if errors.len() == 1 { "" } else { "s" },
            lines.join("\n")
        ),
    )
}

fn error_span(spans: &Spans, e: &ValidationError) -> Range<usize> {
    let agent = |a: usize| {
        spans
            .agents
            .get(a - 1)
            .cloned()
            .unwrap_or(spans.team.clone())
    };
    let edge = |pair: [usize; 2]| match &spans.edges {
        Some(edges) => spans
            .pairs
            .iter()
            .position(|&p| p == pair)
            .and_then(|k| edges.get(k).cloned())
            .unwrap_or(spans.team.clone()),
        None => agent(pair[1]),
    };
    match e {
        ValidationError::Graph(_) => spans
            .edges
            .as_ref()
            .map_or(spans.team.clone(), |_| spans.edges_key.clone()),
        ValidationError::Bounds { .. }
        | ValidationError::EdgeParameter { .. }
        | ValidationError::PitchInfeasible { .. } => spans.formation.clone(),
        ValidationError::InitialDistance { edge: pair, .. }
        | ValidationError::InitialDistanceEnvelope { edge: pair, .. }
        | ValidationError::InitialOrientation { edge: pair, .. } => edge(*pair),
        ValidationError::InitialPitch(p) => agent(p.agent),
        ValidationError::InitialVelocity { agent: a, .. } => agent(*a),
        ValidationError::AgentParameter { .. } => spans.control.clone(),
        ValidationError::VelocityParameter { .. } => spans.velocity.clone(),
    }
}

/// The team as read: initial states, radii, sensing radii, and their spans.
struct Team {
    initial: Vec<AgentInit>,
    radii: Vec<f64>,
    sensing: Vec<f64>,
    gains: Vec<Option<f64>>,
    edges: Option<Vec<GivenEdge>>,
    spans: Spans,
}

fn build(source: &Source, raw: &RawScenario) -> Result<(Scenario, Spans), Located> {
    let mut team = read_team(source, raw)?;
    let n = team.initial.len();
    let mut notes = Vec::new();
    let graph = read_graph(source, &team, &mut notes)?;
    team.spans.pairs = graph.edges().iter().map(|e| [e[0] + 1, e[1] + 1]).collect();
    let edges = edge_specs(source, raw, &team, &graph, &mut notes)?;
    sensing_note(&team, &mut notes);
    let bodies = read_bodies(source, &raw.plant, n)?;
    let (solver, outputs) = read_solver(source, &raw.simulation)?;
    let v = &raw.velocity.get_ref();
    let rho0 = match v.rho0 {
        RawRho0::Fixed(r) => Rho0::Fixed(r),
        RawRho0::Scaled { times, plus } => Rho0::Scaled { times, plus },
    };
    let problem = Problem {
        graph,
        edges,
        initial: team.initial,
        velocity: VelocitySpec {
            rho0,
            rho_inf: v.rho_inf,
            rate: v.l,
        },
        gains: team
            .gains
            .iter()
            .map(|g| g.unwrap_or(raw.control.get_ref().gamma))
            .collect(),
        pitch_margin: raw.simulation.get_ref().pitch_margin,
    };
    let scenario = Scenario {
        name: raw.name.clone().unwrap_or_else(|| source.name.clone()),
        problem,
        bodies,
        solver,
        outputs,
        radii: team.radii,
        bound: raw.simulation.get_ref().bound,
        notes,
    };
    Ok((scenario, team.spans))
}

fn read_team(source: &Source, raw: &RawScenario) -> Result<Team, Located> {
    let spans = |team: Range<usize>, agents: Vec<Range<usize>>| Spans {
        team,
        edges_key: 0..0,
        edges: None,
        pairs: Vec::new(),
        agents,
        formation: raw.formation.span(),
        velocity: raw.velocity.span(),
        control: raw.control.span(),
    };
    match (&raw.team, &raw.random_team) {
        (Some(team), None) => explicit_team(source, team, spans(team.span(), Vec::new())),
        (None, Some(r)) => generated_team(source, r, spans(r.span(), Vec::new())),
        (Some(t), Some(_)) => {
            Err(source.error_at(t.span(), "give either [team] or [random_team], not both"))
        }
        (None, None) => Err(source
            .error("missing [team] (explicit agents) or [random_team] (generated from a seed)")),
    }
}

fn explicit_team(
    source: &Source,
    team: &Spanned<RawTeam>,
    mut spans: Spans,
) -> Result<Team, Located> {
    let t = team.get_ref();
    let mut initial = Vec::new();
    let (mut radii, mut sensing, mut gains) = (Vec::new(), Vec::new(), Vec::new());
    for (i, a) in t.agents.iter().enumerate() {
        let agent = a.get_ref();
        let pick = |own: Option<f64>, all: Option<f64>, what: &str| {
            own.or(all).ok_or_else(|| {
                source.error_at(
                    a.span(),
                    format!("agent {}: no `{what}` (give it here or in [team])", i + 1),
                )
            })
        };
        gains.push(agent.gamma);
        radii.push(pick(agent.radius, t.radius, "radius")?);
        sensing.push(pick(agent.sensing, t.sensing, "sensing")?);
        initial.push(AgentInit {
            position: agent.position,
            orientation: agent.orientation.map(|q| q.0),
            velocity: agent.velocity,
        });
        spans.agents.push(a.span());
    }
    if initial.len() < 2 {
        return Err(source.error_at(team.span(), "a formation needs at least 2 agents"));
    }
    let edges = t.edges.as_ref().map(|list| {
        spans.edges_key = list.span();
        list.get_ref().iter().map(given_edge).collect::<Vec<_>>()
    });
    spans.edges = edges
        .as_ref()
        .map(|e| e.iter().map(|g| g.span.clone()).collect());
    Ok(Team {
        initial,
        radii,
        sensing,
        gains,
        edges,
        spans,
    })
}

fn given_edge(e: &Spanned<RawEdge>) -> GivenEdge {
    let (pair, d_des, q_des) = match e.get_ref() {
        RawEdge::Pair(pair) => (*pair, None, None),
        RawEdge::Table(t) => (t.edge, t.d_des, t.q_des.map(|q| q.map(|a| a.0))),
    };
    GivenEdge {
        pair,
        span: e.span(),
        d_des,
        q_des,
    }
}

/// The largest generated team (placement is quadratic in the team's size).
const MAX_RANDOM_AGENTS: usize = 10_000;

fn generated_team(
    source: &Source,
    r: &Spanned<RawRandomTeam>,
    spans: Spans,
) -> Result<Team, Located> {
    let g = r.get_ref();
    let shape = TeamShape {
        agents: g.agents,
        d_col: 2.0 * g.radius,
        d_con: g.sensing,
        sensing: g.sensing,
        gap: g.gap,
        q_max: g.q_max.0,
    };
    let sane = (2..=MAX_RANDOM_AGENTS).contains(&g.agents)
        && g.radius > 0.0
        && g.gap >= 0.0
        && shape.d_col + 2.0 * g.gap < shape.d_con;
    if !sane {
        return Err(source.error_at(
            r.span(),
            format!("random_team: need 2 <= agents <= {MAX_RANDOM_AGENTS}, radius > 0, gap >= 0 and 2*radius + 2*gap < sensing"),
        ));
    }
    let team = random_team(&shape, &mut SplitMix64::new(g.seed))
        .ok_or_else(|| source.error_at(r.span(), "random_team: could not place every agent (try a larger sensing radius or fewer agents)"))?;
    let initial = team
        .positions
        .iter()
        .zip(&team.orientations)
        .map(|(&position, &orientation)| AgentInit {
            position,
            orientation,
            velocity: [0.0; 6],
        })
        .collect();
    Ok(Team {
        initial,
        radii: vec![g.radius; g.agents],
        sensing: vec![g.sensing; g.agents],
        gains: vec![None; g.agents],
        edges: None,
        spans,
    })
}

/// The given edges (1-based in the file), or those of the sensing rule; a
/// data note when both exist and differ.
fn read_graph(source: &Source, team: &Team, notes: &mut Vec<String>) -> Result<Graph, Located> {
    let positions: Vec<[f64; 3]> = team.initial.iter().map(|a| a.position).collect();
    let sensed = Graph::from_sensing(&positions, &team.sensing);
    let Some(given) = &team.edges else {
        return Ok(sensed);
    };
    let n = positions.len();
    let mut list = Vec::new();
    for GivenEdge { pair, span, .. } in given {
        if pair[0] == 0 || pair[1] == 0 || pair[0] > n || pair[1] > n {
            return Err(source.error_at(
                span.clone(),
                format!(
                    "edge {{{}, {}}}: agents are labelled 1..{n}",
                    pair[0], pair[1]
                ),
            ));
        }
        list.push([pair[0] - 1, pair[1] - 1]);
    }
    let graph = Graph::new(n, list)
        .map_err(|e| source.error_at(team.spans.edges_key.clone(), e.to_string()))?;
    let key = |g: &Graph| {
        let mut v: Vec<[usize; 2]> = g
            .edges()
            .iter()
            .map(|e| [e[0].min(e[1]), e[0].max(e[1])])
            .collect();
        v.sort();
        v
    };
    if key(&sensed) != key(&graph) {
        let tree = match sensed.check_tree() {
            Ok(()) => "a tree".to_string(),
            Err(e) => format!("not a tree: {e}"),
        };
        notes.push(format!(
            "the sensing radii give the edges {} at t = 0 (Section 3.3.1), {tree}; the file gives {}: using the edges given in the file",
            edge_list(sensed.edges()),
            edge_list(graph.edges())
        ));
    }
    Ok(graph)
}

/// [`edge_list`] of the first 12 edges, then `...`.
fn edge_list_short(edges: &[[usize; 2]]) -> String {
    match edges.len() {
        0..=12 => edge_list(edges),
        _ => format!("{} ...", edge_list(&edges[..12])),
    }
}

/// `{1, 2} {2, 3}` from 0-based edges.
fn edge_list(edges: &[[usize; 2]]) -> String {
    let parts: Vec<String> = edges
        .iter()
        .map(|e| format!("{{{}, {}}}", e[0] + 1, e[1] + 1))
        .collect();
    parts.join(" ")
}

fn edge_specs(
    source: &Source,
    raw: &RawScenario,
    team: &Team,
    graph: &Graph,
    notes: &mut Vec<String>,
) -> Result<Vec<EdgeSpec>, Located> {
    let f = raw.formation.get_ref();
    let p = raw.performance.get_ref();
    let mut mismatch = Mismatches::default();
    let mut specs = Vec::new();
    for (k, &[l, m]) in graph.edges().iter().enumerate() {
        let given = team.edges.as_ref().and_then(|e| e.get(k));
        let d_des = given.and_then(|g| g.d_des).unwrap_or(f.d_des);
        if !(d_des.is_finite() && d_des > 0.0) {
            let span = given.map_or(raw.formation.span(), |g| g.span.clone());
            return Err(source.error_at(span, format!("d_des must be positive, got {d_des}")));
        }
        let q_des = given.and_then(|g| g.q_des).unwrap_or(f.q_des.map(|q| q.0));
        specs.push({
            let d_col_thesis = team.radii[l] + team.radii[m];
            let d_con_thesis = team.sensing[l].min(team.sensing[m]);
            let d_col = f.d_col.unwrap_or(d_col_thesis);
            let d_con = f.d_con.unwrap_or(d_con_thesis);
            mismatch.d_col |= differs(d_col, d_col_thesis);
            mismatch.d_con |= differs(d_con, d_con_thesis);
            let c_col_312 = c_col(d_des, d_col);
            let c_con_312 = c_con(d_des, d_con);
            let cc = f.c_col.unwrap_or(c_col_312);
            let cn = f.c_con.unwrap_or(c_con_312);
            mismatch.c_col |= differs(cc, c_col_312);
            mismatch.c_con |= differs(cn, c_con_312);
            EdgeSpec {
                d_des,
                q_des,
                d_col,
                d_con,
                c_col: cc,
                c_con: cn,
                rho_p_inf: p.rho_p_inf,
                l_p: p.l_p,
                rho_q0: p.rho_q0.0,
                rho_q_inf: p.rho_q_inf.0,
                l_q: p.l_q,
            }
        });
    }
    mismatch.notes(f, notes);
    Ok(specs)
}

/// Which given constants differ from the ones the thesis derives.
#[derive(Default)]
struct Mismatches {
    d_col: bool,
    d_con: bool,
    c_col: bool,
    c_con: bool,
}

impl Mismatches {
    fn notes(&self, f: &RawFormation, notes: &mut Vec<String>) {
        if self.d_col {
            notes.push(format!(
                "d_col = {} differs from r_l + r_m (Section 3.3.1) on some edges: using d_col = {}",
                f.d_col.unwrap_or(0.0),
                f.d_col.unwrap_or(0.0)
            ));
        }
        if self.d_con {
            notes.push(format!("d_con = {} differs from min(sensing_l, sensing_m) (Section 3.3.1) on some edges: using d_con = {}", f.d_con.unwrap_or(0.0), f.d_con.unwrap_or(0.0)));
        }
        if self.c_col {
            notes.push(format!(
                "C_col = {} differs from (3.12a) d_des^2 - d_col^2 on some edges: using the given value",
                f.c_col.unwrap_or(0.0)
            ));
        }
        if self.c_con {
            notes.push(format!(
                "C_con = {} differs from (3.12b) d_con^2 - d_des^2 on some edges: using the given value",
                f.c_con.unwrap_or(0.0)
            ));
        }
    }
}

fn differs(a: f64, b: f64) -> bool {
    (a - b).abs() > 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Section 3.3.1 asks `sensing_i > max_{i,j}(r_i + r_j)`.
fn sensing_note(team: &Team, notes: &mut Vec<String>) {
    let mut r = team.radii.clone();
    r.sort_by(f64::total_cmp);
    let widest = r.iter().rev().take(2).sum::<f64>();
    if let Some((i, s)) = team.sensing.iter().enumerate().find(|(_, &s)| s <= widest) {
        notes.push(format!(
            "agent {}: sensing radius {s} is not above max(r_i + r_j) = {widest} (Section 3.3.1)",
            i + 1
        ));
    }
}

fn read_bodies(
    source: &Source,
    plant: &Spanned<RawPlant>,
    n: usize,
) -> Result<Vec<RigidBody>, Located> {
    let p = plant.get_ref();
    if let Some(list) = &p.bodies {
        if list.len() != n {
            return Err(source.error_at(
                plant.span(),
                format!("plant.bodies has {} entries for {n} agents", list.len()),
            ));
        }
        return list
            .iter()
            .map(|b| {
                let r = b.get_ref();
                let d = Disturbance {
                    amplitude: r.amplitude,
                    frequency: r.frequency,
                    a1: r.a1,
                    a2: r.a2,
                };
                RigidBody::new(r.mass, r.inertia, p.gravity, d)
                    .map_err(|e| source.error_at(b.span(), e.to_string()))
            })
            .collect();
    }
    let Some(seed) = p.seed else {
        return Err(source.error_at(
            plant.span(),
            "give plant.seed (parameters drawn from the ranges) or plant.bodies",
        ));
    };
    let range = |r: &Spanned<[f64; 2]>, positive: bool| {
        let [lo, hi] = *r.get_ref();
        let ok = lo <= hi && lo.is_finite() && hi.is_finite() && (!positive || lo > 0.0);
        if ok {
            Ok((lo, hi))
        } else {
            let need = if positive { "0 < lo <= hi" } else { "lo <= hi" };
            Err(source.error_at(r.span(), format!("range [{lo}, {hi}]: need {need}")))
        }
    };
    let ranges = BodyRanges {
        mass: range(&p.mass, true)?,
        inertia: range(&p.inertia, true)?,
        amplitude: range(&p.amplitude, false)?,
        frequency: range(&p.frequency, false)?,
        a1: range(&p.a1, false)?,
        a2: range(&p.a2, false)?,
    };
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            ranges
                .sample(&mut rng, p.gravity)
                .map_err(|e| source.error_at(plant.span(), e.to_string()))
        })
        .collect()
}

fn read_solver(
    source: &Source,
    simulation: &Spanned<RawSimulation>,
) -> Result<(Dopri5, Vec<f64>), Located> {
    let s = simulation.get_ref();
    let duration = *s.duration.get_ref();
    let rate = *s.output_rate.get_ref();
    if !(duration.is_finite() && duration > 0.0) {
        return Err(source.error_at(
            s.duration.span(),
            format!("duration must be positive, got {duration}"),
        ));
    }
    if !(rate.is_finite() && rate > 0.0 && duration * rate <= 1e7) {
        return Err(source.error_at(
            s.output_rate.span(),
            format!("output_rate must be positive and give at most 1e7 samples, got {rate}"),
        ));
    }
    let positive = [
        ("rtol", s.rtol),
        ("atol", s.atol),
        ("min_step", s.min_step),
        ("bound", s.bound),
    ];
    if let Some((what, v)) = positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        return Err(source.error_at(
            simulation.span(),
            format!("simulation.{what} must be positive, got {v}"),
        ));
    }
    let count = (duration * rate + 1e-9).floor() as usize;
    let mut outputs: Vec<f64> = (0..=count).map(|k| k as f64 / rate).collect();
    if outputs.last().is_some_and(|&t| t < duration - 1e-12) {
        outputs.push(duration);
    }
    let solver = Dopri5 {
        rtol: s.rtol,
        atol: s.atol,
        min_step: s.min_step,
        max_step: s.max_step.unwrap_or(f64::INFINITY),
        stepping: match s.stepping {
            RawStepping::Dense => Stepping::Dense,
            RawStepping::Exact => Stepping::Exact,
        },
        ..Dopri5::default()
    };
    Ok((solver, outputs))
}

/// A finished (or stopped) run with its verification.
struct Outcome<'a> {
    scenario: &'a Scenario,
    formation: &'a Formation,
    trace: &'a Trace,
    check: &'a Verification,
    stopped: Option<String>,
    wall: f64,
}

/// Non-neighbour pairs are compared only up to this many agents (`O(N²)` per sample).
const PAIRS_UP_TO: usize = 200;
/// Figures show at most this many edges or agents.
const FIGURE_ITEMS: usize = 6;

impl Outcome<'_> {
    fn passed(&self) -> bool {
        self.stopped.is_none() && self.check.envelope_violations() == 0
    }

    fn pairs(&self) -> Vec<[usize; 2]> {
        self.scenario
            .problem
            .graph
            .edges()
            .iter()
            .map(|e| [e[0] + 1, e[1] + 1])
            .collect()
    }

    fn report(&self, description: Option<&str>) -> Report {
        let closest = self.closest_non_neighbours();
        let mut summary = self.problem_json(description);
        for part in [self.verification_json(closest), self.run_json()] {
            if let (Some(all), Value::Object(more)) = (summary.as_object_mut(), part) {
                all.extend(more);
            }
        }
        Report {
            answer: if self.passed() {
                Answer::Positive
            } else {
                Answer::Negative
            },
            summary,
            text: self.text(closest),
            files: Vec::new(),
        }
    }

    /// What was simulated: the team, the graph, the constants, the plant.
    fn problem_json(&self, description: Option<&str>) -> Value {
        let problem = &self.scenario.problem;
        let per_edge = |f: fn(&EdgeSpec) -> f64| problem.edges.iter().map(f).collect::<Vec<_>>();
        json!({
            "kind": "formation",
            "name": self.scenario.name,
            "description": description,
            "agents": problem.initial.len(),
            "edges": self.pairs(),
            "incidence": (problem.initial.len() <= 10).then(|| problem.graph.incidence()),
            "d_des": per_edge(|s| s.d_des),
            "d_col": per_edge(|s| s.d_col),
            "d_con": per_edge(|s| s.d_con),
            "C_col": per_edge(|s| s.c_col),
            "C_con": per_edge(|s| s.c_con),
            "gamma": problem.gains,
            "plant": self.scenario.bodies.iter().map(body_json).collect::<Vec<_>>(),
            "data_notes": self.scenario.notes,
        })
    }

    /// What [`verify`] found, with margins and final errors.
    fn verification_json(&self, closest: Option<([usize; 2], f64)>) -> Value {
        let c = self.check;
        let specs = &self.scenario.problem.edges;
        let min =
            |f: fn(&EdgeCheck) -> f64| finite(c.edges.iter().map(f).fold(f64::INFINITY, f64::min));
        let bands = c
            .edges
            .iter()
            .zip(specs)
            .map(|(e, s)| [-s.c_col * e.final_rho_p, s.c_con * e.final_rho_p]);
        let margins = c.edges.iter().map(|e| json!({"distance": finite(e.distance_margin), "orientation": finite(e.orientation_margin)}));
        json!({
            "passed": self.passed(),
            "samples": c.samples,
            "envelope_violations": c.envelope_violations(),
            "violations": {
                "distance_envelope": c.distance_violations,
                "orientation_envelope": c.orientation_violations,
                "collision_connectivity": c.bound_violations,
                "unbounded": c.unbounded,
                "velocity_envelope": c.velocity_violations,
            },
            "first_violation": c.first_violation,
            "min_envelope_margin": finite(c.min_envelope_margin()),
            "envelope_margins": margins.collect::<Vec<_>>(),
            "min_velocity_margin": finite(c.agents.iter().map(|a| a.velocity_margin).fold(f64::INFINITY, f64::min)),
            "min_edge_distance": min(|e| e.min_distance),
            "max_edge_distance": finite(c.edges.iter().map(|e| e.max_distance).fold(0.0, f64::max)),
            "final_distance": c.edges.iter().map(|e| e.final_distance).collect::<Vec<_>>(),
            "final_distance_error": c.edges.iter().map(|e| e.final_distance_error).collect::<Vec<_>>(),
            "final_orientation_error": c.edges.iter().map(|e| e.final_orientation_error).collect::<Vec<_>>(),
            "final_rho_p_band": bands.collect::<Vec<_>>(),
            "final_rho_q": c.edges.iter().map(|e| e.final_rho_q).collect::<Vec<_>>(),
            "max_abs_input": c.agents.iter().map(|a| a.max_abs_input).collect::<Vec<_>>(),
            "max_abs_state": c.max_abs_state,
            "closest_non_neighbours": closest.map(|(pair, d)| json!({"agents": pair, "distance": d})),
        })
    }

    /// How the run went: the integrator's statistics and the time taken.
    fn run_json(&self) -> Value {
        let stats = self.trace.stats;
        let solver = &self.scenario.solver;
        json!({
            "stopped": self.stopped,
            "integrator": {
                "method": "Dormand-Prince 5(4)",
                "rtol": solver.rtol,
                "atol": solver.atol,
                "stepping": format!("{:?}", solver.stepping).to_lowercase(),
                "accepted_steps": stats.accepted,
                "rejected_steps": stats.rejected,
                "rhs_evaluations": stats.rhs_evaluations,
                "smallest_step": stats.smallest_step,
                "largest_step": stats.largest_step,
            },
            "simulated_time": self.trace.times.last().copied().unwrap_or(0.0),
            "wall_time_s": self.wall,
        })
    }

    /// The closest pair of agents that are not neighbours, over all samples:
    /// Theorem 3.1 says nothing about them (Remark 3.6).
    fn closest_non_neighbours(&self) -> Option<([usize; 2], f64)> {
        let n = self.scenario.problem.initial.len();
        if n > PAIRS_UP_TO {
            return None;
        }
        let edges = self.scenario.problem.graph.edges();
        let adjacent = |i: usize, j: usize| {
            edges
                .iter()
                .any(|e| (e[0] == i && e[1] == j) || (e[0] == j && e[1] == i))
        };
        let mut best: Option<([usize; 2], f64)> = None;
        for i in 0..n {
            for j in i + 1..n {
                if adjacent(i, j) {
                    continue;
                }
                for x in &self.trace.states {
                    let d = distance(position(x, i), position(x, j));
                    if best.is_none_or(|(_, b)| d < b) {
                        best = Some(([i + 1, j + 1], d));
                    }
                }
            }
        }
        best
    }

    fn text(&self, closest: Option<([usize; 2], f64)>) -> String {
        let c = self.check;
        let s = self.trace.stats;
        let simulated = self.trace.times.last().copied().unwrap_or(0.0);
        let mut out = format!(
            "{}\n  {} agents, {} edges {}\n  simulated {simulated} s in {:.2} s wall",
            self.scenario.name,
            self.scenario.problem.initial.len(),
            self.pairs().len(),
            edge_list_short(self.scenario.problem.graph.edges()),
            self.wall,
        );
        if self.stopped.is_none() {
            out += &format!(
                " ({} steps, {} rejected, step {:.1e}..{:.1e} s)",
                s.accepted, s.rejected, s.smallest_step, s.largest_step
            );
        }
        out.push('\n');
        for note in &self.scenario.notes {
            out += &format!("  warning: {note}\n");
        }
        if let Some(stop) = &self.stopped {
            out += &format!("  {stop}\n");
        }
        out += &format!(
            "  envelope violations: {} (distance {}, orientation {}, collision/connectivity {}, unbounded {}); velocity envelope violations {}\n",
            c.envelope_violations(), c.distance_violations, c.orientation_violations, c.bound_violations, c.unbounded, c.velocity_violations
        );
        if let Some(first) = &c.first_violation {
            out += &format!("  first violation: {first}\n");
        }
        let (lo, hi) = (
            c.edges
                .iter()
                .map(|e| e.min_distance)
                .fold(f64::INFINITY, f64::min),
            c.edges.iter().map(|e| e.max_distance).fold(0.0, f64::max),
        );
        out += &format!(
            "  min envelope margin {:.4}; edge distances in [{lo:.4}, {hi:.4}]\n",
            c.min_envelope_margin()
        );
        for (pair, e) in self.pairs().iter().zip(&c.edges).take(10) {
            let q = e
                .final_orientation_error
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()));
            out += &format!(
                "  edge {{{}, {}}}: final distance {:.5} (e^p = {:+.2e}), max |e^q| = {:.2e}, margins {:.3} / {:.3}\n",
                pair[0], pair[1], e.final_distance, e.final_distance_error, q, e.distance_margin, e.orientation_margin
            );
        }
        if let Some(([i, j], d)) = closest {
            let touch = self.scenario.radii[i - 1] + self.scenario.radii[j - 1];
            let verdict = if d <= touch {
                "they collide (Theorem 3.1 covers neighbours only, Remark 3.6)"
            } else {
                "no contact"
            };
            out += &format!("  closest non-neighbours: agents {i} and {j} at {d:.4} (r_i + r_j = {touch}): {verdict}\n");
        }
        out += if self.passed() {
            "  result: the envelopes of Theorem 3.1 held at every sample\n"
        } else {
            "  result: FAILED\n"
        };
        out
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn body_json(b: &RigidBody) -> Value {
    let d = b.disturbance();
    json!({"mass": b.mass(), "inertia": b.inertia(), "A": d.amplitude, "omega_c": d.frequency, "a1": d.a1, "a2": d.a2})
}

fn position(x: &[f64], i: usize) -> [f64; 3] {
    [x[STATE_LEN * i], x[STATE_LEN * i + 1], x[STATE_LEN * i + 2]]
}

const ANGLES: [&str; 3] = ["roll", "pitch", "yaw"];
const VELOCITIES: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

impl Outcome<'_> {
    /// CSV traces and the figures (analogues of thesis Figs. 3.2-3.6).
    fn files(&self) -> Result<Vec<OutputFile>, FigureError> {
        let mut files = vec![
            self.edge_csv(),
            self.agent_csv(),
            OutputFile::svg("fig3.2-distance-errors.svg", &self.distance_figure())?,
            OutputFile::svg("fig3.3-orientation-errors.svg", &self.orientation_figure())?,
            OutputFile::svg("fig3.4-edge-distances.svg", &self.distance_bounds_figure())?,
            OutputFile::svg("fig3.5-velocity-errors.svg", &self.velocity_figure())?,
            OutputFile::svg("fig3.6-inputs.svg", &self.input_figure())?,
        ];
        let n = self.scenario.problem.initial.len();
        for i in 0..n.min(FIGURE_ITEMS) {
            let name = format!("fig3.5-velocity-errors-agent-{}.svg", i + 1);
            files.push(OutputFile::svg(name, &self.agent_velocity_figure(i))?);
        }
        Ok(files)
    }

    /// Agent `i`'s velocity errors `e^v_{i_m}`, each with its own `±ρ^v_{i_m}`.
    fn agent_velocity_figure(&self, i: usize) -> Figure {
        let rho = self.formation.agents()[i].rho_v;
        let panels = (0..6).map(|m| Panel {
            title: format!("agent {}, {}", i + 1, VELOCITIES[m]),
            y_label: if m < 3 { "e^v [m/s]" } else { "e^v [rad/s]" }.to_string(),
            series: vec![Series {
                label: format!("e^v {}", VELOCITIES[m]),
                points: self.line(|s| self.trace.velocity_errors[s][i][m]),
            }],
            bands: vec![Band {
                label: "±ρ^v".to_string(),
                lower: self.line(|s| -rho[m].at(self.trace.times[s])),
                upper: self.line(|s| rho[m].at(self.trace.times[s])),
            }],
            levels: Vec::new(),
        });
        let title = format!(
            "Velocity errors of agent {} with their envelopes (cf. Fig. 3.5)",
            i + 1
        );
        self.figure(title, panels.collect())
    }

    /// Per edge at sample `s`: distance, e^p, its band, e^q and ρ^q.
    fn edge_row(&self, s: usize) -> Vec<f64> {
        let t = self.trace.times[s];
        let x = &self.trace.states[s];
        let mut row = vec![t];
        for (&[l, m], law) in self
            .scenario
            .problem
            .graph
            .edges()
            .iter()
            .zip(self.formation.edges())
        {
            let d = distance(position(x, l), position(x, m));
            let rho_p = law.rho_p.at(t);
            row.extend([
                d,
                d * d - law.d_des * law.d_des,
                -law.c_col * rho_p,
                law.c_con * rho_p,
            ]);
            row.extend(
                (0..3).map(|n| x[STATE_LEN * m + 3 + n] - x[STATE_LEN * l + 3 + n] - law.q_des[n]),
            );
            row.push(law.rho_q.at(t));
        }
        row
    }

    fn edge_csv(&self) -> OutputFile {
        let mut header = vec!["t".to_string()];
        for [a, b] in self.pairs() {
            for col in [
                "distance",
                "e_p",
                "e_p_lower",
                "e_p_upper",
                "e_q_roll",
                "e_q_pitch",
                "e_q_yaw",
                "rho_q",
            ] {
                header.push(format!("{col}_{a}_{b}"));
            }
        }
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        OutputFile::csv(
            "edges.csv",
            &header,
            (0..self.trace.times.len()).map(|s| self.edge_row(s)),
        )
    }

    fn agent_csv(&self) -> OutputFile {
        let n = self.scenario.problem.initial.len();
        let mut header = vec!["t".to_string()];
        let state = [
            "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz",
        ];
        for i in 1..=n {
            header.extend(state.iter().map(|c| format!("{c}_{i}")));
            header.extend((1..=6).map(|m| format!("u{m}_{i}")));
            header.extend(VELOCITIES.iter().map(|c| format!("e_{c}_{i}")));
            header.extend(VELOCITIES.iter().map(|c| format!("rho_{c}_{i}")));
        }
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = (0..self.trace.times.len()).map(|s| {
            let t = self.trace.times[s];
            let mut row = vec![t];
            for i in 0..n {
                row.extend_from_slice(&self.trace.states[s][STATE_LEN * i..STATE_LEN * (i + 1)]);
                row.extend_from_slice(&self.trace.inputs[s][i]);
                row.extend_from_slice(&self.trace.velocity_errors[s][i]);
                row.extend(self.formation.agents()[i].rho_v.iter().map(|r| r.at(t)));
            }
            row
        });
        OutputFile::csv("agents.csv", &header, rows)
    }

    /// `(t, f(s))` over the samples.
    fn line(&self, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
        self.trace
            .times
            .iter()
            .enumerate()
            .map(|(s, &t)| (t, f(s)))
            .collect()
    }

    fn figure(&self, title: String, panels: Vec<Panel>) -> Figure {
        Figure {
            title,
            x_label: "t [s]".to_string(),
            panels,
        }
    }

    fn shown(&self, count: usize, what: &str) -> String {
        if count > FIGURE_ITEMS {
            format!(" (first {FIGURE_ITEMS} of {count} {what})")
        } else {
            String::new()
        }
    }

    fn distance_figure(&self) -> Figure {
        let pairs = self.pairs();
        let panels = pairs
            .iter()
            .enumerate()
            .take(FIGURE_ITEMS)
            .map(|(k, [a, b])| {
                let law = self.formation.edges()[k];
                let [l, m] = self.scenario.problem.graph.edges()[k];
                Panel {
                    title: format!("edge {{{a}, {b}}}"),
                    y_label: "e^p [m²]".to_string(),
                    series: vec![Series {
                        label: "e^p".to_string(),
                        points: self.line(|s| {
                            let x = &self.trace.states[s];
                            distance(position(x, l), position(x, m)).powi(2) - law.d_des * law.d_des
                        }),
                    }],
                    bands: vec![Band {
                        label: "-C_col ρ^p, C_con ρ^p".to_string(),
                        lower: self.line(|s| -law.c_col * law.rho_p.at(self.trace.times[s])),
                        upper: self.line(|s| law.c_con * law.rho_p.at(self.trace.times[s])),
                    }],
                    levels: Vec::new(),
                }
            });
        let title = format!(
            "Distance errors e^p_k with their envelopes (cf. Fig. 3.2){}",
            self.shown(pairs.len(), "edges")
        );
        self.figure(title, panels.collect())
    }

    fn orientation_figure(&self) -> Figure {
        let pairs = self.pairs();
        let panels = pairs
            .iter()
            .enumerate()
            .take(FIGURE_ITEMS)
            .map(|(k, [a, b])| {
                let law = self.formation.edges()[k];
                let [l, m] = self.scenario.problem.graph.edges()[k];
                let series = (0..3).map(|n| Series {
                    label: format!("e^q {}", ANGLES[n]),
                    points: self.line(|s| {
                        let x = &self.trace.states[s];
                        x[STATE_LEN * m + 3 + n] - x[STATE_LEN * l + 3 + n] - law.q_des[n]
                    }),
                });
                Panel {
                    title: format!("edge {{{a}, {b}}}"),
                    y_label: "e^q [rad]".to_string(),
                    series: series.collect(),
                    bands: vec![Band {
                        label: "±ρ^q".to_string(),
                        lower: self.line(|s| -law.rho_q.at(self.trace.times[s])),
                        upper: self.line(|s| law.rho_q.at(self.trace.times[s])),
                    }],
                    levels: Vec::new(),
                }
            });
        let title = format!(
            "Orientation errors e^q_k with their envelopes (cf. Fig. 3.3){}",
            self.shown(pairs.len(), "edges")
        );
        self.figure(title, panels.collect())
    }

    fn distance_bounds_figure(&self) -> Figure {
        let pairs = self.pairs();
        let edges = self.scenario.problem.graph.edges();
        let series = pairs
            .iter()
            .zip(edges)
            .take(2 * FIGURE_ITEMS)
            .map(|([a, b], &[l, m])| Series {
                label: format!("‖p_{a} - p_{b}‖"),
                points: self.line(|s| {
                    distance(
                        position(&self.trace.states[s], l),
                        position(&self.trace.states[s], m),
                    )
                }),
            });
        let spec = &self.scenario.problem.edges[0];
        let panel = Panel {
            title: "distances between neighbours".to_string(),
            y_label: "distance [m]".to_string(),
            series: series.collect(),
            bands: Vec::new(),
            levels: vec![
                Level {
                    label: format!("d_col = {}", spec.d_col),
                    y: spec.d_col,
                },
                Level {
                    label: format!("d_con = {}", spec.d_con),
                    y: spec.d_con,
                },
            ],
        };
        let title = format!(
            "Edge distances and the collision and connectivity bounds (cf. Fig. 3.4){}",
            if pairs.len() > 2 * FIGURE_ITEMS {
                format!(" (first {} of {} edges)", 2 * FIGURE_ITEMS, pairs.len())
            } else {
                String::new()
            }
        );
        self.figure(title, vec![panel])
    }

    fn velocity_figure(&self) -> Figure {
        let n = self.scenario.problem.initial.len();
        let panels = (0..n.min(FIGURE_ITEMS)).map(|i| {
            let rho = self.formation.agents()[i].rho_v;
            let series = (0..6).map(|m| Series {
                label: VELOCITIES[m].to_string(),
                points: self
                    .line(|s| self.trace.velocity_errors[s][i][m] / rho[m].at(self.trace.times[s])),
            });
            Panel {
                title: format!("agent {}", i + 1),
                y_label: "e^v / ρ^v".to_string(),
                series: series.collect(),
                bands: Vec::new(),
                levels: vec![
                    Level {
                        label: "+1 (envelope)".to_string(),
                        y: 1.0,
                    },
                    Level {
                        label: "-1 (envelope)".to_string(),
                        y: -1.0,
                    },
                ],
            }
        });
        let title = format!(
            "Velocity errors normalised by their envelopes, ξ^v = e^v/ρ^v (cf. Fig. 3.5){}",
            self.shown(n, "agents")
        );
        self.figure(title, panels.collect())
    }

    fn input_figure(&self) -> Figure {
        let n = self.scenario.problem.initial.len();
        let panels = (0..n.min(FIGURE_ITEMS)).map(|i| {
            let series = (0..6).map(|m| Series {
                label: format!("u{}", m + 1),
                points: self.line(|s| self.trace.inputs[s][i][m]),
            });
            Panel {
                title: format!("agent {}", i + 1),
                y_label: "u [N, N m]".to_string(),
                series: series.collect(),
                bands: Vec::new(),
                levels: Vec::new(),
            }
        });
        let title = format!(
            "Control inputs u_i: forces u1-u3, torques u4-u6 (cf. Fig. 3.6){}",
            self.shown(n, "agents")
        );
        self.figure(title, panels.collect())
    }
}
