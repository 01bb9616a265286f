//! A model in shifted coordinates `e = x - x_d`: Chapter 4 states the
//! constraints on the error (the sets `E_i` of Section 4.4) and App. D writes
//! (D.4)-(D.5) as `ė = v, v̇ = f(e + x_d, v) + G u`.

use crate::model::{Model, Scalar};

/// `ė = f(e + offset, u)`: for a second-order model the offset is
/// `[x_d, 0]` (velocities are not shifted).
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorCoordinates<M> {
    model: M,
    offset: Vec<f64>,
}

impl<M: Model> ErrorCoordinates<M> {
    /// `model` in the coordinates `e = x - offset`.
    ///
    /// # Panics
    /// When `offset` does not have the model's state dimension.
    pub fn new(model: M, offset: Vec<f64>) -> ErrorCoordinates<M> {
        assert_eq!(
            offset.len(),
            model.state_dim(),
            "offset of the wrong length"
        );
        ErrorCoordinates { model, offset }
    }

    /// The offset `x_d`.
    pub fn offset(&self) -> &[f64] {
        &self.offset
    }

    /// The model in the original coordinates.
    pub fn inner(&self) -> &M {
        &self.model
    }
}

impl<M: Model> Model for ErrorCoordinates<M> {
    fn state_dim(&self) -> usize {
        self.model.state_dim()
    }

    fn input_dim(&self) -> usize {
        self.model.input_dim()
    }

    fn rhs<S: Scalar>(&self, t: f64, e: &[S], u: &[S], dx: &mut [S]) {
        // x = e + x_d on the stack (on the heap past 16 states).
        const STACK: usize = 16;
        let n = e.len();
        if n <= STACK {
            let mut x = [S::from(0.0); STACK];
            for ((xi, ei), oi) in x.iter_mut().zip(e).zip(&self.offset) {
                *xi = *ei + *oi;
            }
            self.model.rhs(t, &x[..n], u, dx);
        } else {
            let x: Vec<S> = e
                .iter()
                .zip(&self.offset)
                .map(|(ei, oi)| *ei + *oi)
                .collect();
            self.model.rhs(t, &x, u, dx);
        }
    }
}
