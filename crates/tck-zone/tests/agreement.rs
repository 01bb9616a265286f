//! The point of the crate: Marmot's planner (integer clock ticks on explicit
//! products, `planning::solve`) and this zone-graph checker, run on the
//! TChecker exports of the same random two-agent problems
//! (`planning::tck_exports`), give the same emptiness verdicts:
//! * the local Büchi WTS of agent `i` (Def. 5.5) is empty ⇔ `local-i.tck` is;
//! * the problem is unsatisfiable ⇔ `global.tck` (Defs. 5.7, 5.9) is empty.
//!
//! The planner stops at the first agent whose local product is empty, so
//! the agents after it are not compared. The problems come from the
//! generator of `mitl`'s own planner tests (`crates/mitl/tests/common`).
//!
//! The exports broke two of TChecker's rules until `f99c5ed` (edges before
//! the locations they join; `||` in team letters; see `docs/tck-zone.md`);
//! `exports_follow_tcheckers_rules` checks them as they are.

#[path = "../../planning/tests/common/mod.rs"]
mod common;

use std::cell::RefCell;

use common::problems::{arb_problem, example_5_1, half};
use mitl::tba::Limits;
use mitl::{parse, Semantics, Wts};
use planning::{solve, tck_exports, Agent, Emptiness, Options, Outcome, PlanError, Problem};
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use tck_zone::{check, CheckError, Verdict};

/// What one comparison found.
#[derive(Default, Debug)]
struct Tally {
    problems: usize,
    satisfiable: usize,
    agent_empty: usize,
    team_empty: usize,
    local_files: usize,
    global_files: usize,
    skipped_planner: usize,
    skipped_checker: usize,
}

fn verdict(text: &str, labels: &[String], max_states: usize) -> Result<Verdict, CheckError> {
    check(text, labels, max_states).map(|r| r.verdict)
}

/// Compares the planner and the checker on one problem; `Err` on a disagreement.
fn compare(problem: &Problem, max_states: usize, tally: &mut Tally) -> Result<(), String> {
    let limits = Limits {
        max_untils: 4,
        max_atoms: 4,
        max_locations: 400,
        max_edges: 8_000,
    };
    let options = Options {
        max_states,
        limits,
        ..Options::default()
    };
    let outcome = match solve(problem, &options, &mut ()) {
        Err(PlanError::TooManyStates { .. } | PlanError::Translate { .. }) => {
            tally.skipped_planner += 1;
            return Ok(());
        }
        other => other.map_err(|e| format!("planner: {e}"))?,
    };
    let exports = tck_exports(problem, &options).map_err(|e| format!("export: {e}"))?;
    let (global, locals) = exports.split_last().ok_or("no exports")?;
    // Which local verdicts the planner decided, and its global one.
    let (decided, expect_local, global_empty) = match &outcome {
        Outcome::Satisfiable(..) => (locals.len(), None, false),
        Outcome::Unsatisfiable(Emptiness::Agent { index, .. }, _) => {
            (index + 1, Some(*index), true)
        }
        Outcome::Unsatisfiable(Emptiness::Team, _) => (locals.len(), None, true),
    };
    let mut local_verdicts = Vec::new();
    for e in &locals[..decided] {
        match verdict(&e.text, &e.labels, max_states) {
            Err(CheckError::TooManyStates(_)) => {
                tally.skipped_checker += 1;
                return Ok(());
            }
            other => local_verdicts.push(other.map_err(|err| format!("{}: {err}", e.name))?),
        }
    }
    let global_verdict = match verdict(&global.text, &global.labels, max_states) {
        Err(CheckError::TooManyStates(_)) => {
            tally.skipped_checker += 1;
            return Ok(());
        }
        other => other.map_err(|err| format!("{}: {err}", global.name))?,
    };
    tally.problems += 1;
    tally.local_files += decided;
    tally.global_files += 1;
    match &outcome {
        Outcome::Satisfiable(..) => tally.satisfiable += 1,
        Outcome::Unsatisfiable(Emptiness::Agent { .. }, _) => tally.agent_empty += 1,
        Outcome::Unsatisfiable(Emptiness::Team, _) => tally.team_empty += 1,
    }
    for (i, v) in local_verdicts.iter().enumerate() {
        let planner_empty = expect_local == Some(i);
        if (*v == Verdict::Empty) != planner_empty {
            return Err(format!(
                "local product of agent {i}: planner says empty = {planner_empty}, checker says {v:?}\n{}",
                locals[i].text
            ));
        }
    }
    if (global_verdict == Verdict::Empty) != global_empty {
        return Err(format!(
            "global product: planner says {outcome:?}, checker says {global_verdict:?}\n{}",
            global.text
        ));
    }
    Ok(())
}

