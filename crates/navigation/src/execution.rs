//! The online execution of the plans (Sections 7.3.1 and 7.3.3): every
//! robot follows its [`Route`] as a sequence of legs, each driven by its
//! DFHOCP (7.8) under the sequential priority procedure.
//!
//! * Legs: from visit `l` to visit `l + 1` of the unrolled route; the DFHOCP
//!   has `x_d` at the centre of the leg's target. Two consecutive equal
//!   visits are a wait: the target is that RoI's centre and the leg ends at
//!   the first sampling instant at or after the planned time of the next
//!   visit at which the ball is inside. A moving leg ends at the first
//!   sampling instant at which the whole ball is inside the target
//!   (Def. 7.1, item 3); the next leg starts at once from where the robot
//!   is (its planned time is not waited for unless the route says so).
//! * Every period `k`, in priority order (robot index): robot `i` builds
//!   `N_i(t_k)` (7.3) from the current positions, reads each neighbour's
//!   latest trajectory from the transport — the one published this period
//!   by a higher-priority robot, the previous one shifted by a period for
//!   the others ([`control::decentralized::shifted_into`], as Algorithm 1
//!   does) — and solves with the collision constraints
//!   `‖p − q_j‖ ≥ 𝔯_i + 𝔯_j + margin` (Problem 7.1, (7.8c)) and the
//!   RoI-avoidance constraints for every RoI other than the leg's source
//!   and target ((7.8c), `avoidance.rs`), warm-started from its
//!   previous solution; it applies `u_0` and publishes its predicted
//!   positions.
//! * Fallback: a solve that neither converges nor runs out of iterations
//!   within `accept_violation` (a feasible suboptimal solution is applied,
//!   as real-time NMPC does) is replaced by the first safe candidate of
//!   [`crate::fallback`] (the shifted previous solution of Chapter 4, the
//!   hold, ...), re-simulated from the current state for publication, and
//!   counted.
//! * Then every robot's nominal model is integrated over `[t_k, t_{k+1}]`
//!   (RK4 with at least the DFHOCP's substeps), recorded at
//!   `samples_per_period` outputs.
//! * [`Leg::yielded_to`]: the robots whose collision constraint was within
//!   `activity_tolerance` of its bound at some prediction instant of some
//!   solve of the leg.
//!
//! * Holds (`hold.rs`): every robot keeps its first step clear of the
//!   zero-input step of each lower-priority neighbour, so that holding is
//!   always a safe fallback; failed solves are judged without the
//!   lower-priority predictions ([`crate::fallback`]).
//!
//! Slots: the solver's neighbour list has one fixed slot per robot, per
//! RoI and per robot's hold, unconstrained when not a neighbour or not
//! avoided, so the
//! warm-started multipliers stay with their constraint from period to
//! period.

use std::collections::BTreeSet;

use control::decentralized::{shifted_into, Transport};
use control::nmpc::{
    solve, Cache, Dfhocp, DistanceForm, Neighbour, Problem, SolveStatus, SolverSettings, WarmStart,
};
use control::tube::tighten_pair;
use dynamics::{Model, SplitMix64};
use mitl::Time;

use crate::avoidance::RoiObstacles;
use crate::error::NavError;
use crate::fallback::{self, Applied};
use crate::hold::Holds;
use crate::ids::{ClassId, RobotId, RoiId};
use crate::nominal::{advance, shift_inputs, Noise};
use crate::robot::Team;
use crate::route::Route;
use crate::trace::{Execution, Leg, RobotTrace, SolveStat};
use crate::transition::exact_period;
use crate::tube::{advance_tube, check_team, radius_of, Tube};
use crate::workspace::distance;

/// Settings of an execution.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecutionSettings {
    /// Sampling periods to run (duration `periods · h`).
    pub periods: usize,
    /// Output samples per period (at least 1; default 5).
    pub samples_per_period: usize,
    /// Added to `𝔯_i + 𝔯_j` in the collision constraints (default 0.01).
    pub margin: f64,
    /// Added to `𝔯_i + p_z` in the RoI-avoidance constraints (default 0.005).
    pub roi_margin: f64,
    /// As [`crate::TransitionSettings::roi_reach`] (default `None`: every
    /// RoI other than the leg's source and target is passed).
    pub roi_reach: Option<f64>,
    /// A collision constraint within this much of its bound at some
    /// prediction instant is active (default 0.02).
    pub activity_tolerance: f64,
    /// The largest trace, in bytes, allocated (default 256 MiB).
    pub max_bytes: u64,
    /// A solve that ran out of iterations is still applied when its
    /// independent constraint check finds no violation above this
    /// (workspace units; default 10⁻³, a tenth of the default margin): a
    /// feasible suboptimal solution, as real-time NMPC uses.
    pub accept_violation: f64,
    /// An additive bounded disturbance on the simulated plants (default
    /// `None`: the nominal plants).
    pub disturbance: Option<BoundedDisturbance>,
    /// The tubes of Chapter 4, one per class in [`ClassId`] order, or
    /// none (default: empty): a robot of a class with a tube has its
    /// DFHOCP solved from the nominal state with tightened constraints and
    /// its plant gets the feedback `κ` (see [`crate::tube`], checked by
    /// [`crate::tube::check_team`]).
    pub tubes: Vec<Option<Tube>>,
    /// The online solver's settings, if not the class's (a real-time
    /// iteration budget: a solve that exhausts it falls back).
    pub solver: Option<SolverSettings>,
}

impl ExecutionSettings {
    /// `periods` periods with the defaults above.
    pub fn new(periods: usize) -> ExecutionSettings {
        ExecutionSettings {
            periods,
            samples_per_period: 5,
            margin: 0.01,
            roi_margin: 0.005,
            roi_reach: None,
            activity_tolerance: 0.02,
            max_bytes: 256 << 20,
            accept_violation: 1e-3,
            disturbance: None,
            tubes: Vec::new(),
            solver: None,
        }
    }

