//! The product Büchi WTS of the agents (Def. 5.6) and, with the team TBA,
//! the global Büchi WTS (Def. 5.8), explored on the fly from the initial
//! states: only reachable states are ever built.
//!
//! A global state holds, per agent, the local state `q_i` it last reached,
//! the local transition `q_i → q_i''` it is executing and the time `b_i`
//! elapsed in it (the vector `b` of Def. 5.6), and the team TBA's location
//! and clock ticks, valued at the current instant before the collective
//! letter is read. A step (Def. 5.2) reads the collective letter
//! `L_G = ∪ L_i(q_i)` by an enabled team edge, lets `t_min = min_i (t_i − b_i)`
//! elapse, and every agent whose transition completes at that instant
//! arrives — all of them together — and commits to its next local
//! transition (one successor per combination of choices).
//!
//! Acceptance is generalized Büchi on arcs: agent `i`'s sets are met when
//! one of its local transitions carrying them completes, the team's when a
//! team edge carrying them is taken. This replaces the round-robin index `ℓ`
//! of Def. 5.6 (a degeneralization) without changing the accepted runs, and
//! lets the lasso search optimise over the runs themselves. Every step takes
//! `t_min > 0` (weights are positive), and a cycle returns every `b_i` to its
//! value, so on every cycle each agent completes a transition and time
//! diverges: accepting lassos are non-Zeno.

use mitl::graph::{Arc, Graph};
use mitl::tba::automaton::{LocId, Tba};
use mitl::tba::ticked::{atom_mask, Ticked};
use mitl::wts::Wts;

use crate::budget::{alloc_bytes, graph_bytes, vec_bytes, vec_growth, Budget, Exceeded};
use crate::local::LocalProduct;
use crate::scale::{ticks, TickScale};
use crate::state_index::StateIndex;

/// The team's automaton, compiled to the problem's ticks.
pub(crate) struct TeamAutomaton<'a> {
    /// The automaton.
    pub tba: &'a Tba,
    /// Its edges in ticks.
    ticked: Ticked,
    /// The clock cap, `c_max + 1` ticks.
    cap: u64,
    /// Per agent, per local state: the team atoms of its label, as a mask.
    letters: Vec<Vec<u64>>,
}

impl<'a> TeamAutomaton<'a> {
    /// Compiles `tba` for the agents' local products.
    pub fn new(
        tba: &'a Tba,
        scale: TickScale,
        agents: &[(&Wts, &LocalProduct)],
    ) -> TeamAutomaton<'a> {
        let letters = agents
            .iter()
            .map(|(wts, local)| {
                (0..local.graph.num_vertices() as u32)
                    .map(|v| atom_mask(tba, wts.label(local.wts_state(v))))
                    .collect()
            })
            .collect();
        TeamAutomaton {
            tba,
            ticked: Ticked::new(tba, scale.get()),
            cap: ticks(&tba.largest_constant(), scale) + 1,
            letters,
        }
    }
}

/// The reachable global Büchi WTS.
pub struct GlobalProduct {
    /// States and steps, with durations `t_min` in ticks and acceptance marks.
    pub graph: Graph,
    /// Each state's key, `width` words one after another: per agent `(q_i,
    /// transition, b_i)`, then the team's location and clocks.
    keys: Vec<u64>,
    width: usize,
    agents: usize,
}

/// One agent's part of a global state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AgentPart {
    /// The local state last reached.
    pub state: u32,
    /// The local transition under way (index into the state's arcs).
    pub arc: usize,
    /// Ticks elapsed in it.
    pub elapsed: u64,
}

