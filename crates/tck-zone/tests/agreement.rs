//! The point of the crate: Marmot's planner (integer clock ticks on explicit
//! products, `planning::solve`) and this zone-graph checker, run on the
//! TChecker exports of the same random two-agent problems, half of them
//! with a team task and half without (`planning::tck_exports`), give the
//! same emptiness verdicts on **every** export:
//! * the local Büchi WTS of agent `i` (Def. 5.5) is empty ⇔ `local-i.tck` is,
//!   for every agent (the planner's verdict on agent `i`'s local product is
//!   that of agent `i` alone without a team task, consistent with the first
//!   empty agent that `solve` names);
//! * the problem is unsatisfiable ⇔ `global.tck` (Defs. 5.7, 5.9) is empty;
//! * and every label named by each file's check command (the labels of
//!   `summary.json`'s `tck` commands) is declared by a location of the file.
//!
//! The problems come from the generator of the planner's own tests
//! (`crates/planning/tests/common/problems.rs`).
//!
//! The exports broke two of TChecker's rules until `f99c5ed` (edges before
//! the locations they join; `||` in team letters; see `docs/tck-zone.md`);
//! `exports_follow_tcheckers_rules` checks them as they are. Two more bugs
//! (a global export without a team task was always empty; an acceptance
//! set marked by no edge left its label undeclared) are checked by
//! `a_global_export_without_a_team_task_is_not_empty` and
//! `every_label_of_the_check_command_is_declared`.

#[path = "../../planning/tests/common/mod.rs"]
mod common;

use std::cell::RefCell;
use std::collections::BTreeSet;

use common::problems::{arb_problem_with_team, example_5_1, half, wts};
use mitl::tba::Limits;
use mitl::{Semantics, Wts};
use planning::{
    solve, tck_exports, Agent, Emptiness, Options, Outcome, PlanError, Problem, TckExport,
};
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use tck_zone::{check, parse, CheckError, Verdict};

/// What one comparison found.
#[derive(Default, Debug)]
struct Tally {
    problems: usize,
    with_team: usize,
    without_team: usize,
    satisfiable: usize,
    agent_empty: usize,
    team_empty: usize,
    local_files: usize,
    local_empty: usize,
    global_files: usize,
    skipped_planner: usize,
    skipped_checker: usize,
}

fn verdict(text: &str, labels: &[String], max_states: usize) -> Result<Verdict, CheckError> {
    check(text, labels, max_states).map(|r| r.verdict)
}

/// The labels that the check command in `text`'s header names
/// (`# check: tck-liveness -a couvscc -l L1,L2,... FILE`).
fn command_labels(text: &str) -> Option<Vec<String>> {
    let rest = text
        .lines()
        .find_map(|l| l.strip_prefix("# check: tck-liveness -a couvscc -l "))?;
    let list = rest.split_whitespace().next()?;
    Some(list.split(',').map(String::from).collect())
}

/// `Err` unless the header's check command names exactly `e.labels` (what
/// `summary.json`'s `tck` commands name) and some location of the file
/// declares each of them: TChecker refuses a label it does not know
/// ("Unknown label"), where `tck-zone` would just answer `empty`.
fn labels_declared(e: &TckExport) -> Result<(), String> {
    let named = command_labels(&e.text).ok_or_else(|| format!("{}: no check command", e.name))?;
    if named != e.labels {
        return Err(format!(
            "{}: the header names {named:?}, the export {:?}",
            e.name, e.labels
        ));
    }
    let system = parse(&e.text).map_err(|err| format!("{}: {err}", e.name))?;
    let declared: BTreeSet<&str> = system
        .processes
        .iter()
        .flat_map(|p| &p.locations)
        .flat_map(|l| &l.labels)
        .map(String::as_str)
        .collect();
    match named.iter().find(|l| !declared.contains(l.as_str())) {
        Some(l) => Err(format!(
            "{}: the check command names `{l}`, which no location declares (TChecker: Unknown label)\n{}",
            e.name, e.text
        )),
        None => Ok(()),
    }
}

fn options(max_states: usize) -> Options {
    let limits = Limits {
        max_untils: 4,
        max_atoms: 4,
        max_locations: 400,
        max_edges: 8_000,
    };
    Options {
        max_states,
        limits,
        ..Options::default()
    }
}

