//! Timed Büchi automata (thesis Def. 2.15), with generalized Büchi acceptance.
//!
//! A TBA is `A = (S, S₀, X, I, E, F)`: locations `S`, initial locations
//! `S₀ ⊆ S`, clocks `X`, invariants `I : S → Φ(X)`, edges
//! `E ⊆ S × Φ(X) × 2^X × Letters × S` and acceptance sets `F`. Two
//! generalisations of Def. 2.15:
//!
//! * the letter of an edge is a [`LetterConstraint`], a pair of atom sets that
//!   must hold / must not hold (a letter `σ ∈ 2^Σ` is the constraint with
//!   `present = σ`, `absent = Σ ∖ σ`);
//! * acceptance is generalized Büchi: a list of [`AcceptanceSet`]s, each a set
//!   of edges or a set of locations, every one of which a run must visit
//!   infinitely often ([`crate::tba::degeneralize()`] reduces it to one set).
//!
//! # Reading convention
//!
//! A run on a timed word `(w(0), τ(0)) (w(1), τ(1)) …` starts in an initial
//! location with every clock `0` at time `0`. The `i`-th edge is taken at time
//! `τ(i)` and reads the letter `w(i)`: before it, every clock advances by
//! `τ(i) − τ(i−1)` (by `τ(0)` before the first edge); the guard and the
//! target's invariant are evaluated on the advanced values (the invariant
//! after the resets), then the edge's clocks are reset to `0`. A run is
//! accepting when it is infinite and meets every acceptance set infinitely
//! often: an edge set by taking one of its edges, a location set by leaving
//! one of its locations.

use std::collections::BTreeSet;
use std::fmt;

use crate::time::Time;

/// A location of a [`Tba`], its index in [`Tba::locations`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LocId(pub u32);

/// A clock of a [`Tba`], its index in [`Tba::clocks`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ClockId(pub u32);

impl LocId {
    /// The index as a `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl ClockId {
    /// The index as a `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A comparison of a clock with a constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Cmp {
    /// `x < c`.
    Lt,
    /// `x ≤ c`.
    Le,
    /// `x ≥ c`.
    Ge,
    /// `x > c`.
    Gt,
}

impl Cmp {
    /// The comparison that holds exactly when `self` does not.
    pub fn negate(self) -> Cmp {
        match self {
            Cmp::Lt => Cmp::Ge,
            Cmp::Le => Cmp::Gt,
            Cmp::Ge => Cmp::Lt,
            Cmp::Gt => Cmp::Le,
        }
    }

    /// Whether `value ⋈ bound`, for any ordered values.
    pub fn holds<T: Ord>(self, value: T, bound: T) -> bool {
        match self {
            Cmp::Lt => value < bound,
            Cmp::Le => value <= bound,
            Cmp::Ge => value >= bound,
            Cmp::Gt => value > bound,
        }
    }

    /// The operator as written in guards: `<`, `<=`, `>=`, `>`.
    pub fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Ge => ">=",
            Cmp::Gt => ">",
        }
    }
}

/// An atomic clock constraint `x ⋈ c` with an exact rational constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ClockConstraint {
    /// The clock `x`.
    pub clock: ClockId,
    /// The comparison `⋈`.
    pub cmp: Cmp,
    /// The constant `c`.
    pub bound: Time,
}

/// A letter constraint: the atoms that must hold and those that must not.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LetterConstraint {
    /// Atoms the letter must contain.
    pub present: BTreeSet<String>,
    /// Atoms the letter must not contain.
    pub absent: BTreeSet<String>,
}

impl LetterConstraint {
    /// Whether the letter `props` meets the constraint.
    pub fn matches(&self, props: &BTreeSet<String>) -> bool {
        self.present.is_subset(props) && self.absent.is_disjoint(props)
    }
}

impl fmt::Display for LetterConstraint {
    /// `p && !q`, or `true` for the empty constraint.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self
            .present
            .iter()
            .cloned()
            .chain(self.absent.iter().map(|a| format!("!{a}")))
            .collect();
        if parts.is_empty() {
            f.write_str("true")
        } else {
            f.write_str(&parts.join(" && "))
        }
    }
}

/// An edge `(source, guard, resets, letter, target)` of Def. 2.15.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Edge {
    /// Where the edge leaves from.
    pub source: LocId,
    /// A conjunction of clock constraints (empty: `true`).
    pub guard: Vec<ClockConstraint>,
    /// The clocks reset to `0` when the edge is taken.
    pub resets: Vec<ClockId>,
    /// The letters the edge reads.
    pub letter: LetterConstraint,
    /// Where the edge leads.
    pub target: LocId,
}

/// One acceptance set of a generalized Büchi condition.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AcceptanceSet {
    /// Edges, by index in [`Tba::edges`]: met by taking one of them.
    Edges(BTreeSet<usize>),
    /// Locations: met by leaving one of them.
    Locations(BTreeSet<LocId>),
}