fn agreement(cases: u32, max_states: usize) -> Tally {
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let tally = RefCell::new(Tally::default());
    let result = runner.run(&arb_problem(), |problem| {
        compare(&problem, max_states, &mut tally.borrow_mut()).map_err(TestCaseError::fail)
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let tally = tally.into_inner();
    eprintln!("{tally:?}");
    tally
}

/// A problem whose team letter needs a disjunction: `p1` holds in two states of agent 1.
fn two_holders() -> Problem {
    let wts = |a: &str| {
        let s = |n: &str, l: &[&str]| (n.to_string(), l.iter().map(|x| x.to_string()).collect());
        Wts::new(
            vec![s("s0", &[a]), s("s1", &[a]), s("s2", &[])],
            &["s0".to_string()],
            ["s0", "s1", "s2"]
                .iter()
                .zip(["s1", "s2", "s0"])
                .map(|(x, y)| (x.to_string(), None, y.to_string(), half(2)))
                .collect(),
        )
        .expect("valid")
    };
    let agent = |name: &str, a: &str| Agent {
        name: name.into(),
        wts: wts(a),
        formula: parse(&format!("G F {a}")).expect("formula"),
        propositions: [a.to_string()].into(),
    };
    Problem {
        agents: vec![agent("a1", "p1"), agent("a2", "p2")],
        team: Some(parse("G F (p1 && p2)").expect("team")),
        semantics: Semantics::Weak,
    }
}

#[test]
fn exports_agree_on_a_team_letter_with_two_holders() {
    let mut tally = Tally::default();
    compare(&two_holders(), 20_000, &mut tally).expect("agree");
    assert_eq!((tally.problems, tally.satisfiable), (1, 1), "{tally:?}");
}

/// The exports parse by TChecker's rules (before `f99c5ed` they did not:
/// edges before their locations, `||`; see `docs/tck-zone.md`).
#[test]
fn exports_follow_tcheckers_rules() {
    for e in tck_exports(&two_holders(), &Options::default()).expect("exports") {
        match check(&e.text, &e.labels, 100_000) {
            Err(CheckError::Parse(err)) => panic!("{}: {err}", e.name),
            other => assert!(other.is_ok(), "{other:?}"),
        }
    }
}

#[test]
fn the_checker_agrees_with_the_planner_on_random_problems() {
    let tally = agreement(30, 10_000);
    assert!(tally.problems >= 15, "too few problems compared: {tally:?}");
}

#[test]
#[ignore = "long run: cargo test -p tck-zone --release --test agreement -- --ignored"]
fn the_checker_agrees_with_the_planner_on_random_problems_long() {
    let tally = agreement(2_000, 200_000);
    assert!(tally.problems >= 1_500, "{tally:?}");
}

/// Example 5.1 with its timed team task `G F[0,5] (green && red)` (the
/// scenario `ex5.1-timed-plan.toml`): satisfiable (the planner finds the
/// example's runs), and every export non-empty.
#[test]
fn example_5_1_timed_team_task() {
    let problem = example_5_1(
        "G (red -> G[0,2] !red)",
        Some("G F[0,5] (green && red)"),
        Semantics::Strict,
    );
    let mut tally = Tally::default();
    compare(&problem, 5_000_000, &mut tally).expect("agree");
    eprintln!("{tally:?}");
    assert_eq!((tally.problems, tally.satisfiable), (1, 1), "{tally:?}");
}
