//! Block matrices whose sparsity is a forest, and their LU factorisation
//! without fill-in.
//!
//! Node `i` owns a dense `b × b` diagonal block `A_ii`; each tree edge
//! `{c, p}` (`p` the parent of `c`) owns the two coupling blocks `A_cp` and
//! `A_pc`; every other block is zero. This is the pattern of the Jacobian of
//! a team coupled along a tree (thesis Assumption 3.2): agent `i`'s dynamics
//! depend on its own state and on its neighbours'.
//!
//! Eliminating leaves first (children before parents) creates no fill-in:
//! eliminating child `c` only changes its parent's diagonal block,
//! `A_pp ← A_pp − A_pc A_cc⁻¹ A_cp`, the block-tridiagonal recursion
//! generalised to trees. Each diagonal block is factorised by LU with
//! partial pivoting. Factorising costs `O(N b³)` and solving `O(N b²)` for
//! `N` nodes; no pivoting happens across blocks, so the factorisation can
//! fail on a matrix that a general sparse LU would handle; it succeeds when
//! every eliminated diagonal block is non-singular, for example for
//! `s·I − J` with `s` large enough, the matrices of [`crate::rosenbrock`].
//!
//! # Example
//! ```
//! use dynamics::block_tree::BlockTree;
//!
//! // A path 0 - 1 - 2 with 1×1 blocks: the tridiagonal matrix [2 1 0; 1 2 1; 0 1 2].
//! let mut m = BlockTree::new(1, 3, &[[0, 1], [1, 2]]).unwrap();
//! for i in 0..3 {
//!     m.diagonal_mut(i)[0] = 2.0;
//! }
//! for [a, b] in [[0, 1], [1, 2]] {
//!     m.coupling_mut(a, b)[0] = 1.0;
//!     m.coupling_mut(b, a)[0] = 1.0;
//! }
//! let mut x = vec![3.0, 4.0, 3.0];
//! m.factor().unwrap();
//! m.solve(&mut x);
//! assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-14));
//! ```

use thiserror::Error;

/// Why a block pattern or a factorisation failed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum BlockTreeError {
    /// An edge names a node that does not exist.
    #[error("edge {{{}, {}}}: there are only {nodes} nodes", .edge[0], .edge[1])]
    UnknownNode {
        /// The edge (0-based).
        edge: [usize; 2],
        /// The number of nodes.
        nodes: usize,
    },
    /// The edges contain a cycle (or a repeated edge or a self-loop).
    #[error("edge {{{}, {}}} closes a cycle: the pattern must be a forest", .edge[0], .edge[1])]
    Cycle {
        /// The edge (0-based).
        edge: [usize; 2],
    },
    /// A diagonal block was singular when eliminated.
    #[error("the eliminated diagonal block of node {node} is singular")]
    Singular {
        /// The node (0-based).
        node: usize,
    },
}

/// A block matrix with a forest pattern, its entries and, after
/// [`BlockTree::factor`], its factors. Blocks are stored row-major.
#[derive(Clone, Debug)]
pub struct BlockTree {
    block: usize,
    /// The parent of each node, `None` for roots.
    parent: Vec<Option<usize>>,
    /// Every node after all its children: the elimination order.
    order: Vec<usize>,
    /// `A_ii`, then overwritten by the LU factors of the eliminated block.
    diagonal: Vec<f64>,
    /// `A_{i,parent(i)}`, then `A_ii⁻¹ A_{i,parent(i)}` after factorising.
    up: Vec<f64>,
    /// `A_{parent(i),i}`.
    down: Vec<f64>,
    /// Row permutations of the diagonal LU factors.
    pivots: Vec<usize>,
    /// One column of a block, for the solves of the factorisation.
    scratch: Vec<f64>,
}

impl BlockTree {
    /// A zero matrix of `nodes` blocks of size `block × block` coupled along
    /// `edges` (0-based, any orientation), which must form a forest.
    ///
    /// Cost `O(nodes · block² + edges)`.
    pub fn new(
        block: usize,
        nodes: usize,
        edges: &[[usize; 2]],
    ) -> Result<BlockTree, BlockTreeError> {
        let mut adjacent = vec![Vec::new(); nodes];
        let mut root: Vec<usize> = (0..nodes).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        for &[a, b] in edges {
            if a >= nodes || b >= nodes {
                return Err(BlockTreeError::UnknownNode {
                    edge: [a, b],
                    nodes,
                });
            }
            let (ra, rb) = (find(&mut root, a), find(&mut root, b));
            if ra == rb {
                return Err(BlockTreeError::Cycle { edge: [a, b] });
            }
            root[ra] = rb;
            adjacent[a].push(b);
            adjacent[b].push(a);
        }
        let (parent, order) = leaves_first(&adjacent);
        let bb = block * block;
        Ok(BlockTree {
            block,
            parent,
            order,
            diagonal: vec![0.0; nodes * bb],
            up: vec![0.0; nodes * bb],
            down: vec![0.0; nodes * bb],
            pivots: vec![0; nodes * block],
            scratch: vec![0.0; bb],
        })
    }