impl GlobalProduct {
    /// Explores the product of `locals` (restricted to live local states),
    /// with the team automaton if any, storing at most `budget.max_states`
    /// states and `budget.max_bytes` bytes with the local products (checked
    /// before each expansion, see [`crate::budget`]). `offsets[i]` is the
    /// first acceptance set of agent `i`; the team's sets follow at
    /// `team_offset`.
    ///
    /// # Errors
    /// [`Exceeded`] when a limit is reached.
    pub(crate) fn build(
        locals: &[&LocalProduct],
        team: Option<&TeamAutomaton<'_>>,
        offsets: &[u32],
        team_offset: u32,
        budget: Budget,
        tick: &mut dyn FnMut(usize),
    ) -> Result<GlobalProduct, Exceeded> {
        let explorer = Explorer {
            locals,
            team,
            offsets,
            team_offset,
        };
        let width = explorer.width();
        let mut keys = StateIndex::new(width);
        let mut graph = Graph::default();
        // The local products read throughout, and the bytes owned by the
        // arc lists.
        let fixed: usize = locals.iter().map(|l| graph_bytes(&l.graph)).sum();
        let mut heap = 0usize;
        let mut fanout = 1;
        for k in explorer.initial() {
            let id = keys.intern(&k);
            if !graph.initial.contains(&id) {
                graph.initial.push(id);
            }
        }
        let (mut steps, mut here) = (Steps::default(), Vec::with_capacity(width));
        let mut next = 0;
        while next < keys.len() {
            here.clear();
            here.extend_from_slice(keys.key(next as u32));
            explorer.successors(&here, &mut steps);
            let mut arcs = Vec::with_capacity(steps.marks.len());
            for (k, &marks) in steps.keys.chunks_exact(width).zip(&steps.marks) {
                let to = keys.intern(k);
                arcs.push(Arc {
                    to,
                    delay: steps.t_min,
                    marks,
                });
            }
            if keys.len() > budget.max_states {
                return Err(Exceeded::States(budget.max_states));
            }
            fanout = fanout.max(arcs.len());
            heap += alloc_bytes(vec_bytes::<Arc>(arcs.capacity()));
            graph.succ.push(arcs);
            next += 1;
            // What is stored, and the growth of the next expansion (at most
            // `fanout` new states, one arc list).
            let held = fixed + keys.bytes() + vec_bytes::<Vec<Arc>>(graph.succ.capacity()) + heap;
            let growth = keys.growth(fanout)
                + vec_growth::<Vec<Arc>>(graph.succ.len(), graph.succ.capacity(), 1);
            if held + growth > budget.max_bytes {
                return Err(Exceeded::Bytes {
                    limit: budget.max_bytes,
                    states: keys.len(),
                });
            }
            if next % 65_536 == 0 {
                tick(next);
            }
        }
        Ok(GlobalProduct {
            graph,
            keys: keys.into_words(),
            width,
            agents: locals.len(),
        })
    }

    /// State `v`'s key.
    fn key(&self, v: u32) -> &[u64] {
        &self.keys[v as usize * self.width..(v as usize + 1) * self.width]
    }

    /// Agent `i`'s part of state `v`.
    pub fn agent(&self, v: u32, i: usize) -> AgentPart {
        let k = self.key(v);
        AgentPart {
            state: k[3 * i] as u32,
            arc: k[3 * i + 1] as usize,
            elapsed: k[3 * i + 2],
        }
    }

    /// The number of agents.
    pub fn agents(&self) -> usize {
        self.agents
    }

    /// The product over `graph`, whose vertex `b` is this product's state `states[b]`.
    pub(crate) fn with_states(&self, graph: Graph, states: &[u32]) -> GlobalProduct {
        let keys = states.iter().flat_map(|&s| self.key(s)).copied().collect();
        GlobalProduct {
            graph,
            keys,
            width: self.width,
            agents: self.agents,
        }
    }
}

/// The successor relation of the global Büchi WTS.
struct Explorer<'a, 'b> {
    locals: &'a [&'a LocalProduct],
    team: Option<&'a TeamAutomaton<'b>>,
    offsets: &'a [u32],
    team_offset: u32,
}

/// The steps from one global state, in buffers reused from state to state:
/// the successors' keys one after another, the marks of each step, and
/// their common duration `t_min`.
#[derive(Default)]
struct Steps {
    keys: Vec<u64>,
    marks: Vec<u64>,
    t_min: u64,
    /// The agents' parts of the successors before their choices.
    base: Vec<u64>,
    /// The live transitions of the arriving agents, one after another.
    choices: Vec<u64>,
    /// Per arriving agent: its index and the range of its choices.
    arriving: Vec<(usize, std::ops::Range<usize>)>,
    /// The choice of each arriving agent in the combination being written.
    odometer: Vec<usize>,
    /// The team's parts of the successors (location, clocks), one after another.
    teams: Vec<u64>,
    team_marks: Vec<u64>,
    fired: Vec<u64>,
}

impl Explorer<'_, '_> {
    /// The words of a state's key.
    fn width(&self) -> usize {
        3 * self.locals.len() + self.team.map_or(0, |t| 1 + t.tba.clocks().len())
    }

    /// Appends the live transitions of agent `i` from local state `v` to `out`.
    fn push_choices(&self, i: usize, v: u32, out: &mut Vec<u64>) {
        let local = self.locals[i];
        let arcs = local.graph.succ[v as usize].iter().enumerate();
        out.extend(
            arcs.filter(|(_, a)| local.is_live(a.to))
                .map(|(k, _)| k as u64),
        );
    }

