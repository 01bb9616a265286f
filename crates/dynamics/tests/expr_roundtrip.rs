//! Property: a random expression tree, printed (with minimal or with full
//! parentheses) and compiled by `ExprModel`, evaluates like a direct
//! recursive evaluation of the tree, on `f64` and on dual numbers. The tree
//! type, its printer and its evaluator here are independent of the crate's
//! lexer, parser and tape.

use dynamics::expr::ExprModel;
use dynamics::{Model, Scalar};
use num_dual::Dual64;
use proptest::prelude::*;
use proptest::sample::select;

const PARAMS: [(&str, f64); 2] = [("a", 0.75), ("gain_2", -1.25)];

#[derive(Clone, Debug)]
enum T {
    Num(f64),
    X(usize),
    U(usize),
    Param(usize),
    Pi,
    Neg(Box<T>),
    Bin(char, Box<T>, Box<T>),
    /// `base ^ literal exponent`.
    Pow(Box<T>, f64),
    Call(&'static str, Vec<T>),
}

/// Binding strength for the minimal-parentheses printer.
fn prec(t: &T) -> u8 {
    match t {
        T::Bin('+' | '-', ..) => 1,
        T::Bin(..) => 2,
        T::Neg(_) => 3,
        T::Pow(..) => 4,
        _ => 5,
    }
}

fn print(t: &T, full: bool) -> String {
    let wrap = |c: &T, need: bool| {
        let s = print(c, full);
        if need || (full && prec(c) < 5) {
            format!("({s})")
        } else {
            s
        }
    };
    match t {
        T::Num(v) => format!("{v:?}"),
        T::X(i) => format!("x{}", i + 1),
        T::U(i) => format!("u{}", i + 1),
        T::Param(i) => PARAMS[*i].0.to_string(),
        T::Pi => "pi".into(),
        T::Neg(c) => format!("-{}", wrap(c, prec(c) < 3)),
        T::Bin(op, l, r) => {
            let p = prec(t);
            format!("{} {op} {}", wrap(l, prec(l) < p), wrap(r, prec(r) <= p))
        }
        T::Pow(b, e) => {
            let exponent = if *e < 0.0 {
                format!("-{:?}", -e)
            } else {
                format!("{e:?}")
            };
            format!("{}^{exponent}", wrap(b, prec(b) <= 4))
        }
        T::Call(f, args) => {
            let args: Vec<String> = args.iter().map(|a| print(a, full)).collect();
            format!("{f}({})", args.join(", "))
        }
    }
}

/// The magnitude of an intermediate value for the tolerance scale; NaN
/// counts as infinite, so that derivatives past a NaN are not compared
/// (a NaN value makes its dual part meaningless: `NaN * 0` versus an exact
/// product with a constant).
fn mag(v: f64) -> f64 {
    if v.is_nan() {
        f64::INFINITY
    } else {
        v.abs()
    }
}

/// Whether the tree has no variable (so the compiler folds it).
fn is_const(t: &T) -> bool {
    match t {
        T::X(_) | T::U(_) => false,
        T::Num(_) | T::Param(_) | T::Pi => true,
        T::Neg(c) | T::Pow(c, _) => is_const(c),
        T::Bin(_, l, r) => is_const(l) && is_const(r),
        T::Call(_, args) => args.iter().all(is_const),
    }
}

/// `a^p`, non-integer `p`; at `a = 0`: `0` for `p > 0`, with derivative 0
/// for `p > 1`. For `0 < p < 1` the slope there is infinite: the value is 0
/// and the returned scale is infinite, which skips the derivative check.
fn fractional<S: Scalar>(a: S, p: f64) -> (S, f64) {
    match a.re() {
        0.0 if p > 1.0 => (a * 0.0, 0.0),
        0.0 if p > 0.0 => (S::from(0.0), f64::INFINITY),
        _ => (a.powf(p), 0.0),
    }
}

/// `a^b` as documented: `powi` for a constant integer exponent,
/// [`fractional`] for another constant, `exp(b ln a)` otherwise.
fn power<S: Scalar>(a: S, b: S, constant: bool) -> (S, f64) {
    match b.re() {
        e if constant && e.fract() == 0.0 && e.abs() <= f64::from(i32::MAX) => {
            (a.powi(e as i32), 0.0)
        }
        e if constant => fractional(a, e),
        _ => ((a.ln() * b).exp(), 0.0),
    }
}

/// The documented semantics, evaluated directly on the tree: `a^n` for an
/// integer literal is `powi`, otherwise `powf`; `pow(a, b)` is [`power`];
/// `abs`, `min`, `max` take the midpoint at a kink. Returns the value and
/// the largest magnitude met on the way (a scale for the tolerance).
fn eval<S: Scalar>(t: &T, x: &[S], u: &[S]) -> (S, f64) {
    // A constant has derivative 0, whatever dual arithmetic would say at a
    // singular point such as atan2(0, 0).
    if S::NDERIV > 0 && is_const(t) {
        let (v, s) = eval::<f64>(t, &[], &[]);
        return (S::from(v), s);
    }
    let un = |c: &T, f: &dyn Fn(S) -> S| {
        let (v, s) = eval(c, x, u);
        let r = f(v);
        (r, s.max(mag(r.re())))
    };
    let (val, scale) = match t {
        T::Num(v) => (S::from(*v), 0.0),
        T::X(i) => (x[*i], 0.0),
        T::U(i) => (u[*i], 0.0),
        T::Param(i) => (S::from(PARAMS[*i].1), 0.0),
        T::Pi => (S::from(std::f64::consts::PI), 0.0),
        T::Neg(c) => un(c, &|v| -v),
        T::Pow(b, e) if e.fract() == 0.0 => un(b, &|v| v.powi(*e as i32)),
        T::Pow(b, e) => {
            let (v, s) = eval(b, x, u);
            let (r, singular) = fractional(v, *e);
            (r, s.max(singular).max(mag(r.re())))
        }
        T::Bin(op, l, r) => {
            let ((a, sa), (b, sb)) = (eval(l, x, u), eval(r, x, u));
            let v = match op {
                '+' => a + b,
                '-' => a - b,
                '*' => a * b,
                _ => a / b,
            };
            (v, sa.max(sb))
        }
        T::Call(f, args) if args.len() == 1 => un(&args[0], &|v| unary(f, v)),
        T::Call(f, args) => {
            let ((a, sa), (b, sb)) = (eval(&args[0], x, u), eval(&args[1], x, u));
            let (v, singular) = match *f {
                "atan2" => (a.atan2(b), 0.0),
                "pow" => power(a, b, is_const(&args[1])),
                "min" => (kink(a, b, a.re() < b.re(), b.re() < a.re()), 0.0),
                _ => (kink(a, b, a.re() > b.re(), b.re() > a.re()), 0.0),
            };
            (v, sa.max(sb).max(singular))
        }
    };
    (val, scale.max(mag(val.re())))
}

fn unary<S: Scalar>(f: &str, v: S) -> S {
    match f {
        "exp" => v.exp(),
        "ln" | "log" => v.ln(),
        "sqrt" => v.sqrt(),
        "sin" => v.sin(),
        "cos" => v.cos(),
        "tan" => v.tan(),
        // sinh/cosh overflow to inf/inf past |v| ≈ 710; there tanh = ±1 to
        // double precision, with derivative 1 - tanh² < 1e-260.
        "tanh" if v.re().abs() > 300.0 => S::from(v.re().signum()),
        "tanh" => v.sinh() / v.cosh(),
        "atan" => v.atan(),
        "sinh" => v.sinh(),
        "cosh" => v.cosh(),
        _ => {
            if v.re() > 0.0 {
                v
            } else if v.re() < 0.0 {
                -v
            } else {
                v * 0.0
            }
        }
    }
}

fn kink<S: Scalar>(a: S, b: S, first: bool, second: bool) -> S {
    if first {
        a
    } else if second {
        b
    } else {
        (a + b) * 0.5
    }
}

fn tree() -> impl Strategy<Value = T> {
    let leaf = prop_oneof![
        (0.0..10.0f64).prop_map(T::Num),
        select(vec![1e-3, 2.5e4, 0.5, 3.0]).prop_map(T::Num),
        (0..3usize).prop_map(T::X),
        (0..2usize).prop_map(T::U),
        (0..2usize).prop_map(T::Param),
        Just(T::Pi),
    ];
    leaf.prop_recursive(6, 48, 3, |inner| {
        let unary_fns = vec![
            "exp", "ln", "log", "sqrt", "sin", "cos", "tan", "tanh", "atan", "sinh", "cosh", "abs",
        ];
        prop_oneof![
            inner.clone().prop_map(|t| T::Neg(Box::new(t))),
            (
                select(vec!['+', '-', '*', '/']),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, l, r)| T::Bin(op, Box::new(l), Box::new(r))),
            (
                inner.clone(),
                select(vec![0.0, 1.0, 2.0, 3.0, 4.0, -1.0, -2.0, 0.5, 1.5])
            )
                .prop_map(|(b, e)| T::Pow(Box::new(b), e)),
            (select(unary_fns), inner.clone()).prop_map(|(f, a)| T::Call(f, vec![a])),
            (
                select(vec!["atan2", "min", "max"]),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(f, a, b)| T::Call(f, vec![a, b])),
            (inner.clone(), inner)
                .prop_map(|(a, b)| T::Call("pow", vec![T::Call("exp", vec![a]), b])),
        ]
    })
}