/// Whether the planner finds agent `i`'s local Büchi WTS (Def. 5.5) empty:
/// the agent alone, without a team task, is then unsatisfiable (and
/// otherwise satisfiable). `None` beyond the planner's limits.
fn planner_local_empty(
    problem: &Problem,
    i: usize,
    options: &Options,
) -> Result<Option<bool>, String> {
    let alone = Problem {
        agents: vec![problem.agents[i].clone()],
        team: None,
        semantics: problem.semantics,
    };
    match solve(&alone, options, &mut ()) {
        Err(PlanError::TooManyStates { .. } | PlanError::Translate { .. }) => Ok(None),
        Ok(Outcome::Satisfiable(..)) => Ok(Some(false)),
        Ok(Outcome::Unsatisfiable(Emptiness::Agent { index: 0, .. }, _)) => Ok(Some(true)),
        other => Err(format!("agent {i} alone: {other:?}")),
    }
}

/// Compares the planner and the checker on one problem, on every export
/// (each local product and the global one), and checks that every export
/// declares the labels of its check command; `Err` on a disagreement.
fn compare(problem: &Problem, max_states: usize, tally: &mut Tally) -> Result<(), String> {
    let options = options(max_states);
    let outcome = match solve(problem, &options, &mut ()) {
        Err(PlanError::TooManyStates { .. } | PlanError::Translate { .. }) => {
            tally.skipped_planner += 1;
            return Ok(());
        }
        other => other.map_err(|e| format!("planner: {e}"))?,
    };
    let exports = tck_exports(problem, &options).map_err(|e| format!("export: {e}"))?;
    for e in &exports {
        labels_declared(e)?;
    }
    let (global, locals) = exports.split_last().ok_or("no exports")?;
    if locals.len() != problem.agents.len() {
        return Err(format!(
            "{} local exports for {} agents",
            locals.len(),
            problem.agents.len()
        ));
    }
    // The planner's verdict on every local product, and its global one.
    let mut planner_local = Vec::new();
    for i in 0..problem.agents.len() {
        match planner_local_empty(problem, i, &options)? {
            Some(empty) => planner_local.push(empty),
            None => {
                tally.skipped_planner += 1;
                return Ok(());
            }
        }
    }
    let first_empty = planner_local.iter().position(|&e| e);
    match (&outcome, first_empty) {
        (Outcome::Unsatisfiable(Emptiness::Agent { index, .. }, _), Some(i)) if *index == i => {}
        (Outcome::Satisfiable(..) | Outcome::Unsatisfiable(Emptiness::Team, _), None) => {}
        _ => {
            return Err(format!(
                "planner: {outcome:?}, but the agents alone give empty local products {planner_local:?}"
            ))
        }
    }
    let global_empty = !matches!(outcome, Outcome::Satisfiable(..));
    let mut checked = Vec::new();
    for e in exports.iter() {
        match verdict(&e.text, &e.labels, max_states) {
            Err(CheckError::TooManyStates(_)) => {
                tally.skipped_checker += 1;
                return Ok(());
            }
            other => checked.push(other.map_err(|err| format!("{}: {err}", e.name))?),
        }
    }
    let (global_verdict, local_verdicts) = checked.split_last().expect("one per export");
    tally.problems += 1;
    if problem.team.is_some() {
        tally.with_team += 1;
    } else {
        tally.without_team += 1;
    }
    tally.local_files += locals.len();
    tally.local_empty += planner_local.iter().filter(|&&e| e).count();
    tally.global_files += 1;
    match &outcome {
        Outcome::Satisfiable(..) => tally.satisfiable += 1,
        Outcome::Unsatisfiable(Emptiness::Agent { .. }, _) => tally.agent_empty += 1,
        Outcome::Unsatisfiable(Emptiness::Team, _) => tally.team_empty += 1,
    }
    for (i, v) in local_verdicts.iter().enumerate() {
        if (*v == Verdict::Empty) != planner_local[i] {
            return Err(format!(
                "local product of agent {i}: planner says empty = {}, checker says {v:?}\n{}",
                planner_local[i], locals[i].text
            ));
        }
    }
    if (*global_verdict == Verdict::Empty) != global_empty {
        return Err(format!(
            "global product (team task: {}): planner says {outcome:?}, checker says {global_verdict:?}\n{}",
            problem.team.is_some(),
            global.text
        ));
    }
    Ok(())
}