    /// The tube of `class`, if any.
    pub fn tube_of(&self, class: ClassId) -> Option<&Tube> {
        self.tubes.get(class.0).and_then(Option::as_ref)
    }
}

/// `ẋ_i = f_i(x_i, u_i) + w_i`, every component of `w_i` uniform in
/// `[−bound, bound]`, drawn afresh for every output-sample interval and
/// held over it, from a [`SplitMix64`] per robot seeded by `seed` and the
/// robot's index (reproducible). Without a tube the DFHOCP is solved from
/// the measured (disturbed) state and nothing is guaranteed under a
/// disturbance: the option measures robustness. With
/// [`ExecutionSettings::tubes`] the constraints hold for the real states as
/// long as `‖x − x̄‖` stays within the tube's radius, which the design
/// guarantees for a disturbance within its bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundedDisturbance {
    /// The bound on every component (state units per second).
    pub bound: f64,
    /// The seed.
    pub seed: u64,
}

/// The online solver: the default settings with a real-time iteration
/// budget of 5 inner iterations per outer iteration and 5 outer
/// iterations, and at most 16 line-search trials per inner iteration (40
/// by default; no search of the Section 7.4 execution needs more than 14).
/// The work of one solve is then bounded: at most 26 simulations with
/// Jacobians, 325 Riccati recursions and 405 plain simulations, plus the
/// independent check (measured in `docs/navigation.md` and
/// `docs/benchmarks.md`). A solve out of budget is applied when feasible,
/// see [`ExecutionSettings::accept_violation`]. The distance constraints
/// keep their squared form with the initial penalty 100, with which that
/// budget was measured: the length form and penalty 1000, the defaults
/// since they were tuned on Chapter 4's problems (`docs/nmpc.md`), left
/// robot 1's Section 7.4 word inconclusive within this budget
/// (`tests/navigation.rs`); the budget was not re-measured for them.
pub fn real_time_solver() -> SolverSettings {
    SolverSettings {
        max_inner_iterations: 5,
        max_outer_iterations: 5,
        max_backtracks: 16,
        initial_penalty: 100.0,
        distance_form: DistanceForm::Squared,
        ..SolverSettings::default()
    }
}

/// One robot's controller: its solver cache, DFHOCP of the current leg,
/// plan and buffers.
struct Driver {
    cache: Cache,
    ocp: Dfhocp,
    /// The unrolled visit the current leg starts from.
    visit: usize,
    leg: Option<Leg>,
    /// The planned time of the leg's target visit, for waits.
    wait_until: Option<Time>,
    /// The RoI the RoI constraints leave out: the current leg's source and
    /// target (kept after the last leg, when the robot holds its target).
    exempt: [RoiId; 2],
    plan: Vec<f64>,
    predicted: Vec<f64>,
    /// The latest trajectory of every robot (own slot unused).
    received: Vec<Vec<f64>>,
    /// The real state `x`.
    state: Vec<f64>,
    /// With a tube, the nominal state `x̄` the DFHOCP is solved from.
    nominal: Option<Vec<f64>>,
    /// The tube, if any.
    tube: Option<Tube>,
    /// [`ExecutionSettings::accept_violation`].
    accept_violation: f64,
    restart_from_plan: bool,
    /// The disturbance generator and buffer, if disturbed.
    noise: Option<(SplitMix64, Vec<f64>)>,
}

