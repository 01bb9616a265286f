//! TChecker exports of the symbolic products (Defs. 5.5, 5.7 and 5.9), so
//! that an independent model checker can confirm emptiness verdicts:
//! `tck-liveness -a couvscc -l LABELS FILE`, with the labels the file's header
//! lists. Each WTS becomes a timed automaton whose transitions take exactly
//! their weight; the agents' and the team's automata keep their clocks, so
//! the checker does the clock reasoning itself (nothing of our explicit
//! products enters the file). Constants are integers of the problem's tick.
//!
//! Per agent `i`, one process:
//! * `start` (initial, urgent) moves to `at<π>_<s>` for each initial pair;
//! * `at<π>_<s>` (urgent: `y_i <= 0`): the agent has just reached `π`, its
//!   automaton is in `s`; for each edge `e` of the automaton from `s` whose
//!   letter constraint `L(π)` satisfies and each WTS transition `t = π → π'`
//!   of weight `w`, an edge to `tr<t>_<s'>_<m>` with `e`'s guard, the source
//!   invariant, the target invariant after the resets, and `e`'s resets;
//! * `tr<t>_<s'>_<m>` (invariant `y_i <= w`) carries the labels `acc<i>_<k>` of
//!   the acceptance sets `m` of `e` (all of them `acc<i>_0` when the automaton
//!   has no set) and moves to `at<π'>_<s'>` at `y_i = w`.
//!
//! The global export adds integer variables `pos<i>` (agent `i`'s WTS state)
//! and `arr` (someone arrived and the team has not read yet), and a team
//! process running the degeneralized team automaton: it reads the collective
//! letter (a condition on the `pos<i>`) when `arr == 1`, strictly after its
//! previous reading (clock `team_z > 0`; the first reading, at time 0, from
//! `team_init`), and agents leave a region only after that reading
//! (`arr == 0`). Interleavings where the team reads before every arrival of
//! an instant deadlock (an agent is urgent but may not leave, and the team may
//! not read twice at one instant), so the infinite runs are exactly the
//! collective runs of Def. 5.2 with the team's letters read once per instant.
//! The team's accepting locations carry the label `team_acc`. Without a team
//! task there is neither team process nor `pos<i>`, `arr`: the global
//! product is then the agents' asynchronous product (Def. 5.7 with the
//! trivial team automaton; before, agents that arrived waited for a team
//! reading that never came, and the file was always empty).
//!
//! Every label of the check command is declared: a label that no transit
//! (or team location) would carry, because its acceptance set is marked by
//! no edge or the team automaton has no accepting location, sits on a
//! location `unreached` without edges (TChecker refuses unknown labels; the
//! answer is then `empty`, as it should be).

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt::Write;

use mitl::tba::automaton::{ClockConstraint, Edge, LetterConstraint, Tba};
use mitl::tba::ticked::edge_marks;
use mitl::tba::{degeneralize, tck, AcceptanceSet};
use mitl::time::Time;
use mitl::wts::StateId;

use crate::problem::{Agent, Options, PlanError, Problem};
use crate::scale::TickScale;
use crate::solve::{automata, check_propositions, tick_scale};

/// A TChecker file of the symbolic products (see [`tck`]): its name, its
/// text and the labels of its acceptance condition.
pub struct TckExport {
    /// `local-<agent>.tck` or `global.tck`.
    pub name: String,
    /// The TChecker system.
    pub text: String,
    /// The labels to pass to `tck-liveness -l`.
    pub labels: Vec<String>,
}

/// The TChecker exports of every local Büchi WTS and of the global one.
///
/// # Errors
/// As [`crate::solve()`] for ill-formed problems and formulas beyond the limits.
pub fn tck_exports(problem: &Problem, options: &Options) -> Result<Vec<TckExport>, PlanError> {
    check_propositions(problem)?;
    let (automata, team) = automata(problem, options)?;
    let scale = tick_scale(problem, automata.iter().chain(&team))?;
    let mut out: Vec<TckExport> = problem
        .agents
        .iter()
        .zip(&automata)
        .map(|(a, tba)| {
            let (text, labels) = local_tck(a, tba, scale);
            TckExport {
                name: format!("local-{}.tck", a.name),
                text,
                labels,
            }
        })
        .collect();
    let (text, labels) = global_tck(&problem.agents, &automata, team.as_ref(), scale);
    out.push(TckExport {
        name: "global.tck".to_string(),
        text,
        labels,
    });
    Ok(out)
}

