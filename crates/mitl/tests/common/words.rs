//! Random timed words for property tests: times in quarters, propositions
//! drawn from `{p, q, r}`, finite words and lassos (Def. 2.10).

use mitl::{Letter, Time, TimedWord};
use proptest::prelude::*;

/// `q` quarters.
pub fn quarters(q: u64) -> Time {
    Time::from_fraction(q, 4).expect("nonzero denominator")
}

/// The propositions of a 3-bit mask over `p`, `q`, `r`.
pub fn props(mask: u8) -> Vec<&'static str> {
    ["p", "q", "r"]
        .into_iter()
        .enumerate()
        .filter(|(i, _)| mask & (1 << i) != 0)
        .map(|(_, a)| a)
        .collect()
}

/// `(mask, gap)` pairs: a letter's propositions and its delay after the
/// previous letter, in quarters (1 to 8).
pub type Steps = Vec<(u8, u64)>;

fn steps(len: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Steps> {
    prop::collection::vec((0u8..8, 1u64..=8), len)
}

/// The letters of `parts` in sequence, the very first at `first` quarters and
/// every other one its gap after the previous letter. Returns each part's
/// letters and the time (in quarters) of each part's first letter.
fn timeline(first: u64, parts: &[&[(u8, u64)]]) -> Vec<(Vec<Letter>, u64)> {
    let mut now: Option<u64> = None;
    let mut out = Vec::new();
    for part in parts {
        let mut letters = Vec::new();
        let mut start = None;
        for &(mask, gap) in part.iter() {
            let t = now.map_or(first, |n| n + gap);
            now = Some(t);
            start.get_or_insert(t);
            letters.push(Letter::new(props(mask), quarters(t)));
        }
        out.push((letters, start.unwrap_or(0)));
    }
    out
}

/// The lasso of raw choices: `prefix` then `cycle` from `first` quarters on,
/// with period = the cycle's span + `extra` quarters (`extra ≥ 1`, `cycle` non-empty).
pub fn lasso_from(first: u64, prefix: &[(u8, u64)], cycle: &[(u8, u64)], extra: u64) -> TimedWord {
    let mut parts = timeline(first, &[prefix, cycle]).into_iter();
    let (pre, _) = parts.next().expect("two parts");
    let (cyc, c0) = parts.next().expect("two parts");
    let end = cyc.last().expect("non-empty cycle").time;
    let span = end.checked_sub(&quarters(c0)).expect("increasing");
    let period = span.checked_add(&quarters(extra)).expect("small");
    TimedWord::lasso(pre, cyc, period).expect("valid lasso")
}

/// A lasso: prefix of 0-4 letters, cycle of 1-4 letters, the first letter at
/// 0-3 quarters, the period exceeding the cycle's span by 1-8 quarters.
pub fn arb_lasso() -> impl Strategy<Value = TimedWord> {
    (0u64..4, steps(0..=4), steps(1..=4), 1u64..=8)
        .prop_map(|(first, pre, cyc, extra)| lasso_from(first, &pre, &cyc, extra))
}

/// A finite word of 1 to `max` letters.
pub fn arb_finite(max: usize) -> impl Strategy<Value = TimedWord> {
    (0u64..4, steps(1..=max)).prop_map(|(first, s)| {
        let mut parts = timeline(first, &[&s]);
        TimedWord::finite(parts.remove(0).0).expect("increasing times")
    })
}

/// A finite word of 1-8 letters and a lasso extending it: the word's letters,
/// 0-4 more, then a cycle of 1-4 letters, all strictly later.
pub fn arb_finite_with_extension() -> impl Strategy<Value = (TimedWord, TimedWord)> {
    (0u64..4, steps(1..=8), steps(0..=4), steps(1..=4), 1u64..=8).prop_map(
        |(first, seen, more, cyc, extra)| {
            let finite = {
                let mut parts = timeline(first, &[&seen]);
                TimedWord::finite(parts.remove(0).0).expect("increasing times")
            };
            let prefix: Steps = seen.into_iter().chain(more).collect();
            let lasso = lasso_from(first, &prefix, &cyc, extra);
            (finite, lasso)
        },
    )
}

/// A finite word of 1-8 letters, the end of its observation (0-16 quarters
/// after its last letter, in quarters) and a lasso extending it with no
/// letter up to that end: the word's letters, 0-4 more, then a cycle of
/// 1-4 letters, the first of them 1-8 quarters after the end.
pub fn arb_observed_with_extension() -> impl Strategy<Value = (TimedWord, Time, TimedWord)> {
    (
        (0u64..4, steps(1..=8), 0u64..=16),
        (steps(0..=4), steps(1..=4), 1u64..=8),
    )
        .prop_map(|((first, seen, quiet), (more, cyc, extra))| {
            let mut parts = timeline(first, &[&seen]);
            let letters = parts.remove(0).0;
            let end = letters
                .last()
                .expect("non-empty")
                .time
                .checked_add(&quarters(quiet))
                .expect("small");
            let finite = TimedWord::finite(letters).expect("increasing times");
            let (mut more, mut cyc) = (more, cyc);
            match more.first_mut() {
                Some(next) => next.1 += quiet,
                None => cyc[0].1 += quiet,
            }
            let prefix: Steps = seen.into_iter().chain(more).collect();
            (finite, end, lasso_from(first, &prefix, &cyc, extra))
        })
}
