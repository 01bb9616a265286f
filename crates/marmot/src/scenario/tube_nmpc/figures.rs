//! The run's files: CSV traces per agent and of the solves, and SVG figures
//! analogous to thesis Figs. 4.2-4.10 (errors with nominal and real and the
//! tube, trajectories with the tube around the nominal, the workspace,
//! neighbour distances with their thresholds, inputs with their bounds).

use control::decentralized::distance;
use control::nmpc::SolveStatus;
use control::tube::Region;

use super::outcome::Outcome;
use crate::report::figure::{Band, Figure, FigureError, Level, Panel, Series};
use crate::report::plane::{Mark, Plane, Track};
use crate::report::OutputFile;

/// Figures are drawn for at most this many agents.
const FIGURE_AGENTS: usize = 6;

impl Outcome<'_> {
    /// Traces and figures.
    pub(super) fn files(&self) -> Result<Vec<OutputFile>, FigureError> {
        let s = self.scenario;
        let mut files: Vec<OutputFile> = (0..s.roster.labels.len())
            .map(|i| self.agent_csv(i))
            .collect();
        files.push(self.solves_csv());
        for i in 0..s.roster.labels.len().min(FIGURE_AGENTS) {
            let label = &s.roster.labels[i];
            files.push(OutputFile::svg(
                format!("figures/fig4.2-errors-agent-{label}.svg"),
                &self.error_figure(i),
            )?);
            files.push(OutputFile::plane(
                format!("figures/fig4.3-tube-agent-{label}.svg"),
                &self.tube_figure(i),
            )?);
        }
        files.push(OutputFile::plane(
            "figures/fig4.8-workspace.svg",
            &self.workspace_figure(),
        )?);
        if s.roster.neighbours.iter().any(|n| !n.is_empty()) {
            files.push(OutputFile::svg(
                "figures/fig4.9-neighbour-distances.svg",
                &self.distance_figure(),
            )?);
        }
        files.push(OutputFile::svg(
            "figures/fig4.10-inputs.svg",
            &self.input_figure(),
        )?);
        Ok(files)
    }

    fn line(&self, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
        self.trace
            .times
            .iter()
            .enumerate()
            .map(|(k, &t)| (t, f(k)))
            .collect()
    }

    /// Real and nominal error per component, the tube `ē ± r` around the nominal (Figs. 4.2, 4.4, 4.6).
    fn error_figure(&self, i: usize) -> Figure {
        let s = self.scenario;
        let a = &self.trace.agents[i];
        let r = s.design(i).radius;
        let xd = &s.roster.targets[i];
        let n = xd.len();
        let panels = (0..n)
            .map(|c| {
                let radius = if c < s.sets.state.dim() {
                    r
                } else {
                    s.design(i).velocity_radius.unwrap_or(r)
                };
                Panel {
                    title: format!("agent {}, component {}", s.roster.labels[i], c + 1),
                    y_label: format!("e_{}", c + 1),
                    series: vec![
                        Series {
                            label: format!("e_{} (real)", c + 1),
                            points: self.line(|k| a.states[k][c] - xd[c]),
                        },
                        Series {
                            label: format!("ē_{} (nominal)", c + 1),
                            points: self.line(|k| a.nominal[k][c] - xd[c]),
                        },
                    ],
                    bands: vec![Band {
                        label: "tube ē ± r".into(),
                        lower: self.line(|k| a.nominal[k][c] - xd[c] - radius),
                        upper: self.line(|k| a.nominal[k][c] - xd[c] + radius),
                    }],
                    levels: Vec::new(),
                }
            })
            .collect();
        Figure {
            title: format!(
                "Errors of agent {}: real e and nominal ē with the tube (cf. Fig. 4.2)",
                s.roster.labels[i]
            ),
            x_label: "time [s]".into(),
            panels,
        }
    }

    /// The trajectory in the plane of the first two position components,
    /// with the tube's boundary: the nominal offset by `±r` along its normal
    /// (Figs. 4.3, 4.5, 4.7), at one scale on both axes.
    fn tube_figure(&self, i: usize) -> Plane {
        let s = self.scenario;
        let a = &self.trace.agents[i];
        let r = s.design(i).radius;
        let (c0, c1) = plane(&s.roster.position);
        let real: Vec<(f64, f64)> = a.states.iter().map(|x| (x[c0], x[c1])).collect();
        let nominal: Vec<(f64, f64)> = a.nominal.iter().map(|x| (x[c0], x[c1])).collect();
        let (left, right) = offsets(&nominal, r);
        let target = circle(&s.roster.targets[i], c0, c1, 0.05);
        let view = view(
            [&real, &nominal, &left, &right, &target]
                .into_iter()
                .flatten(),
            None,
        );
        let track = |label: &str, colour, mark, points| Track {
            label: label.into(),
            colour,
            mark,
            points,
        };
        Plane {
            title: format!(
                "Agent {}: real and nominal trajectory with the tube of radius {r:.4} (cf. Fig. 4.3)",
                s.roster.labels[i]
            ),
            view,
            tracks: vec![
                track("tube boundary", 2, Mark::Line, left),
                track("", 2, Mark::Line, right),
                track("nominal x̄", 1, Mark::Line, nominal),
                track("real x", 0, Mark::Line, real),
                track("target", 3, Mark::Line, target),
            ],
            ..Plane::default()
        }
    }

    /// All agents in the workspace `W` with their bodies at start and
    /// target (Fig. 4.8), at one scale on both axes: an agent's path, start
    /// and target in its colour.
    fn workspace_figure(&self) -> Plane {
        let s = self.scenario;
        let (c0, c1) = plane(&s.roster.position);
        let mut tracks = Vec::new();
        for (i, a) in self.trace.agents.iter().enumerate() {
            let label = &s.roster.labels[i];
            let body = s.roster.bodies[i].unwrap_or(0.05);
            let track = |label: String, mark, points| Track {
                label,
                colour: i,
                mark,
                points,
            };
            let target = &s.roster.targets[i];
            tracks.push(track(
                format!("agent {label}"),
                Mark::Line,
                a.states.iter().map(|x| (x[c0], x[c1])).collect(),
            ));
            if let Some(x0) = a.states.first() {
                tracks.push(track(String::new(), Mark::Line, circle(x0, c0, c1, body)));
                tracks.push(track(
                    format!("agent {label} start"),
                    Mark::Dots,
                    vec![(x0[c0], x0[c1])],
                ));
            }
            tracks.push(track(
                String::new(),
                Mark::Line,
                circle(target, c0, c1, body),
            ));
            tracks.push(track(
                format!("agent {label} target"),
                Mark::Cross,
                vec![(target[c0], target[c1])],
            ));
        }
        let frame = self.workspace_box();
        Plane {
            title: "The agents in the workspace W (cf. Fig. 4.8)".into(),
            view: view(tracks.iter().flat_map(|t| &t.points), frame),
            grid: frame.into_iter().collect(),
            tracks,
            ..Plane::default()
        }
    }

    /// The state set `W` in the plane `(c0, c1)`, when finite there.
    pub(super) fn workspace_box(&self) -> Option<(Point, Point)> {
        let b = &self.scenario.sets.state;
        let (c0, c1) = plane(&self.scenario.roster.position);
        (b.dim() > c0.max(c1))
            .then(|| ((b.lo[c0], b.lo[c1]), (b.hi[c0], b.hi[c1])))
            .filter(|(lo, hi)| [lo.0, lo.1, hi.0, hi.1].iter().all(|v| v.is_finite()))
    }

    /// Distances between neighbours, with the sensing radius (connectivity) and the collision distance (Fig. 4.9).
    fn distance_figure(&self) -> Figure {
        let s = self.scenario;
        let pos = |x: &[f64]| {
            s.roster
                .position
                .iter()
                .map(|&c| x[c])
                .collect::<Vec<f64>>()
        };
        let mut series = Vec::new();
        let mut levels = Vec::new();
        for (i, set) in s.roster.neighbours.iter().enumerate() {
            for &j in set
                .iter()
                .filter(|&&j| j > i || !s.roster.neighbours[j].contains(&i))
            {
                series.push(Series {
                    label: format!("‖x_{} − x_{}‖", s.roster.labels[i], s.roster.labels[j]),
                    points: self.line(|k| {
                        distance(
                            &pos(&self.trace.agents[i].states[k]),
                            &pos(&self.trace.agents[j].states[k]),
                        )
                    }),
                });
            }
            if !set.is_empty() && !levels.iter().any(|l: &Level| l.y == s.roster.sensing[i]) {
                levels.push(Level {
                    label: format!("sensing radius {}", s.roster.sensing[i]),
                    y: s.roster.sensing[i],
                });
            }
        }
        if s.roster.collision {
            for (i, set) in s.roster.neighbours.iter().enumerate() {
                for &j in set {
                    let y = s.roster.bodies[i].unwrap_or(0.0) + s.roster.bodies[j].unwrap_or(0.0);
                    if !levels.iter().any(|l| l.y == y) {
                        levels.push(Level {
                            label: format!("collision r_i + r_j = {y}"),
                            y,
                        });
                    }
                }
            }
        }
        Figure {
            title: "Distances between neighbouring agents (cf. Fig. 4.9)".into(),
            x_label: "time [s]".into(),
            panels: vec![Panel {
                title: String::new(),
                y_label: "distance".into(),
                series,
                bands: Vec::new(),
                levels,
            }],
        }
    }

    /// Applied inputs per agent with the bounds of `U` (Fig. 4.10).
    fn input_figure(&self) -> Figure {
        let s = self.scenario;
        let panels = self
            .trace
            .agents
            .iter()
            .enumerate()
            .take(FIGURE_AGENTS)
            .map(|(i, a)| {
                let m = a.inputs.first().map_or(0, Vec::len);
                let series = (0..m)
                    .map(|c| Series {
                        label: format!("u_{}", c + 1),
                        points: self.line(|k| a.inputs[k][c]),
                    })
                    .collect();
                let levels = match &s.sets.input {
                    Region::Box(b) => {
                        let mut l = Vec::new();
                        for c in 0..b.dim() {
                            for (y, which) in [(b.lo[c], "lower"), (b.hi[c], "upper")] {
                                if !l.iter().any(|x: &Level| x.y == y) {
                                    l.push(Level {
                                        label: format!("{which} bound of U ({y})"),
                                        y,
                                    });
                                }
                            }
                        }
                        l
                    }
                    Region::Ball { radius, .. } => vec![
                        Level {
                            label: format!("±radius of U ({radius})"),
                            y: *radius,
                        },
                        Level {
                            label: String::new(),
                            y: -radius,
                        },
                    ],
                };
                Panel {
                    title: format!("agent {}", s.roster.labels[i]),
                    y_label: "u".into(),
                    series,
                    bands: Vec::new(),
                    levels,
                }
            });
        Figure {
            title: "Applied inputs u = ū + κ with the bounds of U (cf. Fig. 4.10)".into(),
            x_label: "time [s]".into(),
            panels: panels.collect(),
        }
    }

    fn agent_csv(&self, i: usize) -> OutputFile {
        let a = &self.trace.agents[i];
        let n = a.states.first().map_or(0, Vec::len);
        let m = a.inputs.first().map_or(0, Vec::len);
        let mut header = vec!["t".to_string()];
        header.extend((1..=n).map(|c| format!("x{c}")));
        header.extend((1..=n).map(|c| format!("xbar{c}")));
        header.extend((1..=m).map(|c| format!("u{c}")));
        header.extend((1..=m).map(|c| format!("ubar{c}")));
        header.extend((1..=n).map(|c| format!("w{c}")));
        header.extend((1..=n).map(|c| format!("e{c}")));
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = (0..self.trace.times.len()).map(|k| {
            let mut row = vec![self.trace.times[k]];
            for v in [
                &a.states[k],
                &a.nominal[k],
                &a.inputs[k],
                &a.nominal_inputs[k],
                &a.disturbances[k],
            ] {
                row.extend(v.iter().copied());
            }
            // The deviation from the nominal state that the tube bounds (4.11).
            row.extend(a.states[k].iter().zip(&a.nominal[k]).map(|(x, xb)| x - xb));
            row
        });
        OutputFile::csv(
            format!("traces/agent-{}.csv", self.scenario.roster.labels[i]),
            &header,
            rows,
        )
    }

    fn solves_csv(&self) -> OutputFile {
        let header = [
            "t",
            "agent",
            "status",
            "fallback",
            "solve_ms",
            "cost",
            "inner_iterations",
            "violation",
        ];
        let mut rows = Vec::new();
        for (i, a) in self.trace.agents.iter().enumerate() {
            for (k, r) in a.solves.iter().enumerate() {
                let status = match r.status {
                    SolveStatus::Converged => 0.0,
                    SolveStatus::MaxIterations => 1.0,
                    SolveStatus::Infeasible { .. } => 2.0,
                    SolveStatus::NotFinite => 3.0,
                };
                let t = self
                    .trace
                    .sampling_times
                    .get(k)
                    .copied()
                    .unwrap_or(f64::NAN);
                rows.push(vec![
                    t,
                    (i + 1) as f64,
                    status,
                    f64::from(u8::from(r.fallback)),
                    r.solve_time.as_secs_f64() * 1e3,
                    r.cost,
                    r.inner_iterations as f64,
                    r.violation,
                ]);
            }
        }
        OutputFile::csv("traces/solves.csv", &header, rows)
    }
}