/// Equal within rounding: both NaN, equal infinities, or close relative to
/// the largest intermediate magnitude.
fn agree(a: f64, b: f64, scale: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= 1e-9 * (1.0 + scale)
}

proptest! {
    /// Three trees compiled as the three components of one model, so that
    /// sub-expressions are shared across outputs and temporaries reused.
    #[test]
    fn printed_trees_compile_to_their_value(
        trees in proptest::collection::vec(tree(), 3),
        full in any::<bool>(),
        x in proptest::collection::vec(-2.0..2.0f64, 3),
        u in proptest::collection::vec(-2.0..2.0f64, 2),
    ) {
        let src: Vec<String> = trees.iter().map(|t| print(t, full)).collect();
        let model = ExprModel::new(3, 2, &src, &PARAMS);
        prop_assert!(model.is_ok(), "{src:?}: {:?}", model.err());
        let Ok(model) = model else { unreachable!() };
        let mut out = [0.0; 3];
        model.rhs(0.0, &x, &u, &mut out);
        let xd: Vec<Dual64> = x.iter().enumerate()
            .map(|(i, &v)| if i == 0 { Dual64::from(v).derivative() } else { Dual64::from(v) })
            .collect();
        let ud: Vec<Dual64> = u.iter().map(|&v| Dual64::from(v)).collect();
        let mut outd = [Dual64::from(0.0); 3];
        model.rhs(0.0, &xd, &ud, &mut outd);
        for (k, t) in trees.iter().enumerate() {
            let s = &src[k];
            let (want, scale) = eval::<f64>(t, &x, &u);
            prop_assert!(agree(out[k], want, scale), "{s}: tape {} vs tree {want}", out[k]);
            // Derivative along x1 on Dual64; not where an intermediate
            // overflowed or was NaN (num-dual's chain rule meets inf * 0 = NaN
            // there, while the tape may have folded a constant on f64).
            if !scale.is_finite() {
                continue;
            }
            let (wantd, _) = eval::<Dual64>(t, &xd, &ud);
            let dscale = scale.max(wantd.eps.abs()).max(1.0) * scale.max(1.0);
            prop_assert!(agree(outd[k].re, wantd.re, scale), "{s}: dual value");
            prop_assert!(
                agree(outd[k].eps, wantd.eps, dscale),
                "{s}: d/dx1 tape {} vs tree {}", outd[k].eps, wantd.eps
            );
        }
    }
}
