//! `plan::optimal_run` on labelled systems explored on the fly, against
//! independent references: a brute-force enumeration of lasso runs checked
//! by the monitor, and `plan::solve` on the same system given as a WTS.

use std::collections::BTreeSet;

use mitl::{check, parse, translate, Formula, Letter, Semantics, Time, TimedWord, Verdict, Wts};
use planning::{
    optimal_run, solve, Agent, Budget, LabelledSystem, Options, Outcome, Problem, SystemRunError,
    TickScale,
};

fn t(s: &str) -> Time {
    s.parse().expect("time")
}

/// A walker on the positions 0..=4, starting at 1: it moves one position
/// (0.5 time units) or stays (1 time unit); `goal` holds at 0, `far` at 4.
/// Never listed: states are produced on demand.
struct Walker;

impl Walker {
    fn moves(pos: i64) -> Vec<(i64, Time)> {
        [(pos - 1, t("0.5")), (pos, t("1")), (pos + 1, t("0.5"))]
            .into_iter()
            .filter(|(p, _)| (0..=4).contains(p))
            .collect()
    }

    fn label(pos: i64) -> BTreeSet<String> {
        match pos {
            0 => BTreeSet::from(["goal".to_string()]),
            4 => BTreeSet::from(["far".to_string()]),
            _ => BTreeSet::new(),
        }
    }
}

impl LabelledSystem for Walker {
    type State = i64;

    fn initial(&mut self) -> Vec<i64> {
        vec![1]
    }

    fn label(&mut self, state: &i64) -> BTreeSet<String> {
        Walker::label(*state)
    }

    fn successors(&mut self, state: &i64, scale: TickScale) -> Vec<(i64, u64)> {
        Walker::moves(*state)
            .into_iter()
            .map(|(p, d)| (p, scale.ticks(&d).expect("whole") as u64))
            .collect()
    }
}

/// Half-unit ticks, the walker's scale.
fn halves() -> TickScale {
    TickScale::new(2).expect("positive")
}

/// A budget of `max_states` states (and the default bytes).
fn limit(max_states: usize) -> Budget {
    Budget {
        max_states,
        ..Budget::default()
    }
}

/// The timed word of the walker's lasso `states[..split]`, `states[split..]`
/// (closed by a move from the last state back to `states[split]`), with its
/// cost prefix + cycle duration; `None` if it is not a run.
fn walk_word(states: &[i64], split: usize) -> Option<(TimedWord, Time)> {
    let duration = |a: i64, b: i64| {
        Walker::moves(a)
            .into_iter()
            .find(|&(p, _)| p == b)
            .map(|(_, d)| d)
    };
    let mut now = Time::ZERO;
    let mut letters = Vec::new();
    for (k, &s) in states.iter().enumerate() {
        letters.push(Letter {
            props: Walker::label(s),
            time: now,
        });
        let next = states.get(k + 1).copied().unwrap_or(states[split]);
        now = now.checked_add(&duration(s, next)?)?;
    }
    let start = letters[split].time;
    let cycle = letters.split_off(split);
    let word = TimedWord::lasso(letters, cycle, now.checked_sub(&start)?).ok()?;
    Some((word, now))
}

/// The least cost of a walker lasso with at most `bound` states whose word
/// satisfies `formula`, by enumeration.
fn brute_force(formula: &str, semantics: Semantics, bound: usize) -> Option<Time> {
    let f = parse(formula).expect("formula");
    let mut best: Option<Time> = None;
    let mut paths: Vec<Vec<i64>> = vec![vec![1]];
    for _ in 0..bound {
        let mut next = Vec::new();
        for path in &paths {
            for split in 0..path.len() {
                if let Some((word, cost)) = walk_word(path, split) {
                    let better = best.is_none_or(|b| cost < b);
                    if better && check(&f, &word, semantics) == Ok(Verdict::Satisfied) {
                        best = Some(cost);
                    }
                }
            }
            let last = *path.last().expect("nonempty");
            for (p, _) in Walker::moves(last) {
                let mut longer = path.clone();
                longer.push(p);
                next.push(longer);
            }
        }
        paths = next;
    }
    best
}

/// The walker listed as a WTS (states `w0..w4`, initial `w1`).
fn walker_wts() -> Wts {
    let states = (0..=4)
        .map(|p| (format!("w{p}"), Walker::label(p)))
        .collect();
    let transitions = (0..=4)
        .flat_map(|p| {
            Walker::moves(p)
                .into_iter()
                .map(move |(q, d)| (format!("w{p}"), None, format!("w{q}"), d))
        })
        .collect();
    Wts::new(states, &["w1".to_string()], transitions).expect("WTS")
}

/// The cost `solve` finds for the walker listed as a WTS, if any.
fn solved(formula: &Formula, semantics: Semantics) -> Option<Time> {
    let problem = Problem {
        agents: vec![Agent {
            name: "walker".into(),
            wts: walker_wts(),
            formula: formula.clone(),
            propositions: ["goal", "far"].map(String::from).into(),
        }],
        team: None,
        semantics,
    };
    match solve(&problem, &Options::default(), &mut ()).expect("plans") {
        Outcome::Satisfiable(plan, _) => plan.prefix.checked_add(&plan.cycle),
        Outcome::Unsatisfiable(..) => None,
    }
}

