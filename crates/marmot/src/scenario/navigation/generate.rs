//! `[random]`: a workspace of random RoI and a team of random robots with
//! random visiting tasks, written as the `[[rois]]` and `[[robots]]` a user
//! would write, so that they are validated like any scenario. The scale
//! study of Chapter 7's claim uses it (`scenarios/navigation-random-*.toml`).
//!
//! RoI: radii uniform in `roi_radius`, centres uniform in `W` shrunk by the
//! radius, redrawn until every other RoI is at least `gap` away; the last
//! `unsafe_rois` are unsafe and labelled `obs`. Robot `k` starts in the
//! `k`-th safe RoI (cyclically) at a uniform point where its whole ball is
//! inside and it is `robot_gap` (default `gap`) away from the robots placed
//! before it. Its task
//! visits `visits` other safe RoI, each labelled `visit<j>` for it alone,
//! within deadlines uniform in `[horizon/2, horizon]` (whole seconds), and
//! never meets an unsafe RoI: `G[0, horizon] !obs && F[0, b_1] visit1 && …`.

use std::collections::BTreeMap;
use std::ops::Range;

use dynamics::random::SplitMix64;
use toml::Spanned;

use super::raw::{RawRandom, RawRobot, RawRoi, MAX_RANDOM};
use crate::input::{Located, Source};

/// Draws per RoI or robot before giving up.
const ATTEMPTS: usize = 100_000;

/// The generated RoI and robots.
pub(super) struct Generated {
    pub(super) rois: Vec<Spanned<RawRoi>>,
    pub(super) robots: Vec<Spanned<RawRobot>>,
}

/// What the generator needs to know about the robots' class.
pub(super) struct Body {
    pub(super) class: String,
    pub(super) radius: f64,
}

/// Draws the workspace content of `random` in the box `[lower, upper]`.
pub(super) fn generate(
    source: &Source,
    random: &Spanned<RawRandom>,
    lower: &[f64],
    upper: &[f64],
    body: &Body,
) -> Result<Generated, Located> {
    let g = random.get_ref();
    let span = random.span();
    let bad = |msg: String| source.error_at(span.clone(), format!("random: {msg}"));
    for (key, value, limit) in [
        ("robots", g.robots, g.max_robots),
        ("rois", g.rois, g.max_rois),
    ] {
        let limit = limit.unwrap_or(MAX_RANDOM);
        if value > limit {
            return Err(bad(format!(
                "{key} = {value} exceeds the limit of {limit} (random.max_{key} raises it; default {MAX_RANDOM})"
            )));
        }
    }
    let [r_lo, r_hi] = g.roi_radius;
    if !(r_lo.is_finite() && r_hi.is_finite() && 0.0 < r_lo && r_lo <= r_hi) {
        return Err(bad(format!(
            "roi_radius [{r_lo}, {r_hi}] must be positive and ordered"
        )));
    }
    if g.unsafe_rois >= g.rois {
        return Err(bad(format!(
            "{} unsafe RoI leave none of the {} RoI safe",
            g.unsafe_rois, g.rois
        )));
    }
    if g.visits + 1 > g.rois - g.unsafe_rois {
        return Err(bad(format!(
            "{} visits and a start need {} safe RoI, there are {}",
            g.visits,
            g.visits + 1,
            g.rois - g.unsafe_rois
        )));
    }
    let robot_gap = g.robot_gap.unwrap_or(g.gap);
    let non_negative = |x: f64| x.is_finite() && x >= 0.0;
    if !(g.horizon.is_finite()
        && g.horizon >= 2.0
        && non_negative(g.gap)
        && non_negative(robot_gap))
    {
        return Err(bad(
            "horizon must be at least 2 s, gap and robot_gap non-negative".into(),
        ));
    }
    let mut rng = SplitMix64::new(g.seed);
    let discs = place_rois(&mut rng, g, lower, upper).ok_or_else(|| {
        bad(format!(
            "could not place {} RoI of radius {r_lo}-{r_hi} with gap {} in the workspace ({ATTEMPTS} draws each); enlarge the workspace or lower rois",
            g.rois, g.gap
        ))
    })?;
    let safe = g.rois - g.unsafe_rois;
    let names: Vec<String> = (1..=g.rois).map(|k| format!("R{k}")).collect();
    let rois = discs
        .iter()
        .enumerate()
        .map(|(k, (centre, radius))| {
            let unsafe_region = k >= safe;
            let raw = RawRoi {
                name: Spanned::new(span.clone(), names[k].clone()),
                centre: centre.clone(),
                radius: *radius,
                labels: if unsafe_region {
                    vec!["obs".into()]
                } else {
                    Vec::new()
                },
                unsafe_region,
            };
            Spanned::new(span.clone(), raw)
        })
        .collect();
    let mut placed: Vec<Vec<f64>> = Vec::with_capacity(g.robots);
    let mut robots = Vec::with_capacity(g.robots);
    for k in 0..g.robots {
        let start = k % safe;
        let (centre, radius) = &discs[start];
        let at = place_robot(&mut rng, centre, *radius, body.radius, robot_gap, &placed).ok_or_else(
            || {
                bad(format!(
                    "could not place robot {} inside RoI {} clear of the others; use larger RoI or fewer robots",
                    k + 1,
                    names[start]
                ))
            },
        )?;
        placed.push(at.clone());
        robots.push(robot(&mut rng, g, k, start, at, &names, body, span.clone()));
    }
    Ok(Generated { rois, robots })
}

