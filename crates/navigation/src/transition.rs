//! Algorithm 2 for one ordered pair `(R_s, R_d)` of one robot class: the
//! nominal closed loop of the DFHOCP (7.8) with the RoI constraints (7.9),
//! simulated offline, and the number of sampling periods until the whole
//! ball is inside `R_d`.
//!
//! * Start: the class's rest state with the position at the centre `y_s`
//!   of `R_s` (Algorithm 2 needs a state; the centre is the one point every
//!   arrival could be replaced by without changing the table).
//! * Every period `k`: solve the DFHOCP with `x_d` at `y_d` and one
//!   RoI-avoidance constraint per RoI other than `R_s` and `R_d`
//!   (`avoidance.rs`), apply `u_0` over `[t_k, t_k + h]`, integrate
//!   the nominal model (RK4 with the DFHOCP's substeps).
//! * Arrival (Algorithm 2, line 9, as the reading guide reads it):
//!   `‖x̄_i(t_k) − y_d‖ + 𝔯_i < p_d`, checked at the sampling instants;
//!   `t(R_s, R_d) = k h`.
//! * Failures ([`Failure`]): the target is unsafe (not simulated); the
//!   first solve, or more than `max_fallbacks` consecutive ones, did not
//!   converge (Infeasible); the ball met another RoI at some output sample
//!   (Blocked, checked on the simulated state, not trusted from the
//!   solver); the robot moved less than `stall_tolerance` over
//!   `stall_window` periods while outside the target (Stuck: a local
//!   minimum of (7.8a), e.g. a RoI across the straight line); no arrival
//!   within `max_periods` (TimeLimit).
//!
//! A solve that does not converge after the first is replaced by the
//! previous solution shifted, as the online execution does.

use control::nmpc::{solve, Cache, Neighbour, Problem, SolveStatus, WarmStart};
use dynamics::Model;
use mitl::Time;

use crate::avoidance::RoiObstacles;
use crate::error::NavError;
use crate::ids::RoiId;
use crate::nominal::{advance, predict, shift_inputs};
use crate::robot::RobotClass;
use crate::table::{Entry, Failure};
use crate::workspace::{distance, Workspace};

/// Settings of Algorithm 2 (and of the table built from it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitionSettings {
    /// The time limit, in sampling periods. Default 1500 (150 s at
    /// `h = 0.1 s`): crossing the Section 7.4 workspace's diagonal
    /// (7.1 m) at the input bound 0.15 m/s three times.
    pub max_periods: u64,
    /// The stall window, in sampling periods (default 30).
    pub stall_window: u64,
    /// Less displacement than this over the stall window, outside the
    /// target, is a local minimum (default 0.005, workspace units).
    pub stall_tolerance: f64,
    /// Added to `𝔯_i + p_z` in the RoI-avoidance constraints (default
    /// 0.005): covers the chords between prediction instants.
    pub roi_margin: f64,
    /// The largest distance a robot covers over one horizon, if known
    /// (for a velocity-input robot, `T` times its largest speed): the RoI
    /// farther than that are not passed to the solver. `None` (default):
    /// every RoI other than source and target is passed.
    pub roi_reach: Option<f64>,
    /// Consecutive non-converged solves replaced by the shifted previous
    /// solution before the pair is declared infeasible (default 5).
    pub max_fallbacks: usize,
    /// Output samples per period at which the Blocked check looks at the
    /// simulated state (default 4).
    pub samples_per_period: usize,
    /// The largest `pairs × max_periods` a table may take (default 10⁶).
    pub max_work: u64,
}

impl Default for TransitionSettings {
    fn default() -> TransitionSettings {
        TransitionSettings {
            max_periods: 1500,
            stall_window: 30,
            stall_tolerance: 0.005,
            roi_margin: 0.005,
            roi_reach: None,
            max_fallbacks: 5,
            samples_per_period: 4,
            max_work: 1_000_000,
        }
    }
}

/// One simulation of Algorithm 2, with what it went through.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitionRun {
    /// The table entry.
    pub entry: Entry,
    /// The simulated nominal state at every output sample, starting with
    /// the initial state: `samples_per_period` samples per period.
    pub states: Vec<Vec<f64>>,
    /// Solves that did not converge and were replaced by the previous
    /// solution shifted.
    pub fallbacks: usize,
}

/// The entry `t(from, to)` of `class`'s table (Algorithm 2).
///
/// # Errors
/// [`NavError::Class`] when the class does not make a DFHOCP.
pub fn transition_time<M: Model>(
    class: &RobotClass<M>,
    ws: &Workspace,
    from: RoiId,
    to: RoiId,
    settings: &TransitionSettings,
) -> Result<Entry, NavError> {
    run(class, ws, from, to, settings, false).map(|r| r.entry)
}

