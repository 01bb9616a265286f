//! A robot's inputs over time, the analogue of the thesis's Figs. 7.8-7.16:
//! one panel per input component, the input held over each sampling period
//! (drawn as steps), and the class's input box `U_i` as levels.

use dynamics::Model;
use navigation::{Execution, RobotId, Team};

use super::file_part;
use crate::report::figure::{Figure, FigureError, Level, Panel, Series};
use crate::report::OutputFile;

/// `inputs-<robot>.svg`, or `None` when the robot applied no input.
pub(super) fn input_figure<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    id: RobotId,
) -> Result<Option<OutputFile>, FigureError> {
    let inputs = execution
        .robots
        .get(id.0)
        .map_or(&[][..], |t| &t.inputs[..]);
    if inputs.is_empty() {
        return Ok(None);
    }
    let h = execution.h.to_f64();
    let bounds = &team.class_of(id).input_bounds;
    let panels = (0..team.class_of(id).model.input_dim())
        .map(|j| {
            let levels = [
                ("lower bound", &bounds.lower),
                ("upper bound", &bounds.upper),
            ]
            .into_iter()
            .filter_map(|(label, b)| {
                b.get(j).map(|&y| Level {
                    label: label.into(),
                    y,
                })
            })
            .collect();
            Panel {
                title: format!("u_{}", j + 1),
                y_label: format!("u_{}", j + 1),
                series: vec![Series {
                    label: format!("u_{}", j + 1),
                    points: steps(inputs, j, h),
                }],
                bands: Vec::new(),
                levels,
            }
        })
        .collect();
    let name = &team.robot(id).name;
    let figure = Figure {
        title: format!("{name}: inputs (Figs. 7.8-7.16)"),
        x_label: "time [s]".into(),
        panels,
    };
    OutputFile::svg(format!("inputs-{}.svg", file_part(name)), &figure).map(Some)
}

/// Component `j` of `inputs[k]`, held over `[k h, (k + 1) h)`: two points
/// per period (a missing component is NaN, which the figure skips).
pub(super) fn steps(inputs: &[Vec<f64>], j: usize, h: f64) -> Vec<(f64, f64)> {
    inputs
        .iter()
        .enumerate()
        .flat_map(|(k, u)| {
            let y = u.get(j).copied().unwrap_or(f64::NAN);
            [(k as f64 * h, y), ((k + 1) as f64 * h, y)]
        })
        .collect()
}
