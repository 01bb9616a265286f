//! The tester of one until `φ U_I ψ`: it reads, at every position, the truth
//! values of `φ` and `ψ` there and the guess `g` for `φ U_I ψ`, and admits
//! exactly the guess sequences that are the until's true values
//! (docs/translation.md proves it). Both true and false guesses are verified,
//! so negation needs no tester of its own.
//!
//! Positions strictly increase in time, so with `I' = I ∩ (0, ∞)` under
//! strict semantics (`l' > l ⟺ τ(l') > τ(l)`) and `I' = I` under weak, the
//! until holds at `i` iff some `j` with `ψ` satisfies `τ(j) − τ(i) ∈ I'` and
//! `j ≤ N_i`, where `N_i` is the first index `≥ i` (weak) or `> i` (strict)
//! at which `φ` is false. The `φ`-false positions cut the word into segments;
//! nothing a tester remembers crosses a cut.
//!
//! * **False guesses, bounded `I' = ⟨a, b⟩`**: a false position `t` forbids
//!   `ψ` at `t + I'`. Consecutive false positions closer than `b − a` (at most,
//!   unless both ends are open) form a *chain* whose windows union to
//!   `⟨f + a, l + b⟩`; clocks `x_f`, `x_l` per chain. Chains die when `x_l`
//!   leaves `⟨·, b⟩`; at most `⌈b/(b−a)⌉` are alive.
//! * **True guesses, bounded**: true positions form *groups* `(t_f … t_l)`,
//!   verified by a first coverage (a `ψ` with `x_f ∈ I'`), a final coverage
//!   after the group is closed (a `ψ` with `x_l ∈ I'`), and every `ψ` in
//!   between at most `b − a` after the previous one (clock `y`). At most
//!   `⌊b/(b−a)⌋ + 2` groups are pending and one is covered in a correct run.
//!
//! Each tester verifies only the guesses its until's polarity needs (true,
//! false or both; [`Verify`]), and resets a clock only when its slot is
//! allocated: the explicit products zero inactive clocks themselves.
//! * **Unbounded `I' = ⟨a, ∞)`**: the earliest false position of a segment
//!   implies the others (one clock); true positions wait in line, the current
//!   obligation and the latest deferred one (two clocks), and a Büchi set asks
//!   for infinitely many discharges or empty lines.
//!
//! * **Root untils** (not below any temporal operator: only their value at
//!   position 0 matters): a one-shot tester verifies the guess at position 0
//!   against one clock shared by all root untils, the time since the first
//!   position ([`root`]).
//! * **`I' = ⟨0, b⟩`**: the earliest pending true position and the latest
//!   false one suffice, one clock each ([`zero`]).
//!
//! At one position, weak: add the guess, process `ψ`, then the cut if `φ` is
//! false; strict: process `ψ`, the cut, then add the guess (and, for
//! `⟨0, b⟩` testers with an open `0` under weak semantics, `ψ`, the guess,
//! then the cut; [`Order`]).

mod root;
mod zero;

pub(crate) use root::Root;
pub(crate) use zero::Zero;

use crate::interval::{Interval, Upper};
use crate::semantics::Semantics;
use crate::tba::automaton::Cmp;
use crate::time::Time;

/// A tester-local clock.
pub(crate) type Local = u16;

/// The timing of one until, after the strict adjustment of its interval.
#[derive(Clone, Debug)]
pub(crate) struct Spec {
    /// `a`.
    lower: Time,
    /// `x ⋈ a` meaning `x` reached the window (`≥` or `>`).
    reach: Cmp,
    /// `b` and `x ⋈ b` meaning still inside (`≤` or `<`), `None` if unbounded.
    upper: Option<(Time, Cmp)>,
    /// `b − a` and the comparison for touching windows.
    gap: (Time, Cmp),
    /// Most chains / pending groups (`0` when that polarity is not verified).
    max_chains: usize,
    max_groups: usize,
    /// Whether true guesses are verified (groups, current/deferred obligations).
    verify_true: bool,
    /// Whether false guesses are verified (chains, the earliest false position).
    verify_false: bool,
    semantics: Semantics,
    /// Which construction checks the until.
    kind: Kind,
}

