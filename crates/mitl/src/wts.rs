//! Weighted transition systems (Def. 2.11), their timed runs (Def. 2.12) and
//! the timed words those runs generate (Def. 2.13).

use std::collections::{BTreeSet, HashMap};

use crate::time::Time;
use crate::word::{Letter, TimedWord, WordError};

/// The index of a state in its [`Wts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StateId(pub usize);

/// A transition `s —α→ s'` with its weight `t((s, α, s'))`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Transition {
    /// The source state.
    pub from: StateId,
    /// The action α; `None` where the system has no actions (Remark 5.1).
    pub action: Option<String>,
    /// The target state.
    pub to: StateId,
    /// The duration of the transition; positive.
    pub weight: Time,
}

/// Why a description is not a WTS, or a sequence of states not one of its runs.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WtsError {
    /// Two states with one name.
    #[error("state `{0}` is defined twice")]
    DuplicateState(String),
    /// A name that is not a state.
    #[error("`{0}` is not a state of the WTS")]
    UnknownState(String),
    /// No initial state.
    #[error("the WTS has no initial state")]
    NoInitialState,
    /// A transition of weight zero (Def. 2.11 asks for positive weights).
    #[error("transition {from} -> {to} has weight 0: weights must be positive")]
    ZeroWeight {
        /// Source state name.
        from: String,
        /// Target state name.
        to: String,
    },
    /// A run that does not start in an initial state.
    #[error("the run starts in `{0}`, which is not an initial state")]
    NotInitial(String),
    /// A run without any state.
    #[error("a run needs at least one state")]
    EmptyCycle,
    /// Two consecutive states of a run without a transition between them.
    #[error("step {step} of the run: there is no transition {from} -> {to}{}", action_note(.action))]
    NoTransition {
        /// 0-based index of the step in the whole run (prefix then cycle, then the closing step).
        step: usize,
        /// Source state name.
        from: String,
        /// Target state name.
        to: String,
        /// The action asked for, if any.
        action: Option<String>,
    },
    /// Two consecutive states joined by transitions of different weights, with no action to choose.
    #[error("step {step} of the run: transitions {from} -> {to} have different weights ({weights}); name the action to take")]
    Ambiguous {
        /// 0-based index of the step.
        step: usize,
        /// Source state name.
        from: String,
        /// Target state name.
        to: String,
        /// The candidate weights.
        weights: String,
    },
    /// The run's timed word is malformed (for example, times too large).
    #[error(transparent)]
    Word(#[from] WordError),
}

fn action_note(action: &Option<String>) -> String {
    action
        .as_ref()
        .map(|a| format!(" with action `{a}`"))
        .unwrap_or_default()
}

/// A weighted transition system `(S, S_init, Act, →, t, Σ, L)` (Def. 2.11).
#[derive(Clone, Debug)]
pub struct Wts {
    names: Vec<String>,
    index: HashMap<String, StateId>,
    labels: Vec<BTreeSet<String>>,
    initial: Vec<StateId>,
    transitions: Vec<Transition>,
    outgoing: Vec<Vec<usize>>,
}

/// One step of a run as a user names it: the state entered, and optionally
/// the action that enters it (needed only where several transitions join the
/// same two states with different weights).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Step {
    /// The state entered.
    pub state: String,
    /// The action taken to enter it.
    pub action: Option<String>,
}

impl Step {
    /// A step into `state` by whichever transition leads there.
    pub fn to(state: impl Into<String>) -> Step {
        Step {
            state: state.into(),
            action: None,
        }
    }
}

impl Wts {
    /// Builds a WTS from named, labelled states, initial state names and
    /// transitions `(from, action, to, weight)`.
    pub fn new(
        states: Vec<(String, BTreeSet<String>)>,
        initial: &[String],
        transitions: Vec<(String, Option<String>, String, Time)>,
    ) -> Result<Wts, WtsError> {
        let mut names = Vec::with_capacity(states.len());
        let mut labels = Vec::with_capacity(states.len());
        let mut index = HashMap::with_capacity(states.len());
        for (name, label) in states {
            if index.insert(name.clone(), StateId(names.len())).is_some() {
                return Err(WtsError::DuplicateState(name));
            }
            names.push(name);
            labels.push(label);
        }
        let mut wts = Wts {
            outgoing: vec![Vec::new(); names.len()],
            names,
            index,
            labels,
            initial: Vec::new(),
            transitions: Vec::new(),
        };
        wts.initial = initial
            .iter()
            .map(|n| wts.state(n))
            .collect::<Result<_, _>>()?;
        if wts.initial.is_empty() {
            return Err(WtsError::NoInitialState);
        }
        for (from, action, to, weight) in transitions {
            if weight.is_zero() {
                return Err(WtsError::ZeroWeight { from, to });
            }
            let (from, to) = (wts.state(&from)?, wts.state(&to)?);
            wts.outgoing[from.0].push(wts.transitions.len());
            wts.transitions.push(Transition {
                from,
                action,
                to,
                weight,
            });
        }
        Ok(wts)
    }

