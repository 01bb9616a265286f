//! The constraint and disturbance sets of the tube design and their
//! Pontryagin differences (Definition 2.2) with the Euclidean balls the tubes
//! are made of.
//!
//! * a [`BoxSet`] is a workspace or input box `{lo ≤ x ≤ hi}` (Section 4.4);
//! * a [`Region`] is a box or a centred Euclidean ball `{‖x‖₂ ≤ R}` (the
//!   velocity and input sets of App. D);
//! * a [`Disturbance`] is the bound (4.2): a norm bound `‖δ‖₂ ≤ δ̃` or a box.
//!
//! Tightening by a ball `B(0, s)` is exact for both kinds of set: a box
//! `[lo, hi] ⊖ B(0, s) = [lo + s, hi − s]` (a point `x` has `x + b` inside the
//! box for every `‖b‖₂ ≤ s` iff it has margin `s` on every face), and a ball
//! `B(0, R) ⊖ B(0, s) = B(0, R − s)`. A tightening that leaves no room is
//! reported as a [`Shortfall`] so the design can say which set failed.

/// An axis-aligned box `{x : lo_j ≤ x_j ≤ hi_j}`.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxSet {
    /// Lower bounds, one per component.
    pub lo: Vec<f64>,
    /// Upper bounds, one per component.
    pub hi: Vec<f64>,
}

/// A box or a centred Euclidean ball.
#[derive(Clone, Debug, PartialEq)]
pub enum Region {
    /// An axis-aligned box.
    Box(BoxSet),
    /// `{x ∈ R^dim : ‖x‖₂ ≤ radius}`.
    Ball {
        /// The dimension of the space.
        dim: usize,
        /// The radius.
        radius: f64,
    },
}

/// The disturbance bound (4.2) (`δ̃_i`), as given by the caller.
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// `‖δ‖₂ ≤ δ̃`.
    Norm(f64),
    /// `δ ∈ [lo, hi]`; its norm bound is the norm of the farthest corner.
    Box(BoxSet),
}

/// Why a tightening left a set empty: the component (for boxes), the room
/// there was and the amount it was tightened by.
#[derive(Clone, Debug, PartialEq)]
pub struct Shortfall {
    /// The box component, or `None` for a ball.
    pub component: Option<usize>,
    /// The lower and upper bounds of that component (`-R`, `R` for a ball).
    pub bounds: (f64, f64),
    /// The half-width of the component (the radius of a ball).
    pub room: f64,
    /// The amount removed from each side.
    pub by: f64,
}

impl Shortfall {
    /// How much more room the set would need to stay non-empty.
    pub fn short_by(&self) -> f64 {
        self.by - self.room
    }
}

impl BoxSet {
    /// A box from its bounds.
    ///
    /// # Panics
    /// When the bound vectors differ in length (misuse at construction).
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> BoxSet {
        assert_eq!(lo.len(), hi.len(), "BoxSet: bounds of different lengths");
        BoxSet { lo, hi }
    }

