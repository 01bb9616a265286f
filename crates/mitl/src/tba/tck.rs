//! TChecker input (`.tck`) printer, so that an independent tool can check the
//! automaton (`tck-liveness -a couvscc -l accepting,div FILE`).
//!
//! The file declares, one per line (`#` starts a comment):
//!
//! ```text
//! system:NAME
//! event:NAME
//! clock:1:NAME
//! int:1:0:1:0:NAME
//! process:NAME
//! location:PROCESS:NAME{ATTR : ATTR …}      ATTR = initial: | labels:L1,L2 | invariant:GUARD
//! edge:PROCESS:SOURCE:TARGET:EVENT{provided:GUARD : do:RESETS}
//! ```
//!
//! with `GUARD` a `&&`-conjunction of `clock OP integer` (`OP` one of
//! `< <= >= >`) or `int==integer`, and `RESETS` a `;`-list of `clock=0` or
//! `int=integer`.
//!
//! Translation of the [`Tba`]:
//!
//! * **Integer constants.** TChecker's constants are integers: every constant
//!   is multiplied by `D`, the lcm of their denominators; one time unit of the
//!   automaton is `D` units of the file (a header comment states `D`).
//! * **One acceptance set.** The automaton is [degeneralized](crate::tba::degeneralize())
//!   and its accepting locations carry the label `accepting`.
//!   (An automaton without accepting locations declares the label on an
//!   extra location `unreached` that no edge reaches: the file stays valid
//!   for TChecker, whose check command names the label, and its language
//!   is empty.)
//! * **Letters** become events, one per distinct letter constraint, named
//!   `letter0`, `letter1`, … (a comment gives each one's constraint).
//! * **Strictly increasing times.** Positions of a timed word have strictly
//!   increasing times; a clock `tba_delay`, reset by every edge, and the guard
//!   `tba_delay>0` on every edge enforce it. The first position may be at time
//!   `0`: a fresh initial location `tba_init` carries copies of the edges
//!   leaving the initial locations, without that guard.
//! * **Invariants** of the automaton are folded into the guards (the source's
//!   on the edge, the target's after the resets), as the reading convention
//!   of [`Tba`] evaluates them at the edges only.
//! * **Divergence (non-Zeno) and progress.** A second process `div` with
//!   clock `div_z` alternates `div0 → div1` (guard `div_z>=D`, reset `div_z`)
//!   and `div1 → div0`; `div1` has the label `div` and the invariant
//!   `div_z<=0`, so no time passes there. Every edge of the automaton sets the
//!   integer `tba_moved` to 1, and `div1 → div0` needs it and clears it. A run
//!   visiting `accepting` and `div` infinitely often therefore lets a time
//!   unit pass and moves the automaton between any two visits of `div`: time
//!   diverges, and the automaton can neither stop in an accepting location
//!   nor loop without time passing (`tba_delay`), which a label on a location
//!   alone would allow.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::tba::automaton::{AcceptanceSet, ClockConstraint, Edge, LetterConstraint, Tba};
use crate::tba::degeneralize::degeneralize;
use crate::time::{common_denominator, Time};

/// Why a TBA cannot be printed for TChecker.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the automaton's constants overflow a common integer scale")]
pub struct TckError;

