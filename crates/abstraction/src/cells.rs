//! The compliant cell decomposition `Ŝ` of Section 6.5.2: a uniform grid
//! `S̄` of diameter at most `d_max` over a box-shaped region of interest,
//! intersected with the user's decomposition `S`, `Ŝ = {S̄_l ∩ S_ℓ} \ {∅}`.
//!
//! Every cell lies in one grid cell and in at most one region of `S`, whose
//! services it keeps; the parts of a grid cell that no region covers are
//! split along the regions' faces into boxes without services. All cells
//! are boxes of diameter at most `d_max` (Remark 6.4 keeps the
//! discretization well-posed), with disjoint interiors, covering the region
//! of interest.

use std::collections::BTreeSet;

use crate::cuboid::Cuboid;
use crate::decomposition::Decomposition;
use crate::error::AbstractionError;

/// The index of a cell of `Ŝ`, a state of every agent's WTS (Def. 6.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CellId(pub usize);

/// A cell of `Ŝ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The box.
    pub bounds: Cuboid,
    /// The index of the region of `S` containing it, if any.
    pub region: Option<usize>,
}

/// A safe default for the `max_cells` argument of [`Cells::compliant`]
/// (about a gigabyte of cells on this machine).
pub const MAX_GRID_CELLS: usize = 10_000_000;

/// The compliant decomposition `Ŝ` with a grid index for point location.
#[derive(Clone, Debug)]
pub struct Cells {
    roi: Cuboid,
    counts: Vec<usize>,
    side: Vec<f64>,
    cells: Vec<Cell>,
    /// `starts[g]..starts[g + 1]` are the cells of grid cell `g`.
    starts: Vec<usize>,
    decomposition: Decomposition,
}

static NO_SERVICES: BTreeSet<String> = BTreeSet::new();

impl Cells {
    /// `Ŝ` for a grid of diameter at most `d_max` over `roi`: axis `a` is cut
    /// into `ceil(width_a sqrt(n) / d_max)` equal parts, so that every grid
    /// cell has diagonal at most `d_max` (square cells when the widths allow).
    ///
    /// # Errors
    /// `d_max` not positive, a decomposition of another dimension, or more
    /// than `max_cells` grid cells (counted before any is built; see
    /// [`MAX_GRID_CELLS`]).
    pub fn compliant(
        roi: Cuboid,
        d_max: f64,
        decomposition: &Decomposition,
        max_cells: usize,
    ) -> Result<Cells, AbstractionError> {
        crate::boundedness::positive("d_max", d_max)?;
        let n = roi.dim();
        if decomposition.dim() != n {
            return Err(AbstractionError::DimensionMismatch {
                name: "the decomposition".into(),
                got: decomposition.dim(),
                expected: n,
            });
        }
        for region in decomposition.regions() {
            let b = &region.bounds;
            let axis = (0..n).find(|&k| b.lo()[k] < roi.lo()[k] || b.hi()[k] > roi.hi()[k]);
            if let Some(axis) = axis {
                return Err(AbstractionError::RegionOutside {
                    name: region.name.clone(),
                    axis,
                    lo: b.lo()[axis],
                    hi: b.hi()[axis],
                    roi_lo: roi.lo()[axis],
                    roi_hi: roi.hi()[axis],
                });
            }
        }
        let widths: Vec<f64> = roi.lo().iter().zip(roi.hi()).map(|(l, h)| h - l).collect();
        let counts: Vec<usize> = widths
            .iter()
            .map(|w| {
                ((w * (n as f64).sqrt() / d_max).ceil().max(1.0)).min(u32::MAX as f64) as usize
            })
            .collect();
        let total = counts
            .iter()
            .fold(1u128, |acc, &k| acc.saturating_mul(k as u128));
        if total > max_cells as u128 {
            return Err(AbstractionError::TooManyCells {
                d_max,
                cells: total,
                limit: max_cells,
            });
        }
        let side: Vec<f64> = widths
            .iter()
            .zip(&counts)
            .map(|(w, &k)| w / k as f64)
            .collect();
        let mut cells = Cells {
            roi,
            counts,
            side,
            cells: Vec::new(),
            starts: vec![0],
            decomposition: decomposition.clone(),
        };
        let overlapping = cells.regions_per_grid_cell();
        for (g, regions) in overlapping.iter().enumerate() {
            let grid = cells.grid_box(&cells.unflatten(g));
            cells.split(&grid, regions);
            cells.starts.push(cells.cells.len());
        }
        Ok(cells)
    }

