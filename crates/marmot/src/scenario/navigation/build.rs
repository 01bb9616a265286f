//! Validates the raw scenario into a [`Team`] of [`Plant`] robots: the
//! workspace and RoI, the classes (model, sets, DFHOCP data), the robots
//! (start, labels, formula), each error located at the table at fault.

use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;

use control::nmpc::{Bounds, Horizon, SolverSettings};
use dynamics::models::Plant;
use dynamics::Model;
use mitl::Time;
use nalgebra::{DMatrix, DVector};
use navigation::{ClassId, NavError, Robot, RobotClass, Roi, Team, Workspace};
use toml::Spanned;

use super::raw::{
    RawClass, RawRobot, RawRoi, RawScenario, RawSet, RawWeight, MAX_HORIZON, MAX_SUBSTEPS,
};
use crate::input::formula_text::parse_formula_in;
use crate::input::{Located, Source};
use crate::scenario::tube_nmpc::model::{read_model, Order};

/// Where each item is written, for errors found after building.
pub(super) struct Spans {
    pub(super) rois: Vec<(String, Range<usize>)>,
    pub(super) classes: Vec<(String, Range<usize>)>,
    pub(super) robots: Vec<(String, Range<usize>)>,
}

impl Spans {
    /// The located form of a library error.
    pub(super) fn locate(&self, source: &Source, e: &NavError) -> Located {
        let find = |list: &[(String, Range<usize>)], name: &str| {
            list.iter().find(|(n, _)| n == name).map(|(_, s)| s.clone())
        };
        let span = match e {
            NavError::Roi { roi, .. } => find(&self.rois, roi),
            NavError::Class { class, .. } => find(&self.classes, class),
            NavError::Robot { robot, .. } => find(&self.robots, robot),
            _ => None,
        };
        match span {
            Some(span) => source.error_at(span, e.to_string()),
            None => source.error(e.to_string()),
        }
    }
}

/// The exact sampling period of every class (they must agree).
pub(super) struct Built {
    pub(super) team: Team<Plant>,
    pub(super) h: Time,
    pub(super) spans: Spans,
}

/// Builds the team from explicit `[[rois]]` and `[[robots]]` (after the
/// generator, if any, has written them).
pub(super) fn build(
    source: &Source,
    raw: &RawScenario,
    rois: &[Spanned<RawRoi>],
    robots: &[Spanned<RawRobot>],
) -> Result<Built, Located> {
    let ws = raw.workspace.get_ref();
    let mut spans = Spans {
        rois: rois
            .iter()
            .map(|r| (r.get_ref().name.get_ref().clone(), r.span()))
            .collect(),
        classes: Vec::new(),
        robots: Vec::new(),
    };
    check_unique(source, rois.iter().map(|r| &r.get_ref().name), "RoI")?;
    let built_rois = rois.iter().map(|r| roi(r.get_ref())).collect();
    let workspace =
        Workspace::new(ws.lower.clone(), ws.upper.clone(), built_rois).map_err(|e| match e {
            NavError::Workspace { .. } => source.error_at(raw.workspace.span(), e.to_string()),
            e => spans.locate(source, &e),
        })?;
    if raw.classes.is_empty() {
        return Err(source.error("the scenario has no `[[classes]]`"));
    }
    check_unique(
        source,
        raw.classes.iter().map(|c| &c.get_ref().name),
        "class",
    )?;
    let mut classes = Vec::with_capacity(raw.classes.len());
    let mut h: Option<Time> = None;
    for entry in &raw.classes {
        let (class, step) = class(source, entry, &workspace)?;
        match h {
            Some(h) if h != step => {
                return Err(source.error_at(
                    entry.get_ref().sampling.span(),
                    format!("every class must share one sampling period h (another class has {h})"),
                ))
            }
            _ => h = Some(step),
        }
        spans
            .classes
            .push((entry.get_ref().name.get_ref().clone(), entry.span()));
        classes.push(class);
    }
    if robots.is_empty() {
        return Err(source.error("the scenario has no `[[robots]]` (and no `[random]` team)"));
    }
    check_unique(source, robots.iter().map(|r| &r.get_ref().name), "robot")?;
    let names: Vec<&str> = raw
        .classes
        .iter()
        .map(|c| c.get_ref().name.get_ref().as_str())
        .collect();
    let mut team = Vec::with_capacity(robots.len());
    for entry in robots {
        team.push(robot(source, entry, rois, &workspace, &classes, &names)?);
        spans
            .robots
            .push((entry.get_ref().name.get_ref().clone(), entry.span()));
    }
    let team = Team::new(workspace, classes, team).map_err(|e| spans.locate(source, &e))?;
    Ok(Built {
        team,
        h: h.unwrap_or(Time::ZERO),
        spans,
    })
}

