//! The MITL text syntax: operators, aliases, precedence, intervals, the
//! interval/parenthesis lookahead, every error class, and snapshots of the
//! errors as a user sees them.

use mitl::parse::MAX_DEPTH;
use mitl::{parse, Formula, Interval, ParseError, Time, Upper};

fn ok(src: &str) -> Formula {
    match parse(src) {
        Ok(f) => f,
        Err(e) => panic!("{src:?} should parse:\n{}", e.render(src)),
    }
}

fn err(src: &str) -> ParseError {
    match parse(src) {
        Ok(f) => panic!("{src:?} should not parse, got {f:?}"),
        Err(e) => e,
    }
}

fn t(s: &str) -> Time {
    s.parse().expect("valid time")
}

fn a(name: &str) -> Formula {
    Formula::atom(name)
}

/// The interval with bounds `lo`, `hi` (`None` for infinity) and the given closedness.
fn iv(lower_closed: bool, lo: &str, hi: Option<&str>, upper_closed: bool) -> Interval {
    let upper = match hi {
        Some(hi) => Upper::Finite {
            bound: t(hi),
            closed: upper_closed,
        },
        None => Upper::Infinite,
    };
    Interval::new(t(lo), lower_closed, upper).expect("legal interval")
}

const U: Interval = Interval::UNBOUNDED;

fn not(f: Formula) -> Formula {
    Formula::not(f)
}
fn and(x: Formula, y: Formula) -> Formula {
    Formula::and(x, y)
}
fn or(x: Formula, y: Formula) -> Formula {
    Formula::or(x, y)
}
fn implies(x: Formula, y: Formula) -> Formula {
    Formula::implies(x, y)
}
fn iff(x: Formula, y: Formula) -> Formula {
    Formula::iff(x, y)
}
fn until(x: Formula, y: Formula) -> Formula {
    Formula::until(U, x, y)
}
fn release(x: Formula, y: Formula) -> Formula {
    Formula::release(U, x, y)
}

// ---------------------------------------------------------------- operators

#[test]
fn atoms_and_constants() {
    assert_eq!(ok("p"), a("p"));
    assert_eq!(ok("_x1"), a("_x1"));
    assert_eq!(ok("true"), Formula::True);
    assert_eq!(ok("false"), Formula::False);
    // Maximal munch: keywords inside longer words are atoms.
    for word in [
        "Fp", "Gx", "Until", "UR", "truex", "falsey", "always1", "F_",
    ] {
        assert_eq!(ok(word), a(word), "{word}");
    }
    // `inf` is a bound only inside intervals.
    assert_eq!(ok("inf && infty"), and(a("inf"), a("infty")));
}

#[test]
fn every_operator_in_canonical_form() {
    let i = iv(true, "2", Some("5"), true);
    let cases = [
        ("!p", not(a("p"))),
        ("p && q", and(a("p"), a("q"))),
        ("p || q", or(a("p"), a("q"))),
        ("p -> q", implies(a("p"), a("q"))),
        ("p <-> q", iff(a("p"), a("q"))),
        ("F p", Formula::eventually(U, a("p"))),
        ("G p", Formula::always(U, a("p"))),
        ("p U q", until(a("p"), a("q"))),
        ("p R q", release(a("p"), a("q"))),
        ("F[2,5] p", Formula::eventually(i, a("p"))),
        ("G[2,5] p", Formula::always(i, a("p"))),
        ("p U[2,5] q", Formula::until(i, a("p"), a("q"))),
        ("p R[2,5] q", Formula::release(i, a("p"), a("q"))),
    ];
    for (src, expected) in cases {
        assert_eq!(ok(src), expected, "{src}");
    }
}

#[test]
fn every_alias_means_its_canonical_form() {
    let pairs = [
        ("¬p", "!p"),
        ("p & q", "p && q"),
        ("p ∧ q", "p && q"),
        ("p | q", "p || q"),
        ("p ∨ q", "p || q"),
        ("p → q", "p -> q"),
        ("p ↔ q", "p <-> q"),
        ("<> p", "F p"),
        ("<>p", "F p"),
        ("◇ p", "F p"),
        ("◇p", "F p"),
        ("eventually p", "F p"),
        ("<>[1,2] p", "F[1,2] p"),
        ("◇[1,2] p", "F[1,2] p"),
        ("eventually[1,2] p", "F[1,2] p"),
        ("[] p", "G p"),
        ("[]p", "G p"),
        ("□ p", "G p"),
        ("□p", "G p"),
        ("always p", "G p"),
        ("[][1,2] p", "G[1,2] p"),
        ("□(1,2] p", "G(1,2] p"),
        ("always (1,2] p", "G(1,2] p"),
        ("p until q", "p U q"),
        ("p until[1,2] q", "p U[1,2] q"),
        ("p release q", "p R q"),
        ("p release (0,1) q", "p R(0,1) q"),
    ];
    for (alias, canonical) in pairs {
        assert_eq!(ok(alias), ok(canonical), "{alias} vs {canonical}");
    }
}