/// The tester constructions (docs/translation.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// Chains and groups (bounded) or the unbounded line, at every position.
    Window,
    /// The until is not below any temporal operator: position 0 only.
    Root,
    /// Bounded with lower bound `0`, below a temporal operator.
    Zero,
}

/// The order of the three steps at one position (docs/translation.md,
/// "Timing facts" and "Lower bound 0").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Order {
    /// Add the guess, process `ψ`, then the cut (weak).
    AddPsiCut,
    /// Process `ψ`, add the guess, then the cut (weak, `⟨0, b⟩` open at `0`).
    PsiAddCut,
    /// Process `ψ`, the cut, then add the guess (strict).
    PsiCutAdd,
}

/// Which guesses of an until its tester verifies: the formula's polarity
/// decides (docs/translation.md, "Polarity").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Verify {
    /// True guesses must be right (the until occurs positively).
    pub(crate) truths: bool,
    /// False guesses must be right (the until occurs negatively).
    pub(crate) falsities: bool,
}

/// Why an until has no tester.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum SpecError {
    /// The tester would need this many clocks, more than a [`Local`] names.
    TooManyClocks(u64),
    /// Arithmetic overflow.
    Overflow,
}

impl Spec {
    /// The tester of an until with interval `i` under `semantics`; `root`
    /// when the until is not below any temporal operator, so that only its
    /// value at position 0 is used.
    pub(crate) fn new(
        i: &Interval,
        semantics: Semantics,
        verify: Verify,
        root: bool,
    ) -> Result<Spec, SpecError> {
        let (lower, mut lower_closed) = (i.lower(), i.lower_closed());
        if semantics == Semantics::Strict && lower.is_zero() {
            lower_closed = false;
        }
        let reach = if lower_closed { Cmp::Ge } else { Cmp::Gt };
        let kind = if root {
            Kind::Root
        } else if lower.is_zero() && matches!(i.upper(), Upper::Finite { .. }) {
            Kind::Zero
        } else {
            Kind::Window
        };
        let mut spec = Spec {
            lower,
            reach,
            upper: None,
            gap: (Time::ZERO, Cmp::Le),
            max_chains: 0,
            max_groups: 0,
            verify_true: verify.truths,
            verify_false: verify.falsities,
            semantics,
            kind,
        };
        if let Upper::Finite { bound, closed } = i.upper() {
            let width = bound.checked_sub(&lower).ok_or(SpecError::Overflow)?;
            let both_open = !lower_closed && !closed;
            spec.upper = Some((bound, if closed { Cmp::Le } else { Cmp::Lt }));
            spec.gap = (width, if both_open { Cmp::Lt } else { Cmp::Le });
            if kind != Kind::Window {
                return Ok(spec);
            }
            let chains = if verify.falsities {
                ceil_ratio(bound, width)?
            } else {
                0
            };
            let groups = if verify.truths {
                floor_ratio(bound, width)?.saturating_add(2)
            } else {
                0
            };
            let clocks = chains
                .saturating_add(groups)
                .saturating_mul(2)
                .saturating_add(1);
            if clocks > u64::from(Local::MAX) {
                return Err(SpecError::TooManyClocks(clocks));
            }
            spec.max_chains = usize::try_from(chains).map_err(|_| SpecError::Overflow)?;
            spec.max_groups = usize::try_from(groups).map_err(|_| SpecError::Overflow)?;
        }
        Ok(spec)
    }

    /// Whether the tester is a root tester, whose one clock (the time since
    /// the first position) all root testers share.
    pub(crate) fn is_root(&self) -> bool {
        self.kind == Kind::Root
    }

    /// The number of local clocks: `1 + 2·chains + 2·groups`, 3 unbounded,
    /// 2 for `⟨0, b⟩` and 1 (the shared one) at the root.
    pub(crate) fn clocks(&self) -> usize {
        match (self.kind, self.upper) {
            (Kind::Root, _) => 1,
            (Kind::Zero, _) => 2,
            (Kind::Window, Some(_)) => 1 + 2 * (self.max_chains + self.max_groups),
            (Kind::Window, None) => 3,
        }
    }

