//! The tick of a problem: every duration and clock constant of a product is
//! an integer number of ticks of `1/scale`, with `scale` a common multiple
//! of every denominator (Section 5.3 works in exact integers this way).

use std::fmt;

use mitl::time::{common_denominator, Time};

/// Ticks per time unit: a positive integer `scale` such that the times of
/// a problem are whole numbers of ticks of `1/scale`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TickScale(i128);

impl TickScale {
    /// One tick per time unit (integer times).
    pub const ONE: TickScale = TickScale(1);

    /// `ticks_per_unit` ticks per time unit; `None` unless positive.
    pub fn new(ticks_per_unit: i128) -> Option<TickScale> {
        (ticks_per_unit > 0).then_some(TickScale(ticks_per_unit))
    }

    /// The least scale that gives every one of `times` as whole ticks (the
    /// least common multiple of their denominators); `None` on overflow.
    pub fn of<'a>(times: impl IntoIterator<Item = &'a Time>) -> Option<TickScale> {
        common_denominator(times).and_then(TickScale::new)
    }

    /// Ticks per time unit.
    pub fn get(self) -> i128 {
        self.0
    }

    /// `t` in ticks, when it is a whole number of them and representable.
    pub fn ticks(self, t: &Time) -> Option<i128> {
        t.to_ticks(self.0)
    }

    /// `t` in ticks as a `u64`, when it is a whole number of them within `u64`.
    pub fn whole_ticks(self, t: &Time) -> Option<u64> {
        self.ticks(t).and_then(|v| u64::try_from(v).ok())
    }

    /// The time of `ticks` ticks.
    pub fn time(self, ticks: u64) -> Time {
        Time::from_ticks(ticks, self.0).expect("a tick scale is positive")
    }
}

impl Default for TickScale {
    /// [`TickScale::ONE`].
    fn default() -> TickScale {
        TickScale::ONE
    }
}

impl fmt::Display for TickScale {
    /// The number of ticks per time unit.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// `t` in ticks of `scale`, for times the scale was checked to cover.
///
/// # Panics
/// When `t` is not a whole number of ticks within `u64`.
pub(crate) fn ticks(t: &Time, scale: TickScale) -> u64 {
    scale
        .whole_ticks(t)
        .expect("the scale is checked to cover every time of the problem")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covers_every_denominator_and_only_positive_scales() {
        let times: Vec<Time> = ["1/2", "2/3", "5"]
            .iter()
            .map(|s| s.parse().expect("time"))
            .collect();
        let scale = TickScale::of(&times).expect("small");
        assert_eq!(scale.get(), 6);
        assert_eq!(scale.whole_ticks(&times[1]), Some(4));
        assert_eq!(scale.time(3), times[0]);
        assert_eq!(TickScale::new(0), None);
        assert_eq!(TickScale::default(), TickScale::ONE);
    }
}
