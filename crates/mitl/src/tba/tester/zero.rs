//! The tester of an until with `I' = ⟨0, b⟩` below a temporal operator.
//! Obligations of one segment all end at a `ψ` inside `b` of the oldest
//! pending true position (the others are younger), and a `ψ` is forbidden
//! only if the latest false position is inside `b` of it (the others are
//! older): one clock per polarity, no chains, no groups
//! (docs/translation.md, "Lower bound 0").

use super::{Local, Partial, Spec, State};

/// The clock of the oldest pending true position.
const OLDEST_PENDING: Local = 0;
/// The clock of the latest false position.
const LATEST_FALSE: Local = 1;

/// What a `⟨0, b⟩` tester remembers of the current segment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Zero {
    /// True positions wait for a `ψ` (clock [`OLDEST_PENDING`]).
    pending: bool,
    /// A false position may still forbid a `ψ` (clock [`LATEST_FALSE`]).
    forbid: bool,
}

impl Zero {
    /// A short description for location labels.
    pub(super) fn describe(self) -> String {
        let mut s = Vec::new();
        if self.pending {
            s.push("pending");
        }
        if self.forbid {
            s.push("forbid");
        }
        s.join(" ")
    }
}

impl State {
    fn zero_mut(&mut self) -> &mut Zero {
        match self {
            State::Zero(z) => z,
            _ => unreachable!("tester: zero step on another state"),
        }
    }
}

impl Spec {
    /// One position: the oldest pending true position must still be inside
    /// `b` (older ones are gone, younger ones are closer), then the guess,
    /// `ψ` and the cut in [`Spec::step_order`].
    pub(super) fn zero(&self, mut p: Partial, phi: bool, psi: bool, g: bool) -> Vec<Partial> {
        let (b, le) = self.inside();
        if p.state.zero_mut().pending && !p.constrain(OLDEST_PENDING, le, b) {
            return Vec::new();
        }
        let add = |p: Partial| vec![self.zero_guess(p, g)];
        self.order(p, phi, psi, add, |p| self.zero_psi(p), cut_zero)
    }

    /// A true position starts the clock only if none is pending; a false
    /// one always restarts it (the latest false position decides).
    fn zero_guess(&self, mut p: Partial, g: bool) -> Partial {
        let z = *p.state.zero_mut();
        match (g, self.verify_true, self.verify_false) {
            (true, true, _) if !z.pending => {
                p.state.zero_mut().pending = true;
                p.reset(OLDEST_PENDING);
            }
            (false, _, true) => {
                p.state.zero_mut().forbid = true;
                p.reset(LATEST_FALSE);
            }
            _ => {}
        }
        p
    }

    /// A `ψ` discharges every pending true position (the deadline checked
    /// that the oldest is inside `b`, and each pending one is at or before
    /// this position, strictly before when `0` is open); it needs the latest
    /// false position past `b`, after which no false position of the
    /// segment can forbid anything.
    fn zero_psi(&self, mut p: Partial) -> Vec<Partial> {
        let (b, le) = self.inside();
        let z = *p.state.zero_mut();
        if z.forbid && !p.constrain(LATEST_FALSE, le.negate(), b) {
            return Vec::new();
        }
        *p.state.zero_mut() = Zero::default();
        vec![p]
    }
}

/// Nothing may be pending at a cut; false positions are forgotten.
fn cut_zero(mut p: Partial) -> Option<Partial> {
    let z = p.state.zero_mut();
    z.forbid = false;
    (!z.pending).then_some(p)
}
