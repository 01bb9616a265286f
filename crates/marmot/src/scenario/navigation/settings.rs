//! The settings of a navigation run from `[transitions]`, `[planning]`,
//! `[execution]` and the command line, and the keys that raise each
//! library limit (for the advice on a limit's error).

use std::ops::Range;

use control::nmpc::SolverSettings;
use control::tube::TubeFeedback;
use dynamics::models::{Omnidirectional, Plant};
use dynamics::Model;
use mitl::{Formula, Time};
use navigation::pipeline::PipelineSettings;
use navigation::sampling::PeriodMotion;
use navigation::{
    BoundedDisturbance, ExecutionSettings, Feedback, NavError, RobotClass, Route,
    TransitionSettings, Tube,
};

use super::build::Built;
use super::raw::{RawScenario, RawTube, MAX_DURATION, MAX_REPLAN_ROUNDS, MAX_SAMPLES_PER_PERIOD};
use crate::input::{Located, Source};
use crate::scenario::RunOptions;

/// Default time limit of one transition (Algorithm 2), seconds.
const TIME_LIMIT: f64 = 150.0;
/// The execution runs this much longer than the plans need (manoeuvres).
const SLACK: f64 = 0.25;

/// Everything the run needs besides the team.
pub(super) struct Settings {
    pub(super) transitions: TransitionSettings,
    pub(super) execution: ExecutionSettings,
    pub(super) pipeline: PipelineSettings,
    /// A fixed duration (`execution.duration`), periods.
    fixed_periods: Option<u64>,
    max_periods: u64,
    spans: TableSpans,
}

/// Where the tables that hold limit keys are written, if they are.
struct TableSpans {
    transitions: Option<Range<usize>>,
    execution: Option<Range<usize>>,
}

