//! The report page's animation of the closed loop (6.2) under the
//! synthesised runs (Sec. 6.6): the region of interest with its labelled
//! regions, each agent's position, the links of the coupling graph; and
//! each agent's service word read off its continuous trajectory with the
//! monitor's verdict on its task, drawn below them.

use abstraction::Coupling;

use super::Outcome;
use crate::report::animation::{Animation, Frame, Region, Robot, Shape};
use crate::report::word_timeline::Word;

/// The closed loop's animation; `None` without a closed loop or when
/// positions are not planar.
pub(super) fn animation(o: &Outcome<'_>) -> Option<Animation> {
    let lp = o.closed_loop.as_ref()?;
    let abs = &o.built.abstraction;
    let dim = abs.coupling().dim();
    if dim != 2 {
        return None;
    }
    let cells = abs.cells();
    let roi = cells.roi();
    let boxed = |name: &str, b: &abstraction::Cuboid| Region {
        name: name.to_string(),
        shape: Shape::Box {
            lo: [b.lo()[0], b.lo()[1]],
            hi: [b.hi()[0], b.hi()[1]],
        },
        unsafe_region: false,
    };
    let regions = std::iter::once(boxed("", roi))
        .chain(
            cells
                .decomposition()
                .regions()
                .iter()
                .map(|r| boxed(&r.name, &r.bounds)),
        )
        .collect();
    let n = o.built.positions.len();
    let robots = (0..n)
        .map(|i| Robot::new(i, format!("agent {}", i + 1), 0.0))
        .collect();
    let links: Vec<[usize; 2]> = abs
        .coupling()
        .graph()
        .edges()
        .iter()
        .map(|&(i, j)| [i, j])
        .collect();
    Some(Animation::sampled(
        [[roi.lo()[0], roi.hi()[0]], [roi.lo()[1], roi.hi()[1]]],
        regions,
        robots,
        lp.times.len(),
        |k| Frame {
            t: lp.times[k],
            positions: (0..n)
                .map(|i| [lp.states[k][i * dim], lp.states[k][i * dim + 1]])
                .collect(),
            links: links.clone(),
            ..Frame::default()
        },
    ))
}

/// Each agent's service word read off the closed loop with its task's
/// verdict: `synthesis::verify` let the run through, so every task holds on
/// its word (the summary's `verification.monitor`).
pub(super) fn words(o: &Outcome<'_>) -> Vec<Word> {
    let Some(lp) = o.closed_loop.as_ref() else {
        return Vec::new();
    };
    lp.service_words
        .iter()
        .zip(&o.built.formulas)
        .enumerate()
        .filter_map(|(i, (word, f))| Word::new(&format!("agent {}", i + 1), word, f, "satisfied"))
        .collect()
}
