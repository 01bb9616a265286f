//! Typed indices: a region of interest, a robot, a robot class.

use std::fmt;

/// A region of interest `R_z`, `z ∈ Z` (Section 7.2.1): its index in
/// [`crate::Workspace::rois`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RoiId(pub usize);

/// A robot `i ∈ V`: its index in [`crate::Team::robots`], which is also its
/// priority in the sequential procedure (index 0 solves first).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RobotId(pub usize);

/// A class of robots sharing dynamics, bounds, radius and DFHOCP weights,
/// hence one transition table (Algorithm 2): its index in
/// [`crate::Team::classes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ClassId(pub usize);

impl fmt::Display for RoiId {
    /// 1-based, as the thesis numbers RoI (`R1`, `R2`, …) when unnamed.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "R{}", self.0 + 1)
    }
}

impl fmt::Display for RobotId {
    /// 1-based, as the thesis numbers robots.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "robot {}", self.0 + 1)
    }
}
