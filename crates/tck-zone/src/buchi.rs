//! Generalized Büchi non-emptiness of the (finite) abstract zone graph: is
//! there a reachable cycle through states carrying every wanted label? The
//! graph is built explicitly (abstract zones compared by equality, never by
//! inclusion, which is unsound for cycles), then Tarjan's algorithm finds its
//! strongly connected components; a non-trivial component (an edge inside)
//! whose states' labels cover every wanted label holds such a cycle, and any
//! such cycle lies in one.

use std::collections::HashMap;

use crate::zone_graph::{State, ZoneGraph};
use crate::{Budget, CheckError};

/// The explicit abstract zone graph: states, successor lists, label masks.
pub struct Explored {
    /// The states, the initial ones first.
    pub states: Vec<State>,
    /// `succ[s]`: the indices of `s`'s successors.
    pub succ: Vec<Vec<usize>>,
    /// Each state's labels among the wanted ones, as a bit mask.
    pub labels: Vec<u64>,
}

/// The bytes one state costs [`explore`]: the state twice (in the list and
/// as the key of the index, each with its DBM, locations and integers), its
/// index entry, its label mask and its successor list without the
/// successors (8 bytes each, counted as [`explore`] finds them, before
/// duplicates are removed, as they are allocated). The hash table's
/// spare capacity is not counted.
pub fn stored_bytes(s: &State) -> usize {
    use std::mem::size_of;
    let dim = s.zone.clocks() + 1;
    let heap = dim * dim * size_of::<crate::dbm::Bound>()
        + (s.locations.len() + s.ints.len()) * size_of::<usize>();
    2 * (size_of::<State>() + heap)
        + size_of::<usize>()
        + size_of::<u64>()
        + size_of::<Vec<usize>>()
}

/// Builds the reachable abstract zone graph, within `budget`
/// ([`CheckError::TooManyStates`] or [`CheckError::OverBudget`] beyond it).
pub fn explore(
    graph: &ZoneGraph,
    wanted: &[String],
    budget: Budget,
) -> Result<Explored, CheckError> {
    let masks = graph.label_masks(wanted);
    let mut index: HashMap<State, usize> = HashMap::new();
    let mut out = Explored {
        states: Vec::new(),
        succ: Vec::new(),
        labels: Vec::new(),
    };
    let mut bytes = 0usize;
    let mut intern = |s: State, out: &mut Explored| -> Result<usize, CheckError> {
        bytes += std::mem::size_of::<usize>();
        if let Some(&i) = index.get(&s) {
            return Ok(i);
        }
        if out.states.len() >= budget.states {
            return Err(CheckError::TooManyStates(budget.states));
        }
        let per_state = stored_bytes(&s);
        bytes += per_state;
        if bytes > budget.bytes {
            return Err(CheckError::OverBudget {
                budget: budget.bytes,
                states: out.states.len(),
                clocks: s.zone.clocks(),
                per_state,
            });
        }
        let i = out.states.len();
        let mask = s
            .locations
            .iter()
            .enumerate()
            .fold(0, |m, (p, &l)| m | masks[p][l]);
        index.insert(s.clone(), i);
        out.states.push(s);
        out.succ.push(Vec::new());
        out.labels.push(mask);
        Ok(i)
    };
    for s in graph.initial() {
        intern(s, &mut out)?;
    }
    let mut next = 0;
    while next < out.states.len() {
        let succ = graph.successors(&out.states[next]);
        let mut targets = Vec::with_capacity(succ.len());
        for s in succ {
            targets.push(intern(s, &mut out)?);
        }
        targets.sort_unstable();
        targets.dedup();
        out.succ[next] = targets;
        next += 1;
    }
    Ok(out)
}

/// Whether some non-trivial strongly connected component covers `full`
/// (iterative Tarjan).
pub fn has_accepting_cycle(g: &Explored, full: u64) -> bool {
    let n = g.states.len();
    const NONE: usize = usize::MAX;
    let mut index = vec![NONE; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::new();
    let mut counter = 0;
    for root in 0..n {
        if index[root] != NONE {
            continue;
        }
        let mut call: Vec<(usize, usize)> = vec![(root, 0)];
        index[root] = counter;
        low[root] = counter;
        counter += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(top) = call.last_mut() {
            let v = top.0;
            if let Some(&w) = g.succ[v].get(top.1) {
                top.1 += 1;
                if index[w] == NONE {
                    index[w] = counter;
                    low[w] = counter;
                    counter += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            call.pop();
            if let Some(&(parent, _)) = call.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut component = Vec::new();
                loop {
                    let w = stack.pop().expect("v is on the stack");
                    on_stack[w] = false;
                    component.push(w);
                    if w == v {
                        break;
                    }
                }
                if accepting(g, &component, full) {
                    return true;
                }
            }
        }
    }
    false
}

fn accepting(g: &Explored, component: &[usize], full: u64) -> bool {
    let nontrivial = component.len() > 1 || g.succ[component[0]].contains(&component[0]);
    nontrivial && component.iter().fold(0, |m, &s| m | g.labels[s]) & full == full
}
