//! The position spaces the monitor evaluates over: a lasso word unrolled
//! virtually (periodic continuation) and a finite word (unknown continuation).
//!
//! Both store one truth value per *stored position* (slot) and answer queries
//! about the *virtual index space* `i ∈ ℕ` of the word's positions:
//!
//! * a finite word of `n` letters stores slots `0..n`, slot = index; indices
//!   `≥ n` are unobserved;
//! * a lasso with prefix `m` and cycle `k` stores the prefix and the first
//!   repetition of the cycle, slots `0..m+k`. Index `i ≥ m` is repetition
//!   `(i−m) div k` of residue `r = (i−m) mod k`, at time `c_r + rep·P`, and
//!   reads slot `m + r`. (Every subformula's value there depends only on `r`:
//!   the suffix from `i` equals the suffix from `m + r` shifted in time by
//!   `rep·P`, and MITL, future-only with relative bounds, is shift-invariant.)
//!
//! All times are integer ticks of one common denominator (see [`Scale`]), and
//! indices are `i128` with checked arithmetic: a window bound of `10⁹` over a
//! period of one tick lands at index `~10⁹·k`, which is fine, and anything that
//! would overflow is reported as [`MonitorError::Overflow`].

use num_integer::Integer;

use super::MonitorError;
use crate::interval::{Interval, Upper};
use crate::time::Time;
use crate::word::{Cycle, Letter};

/// A virtual position of the word.
pub(crate) type Index = i128;

fn overflow<T>(x: Option<T>) -> Result<T, MonitorError> {
    x.ok_or(MonitorError::Overflow)
}

/// Converts exact rationals to integer ticks of a common denominator.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scale {
    denom: i128,
}

impl Scale {
    /// The denominator `lcm(denom, t.denom())` over `times`, starting from `denom`.
    pub(crate) fn lcm<'a>(
        denom: i128,
        times: impl IntoIterator<Item = &'a Time>,
    ) -> Result<i128, MonitorError> {
        let mut l = denom;
        // Most letters share a denominator: skip the i128 division for a repeat.
        let mut seen = 1;
        for t in times {
            let d = t.denom();
            if d != seen && l % d != 0 {
                l = overflow((l / l.gcd(&d)).checked_mul(d))?;
            }
            seen = d;
        }
        Ok(l)
    }

    /// The scale of ticks `1/denom`.
    pub(crate) fn new(denom: i128) -> Scale {
        Scale { denom }
    }

    /// `t` in ticks.
    pub(crate) fn ticks(&self, t: &Time) -> Result<i128, MonitorError> {
        overflow(t.to_ticks(self.denom))
    }

    /// The times of `letters` in ticks, remembering the factor of the last
    /// denominator (one i128 division per distinct run of denominators).
    pub(crate) fn ticks_of<'a>(
        &self,
        letters: impl Iterator<Item = &'a Letter>,
    ) -> Result<Vec<i128>, MonitorError> {
        let mut last: Option<(i128, i128)> = None;
        letters
            .map(|l| {
                let d = l.time.denom();
                let factor = match last {
                    Some((seen, f)) if seen == d => f,
                    _ => {
                        if self.denom % d != 0 {
                            return Err(MonitorError::Overflow);
                        }
                        let f = self.denom / d;
                        last = Some((d, f));
                        f
                    }
                };
                overflow(l.time.numer().checked_mul(factor))
            })
            .collect()
    }

    /// The window of `interval` in ticks.
    pub(crate) fn window(&self, interval: &Interval) -> Result<Window, MonitorError> {
        let a = self.ticks(&interval.lower())?;
        let first = if interval.lower_closed() {
            a
        } else {
            overflow(a.checked_add(1))?
        };
        let (last, sup) = match interval.upper() {
            Upper::Infinite => (None, None),
            Upper::Finite { bound, closed } => {
                let b = self.ticks(&bound)?;
                let last = if closed { b } else { b - 1 };
                (Some(last), Some(b))
            }
        };
        Ok(Window { first, last, sup })
    }
}

