//! The planner of Chapter 5 against independent references: Example 5.1,
//! and random two-agent problems compared with a brute-force enumeration of
//! individual lasso runs checked by the monitor.

mod common;

use common::problems::{agent, arb_problem, example_5_1, wts};
use mitl::collective::compose;
use mitl::tba::Limits;
use mitl::{check, Formula, Semantics, Step, Time, TimedWord, Verdict, Wts};
use planning::{solve, Emptiness, Options, Outcome, PlanError, Problem};
use proptest::prelude::*;
use proptest::test_runner::Config;

fn t(s: &str) -> Time {
    s.parse().expect("time")
}

fn satisfied(f: &Formula, w: &TimedWord) -> bool {
    satisfied_in(f, w, Semantics::Weak)
}

fn satisfied_in(f: &Formula, w: &TimedWord, semantics: Semantics) -> bool {
    check(f, w, semantics).expect("lasso") == Verdict::Satisfied
}

/// The thesis's phi2' holds on agent 2's run only in the strict semantics
/// (in the weak one, `G[0,2] !red` includes the red position itself). The
/// thesis's team task `G F[0,5] (green && red)` is planned by the scenario
/// `ex5.1-timed-plan.toml` (a product of about 2 million states: too slow for
/// a debug test); here the untimed version.
#[test]
fn example_5_1_team_task_is_planned_and_holds() {
    let problem = example_5_1(
        "G (red -> G[0,2] !red)",
        Some("G F (green && red)"),
        Semantics::Strict,
    );
    let outcome = solve(&problem, &Options::default(), &mut ()).expect("plans");
    let Outcome::Satisfiable(plan, stats) = outcome else {
        panic!("Example 5.1 with the team task is satisfiable: {outcome:?}");
    };
    for (a, (run, word)) in problem.agents.iter().zip(plan.runs.iter().zip(&plan.words)) {
        a.wts.check_run(run).expect("a run of the agent's WTS");
        assert!(
            satisfied_in(&a.formula, word, Semantics::Strict),
            "{}",
            a.name
        );
    }
    let collective = compose(&plan.words).expect("composes");
    assert!(satisfied_in(
        problem.team.as_ref().expect("team"),
        &collective,
        Semantics::Strict
    ));
    let weak = example_5_1("G (red -> G[0,2] !red)", None, Semantics::Weak);
    let outcome = solve(&weak, &Options::default(), &mut ()).expect("decides");
    assert!(
        matches!(
            outcome,
            Outcome::Unsatisfiable(Emptiness::Agent { index: 1, .. }, _)
        ),
        "{outcome:?}"
    );
    assert!(plan.cycle > Time::ZERO);
    assert!(stats.global_product.is_some_and(|g| g.states > 0));
}

#[test]
fn example_5_1_phi2_with_five_time_units_is_unsatisfiable_for_agent_2() {
    // Agent 2 can only shuttle p2 <-> p3, meeting red every 2.5 time units.
    let problem = example_5_1("G (red -> G[0,5] !red)", None, Semantics::Strict);
    match solve(&problem, &Options::default(), &mut ()).expect("decides") {
        Outcome::Unsatisfiable(Emptiness::Agent { name, .. }, stats) => {
            assert_eq!(name, "a2");
            assert!(stats.global_product.is_none(), "decided before the product");
        }
        other => panic!("expected agent a2's local product to be empty, got {other:?}"),
    }
}

#[test]
fn the_team_task_can_make_individually_satisfiable_tasks_unsatisfiable() {
    // Agent 2 reaches red at 2.5 at the earliest.
    let problem = example_5_1("G F red", Some("F[0,2] red"), Semantics::Weak);
    match solve(&problem, &Options::default(), &mut ()).expect("decides") {
        Outcome::Unsatisfiable(Emptiness::Team, _) => {}
        other => panic!("expected an empty global product, got {other:?}"),
    }
}

