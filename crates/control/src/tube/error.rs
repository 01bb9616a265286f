//! Why a tube design is refused. Each message names the set, equation or
//! assumption and gives the numbers, e.g. Remark 4.8's empty input set:
//! `input set (4.18b): bound |u_1| <= 1 tightened by k·r = 1.05 becomes empty (short by 0.05)`.

use std::fmt;

use thiserror::Error;

use crate::tube::constants::ConstantId;
use crate::tube::sets::Shortfall;

/// The sets of a design, as named in messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetName {
    /// The state set `W` (Ch. 4), the position set `X` (App. D) or `E` (App. E).
    State,
    /// The velocity set `V` of App. D.
    Velocity,
    /// The input set `U`.
    Input,
    /// The disturbance set `Δ` (4.2).
    Disturbance,
}

impl SetName {
    /// The variable the set constrains, as written in messages.
    fn variable(self) -> &'static str {
        match self {
            SetName::State => "x",
            SetName::Velocity => "v",
            SetName::Input => "u",
            SetName::Disturbance => "delta",
        }
    }
}

impl fmt::Display for SetName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SetName::State => "state set",
            SetName::Velocity => "velocity set",
            SetName::Input => "input set",
            SetName::Disturbance => "disturbance set",
        })
    }
}

/// A refused tube design.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TubeError {
    /// A tightened set is empty (Remark 4.8, Remark D.3, Remark E.2).
    #[error("{set} {equation}: bound {} tightened by {by_label} = {} becomes empty (short by {})",
        bound_text(*set, shortfall), num(shortfall.by), num(shortfall.short_by()))]
    EmptySet {
        /// Which set.
        set: SetName,
        /// The tightening equation, e.g. `(4.18b)`.
        equation: &'static str,
        /// How the amount is written, e.g. `k·r`.
        by_label: &'static str,
        /// The component, its room and the amount removed.
        shortfall: Shortfall,
    },
    /// An assumption on the model fails at a point of the sets.
    #[error("Assumption {assumption} fails: {quantity} = {} <= 0 at {}", num(*value), point_text(at))]
    AssumptionFails {
        /// `4.3` or `D.2`.
        assumption: &'static str,
        /// The quantity that must be positive.
        quantity: &'static str,
        /// Its smallest value found.
        value: f64,
        /// Where (state and input), as `(name, values)` pairs.
        at: Vec<(&'static str, Vec<f64>)>,
    },
    /// The given gain does not satisfy (4.13), (E.9) or (D.9).
    #[error("gain k = {} does not satisfy {equation}: it must exceed {bound_text} = {}", num(*gain), num(*bound))]
    GainTooSmall {
        /// The equation.
        equation: &'static str,
        /// The gain given.
        gain: f64,
        /// The bound, as a formula.
        bound_text: &'static str,
        /// The bound's value.
        bound: f64,
    },
    /// The given `ρ` does not satisfy `ρ > L/2` (D.9).
    #[error("rho = {} does not satisfy (D.9): it must exceed L/2 = {}", num(*rho), num(*bound))]
    RhoTooSmall {
        /// The `ρ` given.
        rho: f64,
        /// `L/2`.
        bound: f64,
    },
    /// A requested tube radius cannot be reached by any admissible gain.
    #[error("tube radius {} cannot be reached: {reason}", num(*radius))]
    RadiusUnattainable {
        /// The radius asked for.
        radius: f64,
        /// Why, with the numbers.
        reason: String,
    },
    /// The model is not finite at a point of the sets.
    #[error(
        "the model's Jacobian is not finite at {} (is the model defined on the whole {set}?)",
        point_text(at)
    )]
    NonFinite {
        /// The set the point belongs to (state and input sets together).
        set: SetName,
        /// Where.
        at: Vec<(&'static str, Vec<f64>)>,
    },
    /// A set or the model has the wrong dimension.
    #[error("{set} has dimension {found}, the model needs {expected}")]
    Dimension {
        /// Which set.
        set: SetName,
        /// The dimension the model needs.
        expected: usize,
        /// The dimension given.
        found: usize,
    },
    /// The model has the wrong number of inputs for its states: (4.4)-(4.5)
    /// need a square `J = ∂f/∂u`, (D.1) `n` inputs for `2n` states.
    #[error("{equation} needs {needed} inputs for {states} states; the model has {inputs}")]
    InputCount {
        /// `(4.4)` or `(D.1)`.
        equation: &'static str,
        /// The model's state dimension.
        states: usize,
        /// The model's input dimension.
        inputs: usize,
        /// The input dimension the equation needs.
        needed: usize,
    },
    /// A set has non-finite or unordered bounds (or a negative radius).
    #[error("{set} has non-finite or unordered bounds")]
    InvalidSet {
        /// Which set.
        set: SetName,
    },
    /// A given constant is out of its range.
    #[error("given {id} = {} must be {requirement}", num(*value))]
    InvalidConstant {
        /// Which constant.
        id: ConstantId,
        /// The value given.
        value: f64,
        /// What it must be, e.g. `finite and > 0`.
        requirement: &'static str,
    },
    /// The sampling's safety factor is not a finite number ≥ 1.
    #[error("sampling safety factor {} must be finite and >= 1", num(*.0))]
    SafetyFactor(f64),
    /// The feedback directions are not one ±1 per input.
    #[error(
        "feedback directions {} must be {expected} entries of +1 or -1",
        vector(found)
    )]
    InvalidDirections {
        /// The directions given.
        found: Vec<f64>,
        /// The input dimension.
        expected: usize,
    },
    /// The model is not of the form `ẋ = v, v̇ = f(x, v) + G u` of (D.1).
    #[error("the model is not of the form (D.1): d(dx_{row})/d{var}_{col} = {} at {}, expected {}",
        num(*found), point_text(at), num(*expected))]
    NotSecondOrder {
        /// The row of `ẋ = v` (1-based).
        row: usize,
        /// `x`, `v` or `u`.
        var: &'static str,
        /// The column (1-based).
        col: usize,
        /// The derivative found.
        found: f64,
        /// The derivative (D.1a) requires.
        expected: f64,
        /// Where.
        at: Vec<(&'static str, Vec<f64>)>,
    },
    /// The tightened connectivity and collision distances of a pair leave no room.
    #[error("connectivity distance {} tightened by the tube radii {} = {} is not above the collision distance {} tightened to {} (short by {})",
        num(*connectivity), num(*tubes), num(connectivity - tubes), num(*collision), num(collision + tubes),
        num(collision + 2.0 * tubes - connectivity))]
    PairEmpty {
        /// The connectivity (sensing) distance `𝔡_i`.
        connectivity: f64,
        /// The collision distance `𝔯_i + 𝔯_j`.
        collision: f64,
        /// The sum of the two tube radii.
        tubes: f64,
    },
}

/// A number in messages: up to 6 decimals, trailing zeros removed.
pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn vector(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(", "))
}

fn point_text(at: &[(&'static str, Vec<f64>)]) -> String {
    let parts: Vec<String> = at
        .iter()
        .map(|(n, v)| format!("{n} = {}", vector(v)))
        .collect();
    parts.join(", ")
}

/// `|u_1| <= 1`, `-1 <= x_2 <= 2` or `‖u‖ <= 1`.
fn bound_text(set: SetName, s: &Shortfall) -> String {
    let var = set.variable();
    match s.component {
        None => format!("‖{var}‖ <= {}", num(s.bounds.1)),
        Some(j) if s.bounds.0 == -s.bounds.1 => format!("|{var}_{}| <= {}", j + 1, num(s.bounds.1)),
        Some(j) => format!(
            "{} <= {var}_{} <= {}",
            num(s.bounds.0),
            j + 1,
            num(s.bounds.1)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(3.5 * 0.3), "1.05");
        assert_eq!(num(-0.0000001), "0");
        assert_eq!(num(2.125), "2.125");
    }
}