/// An interval `I` of Def. 2.14 in integer ticks. Word times are integer
/// ticks too, so `d > a` is `d ≥ a + 1` and `d < b` is `d ≤ b − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Window {
    /// The least delay in `I`, in ticks.
    pub(crate) first: i128,
    /// The greatest integer delay in `I`; `None` when unbounded.
    pub(crate) last: Option<i128>,
    /// The supremum `b` of `I`; `None` when unbounded. Rational delays just
    /// below `b` are in `I` even when `b` is open (used for unobserved letters).
    pub(crate) sup: Option<i128>,
}

/// For every slot `s`, the first index `≥ s` where a predicate holds, as an
/// index below `m + 2k` (a lasso's cycle slots may wrap into repetition 1);
/// [`NextHit::NONE`] when there is none.
#[derive(Clone, Debug)]
pub(crate) struct NextHit {
    first: Vec<usize>,
}

impl NextHit {
    const NONE: usize = usize::MAX;

    /// The entry of slot `s`, `None` past the table or when there is no hit.
    fn at(&self, s: usize) -> Option<usize> {
        self.first.get(s).copied().filter(|&i| i != NextHit::NONE)
    }
}

/// Prefix sums of a predicate over the slots.
#[derive(Clone, Debug)]
pub(crate) struct Count {
    sums: Vec<usize>,
}

impl Count {
    /// The prefix sums of `hits`.
    pub(crate) fn new(hits: impl Iterator<Item = bool>) -> Count {
        let mut sums = vec![0];
        let mut total = 0;
        for h in hits {
            total += usize::from(h);
            sums.push(total);
        }
        Count { sums }
    }

    /// The number of hits in slots `a..=b`; slots past the counted ones
    /// count as misses.
    fn between(&self, a: usize, b: usize) -> usize {
        let end = b.saturating_add(1).min(self.sums.len() - 1);
        if a >= end {
            return 0;
        }
        self.sums[end] - self.sums[a]
    }

    /// The number of counted slots.
    fn len(&self) -> usize {
        self.sums.len() - 1
    }
}

/// The first `i ≥ from` with `!below(xs[i])` (`xs.len()` if none), for a
/// predicate `below` that is true on a prefix of `xs`: an exponential search
/// from `from`, `O(log (answer − from))`.
fn gallop(xs: &[i128], from: usize, below: impl Fn(i128) -> bool) -> usize {
    if from >= xs.len() || !below(xs[from]) {
        return from.min(xs.len());
    }
    let (mut lo, mut step) = (from, 1usize);
    loop {
        let probe = lo.saturating_add(step);
        if probe >= xs.len() {
            return lo + 1 + xs[lo + 1..].partition_point(|&x| below(x));
        }
        if below(xs[probe]) {
            lo = probe;
            step = step.saturating_mul(2);
        } else {
            return lo + 1 + xs[lo + 1..probe].partition_point(|&x| below(x));
        }
    }
}

fn as_index(i: usize) -> Index {
    // usize is at most 64 bits on every supported target.
    i as Index
}

/// A position space: the stored positions of a word plus what lies beyond them.
///
/// The until evaluation ([`super::until`]) is written once against this trait;
/// [`LassoTrace`] answers it with the periodic continuation of the cycle,
/// [`FiniteTrace`] with an unknown continuation.
pub(crate) trait Trace {
    /// The number of stored slots; slot `s` is index `s`.
    fn slots(&self) -> usize;

    /// The time of slot `s`, in ticks.
    fn tick(&self, s: usize) -> i128;

    /// The first index `≥ from` at time `≥ t`, given `t ≥ τ(from)`; `None`
    /// when no observed index qualifies (finite words only).
    fn first_at_or_after(&self, from: Index, t: i128) -> Result<Option<Index>, MonitorError>;