#[test]
fn beta_trades_prefix_for_cycle() {
    // From s0, a quick loop far away (prefix 10, cycle 1) or a slow loop at once (prefix 0, cycle 4).
    let w = wts(
        &[("s0", &["p"]), ("far", &["p"])],
        &[("s0", "s0", "4"), ("s0", "far", "10"), ("far", "far", "1")],
    );
    let problem = |beta: &str| {
        let p = Problem {
            agents: vec![agent("a", w.clone(), "G p", &["p"])],
            team: None,
            semantics: Semantics::Weak,
        };
        let options = Options {
            beta: t(beta),
            ..Options::default()
        };
        match solve(&p, &options, &mut ()).expect("plans") {
            Outcome::Satisfiable(plan, _) => (plan.prefix, plan.cycle),
            other => panic!("{other:?}"),
        }
    };
    assert_eq!(problem("1"), (t("0"), t("4")));
    assert_eq!(problem("5"), (t("10"), t("1")));
}

#[test]
fn ill_formed_problems_are_errors() {
    let mut p = example_5_1("G F red", None, Semantics::Weak);
    p.agents[1].propositions.insert("green".into());
    assert!(matches!(
        solve(&p, &Options::default(), &mut ()),
        Err(PlanError::SharedProposition { .. })
    ));
    let p = example_5_1("G F blue", None, Semantics::Weak);
    let e = solve(&p, &Options::default(), &mut ()).expect_err("unknown atom");
    assert_eq!(
        e.to_string(),
        "agent `a2`: the formula uses `blue`, which is not among its propositions (red)"
    );
    let p = example_5_1("G F red", None, Semantics::Weak);
    let e = solve(
        &p,
        &Options {
            max_states: 3,
            ..Options::default()
        },
        &mut (),
    )
    .expect_err("limit");
    assert!(
        matches!(e, PlanError::TooManyStates { limit: 3, .. }),
        "{e}"
    );
}

// ---- random problems against brute force ----

/// Every lasso run with a prefix of at most 2 and a cycle of 1 to 3 steps.
fn lasso_runs(w: &Wts) -> Vec<TimedWord> {
    let names: Vec<String> = (0..w.num_states()).map(|i| format!("s{i}")).collect();
    let mut seqs: Vec<Vec<String>> = vec![vec!["s0".into()]];
    let mut all = Vec::new();
    for _ in 0..5 {
        let mut next = Vec::new();
        for s in &seqs {
            for n in &names {
                let mut e = s.clone();
                e.push(n.clone());
                next.push(e);
            }
        }
        all.extend(seqs.iter().cloned());
        seqs = next;
    }
    all.extend(seqs);
    let mut out = Vec::new();
    for seq in all {
        for split in 0..seq.len().min(3) {
            if seq.len() - split > 3 {
                continue;
            }
            let steps: Vec<Step> = seq.iter().map(|s| Step::to(s.clone())).collect();
            if let Ok(run) = w.timed_run(&steps[..split], &steps[split..]) {
                out.push(run.word(w).expect("small"));
            }
        }
    }
    out
}

/// Whether some combination of small lasso runs solves the problem.
fn brute_force(p: &Problem) -> bool {
    let candidates: Vec<Vec<TimedWord>> = p
        .agents
        .iter()
        .map(|a| {
            lasso_runs(&a.wts)
                .into_iter()
                .filter(|w| satisfied(&a.formula, w))
                .collect()
        })
        .collect();
    candidates[0].iter().any(|w0| {
        candidates[1].iter().any(|w1| {
            let g = compose(&[w0.clone(), w1.clone()]).expect("composes");
            p.team.as_ref().is_none_or(|f| satisfied(f, &g))
        })
    })
}

fn random_problems(cases: u32, max_states: usize) {
    let config = Config {
        cases,
        failure_persistence: None,
        max_global_rejects: 10 * cases,
        ..Config::default()
    };
    proptest!(config, |(problem in arb_problem())| {
        let limits = Limits { max_untils: 4, max_atoms: 4, max_locations: 400, max_edges: 8_000 };
        let options = Options { max_states, limits, ..Options::default() };
        let outcome = solve(&problem, &options, &mut ());
        prop_assume!(!matches!(outcome, Err(PlanError::TooManyStates { .. }) | Err(PlanError::Translate { .. })));
        let outcome = outcome.expect("plans");
        let reference = brute_force(&problem);
        match outcome {
            Outcome::Satisfiable(plan, _) => {
                for (a, (run, word)) in problem.agents.iter().zip(plan.runs.iter().zip(&plan.words)) {
                    prop_assert!(a.wts.check_run(run).is_ok());
                    prop_assert!(satisfied(&a.formula, word), "{}: {} on {:?}", a.name, a.formula, word);
                }
                let g = compose(&plan.words).expect("composes");
                prop_assert!(satisfied(problem.team.as_ref().expect("team"), &g));
            }
            Outcome::Unsatisfiable(why, _) => {
                prop_assert!(!reference, "brute force found runs, the planner says {:?}", why);
            }
        }
    });
}