/// The local Büchi WTS of `agent` with its automaton `tba` (Def. 5.5), times
/// in ticks of `1/scale`; returns the file and the labels to check.
pub fn local_tck(agent: &Agent, tba: &Tba, scale: TickScale) -> (String, Vec<String>) {
    let mut s = String::new();
    let labels = acceptance_labels(0, tba);
    header(
        &mut s,
        &format!("local Büchi WTS of agent {} (Def. 5.5)", agent.name),
        scale,
        &labels,
    );
    let _ = writeln!(s, "system:local_{}\nevent:go", ident(&agent.name));
    agent_process(&mut s, 0, agent, tba, scale, false);
    (s, labels)
}

/// The global Büchi WTS (Defs. 5.7, 5.9) of `agents` with their automata and
/// the team automaton; returns the file and the labels to check.
pub fn global_tck(
    agents: &[Agent],
    automata: &[Tba],
    team: Option<&Tba>,
    scale: TickScale,
) -> (String, Vec<String>) {
    let mut labels: Vec<String> = automata
        .iter()
        .enumerate()
        .flat_map(|(i, t)| acceptance_labels(i, t))
        .collect();
    if team.is_some() {
        labels.push("team_acc".to_string());
    }
    let mut s = String::new();
    header(&mut s, "global Büchi WTS (Defs. 5.7, 5.9)", scale, &labels);
    s.push_str("system:global\nevent:go\n");
    if team.is_some() {
        s.push_str("int:1:0:1:0:arr\n");
        for (i, a) in agents.iter().enumerate() {
            let _ = writeln!(
                s,
                "int:1:0:{}:0:pos{i}",
                a.wts.num_states().saturating_sub(1)
            );
        }
    }
    for (i, (a, tba)) in agents.iter().zip(automata).enumerate() {
        agent_process(&mut s, i, a, tba, scale, team.is_some());
    }
    if let Some(team) = team {
        team_process(&mut s, agents, team, scale);
    }
    (s, labels)
}

fn header(s: &mut String, what: &str, scale: TickScale, labels: &[String]) {
    let _ = writeln!(
        s,
        "# Marmot: {what}; one time unit = {scale} here\n# check: tck-liveness -a couvscc -l {} FILE",
        labels.join(",")
    );
}

/// The labels of agent `i`'s acceptance sets; an automaton without sets
/// accepts every infinite run, so its agent's transits all carry `acc<i>_0`.
fn acceptance_labels(i: usize, tba: &Tba) -> Vec<String> {
    (0..tba.acceptance().len().max(1))
        .map(|k| format!("acc{i}_{k}"))
        .collect()
}

