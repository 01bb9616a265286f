//! Property: for random small tables, labels and formulas, every plan the
//! synthesis calls satisfying is a run of the table (each step one of its
//! durations, or the dwell on a RoI it stays in) and its word is
//! satisfied by the monitor, an implementation independent of the
//! planner's automaton; an unsatisfiable verdict is never an error.

use std::collections::BTreeSet;

use control::nmpc::{Bounds, Horizon, SolverSettings};
use dynamics::models::Omnidirectional;
use mitl::{Formula, Interval, Monitor, Semantics, Time, Upper, Verdict};
use nalgebra::DMatrix;
use navigation::synthesis::{synthesize, PlanStatus, SynthesisSettings};
use navigation::{
    ClassId, Entry, Failure, NavError, Robot, RobotClass, Roi, Team, TransitionTable, Workspace,
};
use proptest::prelude::*;

const Z: usize = 4;

fn team(labels: Vec<BTreeSet<String>>, formula: Formula) -> Team<Omnidirectional> {
    let rois = (0..Z)
        .map(|z| Roi {
            name: format!("R{}", z + 1),
            centre: vec![-3.0 + 2.0 * z as f64, 0.0],
            radius: 0.6,
            unsafe_region: false,
        })
        .collect();
    let ws = Workspace::new(vec![-4.0, -1.0], vec![4.0, 1.0], rois).expect("workspace");
    let class = RobotClass {
        name: "c".into(),
        model: Omnidirectional { body_frame: false },
        position: vec![0, 1],
        radius: 0.4,
        rest: vec![0.0; 3],
        horizon: Horizon {
            steps: 2,
            step: 0.5,
            substeps: 1,
        },
        q: DMatrix::identity(3, 3),
        r: DMatrix::identity(3, 3),
        p: DMatrix::identity(3, 3),
        input_bounds: Bounds::symmetric(3, 1.0),
        state_bounds: None,
        solver: SolverSettings::default(),
    };
    let robot = Robot {
        name: "r".into(),
        class: ClassId(0),
        initial: vec![-3.0, 0.0, 0.0],
        sensing: 2.0,
        labels,
        formula,
    };
    Team::new(ws, vec![class], vec![robot]).expect("team")
}

fn interval() -> impl Strategy<Value = Interval> {
    (0u64..6, 1u64..8, any::<bool>()).prop_map(|(a, len, unbounded)| {
        let upper = if unbounded {
            Upper::Infinite
        } else {
            Upper::Finite {
                bound: Time::from_integer(a + len),
                closed: true,
            }
        };
        Interval::new(Time::from_integer(a), true, upper).expect("interval")
    })
}

fn formula() -> impl Strategy<Value = Formula> {
    let atom = prop_oneof![Just(Formula::atom("p")), Just(Formula::atom("q"))];
    atom.prop_recursive(3, 8, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::and(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::or(a, b)),
            (interval(), inner.clone()).prop_map(|(i, a)| Formula::eventually(i, a)),
            (interval(), inner.clone()).prop_map(|(i, a)| Formula::always(i, a)),
            (interval(), inner.clone(), inner).prop_map(|(i, a, b)| Formula::until(i, a, b)),
        ]
    })
}

fn table(reached: Vec<Option<u64>>) -> TransitionTable {
    let mut k = 0;
    let entries = (0..Z)
        .map(|s| {
            (0..Z)
                .map(|d| {
                    if s == d {
                        return None;
                    }
                    let e = match reached[k] {
                        Some(periods) => Entry::Reached { periods },
                        None => Entry::Unreachable(Failure::TimeLimit {
                            periods: 100,
                            shortfall: 1.0,
                        }),
                    };
                    k += 1;
                    Some(e)
                })
                .collect()
        })
        .collect();
    TransitionTable {
        class: ClassId(0),
        h: Time::from_fraction(1, 2).expect("h"),
        entries,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn satisfying_plans_satisfy(
        reached in proptest::collection::vec(proptest::option::weighted(0.6, 1u64..9), Z * (Z - 1)),
        labels in proptest::collection::vec((any::<bool>(), any::<bool>()), Z),
        phi in formula(),
        dwell in proptest::option::of(1u64..4),
        semantics in prop_oneof![Just(Semantics::Weak), Just(Semantics::Strict)],
    ) {
        let labels: Vec<BTreeSet<String>> = labels
            .into_iter()
            .map(|(p, q)| {
                let mut l = BTreeSet::new();
                if p { l.insert("p".to_string()); }
                if q { l.insert("q".to_string()); }
                l
            })
            .collect();
        let team = team(labels.clone(), phi.clone());
        let table = table(reached);
        let settings = SynthesisSettings {
            semantics,
            dwell: dwell.map(Time::from_integer),
            max_states: 50_000,
            threads: 1,
            ..SynthesisSettings::default()
        };
        let plans = match synthesize(&team, std::slice::from_ref(&table), &settings) {
            Ok(plans) => plans,
            Err(NavError::Plan { .. } | NavError::Limit { .. }) => return Ok(()), // refused, not wrong
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        if let PlanStatus::Planned { route, word } = &plans[0].status {
            // Each step is a table duration or a dwell.
            for l in 1..route.visits.len() + 3 {
                let (a, ta) = route.visit(l - 1).expect("visit");
                let (b, tb) = route.visit(l).expect("visit");
                let step = tb.checked_sub(&ta).expect("increasing");
                let ok = if a == b {
                    dwell.map(Time::from_integer) == Some(step)
                } else {
                    table.time(a, b) == Some(step)
                };
                prop_assert!(ok, "step {l}: {a:?}@{ta} -> {b:?}@{tb}");
            }
            prop_assert_eq!(
                Monitor::new(&phi, semantics).check(word),
                Ok(Verdict::Satisfied),
                "{}", phi
            );
        }
    }
}