/// `cases` random problems with a team task and `cases` without.
fn agreement(cases: u32, max_states: usize) -> Tally {
    let tally = RefCell::new(Tally::default());
    for with_team in [true, false] {
        let mut runner = TestRunner::new(Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        });
        let result = runner.run(&arb_problem_with_team(with_team), |problem| {
            compare(&problem, max_states, &mut tally.borrow_mut()).map_err(TestCaseError::fail)
        });
        if let Err(e) = result {
            panic!("{e}");
        }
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
        formula: mitl::parse(&format!("G F {a}")).expect("formula"),
        propositions: [a.to_string()].into(),
    };
    Problem {
        agents: vec![agent("a1", "p1"), agent("a2", "p2")],
        team: Some(mitl::parse("G F (p1 && p2)").expect("team")),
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

/// Random problems, half of them without a team task; every export decided.
#[test]
fn the_checker_agrees_with_the_planner_on_random_problems() {
    let tally = agreement(20, 10_000);
    assert!(
        tally.with_team >= 10,
        "too few problems with a team task: {tally:?}"
    );
    assert!(
        tally.without_team >= 10,
        "too few problems without a team task: {tally:?}"
    );
}

#[test]
#[ignore = "long run: cargo test -p tck-zone --release --test agreement -- --ignored"]
fn the_checker_agrees_with_the_planner_on_random_problems_long() {
    let tally = agreement(1_000, 200_000);
    assert!(
        tally.with_team >= 900 && tally.without_team >= 900,
        "{tally:?}"
    );
}

/// Without a team task the global product is the agents' asynchronous
/// product: Example 5.1 without `G F[0,5] (green && red)` is satisfiable, and
/// so must `global.tck` be (it was empty: agents that arrived waited for a
/// team process that did not exist).
#[test]
fn a_global_export_without_a_team_task_is_not_empty() {
    for problem in [
        example_5_1("G (red -> G[0,2] !red)", None, Semantics::Strict),
        Problem {
            team: None,
            ..two_holders()
        },
    ] {
        let mut tally = Tally::default();
        compare(&problem, 1_000_000, &mut tally).expect("agree");
        assert_eq!((tally.problems, tally.satisfiable), (1, 1), "{tally:?}");
    }
}

/// Automata without accepting locations or with acceptance sets that no
/// edge marks, for an agent and for the team: every label of each check
/// command is still declared, and the verdicts agree.
#[test]
fn every_label_of_the_check_command_is_declared() {
    let never = [
        "F[0,1] p && G !p",
        "p && !p",
        "G F p && F G !p",
        "F (p && !p)",
    ];
    let agent = |name: &str, f: &str, p: &str| Agent {
        name: name.into(),
        wts: wts(
            &[("s0", &[p]), ("s1", &[])],
            &[("s0", "s1", "1"), ("s1", "s0", "1")],
        ),
        formula: mitl::parse(&f.replace('p', p)).expect("formula"),
        propositions: [p.to_string()].into(),
    };
    for f in never {
        for (agents, team) in [
            (vec![agent("a1", f, "p")], None),
            (vec![agent("a1", "G F p", "p")], Some(f)),
            (
                vec![agent("a1", "G F p", "p"), agent("a2", f, "q")],
                Some("G F p"),
            ),
        ] {
            let problem = Problem {
                agents,
                team: team.map(|t| mitl::parse(t).expect("team")),
                semantics: Semantics::Weak,
            };
            for e in tck_exports(&problem, &Options::default()).expect("exports") {
                labels_declared(&e).unwrap_or_else(|err| panic!("{f}: {err}"));
            }
            let mut tally = Tally::default();
            compare(&problem, 100_000, &mut tally).unwrap_or_else(|err| panic!("{f}: {err}"));
            assert_eq!(tally.problems, 1, "{f}: {tally:?}");
        }
    }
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