/// One agent's process (see the module docs); `team` adds the team's variables.
fn agent_process(s: &mut String, i: usize, agent: &Agent, tba: &Tba, scale: TickScale, team: bool) {
    let wts = &agent.wts;
    let y = format!("y{i}");
    let _ = writeln!(s, "clock:1:{y}");
    for k in 0..tba.clocks().len() {
        let _ = writeln!(s, "clock:1:a{i}_c{k}");
    }
    let p = format!("agent{i}");
    let _ = writeln!(
        s,
        "# agent {i}: {}\nprocess:{p}\nlocation:{p}:start{{initial: : invariant:{y}<=0}}",
        agent.name
    );
    let mut seen: BTreeSet<(usize, u32)> = BTreeSet::new();
    let mut queue: VecDeque<(usize, u32)> = VecDeque::new();
    // Edges go after every location: TChecker wants both ends declared first.
    let mut lines = String::new();
    for &pi in wts.initial() {
        for &l in tba.initial() {
            let mut act = vec![format!("{y}=0")];
            if team {
                act.extend([format!("pos{i}={}", pi.0), "arr=1".to_string()]);
            }
            let _ = writeln!(
                lines,
                "edge:{p}:start:at{}_{}:go{{do:{}}}",
                pi.0,
                l.0,
                act.join(";")
            );
            if seen.insert((pi.0, l.0)) {
                queue.push_back((pi.0, l.0));
            }
        }
    }
    let mut transits: BTreeSet<(usize, u32, u64)> = BTreeSet::new();
    let mut marked: u64 = 0;
    while let Some((pi, l)) = queue.pop_front() {
        let _ = writeln!(s, "location:{p}:at{pi}_{l}{{invariant:{y}<=0}}");
        for (e_index, e) in tba
            .edges()
            .iter()
            .enumerate()
            .filter(|(_, e)| e.source.0 == l)
        {
            if !e.letter.matches(wts.label(StateId(pi))) {
                continue;
            }
            let Some(mut guard) = edge_guard(tba, e, &|k| format!("a{i}_c{k}"), scale) else {
                continue;
            };
            if team {
                guard.push("arr==0".to_string());
            }
            let mut act: Vec<String> = e
                .resets
                .iter()
                .map(|c| format!("a{i}_c{}=0", c.0))
                .collect();
            act.push(format!("{y}=0"));
            let marks = if tba.acceptance().is_empty() {
                1
            } else {
                edge_marks(tba, e_index)
            };
            for &t in wts.outgoing_indices(StateId(pi)) {
                let tr = &wts.transitions()[t];
                let w = ticks(&tr.weight, scale);
                let transit = format!("tr{t}_{}_{marks}", e.target.0);
                let _ = writeln!(
                    lines,
                    "edge:{p}:at{pi}_{l}:{transit}:go{{{}}}",
                    attrs(&guard, &act)
                );
                if transits.insert((t, e.target.0, marks)) {
                    marked |= marks;
                    let acc: Vec<String> = (0..64)
                        .filter(|k| marks >> k & 1 == 1)
                        .map(|k| format!("acc{i}_{k}"))
                        .collect();
                    let label = if acc.is_empty() {
                        String::new()
                    } else {
                        format!(" : labels:{}", acc.join(","))
                    };
                    let _ = writeln!(s, "location:{p}:{transit}{{invariant:{y}<={w}{label}}}");
                    let mut arrive = vec![format!("{y}=0")];
                    if team {
                        arrive.extend([format!("pos{i}={}", tr.to.0), "arr=1".to_string()]);
                    }
                    let _ = writeln!(
                        lines,
                        "edge:{p}:{transit}:at{}_{}:go{{provided:{y}>={w}&&{y}<={w} : do:{}}}",
                        tr.to.0,
                        e.target.0,
                        arrive.join(";")
                    );
                }
                if seen.insert((tr.to.0, e.target.0)) {
                    queue.push_back((tr.to.0, e.target.0));
                }
            }
        }
    }
    let unmarked: Vec<String> = (0..acceptance_labels(i, tba).len())
        .filter(|k| marked >> k & 1 == 0)
        .map(|k| format!("acc{i}_{k}"))
        .collect();
    if !unmarked.is_empty() {
        let _ = writeln!(s, "location:{p}:unreached{{labels:{}}}", unmarked.join(","));
    }
    s.push_str(&lines);
}