    /// The last index at time `≤ t`, given `t ≥ τ(from)` (the answer is then
    /// `≥ from`; finite words answer among the observed letters).
    fn last_at_or_before(&self, from: Index, t: i128) -> Result<Index, MonitorError>;

    /// The table of [`Trace::next_hit`] for the predicate `hits` over the
    /// first `hits.len()` slots (all of them, or fewer as [`Trace::reach`]
    /// allows; the slots after them count as misses).
    fn next_table(&self, hits: &[bool]) -> NextHit;

    /// The first index `≥ start` where the predicate of `table` holds;
    /// `None` when there is none (finite words: none observed).
    fn next_hit(&self, table: &NextHit, start: Index) -> Result<Option<Index>, MonitorError>;

    /// Whether the predicate of `count` holds at some index in `lo..=hi`
    /// (`hi = None`: unbounded). `O(1)`.
    fn any(&self, count: &Count, lo: Index, hi: Option<Index>) -> Result<bool, MonitorError>;

    /// Whether a letter beyond the stored ones could lie at a time `< sup`
    /// (`sup = None`: unbounded), i.e. strictly after every observed letter
    /// and inside a window whose supremum is `sup`. Always false for a
    /// lasso, whose every position is known.
    fn unobserved_before(&self, sup: Option<i128>) -> bool;

    /// How many leading slots of its operands an operator with window
    /// supremum `sup` (`None`: unbounded) reads to give its values at the
    /// first `upto ≥ 1` slots: the slots up to the last index at time
    /// `≤ τ(upto − 1) + sup`, all of them when that reaches a lasso's cycle.
    fn reach(&self, upto: usize, sup: Option<i128>) -> Result<usize, MonitorError>;
}

/// A finite word: observed letters, then an unknown continuation (letters
/// with arbitrary propositions at arbitrary times strictly after the last
/// letter, or after the end of the observation when it is known).
#[derive(Clone, Debug)]
pub(crate) struct FiniteTrace {
    ticks: Vec<i128>,
    /// The end of the observation, in ticks: no letter lies in
    /// `(τ(n−1), quiet]` (`None`: the last letter's time).
    quiet: Option<i128>,
}

impl FiniteTrace {
    /// The word `letters` in ticks of `scale`.
    pub(crate) fn new(letters: &[Letter], scale: Scale) -> Result<FiniteTrace, MonitorError> {
        let ticks = scale.ticks_of(letters.iter())?;
        Ok(FiniteTrace { ticks, quiet: None })
    }

    /// [`FiniteTrace::new`] for a word observed until `end`: its
    /// continuations have letters strictly after `end` only.
    pub(crate) fn observed_until(
        letters: &[Letter],
        end: &Time,
        scale: Scale,
    ) -> Result<FiniteTrace, MonitorError> {
        let mut trace = FiniteTrace::new(letters, scale)?;
        trace.quiet = Some(scale.ticks(end)?);
        Ok(trace)
    }

    fn slot(&self, i: Index) -> Option<usize> {
        usize::try_from(i).ok().filter(|&s| s < self.ticks.len())
    }
}

impl Trace for FiniteTrace {
    fn slots(&self) -> usize {
        self.ticks.len()
    }

    fn tick(&self, s: usize) -> i128 {
        self.ticks[s]
    }

    fn first_at_or_after(&self, from: Index, t: i128) -> Result<Option<Index>, MonitorError> {
        let from = self.slot(from).unwrap_or(self.ticks.len());
        let s = gallop(&self.ticks, from, |x| x < t);
        Ok((s < self.ticks.len()).then(|| as_index(s)))
    }

    fn last_at_or_before(&self, from: Index, t: i128) -> Result<Index, MonitorError> {
        let from = self.slot(from).unwrap_or(self.ticks.len());
        Ok(as_index(gallop(&self.ticks, from, |x| x <= t)) - 1)
    }

