//! The sampled estimate of a supremum over a product of constraint sets,
//! used for the constants of (4.11), (4.5), (D.3) and the Lipschitz constants
//! of App. D when the caller does not give them.
//!
//! Method: evaluate the objective at the centre, at every corner of the unit
//! cube (when there are at most 2^10 of them), and at a Latin hypercube of
//! [`Sampling::samples`] points, all mapped onto the sets by
//! [`Region::from_unit`]; then run a compass search (coordinate steps
//! `±s`, halving `s` when no step improves, down to [`Sampling::min_step`])
//! from the [`Sampling::starts`] best points. The result is the largest value
//! seen. It is a *sampled estimate*, not a guaranteed bound: a narrow peak
//! between samples that no local search reaches is missed. The designs
//! therefore multiply it by [`Sampling::safety_factor`] and say so in the
//! method string of every computed constant.

use dynamics::SplitMix64;

use crate::tube::sets::Region;

/// Settings of the sampled estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampling {
    /// Latin-hypercube points.
    pub samples: usize,
    /// Local searches, started from the best points found.
    pub starts: usize,
    /// The compass search stops when its step (in unit-cube coordinates, the
    /// cube having side 2) falls below this.
    pub min_step: f64,
    /// The most objective evaluations of one local search.
    pub evaluations_per_start: usize,
    /// The factor (≥ 1) applied to the estimate to make it conservative:
    /// upper bounds are multiplied by it, lower bounds divided by it.
    pub safety_factor: f64,
    /// The seed of the Latin hypercube.
    pub seed: u64,
}

impl Default for Sampling {
    /// 512 samples, 8 local searches to step 1e-8, safety factor 1.05, seed
    /// 2019 (fixed, so that designs are reproducible).
    fn default() -> Sampling {
        Sampling {
            samples: 512,
            starts: 8,
            min_step: 1e-8,
            evaluations_per_start: 4000,
            safety_factor: 1.05,
            seed: 2019,
        }
    }
}

/// The largest value found and where.
#[derive(Clone, Debug, PartialEq)]
pub struct Extremum {
    /// The largest objective value seen (before any safety factor).
    pub value: f64,
    /// The point of the product set where it was seen.
    pub at: Vec<f64>,
    /// Objective evaluations spent.
    pub evaluations: usize,
}

/// The objective was not finite at a point of the sets (the model is not
/// defined there, e.g. the vehicle of App. E at `e_d = 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    /// The point of the product set.
    pub at: Vec<f64>,
}

impl Sampling {
    /// The method string of a constant computed with these settings.
    pub fn describe(&self, what: &str) -> String {
        format!(
            "sampled estimate, not a guaranteed bound: {what} maximised over the centre, the corners \
             (up to 2^10) and {} Latin-hypercube points of the sets (seed {}), refined by compass \
             search from the best {} to step {:e}, with safety factor {}",
            self.samples, self.seed, self.starts, self.min_step, self.safety_factor
        )
    }

    /// Maximises `objective` over `regions[0] × regions[1] × …` (points are
    /// the concatenation of one point per region).
    ///
    /// Errors with the first point where the objective is not finite.
    pub fn maximise(
        &self,
        regions: &[&Region],
        mut objective: impl FnMut(&[f64]) -> f64,
    ) -> Result<Extremum, NonFinite> {
        let mut search = Search {
            regions,
            point: vec![0.0; regions.iter().map(|r| r.dim()).sum()],
            evaluations: 0,
            objective: &mut objective,
        };
        let mut scored = Vec::new();
        for c in self.candidates(search.point.len()) {
            let v = search.value(&c)?;
            scored.push((v, c));
        }
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut best = scored[0].clone();
        for (v, c) in scored.into_iter().take(self.starts) {
            let local = self.compass(&mut search, c, v)?;
            if local.0 > best.0 {
                best = local;
            }
        }
        search.map(&best.1);
        Ok(Extremum {
            value: best.0,
            at: search.point,
            evaluations: search.evaluations,
        })
    }