/// [`transition_time`] returning the simulated trajectory as well, for
/// checks independent of the solver and for plots.
///
/// # Errors
/// [`NavError::Class`] when the class does not make a DFHOCP.
pub fn simulate_transition<M: Model>(
    class: &RobotClass<M>,
    ws: &Workspace,
    from: RoiId,
    to: RoiId,
    settings: &TransitionSettings,
) -> Result<TransitionRun, NavError> {
    run(class, ws, from, to, settings, true)
}

fn run<M: Model>(
    class: &RobotClass<M>,
    ws: &Workspace,
    from: RoiId,
    to: RoiId,
    settings: &TransitionSettings,
    record: bool,
) -> Result<TransitionRun, NavError> {
    assert_ne!(from, to, "Algorithm 2 needs two different RoI");
    let mut out = TransitionRun {
        entry: Entry::Unreachable(Failure::UnsafeTarget),
        states: Vec::new(),
        fallbacks: 0,
    };
    if ws.roi(to).unsafe_region {
        return Ok(out);
    }
    let ocp = class.ocp(ws, to)?;
    let steps = class.horizon.steps;
    let h = class.horizon.step;
    let m = class.model.input_dim();
    let dim = class.position.len();
    let obstacles = RoiObstacles::new(
        ws,
        class.radius,
        steps,
        settings.roi_margin,
        settings.roi_reach,
    );
    let others: Vec<RoiId> = ws.roi_ids().filter(|&z| z != from && z != to).collect();
    let mut cache = Cache::new(&ocp, ws.rois().len(), class.solver);
    let mut x = class.rest.clone();
    for (&c, &y) in class.position.iter().zip(&ws.roi(from).centre) {
        x[c] = y;
    }
    if record {
        out.states.push(x.clone());
    }
    let mut plan = vec![0.0; steps * m];
    let mut predicted = vec![0.0; (steps + 1) * dim];
    let mut history: Vec<Vec<f64>> = Vec::new();
    let (mut consecutive, mut restart) = (0usize, false);
    let samples = settings.samples_per_period.max(1);
    for k in 0..settings.max_periods {
        let position = class.position_of(&x);
        // Arrival at t_k (Algorithm 2, line 9).
        if k > 0 && ws.ball_inside(to, &position, class.radius) {
            out.entry = Entry::Reached { periods: k };
            return Ok(out);
        }
        if let Some(failure) = stall(&mut history, &position, k, settings, ws, to, class.radius) {
            out.entry = Entry::Unreachable(failure);
            return Ok(out);
        }
        let neighbours: Vec<Neighbour<'_>> = ws
            .roi_ids()
            .map(|z| obstacles.neighbour(z, others.contains(&z) && obstacles.matters(z, &position)))
            .collect();
        let t_k = k as f64 * h;
        let problem = Problem {
            model: &class.model,
            ocp: &ocp,
            t0: t_k,
            x0: &x,
            neighbours: &neighbours,
        };
        let warm = if k == 0 {
            WarmStart::Cold
        } else if restart {
            WarmStart::Inputs(&plan)
        } else {
            WarmStart::Previous
        };
        let report = solve(&mut cache, &problem, warm);
        if report.status == SolveStatus::Converged {
            plan.copy_from_slice(cache.inputs());
            cache.shift();
            consecutive = 0;
            restart = false;
        } else {
            consecutive += 1;
            out.fallbacks += 1;
            restart = true;
            if k == 0 || consecutive > settings.max_fallbacks {
                out.entry = Entry::Unreachable(Failure::Infeasible {
                    period: k,
                    status: format!("{:?}", report.status),
                });
                return Ok(out);
            }
            // The shifted plan stays feasible for the static RoI constraints
            // up to its last step; predicting it keeps the record honest.
            predict(&class.model, &ocp, &x, &plan, t_k, &mut predicted);
        }
        let u = plan[..m].to_vec();
        let mut blocked = None;
        advance(&class.model, &ocp, t_k, &mut x, &u, samples, None, |s| {
            if blocked.is_none() {
                let p = class.position_of(s);
                blocked = others
                    .iter()
                    .copied()
                    .find(|&z| ws.clearance(z, &p, class.radius) <= 0.0);
            }
            if record {
                out.states.push(s.to_vec());
            }
        });
        if let Some(roi) = blocked {
            out.entry = Entry::Unreachable(Failure::Blocked { roi, period: k });
            return Ok(out);
        }
        shift_inputs(&mut plan, m);
    }
    let position = class.position_of(&x);
    out.entry = if ws.ball_inside(to, &position, class.radius) {
        Entry::Reached {
            periods: settings.max_periods,
        }
    } else {
        Entry::Unreachable(Failure::TimeLimit {
            periods: settings.max_periods,
            shortfall: shortfall(ws, to, &position, class.radius),
        })
    };
    Ok(out)
}

/// `‖x − y_d‖ + 𝔯 − p_d`: how far the ball is from being inside `to`.
fn shortfall(ws: &Workspace, to: RoiId, x: &[f64], r: f64) -> f64 {
    let roi = ws.roi(to);
    distance(x, &roi.centre) + r - roi.radius
}