/// Runs the routes of `team` together for `settings.periods` sampling
/// periods, exchanging predicted trajectories over `transport` (one slot
/// per robot, indexed by [`RobotId`]).
///
/// Cost per period: one DFHOCP solve per robot with up to
/// `|V| − 1 + Z` distance constraints per prediction instant.
///
/// ```no_run
/// use control::decentralized::InProcess;
/// use mitl::Time;
/// use navigation::{execute, nexus, ExecutionSettings, RoiId, Route};
///
/// let team = nexus::team(vec![mitl::Formula::True; 3]);
/// // Every robot stays where it starts (a wait of 1000 s).
/// let stay = |z| Route {
///     visits: vec![RoiId(z)],
///     times: vec![Time::ZERO],
///     cycle_start: 0,
///     period: Time::from_integer(1000),
/// };
/// let settings = ExecutionSettings {
///     roi_reach: Some(nexus::REACH),
///     solver: Some(nexus::online_solver()),
///     ..ExecutionSettings::new(100)
/// };
/// let exec = execute(&team, &[stay(0), stay(1), stay(2)], &mut InProcess::new(3), &settings)?;
/// assert_eq!(exec.times.len(), 100 * exec.samples_per_period + 1);
/// # Ok::<(), navigation::NavError>(())
/// ```
///
/// # Errors
/// [`NavError::Robot`] when a route does not start at its robot's start
/// RoI or is malformed; [`NavError::Limit`] when the trace would exceed
/// `max_bytes`; [`NavError::Infeasible`] when a first solve fails;
/// [`NavError::Class`] when a leg's DFHOCP cannot be built.
pub fn execute<M: Model, T: Transport>(
    team: &Team<M>,
    routes: &[Route],
    transport: &mut T,
    settings: &ExecutionSettings,
) -> Result<Execution, NavError> {
    let ws = team.workspace();
    let robots = team.robots();
    check_routes(team, routes)?;
    let samples = settings.samples_per_period.max(1);
    check_bytes(team, settings, samples)?;
    let first = team.class_of(RobotId(0));
    let h = first.horizon.step;
    if let Some(r) = team
        .robot_ids()
        .find(|&r| team.class_of(r).horizon.step != h)
    {
        return Err(NavError::Robot {
            robot: team.robot(r).name.clone(),
            what: format!("its sampling period differs from robot 1's {h} s; the sequential procedure needs one"),
        });
    }
    let exact_h = exact_period(h)?;
    check_team(team, settings)?;
    let obstacles: Vec<RoiObstacles> = team
        .robot_ids()
        .map(|r| {
            let c = team.class_of(r);
            RoiObstacles::new(
                ws,
                c.radius + radius_of(team, settings, r),
                c.horizon.steps,
                settings.roi_margin,
                settings.roi_reach,
            )
        })
        .collect();
    let mut drivers = Vec::with_capacity(robots.len());
    for (i, robot) in robots.iter().enumerate() {
        let class = team.class_of(RobotId(i));
        let steps = class.horizon.steps;
        let dim = class.position.len();
        let held = |j: usize| -> Vec<f64> {
            let c = team.class_of(RobotId(j));
            c.position_of(&robots[j].initial).repeat(steps + 1)
        };
        let tube = settings.tube_of(robot.class).cloned();
        let ocp = leg_ocp(
            team,
            RobotId(i),
            team.start(RobotId(i)),
            tube.as_ref(),
            settings.accept_violation,
        )?;
        drivers.push(Driver {
            cache: Cache::new(
                &ocp,
                2 * robots.len() + ws.rois().len(),
                settings.solver.unwrap_or(class.solver),
            ),
            ocp,
            visit: 0,
            leg: None,
            wait_until: None,
            exempt: [team.start(RobotId(i)); 2],
            plan: vec![0.0; steps * class.model.input_dim()],
            predicted: held(i),
            received: (0..robots.len()).map(held).collect(),
            state: robot.initial.clone(),
            nominal: tube.as_ref().map(|_| robot.initial.clone()),
            tube,
            accept_violation: settings.accept_violation,
            restart_from_plan: false,
            noise: settings.disturbance.map(|d| {
                let mut mix =
                    SplitMix64::new(d.seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
                (
                    SplitMix64::new(mix.next_u64()),
                    vec![0.0; class.model.state_dim()],
                )
            }),
        });
        debug_assert_eq!(drivers[i].predicted.len(), (steps + 1) * dim);
    }
    let mut traces: Vec<RobotTrace> = drivers
        .iter()
        .map(|d| RobotTrace {
            states: {
                let mut v = Vec::with_capacity(settings.periods * samples + 1);
                v.push(d.state.clone());
                v
            },
            inputs: Vec::with_capacity(settings.periods),
            solves: Vec::with_capacity(settings.periods),
            legs: Vec::new(),
            deviation: d.nominal.as_ref().map_or_else(Vec::new, |_| {
                let mut v = Vec::with_capacity(settings.periods * samples + 1);
                v.push(0.0);
                v
            }),
            nominal_states: d.nominal.as_ref().map_or_else(Vec::new, |x| {
                let mut v = Vec::with_capacity(settings.periods * samples + 1);
                v.push(x.clone());
                v
            }),
            predicted: Vec::with_capacity(settings.periods),
        })
        .collect();
    for (i, d) in drivers.iter_mut().enumerate() {
        transport.publish(i, 0, &d.predicted);
        start_leg(team, routes, RobotId(i), d, 0, exact_h, &mut traces[i])?;
    }
    let mut holds = Holds::new(
        drivers
            .iter()
            .enumerate()
            .map(|(j, d)| (&d.ocp, team.class_of(RobotId(j)).position.len())),
    );
    progress::expect(Some(settings.periods as u64), "periods");
    for k in 0..settings.periods {
        let t_k = k as f64 * h;
        let positions: Vec<Vec<f64>> = drivers
            .iter()
            .enumerate()
            .map(|(j, d)| team.class_of(RobotId(j)).position_of(&d.state))
            .collect();
        for (j, d) in drivers.iter().enumerate() {
            let x0 = d.nominal.as_deref().unwrap_or(&d.state);
            holds.refresh(j, &team.class_of(RobotId(j)).model, &d.ocp, x0, t_k);
        }
        for i in 0..drivers.len() {
            let stat = step(
                team,
                &obstacles[i],
                RobotId(i),
                &mut drivers[i],
                k,
                t_k,
                &positions,
                &holds,
                transport,
                settings,
            )?;
            transport.publish(i, k, &drivers[i].predicted);
            traces[i].predicted.push(drivers[i].predicted.clone());
            traces[i].solves.push(stat);
        }
        for (i, d) in drivers.iter_mut().enumerate() {
            let class = team.class_of(RobotId(i));
            let m = class.model.input_dim();
            let u = d.plan[..m].to_vec();
            let trace = &mut traces[i];
            let bound = settings.disturbance.map_or(0.0, |w| w.bound);
            let mut draw = d.noise.as_mut().map(|(rng, w)| {
                let refill = move |w: &mut [f64]| {
                    for wi in w.iter_mut() {
                        *wi = rng.uniform(-bound, bound);
                    }
                };
                (w.as_mut_slice(), refill)
            });
            let noise = draw
                .as_mut()
                .map(|(w, refill)| -> Noise<'_> { (&mut **w, refill) });
            if let (Some(nominal), Some(tube)) = (&mut d.nominal, &d.tube) {
                let mut observe = |x: &[f64], xb: &[f64]| {
                    trace.states.push(x.to_vec());
                    trace.deviation.push(distance(x, xb));
                    trace.nominal_states.push(xb.to_vec());
                };
                advance_tube(
                    &class.model,
                    &d.ocp,
                    &tube.feedback,
                    t_k,
                    &mut d.state,
                    nominal,
                    &u,
                    samples,
                    noise,
                    &mut observe,
                );
            } else {
                advance(
                    &class.model,
                    &d.ocp,
                    t_k,
                    &mut d.state,
                    &u,
                    samples,
                    noise,
                    |x| trace.states.push(x.to_vec()),
                );
            }
            trace.inputs.push(u);
            shift_inputs(&mut d.plan, m);
            if arrived(team, RobotId(i), d, k + 1, exact_h) {
                if let Some(mut leg) = d.leg.take() {
                    leg.arrival = Some(k + 1);
                    trace.legs.push(leg);
                }
                d.visit += 1;
                start_leg(team, routes, RobotId(i), d, k + 1, exact_h, trace)?;
            }
        }
        progress::advance(1);
    }
    for (d, trace) in drivers.iter_mut().zip(&mut traces) {
        if let Some(leg) = d.leg.take() {
            trace.legs.push(leg);
        }
    }
    let times = (0..=settings.periods * samples)
        .map(|s| s as f64 * h / samples as f64)
        .collect();
    Ok(Execution {
        h: exact_h,
        periods: settings.periods,
        samples_per_period: samples,
        times,
        robots: traces,
    })
}

/// Whether robot `id`'s current leg ends at sampling instant `k`.
fn arrived<M: Model>(team: &Team<M>, id: RobotId, d: &Driver, k: usize, h: Time) -> bool {
    let Some(leg) = &d.leg else { return false };
    let class = team.class_of(id);
    let inside = team
        .workspace()
        .ball_inside(leg.to, &class.position_of(&d.state), class.radius);
    let due = match d.wait_until {
        None => true,
        Some(until) => h.checked_mul_int(k as u64).is_none_or(|now| now >= until),
    };
    inside && due
}

/// The DFHOCP of robot `id` towards `to`; with a tube, solved for the
/// nominal state, its boxes tightened ([`Tube::tighten`]: the position
/// bounds of `W` are then shrunk by `𝔯_i + r`). The position bounds are
/// shrunk by `accept_violation` too: an accepted solve may violate them by
/// as much, and the robot must stay in `W` (the collision and RoI margins
/// of `marmot` include it likewise).
fn leg_ocp<M: Model>(
    team: &Team<M>,
    id: RobotId,
    to: RoiId,
    tube: Option<&Tube>,
    accept_violation: f64,
) -> Result<control::nmpc::Dfhocp, NavError> {
    let class = team.class_of(id);
    let ocp = match tube {
        None => class.ocp(team.workspace(), to)?,
        Some(tube) => tube.tighten(&class.ocp(team.workspace(), to)?, &class.name)?,
    };
    let mut data = ocp.data().clone();
    if let Some(bounds) = &mut data.state_bounds {
        for &c in &class.position {
            bounds.lower[c] += accept_violation;
            bounds.upper[c] -= accept_violation;
        }
    }
    Dfhocp::new(ocp.state_dim(), ocp.input_dim(), data).map_err(|e| NavError::Robot {
        robot: team.robot(id).name.clone(),
        what: format!(
            "its DFHOCP with the workspace shrunk by accept_violation = {accept_violation}: {e}"
        ),
    })
}

/// Starts the leg from visit `d.visit` at period `k`, ending at once the
/// legs that are already over (a wait whose time has come while inside).
fn start_leg<M: Model>(
    team: &Team<M>,
    routes: &[Route],
    id: RobotId,
    d: &mut Driver,
    k: usize,
    h: Time,
    trace: &mut RobotTrace,
) -> Result<(), NavError> {
    let route = &routes[id.0];
    loop {
        let (Some((from, _)), Some((to, planned))) =
            (route.visit(d.visit), route.visit(d.visit + 1))
        else {
            // Beyond exact arithmetic: the robot holds its last target.
            d.leg = None;
            return Ok(());
        };
        d.ocp = leg_ocp(team, id, to, d.tube.as_ref(), d.accept_violation)?;
        d.exempt = [from, to];
        d.wait_until = (from == to).then_some(planned);
        d.leg = Some(Leg {
            from,
            to,
            start: k,
            arrival: None,
            yielded_to: BTreeSet::new(),
        });
        if from == to && arrived(team, id, d, k, h) {
            let mut leg = d.leg.take().expect("just set");
            leg.arrival = Some(k);
            trace.legs.push(leg);
            d.visit += 1;
            continue;
        }
        return Ok(());
    }
}

/// One robot's turn in period `k`: neighbours, solve or fall back, the
/// active collision constraints.
#[allow(clippy::too_many_arguments)]
fn step<M: Model, T: Transport>(
    team: &Team<M>,
    obstacles: &RoiObstacles,
    id: RobotId,
    d: &mut Driver,
    k: usize,
    t_k: f64,
    positions: &[Vec<f64>],
    holds: &Holds,
    transport: &T,
    settings: &ExecutionSettings,
) -> Result<SolveStat, NavError> {
    let class = team.class_of(id);
    let robot = team.robot(id);
    let dim = class.position.len();
    let me = &positions[id.0];
    // With a tube the DFHOCP is the nominal's: solved from `x̄`, its own
    // position the nominal one.
    let x0: &[f64] = d.nominal.as_deref().unwrap_or(&d.state);
    let own = class.position_of(x0);
    // N_i(t_k) (7.3).
    let near: Vec<bool> = positions
        .iter()
        .enumerate()
        .map(|(j, p)| j != id.0 && distance(me, p) < robot.sensing)
        .collect();
    for (j, buffer) in d.received.iter_mut().enumerate() {
        if near[j] {
            if let Some(message) = transport.latest(j) {
                shifted_into(message, k, dim, buffer);
            }
        }
    }
    let ws = team.workspace();
    // (7.8c), tightened by both robots' own tube radii.
    let min_distance = |j: usize| {
        let collision = class.radius + team.class_of(RobotId(j)).radius + settings.margin;
        let (ri, rj) = (
            radius_of(team, settings, id),
            radius_of(team, settings, RobotId(j)),
        );
        tighten_pair(f64::INFINITY, collision, ri, rj).map_or(f64::INFINITY, |p| p.collision)
    };
    let lower = |j: usize| j > id.0 && near[j];
    // The slots: one per robot for its latest prediction, one per RoI,
    // one per robot for its hold (`hold.rs`), constrained for the
    // lower-priority neighbours only.
    let slots = |predictions: bool| -> Vec<Neighbour<'_>> {
        d.received
            .iter()
            .enumerate()
            .map(|(j, positions)| Neighbour {
                positions,
                min_distance: (near[j] && (predictions || !lower(j))).then(|| min_distance(j)),
                max_distance: None,
            })
            .chain(ws.roi_ids().map(|z| {
                let avoided = !d.exempt.contains(&z) && obstacles.matters(z, &own);
                obstacles.neighbour(z, avoided)
            }))
            .chain((0..near.len()).map(|j| {
                let held = holds.step(j).filter(|_| lower(j));
                Neighbour {
                    positions: held.unwrap_or(&d.received[j]),
                    min_distance: held.map(|_| min_distance(j)),
                    max_distance: None,
                }
            }))
            .collect()
    };
    let neighbours = slots(true);
    let problem = Problem {
        model: &class.model,
        ocp: &d.ocp,
        t0: t_k,
        x0,
        neighbours: &neighbours,
    };
    // What protects the others: the fallback's candidates are judged
    // without the lower-priority predictions (`hold.rs`).
    let protective = slots(false);
    let protecting = Problem {
        neighbours: &protective,
        ..problem
    };
    let warm = if k == 0 {
        WarmStart::Cold
    } else if d.restart_from_plan {
        WarmStart::Inputs(&d.plan)
    } else {
        WarmStart::Previous
    };
    let report = solve(&mut d.cache, &problem, warm);
    let accepted = |r: &control::nmpc::SolveReport| {
        r.status == SolveStatus::Converged
            || (r.status == SolveStatus::MaxIterations
                && r.violation.max <= settings.accept_violation)
    };
    let solved = accepted(&report);
    let mut retry_time = std::time::Duration::ZERO;
    let (applied, applied_violation) = if solved {
        d.plan.copy_from_slice(d.cache.inputs());
        d.cache.predicted_positions(&d.ocp, &mut d.predicted);
        d.cache.shift();
        (Applied::Solution, report.violation.max)
    } else {
        let cut = fallback::first_instant(&protective, dim);
        let first = Problem {
            neighbours: &cut,
            ..problem
        };
        let choice = fallback::choose(
            &protecting,
            &first,
            d.cache.inputs(),
            (k > 0).then_some(&d.plan[..]),
            settings.accept_violation,
        );
        if !choice.violation.max.is_finite() {
            return Err(NavError::Infeasible {
                robot: robot.name.clone(),
                period: k,
                status: format!("{:?}", report.status),
            });
        }
        let mut retried = None;
        if choice.violation.max > settings.accept_violation {
            let hold = vec![0.0; d.plan.len()];
            let again = solve(&mut d.cache, &protecting, WarmStart::Inputs(&hold));
            retry_time = again.time;
            retried = accepted(&again).then_some(again.violation.max);
        }
        if let Some(violation) = retried {
            d.plan.copy_from_slice(d.cache.inputs());
            d.cache.predicted_positions(&d.ocp, &mut d.predicted);
            d.cache.shift();
            (Applied::Retried, violation)
        } else {
            d.plan.copy_from_slice(&choice.inputs);
            positions_into(
                &choice.states,
                class.model.state_dim(),
                &class.position,
                &mut d.predicted,
            );
            (choice.applied, choice.violation.max)
        }
    };
    d.restart_from_plan = applied != Applied::Solution && applied != Applied::Retried;
    if let Some(leg) = &mut d.leg {
        let steps = class.horizon.steps;
        for j in (0..near.len()).filter(|&j| near[j]) {
            let bound = min_distance(j);
            let held = holds.step(j).filter(|_| lower(j));
            let active = (1..=steps).any(|s| {
                let p = &d.predicted[s * dim..(s + 1) * dim];
                let close = |q: &[f64]| {
                    q.get(s * dim..(s + 1) * dim)
                        .is_some_and(|q| distance(p, q) - bound <= settings.activity_tolerance)
                };
                close(&d.received[j]) || held.is_some_and(close)
            });
            if active {
                leg.yielded_to.insert(RobotId(j));
            }
        }
    }
    Ok(SolveStat {
        period: k,
        status: report.status,
        iterations: report.inner_iterations,
        time: report.time + retry_time,
        neighbours: near.iter().filter(|&&b| b).count(),
        applied,
        violation: report.violation,
        applied_violation,
        work: report.work,
    })
}

/// The position components `position` of every state of `states` (rows
/// of `n`), row after row into `out`.
fn positions_into(states: &[f64], n: usize, position: &[usize], out: &mut [f64]) {
    for (x, row) in states.chunks(n).zip(out.chunks_mut(position.len())) {
        for (o, &c) in row.iter_mut().zip(position) {
            *o = x[c];
        }
    }
}

/// One route per robot, starting at its start RoI, with one time per visit.
fn check_routes<M: Model>(team: &Team<M>, routes: &[Route]) -> Result<(), NavError> {
    if routes.len() != team.robots().len() {
        return Err(NavError::Assumption {
            what: format!("{} routes for {} robots", routes.len(), team.robots().len()),
        });
    }
    for (id, route) in team.robot_ids().zip(routes) {
        let bad = |what: String| {
            Err(NavError::Robot {
                robot: team.robot(id).name.clone(),
                what,
            })
        };
        if route.visits.is_empty()
            || route.visits.len() != route.times.len()
            || route.cycle_start >= route.visits.len()
        {
            return bad(format!(
                "its route has {} visits, {} times and cycle start {}",
                route.visits.len(),
                route.times.len(),
                route.cycle_start
            ));
        }
        if route.visits[0] != team.start(id) {
            return bad(format!(
                "its route starts at {} but the robot starts in {}",
                route.visits[0],
                team.start(id)
            ));
        }
        if let Some(&z) = route
            .visits
            .iter()
            .find(|z| z.0 >= team.workspace().rois().len())
        {
            return bad(format!("its route visits {z}, which does not exist"));
        }
    }
    Ok(())
}

/// The trace's size, checked against `max_bytes` before allocating.
fn check_bytes<M: Model>(
    team: &Team<M>,
    settings: &ExecutionSettings,
    samples: usize,
) -> Result<(), NavError> {
    let bytes = trace_bytes(team, settings, samples);
    if bytes > settings.max_bytes {
        return Err(NavError::Limit {
            what: format!(
                "the execution trace ({} periods × {samples} samples, {} robots: {bytes} bytes)",
                settings.periods,
                team.robots().len()
            ),
            limit: settings.max_bytes,
            setting: "ExecutionSettings::max_bytes",
        });
    }
    Ok(())
}

/// The bytes the trace of [`execute`] holds, counted from the settings
/// alone: per robot its states (and with a tube the deviation and nominal
/// states) at every output sample, its input, solve record and published
/// prediction (`N + 1` positions) per period; and the output times. Each
/// `Vec` counts its elements and its 24-byte header.
fn trace_bytes<M: Model>(team: &Team<M>, settings: &ExecutionSettings, samples: usize) -> u64 {
    let periods = settings.periods as u64;
    let outputs = periods.saturating_mul(samples as u64).saturating_add(1);
    let per_robot = |r| {
        let c = team.class_of(r);
        let n = c.model.state_dim() as u64;
        let m = c.model.input_dim() as u64;
        let tube = if settings.tube_of(team.robot(r).class).is_some() {
            // The deviation and the nominal state.
            8 + 8 * n + 24
        } else {
            0
        };
        let states = outputs.saturating_mul(8 * n + 24 + tube);
        let inputs = periods.saturating_mul(8 * m + 24);
        let solves = periods.saturating_mul(std::mem::size_of::<SolveStat>() as u64);
        let positions = (c.horizon.steps as u64 + 1).saturating_mul(c.position.len() as u64);
        let predicted = periods.saturating_mul(positions.saturating_mul(8).saturating_add(24));
        [states, inputs, solves, predicted]
            .into_iter()
            .fold(0u64, u64::saturating_add)
    };
    team.robot_ids()
        .map(per_robot)
        .fold(0u64, u64::saturating_add)
        .saturating_add(outputs.saturating_mul(8))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{go, pair, pair_world, row};
    use crate::verify::{verify, VerifySettings};
    use control::decentralized::InProcess;

    /// The two robots at `A` and `B` swap, nearly head-on (the RoI are
    /// offset so that the straight lines are 0.1 apart).
    fn swap(periods: usize) -> (Team<dynamics::models::Omnidirectional>, Execution) {
        let team = pair(row(vec![]), [[-1.2, 0.05, 0.0], [1.2, -0.05, 0.0]]);
        let routes = [go(0, 1, 20), go(1, 0, 20)];
        let mut transport = InProcess::new(2);
        let exec = execute(
            &team,
            &routes,
            &mut transport,
            &ExecutionSettings::new(periods),
        )
        .expect("runs");
        (team, exec)
    }

    /// The bytes a trace holds, counted from what it holds.
    fn held(exec: &Execution) -> u64 {
        let rows = |v: &[Vec<f64>]| v.iter().map(|x| 8 * x.len() as u64 + 24).sum::<u64>();
        let robots: u64 = exec
            .robots
            .iter()
            .map(|r| {
                rows(&r.states)
                    + rows(&r.inputs)
                    + rows(&r.nominal_states)
                    + rows(&r.predicted)
                    + 8 * r.deviation.len() as u64
                    + (r.solves.len() * std::mem::size_of::<SolveStat>()) as u64
            })
            .sum();
        robots + 8 * exec.times.len() as u64
    }

    #[test]
    fn the_byte_limit_counts_every_part_of_the_trace() {
        let (team, exec) = swap(40);
        let settings = ExecutionSettings::new(40);
        let counted = trace_bytes(&team, &settings, exec.samples_per_period);
        let held = held(&exec);
        assert!(
            held > 0 && counted >= held,
            "counted {counted} < held {held}"
        );
        assert!(counted < 2 * held, "counted {counted} ≫ held {held}");
    }

    #[test]
    fn a_head_on_swap_keeps_the_robots_apart() {
        let (team, exec) = swap(300);
        let r = team.class_of(RobotId(0)).radius + team.class_of(RobotId(1)).radius;
        let (a, b) = (&exec.robots[0], &exec.robots[1]);
        assert_eq!(a.states.len(), exec.times.len());
        let closest = a
            .states
            .iter()
            .zip(&b.states)
            .map(|(x, y)| distance(&x[..2], &y[..2]))
            .fold(f64::INFINITY, f64::min);
        assert!(closest >= r, "closest approach {closest} < {r}");
        assert!(closest < r + 0.1, "they met ({closest})");
        // N_i(t_k) changes with time: apart (2.4 > 𝔡 = 2), near, apart.
        let counts: Vec<usize> = a.solves.iter().map(|s| s.neighbours).collect();
        assert_eq!(counts[0], 0);
        assert!(counts.contains(&1));
        // Both arrive, and the lower-priority robot yielded to the other.
        for (i, robot) in exec.robots.iter().enumerate() {
            let leg = &robot.legs[0];
            assert!(
                leg.arrival.is_some(),
                "robot {i} did not arrive: {:?}",
                robot.legs
            );
            let k = leg.arrival.expect("arrived");
            let x = exec.state_at(RobotId(i), k);
            assert!(team.workspace().ball_inside(leg.to, &x[..2], 0.4));
            assert_eq!(robot.legs[1].start, k, "the wait starts at arrival");
        }
        assert!(exec.robots[1].legs[0].yielded_to.contains(&RobotId(0)));
        assert!(exec
            .robots
            .iter()
            .all(|r| r.solves.iter().all(|s| !s.fallback())));
    }

    #[test]
    fn routes_and_limits_are_checked() {
        let team = pair(row(vec![]), [[-1.2, 0.0, 0.0], [1.2, 0.0, 0.0]]);
        let mut transport = InProcess::new(2);
        let wrong = [go(1, 0, 20), go(1, 0, 20)];
        assert!(matches!(
            execute(&team, &wrong, &mut transport, &ExecutionSettings::new(5)),
            Err(NavError::Robot { .. })
        ));
        let routes = [go(0, 1, 20), go(1, 0, 20)];
        let s = ExecutionSettings {
            max_bytes: 1000,
            ..ExecutionSettings::new(5)
        };
        assert!(matches!(
            execute(&team, &routes, &mut transport, &s),
            Err(NavError::Limit {
                setting: "ExecutionSettings::max_bytes",
                ..
            })
        ));
    }

    #[test]
    fn a_wait_lasts_until_the_planned_time() {
        // Robot 1 waits in A until t = 1 s, then goes to B; robot 2 stays.
        let team = pair(row(vec![]), [[-1.2, 0.0, 0.0], [1.2, 0.0, 0.0]]);
        let wait = Route {
            visits: vec![RoiId(0), RoiId(0), RoiId(1)],
            times: vec![Time::ZERO, Time::from_integer(1), Time::from_integer(30)],
            cycle_start: 2,
            period: Time::from_integer(1000),
        };
        let stay = Route {
            visits: vec![RoiId(1)],
            times: vec![Time::ZERO],
            cycle_start: 0,
            period: Time::from_integer(1000),
        };
        let mut transport = InProcess::new(2);
        let exec = execute(
            &team,
            &[wait, stay],
            &mut transport,
            &ExecutionSettings::new(15),
        )
        .expect("runs");
        let legs = &exec.robots[0].legs;
        assert_eq!(
            (legs[0].from, legs[0].to, legs[0].arrival),
            (RoiId(0), RoiId(0), Some(10))
        );
        assert_eq!(
            (legs[1].from, legs[1].to, legs[1].start),
            (RoiId(0), RoiId(1), 10)
        );
        let x = exec.state_at(RobotId(0), 10);
        assert!((x[0] + 1.2).abs() < 1e-9, "waited at the centre");
        let x = exec.state_at(RobotId(0), 15);
        assert!(x[0] > -1.2 + 0.05, "left at t = 1 s");
    }

    #[test]
    fn disturbances_are_bounded_seeded_and_reproducible() {
        let team = pair(row(vec![]), [[-1.2, 0.0, 0.0], [1.2, 0.0, 0.0]]);
        let routes = [go(0, 1, 20), go(1, 0, 20)];
        let run = |disturbance| {
            let s = ExecutionSettings {
                disturbance,
                ..ExecutionSettings::new(10)
            };
            execute(&team, &routes, &mut InProcess::new(2), &s).expect("runs")
        };
        let nominal = run(None);
        let w = |seed| Some(BoundedDisturbance { bound: 0.05, seed });
        let (a, b, c) = (run(w(1)), run(w(1)), run(w(2)));
        for (x, y) in a.robots.iter().zip(&b.robots) {
            assert_eq!(
                (&x.states, &x.inputs),
                (&y.states, &y.inputs),
                "same seed, same run"
            );
        }
        assert_ne!(a.robots[0].states, c.robots[0].states);
        // ‖x − x̄‖ grows by at most 0.05 √2 per second beyond what the
        // (re-solved) inputs change; after 1 s the deviation is small but
        // non-zero.
        let end = nominal.robots[0].states.len() - 1;
        let gap = distance(
            &a.robots[0].states[end][..2],
            &nominal.robots[0].states[end][..2],
        );
        assert!(gap > 0.0 && gap < 0.5, "{gap}");
    }

    /// The swap of [`swap`] by world-frame robots (`ẋ = u`) under a
    /// disturbance of `bound`, with or without the tube of gain 2.
    fn disturbed_swap(
        bound: f64,
        tube: Option<f64>,
    ) -> (Team<dynamics::models::Omnidirectional>, Execution) {
        let team = pair_world(row(vec![]), [[-1.2, 0.05, 0.0], [1.2, -0.05, 0.0]]);
        let routes = [go(0, 1, 20), go(1, 0, 20)];
        let s = ExecutionSettings {
            disturbance: Some(BoundedDisturbance { bound, seed: 7 }),
            tubes: vec![tube.map(|k| Tube::integrator(k, 3, bound).expect("valid"))],
            ..ExecutionSettings::new(300)
        };
        let exec = execute(&team, &routes, &mut InProcess::new(2), &s).expect("runs");
        (team, exec)
    }

    #[test]
    fn the_tube_bounds_the_deviation_and_keeps_the_real_robots_safe() {
        let bound = 0.03;
        let (team, exec) = disturbed_swap(bound, Some(2.0));
        let radius = bound * 3f64.sqrt() / 2.0;
        for r in &exec.robots {
            assert_eq!(r.deviation.len(), exec.times.len());
            assert_eq!(r.nominal_states.len(), exec.times.len());
            let worst = r.deviation.iter().copied().fold(0.0, f64::max);
            assert!(worst > 0.0 && worst <= radius, "{worst} > {radius}");
            // The nominal and the real states agree with it.
            for ((x, xb), dev) in r.states.iter().zip(&r.nominal_states).zip(&r.deviation) {
                assert!((distance(x, xb) - dev).abs() <= 1e-12);
            }
        }
        // The real states: no collision, no RoI intrusion, and the recorded
        // inputs (the nominal `ū`) within the box.
        let report =
            verify(&team, &exec, &[None, None], &VerifySettings::default()).expect("checks");
        assert!(report.passed(), "{:?}", report.failures);
        // The real ball is inside at arrival.
        for (i, r) in exec.robots.iter().enumerate() {
            let leg = &r.legs[0];
            let x = exec.state_at(RobotId(i), leg.arrival.expect("arrived"));
            assert!(team
                .workspace()
                .ball_inside(leg.to, &x[..2], crate::nexus::RADIUS));
        }
    }

    #[test]
    fn without_the_tube_the_deviation_is_not_bounded_the_same_way() {
        // The same disturbance with and without the tube of gain 4: with
        // it, ‖x − x̄‖ ≤ δ̃ / 4; without it, the re-solved NMPC alone lets the
        // real run stray from the undisturbed one by more than that.
        let bound = 0.03;
        let radius = bound * 3f64.sqrt() / 4.0;
        let (_, nominal) = disturbed_swap(0.0, None);
        let (_, open) = disturbed_swap(bound, None);
        let (_, tubed) = disturbed_swap(bound, Some(4.0));
        let worst = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max);
        for i in 0..2 {
            assert!(
                open.robots[i].deviation.is_empty(),
                "no nominal without a tube"
            );
            let strayed = worst(
                &mut open.robots[i]
                    .states
                    .iter()
                    .zip(&nominal.robots[i].states)
                    .map(|(x, y)| distance(x, y)),
            );
            let deviation = worst(&mut tubed.robots[i].deviation.iter().copied());
            assert!(deviation <= radius, "robot {i}: {deviation} > {radius}");
            assert!(strayed > radius, "robot {i}: {strayed} ≤ {radius}");
        }
    }

    #[test]
    fn tubes_are_validated() {
        assert!(Tube::integrator(0.0, 3, 0.1).is_err());
        assert!(Tube::integrator(1.0, 3, -0.1).is_err());
        let t = Tube::integrator(2.0, 3, 0.02).expect("valid");
        assert!((t.radius - 0.02 * 3f64.sqrt() / 2.0).abs() < 1e-15);
        assert!((t.kappa_bound() - 0.02 * 3f64.sqrt()).abs() < 1e-15);
        let team = pair_world(row(vec![]), [[-1.2, 0.0, 0.0], [1.2, 0.0, 0.0]]);
        let routes = [go(0, 1, 20), go(1, 0, 20)];
        let run = |tube| {
            let s = ExecutionSettings {
                tubes: vec![Some(tube)],
                ..ExecutionSettings::new(2)
            };
            execute(&team, &routes, &mut InProcess::new(2), &s)
        };
        // |κ| ≤ 0.2 > 0.15: no input left for the nominal.
        let wide = Tube::integrator(2.0, 3, 0.2 / 3f64.sqrt()).expect("valid");
        assert!(matches!(run(wide), Err(NavError::Class { .. })));
        // k · dt = 100 · 0.02 > 1.
        let stiff = Tube::integrator(100.0, 3, 0.01).expect("valid");
        assert!(matches!(run(stiff), Err(NavError::Class { .. })));
        // A second-order feedback on a first-order model.
        let wrong = Tube {
            feedback: crate::tube::Feedback::Direct(
                control::tube::TubeFeedback::PositionVelocity { gain: 1.0 },
            ),
            radius: 0.01,
        };
        assert!(matches!(run(wrong), Err(NavError::Class { .. })));
        // A tube wider than the start RoI leaves for the ball (0.5 − 0.4).
        let fat = Tube::integrator(0.5, 3, 0.15 * 0.5 / 3f64.sqrt()).expect("valid");
        assert!(matches!(run(fat), Err(NavError::Robot { robot, .. }) if robot == "1"));
    }

    #[test]
    fn the_body_frame_tube_bounds_the_deviation_of_the_nexus() {
        // ẋ = R(θ) u + w with the rotated feedback: ‖x − x̄‖ ≤ δ̃ / (k − L),
        // L = 0.15 √2; the robots turn (ω ≠ 0 from the disturbance on θ).
        let bound = 0.03;
        let team = pair(row(vec![]), [[-1.2, 0.05, 0.3], [1.2, -0.05, -0.2]]);
        let tube = Tube::body_frame(4.0, &team.classes()[0].input_bounds, bound).expect("k > L");
        let radius = bound * 3f64.sqrt() / (4.0 - 0.15 * 2f64.sqrt());
        assert!((tube.radius - radius).abs() < 1e-15);
        let s = ExecutionSettings {
            disturbance: Some(BoundedDisturbance { bound, seed: 7 }),
            tubes: vec![Some(tube)],
            ..ExecutionSettings::new(300)
        };
        let routes = [go(0, 1, 20), go(1, 0, 20)];
        let exec = execute(&team, &routes, &mut InProcess::new(2), &s).expect("runs");
        for r in &exec.robots {
            let worst = r
                .states
                .iter()
                .zip(&r.nominal_states)
                .map(|(x, xb)| distance(x, xb))
                .fold(0.0, f64::max);
            assert!(worst > 0.0 && worst <= radius, "{worst} > {radius}");
        }
        let report =
            verify(&team, &exec, &[None, None], &VerifySettings::default()).expect("checks");
        assert!(report.passed(), "{:?}", report.failures);
    }
}