    /// The empty state.
    pub(crate) fn initial(&self) -> State {
        match (self.kind, self.upper) {
            (Kind::Root, _) => State::Root(Root::default()),
            (Kind::Zero, _) => State::Zero(Zero::default()),
            (Kind::Window, Some(_)) => State::Bounded(Bounded::default()),
            (Kind::Window, None) => State::Unbounded(Unbounded::default()),
        }
    }

    /// Whether the tester has a Büchi set (unbounded intervals whose true
    /// guesses are verified; a root tester's pending obligation included).
    pub(crate) fn has_acceptance(&self) -> bool {
        self.upper.is_none() && self.verify_true
    }

    /// Every way to read one position with `φ = phi`, `ψ = psi` and guess `g`.
    pub(crate) fn step(&self, state: &State, phi: bool, psi: bool, g: bool) -> Vec<Move> {
        let start = Partial::new(state.clone());
        let parts = match state {
            State::Bounded(_) => self.bounded(start, phi, psi, g),
            State::Unbounded(u) => {
                let mut p = start;
                p.accepting = u.current.is_none();
                self.unbounded(p, phi, psi, g)
            }
            State::Root(_) => self.root(start, phi, psi, g),
            State::Zero(_) => self.zero(start, phi, psi, g),
        };
        parts.into_iter().map(Partial::finish).collect()
    }

    /// The order of the steps at one position for this tester.
    fn step_order(&self) -> Order {
        match (self.semantics, self.kind, self.reach) {
            (Semantics::Strict, ..) => Order::PsiCutAdd,
            (Semantics::Weak, Kind::Zero, Cmp::Gt) => Order::PsiAddCut,
            (Semantics::Weak, ..) => Order::AddPsiCut,
        }
    }

    /// Adds the guess (`add`), processes `ψ` if it holds (`proc_psi`) and
    /// the cut if `φ` does not (`cut`), in [`Spec::step_order`].
    fn order<F, G>(
        &self,
        p: Partial,
        phi: bool,
        psi: bool,
        add: F,
        proc_psi: G,
        cut: fn(Partial) -> Option<Partial>,
    ) -> Vec<Partial>
    where
        F: Fn(Partial) -> Vec<Partial>,
        G: Fn(Partial) -> Vec<Partial>,
    {
        let add_all =
            |ps: Vec<Partial>| -> Vec<Partial> { ps.into_iter().flat_map(&add).collect() };
        let psi_all = |ps: Vec<Partial>| -> Vec<Partial> {
            if psi {
                ps.into_iter().flat_map(&proc_psi).collect()
            } else {
                ps
            }
        };
        let cut_all = |ps: Vec<Partial>| -> Vec<Partial> {
            if phi {
                ps
            } else {
                ps.into_iter().filter_map(cut).collect()
            }
        };
        let p = vec![p];
        match self.step_order() {
            Order::AddPsiCut => cut_all(psi_all(add_all(p))),
            Order::PsiAddCut => cut_all(add_all(psi_all(p))),
            Order::PsiCutAdd => add_all(cut_all(psi_all(p))),
        }
    }

    fn bounded(&self, p: Partial, phi: bool, psi: bool, g: bool) -> Vec<Partial> {
        let Some(p) = self.group_deadlines(p) else {
            return Vec::new();
        };
        let add = |p: Partial| match (g, self.verify_true, self.verify_false) {
            (true, true, _) => self.add_true(p),
            (false, _, true) => self.add_false(p),
            _ => vec![p],
        };
        self.order(p, phi, psi, add, |p| self.bounded_psi(p), cut_bounded)
    }

    fn unbounded(&self, p: Partial, phi: bool, psi: bool, g: bool) -> Vec<Partial> {
        let add = |p: Partial| {
            vec![match (g, self.verify_true, self.verify_false) {
                (true, true, _) => unbounded_true(p),
                (false, _, true) => unbounded_false(p),
                _ => p,
            }]
        };
        self.order(p, phi, psi, add, |p| self.unbounded_psi(p), cut_unbounded)
    }

    /// `x ⋈ b`, the upper end, as a constraint.
    fn inside(&self) -> (Time, Cmp) {
        self.upper.unwrap_or((Time::ZERO, Cmp::Ge))
    }

