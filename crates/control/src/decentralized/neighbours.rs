//! The neighbour sets of Section 4.2.2, fixed at `t = 0`:
//! `N_i = { j ≠ i : ‖x_i(0) − x_j(0)‖₂ < 𝔡_i }`.
//!
//! The sets need not be symmetric (the sensing radii may differ); the
//! coupling constraints of (4.16) are imposed by agent `i` against every
//! `j ∈ N_i`.

/// The neighbour sets `N_i` from the initial positions and the sensing
/// radii `𝔡_i` (Section 4.2.2), each sorted by label.
///
/// # Panics
/// When `positions` and `sensing` differ in length or the positions differ in dimension.
pub fn neighbour_sets(positions: &[Vec<f64>], sensing: &[f64]) -> Vec<Vec<usize>> {
    assert_eq!(
        positions.len(),
        sensing.len(),
        "neighbour_sets: one sensing radius per agent"
    );
    (0..positions.len())
        .map(|i| {
            (0..positions.len())
                .filter(|&j| j != i && distance(&positions[i], &positions[j]) < sensing[i])
                .collect()
        })
        .collect()
}

/// `‖a − b‖₂`.
///
/// # Panics
/// When the lengths differ.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(
        a.len(),
        b.len(),
        "distance: positions of different dimensions"
    );
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Section 4.4: `𝔡 = 5` gives `N_1 = N_3 = {2}`, `N_2 = {1, 3}`.
    #[test]
    fn section_4_4_sets() {
        let x = [vec![-3.0, 2.9], vec![-2.5, -0.2], vec![-2.9, -4.0]];
        assert_eq!(
            neighbour_sets(&x, &[5.0; 3]),
            vec![vec![1], vec![0, 2], vec![1]]
        );
        // Asymmetric radii give asymmetric sets.
        assert_eq!(
            neighbour_sets(&x, &[3.2, 1.0, 5.0]),
            vec![vec![1], vec![], vec![1]]
        );
    }
}
