//! Limited-memory BFGS for the fixed-point residual of PANOC: pairs
//! `s = u⁺ − u`, `y = r⁺ − r` approximate the inverse Jacobian of the
//! residual map, applied by the two-loop recursion. Pairs that fail the
//! cautious curvature test `yᵀs ≥ ε ‖s‖²` are skipped (Li–Fukushima), which
//! keeps the direction well defined on the nonconvex problems of (4.17).

/// Ring buffer of the last `memory` pairs.
#[derive(Debug, Clone)]
pub(crate) struct Lbfgs {
    dim: usize,
    memory: usize,
    s: Vec<f64>,
    y: Vec<f64>,
    rho: Vec<f64>,
    alpha: Vec<f64>,
    len: usize,
    head: usize,
}

impl Lbfgs {
    pub(crate) fn new(dim: usize, memory: usize) -> Self {
        Self {
            dim,
            memory,
            s: vec![0.0; dim * memory],
            y: vec![0.0; dim * memory],
            rho: vec![0.0; memory],
            alpha: vec![0.0; memory],
            len: 0,
            head: 0,
        }
    }

    pub(crate) fn reset(&mut self) {
        self.len = 0;
        self.head = 0;
    }

    /// Whether no pair is stored.
    pub(crate) fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Stores the pair `(s, y)` if it passes the curvature test.
    pub(crate) fn update(&mut self, s: &[f64], y: &[f64]) {
        let sy = dot(s, y);
        let ss = dot(s, s);
        if sy.is_nan() || sy <= 1e-10 * ss || ss == 0.0 {
            return;
        }
        let slot = self.head;
        self.s[slot * self.dim..(slot + 1) * self.dim].copy_from_slice(s);
        self.y[slot * self.dim..(slot + 1) * self.dim].copy_from_slice(y);
        self.rho[slot] = 1.0 / sy;
        self.head = (self.head + 1) % self.memory;
        self.len = (self.len + 1).min(self.memory);
    }

    /// Overwrites `q` with `H q` (the identity when no pair is stored).
    pub(crate) fn apply(&mut self, q: &mut [f64]) {
        let d = self.dim;
        let newest = |i: usize| (self.head + self.memory - 1 - i) % self.memory;
        for i in 0..self.len {
            let j = newest(i);
            let a = self.rho[j] * dot(&self.s[j * d..(j + 1) * d], q);
            self.alpha[j] = a;
            axpy(-a, &self.y[j * d..(j + 1) * d], q);
        }
        if self.len > 0 {
            let j = newest(0);
            let (s, y) = (&self.s[j * d..(j + 1) * d], &self.y[j * d..(j + 1) * d]);
            let scale = dot(s, y) / dot(y, y);
            q.iter_mut().for_each(|v| *v *= scale);
        }
        for i in (0..self.len).rev() {
            let j = newest(i);
            let b = self.rho[j] * dot(&self.y[j * d..(j + 1) * d], q);
            axpy(self.alpha[j] - b, &self.s[j * d..(j + 1) * d], q);
        }
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(yi, xi)| *yi += a * xi);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a quadratic with Hessian `H`, pairs `(s, H s)` along the axes make
    /// the two-loop recursion apply `H⁻¹` exactly.
    #[test]
    fn recovers_the_inverse_of_a_diagonal_hessian() {
        let h = [2.0, 5.0, 0.5];
        let mut lbfgs = Lbfgs::new(3, 5);
        for i in 0..3 {
            let mut s = [0.0; 3];
            s[i] = 1.0;
            let y: Vec<f64> = s.iter().zip(h).map(|(a, b)| a * b).collect();
            lbfgs.update(&s, &y);
        }
        let mut q = [1.0, 1.0, 1.0];
        lbfgs.apply(&mut q);
        for i in 0..3 {
            assert!((q[i] - 1.0 / h[i]).abs() < 1e-12, "{q:?}");
        }
    }
}