    /// The clocks `(x_f, x_l)` of chain `i` (oldest first) of `s`.
    fn chain(&self, s: &Bounded, i: u16) -> (Local, Local) {
        let pair = (usize::from(s.chain_start) + usize::from(i)) % self.max_chains;
        pair_clocks(1 + 2 * pair)
    }

    /// The clocks `(x_f, x_l)` of group `i` (oldest first) of `s`.
    fn group(&self, s: &Bounded, i: u16) -> (Local, Local) {
        let pair = (usize::from(s.group_start) + usize::from(i)) % self.max_groups;
        pair_clocks(1 + 2 * self.max_chains + 2 * pair)
    }

    /// The oldest uncovered group needs `x_f` inside `⟨·, b⟩`, the oldest
    /// closed covered one `x_l` (older groups have larger clocks), and while
    /// some group is covered the next `ψ` must still be able to come in time.
    fn group_deadlines(&self, mut p: Partial) -> Option<Partial> {
        let (b, le) = self.inside();
        let s = *p.state.bounded();
        if s.groups > s.covered && !p.constrain(self.group(&s, s.covered).0, le, b) {
            return None;
        }
        let oldest_closed = s.groups > 1 || !s.open;
        if s.covered > 0 && oldest_closed && !p.constrain(self.group(&s, 0).1, le, b) {
            return None;
        }
        // A covered group waits for its next `ψ` within `b − a` of the last one.
        let (gap, cmp) = self.gap;
        if s.covered > 0 && !p.constrain(Y, cmp, gap) {
            return None;
        }
        Some(p)
    }

    /// Drops the chains whose window has passed. Chains die oldest first,
    /// so the branches are "the `d` oldest are dead", `0 ≤ d ≤ n`.
    fn drop_dead(&self, p: Partial) -> Vec<Partial> {
        let (b, le) = self.inside();
        let s = *p.state.bounded();
        let mut out = Vec::new();
        for d in 0..=s.chains {
            let mut q = p.clone();
            let dead = d == 0 || q.constrain(self.chain(&s, d - 1).1, le.negate(), b);
            let alive = d == s.chains || q.constrain(self.chain(&s, d).1, le, b);
            if dead && alive {
                let c = q.state.bounded_mut();
                c.chain_start = rotate(c.chain_start, d, self.max_chains);
                c.chains -= d;
                if c.chains == 0 {
                    c.chain_start = 0;
                }
                out.push(q);
            }
        }
        out
    }

    /// A false position extends the newest chain when within `b − a` of
    /// its last position, else starts a chain. A full ring needs its oldest
    /// chain dead (`x_l` past `b`), which is then dropped: alive chains never
    /// exceed the ring (docs/translation.md).
    fn add_false(&self, p: Partial) -> Vec<Partial> {
        let (gap, cmp) = self.gap;
        let s = *p.state.bounded();
        if s.chains == 0 {
            return self.new_chain(p).into_iter().collect();
        }
        let last = self.chain(&s, s.chains - 1).1;
        let (merge, apart) = p.branch(last, cmp, gap);
        let merge = merge.map(|mut m| {
            m.reset(last);
            m
        });
        merge
            .into_iter()
            .chain(apart.and_then(|a| self.new_chain(a)))
            .collect()
    }

    fn new_chain(&self, mut p: Partial) -> Option<Partial> {
        let s = *p.state.bounded();
        if usize::from(s.chains) >= self.max_chains {
            let (b, le) = self.inside();
            if !p.constrain(self.chain(&s, 0).1, le.negate(), b) {
                return None;
            }
            let c = p.state.bounded_mut();
            c.chain_start = rotate(c.chain_start, 1, self.max_chains);
            c.chains -= 1;
        }
        let s = *p.state.bounded();
        let (f, l) = self.chain(&s, s.chains);
        p.reset(f);
        p.reset(l);
        p.state.bounded_mut().chains += 1;
        Some(p)
    }