    /// For each grid cell, the regions overlapping it.
    fn regions_per_grid_cell(&self) -> Vec<Vec<usize>> {
        let mut lists = vec![Vec::new(); self.starts_len()];
        for (k, region) in self.decomposition.regions().iter().enumerate() {
            let Some(clipped) = region.bounds.intersection(&self.roi) else {
                continue;
            };
            let ranges = self.index_ranges(clipped.lo(), clipped.hi());
            for_each_index(&ranges, |index| lists[self.flatten(index)].push(k));
        }
        lists
    }

    fn starts_len(&self) -> usize {
        self.counts.iter().product()
    }

    /// Appends the cells of one grid cell: its intersections with the
    /// regions, then the uncovered rest cut along the regions' faces.
    fn split(&mut self, grid: &Cuboid, regions: &[usize]) {
        let parts: Vec<(usize, Cuboid)> = regions
            .iter()
            .filter_map(|&k| {
                let r = &self.decomposition.regions()[k];
                r.bounds.intersection(grid).map(|b| (k, b))
            })
            .collect();
        let cuts: Vec<Vec<f64>> = (0..grid.dim())
            .map(|a| {
                let mut c: Vec<f64> = vec![grid.lo()[a], grid.hi()[a]];
                c.extend(parts.iter().flat_map(|(_, b)| [b.lo()[a], b.hi()[a]]));
                c.sort_by(f64::total_cmp);
                c.dedup();
                c
            })
            .collect();
        for (k, bounds) in parts.iter().cloned() {
            self.cells.push(Cell {
                bounds,
                region: Some(k),
            });
        }
        let ranges: Vec<(usize, usize)> = cuts.iter().map(|c| (0, c.len() - 1)).collect();
        for_each_index(&ranges, |index| {
            let lo: Vec<f64> = index.iter().enumerate().map(|(a, &i)| cuts[a][i]).collect();
            let hi: Vec<f64> = index
                .iter()
                .enumerate()
                .map(|(a, &i)| cuts[a][i + 1])
                .collect();
            let Some(piece) = Cuboid::new(lo, hi) else {
                return;
            };
            let centre = piece.centre();
            if !parts.iter().any(|(_, b)| b.contains(&centre)) {
                self.cells.push(Cell {
                    bounds: piece,
                    region: None,
                });
            }
        });
    }

    /// The grid-index ranges (half-open) of the grid cells meeting `[lo, hi]`.
    fn index_ranges(&self, lo: &[f64], hi: &[f64]) -> Vec<(usize, usize)> {
        (0..self.counts.len())
            .map(|a| (self.axis_index(a, lo[a]), self.axis_index(a, hi[a]) + 1))
            .collect()
    }

    /// The grid index on axis `a` of coordinate `x`, clamped to the grid.
    fn axis_index(&self, a: usize, x: f64) -> usize {
        let k = ((x - self.roi.lo()[a]) / self.side[a]).floor();
        k.clamp(0.0, (self.counts[a] - 1) as f64) as usize
    }

    fn flatten(&self, index: &[usize]) -> usize {
        index
            .iter()
            .zip(&self.counts)
            .fold(0, |acc, (&i, &k)| acc * k + i)
    }

    fn unflatten(&self, mut g: usize) -> Vec<usize> {
        let mut index = vec![0; self.counts.len()];
        for a in (0..self.counts.len()).rev() {
            index[a] = g % self.counts[a];
            g /= self.counts[a];
        }
        index
    }