    fn next_table(&self, hits: &[bool]) -> NextHit {
        let mut first = vec![NextHit::NONE; hits.len()];
        let mut next = NextHit::NONE;
        for s in (0..hits.len()).rev() {
            if hits[s] {
                next = s;
            }
            first[s] = next;
        }
        NextHit { first }
    }

    fn next_hit(&self, table: &NextHit, start: Index) -> Result<Option<Index>, MonitorError> {
        Ok(self.slot(start).and_then(|s| table.at(s)).map(as_index))
    }

    fn any(&self, count: &Count, lo: Index, hi: Option<Index>) -> Result<bool, MonitorError> {
        let n = as_index(self.ticks.len());
        let hi = hi.map_or(n - 1, |h| h.min(n - 1));
        if lo < 0 || lo > hi {
            return Ok(false);
        }
        // 0 ≤ lo ≤ hi < n: both are slots.
        Ok(count.between(lo as usize, hi as usize) > 0)
    }

    fn unobserved_before(&self, sup: Option<i128>) -> bool {
        let last = match (self.ticks.last(), self.quiet) {
            (Some(&last), Some(quiet)) => Some(last.max(quiet)),
            (last, quiet) => last.copied().or(quiet),
        };
        match (sup, last) {
            (Some(sup), Some(last)) => sup > last,
            _ => true,
        }
    }

    fn reach(&self, upto: usize, sup: Option<i128>) -> Result<usize, MonitorError> {
        let n = self.ticks.len();
        let (Some(sup), Some(l)) = (sup, upto.checked_sub(1).filter(|&l| l < n)) else {
            return Ok(n);
        };
        let t = overflow(self.ticks[l].checked_add(sup))?;
        Ok(gallop(&self.ticks, l, |x| x <= t))
    }
}

/// A lasso word `u·v^ω`: the prefix `u` (`m` letters), the first repetition of
/// the cycle `v` (`k ≥ 1` letters at `c_0 < … < c_{k−1} < c_0 + P`), period `P`.
#[derive(Clone, Debug)]
pub(crate) struct LassoTrace {
    /// Prefix ticks, then the cycle's first repetition.
    ticks: Vec<i128>,
    m: usize,
    k: usize,
    period: i128,
}

impl LassoTrace {
    /// The lasso `prefix · cycle` in ticks of `scale`.
    pub(crate) fn new(
        prefix: &[Letter],
        cycle: &Cycle,
        scale: Scale,
    ) -> Result<LassoTrace, MonitorError> {
        let ticks = scale.ticks_of(prefix.iter().chain(cycle.letters()))?;
        Ok(LassoTrace {
            ticks,
            m: prefix.len(),
            k: cycle.letters().len(),
            period: scale.ticks(&cycle.period())?,
        })
    }

    fn cycle(&self) -> &[i128] {
        &self.ticks[self.m..]
    }

    /// The index of residue `r` in repetition `rep`.
    fn index(&self, rep: i128, r: usize) -> Result<Index, MonitorError> {
        let base = overflow(rep.checked_mul(as_index(self.k)))?;
        overflow(base.checked_add(as_index(self.m + r)))
    }

    /// `(rep, r)` of a cycle index `i ≥ m`.
    fn split(&self, i: Index) -> (i128, usize) {
        let q = i - as_index(self.m);
        let k = as_index(self.k);
        // 0 ≤ q mod k < k ≤ usize::MAX.
        (q.div_euclid(k), q.rem_euclid(k) as usize)
    }

    fn prefix_slot(&self, i: Index) -> Option<usize> {
        usize::try_from(i).ok().filter(|&s| s < self.m)
    }
}

impl Trace for LassoTrace {
    fn slots(&self) -> usize {
        self.ticks.len()
    }

    fn tick(&self, s: usize) -> i128 {
        self.ticks[s]
    }

