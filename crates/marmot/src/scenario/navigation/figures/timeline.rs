//! A robot's RoI visits against its task: the timeline of the word of its
//! executed timed run (Def. 7.1), a row per atom of `φ_i`, with the window
//! `[a, b]` of every `F[a,b] atom` of `φ_i` shaded on the atom's row (the
//! deadlines of Section 7.4's tasks, e.g. `F[10,25] mission13`), and, when
//! Algorithm 3 relaxed `φ_i`, the windows of `φ̄_i` under them.

use mitl::{Formula, Time, Upper};
use navigation::timed_run::ObservedRun;
use navigation::Team;

use super::file_part;
use crate::report::figure::{FigureError, TimeWindow, Timeline, WindowKind};
use crate::report::word_timeline::word_timeline;
use crate::report::OutputFile;

/// `φ̄_i = relaxBounds(φ_i, max_i)` of Algorithm 3.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Relaxed {
    /// `φ̄_i`.
    pub(super) formula: Formula,
    /// `max_i`.
    pub(super) by: Time,
}

/// The window of an `F[a,b] atom`: the atom must hold at some letter in
/// `[from, to]` (`to` infinite for `F[a,∞)`).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Deadline {
    /// The atom.
    pub(super) atom: String,
    /// `a`.
    pub(super) from: f64,
    /// `b`.
    pub(super) to: f64,
}

/// The windows of the `F[a,b] atom` reached from the root of `f` through
/// `∧` and `∨` only: there the window is absolute, measured from `t = 0`.
/// Under another temporal operator it moves with that operator's instant,
/// and under `¬`, `→` or `↔` it is no deadline, so those are not shown.
pub(super) fn deadlines(f: &Formula) -> Vec<Deadline> {
    match f {
        Formula::And(a, b) | Formula::Or(a, b) => {
            let mut out = deadlines(a);
            out.extend(deadlines(b));
            out
        }
        Formula::Eventually(i, g) => match g.as_ref() {
            Formula::Atom(atom) => vec![Deadline {
                atom: atom.clone(),
                from: i.lower().to_f64(),
                to: match i.upper() {
                    Upper::Finite { bound, .. } => bound.to_f64(),
                    Upper::Infinite => f64::INFINITY,
                },
            }],
            _ => Vec::new(),
        },
        _ => Vec::new(),
    }
}

/// `timeline-<robot>.svg`: the run's word against `φ_i` (and `φ̄_i`), or
/// `None` when the formula has no atom.
pub(super) fn visit_timeline<M: dynamics::Model>(
    team: &Team<M>,
    run: &ObservedRun,
    relaxed: Option<&Relaxed>,
) -> Result<Option<OutputFile>, FigureError> {
    let robot = team.robot(run.robot);
    let phi = &robot.formula;
    let phi_bar = relaxed.map(|r| &r.formula);
    let formulas: Vec<&Formula> = std::iter::once(phi).chain(phi_bar).collect();
    let Some(mut timeline) = word_timeline(&robot.name, &run.word, &formulas) else {
        return Ok(None);
    };
    timeline.title = format!("{}: φ = {phi}", robot.name);
    if let Some(last) = run.word.prefix().last() {
        hold_last_letter(&mut timeline, last.time.to_f64(), run.end.to_f64());
    }
    let rows: Vec<&str> = timeline.rows.iter().map(|r| r.0.as_str()).collect();
    let mut windows = windows(&rows, phi, WindowKind::Stated);
    windows.extend(phi_bar.map_or_else(Vec::new, |f| windows_of(&rows, f)));
    timeline.windows = windows;
    timeline.subtitle = legend(relaxed.map(|r| r.by));
    let name = format!("timeline-{}.svg", file_part(&robot.name));
    OutputFile::timeline(name, &timeline).map(Some)
}

/// The last letter, at `last`, held to the end of the execution `end`
/// (nothing happened in between: [`ObservedRun::end`]) rather than drawn
/// as an instant, and the span shown to `end`.
pub(super) fn hold_last_letter(timeline: &mut Timeline, last: f64, end: f64) {
    for (_, intervals) in &mut timeline.rows {
        if let Some(i) = intervals.last_mut().filter(|i| i.0 == last && i.1 <= last) {
            i.1 = end;
        }
    }
    timeline.range = timeline.range.map(|(s, e)| (s, e.max(end)));
}

fn windows_of(rows: &[&str], relaxed: &Formula) -> Vec<TimeWindow> {
    windows(rows, relaxed, WindowKind::Relaxed)
}

/// The [`deadlines`] of `f` on the rows of their atoms.
pub(super) fn windows(rows: &[&str], f: &Formula, kind: WindowKind) -> Vec<TimeWindow> {
    deadlines(f)
        .into_iter()
        .filter_map(|d| {
            rows.iter()
                .position(|&r| r == d.atom)
                .map(|row| TimeWindow {
                    row,
                    from: d.from,
                    to: d.to,
                    kind,
                })
        })
        .collect()
}

/// How to read the figure: the shading and the bars.
fn legend(relaxed_by: Option<Time>) -> String {
    let bars = "bars: the executed word, each letter held to the next";
    match relaxed_by {
        None => format!("grey: the F[a,b] windows; {bars}"),
        Some(max) => {
            format!("grey: the F[a,b] windows; orange: relaxed by {max} (Algorithm 3); {bars}")
        }
    }
}
