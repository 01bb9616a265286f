//! The operations of the language and their meaning on every [`Scalar`],
//! shared by the tape evaluator and by constant folding at compile time.
//!
//! Derivative conventions of the non-smooth functions (what a dual number
//! carries at a kink): the midpoint of the one-sided derivatives, i.e.
//! `abs'(0) = 0`, and `min(a, b)`, `max(a, b)` with `a = b` return
//! `(a + b) / 2`, whose derivative is the mean of both. NaN propagates
//! through `abs`, `min` and `max` (unlike `f64::min`), so that a model
//! evaluated outside its domain is noticed.

use crate::model::Scalar;

/// One instruction's operation. Unary operations, and those with a constant
/// operand carried in the operation itself (`AddC`, `MulC`, ...), ignore
/// their second operand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Op {
    Add,
    Sub,
    Mul,
    Div,
    /// `a + c` for a constant `c` (also `a - c`, as `a + (-c)`, which is
    /// exactly the same in IEEE arithmetic).
    AddC(f64),
    /// `c - a`, computed as `(-a) + c` (exact).
    SubFrom(f64),
    /// `a c`.
    MulC(f64),
    /// `a / c`.
    DivC(f64),
    /// `c / a`.
    DivFrom(f64),
    /// `a^b` with a non-constant exponent: `exp(b ln a)` on every scalar
    /// (not `f64::powf`, so that values and derivatives agree), so `a > 0`.
    Pow,
    /// `a^n` for a constant integer exponent (any sign of `a`).
    Powi(i32),
    /// `a^p` for a constant non-integer exponent.
    Powf(f64),
    Neg,
    Exp,
    Ln,
    Sqrt,
    Sin,
    Cos,
    Tan,
    Tanh,
    Atan,
    Atan2,
    Abs,
    Min,
    Max,
    Sinh,
    Cosh,
}

/// How many arguments a function takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Arity {
    One,
    Two,
    /// Two or more, folded from the left (`min`, `max`).
    AtLeastTwo,
}

impl Arity {
    pub(crate) fn accepts(self, n: usize) -> bool {
        match self {
            Arity::One => n == 1,
            Arity::Two => n == 2,
            Arity::AtLeastTwo => n >= 2,
        }
    }

    pub(crate) fn describe(self) -> &'static str {
        match self {
            Arity::One => "1",
            Arity::Two => "2",
            Arity::AtLeastTwo => "at least 2",
        }
    }
}

/// The functions of the language: name, operation, arity. `ln` and `log`
/// are both the natural logarithm; `pow(a, b)` is `a^b`.
pub(crate) const FUNCTIONS: &[(&str, Op, Arity)] = &[
    ("exp", Op::Exp, Arity::One),
    ("ln", Op::Ln, Arity::One),
    ("log", Op::Ln, Arity::One),
    ("sqrt", Op::Sqrt, Arity::One),
    ("sin", Op::Sin, Arity::One),
    ("cos", Op::Cos, Arity::One),
    ("tan", Op::Tan, Arity::One),
    ("tanh", Op::Tanh, Arity::One),
    ("atan", Op::Atan, Arity::One),
    ("atan2", Op::Atan2, Arity::Two),
    ("abs", Op::Abs, Arity::One),
    ("min", Op::Min, Arity::AtLeastTwo),
    ("max", Op::Max, Arity::AtLeastTwo),
    ("sinh", Op::Sinh, Arity::One),
    ("cosh", Op::Cosh, Arity::One),
    ("pow", Op::Pow, Arity::Two),
];

/// The function names, for error messages.
pub(crate) const FUNCTION_NAMES: &str =
    "exp, ln, log, sqrt, sin, cos, tan, tanh, atan, atan2, abs, min, max, sinh, cosh, pow";

/// The function called `name`, if any.
pub(crate) fn lookup(name: &str) -> Option<(Op, Arity)> {
    FUNCTIONS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, op, arity)| (op, arity))
}

impl Op {
    /// `op(a, b)` (`op(a)` for unary operations).
    #[inline(always)]
    pub(crate) fn apply<S: Scalar>(self, a: S, b: S) -> S {
        match self {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Div => a / b,
            Op::AddC(c) => a + c,
            Op::SubFrom(c) => -a + c,
            Op::MulC(c) => a * c,
            Op::DivC(c) => a / c,
            Op::DivFrom(c) => S::from(c) / a,
            Op::Pow => (a.ln() * b).exp(),
            Op::Powi(n) => a.powi(n),
            Op::Powf(p) => powf(a, p),
            Op::Neg => -a,
            Op::Exp => a.exp(),
            Op::Ln => a.ln(),
            Op::Sqrt => a.sqrt(),
            Op::Sin => a.sin(),
            Op::Cos => a.cos(),
            Op::Tan => a.tan(),
            Op::Tanh => tanh(a),
            Op::Atan => a.atan(),
            Op::Atan2 => a.atan2(b),
            Op::Abs => abs(a),
            Op::Min => pick(a, b, a.re() < b.re(), b.re() < a.re()),
            Op::Max => pick(a, b, a.re() > b.re(), b.re() > a.re()),
            Op::Sinh => a.sinh(),
            Op::Cosh => a.cosh(),
        }
    }
}

