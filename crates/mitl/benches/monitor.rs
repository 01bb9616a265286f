//! Throughput of the exact monitor (`mitl::Monitor`), and the naive
//! evaluator of `tests/common/naive.rs` side by side on the sizes it handles.
//!
//! `cargo bench -p mitl --bench monitor`; the results are in
//! `docs/benchmarks.md` ("Monitor").

#![allow(missing_docs)]

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mitl::{Formula, Interval, Letter, Monitor, Semantics, Time, TimedWord, Upper, Verdict};

#[path = "../tests/common/naive.rs"]
#[allow(dead_code)]
mod naive;

fn closed(a: u64, b: u64) -> Interval {
    Interval::new(
        Time::from_integer(a),
        true,
        Upper::Finite {
            bound: Time::from_integer(b),
            closed: true,
        },
    )
    .expect("a < b")
}

fn atom(a: &str) -> Formula {
    Formula::atom(a)
}

/// `G (request -> F[0,5] grant)`.
fn response() -> Formula {
    Formula::always(
        Interval::UNBOUNDED,
        Formula::implies(
            atom("request"),
            Formula::eventually(closed(0, 5), atom("grant")),
        ),
    )
}

/// `G F[0,10] (p U[1,3] q)`.
fn nested() -> Formula {
    Formula::always(
        Interval::UNBOUNDED,
        Formula::eventually(
            closed(0, 10),
            Formula::until(closed(1, 3), atom("p"), atom("q")),
        ),
    )
}

/// `depth` nested temporal operators, alternating `F[0,4] (q || ·)` and
/// `G[0,1] (p || ·)` around `p`: it holds at every position of the bench
/// words but their last few (a `q` comes at least every 3.75 time units), so
/// no evaluator can stop early under an outer `G`.
fn deep(depth: usize) -> Formula {
    let mut f = atom("p");
    for i in 0..depth {
        f = if i % 2 == 0 {
            Formula::eventually(closed(0, 4), Formula::or(atom("q"), f))
        } else {
            Formula::always(closed(0, 1), Formula::or(atom("p"), f))
        };
    }
    f
}

/// A deterministic pseudo-random sequence (xorshift64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// `n` letters from quarter `start` on, 3-5 quarters apart: `request` at a
/// third of them, `grant` every 3rd, `p` but every 7th, `q` every 4th.
fn letters(n: usize, start: u64, rng: &mut Rng) -> (Vec<Letter>, u64) {
    let mut now = start;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut props = Vec::new();
        if rng.next().is_multiple_of(3) {
            props.push("request");
        }
        if i % 3 == 0 {
            props.push("grant");
        }
        if i % 7 != 0 {
            props.push("p");
        }
        if i % 4 == 0 {
            props.push("q");
        }
        out.push(Letter::new(props, Time::from_fraction(now, 4).expect("q")));
        now += 3 + rng.next() % 3;
    }
    (out, now)
}

fn finite_word(n: usize) -> TimedWord {
    let (l, _) = letters(n, 0, &mut Rng(0x9e37_79b9_7f4a_7c15));
    TimedWord::finite(l).expect("increasing")
}

/// A lasso with an `n`-letter prefix and a 12-letter cycle.
fn lasso_word(n: usize) -> TimedWord {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (prefix, now) = letters(n, 0, &mut rng);
    let (cycle, end) = letters(12, now, &mut rng);
    let period = Time::from_fraction(end - now, 4).expect("q");
    TimedWord::lasso(prefix, cycle, period).expect("valid")
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

fn stored(w: &TimedWord) -> u64 {
    (w.prefix().len() + w.cycle().map_or(0, |c| c.letters().len())) as u64
}

fn long_words(c: &mut Criterion) {
    let formulas = [("response", response()), ("nested", nested())];
    for (kind, make) in [
        ("finite", finite_word as fn(usize) -> TimedWord),
        ("lasso", lasso_word),
    ] {
        let mut group = c.benchmark_group(format!("monitor/{kind}"));
        for n in [10_000, 100_000, 1_000_000] {
            let word = make(n);
            group.throughput(Throughput::Elements(stored(&word)));
            for (name, f) in &formulas {
                let monitor = Monitor::new(f, Semantics::Weak);
                let verdict = monitor.check(&word).expect("small");
                eprintln!("{kind} {name} n={n}: {verdict}");
                group.bench_with_input(BenchmarkId::new(*name, n), &word, |b, w| {
                    b.iter(|| monitor.check(black_box(w)).expect("small"))
                });
                if n <= 100_000 {
                    group.bench_with_input(
                        BenchmarkId::new(format!("{name}-naive"), n),
                        &word,
                        |b, w| {
                            b.iter(|| match kind {
                                "finite" => naive::check_finite(f, black_box(w), Semantics::Weak),
                                _ => naive::check_lasso(f, black_box(w), Semantics::Weak),
                            })
                        },
                    );
                }
            }
        }
        group.finish();
    }
}

fn deep_formulas(c: &mut Criterion) {
    let word = finite_word(10_000);
    let mut group = c.benchmark_group("monitor/deep");
    group.throughput(Throughput::Elements(stored(&word)));
    for depth in [10, 50, 200] {
        // At position 0 only (bounded: the monitor reads only the windows),
        // then at every position (under an unbounded `G`).
        let at_zero = deep(depth);
        let everywhere = Formula::always(Interval::UNBOUNDED, deep(depth));
        for (name, f) in [("at-0", &at_zero), ("always", &everywhere)] {
            let monitor = Monitor::new(f, Semantics::Weak);
            let verdict = monitor.check(&word).expect("small");
            if name == "at-0" {
                // Every window lies inside the word: the verdict is definite
                // and the naive finite reading agrees.
                assert_ne!(verdict, Verdict::Inconclusive);
                let naive = naive::check_finite(f, &word, Semantics::Weak);
                assert_eq!(verdict == Verdict::Satisfied, naive, "depth {depth}");
            }
            eprintln!("deep {name} {depth}: {verdict}");
            group.bench_with_input(BenchmarkId::new(name, depth), &word, |b, w| {
                b.iter(|| monitor.check(black_box(w)).expect("small"))
            });
            group.bench_with_input(
                BenchmarkId::new(format!("{name}-naive"), depth),
                &word,
                |b, w| b.iter(|| naive::check_finite(f, black_box(w), Semantics::Weak)),
            );
        }
    }
    group.finish();
}

fn compile(c: &mut Criterion) {
    let f = deep(200);
    c.bench_function("monitor/compile/deep-200", |b| {
        b.iter(|| Monitor::new(black_box(&f), Semantics::Weak))
    });
}

criterion_group! {
    name = benches;
    config = config();
    targets = long_words, deep_formulas, compile
}
criterion_main!(benches);