/// The two state components drawn as the plane.
pub(super) fn plane(position: &[usize]) -> (usize, usize) {
    match position {
        [a, b, ..] => (*a, *b),
        [a] => (*a, *a),
        [] => (0, 0),
    }
}

/// A circle of radius `r` around `x` in the plane `(c0, c1)`.
fn circle(x: &[f64], c0: usize, c1: usize, r: f64) -> Vec<(f64, f64)> {
    (0..=48)
        .map(|k| {
            let a = k as f64 / 48.0 * std::f64::consts::TAU;
            (x[c0] + r * a.cos(), x[c1] + r * a.sin())
        })
        .collect()
}

/// A point of the plane.
type Point = (f64, f64);

/// The part of the plane shown: the box around `points` and `frame`, with
/// a twentieth of its size around it.
pub(super) fn view<'a>(
    points: impl Iterator<Item = &'a Point>,
    frame: Option<(Point, Point)>,
) -> (Point, Point) {
    let corners = frame.into_iter().flat_map(|(lo, hi)| [lo, hi]);
    let all = points
        .copied()
        .chain(corners)
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for p in all {
        lo = (lo.0.min(p.0), lo.1.min(p.1));
        hi = (hi.0.max(p.0), hi.1.max(p.1));
    }
    let pad = ((hi.0 - lo.0).max(hi.1 - lo.1) / 20.0).max(1e-3);
    ((lo.0 - pad, hi.0 + pad), (lo.1 - pad, hi.1 + pad))
}

/// The curves at distance `r` left and right of a polyline (its tube's boundary).
fn offsets(points: &[Point], r: f64) -> (Vec<Point>, Vec<Point>) {
    let mut left = Vec::with_capacity(points.len());
    let mut right = Vec::with_capacity(points.len());
    let mut normal = (0.0, 1.0);
    for k in 0..points.len() {
        let (a, b) = (
            points[k.saturating_sub(1)],
            points[(k + 1).min(points.len() - 1)],
        );
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt();
        if len > 1e-9 {
            normal = (-dy / len, dx / len);
        }
        let p = points[k];
        left.push((p.0 + r * normal.0, p.1 + r * normal.1));
        right.push((p.0 - r * normal.0, p.1 - r * normal.1));
    }
    (left, right)
}