/// Records `x` at period `k` and reports a stall: less than the tolerance
/// of displacement over the last `stall_window` periods.
fn stall(
    history: &mut Vec<Vec<f64>>,
    x: &[f64],
    k: u64,
    settings: &TransitionSettings,
    ws: &Workspace,
    to: RoiId,
    r: f64,
) -> Option<Failure> {
    let window = usize::try_from(settings.stall_window.max(1)).unwrap_or(usize::MAX);
    history.push(x.to_vec());
    if history.len() > window + 1 {
        history.remove(0);
    }
    (history.len() == window + 1 && distance(&history[0], x) < settings.stall_tolerance).then(
        || Failure::Stuck {
            period: k,
            shortfall: shortfall(ws, to, x, r),
        },
    )
}

/// The exact value of a sampling period given in seconds: the fraction
/// `n / 10^j` (`j ≤ 9`) closest to `h` within a relative `10⁻¹²`.
///
/// # Errors
/// [`NavError::Assumption`] when `h` has no such decimal form.
pub fn exact_period(h: f64) -> Result<Time, NavError> {
    let mut denom: u64 = 1;
    for _ in 0..=9 {
        let numer = (h * denom as f64).round();
        if numer >= 1.0 && (numer / denom as f64 - h).abs() <= 1e-12 * h {
            if let Some(t) = Time::from_fraction(numer as u64, denom) {
                return Ok(t);
            }
        }
        denom *= 10;
    }
    Err(NavError::Assumption {
        what: format!("the sampling period {h} s is not a decimal with at most 9 digits"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{roi, row};
    use crate::nexus;

    #[test]
    fn arrival_is_the_first_instant_with_the_ball_inside() {
        let ws = row(vec![]);
        let class = nexus::class();
        let s = TransitionSettings::default();
        let run = simulate_transition(&class, &ws, RoiId(0), RoiId(1), &s).expect("runs");
        let Entry::Reached { periods } = run.entry else {
            panic!("not reached: {:?}", run.entry)
        };
        let spp = s.samples_per_period;
        let at = |k: u64| class.position_of(&run.states[k as usize * spp]);
        assert!(ws.ball_inside(RoiId(1), &at(periods), class.radius));
        assert!(!ws.ball_inside(RoiId(1), &at(periods - 1), class.radius));
        // 2.4 m at most 0.15 m/s along x, then the approach to 0.1 m.
        assert!((150..260).contains(&periods), "{periods} periods");
        assert_eq!(run.states.len(), periods as usize * spp + 1);
        assert_eq!(
            transition_time(&class, &ws, RoiId(0), RoiId(1), &s),
            Ok(run.entry)
        );
    }

    #[test]
    fn a_roi_across_the_straight_line_is_a_local_minimum() {
        // C lies across the line from A to B; by symmetry the robot presses
        // against it and stops.
        let ws = row(vec![roi("C", [0.0, 0.0], 0.45, false)]);
        let entry = transition_time(
            &nexus::class(),
            &ws,
            RoiId(0),
            RoiId(1),
            &TransitionSettings::default(),
        )
        .expect("runs");
        match entry {
            Entry::Unreachable(Failure::Stuck { shortfall, .. }) => assert!(shortfall > 1.0),
            other => panic!("expected Stuck, got {other:?}"),
        }
    }

    #[test]
    fn meeting_a_roi_is_detected_on_the_simulated_state() {
        // A negative margin lets the solver overlap C; the independent check
        // on the simulated ball reports it.
        let ws = row(vec![roi("C", [0.0, 0.3], 0.45, false)]);
        let s = TransitionSettings {
            roi_margin: -0.5,
            ..TransitionSettings::default()
        };
        let entry = transition_time(&nexus::class(), &ws, RoiId(0), RoiId(1), &s).expect("runs");
        assert!(
            matches!(
                entry,
                Entry::Unreachable(Failure::Blocked { roi: RoiId(2), .. })
            ),
            "{entry:?}"
        );
    }

    #[test]
    fn unsafe_targets_and_time_limits() {
        let ws = row(vec![roi("C", [0.0, 1.5], 0.5, true)]);
        let class = nexus::class();
        let s = TransitionSettings {
            max_periods: 20,
            ..TransitionSettings::default()
        };
        assert_eq!(
            transition_time(&class, &ws, RoiId(0), RoiId(2), &s),
            Ok(Entry::Unreachable(Failure::UnsafeTarget))
        );
        assert!(matches!(
            transition_time(&class, &ws, RoiId(0), RoiId(1), &s),
            Ok(Entry::Unreachable(Failure::TimeLimit { periods: 20, .. }))
        ));
    }

    #[test]
    fn exact_periods() {
        assert_eq!(
            exact_period(0.1),
            Ok(Time::from_fraction(1, 10).expect("valid"))
        );
        assert_eq!(exact_period(2.0), Ok(Time::from_integer(2)));
        assert!(exact_period(std::f64::consts::PI).is_err());
    }
}
