//! The offline tube feedback `κ` that the closed loop adds to the nominal
//! input: `u = ū + κ` (4.8), (D.6), (E.6), applied as in Algorithms 1, 4, 5.
//!
//! In every case `κ` depends only on the deviation between the real and the
//! nominal state, and `e − ē = (x − x_d) − (x̄ − x_d) = x − x̄`, so it takes the
//! model states `x` and `x̄` directly.

/// The tube feedback of a design.
#[derive(Clone, Debug, PartialEq)]
pub enum TubeFeedback {
    /// `κ(e, ē) = −k S (e − ē)` (4.12), (E.8), with `S = diag(directions)`,
    /// entries ±1 (`S = I` in the thesis; App. E needs `diag(1, 1, −1)`,
    /// see `docs/tube.md`).
    Proportional {
        /// The gain `k`.
        gain: f64,
        /// The diagonal of `S`.
        directions: Vec<f64>,
    },
    /// `κ(e, ē, v, v̄) = −k (e − ē) − k (v − v̄)` (D.8), for states stacked as
    /// `[x; v]`.
    PositionVelocity {
        /// The gain `k`.
        gain: f64,
    },
}

impl TubeFeedback {
    /// Writes `κ` for the real state `state` and nominal state `nominal`
    /// into `out` (length `m`).
    ///
    /// # Panics
    /// When the lengths do not match the design.
    pub fn kappa(&self, state: &[f64], nominal: &[f64], out: &mut [f64]) {
        assert_eq!(
            state.len(),
            nominal.len(),
            "kappa: states of different lengths"
        );
        match self {
            TubeFeedback::Proportional { gain, directions } => {
                assert_eq!(out.len(), state.len(), "kappa: input of the wrong length");
                for (j, o) in out.iter_mut().enumerate() {
                    *o = -gain * directions[j] * (state[j] - nominal[j]);
                }
            }
            TubeFeedback::PositionVelocity { gain } => {
                let n = out.len();
                assert_eq!(state.len(), 2 * n, "kappa: state is not [x; v]");
                for (j, o) in out.iter_mut().enumerate() {
                    let dev = (state[j] - nominal[j]) + (state[n + j] - nominal[n + j]);
                    *o = -gain * dev;
                }
            }
        }
    }

    /// Writes the applied input `u = ū + κ(x, x̄)` (4.8) into `out`.
    pub fn control(&self, nominal_input: &[f64], state: &[f64], nominal: &[f64], out: &mut [f64]) {
        self.kappa(state, nominal, out);
        for (o, u) in out.iter_mut().zip(nominal_input) {
            *o += u;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_and_position_velocity() {
        let p = TubeFeedback::Proportional {
            gain: 2.0,
            directions: vec![1.0, -1.0],
        };
        let mut u = [0.0; 2];
        p.control(&[0.5, 0.5], &[1.0, 1.0], &[0.75, 0.0], &mut u);
        assert_eq!(u, [0.0, 2.5]);
        let d = TubeFeedback::PositionVelocity { gain: 3.0 };
        let mut k = [0.0];
        d.kappa(&[1.0, 2.0], &[0.5, 1.0], &mut k);
        assert_eq!(k, [-4.5]);
    }
}
