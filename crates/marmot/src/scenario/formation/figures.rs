//! The run's files: CSV traces of every edge and agent, and SVG figures
//! analogous to thesis Figs. 3.2-3.6.

use control::formation::graph::distance;
use dynamics::rigid_body::STATE_LEN;

use super::outcome::{position, Outcome};
use crate::report::figure::{Band, Figure, FigureError, Level, Panel, Series};
use crate::report::OutputFile;

/// Figures show at most this many edges or agents.
const FIGURE_ITEMS: usize = 6;

const ANGLES: [&str; 3] = ["roll", "pitch", "yaw"];
const VELOCITIES: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

impl Outcome<'_> {
    /// CSV traces and the figures (analogues of thesis Figs. 3.2-3.6).
    pub(super) fn files(&self) -> Result<Vec<OutputFile>, FigureError> {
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

    /// ` (first {limit} of {count} {what})` when a figure leaves some out.
    fn shown(&self, limit: usize, count: usize, what: &str) -> String {
        if count > limit {
            format!(" (first {limit} of {count} {what})")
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
            self.shown(FIGURE_ITEMS, pairs.len(), "edges")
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
            self.shown(FIGURE_ITEMS, pairs.len(), "edges")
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
            self.shown(2 * FIGURE_ITEMS, pairs.len(), "edges")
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
            self.shown(FIGURE_ITEMS, n, "agents")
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
            self.shown(FIGURE_ITEMS, n, "agents")
        );
        self.figure(title, panels.collect())
    }
}
