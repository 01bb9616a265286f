//! Strongly connected components (Tarjan, iterative) and the generalized
//! Büchi emptiness test on them.

use super::Graph;

/// Tarjan's strongly connected components, iteratively: the component of
/// each vertex. Components are numbered in reverse topological order (a
/// component's successors have smaller numbers).
pub fn tarjan(graph: &Graph) -> Vec<usize> {
    const NONE: usize = usize::MAX;
    let succ = &graph.succ;
    let n = succ.len();
    let (mut index, mut low, mut comp) = (vec![NONE; n], vec![0; n], vec![NONE; n]);
    let (mut stack, mut on_stack) = (Vec::new(), vec![false; n]);
    let (mut counter, mut comps) = (0, 0);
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
        while let Some(&mut (v, ref mut i)) = call.last_mut() {
            if let Some(arc) = succ[v].get(*i) {
                let w = arc.to as usize;
                *i += 1;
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
            if let Some(&(u, _)) = call.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == index[v] {
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    comp[w] = comps;
                    if w == v {
                        break;
                    }
                }
                comps += 1;
            }
        }
    }
    comp
}

/// For each component of `comp` (as numbered by [`tarjan`]), whether its
/// internal arcs exist and together meet every set of `full`: exactly the
/// components in which an infinite path can meet every acceptance set
/// infinitely often (generalized Büchi acceptance).
pub fn accepting_components(graph: &Graph, comp: &[usize], full: u64) -> Vec<bool> {
    let count = comp.iter().max().map_or(0, |m| m + 1);
    let mut met: Vec<Option<u64>> = vec![None; count];
    for (v, arcs) in graph.succ.iter().enumerate() {
        for arc in arcs.iter().filter(|a| comp[a.to as usize] == comp[v]) {
            let m = met[comp[v]].get_or_insert(0);
            *m |= arc.marks;
        }
    }
    met.into_iter()
        .map(|m| m.is_some_and(|m| m & full == full))
        .collect()
}

/// Whether each vertex can reach a component of [`accepting_components`]
/// (for `full`): the vertices that can still lie on an accepting run.
pub fn can_reach_accepting(graph: &Graph, full: u64) -> Vec<bool> {
    let comp = tarjan(graph);
    let accepting = accepting_components(graph, &comp, full);
    let mut pred: Vec<Vec<u32>> = vec![Vec::new(); graph.num_vertices()];
    for (v, arcs) in graph.succ.iter().enumerate() {
        for a in arcs {
            pred[a.to as usize].push(v as u32);
        }
    }
    let mut live: Vec<bool> = comp.iter().map(|&c| accepting[c]).collect();
    let mut stack: Vec<u32> = (0..live.len() as u32)
        .filter(|&v| live[v as usize])
        .collect();
    while let Some(v) = stack.pop() {
        for &p in &pred[v as usize] {
            if !live[p as usize] {
                live[p as usize] = true;
                stack.push(p);
            }
        }
    }
    live
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::Arc;

    fn graph(edges: &[(u32, u32, u64)], n: usize) -> Graph {
        let mut g = Graph {
            succ: vec![Vec::new(); n],
            initial: vec![0],
        };
        for &(a, b, marks) in edges {
            g.succ[a as usize].push(Arc {
                to: b,
                delay: 1,
                marks,
            });
        }
        g
    }

    #[test]
    fn tarjan_finds_cycles_and_singletons() {
        let g = graph(&[(0, 1, 0), (1, 2, 0), (2, 1, 0), (2, 3, 0)], 4);
        let c = tarjan(&g);
        assert_eq!(c[1], c[2]);
        assert_ne!(c[0], c[1]);
        assert_ne!(c[3], c[1]);
        assert!(c[3] < c[1], "successor components are numbered first");
    }

    #[test]
    fn accepting_components_need_every_set_inside() {
        // Set 0 on the cycle 1-2, set 1 only on the arc leaving it.
        let g = graph(&[(0, 1, 0), (1, 2, 1), (2, 1, 0), (2, 3, 2), (3, 3, 2)], 4);
        let c = tarjan(&g);
        let acc = accepting_components(&g, &c, 0b11);
        assert!(!acc[c[1]] && !acc[c[3]] && !acc[c[0]]);
        let acc = accepting_components(&g, &c, 0b01);
        assert!(acc[c[1]] && !acc[c[0]]);
        let acc = accepting_components(&g, &c, 0);
        assert!(acc[c[3]], "a self-loop is a cycle");
        assert!(!acc[c[0]], "a vertex without internal arcs is no cycle");
    }
}