    /// `O(log)`: a gallop in the prefix, else repetition arithmetic and a
    /// binary search in the cycle.
    fn first_at_or_after(&self, from: Index, t: i128) -> Result<Option<Index>, MonitorError> {
        if let Some(from) = self.prefix_slot(from) {
            if self.ticks[self.m - 1] >= t {
                return Ok(Some(as_index(gallop(&self.ticks[..self.m], from, |x| {
                    x < t
                }))));
            }
        }
        let c0 = self.cycle()[0];
        if t <= c0 {
            return Ok(Some(as_index(self.m)));
        }
        // rep = ⌈(t − c0)/P⌉ − 1, so that u = t − rep·P ∈ (c0, c0 + P].
        let rep = (t - c0 - 1).div_euclid(self.period);
        let u = t - rep * self.period;
        let r = self.cycle().partition_point(|&c| c < u);
        if r == self.k {
            self.index(rep + 1, 0).map(Some)
        } else {
            self.index(rep, r).map(Some)
        }
    }

    fn last_at_or_before(&self, from: Index, t: i128) -> Result<Index, MonitorError> {
        let c0 = self.cycle()[0];
        if t < c0 {
            let from = self.prefix_slot(from).unwrap_or(self.m);
            return Ok(as_index(gallop(&self.ticks[..self.m], from, |x| x <= t)) - 1);
        }
        // rep = ⌊(t − c0)/P⌋, so that u = t − rep·P ∈ [c0, c0 + P).
        let rep = (t - c0).div_euclid(self.period);
        let u = t - rep * self.period;
        let r = self.cycle().partition_point(|&c| c <= u);
        // c0 ≤ u, so r ≥ 1.
        self.index(rep, r.saturating_sub(1))
    }

    /// Two backward sweeps over the cycle (wrapping around into the next
    /// repetition), then one over the prefix: `O(m + k)`.
    fn next_table(&self, hits: &[bool]) -> NextHit {
        let (m, k) = (self.m, self.k);
        let mut first = vec![NextHit::NONE; hits.len()];
        let mut next = NextHit::NONE;
        if hits.len() == m + k {
            for rep in [1, 0] {
                for r in (0..k).rev() {
                    if hits[m + r] {
                        next = m + rep * k + r;
                    }
                    if rep == 0 {
                        first[m + r] = next;
                    }
                }
            }
        }
        for s in (0..hits.len().min(m)).rev() {
            if hits[s] {
                next = s;
            }
            first[s] = next;
        }
        NextHit { first }
    }

    fn next_hit(&self, table: &NextHit, start: Index) -> Result<Option<Index>, MonitorError> {
        if let Some(s) = self.prefix_slot(start) {
            return Ok(table.at(s).map(as_index));
        }
        let (rep, r) = self.split(start);
        match table.at(self.m + r) {
            None => Ok(None),
            Some(i) => {
                let shift = overflow(rep.checked_mul(as_index(self.k)))?;
                overflow(as_index(i).checked_add(shift)).map(Some)
            }
        }
    }

    /// `O(1)`: a range covering `≥ k` cycle indices contains every residue.
    fn any(&self, count: &Count, lo: Index, hi: Option<Index>) -> Result<bool, MonitorError> {
        let m = as_index(self.m);
        if hi.is_some_and(|h| h < lo) || lo < 0 {
            return Ok(false);
        }
        if lo < m {
            let end = hi.map_or(m - 1, |h| h.min(m - 1));
            // 0 ≤ lo ≤ end < m: slots.
            if count.between(lo as usize, end as usize) > 0 {
                return Ok(true);
            }
        }
        let a = lo.max(m);
        if hi.is_some_and(|b| b < a) {
            return Ok(false);
        }
        let (m, k) = (self.m, self.k);
        if count.len() < m + k || count.between(m, m + k - 1) == 0 {
            return Ok(false);
        }
        let Some(b) = hi else {
            return Ok(true);
        };
        if b - a >= as_index(k) - 1 {
            return Ok(true);
        }
        let ((_, ra), (_, rb)) = (self.split(a), self.split(b));
        Ok(if ra <= rb {
            count.between(m + ra, m + rb) > 0
        } else {
            count.between(m + ra, m + k - 1) + count.between(m, m + rb) > 0
        })
    }

