//! Difference-bound matrices over integer constants: the zones of the zone
//! graph. Entry `(i, j)` bounds `x_i - x_j` by `(c, ≤)` or `(c, <)`; index 0
//! is the reference clock, always 0. Every operation the zone graph uses
//! returns a DBM in canonical form (the tightest bounds, computed by
//! Floyd–Warshall), so equal zones have equal matrices and can be hashed.

use std::cmp::Ordering;

/// A bound `(c, ≤)`, `(c, <)` or `∞`, encoded as `2c + 1` for `≤` and `2c`
/// for `<`, so that the integer order is the order of bounds:
/// `(c, <) < (c, ≤) < (c + 1, <)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Bound(i64);

impl Bound {
    /// No bound.
    pub const INF: Bound = Bound(i64::MAX);
    /// `(0, ≤)`, the diagonal of a non-empty zone.
    pub const LE_ZERO: Bound = Bound(1);

    /// `(c, ≤)`.
    pub fn le(c: i64) -> Bound {
        Bound(2 * c + 1)
    }

    /// `(c, <)`.
    pub fn lt(c: i64) -> Bound {
        Bound(2 * c)
    }

    /// The constant `c`, `None` for `∞`.
    pub fn constant(self) -> Option<i64> {
        (self != Bound::INF).then_some(self.0 >> 1)
    }

    /// Whether the bound is strict.
    pub fn is_strict(self) -> bool {
        self != Bound::INF && self.0 & 1 == 0
    }

    /// The bound of a sum: `(a, ≺) + (b, ≺') = (a + b, ≤` only if both are `≤)`.
    fn add(self, other: Bound) -> Bound {
        if self == Bound::INF || other == Bound::INF {
            return Bound::INF;
        }
        Bound((((self.0 >> 1) + (other.0 >> 1)) * 2) | (self.0 & other.0 & 1))
    }

    /// Whether `value` (a rational `num / den`, `den > 0`) satisfies `value ≺ c`.
    pub fn admits(self, num: i64, den: i64) -> bool {
        match self.constant() {
            None => true,
            Some(c) => match num.cmp(&(c * den)) {
                Ordering::Less => true,
                Ordering::Equal => !self.is_strict(),
                Ordering::Greater => false,
            },
        }
    }
}

/// A zone over `dim - 1` clocks, in canonical form unless empty.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Dbm {
    dim: usize,
    m: Vec<Bound>,
}

impl Dbm {
    /// The zone `{0}`: every clock 0 (the initial valuation).
    pub fn zero(clocks: usize) -> Dbm {
        let dim = clocks + 1;
        Dbm {
            dim,
            m: vec![Bound::LE_ZERO; dim * dim],
        }
    }

    /// Every valuation with non-negative clocks.
    pub fn universe(clocks: usize) -> Dbm {
        let dim = clocks + 1;
        let mut m = vec![Bound::INF; dim * dim];
        for i in 0..dim {
            m[i * dim + i] = Bound::LE_ZERO;
            m[i] = Bound::LE_ZERO;
        }
        Dbm { dim, m }
    }

    /// The number of clocks.
    pub fn clocks(&self) -> usize {
        self.dim - 1
    }

    /// The bound on `x_i - x_j`.
    pub fn get(&self, i: usize, j: usize) -> Bound {
        self.m[i * self.dim + j]
    }

    fn set(&mut self, i: usize, j: usize, b: Bound) {
        self.m[i * self.dim + j] = b;
    }

    /// Intersects with `x_i - x_j ≺ c` (the zone is left non-canonical:
    /// call [`Dbm::canonicalize`] after a batch of constraints).
    pub fn constrain(&mut self, i: usize, j: usize, b: Bound) {
        if b < self.get(i, j) {
            self.set(i, j, b);
        }
    }

    /// Intersects a canonical zone with `x_i - x_j ≺ c` and closes it again
    /// in `O(n²)` (only paths through the new edge `i → j` can shorten);
    /// returns whether the result is non-empty (if not, the zone is garbage).
    pub fn intersect(&mut self, i: usize, j: usize, b: Bound) -> bool {
        if b >= self.get(i, j) {
            return true;
        }
        if b.add(self.get(j, i)) < Bound::LE_ZERO {
            return false;
        }
        let n = self.dim;
        for k in 0..n {
            let ki = self.m[k * n + i].add(b);
            if ki == Bound::INF {
                continue;
            }
            for l in 0..n {
                let via = ki.add(self.m[j * n + l]);
                if via < self.m[k * n + l] {
                    self.m[k * n + l] = via;
                }
            }
        }
        true
    }