    /// Initial states: every live initial local state of every agent with
    /// each first transition, `b = 0`, the team in an initial location with
    /// clocks 0.
    fn initial(&self) -> Vec<Vec<u64>> {
        let mut partial: Vec<Vec<u64>> = vec![Vec::new()];
        for (i, local) in self.locals.iter().enumerate() {
            let mut options: Vec<[u64; 3]> = Vec::new();
            for &v in local.graph.initial.iter().filter(|&&v| local.is_live(v)) {
                let mut arcs = Vec::new();
                self.push_choices(i, v, &mut arcs);
                options.extend(arcs.into_iter().map(|a| [u64::from(v), a, 0]));
            }
            partial = partial
                .iter()
                .flat_map(|p| options.iter().map(move |o| [p.as_slice(), o].concat()))
                .collect();
        }
        let team_starts: Vec<Vec<u64>> = match self.team {
            None => vec![Vec::new()],
            Some(t) => t
                .tba
                .initial()
                .iter()
                .map(|l| [vec![u64::from(l.0)], vec![0; t.tba.clocks().len()]].concat())
                .collect(),
        };
        partial
            .iter()
            .flat_map(|p| team_starts.iter().map(move |t| [p.as_slice(), t].concat()))
            .collect()
    }

    /// The steps from `key` into `steps`: every combination of the arriving
    /// agents' next transitions (the first agent's choice varying slowest),
    /// each with every enabled team edge.
    fn successors(&self, key: &[u64], steps: &mut Steps) {
        let n = self.locals.len();
        let arc =
            |i: usize| self.locals[i].graph.succ[key[3 * i] as usize][key[3 * i + 1] as usize];
        let remaining = |i: usize| arc(i).delay - key[3 * i + 2];
        let t_min = (0..n).map(remaining).min().unwrap_or(0);
        steps.t_min = t_min;
        steps.keys.clear();
        steps.marks.clear();
        steps.base.clear();
        steps.base.extend_from_slice(&key[..3 * n]);
        steps.choices.clear();
        steps.arriving.clear();
        let mut agent_marks = 0u64;
        for i in 0..n {
            if remaining(i) == t_min {
                let a = arc(i);
                agent_marks |= a.marks << self.offsets[i];
                steps.base[3 * i] = u64::from(a.to);
                steps.base[3 * i + 2] = 0;
                let start = steps.choices.len();
                self.push_choices(i, a.to, &mut steps.choices);
                steps.arriving.push((i, start..steps.choices.len()));
            } else {
                steps.base[3 * i + 2] += t_min;
            }
        }
        if steps.arriving.iter().any(|(_, r)| r.is_empty()) {
            return;
        }
        steps.teams.clear();
        steps.team_marks.clear();
        match self.team {
            None => steps.team_marks.push(0),
            Some(team) => self.team_steps(team, key, steps),
        }
        let team_width = self.width() - 3 * n;
        steps.odometer.clear();
        steps.odometer.resize(steps.arriving.len(), 0);
        loop {
            for (&(i, ref range), &k) in steps.arriving.iter().zip(&steps.odometer) {
                steps.base[3 * i + 1] = steps.choices[range.start + k];
            }
            for (t, &marks) in steps.team_marks.iter().enumerate() {
                steps.keys.extend_from_slice(&steps.base);
                steps
                    .keys
                    .extend_from_slice(&steps.teams[t * team_width..(t + 1) * team_width]);
                steps.marks.push(agent_marks | marks);
            }
            // The next combination, the last arriving agent's choice fastest.
            let mut j = steps.odometer.len();
            loop {
                if j == 0 {
                    return;
                }
                j -= 1;
                steps.odometer[j] += 1;
                if steps.odometer[j] < steps.arriving[j].1.len() {
                    break;
                }
                steps.odometer[j] = 0;
            }
        }
    }

    /// The team edges enabled on the collective letter of `key`, each with
    /// the team's next location and clocks (advanced by `t_min`) appended to
    /// `steps.teams` and its marks to `steps.team_marks`.
    fn team_steps(&self, team: &TeamAutomaton<'_>, key: &[u64], steps: &mut Steps) {
        let n = self.locals.len();
        let letter = (0..n).fold(0, |m, i| m | team.letters[i][key[3 * i] as usize]);
        let loc = LocId(key[3 * n] as u32);
        let clocks = &key[3 * n + 1..];
        for edge in &team.ticked.by_source[loc.index()] {
            if !team
                .ticked
                .fire_into(loc, edge, letter, clocks, &mut steps.fired)
            {
                continue;
            }
            team.ticked
                .elapse(edge.target, &mut steps.fired, (steps.t_min, team.cap));
            steps.teams.push(u64::from(edge.target.0));
            steps.teams.extend_from_slice(&steps.fired);
            steps.team_marks.push(edge.marks << self.team_offset);
        }
    }
}