impl Settings {
    /// Reads the optional tables; every number checked where read.
    pub(super) fn read(
        source: &Source,
        raw: &RawScenario,
        built: &Built,
        options: RunOptions,
    ) -> Result<Settings, Located> {
        let h = built.h.to_f64();
        let seconds = |value: Option<f64>, limit: f64, what: &str, raise: &str, span| {
            match value {
            Some(v) if !(v.is_finite() && v > 0.0) => Err(source.error_at(
                span,
                format!("{what} = {v}: give a positive number of seconds"),
            )),
            Some(v) if v > limit => Err(source.error_at(
                span,
                format!("{what} = {v} s exceeds the limit of {limit} s ({raise} raises it; default {MAX_DURATION})"),
            )),
            v => Ok(v),
        }
        };
        let limit = |value: Option<f64>, what: &str, span| {
            seconds(value, f64::MAX, what, what, span).map(|v| v.unwrap_or(MAX_DURATION))
        };
        let periods = |s: f64| (s / h).ceil() as u64;
        let reach = reach(built);
        let mut transitions = TransitionSettings {
            roi_reach: reach,
            ..TransitionSettings::default()
        };
        let time_limit = match &raw.transitions {
            Some(t) => {
                let x = t.get_ref();
                if let Some(w) = x.max_work {
                    transitions.max_work = w;
                }
                let max = limit(x.max_time_limit, "transitions.max_time_limit", t.span())?;
                seconds(
                    x.time_limit,
                    max,
                    "transitions.time_limit",
                    "transitions.max_time_limit",
                    t.span(),
                )?
            }
            None => None,
        };
        transitions.max_periods = periods(time_limit.unwrap_or(TIME_LIMIT));
        let mut execution = ExecutionSettings::new(1);
        execution.roi_reach = reach;
        execution.solver = Some(online_solver());
        let mut fixed_periods = None;
        let mut max_duration = MAX_DURATION;
        if let Some(e) = &raw.execution {
            let x = e.get_ref();
            if let Some(mib) = x.max_trace_mb {
                execution.max_bytes = mib.saturating_mul(1 << 20);
            }
            max_duration = limit(x.max_duration, "execution.max_duration", e.span())?;
            let duration = seconds(
                x.duration,
                max_duration,
                "execution.duration",
                "execution.max_duration",
                e.span(),
            )?;
            fixed_periods = duration.map(periods);
            if let Some(s) = x.samples_per_period {
                let max = x.max_samples_per_period.unwrap_or(MAX_SAMPLES_PER_PERIOD);
                if !(1..=max).contains(&s) {
                    return Err(source.error_at(
                        e.span(),
                        format!("samples_per_period = {s}: between 1 and {max} (execution.max_samples_per_period raises it; default {MAX_SAMPLES_PER_PERIOD})"),
                    ));
                }
                execution.samples_per_period = s;
            }
            if let Some(m) = x.margin {
                if !(m.is_finite() && m >= 0.0) {
                    return Err(
                        source.error_at(e.span(), format!("margin = {m}: a non-negative distance"))
                    );
                }
                execution.margin = m;
            }
            if let Some(d) = &x.disturbance {
                if !(d.bound.is_finite() && d.bound >= 0.0) {
                    return Err(source.error_at(
                        e.span(),
                        format!("disturbance.bound = {}: a non-negative number", d.bound),
                    ));
                }
                execution.disturbance = Some(BoundedDisturbance {
                    bound: d.bound,
                    seed: d.seed,
                });
            }
        }
        let bound = execution.disturbance.map(|d| d.bound);
        execution.tubes = tubes(source, raw, built, bound)?;
        navigation::tube::check_team(&built.team, &execution)
            .map_err(|e| built.spans.locate(source, &e))?;
        between_samples(built, &mut execution);
        let mut pipeline = PipelineSettings {
            semantics: options.semantics.unwrap_or(raw.semantics.into()),
            ..PipelineSettings::default()
        };
        if let Some(p) = &raw.planning {
            let x = p.get_ref();
            if let Some(d) = x.dwell {
                check_dwell(source, p.span(), d, built.h)?;
                pipeline.dwell = Some(d);
            }
            if let Some(r) = x.replan_rounds {
                let max = x.max_replan_rounds.unwrap_or(MAX_REPLAN_ROUNDS);
                if r > max {
                    return Err(source.error_at(
                        p.span(),
                        format!("replan_rounds = {r}: at most {max} (planning.max_replan_rounds raises it; default {MAX_REPLAN_ROUNDS})"),
                    ));
                }
                pipeline.replan_rounds = r;
            }
        }
        if let Some(s) = options.max_states {
            pipeline.max_states = s;
        }
        if let Some(mib) = options.max_memory {
            pipeline.max_bytes = mib.saturating_mul(1 << 20);
        }
        Ok(Settings {
            transitions,
            execution,
            pipeline,
            fixed_periods,
            max_periods: periods(max_duration),
            spans: TableSpans {
                transitions: raw.transitions.as_ref().map(|t| t.span()),
                execution: raw.execution.as_ref().map(|e| e.span()),
            },
        })
    }

    /// The sampling periods to execute `routes` for: the fixed duration, or
    /// long enough for every executed run to decide its formula.
    pub(super) fn periods(
        &self,
        routes: &[Route],
        formulas: &[&Formula],
        h: Time,
    ) -> Result<usize, NavError> {
        let periods = match self.fixed_periods {
            Some(p) => p,
            None => navigation::duration::execution_periods(
                routes,
                formulas,
                h,
                SLACK,
                self.max_periods,
            )?,
        };
        Ok(periods as usize)
    }