    /// The block size `b`.
    pub fn block(&self) -> usize {
        self.block
    }

    /// The number of nodes.
    pub fn nodes(&self) -> usize {
        self.parent.len()
    }

    /// Sets every entry to zero (the pattern stays).
    pub fn clear(&mut self) {
        for v in [&mut self.diagonal, &mut self.up, &mut self.down] {
            v.iter_mut().for_each(|x| *x = 0.0);
        }
    }

    /// Sets `self ← shift·I − from`, for `from` of the same pattern.
    ///
    /// # Panics
    /// When the patterns differ.
    pub fn set_shifted(&mut self, shift: f64, from: &BlockTree) {
        assert!(
            self.block == from.block && self.parent == from.parent,
            "block_tree: patterns differ"
        );
        let b = self.block;
        for (dst, src) in [
            (&mut self.diagonal, &from.diagonal),
            (&mut self.up, &from.up),
            (&mut self.down, &from.down),
        ] {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = -s;
            }
        }
        for (k, d) in self.diagonal.iter_mut().enumerate() {
            if (k % (b * b)).is_multiple_of(b + 1) {
                *d += shift;
            }
        }
    }

    /// `A_ii`, row-major.
    pub fn diagonal_mut(&mut self, i: usize) -> &mut [f64] {
        let bb = self.block * self.block;
        &mut self.diagonal[i * bb..(i + 1) * bb]
    }

    /// `A_ij` (rows of `i`, columns of `j`), row-major.
    ///
    /// # Panics
    /// When `i` and `j` are not joined by an edge.
    pub fn coupling_mut(&mut self, i: usize, j: usize) -> &mut [f64] {
        let bb = self.block * self.block;
        if self.parent[i] == Some(j) {
            &mut self.up[i * bb..(i + 1) * bb]
        } else if self.parent[j] == Some(i) {
            &mut self.down[j * bb..(j + 1) * bb]
        } else {
            panic!("block_tree: nodes {i} and {j} are not adjacent")
        }
    }

    /// The parent of node `i` in the elimination forest (`None` for a root).
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parent[i]
    }

    /// Factorises the matrix in place, leaves first; afterwards
    /// [`BlockTree::solve`] applies its inverse. The entries are consumed:
    /// set them again before the next factorisation.
    ///
    /// Cost `O(N b³)`. Fails with [`BlockTreeError::Singular`] when an
    /// eliminated diagonal block is singular (the entries are then lost).
    pub fn factor(&mut self) -> Result<(), BlockTreeError> {
        let b = self.block;
        let bb = b * b;
        for k in 0..self.order.len() {
            let c = self.order[k];
            let range = c * bb..(c + 1) * bb;
            lu_factor(
                &mut self.diagonal[range.clone()],
                b,
                &mut self.pivots[c * b..(c + 1) * b],
            )
            .map_err(|()| BlockTreeError::Singular { node: c })?;
            let Some(p) = self.parent[c] else { continue };
            // Z = A_cc⁻¹ A_cp, stored in place of A_cp.
            let (lu, piv) = (
                &self.diagonal[range.clone()],
                &self.pivots[c * b..(c + 1) * b],
            );
            let z = &mut self.up[range.clone()];
            for col in 0..b {
                for r in 0..b {
                    self.scratch[r] = z[r * b + col];
                }
                lu_solve(lu, b, piv, &mut self.scratch[..b]);
                for r in 0..b {
                    z[r * b + col] = self.scratch[r];
                }
            }
            // A_pp -= A_pc Z.
            let apc = &self.down[range.clone()];
            let app = &mut self.diagonal[p * bb..(p + 1) * bb];
            for r in 0..b {
                for m in 0..b {
                    let a = apc[r * b + m];
                    if a != 0.0 {
                        let zrow = &z[m * b..(m + 1) * b];
                        for (x, zv) in app[r * b..(r + 1) * b].iter_mut().zip(zrow) {
                            *x -= a * zv;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Overwrites `x` (length `N b`, node-major) with `A⁻¹ x`, using the
    /// factors of the last [`BlockTree::factor`]. Cost `O(N b²)`.
    ///
    /// # Panics
    /// When `x` has the wrong length.
    pub fn solve(&self, x: &mut [f64]) {
        let b = self.block;
        let bb = b * b;
        assert_eq!(
            x.len(),
            self.nodes() * b,
            "block_tree: vector of the wrong length"
        );
        // Forward, leaves first: w_c = A_cc⁻¹ r_c, r_p -= A_pc w_c.
        for &c in &self.order {
            let (lu, piv) = (
                &self.diagonal[c * bb..(c + 1) * bb],
                &self.pivots[c * b..(c + 1) * b],
            );
            lu_solve(lu, b, piv, &mut x[c * b..(c + 1) * b]);
            if let Some(p) = self.parent[c] {
                let apc = &self.down[c * bb..(c + 1) * bb];
                for r in 0..b {
                    let s: f64 = (0..b).map(|m| apc[r * b + m] * x[c * b + m]).sum();
                    x[p * b + r] -= s;
                }
            }
        }
        // Backward, roots first: x_c = w_c − Z_c x_p.
        for &c in self.order.iter().rev() {
            if let Some(p) = self.parent[c] {
                let z = &self.up[c * bb..(c + 1) * bb];
                for r in 0..b {
                    let s: f64 = (0..b).map(|m| z[r * b + m] * x[p * b + m]).sum();
                    x[c * b + r] -= s;
                }
            }
        }
    }

    /// `y = A x` for the entries as set (call before [`BlockTree::factor`]).
    ///
    /// # Panics
    /// When `x` or `y` have the wrong length.
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        let b = self.block;
        let bb = b * b;
        assert!(
            x.len() == self.nodes() * b && y.len() == x.len(),
            "block_tree: vector of the wrong length"
        );
        let add = |y: &mut [f64], block: &[f64], x: &[f64]| {
            for (r, yr) in y.iter_mut().enumerate() {
                *yr += (0..b).map(|m| block[r * b + m] * x[m]).sum::<f64>();
            }
        };
        y.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..self.nodes() {
            let (xi, rows) = (i * b..(i + 1) * b, i * bb..(i + 1) * bb);
            add(
                &mut y[xi.clone()],
                &self.diagonal[rows.clone()],
                &x[xi.clone()],
            );
            if let Some(p) = self.parent[i] {
                let xp = p * b..(p + 1) * b;
                add(&mut y[xi.clone()], &self.up[rows.clone()], &x[xp.clone()]);
                add(&mut y[xp], &self.down[rows], &x[xi]);
            }
        }
    }
}

/// Parents (rooting each component at its smallest node) and an order in
/// which every node comes after all of its children.
fn leaves_first(adjacent: &[Vec<usize>]) -> (Vec<Option<usize>>, Vec<usize>) {
    let n = adjacent.len();
    let mut parent = vec![None; n];
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    for root in 0..n {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let start = order.len();
        order.push(root);
        let mut k = start;
        while k < order.len() {
            let i = order[k];
            for &j in &adjacent[i] {
                if !seen[j] {
                    seen[j] = true;
                    parent[j] = Some(i);
                    order.push(j);
                }
            }
            k += 1;
        }
        order[start..].reverse();
    }
    (parent, order)
}

/// LU with partial pivoting of the row-major `b × b` matrix `a`, in place.
fn lu_factor(a: &mut [f64], b: usize, pivots: &mut [usize]) -> Result<(), ()> {
    if !a.iter().all(|x| x.is_finite()) {
        return Err(());
    }
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..b {
        let (p, best) = (k..b)
            .map(|r| (r, a[r * b + k].abs()))
            .fold((k, -1.0), |m, x| if x.1 > m.1 { x } else { m });
        if best <= scale * 1e-14 {
            return Err(());
        }
        pivots[k] = p;
        if p != k {
            for c in 0..b {
                a.swap(k * b + c, p * b + c);
            }
        }
        let d = a[k * b + k];
        for r in k + 1..b {
            let l = a[r * b + k] / d;
            a[r * b + k] = l;
            if l != 0.0 {
                for c in k + 1..b {
                    a[r * b + c] -= l * a[k * b + c];
                }
            }
        }
    }
    Ok(())
}

/// Solves `LU x = P r` in place for the factors of [`lu_factor`].
fn lu_solve(lu: &[f64], b: usize, pivots: &[usize], x: &mut [f64]) {
    for (k, &p) in pivots.iter().enumerate().take(b) {
        x.swap(k, p);
    }
    for r in 1..b {
        let s: f64 = (0..r).map(|c| lu[r * b + c] * x[c]).sum();
        x[r] -= s;
    }
    for r in (0..b).rev() {
        let s: f64 = (r + 1..b).map(|c| lu[r * b + c] * x[c]).sum();
        x[r] = (x[r] - s) / lu[r * b + r];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// A random tree on `n` nodes (each node joins an earlier one) with
    /// random blocks, diagonally dominant so that no pivot vanishes.
    fn random_matrix(n: usize, b: usize, seed: u64) -> (BlockTree, Vec<[usize; 2]>) {
        let mut rng = SplitMix64::new(seed);
        let edges: Vec<[usize; 2]> = (1..n)
            .map(|i| [(rng.uniform(0.0, i as f64) as usize).min(i - 1), i])
            .collect();
        let mut m = BlockTree::new(b, n, &edges).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..n {
            let d = m.diagonal_mut(i);
            for (k, v) in d.iter_mut().enumerate() {
                *v = rng.uniform(-1.0, 1.0)
                    + if k % (b + 1) == 0 {
                        4.0 * b as f64
                    } else {
                        0.0
                    };
            }
        }
        for &[a, c] in &edges {
            for (i, j) in [(a, c), (c, a)] {
                for v in m.coupling_mut(i, j) {
                    *v = rng.uniform(-1.0, 1.0);
                }
            }
        }
        (m, edges)
    }

    /// Solving then multiplying by the assembled matrix gives the right-hand side back.
    #[test]
    fn solve_inverts_multiply() {
        for (n, b, seed) in [(1, 3, 1), (7, 1, 2), (40, 12, 3), (200, 5, 4)] {
            let (mut m, _) = random_matrix(n, b, seed);
            let assembled = m.clone();
            let r: Vec<f64> = (0..n * b).map(|k| (k as f64 * 0.37).sin()).collect();
            let mut x = r.clone();
            m.factor().unwrap_or_else(|e| panic!("{e}"));
            m.solve(&mut x);
            let mut back = vec![0.0; n * b];
            assembled.multiply(&x, &mut back);
            let gap = back
                .iter()
                .zip(&r)
                .fold(0.0f64, |g, (a, c)| g.max((a - c).abs()));
            assert!(gap < 1e-12, "n = {n}, b = {b}: {gap}");
        }
    }

    /// The same matrix assembled densely and solved by Gaussian elimination.
    #[test]
    fn agrees_with_dense_elimination() {
        let (n, b) = (9, 4);
        let (mut m, edges) = random_matrix(n, b, 11);
        let size = n * b;
        let mut dense = vec![0.0; size * size];
        let mut put = |bi: usize, bj: usize, block: &[f64]| {
            for r in 0..b {
                for c in 0..b {
                    dense[(bi * b + r) * size + bj * b + c] = block[r * b + c];
                }
            }
        };
        for i in 0..n {
            put(i, i, m.diagonal_mut(i));
        }
        for &[a, c] in &edges {
            put(a, c, m.coupling_mut(a, c));
            put(c, a, m.coupling_mut(c, a));
        }
        let r: Vec<f64> = (0..size).map(|k| 1.0 + k as f64).collect();
        let mut want = r.clone();
        let mut piv = vec![0; size];
        lu_factor(&mut dense, size, &mut piv).unwrap_or_else(|()| panic!("singular"));
        lu_solve(&dense, size, &piv, &mut want);
        let mut x = r;
        m.factor().unwrap_or_else(|e| panic!("{e}"));
        m.solve(&mut x);
        for (a, c) in x.iter().zip(&want) {
            assert!((a - c).abs() < 1e-12, "{a} vs {c}");
        }
    }

    #[test]
    fn bad_patterns_and_singular_blocks() {
        assert_eq!(
            BlockTree::new(2, 3, &[[0, 3]]).err(),
            Some(BlockTreeError::UnknownNode {
                edge: [0, 3],
                nodes: 3
            })
        );
        assert_eq!(
            BlockTree::new(2, 3, &[[0, 1], [1, 2], [2, 0]]).err(),
            Some(BlockTreeError::Cycle { edge: [2, 0] })
        );
        let mut m = BlockTree::new(2, 2, &[]).unwrap_or_else(|e| panic!("{e}"));
        m.diagonal_mut(0).copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
        assert_eq!(m.factor(), Err(BlockTreeError::Singular { node: 1 }));
    }
}
