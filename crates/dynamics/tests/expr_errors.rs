//! Bad expressions and parameters: each is refused with a typed error that
//! names the expression (0-based index) and the column of the offending
//! token, and the message says what is allowed.

use dynamics::expr::{
    ErrorKind, ExprDisturbance, ExprError, ExprField, ExprModel, MAX_DEPTH, MAX_NESTING,
};
use dynamics::Model;

const NO_PARAMS: &[(&str, f64)] = &[];

/// A two-state, two-input model `[f1, f2]`; its error.
fn model_error(f: &[&str], params: &[(&str, f64)]) -> ExprError {
    match ExprModel::new(2, 2, f, params) {
        Ok(_) => panic!("{f:?} was accepted"),
        Err(e) => e,
    }
}

#[test]
fn table_of_bad_model_expressions() {
    let a = [("a", 0.5)];
    #[rustfmt::skip]
    let table: &[(&[&str], (usize, usize), &str)] = &[
        (&["x1 +", "x2"], (0, 5), "expected a number, a name, `(` or `-`, found end of expression"),
        (&["x1", "x3"], (1, 1), "`x3` does not exist: the state has 2 component(s), x1..x2"),
        (&["x1", "2*x0"], (1, 3), "`x0` does not exist: the state has 2 component(s), x1..x2"),
        (&["u3", "0"], (0, 1), "`u3` does not exist: the input has 2 component(s), u1..u2"),
        (&["0", "y + 1"], (1, 1), "unknown symbol `y`; allowed here: x1..x2, u1..u2, pi, a"),
        (&["sin(t)", "0"], (0, 5), "unknown symbol `t`; allowed here: x1..x2, u1..u2, pi, a"),
        (&["atan2(x1)", "0"], (0, 1), "`atan2` takes 2 argument(s), 1 given"),
        (&["0", "1 + exp(x1, x2)"], (1, 5), "`exp` takes 1 argument(s), 2 given"),
        (&["min(x1)", "0"], (0, 1), "`min` takes at least 2 argument(s), 1 given"),
        (&["sqrt()", "0"], (0, 1), "`sqrt` takes 1 argument(s), 0 given"),
        (&["foo(x1)", "0"], (0, 1),
         "unknown function `foo`; functions: exp, ln, log, sqrt, sin, cos, tan, tanh, atan, atan2, abs, min, max, sinh, cosh, pow"),
        (&["exp + 1", "0"], (0, 1), "`exp` is a function: call it as `exp(...)`"),
        (&["2 x1", "0"], (0, 3), "expected an operator (+ - * / ^) or the end of the expression, found `x1`"),
        (&["(x1 + 1", "0"], (0, 8), "expected `)`, found end of expression"),
        (&["max(x1, u1", "0"], (0, 11), "expected `,` or `)`, found end of expression"),
        (&["max(x1,)", "0"], (0, 8), "expected a number, a name, `(` or `-`, found `)`"),
        (&["x1 * * 2", "0"], (0, 6), "expected a number, a name, `(` or `-`, found `*`"),
        (&["", "0"], (0, 1), "expected a number, a name, `(` or `-`, found end of expression"),
        (&["x1 # 2", "0"], (0, 4), "unexpected character `#`"),
        (&["0", "1 + θ"], (1, 5), "unexpected character `θ`"),
        (&["1e+ * x1", "0"], (0, 1), "malformed number `1e+`"),
        (&["x1 ** 2", "0"], (0, 5), "expected a number, a name, `(` or `-`, found `*`"),
    ];
    for (f, (index, column), message) in table {
        let err = model_error(f, &a);
        assert_eq!(
            (err.index(), err.column()),
            (Some(*index), Some(*column)),
            "{f:?}: {err}"
        );
        assert_eq!(
            err.to_string(),
            format!("expression {index}, column {column}: {message}"),
            "{f:?}"
        );
    }
}

#[test]
fn dimension_mismatch() {
    let err = model_error(&["x1", "x2", "u1"], NO_PARAMS);
    assert_eq!(
        err.to_string(),
        "3 expression(s) given for the state derivative of dimension 2"
    );
    assert_eq!((err.index(), err.column()), (None, None));
    let err = ExprDisturbance::new(2, &["0.1*sin(t)"], NO_PARAMS)
        .err()
        .map(|e| e.to_string());
    assert_eq!(
        err.as_deref(),
        Some("1 expression(s) given for the disturbance of dimension 2")
    );
}

