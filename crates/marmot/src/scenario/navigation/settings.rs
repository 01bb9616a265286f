//! The settings of a navigation run from `[transitions]`, `[planning]`,
//! `[execution]` and the command line, and the keys that raise each
//! library limit (for the advice on a limit's error).

use control::nmpc::SolverSettings;
use control::tube::TubeFeedback;
use dynamics::models::{Omnidirectional, Plant};
use dynamics::Model;
use mitl::{Formula, Time};
use navigation::pipeline::PipelineSettings;
use navigation::sampling::PeriodMotion;
use navigation::{
    BoundedDisturbance, ExecutionSettings, NavError, Route, TransitionSettings, Tube,
};

use super::build::Built;
use super::raw::{RawScenario, RawTube};
use crate::input::{Located, Source};
use crate::scenario::RunOptions;

/// Default time limit of one transition (Algorithm 2), seconds.
const TIME_LIMIT: f64 = 150.0;
/// Default longest execution, seconds.
const MAX_DURATION: f64 = 3600.0;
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
        let seconds = |value: Option<f64>, default: f64, what: &str, span| match value {
            None => Ok(default),
            Some(v) if v.is_finite() && v > 0.0 && v <= MAX_DURATION => Ok(v),
            Some(v) => Err(source.error_at(
                span,
                format!("{what} = {v}: give a positive number of seconds, at most {MAX_DURATION}"),
            )),
        };
        let periods = |s: f64| (s / h).ceil() as u64;
        let reach = reach(built);
        let mut transitions = TransitionSettings {
            roi_reach: reach,
            ..TransitionSettings::default()
        };
        if let Some(t) = &raw.transitions {
            let limit = seconds(t.get_ref().time_limit, TIME_LIMIT, "time_limit", t.span())?;
            transitions.max_periods = periods(limit);
        } else {
            transitions.max_periods = periods(TIME_LIMIT);
        }
        let mut execution = ExecutionSettings::new(1);
        execution.roi_reach = reach;
        execution.solver = Some(online_solver());
        let mut fixed_periods = None;
        if let Some(e) = &raw.execution {
            let x = e.get_ref();
            if let Some(d) = x.duration {
                fixed_periods = Some(periods(seconds(Some(d), 0.0, "duration", e.span())?));
            }
            if let Some(s) = x.samples_per_period {
                if !(1..=100).contains(&s) {
                    return Err(source.error_at(
                        e.span(),
                        format!("samples_per_period = {s}: between 1 and 100"),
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
            if let Some(t) = &x.tube {
                let tube = tube(built, t, x.disturbance.as_ref().map(|d| d.bound))
                    .map_err(|what| source.error_at(e.span(), format!("tube: {what}")))?;
                execution.tube = Some(tube);
            }
        }
        between_samples(built, &mut execution);
        let mut pipeline = PipelineSettings {
            semantics: options.semantics.unwrap_or(raw.semantics.into()),
            ..PipelineSettings::default()
        };
        if let Some(p) = &raw.planning {
            let x = p.get_ref();
            if let Some(d) = x.dwell {
                check_dwell(source, p.span(), d.0, built.h)?;
                pipeline.dwell = Some(d.0);
            }
            if let Some(r) = x.replan_rounds {
                if r > 20 {
                    return Err(
                        source.error_at(p.span(), format!("replan_rounds = {r}: at most 20"))
                    );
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
            max_periods: periods(MAX_DURATION),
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
        let advice = match e {
            NavError::Limit { setting, .. } => match *setting {
                "TransitionSettings::max_work" => " (fewer RoI, or a smaller [transitions] time_limit)",
                "SynthesisSettings::max_states" => " (raise it with --max-states)",
                "SynthesisSettings::max_bytes" => " (raise it with --max-memory MIB)",
                "ExecutionSettings::max_bytes" => " (shorten [execution] duration or lower samples_per_period)",
                "execution_periods::max_periods" => " (the plans need longer than an hour: give [execution] duration, or shorter deadlines)",
                _ => "",
            },
            _ => "",
        };
        let located = built.spans.locate(source, e);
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

/// The tube of `[execution] tube = { gain, radius }`: `κ = −k (x − x̄)`
/// (4.12) when every class has as many inputs as states, (D.8) when every
/// class has twice as many states (`[x; v]`). The radius, if not given, is
/// `δ̃ / k` with `δ̃ = bound √n` ([`Tube::integrator`]), which holds for
/// `ẋ = u` only: every class must then be the world-frame omnidirectional
/// robot.
fn tube(built: &Built, raw: &RawTube, bound: Option<f64>) -> Result<Tube, String> {
    let k = raw.gain;
    if !(k.is_finite() && k > 0.0) {
        return Err(format!("gain = {k}: a positive number"));
    }
    let classes = built.team.classes();
    let dims: Vec<(usize, usize)> = classes
        .iter()
        .map(|c| (c.model.state_dim(), c.model.input_dim()))
        .collect();
    let feedback = if dims.iter().all(|&(n, m)| n == m) && dims.windows(2).all(|w| w[0] == w[1]) {
        TubeFeedback::Proportional {
            gain: k,
            directions: vec![1.0; dims[0].0],
        }
    } else if dims.iter().all(|&(n, m)| n == 2 * m) {
        TubeFeedback::PositionVelocity { gain: k }
    } else {
        return Err("the classes need one state per input (first order, all of one size) or two (second order)".into());
    };
    let radius = match raw.radius {
        Some(r) if r.is_finite() && r >= 0.0 => r,
        Some(r) => return Err(format!("radius = {r}: a non-negative distance")),
        None => {
            let integrator = classes.iter().all(|c| {
                matches!(
                    c.model,
                    Plant::Omnidirectional(Omnidirectional { body_frame: false })
                )
            });
            if !integrator {
                return Err("no `radius` given, and δ̃ / k is only known for `ẋ = u` (the omnidirectional model with `body_frame = false`)".into());
            }
            Tube::integrator(k, dims[0].0, bound.unwrap_or(0.0))
                .map_err(|e| e.to_string())?
                .radius
        }
    };
    Ok(Tube { feedback, radius })
}

/// The online solver's real-time budget: 5 inner iterations per outer
/// iteration and 5 outer iterations (measured in `docs/navigation.md`,
/// "Online execution").
fn online_solver() -> SolverSettings {
    navigation::execution::real_time_solver()
}