#[test]
fn brackets_are_always_only_when_adjacent() {
    assert_eq!(ok("[][]p"), ok("G G p"));
    assert_eq!(
        err("[ ] p").message,
        "expected a formula (an atom, `true`, `false`, `(`, `!`, `F` or `G`), found `[`"
    );
    // After an operator `[]` is still □, not an empty interval.
    assert_eq!(ok("F [] p"), ok("F G p"));
}

// --------------------------------------------------------------- precedence

#[test]
fn precedence_loosest_to_tightest() {
    let (p, q, r) = (a("p"), a("q"), a("r"));
    let cases = [
        (
            "p <-> q -> r",
            iff(p.clone(), implies(q.clone(), r.clone())),
        ),
        (
            "p -> q <-> r",
            iff(implies(p.clone(), q.clone()), r.clone()),
        ),
        ("p -> q || r", implies(p.clone(), or(q.clone(), r.clone()))),
        ("p || q -> r", implies(or(p.clone(), q.clone()), r.clone())),
        ("p || q && r", or(p.clone(), and(q.clone(), r.clone()))),
        ("p && q || r", or(and(p.clone(), q.clone()), r.clone())),
        ("p && q U r", and(p.clone(), until(q.clone(), r.clone()))),
        ("p U q && r", and(until(p.clone(), q.clone()), r.clone())),
        ("p R q || r", or(release(p.clone(), q.clone()), r.clone())),
        ("!p && q", and(not(p.clone()), q.clone())),
        ("!p U q", until(not(p.clone()), q.clone())),
        (
            "F p U q",
            until(Formula::eventually(U, p.clone()), q.clone()),
        ),
        ("p U G q", until(p.clone(), Formula::always(U, q.clone()))),
        ("G p && q", and(Formula::always(U, p.clone()), q.clone())),
        (
            "!F G !p",
            not(Formula::eventually(U, Formula::always(U, not(p.clone())))),
        ),
        ("!(p && q)", not(and(p.clone(), q.clone()))),
        (
            "F (p U q)",
            Formula::eventually(U, until(p.clone(), q.clone())),
        ),
    ];
    for (src, expected) in cases {
        assert_eq!(ok(src), expected, "{src}");
    }
}

#[test]
fn associativity() {
    let (p, q, r) = (a("p"), a("q"), a("r"));
    let cases = [
        ("p && q && r", and(and(p.clone(), q.clone()), r.clone())),
        ("p || q || r", or(or(p.clone(), q.clone()), r.clone())),
        (
            "p -> q -> r",
            implies(p.clone(), implies(q.clone(), r.clone())),
        ),
        ("p <-> q <-> r", iff(p.clone(), iff(q.clone(), r.clone()))),
        ("p U q U r", until(p.clone(), until(q.clone(), r.clone()))),
        (
            "p R q R r",
            release(p.clone(), release(q.clone(), r.clone())),
        ),
        ("p U q R r", until(p.clone(), release(q.clone(), r.clone()))),
        ("p R q U r", release(p.clone(), until(q.clone(), r.clone()))),
        (
            "(p -> q) -> r",
            implies(implies(p.clone(), q.clone()), r.clone()),
        ),
        ("p && (q && r)", and(p.clone(), and(q.clone(), r.clone()))),
        ("(p U q) U r", until(until(p.clone(), q.clone()), r.clone())),
    ];
    for (src, expected) in cases {
        assert_eq!(ok(src), expected, "{src}");
    }
}

#[test]
fn redundant_parentheses_and_whitespace() {
    assert_eq!(ok("((p))"), a("p"));
    assert_eq!(ok(" \n\t( p\n&&\r\nq )  \n"), and(a("p"), a("q")));
    assert_eq!(
        ok("G\n[ 1 ,\n 2 ]\n p"),
        Formula::always(iv(true, "1", Some("2"), true), a("p"))
    );
    assert_eq!(ok("p&&q||!r"), or(and(a("p"), a("q")), not(a("r"))));
}

// ---------------------------------------------------------------- intervals

#[test]
fn all_closedness_variants() {
    let cases = [
        ("F[1,2] p", iv(true, "1", Some("2"), true)),
        ("F(1,2] p", iv(false, "1", Some("2"), true)),
        ("F[1,2) p", iv(true, "1", Some("2"), false)),
        ("F(1,2) p", iv(false, "1", Some("2"), false)),
    ];
    for (src, i) in cases {
        assert_eq!(ok(src), Formula::eventually(i, a("p")), "{src}");
    }
}

