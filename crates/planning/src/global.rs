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

use mitl::graph::{Arc, Graph, StateMap};
use mitl::tba::automaton::{LocId, Tba};
use mitl::tba::ticked::{atom_mask, Ticked};
use mitl::wts::Wts;

use crate::budget::{
    alloc_bytes, graph_bytes, table_bytes, table_growth, vec_bytes, vec_growth, Budget, Exceeded,
};
use crate::local::{intern, LocalProduct};
use crate::scale::{ticks, TickScale};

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
    /// Each state's key: per agent `(q_i, transition, b_i)`, then the team's location and clocks.
    keys: Vec<Box<[u64]>>,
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
        let mut ids: StateMap<Box<[u64]>, u32> = StateMap::default();
        let mut keys: Vec<Box<[u64]>> = Vec::new();
        let mut graph = Graph::default();
        // The local products read throughout, and the bytes owned by the
        // stored keys (two copies each) and arc lists.
        let fixed: usize = locals.iter().map(|l| graph_bytes(&l.graph)).sum();
        let mut heap = 0usize;
        let mut fanout = 1;
        for k in explorer.initial() {
            let id = intern(&mut ids, &mut keys, k);
            if !graph.initial.contains(&id) {
                graph.initial.push(id);
            }
        }
        let mut next = 0;
        while next < keys.len() {
            let mut arcs = Vec::new();
            for (k, delay, marks) in explorer.successors(&keys[next]) {
                let before = keys.len();
                let key = alloc_bytes(vec_bytes::<u64>(k.len()));
                let to = intern(&mut ids, &mut keys, k);
                if keys.len() > before {
                    heap += 2 * key;
                }
                arcs.push(Arc { to, delay, marks });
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
            let held = fixed
                + table_bytes::<Box<[u64]>, u32>(ids.capacity())
                + vec_bytes::<Box<[u64]>>(keys.capacity())
                + vec_bytes::<Vec<Arc>>(graph.succ.capacity())
                + heap;
            let growth = table_growth::<Box<[u64]>, u32>(ids.len(), ids.capacity(), fanout)
                + vec_growth::<Box<[u64]>>(keys.len(), keys.capacity(), fanout)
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
            keys,
            agents: locals.len(),
        })
    }

    /// Agent `i`'s part of state `v`.
    pub fn agent(&self, v: u32, i: usize) -> AgentPart {
        let k = &self.keys[v as usize];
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
        let keys = states
            .iter()
            .map(|&s| self.keys[s as usize].clone())
            .collect();
        GlobalProduct {
            graph,
            keys,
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

impl Explorer<'_, '_> {
    /// The live transitions of agent `i` from local state `v`.
    fn choices(&self, i: usize, v: u32) -> Vec<u64> {
        let local = self.locals[i];
        local.graph.succ[v as usize]
            .iter()
            .enumerate()
            .filter(|(_, a)| local.is_live(a.to))
            .map(|(k, _)| k as u64)
            .collect()
    }

    /// Initial states: every live initial local state of every agent with
    /// each first transition, `b = 0`, the team in an initial location with
    /// clocks 0.
    fn initial(&self) -> Vec<Box<[u64]>> {
        let mut partial: Vec<Vec<u64>> = vec![Vec::new()];
        for (i, local) in self.locals.iter().enumerate() {
            let options: Vec<[u64; 3]> = local
                .graph
                .initial
                .iter()
                .filter(|&&v| local.is_live(v))
                .flat_map(|&v| {
                    self.choices(i, v)
                        .into_iter()
                        .map(move |a| [u64::from(v), a, 0])
                })
                .collect();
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
            .flat_map(|p| {
                team_starts
                    .iter()
                    .map(move |t| [p.as_slice(), t].concat().into_boxed_slice())
            })
            .collect()
    }

    /// The steps from `key`: `(successor key, t_min in ticks, marks)`.
    fn successors(&self, key: &[u64]) -> Vec<(Box<[u64]>, u64, u64)> {
        let n = self.locals.len();
        let remaining = |i: usize| {
            let local = self.locals[i];
            local.graph.succ[key[3 * i] as usize][key[3 * i + 1] as usize].delay - key[3 * i + 2]
        };
        let t_min = (0..n).map(remaining).min().unwrap_or(0);
        let mut agent_marks = 0u64;
        let mut base: Vec<u64> = key[..3 * n].to_vec();
        let mut arriving = Vec::new();
        for i in 0..n {
            if remaining(i) == t_min {
                let local = self.locals[i];
                let arc = local.graph.succ[key[3 * i] as usize][key[3 * i + 1] as usize];
                agent_marks |= arc.marks << self.offsets[i];
                base[3 * i] = u64::from(arc.to);
                base[3 * i + 2] = 0;
                arriving.push((i, self.choices(i, arc.to)));
            } else {
                base[3 * i + 2] += t_min;
            }
        }
        let mut agents: Vec<Vec<u64>> = vec![base];
        for (i, options) in &arriving {
            agents = agents
                .iter()
                .flat_map(|b| {
                    options.iter().map(move |&a| {
                        let mut c = b.clone();
                        c[3 * i + 1] = a;
                        c
                    })
                })
                .collect();
        }
        let teams: Vec<(Vec<u64>, u64)> = match self.team {
            None => vec![(Vec::new(), 0)],
            Some(team) => self.team_steps(team, key, t_min),
        };
        let mut out = Vec::with_capacity(agents.len() * teams.len());
        for a in &agents {
            for (t, team_marks) in &teams {
                let k: Box<[u64]> = a.iter().chain(t).copied().collect();
                out.push((k, t_min, agent_marks | team_marks));
            }
        }
        out
    }

    /// The team edges enabled on the collective letter of `key`, each with
    /// the team's next location and clocks (advanced by `t_min`) and marks.
    fn team_steps(
        &self,
        team: &TeamAutomaton<'_>,
        key: &[u64],
        t_min: u64,
    ) -> Vec<(Vec<u64>, u64)> {
        let n = self.locals.len();
        let letter = (0..n).fold(0, |m, i| m | team.letters[i][key[3 * i] as usize]);
        let loc = LocId(key[3 * n] as u32);
        let clocks = &key[3 * n + 1..];
        team.ticked.by_source[loc.index()]
            .iter()
            .filter_map(|edge| {
                let v = team
                    .ticked
                    .step(loc, edge, letter, clocks, (t_min, team.cap))?;
                let next = [vec![u64::from(edge.target.0)], v].concat();
                Some((next, edge.marks << self.team_offset))
            })
            .collect()
    }
}
