//! The neighbours of one solve: each one's predicted positions and the
//! distances (4.16) the agent keeps from it over the horizon, the
//! collision bound `‖p_i − p_j‖ ≥ min_distance` and the connectivity bound
//! `‖p_i − p_j‖ ≤ max_distance`, at the instants `k = 1, …, K` its
//! trajectory covers ([`Neighbour`]; `K = N` for a whole prediction).

use control::nmpc::Neighbour;

use crate::Error;

/// One neighbour as given.
#[derive(Clone, Debug, PartialEq)]
pub struct NeighbourSpec {
    /// Its positions at `k = 0, …, K`, `1 ≤ K ≤ N`, row after row.
    pub positions: Vec<f64>,
    /// The collision bound, if any.
    pub min_distance: Option<f64>,
    /// The connectivity bound, if any.
    pub max_distance: Option<f64>,
}

/// `given` checked against a DFHOCP of horizon `steps` whose positions
/// have `dim` components and a cache for at most `capacity` neighbours.
///
/// # Errors
/// More neighbours than `capacity`, positions not `K + 1` rows of `dim`
/// with `1 ≤ K ≤ N`, or not finite, a distance not positive and finite,
/// or `min_distance ≥ max_distance`; each named `neighbours[j]`.
pub fn checked<'a>(
    given: &'a [NeighbourSpec],
    steps: usize,
    dim: usize,
    capacity: usize,
) -> Result<Vec<Neighbour<'a>>, Error> {
    if given.len() > capacity {
        return Err(Error(format!(
            "neighbours: {} given, the Nmpc was built for at most {capacity} (its `neighbours`)",
            given.len()
        )));
    }
    given
        .iter()
        .enumerate()
        .map(|(j, nb)| one(nb, steps, dim).map_err(|e| Error(format!("neighbours[{j}]: {e}"))))
        .collect()
}

fn one(nb: &NeighbourSpec, steps: usize, dim: usize) -> Result<Neighbour<'_>, String> {
    let rows = nb.positions.len() / dim.max(1);
    if !nb.positions.len().is_multiple_of(dim.max(1)) || !(2..=steps + 1).contains(&rows) {
        return Err(format!(
            "positions has {} numbers: need K + 1 rows of {dim}, 1 <= K <= {steps}",
            nb.positions.len()
        ));
    }
    if let Some(i) = nb.positions.iter().position(|x| !x.is_finite()) {
        return Err(format!("positions[{i}] is {}, not finite", nb.positions[i]));
    }
    for (what, d) in [
        ("min_distance", nb.min_distance),
        ("max_distance", nb.max_distance),
    ] {
        if let Some(d) = d.filter(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(format!("{what} is {d}: need a positive finite distance"));
        }
    }
    if let (Some(lo), Some(hi)) = (nb.min_distance, nb.max_distance) {
        if lo >= hi {
            return Err(format!(
                "min_distance {lo} is not below max_distance {hi}: no position keeps both"
            ));
        }
    }
    Ok(Neighbour {
        positions: &nb.positions,
        min_distance: nb.min_distance,
        max_distance: nb.max_distance,
    })
}