    /// The centre, the cube's corners (up to 2^10) and the Latin hypercube.
    fn candidates(&self, dim: usize) -> Vec<Vec<f64>> {
        let mut out = vec![vec![0.0; dim]];
        if dim <= 10 {
            for mask in 0..1usize << dim {
                out.push(
                    (0..dim)
                        .map(|j| if mask >> j & 1 == 1 { 1.0 } else { -1.0 })
                        .collect(),
                );
            }
        }
        let mut rng = SplitMix64::new(self.seed);
        let n = self.samples;
        let strata: Vec<Vec<usize>> = (0..dim).map(|_| permutation(n, &mut rng)).collect();
        for i in 0..n {
            out.push(
                strata
                    .iter()
                    .map(|s| -1.0 + 2.0 * (s[i] as f64 + rng.unit()) / n as f64)
                    .collect(),
            );
        }
        out
    }

    /// Compass search from `c` (value `v`) inside the unit cube.
    fn compass(
        &self,
        search: &mut Search<'_, impl FnMut(&[f64]) -> f64>,
        mut c: Vec<f64>,
        mut v: f64,
    ) -> Result<(f64, Vec<f64>), NonFinite> {
        let budget = search.evaluations + self.evaluations_per_start;
        let mut step = 0.5;
        while step >= self.min_step && search.evaluations < budget {
            let mut improved = false;
            for j in 0..c.len() {
                for sign in [1.0, -1.0] {
                    let mut trial = c.clone();
                    trial[j] = (trial[j] + sign * step).clamp(-1.0, 1.0);
                    let tv = search.value(&trial)?;
                    if tv > v {
                        (v, c, improved) = (tv, trial, true);
                    }
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        Ok((v, c))
    }
}

/// The objective over unit-cube coordinates, with its evaluation count.
struct Search<'a, F> {
    regions: &'a [&'a Region],
    point: Vec<f64>,
    evaluations: usize,
    objective: &'a mut F,
}

impl<F: FnMut(&[f64]) -> f64> Search<'_, F> {
    /// Maps unit coordinates `c` onto the product set, into `self.point`.
    fn map(&mut self, c: &[f64]) {
        let mut start = 0;
        for r in self.regions {
            let end = start + r.dim();
            r.from_unit(&c[start..end], &mut self.point[start..end]);
            start = end;
        }
    }

    fn value(&mut self, c: &[f64]) -> Result<f64, NonFinite> {
        self.map(c);
        self.evaluations += 1;
        let v = (self.objective)(&self.point);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(NonFinite {
                at: self.point.clone(),
            })
        }
    }
}

/// A uniformly random permutation of `0..n` (Fisher–Yates).
fn permutation(n: usize, rng: &mut SplitMix64) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        p.swap(i, rng.below(i + 1));
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tube::sets::BoxSet;

    #[test]
    fn finds_an_interior_peak_and_a_corner() {
        let b = Region::Box(BoxSet::new(vec![-2.0, 0.0], vec![3.0, 1.0]));
        let s = Sampling {
            samples: 64,
            ..Sampling::default()
        };
        // Interior peak at (0.3, 0.7).
        let e = s
            .maximise(&[&b], |p| {
                -((p[0] - 0.3).powi(2) + 4.0 * (p[1] - 0.7).powi(2))
            })
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert!(e.value > -1e-12 && (e.at[0] - 0.3).abs() < 1e-6, "{e:?}");
        // Linear objective: a corner.
        let e = s
            .maximise(&[&b], |p| p[0] - p[1])
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(e.at, vec![3.0, 0.0]);
    }

    #[test]
    fn searches_the_product_and_reports_non_finite_points() {
        let x = Region::Box(BoxSet::symmetric(1, 1.0));
        let u = Region::Ball {
            dim: 2,
            radius: 2.0,
        };
        let s = Sampling::default();
        let e = s
            .maximise(&[&x, &u], |p| p[0] + p[1] + p[2])
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert!((e.value - (1.0 + 2.0 * 2f64.sqrt())).abs() < 1e-6, "{e:?}");
        let bad = s.maximise(&[&x], |p| 1.0 / p[0]).expect_err("must fail");
        assert_eq!(bad.at, vec![0.0]);
    }
}
