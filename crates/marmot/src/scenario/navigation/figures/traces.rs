//! The executed trajectories as CSV, at every output sample of the
//! execution (the data of Figs. 7.5-7.16): `trajectories.csv` with each
//! robot's position and the input it applied, `distances.csv` with every
//! pair's clearance `‖x_i − x_j‖ − 𝔯_i − 𝔯_j` (negative: the balls meet)
//! and the smallest of them, so that the closest approach can be read off;
//! with a tube, `tube.csv` with the real and the nominal state of every
//! robot that has one (Chapter 4: `‖x − x̄‖` stays within the radius).

use dynamics::Model;
use navigation::{distance, Execution, RobotId, Team};

use crate::report::OutputFile;

/// `trajectories.csv`: `t`, then per robot `<robot>_x1…` (its position in
/// `W`'s coordinates) and `<robot>_u1…` (the input held over the period
/// the sample lies in; NaN at the last instant, after the last period).
pub(super) fn trajectories<M: Model>(team: &Team<M>, execution: &Execution) -> OutputFile {
    let header = trajectory_header(team);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = (0..execution.times.len()).map(|s| {
        let mut row = vec![execution.times[s]];
        for id in team.robot_ids() {
            row.extend(position(team, execution, id, s));
            row.extend(input(team, execution, id, s));
        }
        row
    });
    OutputFile::csv("trajectories.csv", &header, rows)
}

/// The columns of [`trajectories`].
pub(super) fn trajectory_header<M: Model>(team: &Team<M>) -> Vec<String> {
    let mut header = vec!["t".to_string()];
    for id in team.robot_ids() {
        let name = &team.robot(id).name;
        let class = team.class_of(id);
        header.extend((1..=class.position.len()).map(|k| format!("{name}_x{k}")));
        header.extend((1..=class.model.input_dim()).map(|j| format!("{name}_u{j}")));
    }
    header
}

/// `distances.csv`: `t`, `<a>-<b>` for every pair `a` before `b` in
/// priority order, and `min`; `None` for a single robot.
pub(super) fn distances<M: Model>(team: &Team<M>, execution: &Execution) -> Option<OutputFile> {
    let pairs = pairs(team);
    if pairs.is_empty() {
        return None;
    }
    let mut header = vec!["t".to_string()];
    header.extend(
        pairs
            .iter()
            .map(|&(a, b)| format!("{}-{}", team.robot(a).name, team.robot(b).name)),
    );
    header.push("min".into());
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = (0..execution.times.len()).map(|s| {
        let gaps: Vec<f64> = pairs
            .iter()
            .map(|&(a, b)| clearance(team, execution, a, b, s))
            .collect();
        let min = gaps.iter().copied().fold(f64::INFINITY, f64::min);
        std::iter::once(execution.times[s])
            .chain(gaps)
            .chain([min])
            .collect()
    });
    Some(OutputFile::csv("distances.csv", &header, rows))
}

/// Every pair `(a, b)`, `a` before `b`.
fn pairs<M: Model>(team: &Team<M>) -> Vec<(RobotId, RobotId)> {
    team.robot_ids()
        .flat_map(|a| team.robot_ids().skip(a.0 + 1).map(move |b| (a, b)))
        .collect()
}

/// `‖x_a − x_b‖ − 𝔯_a − 𝔯_b` at output sample `s`.
pub(super) fn clearance<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    a: RobotId,
    b: RobotId,
    s: usize,
) -> f64 {
    let (xa, xb) = (
        position(team, execution, a, s),
        position(team, execution, b, s),
    );
    distance(&xa, &xb) - team.class_of(a).radius - team.class_of(b).radius
}

/// The position of `id` at output sample `s` (NaN where the trace lacks it).
fn position<M: Model>(team: &Team<M>, execution: &Execution, id: RobotId, s: usize) -> Vec<f64> {
    let class = team.class_of(id);
    match execution.robots.get(id.0).and_then(|t| t.states.get(s)) {
        Some(x) => class.position_of(x),
        None => vec![f64::NAN; class.position.len()],
    }
}

/// The input `id` held at output sample `s`: that of period
/// `s / samples_per_period` (NaN past the last period).
fn input<M: Model>(team: &Team<M>, execution: &Execution, id: RobotId, s: usize) -> Vec<f64> {
    let m = team.class_of(id).model.input_dim();
    let k = s / execution.samples_per_period.max(1);
    match execution.robots.get(id.0).and_then(|t| t.inputs.get(k)) {
        Some(u) if u.len() == m => u.clone(),
        _ => vec![f64::NAN; m],
    }
}

/// `tube.csv`: `t`, then per robot with a tube `<robot>_state1…` (the real
/// state `x`) and `<robot>_nominal1…` (the nominal `x̄`), all state
/// components; `None` when no robot has a tube.
pub(super) fn tube<M: Model>(team: &Team<M>, execution: &Execution) -> Option<OutputFile> {
    let tubed: Vec<RobotId> = team
        .robot_ids()
        .filter(|id| {
            execution
                .robots
                .get(id.0)
                .is_some_and(|t| !t.nominal_states.is_empty())
        })
        .collect();
    if tubed.is_empty() {
        return None;
    }
    let mut header = vec!["t".to_string()];
    for &id in &tubed {
        let (name, n) = (&team.robot(id).name, team.class_of(id).model.state_dim());
        header.extend((1..=n).map(|k| format!("{name}_state{k}")));
        header.extend((1..=n).map(|k| format!("{name}_nominal{k}")));
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = (0..execution.times.len()).map(|s| {
        let mut row = vec![execution.times[s]];
        for &id in &tubed {
            let trace = &execution.robots[id.0];
            let n = team.class_of(id).model.state_dim();
            for states in [&trace.states, &trace.nominal_states] {
                match states.get(s) {
                    Some(x) => row.extend(x),
                    None => row.extend(std::iter::repeat_n(f64::NAN, n)),
                }
            }
        }
        row
    });
    Some(OutputFile::csv("tube.csv", &header, rows))
}