    /// The state named `name`.
    pub fn state(&self, name: &str) -> Result<StateId, WtsError> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| WtsError::UnknownState(name.to_string()))
    }

    /// The name of state `s`.
    pub fn name(&self, s: StateId) -> &str {
        &self.names[s.0]
    }

    /// `L(s)`.
    pub fn label(&self, s: StateId) -> &BTreeSet<String> {
        &self.labels[s.0]
    }

    /// `S_init`.
    pub fn initial(&self) -> &[StateId] {
        &self.initial
    }

    /// The number of states.
    pub fn num_states(&self) -> usize {
        self.names.len()
    }

    /// All transitions.
    pub fn transitions(&self) -> &[Transition] {
        &self.transitions
    }

    /// The transitions leaving `s`.
    pub fn outgoing(&self, s: StateId) -> impl Iterator<Item = &Transition> {
        self.outgoing[s.0].iter().map(|&t| &self.transitions[t])
    }

    /// The indices in [`Wts::transitions`] of the transitions leaving `s`.
    pub fn outgoing_indices(&self, s: StateId) -> &[usize] {
        &self.outgoing[s.0]
    }

    /// The timed run (Def. 2.12) that visits `prefix` once and then `cycle`
    /// forever, starting at time 0. With an empty `cycle` nothing repeats and
    /// the run is the finite prefix of a run.
    ///
    /// Each step's duration is the weight of the transition taken; where the
    /// step names no action, all transitions between the two states must
    /// have the same weight.
    pub fn timed_run(&self, prefix: &[Step], cycle: &[Step]) -> Result<TimedRun, WtsError> {
        let steps: Vec<&Step> = prefix.iter().chain(cycle).collect();
        let first = steps.first().ok_or(WtsError::EmptyCycle)?;
        let start = self.state(&first.state)?;
        if !self.initial.contains(&start) {
            return Err(WtsError::NotInitial(first.state.clone()));
        }
        let mut visits = vec![(start, Time::ZERO)];
        for (i, pair) in steps.windows(2).enumerate() {
            let (s, time) = visits[i];
            let weight = self.step_weight(i, s, pair[1])?;
            let next = time.checked_add(&weight).ok_or(WordError::Overflow)?;
            visits.push((self.state(&pair[1].state)?, next));
        }
        let period = match cycle.first() {
            None => None,
            Some(entry) => {
                let (last, last_time) = visits[visits.len() - 1];
                let closing = self.step_weight(visits.len() - 1, last, entry)?;
                let end = last_time.checked_add(&closing).ok_or(WordError::Overflow)?;
                let cycle_start = visits[prefix.len()].1;
                Some(end.checked_sub(&cycle_start).ok_or(WordError::Overflow)?)
            }
        };
        Ok(TimedRun {
            visits,
            cycle_start: prefix.len(),
            period,
        })
    }

    /// Checks that `run` is a timed run of this system (Def. 2.12): it
    /// starts in an initial state at time 0, and every step, including the
    /// one that closes the cycle, is a transition whose weight is the time
    /// between the two visits.
    pub fn check_run(&self, run: &TimedRun) -> Result<(), WtsError> {
        let visits = run.visits();
        let &(start, time) = visits.first().ok_or(WtsError::EmptyCycle)?;
        if !self.initial.contains(&start) || !time.is_zero() {
            return Err(WtsError::NotInitial(self.name(start).to_string()));
        }
        let mut steps: Vec<((StateId, Time), (StateId, Time))> =
            visits.windows(2).map(|w| (w[0], w[1])).collect();
        if let Some(period) = run.period() {
            let (entry, entry_time) = *visits.get(run.cycle_start()).ok_or(WtsError::EmptyCycle)?;
            let again = entry_time.checked_add(&period).ok_or(WordError::Overflow)?;
            steps.push((visits[visits.len() - 1], (entry, again)));
        }
        for (step, ((from, t0), (to, t1))) in steps.into_iter().enumerate() {
            let weight = t1.checked_sub(&t0);
            if !self
                .outgoing(from)
                .any(|t| t.to == to && Some(t.weight) == weight)
            {
                return Err(WtsError::NoTransition {
                    step,
                    from: self.name(from).to_string(),
                    to: format!(
                        "{} after {}",
                        self.name(to),
                        weight.map_or("a negative time".to_string(), |w| w.to_string())
                    ),
                    action: None,
                });
            }
        }
        Ok(())
    }

    fn step_weight(&self, step: usize, from: StateId, to: &Step) -> Result<Time, WtsError> {
        let target = self.state(&to.state)?;
        let candidates: Vec<&Transition> = self
            .outgoing(from)
            .filter(|t| t.to == target && (to.action.is_none() || t.action == to.action))
            .collect();
        match candidates.as_slice() {
            [] => Err(WtsError::NoTransition {
                step,
                from: self.name(from).to_string(),
                to: to.state.clone(),
                action: to.action.clone(),
            }),
            [t, rest @ ..] if rest.iter().all(|r| r.weight == t.weight) => Ok(t.weight),
            all => Err(WtsError::Ambiguous {
                step,
                from: self.name(from).to_string(),
                to: to.state.clone(),
                weights: all
                    .iter()
                    .map(|t| t.weight.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }
}

/// A timed run `(r(0), τ(0))(r(1), τ(1))…` (Def. 2.12): finite, or a lasso
/// whose cycle repeats with a period equal to its total duration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TimedRun {
    visits: Vec<(StateId, Time)>,
    cycle_start: usize,
    period: Option<Time>,
}

impl TimedRun {
    /// A run from its visits, the index where the cycle starts and the
    /// cycle's period (`None` for a finite run). Nothing is checked here;
    /// [`Wts::check_run`] checks a run against its system.
    pub fn from_visits(
        visits: Vec<(StateId, Time)>,
        cycle_start: usize,
        period: Option<Time>,
    ) -> TimedRun {
        TimedRun {
            visits,
            cycle_start,
            period,
        }
    }

    /// The visited states with their time stamps: the prefix, then one pass of the cycle.
    pub fn visits(&self) -> &[(StateId, Time)] {
        &self.visits
    }

    /// The index in [`TimedRun::visits`] where the cycle starts.
    pub fn cycle_start(&self) -> usize {
        self.cycle_start
    }

    /// The duration of one pass of the cycle; `None` for a finite run.
    pub fn period(&self) -> Option<Time> {
        self.period
    }

    /// The timed word the run generates, `w(l) = L(r(l))` (Def. 2.13).
    pub fn word(&self, wts: &Wts) -> Result<TimedWord, WordError> {
        let letters: Vec<Letter> = self
            .visits
            .iter()
            .map(|&(s, time)| Letter {
                props: wts.label(s).clone(),
                time,
            })
            .collect();
        match self.period {
            None => TimedWord::finite(letters),
            Some(period) => {
                let mut prefix = letters;
                let cycle = prefix.split_off(self.cycle_start);
                TimedWord::lasso(prefix, cycle, period)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Time {
        s.parse().expect("time")
    }

    /// The WTS of Example 2.1.
    fn example_2_1() -> Wts {
        let states = vec![
            ("s0".to_string(), BTreeSet::from(["green".to_string()])),
            ("s1".to_string(), BTreeSet::new()),
            ("s2".to_string(), BTreeSet::new()),
        ];
        let tr = |a: &str, b: &str, w: &str| (a.to_string(), None, b.to_string(), t(w));
        Wts::new(
            states,
            &["s0".to_string()],
            vec![
                tr("s0", "s1", "1.0"),
                tr("s1", "s2", "1.5"),
                tr("s1", "s0", "2.0"),
                tr("s2", "s1", "0.5"),
            ],
        )
        .expect("valid WTS")
    }

    fn steps(names: &[&str]) -> Vec<Step> {
        names.iter().map(|n| Step::to(*n)).collect()
    }

    #[test]
    fn example_2_1_runs_have_the_thesis_time_stamps() {
        let wts = example_2_1();
        let r2 = wts
            .timed_run(&[], &steps(&["s0", "s1", "s2", "s1"]))
            .expect("valid run");
        let times: Vec<String> = r2.visits().iter().map(|v| v.1.to_string()).collect();
        assert_eq!(times, ["0", "1", "2.5", "3"]);
        assert_eq!(r2.period(), Some(t("5")));
        let word = r2.word(&wts).expect("valid word");
        let unrolled = word.unroll(5).expect("small");
        assert_eq!(unrolled[4].time, t("5"));
        assert!(unrolled[4].props.contains("green"));
    }

    #[test]
    fn rejects_runs_that_leave_the_transition_relation() {
        let wts = example_2_1();
        let e = wts
            .timed_run(&steps(&["s0"]), &steps(&["s2"]))
            .expect_err("no s0 -> s2");
        assert_eq!(
            e.to_string(),
            "step 0 of the run: there is no transition s0 -> s2"
        );
        let e = wts
            .timed_run(&[], &steps(&["s1"]))
            .expect_err("not initial");
        assert!(matches!(e, WtsError::NotInitial(_)));
    }

    #[test]
    fn ambiguous_steps_need_an_action() {
        let wts = Wts::new(
            vec![("a".into(), BTreeSet::new()), ("b".into(), BTreeSet::new())],
            &["a".to_string()],
            vec![
                ("a".into(), Some("slow".into()), "b".into(), t("2")),
                ("a".into(), Some("fast".into()), "b".into(), t("1")),
                ("b".into(), None, "a".into(), t("1")),
            ],
        )
        .expect("valid");
        let e = wts
            .timed_run(&[], &steps(&["a", "b"]))
            .expect_err("ambiguous");
        assert!(matches!(e, WtsError::Ambiguous { .. }));
        let fast = Step {
            state: "b".into(),
            action: Some("fast".into()),
        };
        let run = wts.timed_run(&[], &[Step::to("a"), fast]).expect("chosen");
        assert_eq!(run.period(), Some(t("2")));
    }
}