    /// A library error, located where the file names its cause, with the
    /// key or option that raises a limit.
    pub(super) fn locate(&self, source: &Source, built: &Built, e: &NavError) -> Located {
        let (advice, table) = match e {
            NavError::Limit { setting, .. } => match *setting {
                "TransitionSettings::max_work" => (" (transitions.max_work raises it; or fewer RoI, or a smaller [transitions] time_limit)", self.spans.transitions.clone()),
                "SynthesisSettings::max_states" => (" (raise it with --max-states)", None),
                "SynthesisSettings::max_bytes" => (" (raise it with --max-memory MIB)", None),
                "ExecutionSettings::max_bytes" => (" (execution.max_trace_mb raises it; or shorten [execution] duration or lower samples_per_period)", self.spans.execution.clone()),
                "execution_periods::max_periods" => (" (execution.max_duration raises it; or give [execution] duration, or shorter deadlines)", self.spans.execution.clone()),
                _ => ("", None),
            },
            _ => ("", None),
        };
        let located = match table {
            Some(span) => source.error_at(span, e.to_string()),
            None => built.spans.locate(source, e),
        };
        Located {
            message: format!("{}{advice}", located.message),
            ..located
        }
    }
}

/// A dwell must be positive and a whole number of sampling periods, so that
/// a wait ends on a sampling instant.
fn check_dwell(
    source: &Source,
    span: std::ops::Range<usize>,
    dwell: Time,
    h: Time,
) -> Result<(), Located> {
    let whole = !dwell.is_zero()
        && dwell
            .to_ticks(h.denom() * dwell.denom())
            .zip(h.to_ticks(h.denom() * dwell.denom()))
            .is_some_and(|(d, s)| s > 0 && d % s == 0);
    if whole {
        Ok(())
    } else {
        Err(source.error_at(
            span,
            format!("dwell = {dwell}: a positive whole number of sampling periods (h = {h})"),
        ))
    }
}

/// Raises the collision and RoI margins to what keeps the constraints,
/// imposed at the sampling instants, between them too
/// ([`PeriodMotion::clearance`]), plus the violation an accepted solve
/// may have, when every class is the omnidirectional robot (its motion
/// over a period is known). The worst case is the smallest radius sum:
/// `𝔯_i + 𝔯_j` for robots, `𝔯_i + min p_z` for RoI.
fn between_samples(built: &Built, execution: &mut ExecutionSettings) {
    let h = built.h.to_f64();
    let motions: Option<Vec<(f64, PeriodMotion)>> = built
        .team
        .classes()
        .iter()
        .map(|c| match c.model {
            Plant::Omnidirectional(Omnidirectional { body_frame }) => {
                let b = &c.input_bounds;
                Some((
                    c.radius,
                    PeriodMotion::omnidirectional(&b.lower, &b.upper, body_frame, h),
                ))
            }
            _ => None,
        })
        .collect();
    let Some(motions) = motions else { return };
    let smallest_roi = built
        .team
        .workspace()
        .rois()
        .iter()
        .map(|z| z.radius)
        .fold(f64::INFINITY, f64::min);
    let slack = execution.accept_violation;
    for &(ri, mi) in &motions {
        if smallest_roi.is_finite() {
            execution.roi_margin = execution
                .roi_margin
                .max(mi.clearance(ri + smallest_roi) + slack);
        }
        for &(rj, mj) in &motions {
            execution.margin = execution
                .margin
                .max(mi.relative(mj).clearance(ri + rj) + slack);
        }
    }
}

/// The farthest any robot travels over one horizon, when every class is a
/// velocity-input robot whose planar speed its input box bounds (the
/// omnidirectional robot: `T ‖(ū_x, ū_y)‖`); `None` otherwise (every RoI
/// is then passed to the solver).
fn reach(built: &Built) -> Option<f64> {
    let mut reach: f64 = 0.0;
    for class in built.team.classes() {
        let Plant::Omnidirectional(_) = class.model else {
            return None;
        };
        let b = &class.input_bounds;
        let speed = (0..2)
            .map(|k| b.lower[k].abs().max(b.upper[k].abs()).powi(2))
            .sum::<f64>()
            .sqrt();
        reach = reach.max(speed * class.horizon.step * class.horizon.steps as f64);
    }
    Some(reach)
}

