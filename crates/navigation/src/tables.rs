//! Algorithm 2 for every ordered pair of RoI of every robot class, the
//! pairs spread over worker threads (each pair is an independent offline
//! simulation; complexity C2 of Section 7.3.4). Robots of one class share
//! its table.

use std::num::NonZeroUsize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::thread;

use dynamics::Model;
#[cfg(test)]
use mitl::Time;

use crate::error::NavError;
use crate::ids::{ClassId, RoiId};
use crate::robot::Team;
use crate::table::{Entry, TransitionTable};
use crate::transition::{exact_period, transition_time, TransitionSettings};

/// One table per class of `team` (indexed by [`ClassId`]), every ordered
/// pair computed in parallel over `std::thread::available_parallelism()`
/// workers.
///
/// Cost: `classes × Z (Z − 1)` runs of Algorithm 2, each up to
/// `max_periods` DFHOCP solves.
///
/// ```no_run
/// use navigation::{nexus, transition_tables, RoiId, TransitionSettings};
///
/// let team = nexus::team(vec![mitl::Formula::True; 3]);
/// let tables = transition_tables(&team, &TransitionSettings::default())?;
/// // t_1(R1, R3) of Section 7.4, in seconds.
/// let t = tables[0].time(RoiId(0), RoiId(2)).expect("a transition");
/// assert!((t.to_f64() - 18.0).abs() <= 1.0);
/// # Ok::<(), navigation::NavError>(())
/// ```
///
/// # Errors
/// [`NavError::Limit`] when `pairs × max_periods` exceeds
/// [`TransitionSettings::max_work`]; [`NavError::Class`] or
/// [`NavError::Assumption`] when a class does not make a DFHOCP or its
/// sampling period is not an exact decimal.
pub fn transition_tables<M: Model + Sync>(
    team: &Team<M>,
    settings: &TransitionSettings,
) -> Result<Vec<TransitionTable>, NavError> {
    let workers = thread::available_parallelism().unwrap_or(NonZeroUsize::MIN);
    check_work(team, team.classes().len(), settings)?;
    let z = team.workspace().rois().len() as u64;
    let pairs = team.classes().len() as u64 * z * z.saturating_sub(1);
    progress::expect(Some(pairs), "transitions");
    (0..team.classes().len())
        .map(|c| transition_table(team, ClassId(c), settings, workers))
        .collect()
}

/// The table of one class over `workers` threads (1: sequentially, in the
/// calling thread). The result does not depend on `workers`.
///
/// # Errors
/// As [`transition_tables`].
pub fn transition_table<M: Model + Sync>(
    team: &Team<M>,
    class: ClassId,
    settings: &TransitionSettings,
    workers: NonZeroUsize,
) -> Result<TransitionTable, NavError> {
    check_work(team, 1, settings)?;
    let ws = team.workspace();
    let spec = &team.classes()[class.0];
    let h = exact_period(spec.horizon.step)?;
    let z = ws.rois().len();
    let pairs: Vec<(RoiId, RoiId)> = ws
        .roi_ids()
        .flat_map(|s| ws.roi_ids().filter(move |&d| d != s).map(move |d| (s, d)))
        .collect();
    let results: Mutex<Vec<Option<Result<Entry, NavError>>>> = Mutex::new(vec![None; pairs.len()]);
    let next = AtomicUsize::new(0);
    let work = || loop {
        let p = next.fetch_add(1, Ordering::Relaxed);
        let Some(&(s, d)) = pairs.get(p) else { break };
        let entry = transition_time(spec, ws, s, d, settings);
        progress::advance(1);
        results.lock().unwrap_or_else(|e| e.into_inner())[p] = Some(entry);
    };
    let workers = workers.get().min(pairs.len()).max(1);
    if workers == 1 {
        work();
    } else {
        thread::scope(|scope| {
            for _ in 0..workers {
                scope.spawn(work);
            }
        });
    }
    let mut entries = vec![vec![None; z]; z];
    for ((s, d), entry) in pairs
        .into_iter()
        .zip(results.into_inner().unwrap_or_else(|e| e.into_inner()))
    {
        entries[s.0][d.0] = Some(entry.expect("every pair was computed")?);
    }
    Ok(TransitionTable { class, h, entries })
}

/// `classes × Z (Z − 1) × max_periods ≤ max_work`.
fn check_work<M: Model>(
    team: &Team<M>,
    classes: usize,
    settings: &TransitionSettings,
) -> Result<(), NavError> {
    let z = team.workspace().rois().len() as u64;
    let work = (classes as u64)
        .saturating_mul(z * z.saturating_sub(1))
        .saturating_mul(settings.max_periods);
    if work > settings.max_work {
        return Err(NavError::Limit {
            what: format!(
                "the transition tables' work ({classes} classes × {} ordered pairs × {} periods = {work} solves)",
                z * z.saturating_sub(1),
                settings.max_periods
            ),
            limit: settings.max_work,
            setting: "TransitionSettings::max_work",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{pair, roi, row};
    use crate::table::Failure;

    #[test]
    fn parallel_table_equals_sequential_table() {
        // A, B, and an unsafe C above the line.
        let ws = row(vec![roi("C", [0.0, 1.5], 0.5, true)]);
        let team = pair(ws, [[-1.2, 0.0, 0.0], [1.2, 0.0, 0.0]]);
        let s = TransitionSettings::default();
        let sequential = transition_table(&team, ClassId(0), &s, NonZeroUsize::MIN).expect("table");
        // At least two workers, whatever the machine.
        let two = NonZeroUsize::new(2).expect("non-zero");
        let parallel = transition_table(&team, ClassId(0), &s, two).expect("table");
        assert_eq!(sequential, parallel);
        let t = |a: usize, b: usize| sequential.periods(RoiId(a), RoiId(b));
        assert!(t(0, 1).is_some() && t(0, 1) == t(1, 0), "symmetric row");
        assert_eq!(
            sequential.entry(RoiId(0), RoiId(2)),
            Some(&Entry::Unreachable(Failure::UnsafeTarget))
        );
        assert_eq!(sequential.entry(RoiId(1), RoiId(1)), None);
        assert_eq!(sequential.h, Time::from_fraction(1, 10).expect("valid"));
    }

    #[test]
    fn the_work_limit_names_its_setting() {
        let team = pair(row(vec![]), [[-1.2, 0.0, 0.0], [1.2, 0.0, 0.0]]);
        let s = TransitionSettings {
            max_work: 100,
            ..TransitionSettings::default()
        };
        assert!(matches!(
            transition_tables(&team, &s),
            Err(NavError::Limit {
                setting: "TransitionSettings::max_work",
                ..
            })
        ));
    }
}