fn place_rois(
    rng: &mut SplitMix64,
    g: &RawRandom,
    lower: &[f64],
    upper: &[f64],
) -> Option<Vec<(Vec<f64>, f64)>> {
    let mut discs: Vec<(Vec<f64>, f64)> = Vec::with_capacity(g.rois);
    for _ in 0..g.rois {
        let found = (0..ATTEMPTS).find_map(|_| {
            let radius = rng.uniform(g.roi_radius[0], g.roi_radius[1]);
            let centre: Vec<f64> = lower
                .iter()
                .zip(upper)
                .map(|(&l, &u)| rng.uniform(l + radius, u - radius))
                .collect();
            let fits = lower.iter().zip(upper).all(|(&l, &u)| u - l > 2.0 * radius);
            let clear = discs
                .iter()
                .all(|(c, r)| navigation::distance(c, &centre) > r + radius + g.gap);
            (fits && clear).then_some((centre, radius))
        })?;
        discs.push(found);
    }
    Some(discs)
}

fn place_robot(
    rng: &mut SplitMix64,
    centre: &[f64],
    roi_radius: f64,
    radius: f64,
    gap: f64,
    placed: &[Vec<f64>],
) -> Option<Vec<f64>> {
    let room = roi_radius - radius;
    (0..ATTEMPTS).find_map(|_| {
        let at: Vec<f64> = centre
            .iter()
            .map(|&c| c + rng.uniform(-room, room))
            .collect();
        let inside = navigation::distance(&at, centre) + radius < roi_radius;
        let clear = placed
            .iter()
            .all(|p| navigation::distance(p, &at) > 2.0 * radius + gap);
        (inside && clear).then_some(at)
    })
}

#[allow(clippy::too_many_arguments)]
fn robot(
    rng: &mut SplitMix64,
    g: &RawRandom,
    k: usize,
    start: usize,
    at: Vec<f64>,
    names: &[String],
    body: &Body,
    span: Range<usize>,
) -> Spanned<RawRobot> {
    let safe = g.rois - g.unsafe_rois;
    let mut targets: Vec<usize> = Vec::with_capacity(g.visits);
    while targets.len() < g.visits {
        let z = rng.below(safe);
        if z != start && !targets.contains(&z) {
            targets.push(z);
        }
    }
    let mut labels = BTreeMap::new();
    let mut formula = format!("G[0, {}] !obs", g.horizon.ceil());
    for (j, &z) in targets.iter().enumerate() {
        labels.insert(names[z].clone(), vec![format!("visit{}", j + 1)]);
        let deadline = rng.uniform(g.horizon / 2.0, g.horizon).round().max(1.0);
        formula.push_str(&format!(" && F[0, {deadline}] visit{}", j + 1));
    }
    let raw = RawRobot {
        name: Spanned::new(span.clone(), format!("robot{}", k + 1)),
        class: Some(Spanned::new(span.clone(), body.class.clone())),
        start: None,
        position: Some(at),
        initial: None,
        sensing: g.sensing,
        labels: Some(Spanned::new(span.clone(), labels)),
        formula: Spanned::new(span.clone(), formula),
    };
    Spanned::new(span, raw)
}
