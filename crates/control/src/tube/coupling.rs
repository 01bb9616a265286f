//! Tightening of the distance constraints between two agents: each real
//! position stays within its tube radius of the nominal one, so by the
//! triangle inequality `‖x_i − x_j‖ ≤ ‖x̄_i − x̄_j‖ + r_i + r_j` and
//! `‖x_i − x_j‖ ≥ ‖x̄_i − x̄_j‖ − r_i − r_j`. The connectivity constraint
//! `‖x_i − x_j‖ < 𝔡_i` of Problem 4.1 and (4.16) therefore holds when the
//! nominal one uses `𝔡_i − (r_i + r_j)`, and collision avoidance
//! `‖x_i − x_j‖ > 𝔯_i + 𝔯_j` (agents as balls, Section 4.2.2) when it uses
//! `𝔯_i + 𝔯_j + (r_i + r_j)`.

use crate::tube::error::TubeError;

/// The nominal distance bounds of a pair of agents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairDistances {
    /// The nominal agents must stay closer than this (connectivity).
    pub connectivity: f64,
    /// The nominal agents must stay farther than this (collision).
    pub collision: f64,
}

/// Tightens the connectivity distance `𝔡` and the collision distance
/// `𝔯_i + 𝔯_j` by the sum of the two tube radii.
///
/// Errors when no nominal distance satisfies both (Remark 4.8 for the
/// coupled constraints).
pub fn tighten_pair(
    connectivity: f64,
    collision: f64,
    radius_i: f64,
    radius_j: f64,
) -> Result<PairDistances, TubeError> {
    let tubes = radius_i + radius_j;
    let out = PairDistances {
        connectivity: connectivity - tubes,
        collision: collision + tubes,
    };
    if out.connectivity > out.collision {
        Ok(out)
    } else {
        Err(TubeError::PairEmpty {
            connectivity,
            collision,
            tubes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_4_4_pair() {
        // 𝔡 = 5, 𝔯_i = 𝔯_j = 1, tube radii 0.3.
        let p = tighten_pair(5.0, 2.0, 0.3, 0.3).unwrap_or_else(|e| panic!("{e}"));
        assert!((p.connectivity - 4.4).abs() < 1e-12 && (p.collision - 2.6).abs() < 1e-12);
        let e = tighten_pair(3.0, 2.0, 0.3, 0.3).expect_err("must fail");
        assert_eq!(
            e.to_string(),
            "connectivity distance 3 tightened by the tube radii 0.6 = 2.4 is not above the \
             collision distance 2 tightened to 2.6 (short by 0.2)"
        );
    }
}