fn check_unique<'a>(
    source: &Source,
    names: impl Iterator<Item = &'a Spanned<String>>,
    what: &str,
) -> Result<(), Located> {
    let mut seen = BTreeSet::new();
    for name in names {
        if !seen.insert(name.get_ref().as_str()) {
            return Err(source.error_at(
                name.span(),
                format!("{what} `{}` is defined twice", name.get_ref()),
            ));
        }
    }
    Ok(())
}

fn roi(r: &RawRoi) -> Roi {
    Roi {
        name: r.name.get_ref().clone(),
        centre: r.centre.clone(),
        radius: r.radius,
        unsafe_region: r.unsafe_region,
    }
}

fn class(
    source: &Source,
    entry: &Spanned<RawClass>,
    ws: &Workspace,
) -> Result<(RobotClass<Plant>, Time), Located> {
    let c = entry.get_ref();
    let name = c.name.get_ref();
    let bad = |msg: String| source.error_at(entry.span(), format!("class {name}: {msg}"));
    let built = read_model(source, &c.model)?;
    if built.disturbance.is_some() {
        return Err(bad("a disturbance `w` is not supported by this kind".into()));
    }
    let plant = built.plant;
    let (n, m) = (plant.state_dim(), plant.input_dim());
    let position = match &c.position {
        Some(p) => p
            .iter()
            .map(|&k| k.checked_sub(1).filter(|&k| k < n))
            .collect::<Option<Vec<usize>>>()
            .ok_or_else(|| bad(format!("position components are numbered 1 to {n}")))?,
        None => (0..ws.dim()).collect(),
    };
    let step = *c.sampling.get_ref();
    let h = step.to_f64();
    if step.is_zero() {
        return Err(source.error_at(c.sampling.span(), "sampling: h must be positive"));
    }
    let steps = *c.horizon.get_ref();
    if steps == 0 || steps > c.max_horizon {
        return Err(source.error_at(
            c.horizon.span(),
            format!("horizon: N = {steps} steps; it must be between 1 and {} (classes.max_horizon raises it; default {MAX_HORIZON})", c.max_horizon),
        ));
    }
    if c.substeps == 0 || c.substeps > c.max_substeps {
        return Err(bad(format!(
            "substeps = {}: between 1 and {} (classes.max_substeps raises it; default {MAX_SUBSTEPS})",
            c.substeps, c.max_substeps
        )));
    }
    let scale = if c.integral { h } else { 1.0 };
    let weight = |w: &RawWeight, dim: usize, what: &str| match w {
        RawWeight::Scalar(s) => Ok(DMatrix::identity(dim, dim) * *s),
        RawWeight::Diagonal(d) if d.len() == dim => {
            Ok(DMatrix::from_diagonal(&DVector::from_vec(d.clone())))
        }
        RawWeight::Diagonal(d) => Err(bad(format!(
            "{what} has {} diagonal entries, needs {dim}",
            d.len()
        ))),
    };
    let input_bounds = set(source, &c.input, m, "input")?;
    let state_bounds = match (built.order, &c.velocity) {
        (Order::Second(p), Some(v)) => {
            let vb = set(source, v, p, "velocity")?;
            let mut lower = vec![f64::NEG_INFINITY; n];
            let mut upper = vec![f64::INFINITY; n];
            lower[p..].copy_from_slice(&vb.lower);
            upper[p..].copy_from_slice(&vb.upper);
            Some(Bounds::new(lower, upper))
        }
        (Order::First, Some(v)) => {
            return Err(source.error_at(v.span(), "velocity: for second-order models only"))
        }
        (_, None) => None,
    };
    let class = RobotClass {
        name: name.clone(),
        model: plant,
        position,
        radius: c.radius,
        rest: c.rest.clone().unwrap_or_else(|| vec![0.0; n]),
        horizon: Horizon {
            steps,
            step: h,
            substeps: c.substeps,
        },
        q: weight(&c.q, n, "q")? * scale,
        r: weight(&c.r, m, "r")? * scale,
        p: weight(c.p.as_ref().unwrap_or(&c.q), n, "p")?,
        input_bounds,
        state_bounds,
        solver: SolverSettings::default(),
    };
    Ok((class, step))
}