    fn add_true(&self, p: Partial) -> Vec<Partial> {
        let mut out = Vec::new();
        let s = *p.state.bounded();
        for close in [false, true] {
            if s.groups > 0 && s.open {
                let mut q = p.clone();
                q.reset(self.group(&s, s.groups - 1).1);
                q.state.bounded_mut().open = !close;
                out.push(q);
            }
            if usize::from(s.groups) < self.max_groups {
                let mut q = p.clone();
                let (f, l) = self.group(&s, s.groups);
                q.reset(f);
                q.reset(l);
                let g = q.state.bounded_mut();
                g.groups += 1;
                g.open = !close;
                out.push(q);
            }
        }
        out
    }

    fn bounded_psi(&self, p: Partial) -> Vec<Partial> {
        let (a, reach) = (self.lower, self.reach);
        let mut out = Vec::new();
        for mut p in self.drop_dead(p) {
            let s = *p.state.bounded();
            if s.chains > 0 && !p.constrain(self.chain(&s, 0).0, reach.negate(), a) {
                continue;
            }
            let Some(p) = self.gap_check(p) else { continue };
            for mut q in self
                .first_coverage(p)
                .into_iter()
                .flat_map(|p| self.final_coverage(p))
            {
                q.reset(Y);
                out.push(q);
            }
        }
        out
    }

    /// Consecutive `ψ`s at most `b − a` apart while some group is covered.
    fn gap_check(&self, mut p: Partial) -> Option<Partial> {
        let (gap, cmp) = self.gap;
        (p.state.bounded().covered == 0 || p.constrain(Y, cmp, gap)).then_some(p)
    }

    /// The `k` oldest uncovered groups reach `x_f ∈ I'` (covered ones are a
    /// prefix). Their first members lie in one window `now − I'` of width
    /// `b − a`, and between two of them lies a whole component of length
    /// `≥ b − a` in the run that groups by components, so `k ≤ 3` loses no
    /// correct run (docs/translation.md).
    fn first_coverage(&self, p: Partial) -> Vec<Partial> {
        let (a, reach) = (self.lower, self.reach);
        let (b, le) = self.inside();
        let s = *p.state.bounded();
        let mut out = Vec::new();
        for k in 0..=(s.groups - s.covered).min(MAX_FIRST_COVERED) {
            let mut q = p.clone();
            let ok = k == 0
                || (q.constrain(self.group(&s, s.covered + k - 1).0, reach, a)
                    && q.constrain(self.group(&s, s.covered).0, le, b));
            let next = s.covered + k;
            if ok && (next == s.groups || q.constrain(self.group(&s, next).0, reach.negate(), a)) {
                q.state.bounded_mut().covered = next;
                out.push(q);
            }
        }
        out
    }

    /// The `k` oldest closed covered groups reach `x_l ∈ I'` and are
    /// discharged. At most one group stays covered: in the run that groups
    /// by components a `ψ` covering a group finally covers every older one
    /// (docs/translation.md), so `k ≥ covered − 1` loses no correct run and
    /// keeps the tester's states quadratic in the ring size.
    fn final_coverage(&self, p: Partial) -> Vec<Partial> {
        let (a, reach) = (self.lower, self.reach);
        let (b, le) = self.inside();
        let s = *p.state.bounded();
        let closed = if s.open && s.covered == s.groups {
            s.covered.saturating_sub(1)
        } else {
            s.covered
        };
        let mut out = Vec::new();
        for k in s.covered.saturating_sub(1)..=closed {
            let mut q = p.clone();
            let ok = k == 0
                || (q.constrain(self.group(&s, k - 1).1, reach, a)
                    && q.constrain(self.group(&s, 0).1, le, b));
            if ok && (k == closed || q.constrain(self.group(&s, k).1, reach.negate(), a)) {
                let g = q.state.bounded_mut();
                g.group_start = rotate(g.group_start, k, self.max_groups);
                g.groups -= k;
                g.covered -= k;
                if g.groups == 0 {
                    g.group_start = 0;
                    g.open = false;
                }
                out.push(q);
            }
        }
        out
    }

