//! Speed of the MITL → TBA translation (`mitl::tba::translate`) on the
//! thesis's formulas, on common planning shapes (root untils and `⟨0, b⟩`
//! intervals, one clock each) and on narrow intervals (`a > b − a`, many
//! slots) below a temporal operator, where the general tester is needed.
//!
//! `cargo bench -p mitl --bench translate`; the results, with the
//! automaton sizes, are in `docs/benchmarks.md` ("Translation").

#![allow(missing_docs)]

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use mitl::tba::translate;
use mitl::{parse, Semantics};

/// The tasks of the thesis's examples (Ch. 5).
const THESIS: [&str; 5] = [
    "F[10,25] mission13",
    "F[1.2,1.7] meet12",
    "G[0,120] !obs",
    "G F[0,10] green",
    "G (red -> G[0,2] !red)",
];

/// Team deadlines and two-sided root tasks of planning (docs/planning.md).
const COMMON: [&str; 4] = [
    "G F[0,20] (meet1 && meet2)",
    "F[1.2,1.7] meet12 && G[0,2] !obs1",
    "p U[0,5] q",
    "G (p -> q U[0,5] r)",
];

/// Narrow windows far away: `⌈b/(b−a)⌉` = 21 and 31 slots, below `G` (at
/// the root, `F[10,10.5] p` needs one clock and 3 locations).
const NARROW: [&str; 5] = [
    "F[10,10.5] p",
    "G (p -> F[10,10.5] q)",
    "G (p -> G[10,10.5] q)",
    "G F[10,10.5] p",
    "G (p -> F[30,31] q)",
];

fn bench(c: &mut Criterion, group: &str, formulas: &[&str]) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10).warm_up_time(Duration::from_millis(500));
    for text in formulas {
        let f = parse(text).expect("benchmark formulas parse");
        for sem in [Semantics::Weak, Semantics::Strict] {
            let tba = translate(&f, sem).expect("benchmark formulas translate");
            println!(
                "{text} ({sem}): {} locations, {} edges, {} clocks",
                tba.locations().len(),
                tba.edges().len(),
                tba.clocks().len()
            );
            let id = BenchmarkId::new(format!("{text} ({sem})"), tba.locations().len());
            g.bench_function(id, |b| b.iter(|| translate(black_box(&f), sem)));
        }
    }
    g.finish();
}

fn thesis(c: &mut Criterion) {
    bench(c, "translate/thesis", &THESIS);
}

fn common(c: &mut Criterion) {
    bench(c, "translate/common", &COMMON);
}

fn narrow(c: &mut Criterion) {
    bench(c, "translate/narrow", &NARROW);
}

criterion_group!(benches, thesis, common, narrow);
criterion_main!(benches);