    /// The box of the grid cell `index`; the last cell of each axis ends
    /// exactly at the region of interest's upper bound.
    fn grid_box(&self, index: &[usize]) -> Cuboid {
        let (lo, hi) = index
            .iter()
            .enumerate()
            .map(|(a, &i)| {
                let at = |k: usize| {
                    if k == self.counts[a] {
                        self.roi.hi()[a]
                    } else {
                        self.roi.lo()[a] + k as f64 * self.side[a]
                    }
                };
                (at(i), at(i + 1))
            })
            .unzip();
        Cuboid::new(lo, hi).expect("grid cells have positive width")
    }

    /// The number of cells `|Î|`.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there are no cells (never, for a valid region of interest).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The cell `id`.
    ///
    /// # Panics
    /// When `id` is out of range.
    pub fn cell(&self, id: CellId) -> &Cell {
        &self.cells[id.0]
    }

    /// All cells with their ids.
    pub fn iter(&self) -> impl Iterator<Item = (CellId, &Cell)> {
        self.cells.iter().enumerate().map(|(k, c)| (CellId(k), c))
    }

    /// The region of interest.
    pub fn roi(&self) -> &Cuboid {
        &self.roi
    }

    /// The grid cells per axis.
    pub fn grid_counts(&self) -> &[usize] {
        &self.counts
    }

    /// The decomposition `S` the cells comply with.
    pub fn decomposition(&self) -> &Decomposition {
        &self.decomposition
    }

    /// `d̂_max`, the largest cell diameter.
    pub fn diameter(&self) -> f64 {
        self.cells
            .iter()
            .map(|c| c.bounds.diameter())
            .fold(0.0, f64::max)
    }

    /// `L_i(l)`: the services cell `id` offers to `agent`.
    pub fn services(&self, agent: usize, id: CellId) -> &BTreeSet<String> {
        self.cells[id.0]
            .region
            .and_then(|k| self.decomposition.regions()[k].services.get(&agent))
            .unwrap_or(&NO_SERVICES)
    }

    /// A cell containing `x` (on shared faces, the one of the lowest grid
    /// cell, then the first built), or `None` outside the region of interest.
    pub fn locate(&self, x: &[f64]) -> Option<CellId> {
        if x.len() != self.roi.dim() || !self.roi.contains(x) {
            return None;
        }
        let index: Vec<usize> = (0..x.len()).map(|a| self.axis_index(a, x[a])).collect();
        let g = self.flatten(&index);
        (self.starts[g]..self.starts[g + 1])
            .find(|&k| self.cells[k].bounds.contains(x))
            .map(CellId)
    }

    /// An upper bound on the number of cells [`Cells::within`] can return
    /// for radius `r` at any point, computed without enumerating them: the
    /// grid cells a box of side `2r` can meet, `Π_a min(k_a, ⌈2r/s_a⌉ + 1)`,
    /// times the most cells of one grid cell, at most every cell.
    pub fn ball_bound(&self, r: f64) -> usize {
        let grid = self
            .counts
            .iter()
            .zip(&self.side)
            .fold(1u128, |acc, (&k, &s)| {
                let across = (2.0 * r / s).ceil().clamp(0.0, k as f64 - 1.0) as u128 + 1;
                acc.saturating_mul(across)
            });
        let pieces = self
            .starts
            .windows(2)
            .map(|w| w[1] - w[0])
            .max()
            .unwrap_or(1) as u128;
        grid.saturating_mul(pieces).min(self.cells.len() as u128) as usize
    }

    /// The cells at distance less than `r` from `x`, that is the cells whose
    /// interior meets the open ball `B(x, r)`, ascending.
    pub fn within(&self, x: &[f64], r: f64) -> Vec<CellId> {
        let mut found = Vec::new();
        if r.is_nan() || r <= 0.0 || x.len() != self.roi.dim() {
            return found;
        }
        let lo: Vec<f64> = x.iter().map(|v| v - r).collect();
        let hi: Vec<f64> = x.iter().map(|v| v + r).collect();
        let outside = (0..x.len()).any(|a| hi[a] < self.roi.lo()[a] || lo[a] > self.roi.hi()[a]);
        if outside {
            return found;
        }
        let ranges = self.index_ranges(&lo, &hi);
        for_each_index(&ranges, |index| {
            let g = self.flatten(index);
            for k in self.starts[g]..self.starts[g + 1] {
                if self.cells[k].bounds.distance(x) < r {
                    found.push(CellId(k));
                }
            }
        });
        found.sort_unstable();
        found
    }
}

