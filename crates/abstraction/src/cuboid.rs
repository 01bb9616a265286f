//! Closed axis-aligned boxes `[lo_1, hi_1] × … × [lo_n, hi_n]`: the cells of
//! the abstraction and the regions of the user's decomposition (convex sets
//! of Def. 6.1).

/// A closed axis-aligned box with non-empty interior.
#[derive(Clone, Debug, PartialEq)]
pub struct Cuboid {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Cuboid {
    /// The box `[lo, hi]`, or `None` unless `lo < hi` on every axis (finite)
    /// and both corners have the same positive dimension; [`Cuboid::first_flat_axis`]
    /// tells which axis is at fault.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Option<Cuboid> {
        let ok = !lo.is_empty()
            && lo.len() == hi.len()
            && lo
                .iter()
                .zip(&hi)
                .all(|(l, h)| l.is_finite() && h.is_finite() && l < h);
        ok.then_some(Cuboid { lo, hi })
    }

    /// The first axis on which `lo < hi` fails (for error messages).
    pub fn first_flat_axis(lo: &[f64], hi: &[f64]) -> Option<usize> {
        lo.iter()
            .zip(hi)
            .position(|(l, h)| !(l.is_finite() && h.is_finite() && l < h))
    }

    /// The dimension `n`.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// The lower corner.
    pub fn lo(&self) -> &[f64] {
        &self.lo
    }

    /// The upper corner.
    pub fn hi(&self) -> &[f64] {
        &self.hi
    }

    /// The centre, the reference point of the cell.
    pub fn centre(&self) -> Vec<f64> {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(l, h)| 0.5 * (l + h))
            .collect()
    }

    /// The diameter `sup ‖x - y‖`, the length of the diagonal.
    pub fn diameter(&self) -> f64 {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(l, h)| (h - l) * (h - l))
            .sum::<f64>()
            .sqrt()
    }

    /// The volume.
    pub fn volume(&self) -> f64 {
        self.lo.iter().zip(&self.hi).map(|(l, h)| h - l).product()
    }

    /// Whether `x` lies in the closed box.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .all(|(v, (l, h))| *l <= *v && *v <= *h)
    }

    /// The intersection, when it has non-empty interior.
    pub fn intersection(&self, other: &Cuboid) -> Option<Cuboid> {
        let lo = self
            .lo
            .iter()
            .zip(&other.lo)
            .map(|(a, b)| a.max(*b))
            .collect();
        let hi = self
            .hi
            .iter()
            .zip(&other.hi)
            .map(|(a, b)| a.min(*b))
            .collect();
        Cuboid::new(lo, hi)
    }

    /// The point of the box nearest to `x`.
    pub fn nearest(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(v, (l, h))| v.clamp(*l, *h))
            .collect()
    }

    /// The Euclidean distance from `x` to the box (0 inside).
    pub fn distance(&self, x: &[f64]) -> f64 {
        distance(x, &self.nearest(x))
    }
}

/// `‖a - b‖_2`.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_of_a_box() {
        let b = Cuboid::new(vec![0.0, 0.0], vec![3.0, 4.0]).expect("box");
        assert_eq!(b.diameter(), 5.0);
        assert_eq!(b.centre(), vec![1.5, 2.0]);
        assert_eq!(b.distance(&[6.0, 8.0]), 5.0);
        assert_eq!(b.distance(&[1.0, 1.0]), 0.0);
        let c = Cuboid::new(vec![2.0, -1.0], vec![5.0, 1.0]).expect("box");
        assert_eq!(
            b.intersection(&c),
            Cuboid::new(vec![2.0, 0.0], vec![3.0, 1.0])
        );
        let touching = Cuboid::new(vec![3.0, 0.0], vec![4.0, 1.0]).expect("box");
        assert_eq!(b.intersection(&touching), None);
        assert!(Cuboid::new(vec![0.0], vec![0.0]).is_none());
        assert_eq!(Cuboid::first_flat_axis(&[0.0, 1.0], &[1.0, 1.0]), Some(1));
    }
}
