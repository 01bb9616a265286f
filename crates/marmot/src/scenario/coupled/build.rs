//! Validation of the raw scenario into an abstraction, initial cells and
//! formulas; every error is located in the file.

use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;

use abstraction::{
    time_step_interval, Abstraction, Boundedness, CellId, Cells, Consensus, Constants, Cuboid,
    Decomposition, Discretization, Graph, Region, TimeStep,
};
use mitl::Formula;

use super::raw::{RawRegion, RawScenario, MAX_PRODUCT_STEPS, MAX_SAMPLES_PER_STEP, MAX_SELECTIONS};
use crate::input::formula_text::parse_formula_in;
use crate::input::{Located, Source};

/// A validated scenario.
pub(super) struct Built {
    pub(super) abstraction: Abstraction<Consensus>,
    pub(super) bounds: Boundedness,
    pub(super) interval: (f64, f64),
    pub(super) positions: Vec<Vec<f64>>,
    pub(super) initial: Vec<CellId>,
    pub(super) formulas: Vec<Formula>,
}

/// Validates `raw`.
pub(super) fn build(source: &Source, raw: &RawScenario) -> Result<Built, Located> {
    let n = raw.agents.len();
    let at = |span: Range<usize>, e: String| source.error_at(span, e);
    let edges: Vec<(usize, usize)> = raw
        .graph
        .get_ref()
        .edges
        .iter()
        .map(|&[a, b]| (a.wrapping_sub(1), b.wrapping_sub(1)))
        .collect();
    if raw.graph.get_ref().edges.iter().flatten().any(|&a| a == 0) {
        return Err(at(raw.graph.span(), "agents are numbered from 1".into()));
    }
    let graph = Graph::new(n, &edges).map_err(|e| at(raw.graph.span(), format!("graph: {e}")))?;
    check_synthesis(source, raw)?;
    let a = raw.abstraction.get_ref();
    let span = raw.abstraction.span();
    let fail = |e: abstraction::AbstractionError| at(span.clone(), format!("abstraction: {e}"));
    let dim = a.lo.len();
    if dim == 0 || a.hi.len() != dim {
        return Err(at(
            span.clone(),
            format!(
                "abstraction: lo and hi need the same number (at least 1) of coordinates, got {} and {}",
                dim,
                a.hi.len()
            ),
        ));
    }
    let roi = Cuboid::new(a.lo.clone(), a.hi.clone()).ok_or_else(|| {
        at(
            span.clone(),
            "abstraction: the region of interest needs lo < hi on every axis".into(),
        )
    })?;
    let bounds = Boundedness::with_margin(&graph, a.v_max, a.r_bar_margin).map_err(fail)?;
    let constants = Constants::consensus(&graph, &bounds);
    let disc = match a.dt {
        Some(dt) => Discretization::check(constants, a.lambda, a.v_max, a.d_max, dt.to_f64()),
        None => Discretization::choose(constants, a.lambda, a.v_max, a.d_max, TimeStep::Largest),
    }
    .map_err(fail)?;
    let interval = time_step_interval(&constants, a.lambda, a.v_max, a.d_max).map_err(fail)?;
    let regions = raw
        .regions
        .iter()
        .map(|r| region(source, r, n, dim))
        .collect::<Result<Vec<_>, _>>()?;
    let s = decomposition(source, raw, n, dim, regions)?;
    let cells = Cells::compliant(roi, a.d_max, &s, a.max_grid_cells).map_err(|e| match &e {
        abstraction::AbstractionError::RegionOutside { name, .. } => {
            let entry = raw.regions.iter().find(|r| &r.get_ref().name == name);
            at(
                entry.map_or(span.clone(), |r| r.span()),
                format!("regions: {e}"),
            )
        }
        abstraction::AbstractionError::TooManyCells { d_max, cells, limit } => at(
            span.clone(),
            format!("abstraction: a grid of diameter d_max = {d_max} over the region of interest has {cells} cells, more than the limit of {limit} (abstraction.max_grid_cells raises it; default {}; or raise d_max or shrink the region of interest)", abstraction::MAX_GRID_CELLS),
        ),
        _ => fail(e),
    })?;
    let abstraction = Abstraction::new(Consensus::new(graph, dim), cells, disc).map_err(fail)?;
    let mut positions = Vec::with_capacity(n);
    let mut initial = Vec::with_capacity(n);
    let mut formulas = Vec::with_capacity(n);
    for (i, agent) in raw.agents.iter().enumerate() {
        let g = agent.get_ref();
        coordinates("position", &g.position, dim)
            .map_err(|e| at(agent.span(), format!("agent {}: {e}", i + 1)))?;
        let cell = abstraction.cell_of(&g.position).map_err(|_| {
            at(
                agent.span(),
                format!(
                    "agent {}: position {:?} lies outside the region of interest",
                    i + 1,
                    g.position
                ),
            )
        })?;
        let what = format!("agent {}", i + 1);
        let f = parse_formula_in(source, g.formula.span(), g.formula.get_ref(), &what)?;
        let sigma = abstraction::synthesis::services_of(&abstraction, i);
        if let Some(atom) = f.atoms().into_iter().find(|a| !sigma.contains(*a)) {
            let known: Vec<&str> = sigma.iter().map(String::as_str).collect();
            return Err(at(
                g.formula.span(),
                format!(
                    "agent {}: the formula uses `{atom}`, which no region offers to this agent (its services: {})",
                    i + 1,
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            ));
        }
        positions.push(g.position.clone());
        initial.push(cell);
        formulas.push(f);
    }
    Ok(Built {
        abstraction,
        bounds,
        interval,
        positions,
        initial,
        formulas,
    })
}

/// The `[synthesis]` counts (each the length of a loop of the run) within
/// their limits.
fn check_synthesis(source: &Source, raw: &RawScenario) -> Result<(), Located> {
    let s = raw.synthesis.get_ref();
    for (key, value, limit, default) in [
        (
            "product_steps",
            s.product_steps,
            s.max_product_steps,
            MAX_PRODUCT_STEPS,
        ),
        ("selections", s.selections, s.max_selections, MAX_SELECTIONS),
        (
            "samples_per_step",
            s.samples_per_step,
            s.max_samples_per_step,
            MAX_SAMPLES_PER_STEP,
        ),
    ] {
        if value > limit {
            return Err(source.error_at(
                raw.synthesis.span(),
                format!("synthesis.{key} = {value} exceeds the limit of {limit} (synthesis.max_{key} raises it; default {default})"),
            ));
        }
    }
    if s.samples_per_step == 0 {
        return Err(source.error_at(
            raw.synthesis.span(),
            "synthesis.samples_per_step = 0: the closed loop would be checked at no instant; give at least 1",
        ));
    }
    Ok(())
}

/// Checks that a vector of the file has `dim` coordinates, the dimension of
/// the region of interest, so that a wrong length is named as such rather
/// than as a point outside the region of interest.
fn coordinates(what: &str, v: &[f64], dim: usize) -> Result<(), String> {
    if v.len() == dim {
        Ok(())
    } else {
        Err(format!(
            "{what} has {} coordinates, expected {dim} (the dimension of the region of interest)",
            v.len()
        ))
    }
}

/// The decomposition of the regions, an error located at the first
/// `[[regions]]` entry that makes it invalid: the decomposition of the
/// regions before it is valid, with it it is not (overlap, shared service).
fn decomposition(
    source: &Source,
    raw: &RawScenario,
    agents: usize,
    dim: usize,
    regions: Vec<Region>,
) -> Result<Decomposition, Located> {
    Decomposition::new(agents, dim, regions.clone()).map_err(|e| {
        let span = (1..=regions.len())
            .find(|&k| Decomposition::new(agents, dim, regions[..k].to_vec()).is_err())
            .map_or_else(|| raw.abstraction.span(), |k| raw.regions[k - 1].span());
        source.error_at(span, format!("regions: {e}"))
    })
}

/// One region, with its services keyed by 0-based agent.
fn region(
    source: &Source,
    r: &toml::Spanned<RawRegion>,
    agents: usize,
    dim: usize,
) -> Result<Region, Located> {
    let g = r.get_ref();
    for (what, v) in [("lo", &g.lo), ("hi", &g.hi)] {
        coordinates(what, v, dim)
            .map_err(|e| source.error_at(r.span(), format!("region `{}`: {e}", g.name)))?;
    }
    let mut services: BTreeMap<usize, BTreeSet<String>> = BTreeMap::new();
    for (key, list) in &g.services {
        let agent = key
            .parse::<usize>()
            .ok()
            .filter(|&a| (1..=agents).contains(&a))
            .ok_or_else(|| {
                source.error_at(
                    r.span(),
                    format!(
                        "region `{}`: services are keyed by agent number 1..={agents}, got `{key}`",
                        g.name
                    ),
                )
            })?;
        services
            .entry(agent - 1)
            .or_default()
            .extend(list.iter().cloned());
    }
    Region::new(g.name.clone(), g.lo.clone(), g.hi.clone(), services)
        .map_err(|e| source.error_at(r.span(), format!("region `{}`: {e}", g.name)))
}
