//! Shared fixtures of the navigation integration tests: the Section 7.4
//! thesis values and independent geometric checks on simulated states
//! (computed from the RoI data with plain arithmetic, not through the
//! crate's predicates or the solver's reports).

#![allow(dead_code)]

use navigation::nexus;

/// The thesis's transition times (Section 7.4): `(from, to, seconds)`, RoI
/// numbered from 0.
pub const THESIS: [(usize, usize, f64); 6] = [
    (0, 2, 18.0),
    (2, 0, 18.0),
    (1, 3, 20.0),
    (3, 1, 20.0),
    (1, 2, 16.0),
    (2, 1, 16.0),
];

/// How far from the thesis's value a computed time may be (seconds).
pub const TOLERANCE: f64 = 1.0;

/// `‖a − b‖` in the plane.
pub fn dist(a: &[f64], b: &[f64]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The RoI (other than `except`) the robot ball at `x` meets, if any.
pub fn meets(x: &[f64], except: &[usize]) -> Option<usize> {
    (0..nexus::ROIS.len()).find(|z| {
        !except.contains(z) && dist(x, &nexus::ROIS[*z].1) <= nexus::RADIUS + nexus::ROIS[*z].2
    })
}

/// Whether the whole robot ball at `x` is inside RoI `z`.
pub fn inside(x: &[f64], z: usize) -> bool {
    dist(x, &nexus::ROIS[z].1) + nexus::RADIUS < nexus::ROIS[z].2
}

/// The median, 99th percentile and maximum of `values`.
pub fn quantiles(mut values: Vec<f64>) -> (f64, f64, f64) {
    values.sort_by(f64::total_cmp);
    let at = |q: f64| values[((values.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.99), at(1.0))
}
