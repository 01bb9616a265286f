//! Files of `--out DIR`: traces of the closed loop and of the runs, and in
//! the plane the figures of Section 6.6 (Fig. 6.7): the cells' regions with
//! their labels, the agents' reachable cells over time, the synthesised runs
//! and the continuous trajectories.

use abstraction::{CellId, Coupling, Cuboid};

use super::Outcome;
use crate::report::figure::{Figure, FigureError, Panel, Series};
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
        files.push(OutputFile::svg("figures/cells.svg", &cells(o))?);
        files.push(OutputFile::svg("figures/reachable.svg", &reachable(o))?);
        if o.synthesis.runs.is_some() {
            files.push(OutputFile::svg("figures/runs.svg", &runs(o))?);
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

/// The region of interest and the labelled regions, named with their services.
fn regions(o: &Outcome<'_>) -> Vec<Series> {
    let cells = o.built.abstraction.cells();
    let mut series = vec![Series {
        label: "region of interest".into(),
        points: outline(cells.roi()),
    }];
    for r in cells.decomposition().regions() {
        let services: Vec<String> = r
            .services
            .iter()
            .map(|(a, s)| {
                format!(
                    "{}: {}",
                    a + 1,
                    s.iter().cloned().collect::<Vec<_>>().join(" ")
                )
            })
            .collect();
        series.push(Series {
            label: format!("{} ({})", r.name, services.join("; ")),
            points: outline(&r.bounds),
        });
    }
    series
}

fn plane(title: &str, series: Vec<Series>) -> Figure {
    Figure {
        title: title.into(),
        x_label: "x".into(),
        panels: vec![Panel {
            title: String::new(),
            y_label: "y".into(),
            series,
            ..Panel::default()
        }],
    }
}

fn cells(o: &Outcome<'_>) -> Figure {
    let mut series = regions(o);
    for (i, p) in o.built.positions.iter().enumerate() {
        let d = 0.1;
        series.push(Series {
            label: format!("agent {} start", i + 1),
            points: vec![
                (p[0] - d, p[1] - d),
                (p[0] + d, p[1] + d),
                (p[0], p[1]),
                (p[0] - d, p[1] + d),
                (p[0] + d, p[1] - d),
            ],
        });
    }
    let abs = &o.built.abstraction;
    plane(
        &format!(
            "Cells: {} compliant cells of diameter <= {} (grid {:?})",
            abs.cells().len(),
            abs.discretization().d_max,
            abs.cells().grid_counts()
        ),
        series,
    )
}

/// Fig. 6.7: the hull of each agent's reachable cells at each explored step.
fn reachable(o: &Outcome<'_>) -> Figure {
    let abs = &o.built.abstraction;
    let mut series = regions(o);
    for layer in o.layers.layers.iter().skip(1) {
        for (i, cells) in layer.cells.iter().enumerate() {
            series.push(Series {
                label: format!("agent {} at step {}", i + 1, layer.step),
                points: hull(cells, abs),
            });
        }
    }
    let last = o.layers.layers.last().map_or(0, |l| l.step);
    plane(
        &format!("Reachable cells of each agent in T_p up to step {last} (outlines)"),
        series,
    )
}

fn runs(o: &Outcome<'_>) -> Figure {
    let abs = &o.built.abstraction;
    let dim = 2;
    let mut series = regions(o);
    if let Some((runs, _)) = &o.synthesis.runs {
        let steps = abstraction::synthesis::Horizon::of(runs).steps();
        for (i, r) in runs.iter().enumerate() {
            let points = (0..=steps)
                .map(|k| {
                    let c = abs.cells().cell(r.at(k)).bounds.centre();
                    (c[0], c[1])
                })
                .collect();
            series.push(Series {
                label: format!("run of agent {} (cell centres)", i + 1),
                points,
            });
        }
    }
    if let Some(lp) = &o.closed_loop {
        for i in 0..o.built.positions.len() {
            series.push(Series {
                label: format!("x_{}(t)", i + 1),
                points: lp
                    .states
                    .iter()
                    .map(|x| (x[i * dim], x[i * dim + 1]))
                    .collect(),
            });
        }
    }
    plane(
        "Synthesised runs and the continuous closed loop (6.2)",
        series,
    )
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
