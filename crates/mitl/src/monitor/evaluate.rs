//! Bottom-up evaluation of a compiled [`Program`] over a [`Trace`]: one
//! vector of truth values per subformula, in the post-order of the program
//! (operands first), each dropped after its last reader.
//!
//! A subformula's vector covers only the leading slots its readers need
//! (demand-driven, computed top-down first): the root needs slot 0, a boolean
//! operator passes its need on, and a temporal operator with a bounded window
//! needs its operands up to the last index within the window of its last
//! needed slot ([`Trace::reach`]); an unbounded one, or one reaching a
//! lasso's cycle, needs them everywhere. So `□_{[0,5]} p` on a million
//! letters reads a handful of them, and `□ (r → ◇_{[0,5]} g)` all.

use super::compile::{Node, Program};
use super::trace::{Scale, Trace, Window};
use super::truth::Truth;
use super::until::until;
use super::MonitorError;
use crate::semantics::Semantics;
use crate::word::Letter;

/// How many leading slots of each node the root's value at slot 0 reads.
fn demand<T: Trace>(
    program: &Program,
    trace: &T,
    windows: &[Option<Window>],
) -> Result<Vec<usize>, MonitorError> {
    // Top-down: users come after their operands.
    let mut need = vec![0usize; program.nodes.len()];
    if let Some(root) = need.get_mut(program.root) {
        *root = 1;
    }
    for (id, node) in program.nodes.iter().enumerate().rev() {
        if need[id] == 0 {
            continue;
        }
        let reach = match windows[id] {
            Some(window) => trace.reach(need[id], window.sup)?,
            None => need[id],
        };
        for operand in node.operands() {
            need[operand] = need[operand].max(reach);
        }
    }
    Ok(need)
}

/// The value of `program`'s root at slot 0 of `trace`, whose slots carry `letters`.
///
/// `O(|φ|·(m + k)·log(m + k))` time, `O(live subformulas·(m + k))` memory.
pub(crate) fn evaluate<T: Trace>(
    program: &Program,
    semantics: Semantics,
    trace: &T,
    letters: &[&Letter],
    scale: Scale,
) -> Result<Truth, MonitorError> {
    let windows: Vec<Option<Window>> = program
        .nodes
        .iter()
        .map(|node| match node {
            Node::Until(interval, _, _) => scale.window(interval).map(Some),
            _ => Ok(None),
        })
        .collect::<Result<_, _>>()?;
    let need = demand(program, trace, &windows)?;
    let mut values: Vec<Vec<Truth>> = Vec::with_capacity(program.nodes.len());
    for (id, node) in program.nodes.iter().enumerate() {
        let n = need[id];
        let v = &values;
        let map = |a: usize, f: fn(Truth) -> Truth| v[a][..n].iter().map(|&x| f(x)).collect();
        let zip = |a: usize, b: usize, f: fn(Truth, Truth) -> Truth| {
            v[a][..n]
                .iter()
                .zip(&v[b][..n])
                .map(|(&x, &y)| f(x, y))
                .collect()
        };
        let value: Vec<Truth> = match node {
            Node::True => vec![Truth::True; n],
            Node::False => vec![Truth::False; n],
            Node::Atom(i) => {
                let name = program.atoms[*i].as_str();
                letters[..n]
                    .iter()
                    .map(|l| Truth::from_bool(l.props.contains(name)))
                    .collect()
            }
            Node::Not(a) => map(*a, Truth::not),
            Node::And(a, b) => zip(*a, *b, Truth::and),
            Node::Or(a, b) => zip(*a, *b, Truth::or),
            Node::Iff(a, b) => zip(*a, *b, Truth::iff),
            Node::Until(_, a, b) => match windows[id] {
                Some(window) => until(trace, window, semantics, &values[*a], &values[*b], n)?,
                None => vec![Truth::Unknown; n],
            },
        };
        values.push(value);
        for operand in node.operands() {
            if program.last_use[operand] == id && operand != program.root {
                values[operand] = Vec::new();
            }
        }
    }
    Ok(values
        .get(program.root)
        .and_then(|v| v.first().copied())
        .unwrap_or(Truth::Unknown))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::Formula;
    use crate::interval::{Interval, Upper};
    use crate::monitor::trace::{FiniteTrace, LassoTrace};
    use crate::time::Time;
    use crate::word::TimedWord;

    fn letters(n: u64) -> Vec<Letter> {
        (0..n)
            .map(|i| Letter::new(["p"], Time::from_integer(i)))
            .collect()
    }

    fn upto(b: u64) -> Interval {
        let bound = Time::from_integer(b);
        Interval::new(
            Time::ZERO,
            true,
            Upper::Finite {
                bound,
                closed: true,
            },
        )
        .expect("legal")
    }

    fn needs<T: Trace>(f: &Formula, trace: &T) -> Vec<usize> {
        let program = Program::compile(f);
        let scale = Scale::new(1);
        let windows: Vec<Option<Window>> = program
            .nodes
            .iter()
            .map(|n| match n {
                Node::Until(i, _, _) => Some(scale.window(i).expect("small")),
                _ => None,
            })
            .collect();
        demand(&program, trace, &windows).expect("small")
    }

    #[test]
    fn bounded_operators_read_only_their_windows() {
        // Letters at 0, 1, 2, …: G[0,5] F[0,2] p reads slots 0..=5, then 0..=7.
        let trace = FiniteTrace::new(&letters(100), Scale::new(1)).expect("small");
        let f = Formula::always(upto(5), Formula::eventually(upto(2), Formula::atom("p")));
        let need = needs(&f, &trace);
        assert_eq!(need.iter().max(), Some(&8), "{need:?}");
        assert_eq!(need.last(), Some(&1));
        // Unbounded: everything.
        let g = Formula::always(Interval::UNBOUNDED, Formula::atom("p"));
        assert_eq!(needs(&g, &trace).iter().max(), Some(&100));
    }

    #[test]
    fn reaching_the_cycle_needs_all_of_it() {
        let w = TimedWord::lasso(
            letters(10),
            vec![Letter::new(["q"], Time::from_integer(10))],
            Time::from_integer(1),
        )
        .expect("valid");
        let trace =
            LassoTrace::new(w.prefix(), w.cycle().expect("lasso"), Scale::new(1)).expect("small");
        let near = Formula::eventually(upto(3), Formula::atom("p"));
        assert_eq!(needs(&near, &trace).iter().max(), Some(&4));
        let far = Formula::eventually(upto(12), Formula::atom("p"));
        assert_eq!(needs(&far, &trace).iter().max(), Some(&11));
    }
}
