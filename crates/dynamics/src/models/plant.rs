//! [`Plant`]: every model of this crate behind one type. [`Model`] is not
//! object-safe (its `rhs` is generic over the scalar), so a scenario that
//! chooses the model per agent at run time stores this enum instead of a
//! `Box<dyn Model>`.

use super::{
    AuvErrorKinematics, AuvKinematics, DampedOscillator, Omnidirectional, SecondOrder,
    Section44Agent, Unicycle,
};
use crate::expr::{ExprField, ExprModel};
use crate::model::{Model, Scalar};

/// One of the models of this crate, chosen at run time.
#[derive(Clone, Debug, PartialEq)]
pub enum Plant {
    /// The Section 4.4 agent.
    Section44(Section44Agent),
    /// `ẋ = f(x, u)` from expressions.
    FirstOrder(ExprModel),
    /// (D.2) with the drift from expressions.
    SecondOrder(SecondOrder<ExprField>),
    /// (D.2) with the built-in spring-damper-drag drift.
    DampedSecondOrder(SecondOrder<DampedOscillator>),
    /// App. E in configuration coordinates.
    Auv(AuvKinematics),
    /// App. E in the error coordinates (E.4).
    AuvError(AuvErrorKinematics),
    /// The unicycle.
    Unicycle(Unicycle),
    /// The omnidirectional robot.
    Omnidirectional(Omnidirectional),
}

/// Calls `$body` with `$m` bound to the model inside `$plant`.
macro_rules! dispatch {
    ($plant:expr, $m:ident => $body:expr) => {
        match $plant {
            Plant::Section44($m) => $body,
            Plant::FirstOrder($m) => $body,
            Plant::SecondOrder($m) => $body,
            Plant::DampedSecondOrder($m) => $body,
            Plant::Auv($m) => $body,
            Plant::AuvError($m) => $body,
            Plant::Unicycle($m) => $body,
            Plant::Omnidirectional($m) => $body,
        }
    };
}

impl Model for Plant {
    fn state_dim(&self) -> usize {
        dispatch!(self, m => m.state_dim())
    }

    fn input_dim(&self) -> usize {
        dispatch!(self, m => m.input_dim())
    }

    fn rhs<S: Scalar>(&self, t: f64, x: &[S], u: &[S], dx: &mut [S]) {
        dispatch!(self, m => m.rhs(t, x, u, dx))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::HeadingSign;

    fn rhs<M: Model>(m: &M, x: &[f64], u: &[f64]) -> Vec<f64> {
        let mut dx = vec![0.0; m.state_dim()];
        m.rhs(0.0, x, u, &mut dx);
        dx
    }

    /// Every variant reports its model's dimensions and right-hand side.
    #[test]
    fn dispatches_to_the_inner_model() {
        let none: &[(&str, f64)] = &[];
        let field = ExprField::new(1, &["-x1 - v1"], none).unwrap_or_else(|e| panic!("{e}"));
        let damped = DampedOscillator::new(vec![1.0], vec![1.0], vec![0.0])
            .unwrap_or_else(|e| panic!("{e}"));
        let plants = [
            Plant::Section44(Section44Agent),
            Plant::FirstOrder(
                ExprModel::new(1, 1, &["u1 - x1"], none).unwrap_or_else(|e| panic!("{e}")),
            ),
            Plant::SecondOrder(
                SecondOrder::new(field, &[vec![2.0]]).unwrap_or_else(|e| panic!("{e}")),
            ),
            Plant::DampedSecondOrder(
                SecondOrder::new(damped, &[vec![2.0]]).unwrap_or_else(|e| panic!("{e}")),
            ),
            Plant::Auv(AuvKinematics),
            Plant::AuvError(AuvErrorKinematics {
                sign: HeadingSign::Flipped,
            }),
            Plant::Unicycle(Unicycle),
            Plant::Omnidirectional(Omnidirectional::default()),
        ];
        let dims: Vec<(usize, usize)> = plants
            .iter()
            .map(|p| (p.state_dim(), p.input_dim()))
            .collect();
        assert_eq!(
            dims,
            [
                (2, 2),
                (1, 1),
                (2, 1),
                (2, 1),
                (4, 3),
                (3, 3),
                (3, 2),
                (3, 3)
            ]
        );
        let point = |n: usize| (0..n).map(|i| 0.3 + 0.1 * i as f64).collect::<Vec<f64>>();
        for p in &plants {
            let (x, u) = (point(p.state_dim()), point(p.input_dim()));
            let want = dispatch!(p, m => rhs(m, &x, &u));
            assert_eq!(rhs(p, &x, &u), want);
        }
        // The two second-order forms are the same model.
        assert_eq!(
            rhs(&plants[2], &[0.3, 0.4], &[0.3]),
            rhs(&plants[3], &[0.3, 0.4], &[0.3])
        );
    }
}