    /// The box `[-bound, bound]^dim` (the input sets of Section 4.4).
    pub fn symmetric(dim: usize, bound: f64) -> BoxSet {
        BoxSet::new(vec![-bound; dim], vec![bound; dim])
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// Whether every bound is finite and `lo ≤ hi` componentwise.
    pub fn is_valid(&self) -> bool {
        self.lo
            .iter()
            .zip(&self.hi)
            .all(|(l, h)| l.is_finite() && h.is_finite() && l <= h)
    }

    /// `self ⊕ {offset}`: the box in coordinates shifted by `offset`
    /// (e.g. `E_i = W ⊕ {−x_{i,d}}` of (4.16) in error coordinates).
    pub fn translated(&self, offset: &[f64]) -> BoxSet {
        assert_eq!(offset.len(), self.dim(), "BoxSet::translated: wrong length");
        let shift = |b: &[f64]| b.iter().zip(offset).map(|(b, o)| b + o).collect();
        BoxSet::new(shift(&self.lo), shift(&self.hi))
    }

    /// `self ⊖ B(0, by)`: every face moves inwards by `by` (Definition 2.2).
    ///
    /// Returns the first component left without interior as a [`Shortfall`].
    pub fn shrink(&self, by: f64) -> Result<BoxSet, Shortfall> {
        for (j, (l, h)) in self.lo.iter().zip(&self.hi).enumerate() {
            let room = 0.5 * (h - l);
            if room <= by {
                return Err(Shortfall {
                    component: Some(j),
                    bounds: (*l, *h),
                    room,
                    by,
                });
            }
        }
        let lo = self.lo.iter().map(|l| l + by).collect();
        let hi = self.hi.iter().map(|h| h - by).collect();
        Ok(BoxSet::new(lo, hi))
    }

    /// Whether `x` lies in the box, with `slack` added on every side.
    pub fn contains(&self, x: &[f64], slack: f64) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.lo.iter().zip(&self.hi))
                .all(|(x, (l, h))| *l - slack <= *x && *x <= *h + slack)
    }

    /// The Euclidean norm of the corner farthest from the origin: the
    /// smallest `R` with the box inside `B(0, R)`.
    pub fn max_norm(&self) -> f64 {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(l, h)| l.abs().max(h.abs()).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

impl Region {
    /// The dimension.
    pub fn dim(&self) -> usize {
        match self {
            Region::Box(b) => b.dim(),
            Region::Ball { dim, .. } => *dim,
        }
    }

    /// Whether the bounds are finite and ordered (a ball: radius ≥ 0).
    pub fn is_valid(&self) -> bool {
        match self {
            Region::Box(b) => b.is_valid(),
            Region::Ball { radius, .. } => radius.is_finite() && *radius >= 0.0,
        }
    }

    /// `self ⊖ B(0, by)` (Definition 2.2), exact for boxes and balls.
    pub fn shrink(&self, by: f64) -> Result<Region, Shortfall> {
        match self {
            Region::Box(b) => b.shrink(by).map(Region::Box),
            Region::Ball { radius, .. } if *radius <= by => Err(Shortfall {
                component: None,
                bounds: (-radius, *radius),
                room: *radius,
                by,
            }),
            Region::Ball { dim, radius } => Ok(Region::Ball {
                dim: *dim,
                radius: radius - by,
            }),
        }
    }

    /// Whether `x` lies in the region, enlarged by `slack`.
    pub fn contains(&self, x: &[f64], slack: f64) -> bool {
        match self {
            Region::Box(b) => b.contains(x, slack),
            Region::Ball { dim, radius } => x.len() == *dim && norm(x) <= radius + slack,
        }
    }

    /// Maps a point `c` of the cube `[-1, 1]^dim` onto the region: affinely
    /// for a box; for a ball by the radial stretch `c ↦ R c ‖c‖_∞ / ‖c‖₂`,
    /// which maps the cube onto the ball and its faces onto the sphere, so
    /// that cube samples and cube-clamped searches cover the ball.
    pub fn from_unit(&self, c: &[f64], out: &mut [f64]) {
        match self {
            Region::Box(b) => {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = 0.5 * (b.lo[j] + b.hi[j]) + 0.5 * (b.hi[j] - b.lo[j]) * c[j];
                }
            }
            Region::Ball { radius, .. } => {
                let inf = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let two = norm(c);
                let scale = if two > 0.0 { radius * inf / two } else { 0.0 };
                for (o, c) in out.iter_mut().zip(c) {
                    *o = scale * c;
                }
            }
        }
    }
}

impl Disturbance {
    /// The norm bound `δ̃` of (4.2).
    pub fn norm_bound(&self) -> f64 {
        match self {
            Disturbance::Norm(bound) => *bound,
            Disturbance::Box(b) => b.max_norm(),
        }
    }

    /// Whether the bound is finite and non-negative.
    pub fn is_valid(&self) -> bool {
        match self {
            Disturbance::Norm(bound) => bound.is_finite() && *bound >= 0.0,
            Disturbance::Box(b) => b.is_valid(),
        }
    }
}

/// The Euclidean norm.
pub fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_minus_ball_moves_every_face() {
        let w = BoxSet::symmetric(2, 5.0).translated(&[-0.1206, -1.1155]);
        let t = w.shrink(0.3).unwrap_or_else(|e| panic!("{e:?}"));
        assert!((t.lo[0] + 4.8206).abs() < 1e-12 && (t.hi[1] - 3.5845).abs() < 1e-12);
        // Every point of the shrunk box plus any vector of norm 0.3 is in w.
        let corner = [t.hi[0], t.lo[1]];
        assert!(w.contains(&[corner[0] + 0.3, corner[1]], 1e-12));
        assert!(!w.contains(&[corner[0] + 0.3001, corner[1]], 0.0));
    }

    #[test]
    fn shrinking_past_the_centre_is_a_shortfall() {
        let u = BoxSet::symmetric(2, 1.0);
        let s = u.shrink(1.05).expect_err("must fail");
        assert_eq!(s.component, Some(0));
        assert!((s.short_by() - 0.05).abs() < 1e-12);
        let ball = Region::Ball {
            dim: 2,
            radius: 1.0,
        };
        assert!((ball.shrink(1.25).expect_err("must fail").short_by() - 0.25).abs() < 1e-12);
        assert_eq!(
            ball.shrink(0.25),
            Ok(Region::Ball {
                dim: 2,
                radius: 0.75
            })
        );
    }

    #[test]
    fn unit_cube_maps_onto_the_ball() {
        let ball = Region::Ball {
            dim: 2,
            radius: 2.0,
        };
        let mut p = [0.0; 2];
        ball.from_unit(&[1.0, 1.0], &mut p);
        assert!((norm(&p) - 2.0).abs() < 1e-12);
        ball.from_unit(&[0.5, 0.0], &mut p);
        assert!((p[0] - 1.0).abs() < 1e-12 && p[1] == 0.0);
        ball.from_unit(&[0.0, 0.0], &mut p);
        assert_eq!(p, [0.0, 0.0]);
    }

    #[test]
    fn box_disturbance_bound_is_its_farthest_corner() {
        let d = Disturbance::Box(BoxSet::new(vec![-0.3, -0.1], vec![0.2, 0.4]));
        assert!((d.norm_bound() - 0.5).abs() < 1e-12);
    }
}
