//! The one-shot tester of a root until: an until not below any temporal
//! operator is only ever read at position 0 (the booleans above it are
//! computed for the root only), so its tester verifies the guess there and
//! ignores the guesses at later positions. One clock, the time since the
//! first position, is shared by every root tester: reset on the first edge
//! (taken at `τ(0)`), it reads `τ(j) − τ(0)` at position `j`
//! (docs/translation.md, "Root untils").

use super::{Local, Partial, Spec, State};

/// The shared clock of the root testers (tester-local; the translation maps
/// it to one automaton clock for all of them).
pub(super) const SINCE_START: Local = 0;

/// What a root tester still has to check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Root {
    /// Before the first position.
    #[default]
    Start,
    /// Guessed true at position 0, no witness yet: a `ψ` with the clock in
    /// `I'` must come before the deadline and before the first cut.
    Pending,
    /// Guessed false at position 0: no `ψ` with the clock in `I'` before
    /// the first cut.
    Forbid,
    /// Nothing left to check.
    Done,
}

impl Root {
    /// A short name for location labels.
    pub(super) fn describe(self) -> &'static str {
        match self {
            Root::Start => "start",
            Root::Pending => "pending",
            Root::Forbid => "forbid",
            Root::Done => "done",
        }
    }
}

impl State {
    fn root(&self) -> Root {
        match self {
            State::Root(r) => *r,
            _ => unreachable!("tester: root step on another state"),
        }
    }

    fn set_root(&mut self, r: Root) {
        *self = State::Root(r);
    }
}

impl Spec {
    /// One position of a root tester. A pending obligation meets its
    /// deadline first (the clock inside `b`); the Büchi set (unbounded
    /// intervals) holds every move out of a state without obligation and
    /// every discharge.
    pub(super) fn root(&self, mut p: Partial, phi: bool, psi: bool, g: bool) -> Vec<Partial> {
        let state = p.state.root();
        p.accepting = state != Root::Pending;
        if state == Root::Pending {
            if let Some((b, le)) = self.upper {
                if !p.constrain(SINCE_START, le, b) {
                    return Vec::new();
                }
            }
        }
        let add = |p: Partial| vec![self.root_guess(p, g)];
        self.order(p, phi, psi, add, |p| self.root_psi(p), cut_root)
    }

    /// At the first position only: the guess becomes the obligation (if its
    /// polarity is verified) and the shared clock starts.
    fn root_guess(&self, mut p: Partial, g: bool) -> Partial {
        if p.state.root() != Root::Start {
            return p;
        }
        let next = match (g, self.verify_true, self.verify_false) {
            (true, true, _) => Root::Pending,
            (false, _, true) => Root::Forbid,
            _ => Root::Done,
        };
        if next != Root::Done {
            p.reset(SINCE_START);
        }
        p.state.set_root(next);
        p
    }

    /// A `ψ` with the clock in `I'` discharges a pending obligation and
    /// contradicts a false guess; once the clock is past `b` a false guess
    /// has nothing left to forbid.
    fn root_psi(&self, p: Partial) -> Vec<Partial> {
        let (a, reach) = (self.lower, self.reach);
        match p.state.root() {
            Root::Pending => {
                let (yes, no) = p.branch(SINCE_START, reach, a);
                let yes = yes.map(|mut y| {
                    y.state.set_root(Root::Done);
                    y.accepting = true;
                    y
                });
                yes.into_iter().chain(no).collect()
            }
            Root::Forbid => {
                let (before, reached) = p.branch(SINCE_START, reach.negate(), a);
                let past = reached.and_then(|mut r| {
                    let (b, le) = self.upper?;
                    r.constrain(SINCE_START, le.negate(), b).then(|| {
                        r.state.set_root(Root::Done);
                        r
                    })
                });
                before.into_iter().chain(past).collect()
            }
            Root::Start | Root::Done => vec![p],
        }
    }
}

/// At a cut a pending obligation has failed and a false guess is confirmed.
fn cut_root(mut p: Partial) -> Option<Partial> {
    match p.state.root() {
        Root::Pending => None,
        Root::Forbid => {
            p.state.set_root(Root::Done);
            Some(p)
        }
        Root::Start | Root::Done => Some(p),
    }
}