    fn unbounded_psi(&self, mut p: Partial) -> Vec<Partial> {
        let (a, reach) = (self.lower, self.reach);
        let u = *p.state.unbounded();
        if u.forbid && !p.constrain(FORBID, reach.negate(), a) {
            return Vec::new();
        }
        let Some(cur) = u.current else {
            return vec![p];
        };
        let (yes, no) = p.branch(cur, reach, a);
        let mut out: Vec<Partial> = no.into_iter().collect();
        let Some(mut done) = yes else {
            return out;
        };
        done.accepting = true;
        if !u.deferred {
            done.state.unbounded_mut().current = None;
            out.push(done);
            return out;
        }
        let other = other(cur);
        let (both, one) = done.branch(other, reach, a);
        out.extend(both.map(|mut b| {
            *b.state.unbounded_mut() = Unbounded {
                forbid: u.forbid,
                current: None,
                deferred: false,
            };
            b
        }));
        out.extend(one.map(|mut o| {
            *o.state.unbounded_mut() = Unbounded {
                forbid: u.forbid,
                current: Some(other),
                deferred: false,
            };
            o
        }));
        out
    }
}

/// The ring offset `start` moved on by `by` slots in a ring of `n`.
fn rotate(start: u16, by: u16, n: usize) -> u16 {
    if by == 0 {
        return start;
    }
    // `start + by < 2n` and `n` fits a `Local`, so the result does too.
    ((usize::from(start) + usize::from(by)) % n) as u16
}

/// `⌊x / y⌋` for `y > 0`.
fn floor_ratio(x: Time, y: Time) -> Result<u64, SpecError> {
    let num = x
        .numer()
        .checked_mul(y.denom())
        .ok_or(SpecError::Overflow)?;
    let den = x
        .denom()
        .checked_mul(y.numer())
        .ok_or(SpecError::Overflow)?;
    u64::try_from(num / den).map_err(|_| SpecError::Overflow)
}

/// `⌈x / y⌉` for `y > 0`.
fn ceil_ratio(x: Time, y: Time) -> Result<u64, SpecError> {
    let num = x
        .numer()
        .checked_mul(y.denom())
        .ok_or(SpecError::Overflow)?;
    let den = x
        .denom()
        .checked_mul(y.numer())
        .ok_or(SpecError::Overflow)?;
    let q = num.checked_add(den - 1).ok_or(SpecError::Overflow)? / den;
    u64::try_from(q).map_err(|_| SpecError::Overflow)
}

/// The most groups one `ψ` covers first in a run that groups by components.
const MAX_FIRST_COVERED: u16 = 3;

/// The clock `y` of the gap rule.
const Y: Local = 0;
/// The clock of the earliest false position (unbounded).
const FORBID: Local = 0;

fn other(c: Local) -> Local {
    3 - c
}

fn unbounded_true(mut p: Partial) -> Partial {
    let u = p.state.unbounded_mut();
    match u.current {
        None => {
            u.current = Some(1);
            p.reset(1);
        }
        Some(c) => {
            u.deferred = true;
            p.reset(other(c));
        }
    }
    p
}

fn unbounded_false(mut p: Partial) -> Partial {
    if !p.state.unbounded().forbid {
        p.state.unbounded_mut().forbid = true;
        p.reset(FORBID);
    }
    p
}

fn cut_bounded(mut p: Partial) -> Option<Partial> {
    let b = p.state.bounded_mut();
    b.chains = 0;
    b.chain_start = 0;
    (b.groups == 0).then_some(p)
}

/// The clock pair starting at `c`.
fn pair_clocks(c: usize) -> (Local, Local) {
    let c = Local::try_from(c).unwrap_or(Local::MAX);
    (c, c.saturating_add(1))
}

fn cut_unbounded(mut p: Partial) -> Option<Partial> {
    let u = p.state.unbounded_mut();
    u.forbid = false;
    u.current.is_none().then_some(p)
}

/// The memory of a bounded tester. Chains and groups live in two rings of
/// clock pairs, oldest first from `*_start`; covered groups are the oldest
/// `covered`, and only the newest group may be `open` (accepting members).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Bounded {
    chain_start: u16,
    chains: u16,
    group_start: u16,
    groups: u16,
    covered: u16,
    open: bool,
}

/// The memory of an unbounded tester.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Unbounded {
    /// A false position pending in this segment (clock 0).
    forbid: bool,
    /// The clock (1 or 2) of the current true obligation.
    current: Option<Local>,
    /// A later obligation waits on the other clock.
    deferred: bool,
}

