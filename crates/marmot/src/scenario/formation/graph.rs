//! The communication graph (given edges or the sensing rule of Section 3.3.1)
//! and each edge's constants, with data notes where the file departs from
//! what the thesis derives.

use control::formation::graph::Graph;
use control::formation::performance::{c_col, c_con};
use control::formation::EdgeSpec;

use super::raw::{RawFormation, RawScenario};
use super::team::{GivenEdge, Team};
use crate::input::{Located, Source};

/// The given edges (1-based in the file), or those of the sensing rule; a
/// data note when both exist and differ.
pub(super) fn read_graph(
    source: &Source,
    team: &Team,
    notes: &mut Vec<String>,
) -> Result<Graph, Located> {
    let positions: Vec<[f64; 3]> = team.initial.iter().map(|a| a.position).collect();
    let sensed = Graph::from_sensing(&positions, &team.sensing);
    let Some(given) = &team.edges else {
        return Ok(sensed);
    };
    let n = positions.len();
    let mut list = Vec::new();
    for GivenEdge { pair, span, .. } in given {
        if pair[0] == 0 || pair[1] == 0 || pair[0] > n || pair[1] > n {
            return Err(source.error_at(
                span.clone(),
                format!(
                    "edge {{{}, {}}}: agents are labelled 1..{n}",
                    pair[0], pair[1]
                ),
            ));
        }
        list.push([pair[0] - 1, pair[1] - 1]);
    }
    let graph = Graph::new(n, list)
        .map_err(|e| source.error_at(team.spans.edges_key.clone(), e.to_string()))?;
    let key = |g: &Graph| {
        let mut v: Vec<[usize; 2]> = g
            .edges()
            .iter()
            .map(|e| [e[0].min(e[1]), e[0].max(e[1])])
            .collect();
        v.sort();
        v
    };
    if key(&sensed) != key(&graph) {
        let tree = match sensed.check_tree() {
            Ok(()) => "a tree".to_string(),
            Err(e) => format!("not a tree: {e}"),
        };
        notes.push(format!(
            "the sensing radii give the edges {} at t = 0 (Section 3.3.1), {tree}; the file gives {}: using the edges given in the file",
            edge_list(sensed.edges()),
            edge_list(graph.edges())
        ));
    }
    Ok(graph)
}

/// [`edge_list`] of the first 12 edges, then `...`.
pub(super) fn edge_list_short(edges: &[[usize; 2]]) -> String {
    match edges.len() {
        0..=12 => edge_list(edges),
        _ => format!("{} ...", edge_list(&edges[..12])),
    }
}

/// `{1, 2} {2, 3}` from 0-based edges.
fn edge_list(edges: &[[usize; 2]]) -> String {
    let parts: Vec<String> = edges
        .iter()
        .map(|e| format!("{{{}, {}}}", e[0] + 1, e[1] + 1))
        .collect();
    parts.join(" ")
}

/// Each edge's [`EdgeSpec`]: its own `d_des`/`q_des` or those of `[formation]`,
/// the bounds and constants given or derived as in (3.12).
pub(super) fn edge_specs(
    source: &Source,
    raw: &RawScenario,
    team: &Team,
    graph: &Graph,
    notes: &mut Vec<String>,
) -> Result<Vec<EdgeSpec>, Located> {
    let f = raw.formation.get_ref();
    let p = raw.performance.get_ref();
    let mut mismatch = Mismatches::default();
    let mut specs = Vec::new();
    for (k, &[l, m]) in graph.edges().iter().enumerate() {
        let given = team.edges.as_ref().and_then(|e| e.get(k));
        let d_des = given.and_then(|g| g.d_des).unwrap_or(f.d_des);
        if !(d_des.is_finite() && d_des > 0.0) {
            let span = given.map_or(raw.formation.span(), |g| g.span.clone());
            return Err(source.error_at(span, format!("d_des must be positive, got {d_des}")));
        }
        let q_des = given.and_then(|g| g.q_des).unwrap_or(f.q_des.map(|q| q.0));
        specs.push({
            let d_col_thesis = team.radii[l] + team.radii[m];
            let d_con_thesis = team.sensing[l].min(team.sensing[m]);
            let d_col = f.d_col.unwrap_or(d_col_thesis);
            let d_con = f.d_con.unwrap_or(d_con_thesis);
            mismatch.d_col |= differs(d_col, d_col_thesis);
            mismatch.d_con |= differs(d_con, d_con_thesis);
            let c_col_312 = c_col(d_des, d_col);
            let c_con_312 = c_con(d_des, d_con);
            let cc = f.c_col.unwrap_or(c_col_312);
            let cn = f.c_con.unwrap_or(c_con_312);
            mismatch.c_col |= differs(cc, c_col_312);
            mismatch.c_con |= differs(cn, c_con_312);
            EdgeSpec {
                d_des,
                q_des,
                d_col,
                d_con,
                c_col: cc,
                c_con: cn,
                rho_p_inf: p.rho_p_inf,
                l_p: p.l_p,
                rho_q0: p.rho_q0.0,
                rho_q_inf: p.rho_q_inf.0,
                l_q: p.l_q,
            }
        });
    }
    mismatch.notes(f, notes);
    Ok(specs)
}

/// Which given constants differ from the ones the thesis derives.
#[derive(Default)]
struct Mismatches {
    d_col: bool,
    d_con: bool,
    c_col: bool,
    c_con: bool,
}

impl Mismatches {
    fn notes(&self, f: &RawFormation, notes: &mut Vec<String>) {
        if self.d_col {
            notes.push(format!(
                "d_col = {} differs from r_l + r_m (Section 3.3.1) on some edges: using d_col = {}",
                f.d_col.unwrap_or(0.0),
                f.d_col.unwrap_or(0.0)
            ));
        }
        if self.d_con {
            notes.push(format!("d_con = {} differs from min(sensing_l, sensing_m) (Section 3.3.1) on some edges: using d_con = {}", f.d_con.unwrap_or(0.0), f.d_con.unwrap_or(0.0)));
        }
        if self.c_col {
            notes.push(format!(
                "C_col = {} differs from (3.12a) d_des^2 - d_col^2 on some edges: using the given value",
                f.c_col.unwrap_or(0.0)
            ));
        }
        if self.c_con {
            notes.push(format!(
                "C_con = {} differs from (3.12b) d_con^2 - d_des^2 on some edges: using the given value",
                f.c_con.unwrap_or(0.0)
            ));
        }
    }
}

fn differs(a: f64, b: f64) -> bool {
    (a - b).abs() > 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Section 3.3.1 asks `sensing_i > max_{i,j}(r_i + r_j)`.
pub(super) fn sensing_note(team: &Team, notes: &mut Vec<String>) {
    let mut r = team.radii.clone();
    r.sort_by(f64::total_cmp);
    let widest = r.iter().rev().take(2).sum::<f64>();
    if let Some((i, s)) = team.sensing.iter().enumerate().find(|(_, &s)| s <= widest) {
        notes.push(format!(
            "agent {}: sensing radius {s} is not above max(r_i + r_j) = {widest} (Section 3.3.1)",
            i + 1
        ));
    }
}