#[test]
fn infinite_and_rational_bounds() {
    let cases = [
        ("G[3,inf) p", iv(true, "3", None, false)),
        ("G(0,infty) p", iv(false, "0", None, false)),
        ("G[0,inf) p", U),
        ("G[3/2,5/2] p", iv(true, "3/2", Some("5/2"), true)),
        ("G[1.2,10] p", iv(true, "6/5", Some("10"), true)),
        ("G[.5,1) p", iv(true, "1/2", Some("1"), false)),
        ("G[0.25, 1/3] p", iv(true, "1/4", Some("1/3"), true)),
    ];
    for (src, i) in cases {
        assert_eq!(ok(src), Formula::always(i, a("p")), "{src}");
    }
    assert_eq!(ok("p U[0,inf) q"), until(a("p"), a("q")));
}

#[test]
fn parenthesis_after_an_operator_is_an_interval_only_before_a_number() {
    let i = iv(false, "1", Some("2"), true);
    assert_eq!(ok("G (p)"), Formula::always(U, a("p")));
    assert_eq!(ok("G (1,2] p"), Formula::always(i, a("p")));
    assert_eq!(ok("G (1,2] (p)"), Formula::always(i, a("p")));
    assert_eq!(
        ok("F (p && q)"),
        Formula::eventually(U, and(a("p"), a("q")))
    );
    assert_eq!(ok("F(inf)"), Formula::eventually(U, a("inf")));
    assert_eq!(ok("p U (q)"), until(a("p"), a("q")));
    assert_eq!(ok("p U (1,2] q"), Formula::until(i, a("p"), a("q")));
    assert_eq!(ok("p R (1,2] (q)"), Formula::release(i, a("p"), a("q")));
    assert_eq!(ok("G ((p))"), Formula::always(U, a("p")));
    // `[` after an operator always starts an interval.
    assert!(err("G [p] q").message.contains("lower bound"));
}

// ------------------------------------------------------------------- errors

/// Asserts the error's message contains `needle` and it starts at `line:column`.
fn assert_err(src: &str, needle: &str, line: usize, column: usize) -> ParseError {
    let e = err(src);
    assert!(
        e.message.contains(needle),
        "{src:?}: {:?} lacks {needle:?}",
        e.message
    );
    assert_eq!((e.line, e.column), (line, column), "{src:?}: {e}");
    e
}

#[test]
fn unexpected_token_and_end_of_input() {
    assert_err("p && && q", "expected a formula", 1, 6);
    assert_err("p &&", "found the end of input", 1, 5);
    assert_err("", "found the end of input", 1, 1);
    assert_err("   \n  ", "found the end of input", 1, 1);
    assert_err("F U p", "found `U`", 1, 3);
    assert_err("()", "found `)`", 1, 2);
    assert_err("F[1 2] p", "expected `,` between the bounds", 1, 5);
    assert_err("F[1,p] q", "as the upper bound", 1, 5);
    assert_err("F[1,2 p", "`]` or `)` to close the interval", 1, 7);
    assert_err("F[,2] p", "as the lower bound", 1, 3);
    assert_err("F[1,2]", "found the end of input", 1, 7);
    assert_err(
        "(p q)",
        "expected a binary operator or `)`, found `q`",
        1,
        4,
    );
}

#[test]
fn unbalanced_parentheses_point_at_the_culprit() {
    let e = assert_err("(p && (q || r)", "unclosed `(`", 1, 1);
    assert_eq!(e.span, 0..1);
    assert_err("p && (q ||\n r", "unclosed `(`", 1, 6);
    let e = assert_err("p && q)", "unmatched `)`", 1, 7);
    assert_eq!(e.span, 6..7);
}

#[test]
fn punctual_and_empty_intervals_span_the_interval() {
    let e = assert_err(
        "F[2,2] p",
        "the interval [2,2] is punctual: MITL requires a < b",
        1,
        2,
    );
    assert_eq!(e.span, 1..6);
    let e = assert_err("G (3,2] p", "the interval (3,2] is empty", 1, 3);
    assert_eq!(e.span, 2..7);
    assert_err("p U[1/2, .5) q", "punctual", 1, 4);
}

#[test]
fn malformed_numbers() {
    assert_err("F[1e3,5] p", "`1e3` is not a time value", 1, 3);
    assert_err("F[1..2,5] p", "`1..2` is not a time value", 1, 3);
    assert_err("F[0,1/0] p", "`1/0` has a zero denominator", 1, 5);
    assert_err("F[-1,2] p", "non-negative, got `-1`", 1, 3);
    assert_err(&format!("F[0,{}] p", "9".repeat(60)), "too large", 1, 5);
    assert_err("3", "found the number `3`", 1, 1);
}

