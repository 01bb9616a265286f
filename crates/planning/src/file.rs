//! Serde support (feature `serde`): Problem 5.1 and its plan in the formats
//! of Marmot's timed-plan scenarios and their `summary.json`
//! (docs/schemas/timed-plan.schema.json).
//!
//! A [`Problem`] reads from and writes to
//!
//! ```json
//! {"agents": [{"name": "r1", "formula": "G F green", "propositions": ["obs"],
//!              "wts": {"initial": ["a"], "states": {"a": ["green"], "b": []},
//!                      "transitions": [{"from": "a", "to": "b", "weight": 1},
//!                                      {"from": "b", "to": "a", "weight": "3/2"}]}}],
//!  "team": "F green", "semantics": "weak"}
//! ```
//!
//! with the WTS in the file format of [`mitl::wts_file`], formulas as text,
//! `team` optional, `semantics` `weak` by default (as in the scenarios) and
//! each agent's `propositions` (Σ_i, Def. 5.1) the labels of its WTS and
//! those listed. A [`Plan`] writes as [`PlanFile`]. Reading does not check
//! Def. 5.1 (disjoint propositions, formulas over them): [`crate::solve()`]
//! does, as for a problem built in code.

use mitl::time::Time;
use mitl::word::TimedWord;
use mitl::wts::{TimedRun, Wts};
use mitl::{Formula, Semantics};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::outcome::Plan;
use crate::problem::{Agent, Problem};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProblemFile {
    agents: Vec<AgentFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    team: Option<Formula>,
    #[serde(default)]
    semantics: Semantics,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AgentFile {
    name: String,
    formula: Formula,
    #[serde(default)]
    propositions: std::collections::BTreeSet<String>,
    wts: Wts,
}

impl Serialize for Problem {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        ProblemFile {
            agents: self
                .agents
                .iter()
                .map(|a| AgentFile {
                    name: a.name.clone(),
                    formula: a.formula.clone(),
                    propositions: a.propositions.clone(),
                    wts: a.wts.clone(),
                })
                .collect(),
            team: self.team.clone(),
            semantics: self.semantics,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Problem {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Problem, D::Error> {
        let file = ProblemFile::deserialize(d)?;
        let agents = file
            .agents
            .into_iter()
            .map(|a| {
                let mut propositions = a.propositions;
                for s in 0..a.wts.num_states() {
                    propositions.extend(a.wts.label(mitl::StateId(s)).iter().cloned());
                }
                Agent {
                    name: a.name,
                    wts: a.wts,
                    formula: a.formula,
                    propositions,
                }
            })
            .collect();
        Ok(Problem {
            agents,
            team: file.team,
            semantics: file.semantics,
        })
    }
}

/// A plan with the names of its problem, as `summary.json` writes it:
/// `makespan`, `prefix_duration` and `cycle_duration` exactly; per agent
/// (by name) its run `{"prefix": [{"state", "time"}], "cycle": [...],
/// "period"}` and its timed word (the word format of `marmot check`); the
/// collective `team_word` (Defs. 5.2-5.3).
pub struct PlanFile<'a> {
    /// The problem planned.
    pub problem: &'a Problem,
    /// Its plan.
    pub plan: &'a Plan,
}

#[derive(Serialize)]
struct Written<'a> {
    makespan: Option<Time>,
    prefix_duration: Time,
    cycle_duration: Time,
    runs: InOrder<'a, RunFile<'a>>,
    words: InOrder<'a, &'a TimedWord>,
    team_word: &'a TimedWord,
}

/// A map from the agents' names, in the agents' order.
struct InOrder<'a, T>(Vec<(&'a str, T)>);

impl<T: Serialize> Serialize for InOrder<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(k, v)| (k, v)))
    }
}

#[derive(Serialize)]
struct RunFile<'a> {
    prefix: Vec<Visit<'a>>,
    cycle: Vec<Visit<'a>>,
    period: Option<Time>,
}

#[derive(Serialize)]
struct Visit<'a> {
    state: &'a str,
    time: Time,
}

impl RunFile<'_> {
    fn of<'a>(wts: &'a Wts, run: &TimedRun) -> RunFile<'a> {
        let visits = run.visits().iter().map(|&(s, time)| Visit {
            state: wts.name(s),
            time,
        });
        let mut prefix: Vec<Visit<'a>> = visits.collect();
        let cycle = prefix.split_off(run.cycle_start().min(prefix.len()));
        RunFile {
            prefix,
            cycle,
            period: run.period(),
        }
    }
}