/// `tanh a = -expm1(-2a) / (2 + expm1(-2a))` for `a ≥ 0` (odd extension
/// below): accurate near 0 and finite, with derivative → 0, for large `|a|`,
/// where num-dual's `sinh / cosh` gives `inf / inf = NaN` (`|a| > 710`).
fn tanh<S: Scalar>(a: S) -> S {
    let positive = |a: S| {
        let m = (a * -2.0).exp_m1();
        -m / (m + 2.0)
    };
    if a.re() < 0.0 {
        -positive(-a)
    } else {
        positive(a)
    }
}

/// `a^p` for a constant non-integer `p`. At `a = 0` with `p > 0` the value
/// is 0, with derivative 0 for `p > 1` and NaN (the slope is infinite) for
/// `p < 1`: num-dual's `powf` computes `0^(p-3) 0³ = inf 0 = NaN` as the
/// *value* there, so `x1^1.5` would be NaN at `x1 = 0` on duals.
fn powf<S: Scalar>(a: S, p: f64) -> S {
    match a.re() {
        0.0 if p > 1.0 => a * 0.0,
        0.0 if p > 0.0 => a.sqrt(),
        _ => a.powf(p),
    }
}

/// `|a|` with derivative 0 at 0 (the midpoint of ±1).
fn abs<S: Scalar>(a: S) -> S {
    if a.re() > 0.0 {
        a
    } else if a.re() < 0.0 {
        -a
    } else {
        a * 0.0
    }
}

/// `a` if `first`, `b` if `second`, the mean at a tie or NaN.
fn pick<S: Scalar>(a: S, b: S, first: bool, second: bool) -> S {
    if first {
        a
    } else if second {
        b
    } else {
        (a + b) * 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    fn d(op: Op, a: Dual64, b: Dual64) -> (f64, f64) {
        let r = op.apply(a, b);
        (r.re, r.eps)
    }

    #[test]
    fn kinks_take_the_midpoint_derivative() {
        let x = Dual64::from(0.0).derivative();
        assert_eq!(d(Op::Abs, x, x), (0.0, 0.0));
        assert_eq!(d(Op::Abs, Dual64::new(-2.0, 1.0), x), (2.0, -1.0));
        let (a, b) = (Dual64::new(1.0, 1.0), Dual64::new(1.0, 3.0));
        assert_eq!(d(Op::Min, a, b), (1.0, 2.0));
        assert_eq!(d(Op::Max, a, Dual64::new(0.5, 3.0)), (1.0, 1.0));
        assert_eq!(d(Op::Min, a, Dual64::new(0.5, 3.0)), (0.5, 3.0));
    }

    #[test]
    fn tanh_is_accurate_and_finite_on_duals() {
        for x in [-800.0, -3.0, -1e-12, 0.0, 1e-9, 0.4, 5.0, 1e4] {
            let (v, dv) = d(Op::Tanh, Dual64::from(x).derivative(), Dual64::from(0.0));
            let t = f64::tanh(x);
            assert!(
                (v - t).abs() <= 2.0 * f64::EPSILON * t.abs(),
                "{x}: {v} vs {t}"
            );
            let want = 1.0 / (x.cosh() * x.cosh());
            assert!(
                (dv - want).abs() <= 8.0 * f64::EPSILON * want,
                "{x}: {dv} vs {want}"
            );
        }
    }

    #[test]
    fn fractional_powers_at_zero() {
        let zero = Dual64::from(0.0).derivative();
        assert_eq!(d(Op::Powf(1.5), zero, zero), (0.0, 0.0));
        assert_eq!(Op::Powf(1.5).apply(0.0, 0.0), 0.0);
        let (v, dv) = d(Op::Powf(1.5), Dual64::from(4.0).derivative(), zero);
        assert_eq!((v, dv), (8.0, 3.0));
        let (v, dv) = d(Op::Powf(0.25), zero, zero);
        assert!(v == 0.0 && dv.is_nan(), "{v} {dv}");
        assert!(Op::Powf(0.5).apply(-1.0f64, 0.0).is_nan());
    }

    #[test]
    fn nan_propagates_through_min_max_abs() {
        for op in [Op::Min, Op::Max, Op::Abs] {
            assert!(op.apply(f64::NAN, 1.0).is_nan(), "{op:?}");
        }
    }

    #[test]
    fn every_listed_name_is_a_function() {
        let listed: Vec<&str> = FUNCTION_NAMES.split(", ").collect();
        let table: Vec<&str> = FUNCTIONS.iter().map(|f| f.0).collect();
        assert_eq!(listed, table);
    }
}