#[test]
fn random_problems_agree_with_brute_force() {
    random_problems(40, 5_000);
}

#[test]
#[ignore = "long run: cargo test -p planning --release --test plan -- --ignored"]
fn random_problems_agree_with_brute_force_long() {
    random_problems(1_000, 200_000);
}

/// The TChecker exports are well formed: every declaration has its shape,
/// every edge joins declared locations of its process, every clock and
/// variable used is declared, every process has an initial location.
#[test]
fn tck_exports_are_well_formed() {
    use std::collections::{BTreeMap, BTreeSet};
    let problem = example_5_1(
        "G (red -> G[0,2] !red)",
        Some("G F[0,5] (green && red)"),
        Semantics::Strict,
    );
    let exports = planning::tck_exports(&problem, &Options::default()).expect("exports");
    assert_eq!(
        exports.iter().map(|e| e.name.as_str()).collect::<Vec<_>>(),
        ["local-a1.tck", "local-a2.tck", "global.tck"]
    );
    for e in &exports {
        let (mut names, mut locations, mut initial) =
            (BTreeSet::new(), BTreeMap::new(), BTreeSet::new());
        let mut edges = Vec::new();
        for line in e.text.lines().filter(|l| !l.starts_with('#')) {
            let (head, attrs) = line
                .split_once('{')
                .map_or((line, ""), |(h, a)| (h, a.trim_end_matches('}')));
            let parts: Vec<&str> = head.split(':').collect();
            match parts[0] {
                "system" | "event" | "process" => assert_eq!(parts.len(), 2, "{line}"),
                "clock" => {
                    assert_eq!(parts.len(), 3, "{line}");
                    names.insert(parts[2].to_string());
                }
                "int" => {
                    assert_eq!(parts.len(), 6, "{line}");
                    names.insert(parts[5].to_string());
                }
                "location" => {
                    assert_eq!(parts.len(), 3, "{line}");
                    locations
                        .entry(parts[1].to_string())
                        .or_insert_with(BTreeSet::new)
                        .insert(parts[2].to_string());
                    if attrs.contains("initial:") {
                        initial.insert(parts[1].to_string());
                    }
                    edges.push(attrs.to_string());
                }
                "edge" => {
                    assert_eq!(parts.len(), 5, "{line}");
                    edges.push(attrs.to_string());
                    let process = &locations[parts[1]];
                    assert!(
                        process.contains(parts[2])
                            || e.text
                                .contains(&format!("location:{}:{}{{", parts[1], parts[2])),
                        "{line}"
                    );
                    assert!(
                        e.text
                            .contains(&format!("location:{}:{}{{", parts[1], parts[3])),
                        "undeclared target: {line}"
                    );
                }
                other => panic!("unknown declaration `{other}` in {}: {line}", e.name),
            }
        }
        assert_eq!(
            initial.len(),
            locations.len(),
            "{}: a process without initial location",
            e.name
        );
        for attrs in edges {
            for attr in attrs.split(" : ") {
                let Some((key, body)) = attr.split_once(':') else {
                    continue;
                };
                if key == "labels" || key == "initial" {
                    continue;
                }
                for ident in body
                    .split(|c: char| !c.is_ascii_alphanumeric() && c != '_')
                    .filter(|t| t.starts_with(|c: char| c.is_ascii_alphabetic()))
                {
                    assert!(
                        names.contains(ident),
                        "{}: `{ident}` is not declared ({attr})",
                        e.name
                    );
                }
            }
        }
        for label in &e.labels {
            assert!(
                e.text.contains(label.as_str()),
                "{}: label {label} never used",
                e.name
            );
        }
    }
}