/// The team process over the degeneralized team automaton (see the module docs).
fn team_process(s: &mut String, agents: &[Agent], team: &Tba, scale: TickScale) {
    let team = degeneralize(team);
    for k in 0..team.clocks().len() {
        let _ = writeln!(s, "clock:1:g_c{k}");
    }
    s.push_str("clock:1:team_z\nprocess:team\nlocation:team:team_init{initial:}\n");
    let accepting: BTreeSet<u32> = match team.acceptance().first() {
        Some(AcceptanceSet::Locations(set)) => set.iter().map(|l| l.0).collect(),
        _ => (0..team.locations().len() as u32).collect(),
    };
    for l in 0..team.locations().len() as u32 {
        let label = if accepting.contains(&l) {
            "{labels:team_acc}"
        } else {
            "{}"
        };
        let _ = writeln!(s, "location:team:g{l}{label}");
    }
    if accepting.is_empty() {
        s.push_str("location:team:unreached{labels:team_acc}\n");
    }
    for e in team.edges() {
        let Some(mut guard) = edge_guard(&team, e, &|k| format!("g_c{k}"), scale) else {
            continue;
        };
        guard.push("arr==1".to_string());
        let mut act: Vec<String> = e.resets.iter().map(|c| format!("g_c{}=0", c.0)).collect();
        act.extend(["team_z=0".to_string(), "arr=0".to_string()]);
        for letter in letter_conditions(agents, &e.letter) {
            let mut read = guard.clone();
            read.extend(letter);
            let mut delayed = read.clone();
            delayed.push("team_z>0".to_string());
            let _ = writeln!(
                s,
                "edge:team:g{}:g{}:go{{{}}}",
                e.source.0,
                e.target.0,
                attrs(&delayed, &act)
            );
            if team.initial().contains(&e.source) {
                let _ = writeln!(
                    s,
                    "edge:team:team_init:g{}:go{{{}}}",
                    e.target.0,
                    attrs(&read, &act)
                );
            }
        }
    }
}

/// The collective letter constraint as alternative conjunctions of
/// conditions on the agents' `pos<i>` (TChecker's expressions have no `||`):
/// one per consistent choice of a state holding each required atom (an agent
/// is in one state at a time); none when no choice exists.
fn letter_conditions(agents: &[Agent], letter: &LetterConstraint) -> Vec<Vec<String>> {
    let holders = |atom: &str| -> Vec<(usize, usize)> {
        agents
            .iter()
            .enumerate()
            .flat_map(|(i, a)| {
                (0..a.wts.num_states())
                    .filter(move |&k| a.wts.label(StateId(k)).contains(atom))
                    .map(move |k| (i, k))
            })
            .collect()
    };
    let mut choices: Vec<BTreeMap<usize, usize>> = vec![BTreeMap::new()];
    for atom in &letter.present {
        let h = holders(atom);
        choices = choices
            .iter()
            .flat_map(|c| {
                h.iter().filter_map(move |&(i, k)| {
                    let mut next = c.clone();
                    (*next.entry(i).or_insert(k) == k).then_some(next)
                })
            })
            .collect();
    }
    let absent: BTreeSet<(usize, usize)> = letter
        .absent
        .iter()
        .flat_map(|atom| holders(atom))
        .collect();
    let absent_conditions: Vec<String> =
        absent.iter().map(|(i, k)| format!("pos{i}!={k}")).collect();
    choices
        .into_iter()
        .filter(|c| c.iter().all(|(&i, &k)| !absent.contains(&(i, k))))
        .map(|c| {
            c.iter()
                .map(|(i, k)| format!("pos{i}=={k}"))
                .chain(absent_conditions.iter().cloned())
                .collect()
        })
        .collect()
}

/// The guard of `e` with the invariants folded in ([`tck::edge_guard`]), in
/// the file's clock names; `None` when the target's invariant fails.
fn edge_guard(
    tba: &Tba,
    e: &Edge,
    clock: &dyn Fn(u32) -> String,
    scale: TickScale,
) -> Option<Vec<String>> {
    let guard = tck::edge_guard(tba, e)?;
    Some(guard.iter().map(|c| constraint(c, clock, scale)).collect())
}

fn constraint(c: &ClockConstraint, clock: &dyn Fn(u32) -> String, scale: TickScale) -> String {
    format!(
        "{}{}{}",
        clock(c.clock.0),
        c.cmp.symbol(),
        ticks(&c.bound, scale)
    )
}

fn attrs(guard: &[String], act: &[String]) -> String {
    let mut out = Vec::new();
    if !guard.is_empty() {
        out.push(format!("provided:{}", guard.join("&&")));
    }
    if !act.is_empty() {
        out.push(format!("do:{}", act.join(";")));
    }
    out.join(" : ")
}

fn ticks(t: &Time, scale: TickScale) -> i128 {
    scale
        .ticks(t)
        .expect("the scale covers every time of the problem")
}

/// A TChecker identifier from a user's name.
fn ident(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}