/// Calls `f` on every multi-index of the product of half-open `ranges`.
fn for_each_index(ranges: &[(usize, usize)], mut f: impl FnMut(&[usize])) {
    if ranges.iter().any(|(a, b)| a >= b) {
        return;
    }
    let mut index: Vec<usize> = ranges.iter().map(|r| r.0).collect();
    loop {
        f(&index);
        let mut axis = ranges.len();
        loop {
            if axis == 0 {
                return;
            }
            axis -= 1;
            index[axis] += 1;
            if index[axis] < ranges[axis].1 {
                break;
            }
            index[axis] = ranges[axis].0;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::decomposition::Region;

    fn square(lo: [f64; 2], hi: [f64; 2]) -> Cuboid {
        Cuboid::new(lo.to_vec(), hi.to_vec()).expect("box")
    }

    #[test]
    fn the_ball_bound_bounds_every_ball() {
        let services = BTreeMap::from([(0, BTreeSet::from(["goal".to_string()]))]);
        let goal = Region::new("goal", vec![0.3, 0.3], vec![0.7, 0.7], services).expect("region");
        let s = Decomposition::new(1, 2, vec![goal]).expect("S");
        let cells = Cells::compliant(square([0.0, 0.0], [2.0, 2.0]), 0.2, &s, MAX_GRID_CELLS)
            .expect("cells");
        for r in [0.01, 0.1, 0.3, 1.0, 5.0] {
            let bound = cells.ball_bound(r);
            for i in 0..=20 {
                for j in 0..=20 {
                    let x = [i as f64 / 10.0, j as f64 / 10.0];
                    assert!(cells.within(&x, r).len() <= bound, "r = {r} at {x:?}");
                }
            }
        }
        assert_eq!(cells.ball_bound(5.0), cells.iter().count());
    }

    #[test]
    fn the_grid_is_counted_against_max_cells_before_it_is_built() {
        let s = Decomposition::new(1, 2, Vec::new()).expect("S");
        // ceil(sqrt(2) / 0.5) = 3 parts per axis: 9 grid cells.
        let grid = |limit| Cells::compliant(square([0.0, 0.0], [1.0, 1.0]), 0.5, &s, limit);
        assert!(matches!(
            grid(8),
            Err(AbstractionError::TooManyCells {
                cells: 9,
                limit: 8,
                ..
            })
        ));
        assert_eq!(grid(9).expect("within the limit").grid_counts(), &[3, 3]);
    }

    #[test]
    fn grid_over_a_partly_covered_region_of_interest() {
        let services = BTreeMap::from([(0, BTreeSet::from(["goal".to_string()]))]);
        let goal = Region::new("goal", vec![0.3, 0.3], vec![0.7, 0.7], services).expect("region");
        let s = Decomposition::new(1, 2, vec![goal]).expect("S");
        let cells = Cells::compliant(square([0.0, 0.0], [1.0, 1.0]), 0.5, &s, MAX_GRID_CELLS)
            .expect("cells");
        // ceil(1 · sqrt(2) / 0.5) = 3 parts per axis.
        assert_eq!(cells.grid_counts(), &[3, 3]);
        assert!(cells.diameter() <= 0.5);
        let volume: f64 = cells.iter().map(|(_, c)| c.bounds.volume()).sum();
        assert!((volume - 1.0).abs() < 1e-12);
        let centre = cells.locate(&[0.5, 0.5]).expect("inside");
        assert!(cells.services(0, centre).contains("goal"));
        let corner = cells.locate(&[0.05, 0.05]).expect("inside");
        assert!(cells.services(0, corner).is_empty());
        assert_eq!(cells.locate(&[1.5, 0.5]), None);
        // The goal region meets all 9 grid cells: 9 labelled pieces.
        assert_eq!(cells.iter().filter(|(_, c)| c.region.is_some()).count(), 9);
        let near = cells.within(&[0.5, 0.5], 1e-3);
        assert_eq!(near, vec![centre]);
    }
}