/// Recurrence (`G F`, with and without a bound), untils and their
/// negations on the walker explored on the fly: the run is a run of the
/// walker, its word is the one recomputed here and the monitor accepts it;
/// a run exists iff `solve` finds one for the walker listed as a WTS, and
/// iff the enumeration of lassos of at most 8 states finds one (when the
/// run is that short), and then it costs at least the enumeration's
/// cheapest. (The optimum is over lassos of the product,
/// Def. 5.5, whose cycle must also repeat the automaton's location and
/// clocks: the enumeration's cheapest lasso of the system can be cheaper,
/// e.g. 4 against 5 for `G F[0,4] goal && G F[0,4] far`, and `solve`'s
/// second reduction, of the global product, can close a cycle earlier:
/// 4.5 there.)
#[test]
fn optimal_runs_of_an_on_the_fly_system_agree_with_solve_and_the_monitor() {
    let cases = [
        ("G F goal", Semantics::Weak),
        ("G F[0,3] goal", Semantics::Weak),
        ("G F goal && G F far", Semantics::Weak),
        ("G F[0,4] goal && G F[0,4] far", Semantics::Weak),
        ("G F[0,3] goal && G F[0,3] far", Semantics::Weak),
        ("!goal U[2,3] far", Semantics::Weak),
        ("G (goal -> F[1,1.5] !goal)", Semantics::Strict),
        ("F[0,1] far", Semantics::Weak),
    ];
    let bound = 8;
    for (text, semantics) in cases {
        let formula = parse(text).expect("formula");
        let tba = translate(&formula, semantics).expect("translates");
        let plan = optimal_run(&mut Walker, &tba, halves(), limit(100_000)).expect("small");
        let reference = brute_force(text, semantics, bound);
        let Some(run) = plan.run else {
            assert_eq!(reference, None, "{text}: the enumeration found a run");
            assert_eq!(solved(&formula, semantics), None, "{text}");
            continue;
        };
        assert_eq!(run.states[0], 1);
        let (word, cost) = walk_word(&run.states, run.cycle_start).expect("a run of the walker");
        assert_eq!(word, run.word, "{text}");
        assert_eq!(
            check(&formula, &run.word, semantics),
            Ok(Verdict::Satisfied),
            "{text}"
        );
        assert_eq!(
            Some(cost),
            Time::from_ticks(run.prefix_ticks + run.cycle_ticks, 2)
        );
        assert!(
            solved(&formula, semantics).is_some(),
            "{text}: solve finds none"
        );
        if run.states.len() <= bound {
            let reference = reference.unwrap_or_else(|| panic!("{text}: enumeration found none"));
            assert!(reference <= cost, "{text}");
        }
        assert!(
            plan.product.states >= plan.product.live && plan.product.live >= plan.product.reduced
        );
    }
}

/// A WTS is a labelled system: one agent planned by `solve` (β = 1, no
/// team) and by `optimal_run` has the same optimal cost here (see above
/// why it can differ), and the word is accepted.
#[test]
fn a_wts_is_planned_as_by_solve() {
    let states = vec![
        ("p1".to_string(), BTreeSet::from(["green".to_string()])),
        ("p2".to_string(), BTreeSet::new()),
        ("p3".to_string(), BTreeSet::new()),
    ];
    let edge = |a: &str, b: &str, w: &str| (a.to_string(), None, b.to_string(), t(w));
    let wts = Wts::new(
        states,
        &["p1".to_string()],
        vec![
            edge("p1", "p2", "1"),
            edge("p2", "p3", "1.5"),
            edge("p3", "p2", "0.5"),
            edge("p2", "p1", "2"),
        ],
    )
    .expect("WTS");
    for formula in [
        "G F[0,10] green",
        "F[2,3] !green && G F green",
        "G F[0,2] green",
    ] {
        let f = parse(formula).expect("formula");
        let problem = Problem {
            agents: vec![Agent {
                name: "a".into(),
                wts: wts.clone(),
                formula: f.clone(),
                propositions: BTreeSet::from(["green".to_string()]),
            }],
            team: None,
            semantics: Semantics::Weak,
        };
        let solved = solve(&problem, &Options::default(), &mut ()).expect("plans");
        let tba = translate(&f, Semantics::Weak).expect("translates");
        let plan = optimal_run(&mut &wts, &tba, halves(), limit(100_000)).expect("small");
        match (solved, plan.run) {
            (Outcome::Satisfiable(p, _), Some(run)) => {
                let cost = halves().time(run.prefix_ticks + run.cycle_ticks);
                assert_eq!(Some(cost), p.prefix.checked_add(&p.cycle), "{formula}");
                assert_eq!(
                    check(&f, &run.word, Semantics::Weak),
                    Ok(Verdict::Satisfied)
                );
            }
            (Outcome::Unsatisfiable(..), None) => {}
            (s, r) => panic!("{formula}: solve says {s:?}, optimal_run {r:?}"),
        }
    }
}

/// A scale that misses a constant of the automaton, and a state limit
/// below the product's size, are typed errors.
#[test]
fn a_coarse_scale_and_the_state_limit_are_errors() {
    let tba = translate(&parse("G F[0,0.25] goal").expect("f"), Semantics::Weak).expect("tba");
    assert!(matches!(
        optimal_run(&mut Walker, &tba, halves(), limit(100_000)),
        Err(SystemRunError::Scale { scale, .. }) if scale == halves()
    ));
    let tba = translate(&parse("G F goal && G F far").expect("f"), Semantics::Weak).expect("tba");
    assert_eq!(
        optimal_run(&mut Walker, &tba, halves(), limit(3)),
        Err(SystemRunError::TooManyStates {
            what: "local Büchi WTS",
            limit: 3
        })
    );
}