/// The tube of every class: its own `[[classes]] tube`, else
/// `[execution] tube`, else none; each error located at the table that
/// gave the tube.
fn tubes(
    source: &Source,
    raw: &RawScenario,
    built: &Built,
    bound: Option<f64>,
) -> Result<Vec<Option<Tube>>, Located> {
    let default = raw
        .execution
        .as_ref()
        .and_then(|e| e.get_ref().tube.as_ref().map(|t| (t, e.span())));
    let mut out = Vec::with_capacity(built.team.classes().len());
    for (class, entry) in built.team.classes().iter().zip(&raw.classes) {
        let given = entry
            .get_ref()
            .tube
            .as_ref()
            .map(|t| (t.get_ref(), t.span()));
        let Some((t, span)) = given.or(default.clone()) else {
            out.push(None);
            continue;
        };
        let tube = tube(class, t, bound.unwrap_or(0.0))
            .map_err(|what| source.error_at(span, format!("class {}: tube: {what}", class.name)))?;
        out.push(Some(tube));
    }
    Ok(if out.iter().all(Option::is_none) {
        Vec::new()
    } else {
        out
    })
}

/// The tube `{ gain, radius }` of `class` under a disturbance of `bound`
/// per component. The feedback follows the model: for the
/// omnidirectional robot, (4.12) on `ẋ = u` ([`Tube::integrator`],
/// `r = δ̃ / k`) or rotated into the body frame on `ẋ = R(θ) u`
/// ([`Tube::body_frame`], `r = δ̃ / (k − L)`), where a given `radius`
/// may only be larger than the derived one; for any other model
/// `Proportional` (4.12) with one input per state or `PositionVelocity`
/// (D.8) with two states per input, and `radius` required.
fn tube(class: &RobotClass<Plant>, raw: &RawTube, bound: f64) -> Result<Tube, String> {
    let k = raw.gain;
    if !(k.is_finite() && k > 0.0) {
        return Err(format!("gain = {k}: a positive number"));
    }
    if let Some(r) = raw.radius.filter(|r| !(r.is_finite() && *r >= 0.0)) {
        return Err(format!("radius = {r}: a non-negative distance"));
    }
    let (n, m) = (class.model.state_dim(), class.model.input_dim());
    let derived = match class.model {
        Plant::Omnidirectional(Omnidirectional { body_frame: false }) => {
            Tube::integrator(k, n, bound)
        }
        Plant::Omnidirectional(Omnidirectional { body_frame: true }) => {
            Tube::body_frame(k, &class.input_bounds, bound)
        }
        _ => {
            let feedback = if n == m {
                TubeFeedback::Proportional {
                    gain: k,
                    directions: vec![1.0; n],
                }
            } else if n == 2 * m {
                TubeFeedback::PositionVelocity { gain: k }
            } else {
                return Err(format!("the model has {n} states and {m} inputs: a tube needs one state per input (first order) or two (second order)"));
            };
            let radius = raw.radius.ok_or("give `radius`: Marmot derives it only for the omnidirectional model (docs/navigation.md, Tube)")?;
            return Ok(Tube {
                feedback: Feedback::Direct(feedback),
                radius,
            });
        }
    }
    .map_err(|e| e.to_string())?;
    match raw.radius {
        Some(r) if r < derived.radius => Err(format!(
            "radius = {r} is below the bound {} that gain {k} guarantees for this model under the disturbance (docs/navigation.md, Tube)",
            derived.radius
        )),
        Some(radius) => Ok(Tube { radius, ..derived }),
        None => Ok(derived),
    }
}

/// The online solver's real-time budget: 5 inner iterations per outer
/// iteration and 5 outer iterations (measured in `docs/navigation.md`,
/// "Online execution").
fn online_solver() -> SolverSettings {
    navigation::execution::real_time_solver()
}