/// A set as a box: `{ lower, upper }`, `{ bound }` (`|z_k| ≤ bound`) or
/// `{ radius }` (the Euclidean ball, entered as its inscribed box
/// `|z_k| ≤ radius / √dim`).
fn set(source: &Source, raw: &Spanned<RawSet>, dim: usize, what: &str) -> Result<Bounds, Located> {
    let s = raw.get_ref();
    let bad = |msg: String| source.error_at(raw.span(), format!("{what}: {msg}"));
    let positive = |v: f64| v.is_finite() && v > 0.0;
    match (&s.lower, &s.upper, s.bound, s.radius) {
        (Some(lo), Some(hi), None, None) => {
            if lo.len() != dim || hi.len() != dim {
                return Err(bad(format!("lower and upper need {dim} components")));
            }
            let ok = lo
                .iter()
                .zip(hi)
                .all(|(l, u)| l.is_finite() && u.is_finite() && l < u);
            if !ok {
                return Err(bad("bounds must be finite with lower < upper".into()));
            }
            Ok(Bounds::new(lo.clone(), hi.clone()))
        }
        (None, None, Some(b), None) if positive(b) => Ok(Bounds::symmetric(dim, b)),
        (None, None, None, Some(r)) if positive(r) => {
            Ok(Bounds::symmetric(dim, r / (dim as f64).sqrt()))
        }
        _ => Err(bad(
            "give `lower` and `upper`, a positive `bound` (a box) or a positive `radius` (a ball)"
                .into(),
        )),
    }
}

fn robot(
    source: &Source,
    entry: &Spanned<RawRobot>,
    rois: &[Spanned<RawRoi>],
    ws: &Workspace,
    classes: &[RobotClass<Plant>],
    names: &[&str],
) -> Result<Robot, Located> {
    let r = entry.get_ref();
    let name = r.name.get_ref();
    let bad =
        |span: Range<usize>, msg: String| source.error_at(span, format!("robot {name}: {msg}"));
    let class = match &r.class {
        Some(c) => names.iter().position(|n| n == c.get_ref()).ok_or_else(|| {
            bad(
                c.span(),
                format!("no class `{}` (classes: {})", c.get_ref(), names.join(", ")),
            )
        })?,
        None if names.len() == 1 => 0,
        None => return Err(bad(entry.span(), "name its `class`".into())),
    };
    let roi_index = |n: &Spanned<String>| {
        rois.iter()
            .position(|z| z.get_ref().name.get_ref() == n.get_ref())
            .ok_or_else(|| bad(n.span(), format!("no RoI `{}`", n.get_ref())))
    };
    let at_rest = |position: &[f64]| {
        let mut x = classes[class].rest.clone();
        for (&c, &y) in classes[class].position.iter().zip(position) {
            x[c] = y;
        }
        x
    };
    let initial = match (&r.start, &r.position, &r.initial) {
        (Some(start), None, None) => at_rest(&ws.rois()[roi_index(start)?].centre),
        (None, Some(p), None) if p.len() == ws.dim() => at_rest(p),
        (None, Some(p), None) => {
            return Err(bad(
                entry.span(),
                format!(
                    "position has {} coordinates, the workspace {}",
                    p.len(),
                    ws.dim()
                ),
            ))
        }
        (None, None, Some(x)) => x.clone(),
        _ => {
            return Err(bad(
                entry.span(),
                "give exactly one of `start` (a RoI), `position` and `initial` (a state)".into(),
            ))
        }
    };
    let mut labels: Vec<BTreeSet<String>> = rois
        .iter()
        .map(|z| z.get_ref().labels.iter().cloned().collect())
        .collect();
    let empty = BTreeMap::new();
    let (own, labels_span): (&BTreeMap<String, Vec<String>>, Range<usize>) = match &r.labels {
        Some(l) => (l.get_ref(), l.span()),
        None => (&empty, entry.span()),
    };
    for (roi_name, props) in own {
        let Some(z) = rois
            .iter()
            .position(|z| z.get_ref().name.get_ref() == roi_name)
        else {
            return Err(bad(
                labels_span.clone(),
                format!("labels: no RoI `{roi_name}`"),
            ));
        };
        labels[z].extend(props.iter().cloned());
    }
    let formula = parse_formula_in(
        source,
        r.formula.span(),
        r.formula.get_ref(),
        &format!("robot {name}: formula"),
    )?;
    Ok(Robot {
        name: name.clone(),
        class: ClassId(class),
        initial,
        sensing: r.sensing,
        labels,
        formula,
    })
}