    fn unobserved_before(&self, _sup: Option<i128>) -> bool {
        false
    }

    fn reach(&self, upto: usize, sup: Option<i128>) -> Result<usize, MonitorError> {
        let all = self.m + self.k;
        let (Some(sup), Some(l)) = (sup, upto.checked_sub(1).filter(|&l| l < self.m)) else {
            return Ok(all);
        };
        let t = overflow(self.ticks[l].checked_add(sup))?;
        let last = self.last_at_or_before(as_index(l), t)?;
        // `last < m` is a prefix slot.
        Ok(if last < as_index(self.m) {
            last as usize + 1
        } else {
            all
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monitor::fixtures::{lasso_word, letters, t};
    use crate::word::TimedWord;

    /// prefix at 0, 1; cycle at 3, 4 (ticks of 1/2: 6, 8), period 2 (4 ticks).
    /// Index: 0  1  2  3  4  5  6  7 …
    /// Time:  0  1  3  4  5  6  7  8 …
    fn lasso() -> LassoTrace {
        let w = lasso_word();
        LassoTrace::new(w.prefix(), w.cycle().expect("lasso"), Scale::new(2)).expect("small")
    }

    /// The index-range reference: time of index i, by brute force.
    fn time_of(i: i128) -> i128 {
        let times = [0, 2, 6, 8];
        if i < 4 {
            times[i as usize]
        } else {
            times[2 + ((i - 2) % 2) as usize] + 4 * ((i - 2) / 2)
        }
    }

    #[test]
    fn window_ends_match_brute_force_across_prefix_cycle_and_repetitions() {
        let tr = lasso();
        for from in 0..4 {
            for t in time_of(from)..40 {
                let first = (from..).find(|&i| time_of(i) >= t);
                assert_eq!(tr.first_at_or_after(from, t).expect("small"), first, "{t}");
                let last = (0..100).rev().find(|&i| time_of(i) <= t).expect("exists");
                assert_eq!(tr.last_at_or_before(from, t).expect("small"), last, "{t}");
            }
        }
    }

    #[test]
    fn open_and_closed_ends_become_integer_tick_offsets() {
        let scale = Scale::new(4);
        let w = |s| scale.window(&s).expect("small");
        let half_open = Interval::new(
            t("0.5"),
            false,
            Upper::Finite {
                bound: t("2"),
                closed: false,
            },
        )
        .expect("legal");
        assert_eq!(
            w(half_open),
            Window {
                first: 3,
                last: Some(7),
                sup: Some(8)
            }
        );
        assert_eq!(
            w(Interval::UNBOUNDED),
            Window {
                first: 0,
                last: None,
                sup: None
            }
        );
    }

    #[test]
    fn huge_bounds_over_tiny_periods_give_huge_exact_indices() {
        // Cycle of 3 letters at 0, 1/3, 2/3 ticks... period 1: scale 3.
        let w = TimedWord::lasso(vec![], letters(&["0", "1/3", "2/3"]), Time::from_integer(1))
            .expect("valid");
        let tr =
            LassoTrace::new(w.prefix(), w.cycle().expect("lasso"), Scale::new(3)).expect("small");
        let big: i128 = 3 * 1_000_000_000_000_000_000; // time 10^18
        assert_eq!(
            tr.first_at_or_after(0, big).expect("fits"),
            Some(3_000_000_000_000_000_000)
        );
        assert_eq!(
            tr.first_at_or_after(0, big + 1).expect("fits"),
            Some(3_000_000_000_000_000_001)
        );
        assert_eq!(
            tr.last_at_or_before(0, big - 1).expect("fits"),
            2_999_999_999_999_999_999
        );
        // An index never exceeds its time in ticks (times strictly increase),
        // so even the largest times have exact indices.
        let tiny = TimedWord::lasso(vec![], letters(&["0", "1", "2"]), t("3")).expect("valid");
        let tr = LassoTrace::new(tiny.prefix(), tiny.cycle().expect("lasso"), Scale::new(1))
            .expect("small");
        assert_eq!(
            tr.first_at_or_after(0, i128::MAX - 1),
            Ok(Some(i128::MAX - 1))
        );
    }

    #[test]
    fn next_hit_wraps_around_the_cycle() {
        // m = 2, k = 2: hits at prefix slot 0 and residue 0 (slot 2).
        let tr = lasso();
        let table = tr.next_table(&[true, false, true, false]);
        let got: Vec<_> = (0..9)
            .map(|s| tr.next_hit(&table, s).expect("small"))
            .collect();
        let want = [0, 2, 2, 4, 4, 6, 6, 8, 8].map(Some);
        assert_eq!(got, want);
        // Residue 1 only: from residue 1 of rep 0 (index 3) the next hit is 3,
        // and from index 4 (residue 0 of rep 1) it wraps to 5.
        let table = tr.next_table(&[false, false, false, true]);
        let got: Vec<_> = (0..6)
            .map(|s| tr.next_hit(&table, s).expect("small"))
            .collect();
        assert_eq!(got, [3, 3, 3, 3, 5, 5].map(Some));
        let none = tr.next_table(&[true, false, false, false]);
        assert_eq!(tr.next_hit(&none, 1).expect("small"), None);
        let huge = tr.next_hit(&table, i128::MAX - 1);
        assert!(matches!(huge, Err(MonitorError::Overflow) | Ok(Some(_))));
    }

    #[test]
    fn range_queries_over_prefix_and_cycle() {
        let tr = lasso();
        // Hits: slot 1 (prefix) and residue 1 (slot 3): indices 1, 3, 5, 7, …
        let count = Count::new([false, true, false, true].into_iter());
        let brute = |lo: i128, hi: Option<i128>| {
            let hi = hi.unwrap_or(200);
            (lo..=hi).any(|i| i == 1 || (i >= 2 && (i - 2) % 2 == 1))
        };
        for lo in 0..12 {
            for hi in (lo - 2)..14 {
                assert_eq!(
                    tr.any(&count, lo, Some(hi)).expect("ok"),
                    brute(lo, Some(hi))
                );
            }
            assert!(tr.any(&count, lo, None).expect("ok"));
        }
        let far = 10_i128.pow(30);
        assert!(tr.any(&count, far, Some(far + 1)).expect("ok"));
        assert!(!tr.any(&count, far, Some(far)).expect("ok"));
    }

    #[test]
    fn finite_traces_stop_at_their_last_letter() {
        let w = letters(&["0", "1", "3"]);
        let tr = FiniteTrace::new(&w, Scale::new(1)).expect("small");
        assert_eq!(tr.first_at_or_after(0, 2).expect("ok"), Some(2));
        assert_eq!(tr.first_at_or_after(1, 4).expect("ok"), None);
        assert_eq!(tr.last_at_or_before(1, 100).expect("ok"), 2);
        assert_eq!(tr.last_at_or_before(0, 2).expect("ok"), 1);
        assert!(tr.unobserved_before(Some(4)));
        assert!(!tr.unobserved_before(Some(3)));
        assert!(tr.unobserved_before(None));
        let count = Count::new([false, false, true].into_iter());
        assert!(tr.any(&count, 1, None).expect("ok"));
        assert!(!tr.any(&count, 3, None).expect("ok"));
        let table = tr.next_table(&[true, false, true]);
        assert_eq!(tr.next_hit(&table, 1).expect("ok"), Some(2));
        assert_eq!(tr.next_hit(&table, 3).expect("ok"), None);
    }
}