/// A tester's location component.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum State {
    /// Bounded interval.
    Bounded(Bounded),
    /// Unbounded interval.
    Unbounded(Unbounded),
    /// A root until.
    Root(Root),
    /// An interval `⟨0, b⟩`.
    Zero(Zero),
}

impl State {
    fn bounded(&self) -> &Bounded {
        match self {
            State::Bounded(b) => b,
            _ => unreachable!("tester: bounded step on another state"),
        }
    }
    fn bounded_mut(&mut self) -> &mut Bounded {
        match self {
            State::Bounded(b) => b,
            _ => unreachable!("tester: bounded step on another state"),
        }
    }
    fn unbounded(&self) -> &Unbounded {
        match self {
            State::Unbounded(u) => u,
            _ => unreachable!("tester: unbounded step on another state"),
        }
    }
    fn unbounded_mut(&mut self) -> &mut Unbounded {
        match self {
            State::Unbounded(u) => u,
            _ => unreachable!("tester: unbounded step on another state"),
        }
    }

    /// A short description: slot counts and ring offsets, or the unbounded flags.
    pub(crate) fn describe(&self) -> String {
        match self {
            State::Bounded(b) => {
                let open = if b.open { " open" } else { "" };
                format!(
                    "chains {}@{} groups {}@{} covered {}{open}",
                    b.chains, b.chain_start, b.groups, b.group_start, b.covered
                )
            }
            State::Unbounded(u) => {
                let mut s = Vec::new();
                if u.forbid {
                    s.push("f0".to_string());
                }
                if let Some(c) = u.current {
                    s.push(format!("o{c}"));
                }
                if u.deferred {
                    s.push("d".to_string());
                }
                s.join(" ")
            }
            State::Root(r) => r.describe().to_string(),
            State::Zero(z) => z.describe(),
        }
    }
}

/// One way to read a position: a guard, resets and the next state, in
/// tester-local clocks.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Move {
    /// The conjunction of `(clock, ⋈, constant)`.
    pub(crate) guard: Vec<(Local, Cmp, Time)>,
    /// The clocks reset.
    pub(crate) resets: Vec<Local>,
    /// The next state.
    pub(crate) target: State,
    /// Whether the move meets the tester's Büchi set.
    pub(crate) accepting: bool,
}

/// A move under construction: clocks reset so far read `0` for the rest of the step.
#[derive(Clone, Debug)]
struct Partial {
    state: State,
    guard: Vec<(Local, Cmp, Time)>,
    fresh: Vec<Local>,
    accepting: bool,
}

impl Partial {
    fn new(state: State) -> Partial {
        Partial {
            state,
            guard: Vec::new(),
            fresh: Vec::new(),
            accepting: false,
        }
    }

    fn reset(&mut self, c: Local) {
        if !self.fresh.contains(&c) {
            self.fresh.push(c);
        }
    }

    /// Requires `c ⋈ bound`; `false` when it is decidedly false.
    fn constrain(&mut self, c: Local, cmp: Cmp, bound: Time) -> bool {
        if self.fresh.contains(&c) {
            return cmp.holds(Time::ZERO, bound);
        }
        // An active clock was reset at an earlier position, and positions
        // strictly increase in time: it is positive.
        match (cmp, bound.is_zero()) {
            (Cmp::Ge | Cmp::Gt, true) => true,
            (Cmp::Lt | Cmp::Le, true) => false,
            _ => {
                self.guard.push((c, cmp, bound));
                true
            }
        }
    }

    /// The two branches `c ⋈ bound` and its negation, each if possible.
    fn branch(self, c: Local, cmp: Cmp, bound: Time) -> (Option<Partial>, Option<Partial>) {
        let mut yes = self.clone();
        let mut no = self;
        let yes = yes.constrain(c, cmp, bound).then_some(yes);
        let no = no.constrain(c, cmp.negate(), bound).then_some(no);
        (yes, no)
    }

    fn finish(self) -> Move {
        Move {
            guard: self.guard,
            resets: {
                let mut r = self.fresh;
                r.sort_unstable();
                r
            },
            target: self.state,
            accepting: self.accepting,
        }
    }
}
