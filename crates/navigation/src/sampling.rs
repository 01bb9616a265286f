//! Clearances between the sampling instants (beyond the thesis;
//! `docs/navigation.md`, "Between the sampling instants").
//!
//! The DFHOCP (7.8) imposes its collision and RoI-avoidance constraints
//! at the prediction instants `t_k + s h`; Problem 7.1 asks them at every
//! `t`. Between two instants a robot moves along a path of length at most
//! `L = v̄ h` which, for a robot whose input is held over the period and
//! whose heading turns by at most `α = ω̄ h`, stays within the sagitta
//! `e = L α / 8` of the straight chord between its sampled positions,
//! point for point in time. A chord of length `L` whose ends are at least
//! `R + δ` from a centre comes no closer than `√((R + δ)² − L²/4)`; with
//! the path's deviation `e` the constraint `‖p − c‖ ≥ R` holds all along
//! when
//!
//! ```text
//!     δ ≥ √((R + e)² + L²/4) − R.
//! ```
//!
//! For two robots the relative position moves along the difference of
//! the two paths: `L = L_i + L_j`, `e = e_i + e_j`, `R = 𝔯_i + 𝔯_j`; for a
//! RoI (static), `L = L_i`, `e = e_i`, `R = 𝔯_i + p_z`.

/// How far a robot can move between two sampling instants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodMotion {
    /// `L`: the longest path over one period.
    pub travel: f64,
    /// `e`: the farthest the path strays from the chord between its ends
    /// (0 for a straight path).
    pub sagitta: f64,
}

impl PeriodMotion {
    /// The omnidirectional robot `ṗ = u_{1,2}` (world frame) or
    /// `ṗ = R(θ) u_{1,2}`, `θ̇ = u_3` (body frame, the Nexus of Sec. 7.4)
    /// with its inputs held over a period `h` inside the box
    /// `[lower, upper]`: `v̄` is the largest `‖(u_1, u_2)‖` of the box
    /// (rotation keeps the norm), the heading turns by at most `|u_3| h`
    /// (body frame; a world-frame path is straight).
    pub fn omnidirectional(lower: &[f64], upper: &[f64], body_frame: bool, h: f64) -> PeriodMotion {
        let largest = |k: usize| lower[k].abs().max(upper[k].abs());
        let travel = largest(0).hypot(largest(1)) * h;
        let turn = if body_frame { largest(2) * h } else { 0.0 };
        PeriodMotion {
            travel,
            sagitta: travel * turn / 8.0,
        }
    }

    /// The relative motion of two robots.
    pub fn relative(self, other: PeriodMotion) -> PeriodMotion {
        PeriodMotion {
            travel: self.travel + other.travel,
            sagitta: self.sagitta + other.sagitta,
        }
    }

    /// `δ = √((R + e)² + L²/4) − R`: the clearance beyond `radius` that,
    /// met at both ends of a period, keeps `radius` all along it.
    pub fn clearance(self, radius: f64) -> f64 {
        (radius + self.sagitta).hypot(self.travel / 2.0) - radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Paths of the body-frame robot sampled finely: whenever both ends of
    /// a period keep `R + δ` from the origin, every point keeps `R`; and a
    /// smaller clearance is crossed by some path (the bound is close).
    #[test]
    fn the_clearance_keeps_every_point_of_a_period() {
        let (r, h) = (1.2, 0.2);
        let motion = PeriodMotion::omnidirectional(&[-1.0; 3], &[1.0; 3], true, h);
        let delta = motion.clearance(r);
        assert!(delta > 0.0 && delta < motion.travel / 2.0, "{delta}");
        let mut closest_allowed = f64::INFINITY;
        let mut closest_tight = f64::INFINITY;
        for a in 0..72 {
            for turn in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                let heading = a as f64 * 5f64.to_radians();
                let path = |d: f64| arc(heading, [1.0, 1.0], turn, h, d);
                // Place the path so that its chord's midpoint is nearest
                // to the origin, at the distance that puts both ends at
                // exactly `R + δ`.
                let (p0, p1) = (path(0.0), path(1.0));
                let mid = [(p0[0] + p1[0]) / 2.0, (p0[1] + p1[1]) / 2.0];
                let half = ((p1[0] - p0[0]).hypot(p1[1] - p0[1])) / 2.0;
                let normal = [
                    -(p1[1] - p0[1]) / (2.0 * half),
                    (p1[0] - p0[0]) / (2.0 * half),
                ];
                for side in [-1.0, 1.0] {
                    for (clearance, closest) in [
                        (delta, &mut closest_allowed),
                        (0.5 * delta, &mut closest_tight),
                    ] {
                        let depth = ((r + clearance).powi(2) - half * half).sqrt();
                        let shift = [
                            side * depth * normal[0] - mid[0],
                            side * depth * normal[1] - mid[1],
                        ];
                        for i in 0..=200 {
                            let p = path(i as f64 / 200.0);
                            let d = (p[0] + shift[0]).hypot(p[1] + shift[1]);
                            *closest = closest.min(d);
                        }
                    }
                }
            }
        }
        assert!(closest_allowed >= r - 1e-12, "{closest_allowed}");
        assert!(closest_tight < r, "{closest_tight}");
    }

    /// The position at fraction `d` of a period of the body-frame robot
    /// with heading `theta0`, planar input `u` and turn rate `w`.
    fn arc(theta0: f64, u: [f64; 2], w: f64, h: f64, d: f64) -> [f64; 2] {
        let steps = 400;
        let dt = d * h / steps as f64;
        let (mut x, mut y, mut th) = (0.0, 0.0, theta0);
        for _ in 0..steps {
            let mid = th + w * dt / 2.0;
            x += (mid.cos() * u[0] - mid.sin() * u[1]) * dt;
            y += (mid.sin() * u[0] + mid.cos() * u[1]) * dt;
            th += w * dt;
        }
        [x, y]
    }

    #[test]
    fn straight_paths_need_only_the_chord() {
        let m = PeriodMotion::omnidirectional(&[-0.15; 3], &[0.15; 3], false, 0.1);
        assert_eq!(m.sagitta, 0.0);
        let pair = m.relative(m);
        assert!((pair.travel - 2.0 * 0.15 * 2f64.sqrt() * 0.1).abs() < 1e-15);
        // R = 0.8, L = 0.042: δ = √(0.64 + 0.00045) − 0.8 ≈ 2.8e-4.
        assert!((pair.clearance(0.8) - 2.8125e-4).abs() < 1e-6);
    }
}
