//! The RoI-avoidance constraints of (7.8c) and (7.9),
//! `B(x̄_i(s), 𝔯_i) ∩ (R \ {R_{i,s}, R_{i,d}}) = ∅`, written as the DFHOCP's
//! collision constraint against a *static* neighbour: the RoI centre `y_z`
//! held over the horizon with `min_distance = 𝔯_i + p_z + margin`. No solver
//! change is needed; the margin covers the chords between the prediction
//! instants at which the solver imposes the constraint.
//!
//! Only the RoI that can matter within one horizon are passed when a reach
//! is given (see [`RoiObstacles::matters`]); passing all of them is always
//! correct and only costlier.

use control::nmpc::Neighbour;

use crate::ids::RoiId;
use crate::workspace::{distance, Workspace};

/// Every RoI of a workspace as a static neighbour of one robot class.
#[derive(Clone, Debug)]
pub(crate) struct RoiObstacles {
    /// The centre `y_z` held at `k = 0, …, N`, per RoI.
    held: Vec<Vec<f64>>,
    /// `𝔯_i + p_z + margin`, per RoI.
    min_distance: Vec<f64>,
    /// The largest distance the robot covers in one horizon, if known.
    reach: Option<f64>,
}

impl RoiObstacles {
    /// The obstacles for a robot of radius `radius` and a horizon of
    /// `steps` steps.
    pub(crate) fn new(
        ws: &Workspace,
        radius: f64,
        steps: usize,
        margin: f64,
        reach: Option<f64>,
    ) -> RoiObstacles {
        RoiObstacles {
            held: ws
                .rois()
                .iter()
                .map(|r| r.centre.repeat(steps + 1))
                .collect(),
            min_distance: ws
                .rois()
                .iter()
                .map(|r| radius + r.radius + margin)
                .collect(),
            reach,
        }
    }

    /// Whether RoI `z` can constrain a horizon starting at position `x`:
    /// always without a reach; with a reach `ρ`, when
    /// `‖x − y_z‖ − (𝔯 + p_z + margin) < 1.1 ρ + 10⁻⁶` (10% slack on the
    /// reach). A RoI farther away cannot be met by any trajectory the
    /// solver considers (the input box bounds the speed), so leaving it
    /// out changes nothing but the cost.
    pub(crate) fn matters(&self, z: RoiId, x: &[f64]) -> bool {
        match self.reach {
            None => true,
            Some(reach) => {
                distance(x, &self.held[z.0][..x.len()]) - self.min_distance[z.0]
                    < 1.1 * reach + 1e-6
            }
        }
    }

    /// RoI `z` as a static neighbour; `active` false gives an unconstrained
    /// slot (keeping the solver's multiplier slots aligned from one period
    /// to the next).
    pub(crate) fn neighbour(&self, z: RoiId, active: bool) -> Neighbour<'_> {
        Neighbour {
            positions: &self.held[z.0],
            min_distance: active.then_some(self.min_distance[z.0]),
            max_distance: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::Roi;

    #[test]
    fn reach_filters_far_roi() {
        let roi = |c: [f64; 2], r: f64| Roi {
            name: "R".into(),
            centre: c.to_vec(),
            radius: r,
            unsafe_region: false,
        };
        let ws = Workspace::new(
            vec![-5.0, -5.0],
            vec![5.0, 5.0],
            vec![roi([0.0, 0.0], 0.5), roi([4.0, 0.0], 0.5)],
        )
        .expect("valid");
        let obstacles = RoiObstacles::new(&ws, 0.4, 3, 0.01, Some(0.5));
        assert!(obstacles.matters(RoiId(0), &[1.2, 0.0]));
        assert!(!obstacles.matters(RoiId(1), &[1.2, 0.0]));
        let nb = obstacles.neighbour(RoiId(1), true);
        assert_eq!(nb.positions.len(), 8);
        assert!((nb.min_distance.expect("active") - 0.91).abs() < 1e-12);
        assert!(RoiObstacles::new(&ws, 0.4, 3, 0.01, None).matters(RoiId(1), &[1.2, 0.0]));
    }
}
