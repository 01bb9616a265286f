//! Graphviz (DOT) printer of a [`Tba`]: locations as nodes (initial ones with
//! an incoming arrow), edges labelled `letter | guard | resets`, acceptance
//! sets as `{0,1}` marks on edges and double circles on locations.

use std::fmt::Write;

use crate::tba::automaton::{AcceptanceSet, ClockConstraint, Tba};

/// The automaton in the DOT language.
pub fn to_dot(tba: &Tba) -> String {
    let mut s = String::from("digraph tba {\n  rankdir=LR;\n  node [shape=circle];\n");
    for (i, name) in tba.locations().iter().enumerate() {
        let accepting = tba
            .acceptance()
            .iter()
            .any(|a| matches!(a, AcceptanceSet::Locations(l) if l.iter().any(|x| x.index() == i)));
        let shape = if accepting {
            ", shape=doublecircle"
        } else {
            ""
        };
        let _ = writeln!(s, "  l{i} [label=\"l{i}\\n{}\"{shape}];", escape(name));
    }
    for (k, l) in tba.initial().iter().enumerate() {
        let _ = writeln!(s, "  init{k} [shape=point];\n  init{k} -> l{};", l.index());
    }
    for (e, edge) in tba.edges().iter().enumerate() {
        let marks: Vec<String> = tba
            .acceptance()
            .iter()
            .enumerate()
            .filter(|(_, a)| matches!(a, AcceptanceSet::Edges(set) if set.contains(&e)))
            .map(|(i, _)| i.to_string())
            .collect();
        let mut label = format!(
            "{} | {} | {}",
            edge.letter,
            guard_text(tba, &edge.guard),
            resets_text(tba, edge)
        );
        if !marks.is_empty() {
            label += &format!(" {{{}}}", marks.join(","));
        }
        let _ = writeln!(
            s,
            "  l{} -> l{} [label=\"{}\"];",
            edge.source.index(),
            edge.target.index(),
            escape(&label)
        );
    }
    s.push_str("}\n");
    s
}

/// `x <= 2 && y > 1/2`, or `true`.
pub fn guard_text(tba: &Tba, guard: &[ClockConstraint]) -> String {
    if guard.is_empty() {
        return "true".to_string();
    }
    let parts: Vec<String> = guard
        .iter()
        .map(|c| {
            format!(
                "{} {} {}",
                tba.clocks()[c.clock.index()],
                c.cmp.symbol(),
                c.bound
            )
        })
        .collect();
    parts.join(" && ")
}

fn resets_text(tba: &Tba, edge: &crate::tba::automaton::Edge) -> String {
    let names: Vec<&str> = edge
        .resets
        .iter()
        .map(|c| tba.clocks()[c.index()].as_str())
        .collect();
    format!("{{{}}}", names.join(","))
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}