    /// Floyd–Warshall closure; returns whether the zone is non-empty (an
    /// empty zone has a negative cycle, seen on the diagonal).
    pub fn canonicalize(&mut self) -> bool {
        let n = self.dim;
        for k in 0..n {
            for i in 0..n {
                let ik = self.m[i * n + k];
                if ik == Bound::INF {
                    continue;
                }
                for j in 0..n {
                    let via = ik.add(self.m[k * n + j]);
                    if via < self.m[i * n + j] {
                        self.m[i * n + j] = via;
                    }
                }
            }
        }
        (0..n).all(|i| self.m[i * n + i] >= Bound::LE_ZERO)
    }

    /// Time elapse `{v + d | v ∈ Z, d ≥ 0}`: drop the upper bounds
    /// (canonical in, canonical out).
    pub fn up(&mut self) {
        for i in 1..self.dim {
            self.set(i, 0, Bound::INF);
        }
    }

    /// The reset `x := c` with `c ≥ 0` (canonical in, canonical out): `x`
    /// takes the bounds of the reference clock shifted by `c`.
    pub fn reset(&mut self, x: usize, c: i64) {
        for j in 0..self.dim {
            if j != x {
                let to_j = Bound::le(c).add(self.get(0, j));
                let from_j = self.get(j, 0).add(Bound::le(-c));
                self.set(x, j, to_j);
                self.set(j, x, from_j);
            }
        }
        self.set(x, x, Bound::LE_ZERO);
    }

    /// Extra_M^+ (Behrmann, Bouyer, Larsen, Pelánek 2006) with the maximal
    /// constant `max[x]` of each clock `x` (index 0 unused), followed by
    /// the closure: bounds above `M(x_i)` and every bound involving a clock
    /// whose lower bound exceeds its constant are dropped, and such a
    /// clock's lower bound becomes `x > M(x)`. It only adds valuations
    /// M-simulated by the zone's own, which keeps Büchi emptiness exact
    /// (see `docs/tck-zone.md`).
    pub fn extrapolate(&mut self, max: &[i64]) {
        let n = self.dim;
        let above =
            |d: &Dbm, i: usize| i != 0 && d.get(0, i).constant().is_some_and(|c| -c > max[i]);
        let lower: Vec<bool> = (0..n).map(|i| above(self, i)).collect();
        let mut out = self.clone();
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let c = self.get(i, j);
                let too_big = i != 0 && c.constant().is_some_and(|c| c > max[i]);
                let b = if too_big || lower[i] || (lower[j] && i != 0) {
                    Bound::INF
                } else if lower[j] {
                    Bound::lt(-max[j])
                } else {
                    c
                };
                out.set(i, j, b);
            }
        }
        let nonempty = out.canonicalize();
        debug_assert!(nonempty, "extrapolation only enlarges a zone");
        *self = out;
    }

    /// Whether the valuation `v / den` (clock `i` at `v[i - 1] / den`) lies in the zone.
    pub fn contains(&self, v: &[i64], den: i64) -> bool {
        let val = |i: usize| if i == 0 { 0 } else { v[i - 1] };
        (0..self.dim).all(|i| (0..self.dim).all(|j| self.get(i, j).admits(val(i) - val(j), den)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_order_and_add() {
        assert!(Bound::lt(3) < Bound::le(3));
        assert!(Bound::le(3) < Bound::lt(4));
        assert!(Bound::le(-2) < Bound::LE_ZERO);
        assert_eq!(Bound::le(2).add(Bound::lt(3)), Bound::lt(5));
        assert_eq!(Bound::le(2).add(Bound::le(-3)), Bound::le(-1));
        assert_eq!(Bound::le(2).add(Bound::INF), Bound::INF);
        assert_eq!(Bound::lt(-1).constant(), Some(-1));
        assert!(Bound::lt(-1).is_strict());
    }

    #[test]
    fn contradictory_constraints_are_empty() {
        let mut z = Dbm::universe(1);
        z.constrain(1, 0, Bound::lt(2));
        z.constrain(0, 1, Bound::le(-2));
        assert!(!z.canonicalize());
    }
}