#[test]
fn bad_parameters() {
    let msg = |p: &[(&str, f64)]| model_error(&["x1", "x2"], p).to_string();
    assert_eq!(
        msg(&[("x1", 1.0)]),
        "parameter `x1`: reserved (it names a symbol or a function of the language)"
    );
    assert_eq!(
        msg(&[("pi", 3.0)]),
        "parameter `pi`: reserved (it names a symbol or a function of the language)"
    );
    assert_eq!(
        msg(&[("a", 1.0), ("a", 2.0)]),
        "parameter `a`: defined twice"
    );
    assert_eq!(
        msg(&[("k", f64::INFINITY)]),
        "parameter `k`: value inf is not finite"
    );
    assert_eq!(
        msg(&[("my gain", 1.0)]),
        "parameter `my gain`: not a name (letters, digits and `_`, starting with a letter or `_`)"
    );
}

#[test]
fn each_context_has_its_own_symbols() {
    let err = ExprDisturbance::new(2, &["0.1*sin(t)", "u1"], NO_PARAMS).err();
    assert_eq!(
        err.map(|e| e.to_string()).as_deref(),
        Some("expression 1, column 1: unknown symbol `u1`; allowed here: x1..x2, t, pi")
    );
    let err = ExprDisturbance::second_order(1, &["v2"], NO_PARAMS).err();
    assert_eq!(
        err.map(|e| e.to_string()).as_deref(),
        Some(
            "expression 0, column 1: `v2` does not exist: the velocity has 1 component(s), v1..v1"
        )
    );
    let err = ExprField::new(2, &["-x1", "-x3"], NO_PARAMS).err();
    assert_eq!(
        err.map(|e| e.to_string()).as_deref(),
        Some(
            "expression 1, column 2: `x3` does not exist: the position has 2 component(s), x1..x2"
        )
    );
    assert!(ExprField::new(1, &["-x1 - u1"], NO_PARAMS).is_err());
}

#[test]
fn hostile_nesting_is_an_error_not_a_crash() {
    let deep = "(".repeat(50_000) + "x1" + &")".repeat(50_000);
    let err = model_error(&["0", &deep], NO_PARAMS);
    assert_eq!(
        err,
        ExprError::At {
            index: 1,
            column: MAX_NESTING + 1,
            kind: ErrorKind::TooNested(MAX_NESTING)
        }
    );
    let nested = |k: usize| "sin(".repeat(k) + "x1" + &")".repeat(k);
    assert!(ExprModel::new(1, 0, &[nested(MAX_NESTING)], NO_PARAMS).is_ok());
    let err = ExprModel::new(1, 0, &[nested(MAX_NESTING + 1)], NO_PARAMS).err();
    assert!(
        matches!(
            err,
            Some(ExprError::At {
                kind: ErrorKind::TooNested(_),
                ..
            })
        ),
        "{err:?}"
    );
    // A sum of k terms is a left-leaning tree of depth k.
    let sum = |k: usize| "x1".to_string() + &"+x1".repeat(k - 1);
    assert!(ExprModel::new(1, 0, &[sum(MAX_DEPTH)], NO_PARAMS).is_ok());
    let err = ExprModel::new(1, 0, &[sum(MAX_DEPTH + 1)], NO_PARAMS).err();
    assert!(
        matches!(
            err,
            Some(ExprError::At {
                kind: ErrorKind::TooDeep(_),
                ..
            })
        ),
        "{err:?}"
    );
}

/// Very wide inputs compile in about linear time (no quadratic search over
/// constants or free slots).
#[test]
fn wide_inputs_compile_quickly() {
    let args: Vec<String> = (0..100_000).map(|k| format!("{k}.5")).collect();
    let wide = format!("min(x1, {})", args.join(", "));
    let start = std::time::Instant::now();
    let m = ExprModel::new(1, 0, &[wide], NO_PARAMS).unwrap_or_else(|e| panic!("{e}"));
    assert!(start.elapsed().as_secs() < 10, "{:?}", start.elapsed());
    let mut dx = [0.0];
    m.rhs(0.0, &[7.0], &[], &mut dx);
    assert_eq!(dx[0], 0.5);
}

proptest::proptest! {
    /// Arbitrary strings over the language's alphabet (and a few strangers)
    /// are accepted or refused, never a panic; accepted ones evaluate.
    #[test]
    fn arbitrary_input_never_panics(
        src in "[xuvt0-9a-z_+*/^(),. eE#θ-]{0,40}",
        other in "[x1u2+*(-]{0,12}",
    ) {
        if let Ok(m) = ExprModel::new(2, 2, &[src.as_str(), other.as_str()], &[("k", 2.0)]) {
            let mut dx = [0.0; 2];
            m.rhs(0.0, &[0.5, -1.5], &[2.0, 0.25], &mut dx);
        }
    }
}
