//! The agents split over threads: each thread takes a contiguous range of
//! agents and the matching part of an output buffer (the per-agent laws
//! (3.17), (3.22) and plants (3.1) are independent given the state).

use std::ops::Range;

/// Fewer agents than this per thread are evaluated on fewer threads: a
/// thread costs tens of microseconds to start and join (far more on a
/// loaded machine), an agent's law and plant about half a microsecond, so a
/// thread gets at least about 100 µs of work (at N = 100 two threads of 50
/// agents were measured 6× slower than one, see `docs/benchmarks.md`).
pub(super) const AGENTS_PER_THREAD: usize = 200;

/// Runs `work(agents, part)` over agents `0..n` split into up to `threads`
/// contiguous ranges (at least [`AGENTS_PER_THREAD`] agents each), where
/// `part` is `data[start(agents.start)..start(agents.end)]`; the first range
/// runs on the calling thread, the others on scoped threads.
///
/// # Panics
/// When `start` is not non-decreasing with `start(n) ≤ data.len()`.
pub(super) fn for_agents<T: Send>(
    n: usize,
    threads: usize,
    data: &mut [T],
    start: impl Fn(usize) -> usize,
    work: impl Fn(Range<usize>, &mut [T]) + Sync,
) {
    let threads = threads.min(n / AGENTS_PER_THREAD).max(1);
    let per = n.div_ceil(threads).max(1);
    let mut parts = Vec::with_capacity(threads);
    let mut rest = &mut data[start(0)..];
    for first in (0..n).step_by(per) {
        let end = (first + per).min(n);
        let (mine, later) = rest.split_at_mut(start(end) - start(first));
        parts.push((first..end, mine));
        rest = later;
    }
    let mut parts = parts.into_iter();
    let Some((agents, part)) = parts.next() else {
        return;
    };
    let work = &work;
    std::thread::scope(|scope| {
        for (agents, part) in parts {
            scope.spawn(move || work(agents, part));
        }
        work(agents, part);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every agent is visited once, with its own part of the buffer.
    #[test]
    fn every_agent_once_with_its_part() {
        for (n, threads) in [(0, 2), (5, 2), (64, 2), (100, 3), (1000, 2)] {
            let mut data = vec![usize::MAX; 3 * n];
            for_agents(
                n,
                threads,
                &mut data,
                |i| 3 * i,
                |agents, part| {
                    for (k, i) in agents.enumerate() {
                        part[3 * k..3 * k + 3].iter_mut().for_each(|v| *v = i);
                    }
                },
            );
            assert!(data.iter().enumerate().all(|(k, &i)| i == k / 3), "n = {n}");
        }
    }
}