impl Serialize for PlanFile<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (agents, plan) = (&self.problem.agents, self.plan);
        Written {
            makespan: plan.prefix.checked_add(&plan.cycle),
            prefix_duration: plan.prefix,
            cycle_duration: plan.cycle,
            runs: InOrder(
                agents
                    .iter()
                    .zip(&plan.runs)
                    .map(|(a, r)| (a.name.as_str(), RunFile::of(&a.wts, r)))
                    .collect(),
            ),
            words: InOrder(
                agents
                    .iter()
                    .zip(&plan.words)
                    .map(|(a, w)| (a.name.as_str(), w))
                    .collect(),
            ),
            team_word: &plan.team_word,
        }
        .serialize(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{solve, Options, Outcome};

    const PROBLEM: &str = r#"{"agents": [
        {"name": "r2", "formula": "G F[0,3] blue",
         "wts": {"initial": ["c"], "states": {"c": [], "d": ["blue"]},
                 "transitions": [{"from": "c", "to": "d", "weight": 2},
                                 {"from": "d", "to": "c", "weight": "1/2"}]}},
        {"name": "r1", "formula": "G F green", "propositions": ["spare"],
         "wts": {"initial": ["a"], "states": {"a": [], "b": ["green"]},
                 "transitions": [{"from": "a", "to": "b", "weight": 1},
                                 {"from": "b", "to": "a", "weight": "3/2"}]}}],
        "team": "F (green && blue)"}"#;

    #[test]
    fn a_problem_read_from_its_file_is_planned_and_writes_back_the_same_file() {
        let problem: Problem = serde_json::from_str(PROBLEM).expect("a problem");
        assert_eq!(problem.semantics, Semantics::Weak, "weak by default");
        let r1 = &problem.agents[1];
        assert_eq!(
            r1.propositions.iter().collect::<Vec<_>>(),
            ["green", "spare"],
            "the labels and those listed"
        );
        let written = serde_json::to_string(&problem).expect("writes");
        let again: Problem = serde_json::from_str(&written).expect("reads back");
        assert_eq!(serde_json::to_string(&again).expect("writes"), written);

        let outcome = solve(&problem, &Options::default(), &mut ()).expect("plans");
        let Outcome::Satisfiable(plan, _) = outcome else {
            panic!("satisfiable: {outcome:?}");
        };
        let text = serde_json::to_string(&PlanFile {
            problem: &problem,
            plan: &plan,
        })
        .expect("writes");
        for map in ["runs", "words"] {
            let (r2, r1) = (format!("\"{map}\":{{\"r2\""), "},\"r1\":");
            let at = text
                .find(&r2)
                .unwrap_or_else(|| panic!("{map} from r2: {text}"));
            assert!(
                text[at..].contains(r1),
                "{map} in the agents' order: {text}"
            );
        }
        let file: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        // Each agent's word read back from the file satisfies its formula,
        // and each run's first visit is its WTS's initial state at 0.
        for a in &problem.agents {
            let word: TimedWord =
                serde_json::from_value(file["words"][&a.name].clone()).expect("a word");
            let verdict = mitl::check(&a.formula, &word, problem.semantics).expect("checks");
            assert_eq!(verdict, mitl::Verdict::Satisfied, "{}", a.name);
            let run = &file["runs"][&a.name];
            let first = run["prefix"].get(0).unwrap_or(&run["cycle"][0]).clone();
            let start = a.wts.name(a.wts.initial()[0]);
            assert_eq!(first, serde_json::json!({"state": start, "time": "0"}));
        }
        let makespan: Time = serde_json::from_value(file["makespan"].clone()).expect("a time");
        assert_eq!(
            makespan,
            plan.prefix.checked_add(&plan.cycle).expect("fits")
        );
    }

    #[test]
    fn a_problem_file_with_a_bad_part_is_refused_with_the_reason() {
        for (edit, message) in [
            (("G F green", "G F (green"), "`G F (green`"),
            (("\"team\"", "\"teams\""), "unknown field `teams`"),
            (("\"weight\": 1", "\"weight\": 0"), "weight 0"),
        ] {
            let text = PROBLEM.replacen(edit.0, edit.1, 1);
            let error = serde_json::from_str::<Problem>(&text).expect_err(edit.1);
            assert!(
                error.to_string().contains(message),
                "`{message}` not in `{error}`"
            );
        }
    }
}
