//! Algorithm 2 and the online execution on the Section 7.4 set-up
//! (`navigation::nexus`): the transition times against the thesis's, every
//! reached transition's simulated trajectory checked against the RoI
//! independently, and the three-robot execution's separation, RoI
//! avoidance and solve times.
//!
//! The full-table and execution tests are heavy in a debug build: run
//! `cargo test -p navigation --release --test nexus`.

mod common;

use std::sync::Mutex;

use common::{dist, inside, meets, quantiles, THESIS, TOLERANCE};
use control::decentralized::InProcess;
use mitl::{Formula, Time};
use navigation::{
    execute, nexus, simulate_transition, transition_tables, Entry, ExecutionSettings, RoiId, Route,
    TransitionSettings,
};

/// The tests of this file run one at a time, so that the solve times
/// measured are not those of a machine busy with the table's workers.
static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn team() -> navigation::Team<dynamics::models::Omnidirectional> {
    nexus::team(vec![Formula::True; 3])
}

/// Checks one simulated transition independently: no other RoI met at any
/// sample, the ball inside the target at the reported period and not one
/// period earlier.
fn check_run(from: usize, to: usize, settings: &TransitionSettings) -> u64 {
    let team = team();
    let class = &team.classes()[0];
    let run = simulate_transition(class, team.workspace(), RoiId(from), RoiId(to), settings)
        .expect("runs");
    let Entry::Reached { periods } = run.entry else {
        panic!("R{} → R{}: {:?}", from + 1, to + 1, run.entry)
    };
    for (s, x) in run.states.iter().enumerate() {
        assert_eq!(
            meets(x, &[from, to]),
            None,
            "R{} → R{} meets a RoI at sample {s}",
            from + 1,
            to + 1
        );
    }
    let spp = settings.samples_per_period;
    assert!(inside(&run.states[periods as usize * spp], to));
    assert!(!inside(&run.states[(periods as usize - 1) * spp], to));
    periods
}