#[test]
fn infinity_as_lower_or_closed_upper_bound() {
    assert_err("F[inf,2] p", "`inf` cannot be the lower bound", 1, 3);
    assert_err("F(infty,2) p", "`infty` cannot be the lower bound", 1, 3);
    let e = assert_err("F[1,inf] p", "write `inf)` instead of `inf]`", 1, 5);
    assert_eq!(e.span, 4..8);
    assert_err("F[1,infty] p", "write `infty)`", 1, 5);
}

#[test]
fn unknown_characters() {
    let e = assert_err("p # q", "unknown character `#`", 1, 3);
    assert_eq!(e.span, 2..3);
    assert_err("p - q", "did you mean `->`?", 1, 3);
    assert_err("p <= q", "did you mean `<->` or `<>`?", 1, 3);
    assert_err("~p", "write `!` for negation", 1, 1);
    let e = assert_err("p ∧ é", "unknown character `é`", 1, 5);
    assert_eq!(e.span, 6..8);
    assert_err("p\u{0}", "unknown character `\\u{0}`", 1, 2);
    // A syntax error before an unknown character is reported first.
    assert_err("p q #", "after a complete formula", 1, 3);
}

#[test]
fn trailing_input_after_a_complete_formula() {
    let e = assert_err("F p q", "unexpected `q` after a complete formula", 1, 5);
    assert!(e.message.contains("or the end of input"));
    assert_err("p (q)", "unexpected `(`", 1, 3);
    assert_err("p\nq", "unexpected `q`", 2, 1);
    assert_err("(p) )", "unmatched `)`", 1, 5);
}

#[test]
fn nesting_is_capped_without_overflowing_the_stack() {
    let deepest = format!("{}p", "!".repeat(MAX_DEPTH - 1));
    assert_eq!(ok(&deepest).depth(), MAX_DEPTH);
    let too_deep = format!("{}p", "!".repeat(MAX_DEPTH));
    assert_err(&too_deep, "nested too deeply", 1, MAX_DEPTH);

    let left = format!("p{}", " && p".repeat(MAX_DEPTH - 1));
    assert_eq!(ok(&left).depth(), MAX_DEPTH);
    assert!(err(&format!("p{}", " && p".repeat(MAX_DEPTH)))
        .message
        .contains("too deeply"));

    let right = format!("p{}", " -> p".repeat(MAX_DEPTH));
    assert!(err(&right).message.contains("too deeply"));

    let parens = format!("{}p{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
    assert_eq!(ok(&parens), a("p"));
    for huge in [
        "(".repeat(200_000),
        "!".repeat(200_000),
        format!("{}p", "F (".repeat(100_000)),
        format!("p{}", " U p".repeat(100_000)),
        format!("p{}", " || p".repeat(100_000)),
    ] {
        assert!(err(&huge).message.contains("too deeply"));
    }
}

#[test]
fn deepest_formulas_print_and_normalise() {
    let src = format!("{}p", "!(p && ".repeat(MAX_DEPTH / 2 - 1));
    let src = format!("{src}{}", ")".repeat(MAX_DEPTH / 2 - 1));
    let f = ok(&src);
    assert_eq!(ok(&f.to_string()), f);
    assert_eq!(mitl::nnf(&mitl::nnf(&f)), mitl::nnf(&f));
}

// ---------------------------------------------------------------- snapshots

/// The rendered error of `src`, with the input shown above it for review.
fn rendered(src: &str) -> String {
    format!("input:\n{src}\n---\n{}", err(src).render(src))
}

#[test]
fn snapshot_error_messages() {
    let cases = [
        ("unexpected_token", "p && && q"),
        ("unexpected_end", "G (request ->"),
        ("unclosed_paren", "(p && (q || r)"),
        ("unmatched_paren", "p && q)"),
        ("punctual_interval", "F[2,2] p"),
        ("empty_interval", "G (3,2] p"),
        ("malformed_number", "F[1e3, 5] p"),
        ("zero_denominator", "□ (p ∧ ¬q) → ◇[0, 1/0] r"),
        ("infinite_lower_bound", "F[inf, 5] p"),
        ("closed_infinity", "p U[1, inf] q"),
        ("missing_comma", "F[1 2] p"),
        ("unclosed_interval", "G [0,5 p"),
        ("unknown_character", "p # q"),
        ("misspelt_implication", "p => q"),
        ("trailing_input", "F p q"),
        ("keyword_as_atom", "F U"),
        (
            "multi_line",
            "G (request ->\n   F[0,5) grant\n   && F[5,5] done)",
        ),
        (
            "multi_line_unclosed",
            "G (request ->\n\tF[0,5) (grant\n\t&& done)",
        ),
    ];
    for (name, src) in cases {
        insta::assert_snapshot!(name, rendered(src));
    }
}