/// The automaton as a TChecker system named `name` (see the module docs).
///
/// # Errors
/// [`TckError`] when the constants cannot be scaled to integers in `i128`.
pub fn to_tck(tba: &Tba, name: &str) -> Result<String, TckError> {
    let tba = degeneralize(tba);
    let constants: Vec<_> = tba.constants().collect();
    let d = common_denominator(&constants).ok_or(TckError)?;
    let mut letters: BTreeMap<&LetterConstraint, usize> = BTreeMap::new();
    for e in tba.edges() {
        let n = letters.len();
        letters.entry(&e.letter).or_insert(n);
    }
    let mut s = format!(
        "# MITL -> TBA (Def. 2.15), degeneralized; one time unit = {d} here\nsystem:{name}\n"
    );
    let mut sorted: Vec<_> = letters.iter().collect();
    sorted.sort_by_key(|(_, &i)| i);
    for (l, i) in &sorted {
        let _ = writeln!(s, "# letter{i}: {l}\nevent:letter{i}");
    }
    s.push_str("event:div_tick\nevent:div_tock\n");
    for c in tba.clocks() {
        let _ = writeln!(s, "clock:1:{c}");
    }
    s.push_str(
        "clock:1:tba_delay\nclock:1:div_z\nint:1:0:1:0:tba_moved\n\
         process:tba\nlocation:tba:tba_init{initial:}\n",
    );
    let accepting = match tba.acceptance().first() {
        Some(AcceptanceSet::Locations(set)) => set.clone(),
        _ => Default::default(),
    };
    for (i, desc) in tba.locations().iter().enumerate() {
        let label = if accepting.iter().any(|l| l.index() == i) {
            "{labels:accepting}"
        } else {
            "{}"
        };
        let _ = writeln!(s, "# l{i}: {desc}\nlocation:tba:l{i}{label}");
    }
    if accepting.is_empty() {
        // The check command names `accepting`: declare it on a location no
        // edge reaches, so that the file is valid and its language empty.
        s.push_str("# no accepting location: the label on an unreachable one\nlocation:tba:unreached{labels:accepting}\n");
    }
    for e in tba.edges() {
        let event = letters[&e.letter];
        let source = format!("l{}", e.source.index());
        edge_line(&mut s, &tba, e, &source, event, d, true)?;
        if tba.initial().contains(&e.source) {
            edge_line(&mut s, &tba, e, "tba_init", event, d, false)?;
        }
    }
    let _ = write!(
        s,
        "process:div\nlocation:div:div0{{initial:}}\nlocation:div:div1{{labels:div : invariant:div_z<=0}}\n\
         edge:div:div0:div1:div_tick{{provided:div_z>={d} : do:div_z=0}}\n\
         edge:div:div1:div0:div_tock{{provided:tba_moved==1 : do:tba_moved=0}}\n"
    );
    Ok(s)
}

fn edge_line(
    s: &mut String,
    tba: &Tba,
    e: &Edge,
    source: &str,
    event: usize,
    d: i128,
    delayed: bool,
) -> Result<(), TckError> {
    let Some(guard) = edge_guard(tba, e) else {
        return Ok(());
    };
    let mut guard: Vec<String> = guard
        .iter()
        .map(|c| constraint(tba, c, d))
        .collect::<Result<_, _>>()?;
    if delayed {
        guard.push("tba_delay>0".to_string());
    }
    let mut resets: Vec<String> = e
        .resets
        .iter()
        .map(|c| format!("{}=0", tba.clocks()[c.index()]))
        .collect();
    resets.extend(["tba_delay=0".to_string(), "tba_moved=1".to_string()]);
    let mut attrs = Vec::new();
    if !guard.is_empty() {
        attrs.push(format!("provided:{}", guard.join("&&")));
    }
    attrs.push(format!("do:{}", resets.join(";")));
    let _ = writeln!(
        s,
        "edge:tba:{source}:l{}:letter{event}{{{}}}",
        e.target.index(),
        attrs.join(" : ")
    );
    Ok(())
}

/// The guard of `e` with the source's invariant and the target's invariant
/// after the resets (constraints on reset clocks decided on 0); `None` when
/// the target's invariant fails on a reset clock.
pub fn edge_guard<'a>(tba: &'a Tba, e: &'a Edge) -> Option<Vec<&'a ClockConstraint>> {
    let mut guard: Vec<&ClockConstraint> = e.guard.iter().chain(tba.invariant(e.source)).collect();
    for c in tba.invariant(e.target) {
        if !e.resets.contains(&c.clock) {
            guard.push(c);
        } else if !c.cmp.holds(Time::ZERO, c.bound) {
            return None;
        }
    }
    Some(guard)
}

fn constraint(tba: &Tba, c: &ClockConstraint, d: i128) -> Result<String, TckError> {
    let v = c.bound.to_ticks(d).ok_or(TckError)?;
    Ok(format!(
        "{}{}{v}",
        tba.clocks()[c.clock.index()],
        c.cmp.symbol()
    ))
}
