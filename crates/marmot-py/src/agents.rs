//! Traces grouped per robot or agent: its time, states, inputs and errors,
//! read off the columns of the CSV traces `marmot run --out` writes
//! ([`Trace`]), so that the CSV stays the one source of the numbers and the
//! groups cannot drift from it.
//!
//! Which column belongs to which agent and group follows each kind's CSV
//! header (docs/python.md):
//! - `tube-nmpc`: `traces/agent-<label>.csv`; `x`, `u`, the nominal `x̄`,
//!   `ū`, the disturbance `w`, and the errors `e = x − x̄` of the tube (4.14);
//! - `formation`: `agents.csv`, columns `<name>_<i>`; the 12 states, the
//!   inputs `u`, the velocity errors `e_` (3.5) and their bounds `rho_`;
//! - `navigation`: `trajectories.csv`, `<robot>_x<k>` (the position) and
//!   `<robot>_u<k>`; with a tube, `tube.csv`'s `<robot>_state<k>` and
//!   `<robot>_nominal<k>` and the errors `state − nominal`;
//! - `coupled-abstraction`: `traces/closed_loop.csv`, `x<i>_<a>`, states only.
//!
//! The other kinds (`monitor`, `timed-plan`) simulate nothing: no agents.

use crate::scenario::Trace;
use crate::Error;

/// Samples of some columns of one agent: `rows[s][c]` is column `c` at sample `s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// `states`, `inputs`, `errors`, or a kind's own (`nominal_states`, ...).
    pub name: String,
    /// The CSV columns it holds, or `a-b` for an error computed as `a − b`.
    pub columns: Vec<String>,
    /// One row per sample of the agent's time.
    pub rows: Vec<Vec<f64>>,
}

/// One robot's or agent's trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Agent {
    /// Its label in the scenario (a robot's name, an agent's label or index).
    pub name: String,
    /// The sample times, the CSV's `t`.
    pub t: Vec<f64>,
    /// `states`, `inputs`, `errors` (possibly without columns), then the kind's own.
    pub groups: Vec<Group>,
}

/// The three groups every agent has, in this order.
const BASIC: [&str; 3] = ["states", "inputs", "errors"];

/// The agents of a run of `kind` whose CSV traces are `traces`.
///
/// # Errors
/// When a trace the kind writes lacks the columns its header promises
/// (a bug of the writer, not of the input).
pub fn agents(kind: &str, traces: &[Trace]) -> Result<Vec<Agent>, Error> {
    match kind {
        "tube-nmpc" => traces
            .iter()
            .filter_map(|t| Some((t.name.strip_prefix("traces/agent-")?, t)))
            .map(|(label, t)| {
                let mut agent = split(t, |c| tube_nmpc_column(c).map(|g| (label.to_string(), g)))
                    .into_iter()
                    .next()
                    .ok_or_else(|| Error(format!("{}.csv: no state column", t.name)))?;
                difference(&mut agent, "states", "nominal_states")?;
                Ok(agent)
            })
            .collect(),
        "formation" => Ok(find(traces, "agents").map_or_else(Vec::new, |t| {
            split(t, |c| {
                let (base, index) = c.rsplit_once('_')?;
                Some((index.to_string(), formation_group(base)?))
            })
        })),
        "navigation" => navigation(traces),
        "coupled-abstraction" => Ok(find(traces, "traces/closed_loop").map_or_else(
            Vec::new,
            |t| {
                split(t, |c| {
                    let (agent, _) = c.strip_prefix('x')?.split_once('_')?;
                    Some((agent.to_string(), "states"))
                })
            },
        )),
        _ => Ok(Vec::new()),
    }
}

fn find<'a>(traces: &'a [Trace], name: &str) -> Option<&'a Trace> {
    traces.iter().find(|t| t.name == name)
}

/// `tube-nmpc`'s columns: `x1`, `xbar1`, `u1`, `ubar1`, `w1`, ...
fn tube_nmpc_column(column: &str) -> Option<&'static str> {
    let base = column.trim_end_matches(|c: char| c.is_ascii_digit());
    match base {
        "x" => Some("states"),
        "u" => Some("inputs"),
        "xbar" => Some("nominal_states"),
        "ubar" => Some("nominal_inputs"),
        "w" => Some("disturbances"),
        _ => None,
    }
}

