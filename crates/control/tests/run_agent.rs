//! One agent alone ([`run_agent`]) against the whole team ([`run`]) on
//! Section 4.4: fed the trajectories the sequential procedure prescribes
//! (recorded from the team's run), every agent reproduces its trace of the
//! team's run exactly; a rendezvous that is always late makes every period
//! after the first a counted fallback.

mod closed_loop_tube_common;

use std::collections::BTreeMap;

use closed_loop_tube_common::{team, thesis_disturbance, Constants, S};
use control::decentralized::{
    run, run_agent, Arrival, InProcess, LoopSettings, Message, Rendezvous, Transport,
};

/// Every publication of a run, by (agent, period); Step 0's held position
/// is kept apart, under `None`.
#[derive(Default)]
struct Recorder {
    inner: InProcess,
    published: BTreeMap<(usize, Option<usize>), Vec<f64>>,
    solved: Vec<bool>,
}

impl Transport for Recorder {
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
        let key = (agent, self.solved[agent].then_some(period));
        self.solved[agent] = true;
        self.published.insert(key, positions.to_vec());
        self.inner.publish(agent, period, positions);
    }
    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        self.inner.latest(agent)
    }
}

/// Replays `published`: at period `k`, agent `me` sees the period-`k`
/// trajectory of agents before it and the period-`k − 1` one of agents after
/// it (none at `k = 0`), as Section 4.3.2 prescribes.
struct Replay<'a> {
    published: &'a BTreeMap<(usize, Option<usize>), Vec<f64>>,
    me: usize,
    period: usize,
    late: bool,
    own: Vec<(usize, Vec<f64>)>,
}

impl Transport for Replay<'_> {
    fn publish(&mut self, agent: usize, period: usize, positions: &[f64]) {
        assert_eq!(agent, self.me);
        self.own.push((period, positions.to_vec()));
    }
    fn latest(&self, agent: usize) -> Option<Message<'_>> {
        let period = if agent < self.me {
            self.period
        } else {
            self.period.checked_sub(1)?
        };
        self.published
            .get(&(agent, Some(period)))
            .map(|positions| Message { period, positions })
    }
}

impl Rendezvous for Replay<'_> {
    fn arrive(&mut self, agent: usize, period: usize) -> Arrival {
        assert_eq!(agent, self.me);
        self.period = period;
        if self.late {
            Arrival::Late
        } else {
            Arrival::Complete
        }
    }
}

#[test]
fn one_agent_alone_reproduces_its_part_of_the_team_run() {
    let (team, _) = team(Constants::Thesis, S.desired, 10, |_| thesis_disturbance());
    let periods = 30;
    let settings = LoopSettings::new(periods);
    let mut recorder = Recorder {
        inner: InProcess::new(3),
        solved: vec![false; 3],
        ..Recorder::default()
    };
    let whole = run(&team, &mut recorder, &settings).unwrap_or_else(|e| panic!("{e}"));
    for i in 0..3 {
        let mut replay = Replay {
            published: &recorder.published,
            me: i,
            period: 0,
            late: false,
            own: Vec::new(),
        };
        let (times, alone) =
            run_agent(&team, i, &mut replay, &settings).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(times, whole.times);
        let mut alone = alone;
        let mut expected = whole.agents[i].clone();
        for s in alone.solves.iter_mut().chain(&mut expected.solves) {
            s.solve_time = std::time::Duration::ZERO;
        }
        assert_eq!(alone, expected, "agent {}", i + 1);
        assert_eq!(replay.own.len(), periods);
        for (k, positions) in &replay.own {
            assert_eq!(Some(positions), recorder.published.get(&(i, Some(*k))));
        }
    }
}

#[test]
fn late_periods_fall_back_without_solving_and_are_counted() {
    let (team, _) = team(Constants::Thesis, S.desired, 10, |_| thesis_disturbance());
    let published = BTreeMap::new();
    let mut replay = Replay {
        published: &published,
        me: 1,
        period: 0,
        late: true,
        own: Vec::new(),
    };
    let (_, trace) =
        run_agent(&team, 1, &mut replay, &LoopSettings::new(8)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(trace.fallbacks(), 7);
    assert!(!trace.solves[0].late && !trace.solves[0].fallback);
    assert!(trace.solves[1..]
        .iter()
        .all(|s| s.late && s.fallback && s.inner_iterations == 0));
    assert_eq!(trace.states.len(), 8 * 10 + 1);
    assert_eq!(replay.own.len(), 8);
}
