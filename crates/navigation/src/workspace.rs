//! The workspace `W` and its regions of interest (Section 7.2.1): `W` a box
//! of `ℝⁿ`, each RoI a ball `R_z = B(y_z, p_z)`, pairwise disjoint, and the
//! ball predicates Definitions 7.1 and (7.8c) are written in.

pub use control::decentralized::distance;

use crate::error::NavError;
use crate::ids::RoiId;

/// A region of interest `R_z = B(y_z, p_z)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Roi {
    /// Its name in reports (`R1`, `home`, …).
    pub name: String,
    /// The centre `y_z`.
    pub centre: Vec<f64>,
    /// The radius `p_z > 0`.
    pub radius: f64,
    /// An unsafe region (Section 7.2.2): no transition of any robot ends
    /// in it, and a robot's ball must never meet it.
    pub unsafe_region: bool,
}

/// The workspace `W = {w : lower ≤ w ≤ upper}` and its RoI.
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    lower: Vec<f64>,
    upper: Vec<f64>,
    rois: Vec<Roi>,
}

impl Workspace {
    /// Validates `W` and the RoI: a non-empty finite box; each RoI of the
    /// box's dimension, with a finite centre and a positive radius, inside
    /// `W`; RoI pairwise disjoint (`‖y_a − y_b‖ > p_a + p_b`).
    ///
    /// # Errors
    /// [`NavError::Workspace`] or [`NavError::Roi`] naming the RoI at fault.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, rois: Vec<Roi>) -> Result<Workspace, NavError> {
        let bad = |what: String| Err(NavError::Workspace { what });
        if lower.is_empty() || lower.len() != upper.len() {
            return bad(format!(
                "the box needs bounds of one dimension (lower has {}, upper {})",
                lower.len(),
                upper.len()
            ));
        }
        for (k, (&l, &u)) in lower.iter().zip(&upper).enumerate() {
            if !(l.is_finite() && u.is_finite() && l < u) {
                return bad(format!("coordinate {} has bounds [{l}, {u}]", k + 1));
            }
        }
        let ws = Workspace { lower, upper, rois };
        for roi in &ws.rois {
            ws.check_roi(roi)?;
        }
        for (a, ra) in ws.rois.iter().enumerate() {
            for rb in &ws.rois[a + 1..] {
                let gap = distance(&ra.centre, &rb.centre) - ra.radius - rb.radius;
                if gap <= 0.0 {
                    return Err(NavError::Roi {
                        roi: ra.name.clone(),
                        what: format!(
                            "overlaps RoI {} (the balls are {:.3} apart; RoI must be disjoint)",
                            rb.name, gap
                        ),
                    });
                }
            }
        }
        Ok(ws)
    }

    fn check_roi(&self, roi: &Roi) -> Result<(), NavError> {
        let bad = |what: String| {
            Err(NavError::Roi {
                roi: roi.name.clone(),
                what,
            })
        };
        if roi.centre.len() != self.dim() {
            return bad(format!(
                "its centre has {} coordinates, the workspace {}",
                roi.centre.len(),
                self.dim()
            ));
        }
        if roi.centre.iter().any(|c| !c.is_finite()) {
            return bad("its centre is not finite".into());
        }
        if !(roi.radius.is_finite() && roi.radius > 0.0) {
            return bad(format!("radius {} is not positive", roi.radius));
        }
        if !self.contains_ball(&roi.centre, roi.radius) {
            return bad(format!(
                "the ball of radius {} around {:?} is not inside the workspace",
                roi.radius, roi.centre
            ));
        }
        Ok(())
    }

    /// The dimension `n` of the workspace.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// The lower corner of `W`.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// The upper corner of `W`.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The RoI, indexed by [`RoiId`].
    pub fn rois(&self) -> &[Roi] {
        &self.rois
    }

    /// The RoI `id`.
    pub fn roi(&self, id: RoiId) -> &Roi {
        &self.rois[id.0]
    }

    /// Every RoI id.
    pub fn roi_ids(&self) -> impl Iterator<Item = RoiId> {
        (0..self.rois.len()).map(RoiId)
    }

    /// `B(x, r) ⊆ W`.
    pub fn contains_ball(&self, x: &[f64], r: f64) -> bool {
        x.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .all(|(&xk, (&l, &u))| xk - r >= l && xk + r <= u)
    }

    /// `B(x, r) ⊊ R_z`, i.e. `‖x − y_z‖ + r < p_z`: the robot's whole volume
    /// is inside the RoI (Def. 7.1, items 2-3; Algorithm 2, line 9).
    pub fn ball_inside(&self, id: RoiId, x: &[f64], r: f64) -> bool {
        let roi = self.roi(id);
        distance(x, &roi.centre) + r < roi.radius
    }

    /// `‖x − y_z‖ − r − p_z`: positive when `B(x, r)` and `R_z` are
    /// disjoint, the RoI-avoidance margin of (7.8c).
    pub fn clearance(&self, id: RoiId, x: &[f64], r: f64) -> f64 {
        let roi = self.roi(id);
        distance(x, &roi.centre) - r - roi.radius
    }

    /// The RoI that holds the whole ball `B(x, r)`, if any (RoI are
    /// disjoint, so at most one).
    pub fn region_of(&self, x: &[f64], r: f64) -> Option<RoiId> {
        self.roi_ids().find(|&z| self.ball_inside(z, x, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roi(name: &str, centre: [f64; 2], radius: f64) -> Roi {
        Roi {
            name: name.into(),
            centre: centre.to_vec(),
            radius,
            unsafe_region: false,
        }
    }

    fn square() -> (Vec<f64>, Vec<f64>) {
        (vec![-2.5, -2.5], vec![2.5, 2.5])
    }

    #[test]
    fn predicates() {
        let (l, u) = square();
        let ws = Workspace::new(l, u, vec![roi("A", [0.0, 0.0], 1.0)]).expect("valid");
        assert!(ws.ball_inside(RoiId(0), &[0.5, 0.0], 0.4));
        assert!(
            !ws.ball_inside(RoiId(0), &[0.6, 0.0], 0.4),
            "touching the rim is not inside"
        );
        assert!((ws.clearance(RoiId(0), &[2.0, 0.0], 0.4) - 0.6).abs() < 1e-12);
        assert_eq!(ws.region_of(&[0.1, 0.1], 0.4), Some(RoiId(0)));
        assert_eq!(ws.region_of(&[2.0, 0.1], 0.4), None);
    }

    #[test]
    fn refusals_name_the_roi() {
        let (l, u) = square();
        let overlap = Workspace::new(
            l.clone(),
            u.clone(),
            vec![roi("A", [0.0, 0.0], 1.0), roi("B", [1.5, 0.0], 0.6)],
        );
        assert!(matches!(overlap, Err(NavError::Roi { roi, .. }) if roi == "A"));
        let outside = Workspace::new(l.clone(), u.clone(), vec![roi("C", [2.3, 0.0], 0.5)]);
        assert!(matches!(outside, Err(NavError::Roi { roi, .. }) if roi == "C"));
        let negative = Workspace::new(l, u, vec![roi("D", [0.0, 0.0], -0.5)]);
        assert!(matches!(negative, Err(NavError::Roi { roi, .. }) if roi == "D"));
        let empty = Workspace::new(vec![1.0], vec![1.0], vec![]);
        assert!(matches!(empty, Err(NavError::Workspace { .. })));
    }
}