impl AcceptanceSet {
    /// Whether taking edge `index` (of `edge`) meets this set.
    pub fn contains(&self, index: usize, edge: &Edge) -> bool {
        match self {
            AcceptanceSet::Edges(s) => s.contains(&index),
            AcceptanceSet::Locations(s) => s.contains(&edge.source),
        }
    }
}

/// A timed Büchi automaton (Def. 2.15, generalized acceptance; see the module docs).
///
/// Built with [`Tba::new`] and the `add_*` methods. Misuse panics (an edge or
/// constraint naming a location or clock that does not exist): that is a bug
/// of the caller, not of the input.
#[derive(Clone, Debug, Default)]
pub struct Tba {
    locations: Vec<String>,
    invariants: Vec<Vec<ClockConstraint>>,
    initial: Vec<LocId>,
    clocks: Vec<String>,
    edges: Vec<Edge>,
    acceptance: Vec<AcceptanceSet>,
    atoms: BTreeSet<String>,
}

impl Tba {
    /// An automaton without locations over the atomic propositions `atoms`.
    pub fn new<S: Into<String>>(atoms: impl IntoIterator<Item = S>) -> Tba {
        Tba {
            atoms: atoms.into_iter().map(Into::into).collect(),
            ..Tba::default()
        }
    }

    /// Adds a location named `name` (a human description) with invariant `true`.
    pub fn add_location(&mut self, name: impl Into<String>) -> LocId {
        self.locations.push(name.into());
        self.invariants.push(Vec::new());
        LocId(index_u32(self.locations.len() - 1))
    }

    /// Sets the invariant of `loc`.
    pub fn set_invariant(&mut self, loc: LocId, invariant: Vec<ClockConstraint>) {
        invariant.iter().for_each(|c| self.check_clock(c.clock));
        self.invariants[loc.index()] = invariant;
    }

    /// Marks `loc` initial.
    pub fn add_initial(&mut self, loc: LocId) {
        self.check_loc(loc);
        if !self.initial.contains(&loc) {
            self.initial.push(loc);
        }
    }

    /// Adds a clock.
    pub fn add_clock(&mut self, name: impl Into<String>) -> ClockId {
        self.clocks.push(name.into());
        ClockId(index_u32(self.clocks.len() - 1))
    }

    /// Adds an edge and returns its index.
    pub fn add_edge(&mut self, edge: Edge) -> usize {
        self.check_loc(edge.source);
        self.check_loc(edge.target);
        edge.guard.iter().for_each(|c| self.check_clock(c.clock));
        edge.resets.iter().for_each(|c| self.check_clock(*c));
        for a in edge.letter.present.iter().chain(&edge.letter.absent) {
            if !self.atoms.contains(a) {
                self.atoms.insert(a.clone());
            }
        }
        self.edges.push(edge);
        self.edges.len() - 1
    }

    /// Adds an acceptance set.
    pub fn add_acceptance(&mut self, set: AcceptanceSet) {
        match &set {
            AcceptanceSet::Edges(s) => assert!(s.iter().all(|&e| e < self.edges.len())),
            AcceptanceSet::Locations(s) => s.iter().for_each(|&l| self.check_loc(l)),
        }
        self.acceptance.push(set);
    }

    /// The location descriptions, indexed by [`LocId`].
    pub fn locations(&self) -> &[String] {
        &self.locations
    }

    /// The invariant of `loc`.
    pub fn invariant(&self, loc: LocId) -> &[ClockConstraint] {
        &self.invariants[loc.index()]
    }

    /// The initial locations.
    pub fn initial(&self) -> &[LocId] {
        &self.initial
    }

    /// The clock names, indexed by [`ClockId`].
    pub fn clocks(&self) -> &[String] {
        &self.clocks
    }

    /// The edges.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The acceptance sets (none: every infinite run is accepting).
    pub fn acceptance(&self) -> &[AcceptanceSet] {
        &self.acceptance
    }

    /// The atomic propositions the automaton reads.
    pub fn atoms(&self) -> &BTreeSet<String> {
        &self.atoms
    }

    /// The largest constant in a guard or invariant (`0` if none).
    pub fn largest_constant(&self) -> Time {
        self.constants().max().unwrap_or(Time::ZERO)
    }

    /// Every constant in a guard or invariant.
    pub fn constants(&self) -> impl Iterator<Item = Time> + '_ {
        self.edges
            .iter()
            .flat_map(|e| e.guard.iter())
            .chain(self.invariants.iter().flatten())
            .map(|c| c.bound)
    }

    fn check_loc(&self, loc: LocId) {
        assert!(loc.index() < self.locations.len(), "no location {loc:?}");
    }

    fn check_clock(&self, clock: ClockId) {
        assert!(clock.index() < self.clocks.len(), "no clock {clock:?}");
    }
}

/// `i` as a `u32` id; more than `u32::MAX` locations or clocks is misuse.
fn index_u32(i: usize) -> u32 {
    u32::try_from(i).expect("more than u32::MAX locations or clocks")
}