/// `formation`'s columns without their `_<i>`.
fn formation_group(base: &str) -> Option<&'static str> {
    const STATES: [&str; 12] = [
        "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz",
    ];
    if STATES.contains(&base) {
        Some("states")
    } else if base.starts_with('u') {
        Some("inputs")
    } else if base.starts_with("e_") {
        Some("errors")
    } else if base.starts_with("rho_") {
        Some("bounds")
    } else {
        None
    }
}

/// `navigation`: positions and inputs, and with a tube the real and nominal
/// states and their difference.
fn navigation(traces: &[Trace]) -> Result<Vec<Agent>, Error> {
    let Some(paths) = find(traces, "trajectories") else {
        return Ok(Vec::new());
    };
    let by_suffix = |c: &str, groups: [(&str, &'static str); 2]| {
        let (robot, component) = c.rsplit_once('_')?;
        let base = component.trim_end_matches(|c: char| c.is_ascii_digit());
        let group = groups.iter().find(|(b, _)| *b == base)?.1;
        Some((robot.to_string(), group))
    };
    let mut robots = split(paths, |c| by_suffix(c, [("x", "states"), ("u", "inputs")]));
    if let Some(tube) = find(traces, "tube") {
        let tubed = split(tube, |c| {
            by_suffix(c, [("state", "tube_states"), ("nominal", "nominal_states")])
        });
        for extra in tubed {
            if let Some(robot) = robots.iter_mut().find(|r| r.name == extra.name) {
                robot
                    .groups
                    .extend(extra.groups.into_iter().skip(BASIC.len()));
                difference(robot, "tube_states", "nominal_states")?;
            }
        }
    }
    Ok(robots)
}

/// The trace's `t` column (every [`Trace`] has one).
fn time(trace: &Trace) -> Vec<f64> {
    let t = trace.columns.iter().position(|c| c == "t").unwrap_or(0);
    trace.rows.iter().map(|r| r[t]).collect()
}

/// The columns `at` of `trace` as the group `name`.
fn group(name: &str, trace: &Trace, at: &[usize]) -> Group {
    Group {
        name: name.to_string(),
        columns: at.iter().map(|&j| trace.columns[j].clone()).collect(),
        rows: trace
            .rows
            .iter()
            .map(|r| at.iter().map(|&j| r[j]).collect())
            .collect(),
    }
}

/// The agents of `trace`, in the order their first column comes: `key`
/// gives a column's agent and group (`None`: `t` and other columns).
fn split<'a>(trace: &Trace, key: impl Fn(&str) -> Option<(String, &'a str)>) -> Vec<Agent> {
    let mut owners: Vec<(String, Vec<(&'a str, usize)>)> = Vec::new();
    for (j, column) in trace.columns.iter().enumerate() {
        let Some((agent, g)) = key(column) else {
            continue;
        };
        match owners.iter_mut().find(|(a, _)| *a == agent) {
            Some((_, cols)) => cols.push((g, j)),
            None => owners.push((agent, vec![(g, j)])),
        }
    }
    owners
        .into_iter()
        .map(|(name, cols)| {
            let mut names: Vec<&str> = BASIC.to_vec();
            for (g, _) in &cols {
                if !names.contains(g) {
                    names.push(g);
                }
            }
            let groups = names
                .iter()
                .map(|g| {
                    let at: Vec<usize> = cols
                        .iter()
                        .filter(|(c, _)| c == g)
                        .map(|&(_, j)| j)
                        .collect();
                    group(g, trace, &at)
                })
                .collect();
            Agent {
                name,
                t: time(trace),
                groups,
            }
        })
        .collect()
}

/// Sets the agent's `errors` to `minuend − subtrahend`, column by column.
fn difference(agent: &mut Agent, minuend: &str, subtrahend: &str) -> Result<(), Error> {
    let of = |name: &str| {
        agent
            .groups
            .iter()
            .find(|g| g.name == name)
            .ok_or_else(|| Error(format!("agent {}: no {name} in its trace", agent.name)))
    };
    let (a, b) = (of(minuend)?, of(subtrahend)?);
    if a.columns.len() != b.columns.len() {
        return Err(Error(format!(
            "agent {}: {} {minuend} but {} {subtrahend} columns",
            agent.name,
            a.columns.len(),
            b.columns.len()
        )));
    }
    let columns = a
        .columns
        .iter()
        .zip(&b.columns)
        .map(|(x, y)| format!("{x}-{y}"))
        .collect();
    let rows = a
        .rows
        .iter()
        .zip(&b.rows)
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p - q).collect())
        .collect();
    let errors = Group {
        name: "errors".into(),
        columns,
        rows,
    };
    if let Some(slot) = agent.groups.iter_mut().find(|g| g.name == "errors") {
        *slot = errors;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trace(name: &str, columns: &[&str], rows: Vec<Vec<f64>>) -> Trace {
        Trace {
            name: name.into(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows,
        }
    }

    fn group<'a>(agent: &'a Agent, name: &str) -> &'a Group {
        agent.groups.iter().find(|g| g.name == name).expect(name)
    }

    #[test]
    fn tube_nmpc_errors_are_the_state_minus_the_nominal() {
        let columns = ["t", "x1", "x2", "xbar1", "xbar2", "u1", "ubar1", "w1", "w2"];
        let rows = vec![
            vec![0.0, 1.0, 2.0, 0.5, 2.5, 3.0, 3.5, 0.1, 0.2],
            vec![0.1, 4.0, 5.0, 4.0, 4.0, 6.0, 6.5, 0.3, 0.4],
        ];
        let agents = agents("tube-nmpc", &[trace("traces/agent-a", &columns, rows)]).expect("ok");
        assert_eq!(agents.len(), 1);
        let a = &agents[0];
        assert_eq!((a.name.as_str(), a.t.as_slice()), ("a", &[0.0, 0.1][..]));
        assert_eq!(group(a, "states").rows, [[1.0, 2.0], [4.0, 5.0]]);
        assert_eq!(group(a, "inputs").columns, ["u1"]);
        assert_eq!(group(a, "errors").rows, [[0.5, -0.5], [0.0, 1.0]]);
        assert_eq!(group(a, "errors").columns, ["x1-xbar1", "x2-xbar2"]);
        assert_eq!(group(a, "disturbances").rows, [[0.1, 0.2], [0.3, 0.4]]);
    }

    #[test]
    fn formation_splits_by_the_index_suffix() {
        let columns = [
            "t", "x_1", "u1_1", "e_vx_1", "rho_vx_1", "x_2", "u1_2", "e_vx_2", "rho_vx_2",
        ];
        let rows = vec![vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]];
        let agents = agents("formation", &[trace("agents", &columns, rows)]).expect("ok");
        let names: Vec<&str> = agents.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["1", "2"]);
        assert_eq!(group(&agents[1], "errors").rows, [[7.0]]);
        assert_eq!(group(&agents[1], "bounds").columns, ["rho_vx_2"]);
    }

    #[test]
    fn navigation_robots_keep_underscores_in_their_names() {
        let paths = trace(
            "trajectories",
            &["t", "r_1_x1", "r_1_u1"],
            vec![vec![0.0, 1.0, 2.0]],
        );
        let tube = trace(
            "tube",
            &["t", "r_1_state1", "r_1_nominal1"],
            vec![vec![0.0, 1.5, 1.0]],
        );
        let agents = agents("navigation", &[paths, tube]).expect("ok");
        assert_eq!(agents[0].name, "r_1");
        assert_eq!(group(&agents[0], "states").rows, [[1.0]]);
        assert_eq!(group(&agents[0], "errors").rows, [[0.5]]);
    }

    #[test]
    fn kinds_without_simulation_have_no_agents_and_missing_groups_are_empty() {
        let t = trace(
            "traces/closed_loop",
            &["t", "x1_1", "x1_2"],
            vec![vec![0.0, 1.0, 2.0]],
        );
        assert!(agents("monitor", std::slice::from_ref(&t))
            .expect("ok")
            .is_empty());
        let coupled = agents("coupled-abstraction", &[t]).expect("ok");
        assert_eq!(group(&coupled[0], "states").rows, [[1.0, 2.0]]);
        assert_eq!(group(&coupled[0], "inputs").rows, [Vec::<f64>::new()]);
    }
}
