//! Files of `--out DIR`: traces of the closed loop and of the runs, and in
//! the plane the figures of Section 6.6 (Fig. 6.7): the cells' regions with
//! their labels, the agents' reachable cells over time, the synthesised runs
//! and the continuous trajectories, as maps with equal scales on both axes.

use abstraction::{CellId, Coupling, Cuboid};

use super::Outcome;
use crate::report::figure::FigureError;
use crate::report::plane::{Mark, Plane, PlaneRegion, Track};
use crate::report::OutputFile;

/// The traces, and the figures when positions are planar.
pub(super) fn files(o: &Outcome<'_>) -> Result<Vec<OutputFile>, FigureError> {
    let abs = &o.built.abstraction;
    let n = abs.coupling().graph().agents();
    let dim = abs.coupling().dim();
    let mut files = Vec::new();
    if let Some(lp) = &o.closed_loop {
        let mut header = vec!["t".to_string()];
        header.extend((1..=n).flat_map(|i| (1..=dim).map(move |a| format!("x{i}_{a}"))));
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = lp.times.iter().zip(&lp.states).map(|(t, x)| {
            std::iter::once(*t)
                .chain(x.iter().copied())
                .collect::<Vec<f64>>()
        });
        files.push(OutputFile::csv("traces/closed_loop.csv", &header, rows));
    }
    if let Some((runs, _)) = &o.synthesis.runs {
        let steps = abstraction::synthesis::Horizon::of(runs).steps();
        let mut header = vec!["step".to_string()];
        header.extend((1..=n).map(|i| format!("cell{i}")));
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = (0..=steps).map(|k| {
            std::iter::once(k as f64)
                .chain(runs.iter().map(|r| r.at(k).0 as f64))
                .collect::<Vec<f64>>()
        });
        files.push(OutputFile::csv("traces/runs.csv", &header, rows));
    }
    if dim == 2 {
        let svg = |name: &str, plane: Plane| -> Result<OutputFile, FigureError> {
            Ok(OutputFile {
                name: name.into(),
                contents: plane.to_svg()?,
            })
        };
        files.push(svg("figures/cells.svg", cells(o))?);
        files.push(svg("figures/reachable.svg", reachable(o))?);
        if o.synthesis.runs.is_some() {
            files.push(svg("figures/runs.svg", runs(o))?);
        }
    }
    Ok(files)
}

fn outline(b: &Cuboid) -> Vec<(f64, f64)> {
    let (lo, hi) = (b.lo(), b.hi());
    vec![
        (lo[0], lo[1]),
        (hi[0], lo[1]),
        (hi[0], hi[1]),
        (lo[0], hi[1]),
        (lo[0], lo[1]),
    ]
}

fn corners(b: &Cuboid) -> ((f64, f64), (f64, f64)) {
    ((b.lo()[0], b.lo()[1]), (b.hi()[0], b.hi()[1]))
}

/// The map of the region of interest with its labelled regions (named,
/// their services per agent in the legend) and, when `grid`, every cell.
fn map(o: &Outcome<'_>, title: String, grid: bool) -> Plane {
    let cells = o.built.abstraction.cells();
    let roi = cells.roi();
    let regions = cells
        .decomposition()
        .regions()
        .iter()
        .map(|r| {
            let services: Vec<String> = r
                .services
                .iter()
                .map(|(a, s)| {
                    let s: Vec<&str> = s.iter().map(String::as_str).collect();
                    format!("agent {} {}", a + 1, s.join(" "))
                })
                .collect();
            let (lo, hi) = corners(&r.bounds);
            PlaneRegion {
                name: r.name.clone(),
                legend: services.join(", "),
                lo,
                hi,
                ..PlaneRegion::default()
            }
        })
        .collect();
    let grid = if grid {
        (0..cells.len())
            .map(|l| corners(&cells.cell(CellId(l)).bounds))
            .collect()
    } else {
        vec![corners(roi)]
    };
    Plane {
        title,
        view: ((roi.lo()[0], roi.hi()[0]), (roi.lo()[1], roi.hi()[1])),
        grid,
        regions,
        tracks: Vec::new(),
    }
}

/// Every cell, the regions and the agents' initial positions.
fn cells(o: &Outcome<'_>) -> Plane {
    let abs = &o.built.abstraction;
    let mut plane = map(
        o,
        format!(
            "Cells: {} compliant cells of diameter <= {} (grid {:?})",
            abs.cells().len(),
            abs.discretization().d_max,
            abs.cells().grid_counts()
        ),
        true,
    );
    for (i, p) in o.built.positions.iter().enumerate() {
        plane.tracks.push(Track {
            label: format!("agent {} start", i + 1),
            colour: i,
            mark: Mark::Cross,
            points: vec![(p[0], p[1])],
        });
    }
    plane
}

/// Fig. 6.7: the hull of each agent's reachable cells at each explored step.
fn reachable(o: &Outcome<'_>) -> Plane {
    let abs = &o.built.abstraction;
    let last = o.layers.layers.last().map_or(0, |l| l.step);
    let mut plane = map(
        o,
        format!("Reachable cells of each agent in T_p up to step {last} (outlines)"),
        false,
    );
    for layer in o.layers.layers.iter().skip(1) {
        for (i, cells) in layer.cells.iter().enumerate() {
            let label = if layer.step == 1 {
                format!("agent {}, steps 1 to {last}", i + 1)
            } else {
                String::new()
            };
            plane.tracks.push(Track {
                label,
                colour: i,
                mark: Mark::Line,
                points: hull(cells, abs),
            });
        }
    }
    plane
}

/// The closed-loop trajectories, with the runs' cell centres on top.
fn runs(o: &Outcome<'_>) -> Plane {
    let abs = &o.built.abstraction;
    let dim = 2;
    let mut plane = map(
        o,
        "Synthesised runs (cell centres) and the closed loop (6.2)".into(),
        false,
    );
    if let Some(lp) = &o.closed_loop {
        for i in 0..o.built.positions.len() {
            plane.tracks.push(Track {
                label: format!("x{}(t)", i + 1),
                colour: i,
                mark: Mark::Line,
                points: lp
                    .states
                    .iter()
                    .map(|x| (x[i * dim], x[i * dim + 1]))
                    .collect(),
            });
        }
    }
    if let Some((runs, _)) = &o.synthesis.runs {
        let steps = abstraction::synthesis::Horizon::of(runs).steps();
        for (i, r) in runs.iter().enumerate() {
            let points = (0..=steps)
                .map(|k| {
                    let c = abs.cells().cell(r.at(k)).bounds.centre();
                    (c[0], c[1])
                })
                .collect();
            plane.tracks.push(Track {
                label: format!("run of agent {} (cell centres)", i + 1),
                colour: i,
                mark: Mark::Dots,
                points,
            });
        }
    }
    plane
}

/// The convex hull (closed polygon) of the corners of `cells`.
fn hull<C: Coupling>(cells: &[CellId], abs: &abstraction::Abstraction<C>) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = cells
        .iter()
        .flat_map(|&l| outline(&abs.cells().cell(l).bounds).into_iter().take(4))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    lower.extend(upper);
    lower
}