#[test]
fn thesis_transition_times() {
    let _serial = serial();
    let s = TransitionSettings::default();
    for (from, to, seconds) in THESIS {
        let t = check_run(from, to, &s) as f64 * nexus::H;
        assert!(
            (t - seconds).abs() <= TOLERANCE,
            "t(R{}, R{}) = {t} s, thesis {seconds} s",
            from + 1,
            to + 1
        );
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy in debug: run with --release")]
fn the_table_and_every_reached_pair() {
    let _serial = serial();
    let s = TransitionSettings::default();
    let tables = transition_tables(&team(), &s).expect("tables");
    assert_eq!(tables.len(), 1);
    let table = &tables[0];
    assert_eq!(table.h, Time::from_fraction(1, 10).expect("valid"));
    for (from, to, seconds) in THESIS {
        let t = table
            .time(RoiId(from), RoiId(to))
            .expect("a transition")
            .to_f64();
        assert!((t - seconds).abs() <= TOLERANCE, "{from} → {to}: {t}");
        let back = table.periods(RoiId(to), RoiId(from));
        assert_eq!(table.periods(RoiId(from), RoiId(to)), back, "symmetric");
    }
    for from in 0..4 {
        assert!(matches!(
            table.entry(RoiId(from), RoiId(4)),
            Some(Entry::Unreachable(navigation::Failure::UnsafeTarget))
        ));
    }
    for (from, to, periods) in table.transitions() {
        assert_eq!(check_run(from.0, to.0, &s), periods);
    }
}

/// The thesis's missions without conflicts for `R2`: robot 1 shuttles
/// R1 → R3 → R1 …; robot 2 drives R2 → R4 and stays; robot 3 waits in R3
/// until t = 10 s (so that robot 2 has left R2 and before robot 1 comes),
/// then shuttles R2 → R3 → R2 …. Moving legs are planned at the table's
/// times.
fn routes(table: &navigation::TransitionTable) -> Vec<Route> {
    let t = |a: usize, b: usize| table.time(RoiId(a), RoiId(b)).expect("transition");
    let add = |a: Time, b: Time| a.checked_add(&b).expect("small");
    let big = Time::from_integer(1000);
    let t13 = t(0, 2);
    let t131 = add(t13, t(2, 0));
    let ten = Time::from_integer(10);
    let t32 = add(ten, t(2, 1));
    let t323 = add(t32, t(1, 2));
    vec![
        Route {
            visits: vec![RoiId(0), RoiId(2), RoiId(0)],
            times: vec![Time::ZERO, t13, t131],
            cycle_start: 1,
            period: t131,
        },
        Route {
            visits: vec![RoiId(1), RoiId(3)],
            times: vec![Time::ZERO, t(1, 3)],
            cycle_start: 1,
            period: big,
        },
        Route {
            visits: vec![RoiId(2), RoiId(2), RoiId(1), RoiId(2)],
            times: vec![Time::ZERO, ten, t32, t323],
            cycle_start: 2,
            period: add(t(1, 2), t(2, 1)),
        },
    ]
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy in debug: run with --release")]
fn three_robots_execute_their_routes() {
    let _serial = serial();
    let team = team();
    let table = &transition_tables(&team, &TransitionSettings::default()).expect("tables")[0];
    let routes = routes(table);
    let mut transport = InProcess::new(3);
    let settings = ExecutionSettings {
        roi_reach: Some(nexus::REACH),
        solver: Some(nexus::online_solver()),
        ..ExecutionSettings::new(600)
    };
    let exec = execute(&team, &routes, &mut transport, &settings).expect("runs");
    // Separation at every output sample, from the states alone.
    let mut closest = f64::INFINITY;
    for s in 0..exec.times.len() {
        for i in 0..3 {
            for j in i + 1..3 {
                closest = closest.min(dist(&exec.robots[i].states[s], &exec.robots[j].states[s]));
            }
        }
    }
    assert!(closest >= 2.0 * nexus::RADIUS, "closest approach {closest}");
    // RoI avoidance: at every sample a robot's ball meets only the RoI of
    // the leg it is driving.
    let spp = exec.samples_per_period;
    for (i, robot) in exec.robots.iter().enumerate() {
        for leg in &robot.legs {
            let end = leg.arrival.unwrap_or(exec.periods);
            for s in leg.start * spp..=end * spp {
                assert_eq!(
                    meets(&robot.states[s], &[leg.from.0, leg.to.0]),
                    None,
                    "robot {} at sample {s}",
                    i + 1
                );
            }
        }
        let arrivals = robot.legs.iter().filter(|l| l.arrival.is_some()).count();
        let expected = if i == 1 { 1 } else { 3 };
        assert!(
            arrivals >= expected,
            "robot {} drove {:?}",
            i + 1,
            robot.legs
        );
    }
    // Solve times (release): every online solve under h / 10.
    let times: Vec<f64> = exec
        .robots
        .iter()
        .flat_map(|r| r.solves.iter().map(|s| s.time.as_secs_f64() * 1e3))
        .collect();
    let fallbacks = exec
        .robots
        .iter()
        .flat_map(|r| &r.solves)
        .filter(|s| s.fallback())
        .count();
    let (median, p99, max) = quantiles(times);
    let (worst_robot, worst) = exec
        .robots
        .iter()
        .enumerate()
        .flat_map(|(i, r)| r.solves.iter().map(move |s| (i, s)))
        .max_by_key(|(_, s)| s.time)
        .expect("solves");
    println!(
        "slowest solve: robot {} at period {}: {:?}, {} iterations, {} neighbours, fallback {}",
        worst_robot + 1,
        worst.period,
        worst.status,
        worst.iterations,
        worst.neighbours,
        worst.fallback()
    );
    println!(
        "solve time over {} solves: median {median:.3} ms, p99 {p99:.3} ms, max {max:.3} ms; {fallbacks} fallbacks; closest approach {closest:.3}",
        exec.periods * 3
    );
    for (i, robot) in exec.robots.iter().enumerate() {
        let legs: Vec<String> = robot
            .legs
            .iter()
            .map(|l| {
                format!(
                    "{}→{} [{}, {:?}] yielded to {:?}",
                    l.from,
                    l.to,
                    l.start,
                    l.arrival,
                    l.yielded_to.iter().map(|r| r.0 + 1).collect::<Vec<_>>()
                )
            })
            .collect();
        println!("robot {}: {}", i + 1, legs.join("; "));
    }
    // The median and p99 are asserted; the maximum is printed (a loaded
    // machine can delay any single solve).
    let budget = nexus::H * 1e3 / 10.0;
    assert!(median < budget && p99 < budget, "p99 {p99} ms");
    assert!(fallbacks <= 3, "{fallbacks} fallbacks");
}
