//! MITL → TBA (Def. 2.15), exact for the whole language, both semantics.
//!
//! Guess and verify: every edge guesses the truth value of every until
//! subformula at the current position; atoms come from the letter, the boolean
//! connectives are computed, and on the first edge the whole formula must be
//! true. One tester per until `φ U_I ψ` (with
//! `◇_I φ = ⊤ U_I φ`, `□_I φ = ¬(⊤ U_I ¬φ)`, `φ R_I ψ = ¬(¬φ U_I ¬ψ)`) admits
//! exactly the correct guesses, true and false ones, so negation is free.
//! An until below no temporal operator (a *root until*) is read at position
//! 0 only: its tester checks that guess alone, and all root testers share
//! one clock, the time since the first position; a nested until with a
//! bounded interval of lower bound `0` gets a one-clock-per-polarity tester.
//! The automaton is the synchronous product of the testers, flattened over
//! its reachable tuples. The construction, its proof and its bounds are in
//! `docs/translation.md`.

use std::collections::{BTreeSet, HashMap};

use crate::formula::Formula;
use crate::interval::Interval;
use crate::semantics::Semantics;
use crate::tba::automaton::{
    AcceptanceSet, ClockConstraint, ClockId, Cmp, Edge, LetterConstraint, LocId, Tba,
};
use crate::tba::tester::{Move, Spec, SpecError, State, Verify};

/// Why a formula was not translated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TranslateError {
    /// More temporal operators than [`Limits::max_untils`].
    #[error("the formula has {0} temporal operators; at most {1} are translated")]
    TooManyOperators(usize, usize),
    /// More atoms than [`Limits::max_atoms`].
    #[error("the formula has {0} atomic propositions; at most {1} are translated")]
    TooManyAtoms(usize, usize),
    /// An interval `⟨a, b⟩` whose tester needs more clocks than a tester
    /// can name (65,535; about `4·b/(b−a)`, see docs/translation.md).
    #[error("the interval {0} needs {1} clocks in its tester; at most 65535 are represented")]
    TooManyClocks(String, u64),
    /// The automaton outgrew [`Limits::max_locations`] or [`Limits::max_edges`].
    #[error("the automaton exceeds {0} locations or {1} edges")]
    TooLarge(usize, usize),
    /// Building the product of the testers' moves needs more work than
    /// [`Limits::max_edges`] allows for, counted before each product is
    /// built as combinations times their size (guard constraints and
    /// resets): narrow intervals (many clocks) nested under both polarities.
    #[error("the automaton would need more than {0} guard constraints and resets in its testers' combined moves to build (a budget of {1} per allowed edge, from the limit of {2} edges): the formula's intervals are too narrow for its nesting")]
    TooMuchWork(u64, u64, usize),
    /// Arithmetic on the interval bounds overflowed.
    #[error("the interval bounds of the formula overflow exact arithmetic")]
    Overflow,
}

/// Bounds on the translation, so that a huge formula is refused, not built.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Most temporal operators (untils after reduction).
    pub max_untils: usize,
    /// Most atoms.
    pub max_atoms: usize,
    /// Most locations.
    pub max_locations: usize,
    /// Most edges.
    pub max_edges: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_untils: 12,
            max_atoms: 12,
            max_locations: 200_000,
            max_edges: 5_000_000,
        }
    }
}

/// The TBA of `formula` under `semantics`: it accepts a timed word iff the
/// word satisfies the formula at position 0 (see the module docs).
///
/// # Errors
/// [`TranslateError`] when the formula or its automaton exceeds
/// [`Limits::default`] (every non-punctual interval is translated otherwise).
///
/// ```
/// use mitl::{parse, Semantics};
/// use mitl::tba::{accepts, translate};
///
/// let tba = translate(&parse("F[1,2] p").unwrap(), Semantics::Weak).unwrap();
/// let word = mitl::TimedWord::lasso(
///     vec![],
///     vec![mitl::Letter::new(["p"], "3/2".parse().unwrap())],
///     "1".parse().unwrap(),
/// ).unwrap();
/// assert_eq!(accepts(&tba, &word), Ok(true));
/// ```
pub fn translate(formula: &Formula, semantics: Semantics) -> Result<Tba, TranslateError> {
    translate_within(formula, semantics, Limits::default())
}

/// [`translate`] with explicit limits.
///
/// # Errors
/// As [`translate`], for `limits`.
pub fn translate_within(
    formula: &Formula,
    semantics: Semantics,
    limits: Limits,
) -> Result<Tba, TranslateError> {
    let program = Program::compile(formula);
    if program.untils.len() > limits.max_untils {
        return Err(TranslateError::TooManyOperators(
            program.untils.len(),
            limits.max_untils,
        ));
    }
    if program.atoms.len() > limits.max_atoms {
        return Err(TranslateError::TooManyAtoms(
            program.atoms.len(),
            limits.max_atoms,
        ));
    }
    let verify = program.polarity();
    let nested = program.nested();
    let specs = program
        .untils
        .iter()
        .map(|&n| match &program.nodes[n] {
            Node::Until(i, _, _) => {
                Spec::new(i, semantics, verify[n], !nested[n]).map_err(|e| match e {
                    SpecError::TooManyClocks(k) => TranslateError::TooManyClocks(i.to_string(), k),
                    SpecError::Overflow => TranslateError::Overflow,
                })
            }
            _ => unreachable!("translate: an until index names a boolean node"),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let product = Builder::new(&program, &specs, limits).run()?;
    Ok(product.finish(&program))
}

/// A subformula, operands referring to earlier nodes.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Node {
    True,
    False,
    Atom(usize),
    Not(usize),
    And(usize, usize),
    Or(usize, usize),
    Iff(usize, usize),
    Until(Interval, usize, usize),
}

/// The formula as a DAG in post-order, shared subformulas once.
struct Program {
    nodes: Vec<Node>,
    ids: HashMap<Node, usize>,
    atoms: Vec<String>,
    /// The until nodes, in order; tester `t` checks `nodes[untils[t]]`.
    untils: Vec<usize>,
    root: usize,
}

impl Program {
    /// Compiles iteratively (no recursion on the formula).
    fn compile(f: &Formula) -> Program {
        let mut p = Program {
            nodes: Vec::new(),
            ids: HashMap::new(),
            atoms: Vec::new(),
            untils: Vec::new(),
            root: 0,
        };
        let mut tasks = vec![(f, false)];
        let mut done: Vec<usize> = Vec::new();
        while let Some((f, expanded)) = tasks.pop() {
            if expanded {
                let n = f.children().len();
                let args = done.split_off(done.len() - n);
                let id = p.build(f, &args);
                done.push(id);
            } else {
                tasks.push((f, true));
                tasks.extend(f.children().into_iter().rev().map(|c| (c, false)));
            }
        }
        p.root = done.pop().unwrap_or(0);
        p
    }

    fn add(&mut self, node: Node) -> usize {
        if let Some(&id) = self.ids.get(&node) {
            return id;
        }
        if matches!(node, Node::Until(..)) {
            self.untils.push(self.nodes.len());
        }
        self.ids.insert(node.clone(), self.nodes.len());
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    fn not(&mut self, a: usize) -> usize {
        match self.nodes[a] {
            Node::Not(b) => b,
            _ => self.add(Node::Not(a)),
        }
    }

    fn build(&mut self, f: &Formula, args: &[usize]) -> usize {
        match f {
            Formula::True => self.add(Node::True),
            Formula::False => self.add(Node::False),
            Formula::Atom(a) => {
                let i = self.atoms.iter().position(|x| x == a).unwrap_or_else(|| {
                    self.atoms.push(a.clone());
                    self.atoms.len() - 1
                });
                self.add(Node::Atom(i))
            }
            Formula::Not(_) => self.not(args[0]),
            Formula::And(..) => self.add(Node::And(args[0], args[1])),
            Formula::Or(..) => self.add(Node::Or(args[0], args[1])),
            Formula::Implies(..) => {
                let na = self.not(args[0]);
                self.add(Node::Or(na, args[1]))
            }
            Formula::Iff(..) => self.add(Node::Iff(args[0], args[1])),
            Formula::Eventually(i, _) => {
                let t = self.add(Node::True);
                self.add(Node::Until(*i, t, args[0]))
            }
            Formula::Always(i, _) => {
                let t = self.add(Node::True);
                let na = self.not(args[0]);
                let u = self.add(Node::Until(*i, t, na));
                self.not(u)
            }
            Formula::Until(i, ..) => self.add(Node::Until(*i, args[0], args[1])),
            Formula::Release(i, ..) => {
                let (na, nb) = (self.not(args[0]), self.not(args[1]));
                let u = self.add(Node::Until(*i, na, nb));
                self.not(u)
            }
        }
    }

    /// Which guesses each node's value must not get wrong. The root must
    /// not be true when the formula is false (`truths`); a negation swaps
    /// the two, `∧`, `∨` and until pass them on (they are monotone), `↔`
    /// needs both. A tester verifies only the guesses its until needs: the
    /// computed values then under- (over-) approximate the true ones, and
    /// the correct guesses still pass (docs/translation.md, "Polarity").
    fn polarity(&self) -> Vec<Verify> {
        let none = Verify {
            truths: false,
            falsities: false,
        };
        let mut need = vec![none; self.nodes.len()];
        need[self.root].truths = true;
        // Post-order: operands come before the nodes that use them.
        for n in (0..self.nodes.len()).rev() {
            let v = need[n];
            let both = v.truths || v.falsities;
            let (children, pass) = match self.nodes[n] {
                Node::Not(a) => (
                    vec![a],
                    Verify {
                        truths: v.falsities,
                        falsities: v.truths,
                    },
                ),
                Node::And(a, b) | Node::Or(a, b) | Node::Until(_, a, b) => (vec![a, b], v),
                Node::Iff(a, b) => (
                    vec![a, b],
                    Verify {
                        truths: both,
                        falsities: both,
                    },
                ),
                Node::True | Node::False | Node::Atom(_) => (vec![], v),
            };
            for c in children {
                need[c].truths |= pass.truths;
                need[c].falsities |= pass.falsities;
            }
        }
        need
    }

    /// Which nodes are below some temporal operator (an operand of an until,
    /// or below one): only these are read at positions other than 0. An
    /// until that is not nested is a *root until* (docs/translation.md).
    fn nested(&self) -> Vec<bool> {
        let mut nested = vec![false; self.nodes.len()];
        // Post-order: a node's users come after it.
        for n in (0..self.nodes.len()).rev() {
            let children = match self.nodes[n] {
                Node::Until(_, a, b) => vec![a, b],
                _ if !nested[n] => vec![],
                Node::Not(a) => vec![a],
                Node::And(a, b) | Node::Or(a, b) | Node::Iff(a, b) => vec![a, b],
                Node::True | Node::False | Node::Atom(_) => vec![],
            };
            children.into_iter().for_each(|c| nested[c] = true);
        }
        nested
    }

    /// The value of every node for the atom valuation `letter` and the until guesses `guess` (bit masks).
    fn values(&self, letter: u64, guess: u64) -> Vec<bool> {
        let mut v = vec![false; self.nodes.len()];
        let mut u = 0;
        for (i, n) in self.nodes.iter().enumerate() {
            v[i] = match *n {
                Node::True => true,
                Node::False => false,
                Node::Atom(a) => letter & (1 << a) != 0,
                Node::Not(a) => !v[a],
                Node::And(a, b) => v[a] && v[b],
                Node::Or(a, b) => v[a] || v[b],
                Node::Iff(a, b) => v[a] == v[b],
                Node::Until(..) => {
                    u += 1;
                    guess & (1 << (u - 1)) != 0
                }
            };
        }
        v
    }
}

/// A location of the product: started (the first edge taken), and one state per tester.
type Key = (bool, Vec<State>);

/// One edge before its letters are merged: guard, resets, target, acceptance marks.
type Shape = (Vec<ClockConstraint>, Vec<ClockId>, usize, u64);

/// A product move being assembled: guard, resets, tester targets, marks.
type Combined = (Vec<ClockConstraint>, Vec<ClockId>, Vec<State>, u64);

/// The reachable product of the testers.
struct Builder<'p> {
    program: &'p Program,
    specs: &'p [Spec],
    limits: Limits,
    /// The first automaton clock of each tester (root testers share one).
    offsets: Vec<u32>,
    /// The name of every automaton clock.
    clock_names: Vec<String>,
    /// The guess bits of the root untils, unconstrained after position 0.
    root_guesses: u64,
    keys: Vec<Key>,
    ids: HashMap<Key, usize>,
    edges: Vec<(usize, Shape, LetterConstraint)>,
    memo: HashMap<(usize, State, bool, bool, bool), Vec<Move>>,
    /// Work of the combinations built so far (see [`WORK_PER_EDGE`]).
    work: u64,
}

/// Units of work (a combination of tester moves, each of its guard
/// constraints and resets) allowed per edge of [`Limits::max_edges`]: many
/// combinations merge into one edge (letters into cubes, equal shapes).
const WORK_PER_EDGE: u64 = 1;

impl<'p> Builder<'p> {
    fn new(program: &'p Program, specs: &'p [Spec], limits: Limits) -> Builder<'p> {
        let mut offsets = Vec::new();
        let mut clock_names = Vec::new();
        let mut root_clock = None;
        let mut root_guesses = 0;
        for (t, s) in specs.iter().enumerate() {
            let total = u32::try_from(clock_names.len()).unwrap_or(u32::MAX);
            if s.is_root() {
                root_guesses |= 1 << t;
                offsets.push(*root_clock.get_or_insert_with(|| {
                    clock_names.push("x_start".to_string());
                    total
                }));
            } else {
                offsets.push(total);
                clock_names.extend((0..s.clocks()).map(|c| format!("x{t}_{c}")));
            }
        }
        Builder {
            program,
            specs,
            limits,
            offsets,
            clock_names,
            root_guesses,
            keys: Vec::new(),
            ids: HashMap::new(),
            edges: Vec::new(),
            memo: HashMap::new(),
            work: 0,
        }
    }

    fn intern(&mut self, key: Key) -> Result<usize, TranslateError> {
        if let Some(&id) = self.ids.get(&key) {
            return Ok(id);
        }
        if self.keys.len() >= self.limits.max_locations {
            return Err(TranslateError::TooLarge(
                self.limits.max_locations,
                self.limits.max_edges,
            ));
        }
        self.ids.insert(key.clone(), self.keys.len());
        self.keys.push(key);
        Ok(self.keys.len() - 1)
    }

    fn run(mut self) -> Result<Builder<'p>, TranslateError> {
        let start = (false, self.specs.iter().map(Spec::initial).collect());
        self.intern(start)?;
        let mut next = 0;
        while next < self.keys.len() {
            self.expand(next)?;
            next += 1;
        }
        Ok(self)
    }

    /// Every edge out of location `id`, letters merged into cubes.
    fn expand(&mut self, id: usize) -> Result<(), TranslateError> {
        let (started, states) = self.keys[id].clone();
        let mut shapes: HashMap<Shape, Vec<u64>> = HashMap::new();
        let n_atoms = self.program.atoms.len();
        for letter in 0..(1u64 << n_atoms) {
            for guess in 0..(1u64 << self.specs.len()) {
                // A root until's guess is read at position 0 only.
                if started && guess & self.root_guesses != 0 {
                    continue;
                }
                let v = self.program.values(letter, guess);
                if !started && !v[self.program.root] {
                    continue;
                }
                for shape in self.combine(&states, &v, guess)? {
                    shapes.entry(shape).or_default().push(letter);
                }
            }
        }
        let mut sorted: Vec<_> = shapes.into_iter().collect();
        sorted.sort();
        for (shape, letters) in sorted {
            for cube in cubes(&letters, n_atoms) {
                let letter = self.letter(cube);
                self.edges.push((id, shape.clone(), letter));
            }
        }
        if self.edges.len() > self.limits.max_edges {
            return Err(TranslateError::TooLarge(
                self.limits.max_locations,
                self.limits.max_edges,
            ));
        }
        Ok(())
    }

    fn letter(&self, (mask, bits): (u64, u64)) -> LetterConstraint {
        let mut l = LetterConstraint::default();
        for (i, a) in self.program.atoms.iter().enumerate() {
            if mask & (1 << i) != 0 {
                let set = if bits & (1 << i) != 0 {
                    &mut l.present
                } else {
                    &mut l.absent
                };
                set.insert(a.clone());
            }
        }
        l
    }

    /// The synchronous product of the testers' moves for one letter and guess.
    fn combine(
        &mut self,
        states: &[State],
        v: &[bool],
        guess: u64,
    ) -> Result<Vec<Shape>, TranslateError> {
        let mut partial: Vec<Combined> = vec![(Vec::new(), Vec::new(), Vec::new(), 0)];
        let mut mark = 0;
        // Count the work before building the combinations: their number
        // times their size (guard constraints and resets of every tester).
        let mut combinations = 1u64;
        let mut size = 1u64;
        for (t, spec) in self.specs.iter().enumerate() {
            let Node::Until(_, a, b) = self.program.nodes[self.program.untils[t]] else {
                unreachable!("translate: an until index names a boolean node")
            };
            let key = (t, states[t].clone(), v[a], v[b], guess & (1 << t) != 0);
            if !self.memo.contains_key(&key) {
                let moves = spec.step(&key.1, key.2, key.3, key.4);
                self.memo.insert(key.clone(), moves);
            }
            let moves = &self.memo[&key];
            combinations = combinations.saturating_mul(moves.len() as u64);
            size += moves
                .iter()
                .map(|m| (m.guard.len() + m.resets.len()) as u64)
                .max()
                .unwrap_or(0);
        }
        self.work = self.work.saturating_add(combinations.saturating_mul(size));
        let budget = WORK_PER_EDGE.saturating_mul(self.limits.max_edges as u64);
        if self.work > budget {
            return Err(TranslateError::TooMuchWork(
                budget,
                WORK_PER_EDGE,
                self.limits.max_edges,
            ));
        }
        for (t, spec) in self.specs.iter().enumerate() {
            let Node::Until(_, a, b) = self.program.nodes[self.program.untils[t]] else {
                unreachable!("translate: an until index names a boolean node")
            };
            let key = (t, states[t].clone(), v[a], v[b], guess & (1 << t) != 0);
            if !self.memo.contains_key(&key) {
                let moves = spec.step(&key.1, key.2, key.3, key.4);
                self.memo.insert(key.clone(), moves);
            }
            let moves = &self.memo[&key];
            let offset = self.offsets[t];
            let bit = if spec.has_acceptance() {
                mark += 1;
                1u64 << (mark - 1)
            } else {
                0
            };
            partial = partial
                .into_iter()
                .flat_map(|(g, r, s, m)| {
                    moves.iter().filter_map(move |mv| {
                        let mut g = g.clone();
                        g.extend(mv.guard.iter().map(|&(c, cmp, bound)| ClockConstraint {
                            clock: ClockId(offset + u32::from(c)),
                            cmp,
                            bound,
                        }));
                        let g = simplify(g)?;
                        let mut r = r.clone();
                        r.extend(mv.resets.iter().map(|&c| ClockId(offset + u32::from(c))));
                        let mut s = s.clone();
                        s.push(mv.target.clone());
                        Some((g, r, s, if mv.accepting { m | bit } else { m }))
                    })
                })
                .collect();
        }
        partial
            .into_iter()
            .map(|(g, mut r, s, m)| {
                // Root testers share their clock, and reset it together.
                r.sort_unstable();
                r.dedup();
                Ok((g, r, self.intern((true, s))?, m))
            })
            .collect()
    }

    fn finish(self, program: &Program) -> Tba {
        let used: BTreeSet<ClockId> = self
            .edges
            .iter()
            .flat_map(|(_, (g, ..), _)| g.iter().map(|c| c.clock))
            .collect();
        let mut tba = Tba::new(program.atoms.iter().cloned());
        let rename: HashMap<ClockId, ClockId> = used
            .iter()
            .map(|&c| (c, tba.add_clock(self.clock_name(c))))
            .collect();
        for (started, states) in &self.keys {
            let text: Vec<String> = states.iter().map(State::describe).collect();
            tba.add_location(if *started {
                format!("[{}]", text.join(" | "))
            } else {
                "start".to_string()
            });
        }
        tba.add_initial(LocId(0));
        let n_sets = self.specs.iter().filter(|s| s.has_acceptance()).count();
        let mut sets = vec![BTreeSet::new(); n_sets];
        for (source, (guard, resets, target, marks), letter) in self.edges {
            let guard = guard
                .into_iter()
                .map(|c| ClockConstraint {
                    clock: rename[&c.clock],
                    ..c
                })
                .collect();
            let resets = resets
                .iter()
                .filter_map(|c| rename.get(c).copied())
                .collect();
            let e = tba.add_edge(Edge {
                source: loc(source),
                guard,
                resets,
                letter,
                target: loc(target),
            });
            for (i, set) in sets.iter_mut().enumerate() {
                if marks & (1 << i) != 0 {
                    set.insert(e);
                }
            }
        }
        sets.into_iter()
            .for_each(|s| tba.add_acceptance(AcceptanceSet::Edges(s)));
        tba
    }

    fn clock_name(&self, c: ClockId) -> String {
        self.clock_names[c.index()].clone()
    }
}

fn loc(i: usize) -> LocId {
    LocId(u32::try_from(i).unwrap_or(u32::MAX))
}

/// The tightest lower and upper bound per clock, or `None` when unsatisfiable.
fn simplify(mut guard: Vec<ClockConstraint>) -> Option<Vec<ClockConstraint>> {
    // Sorted by clock, then Lt < Le < Ge < Gt, then bound.
    guard.sort();
    let mut out: Vec<ClockConstraint> = Vec::with_capacity(guard.len());
    for chunk in guard.chunk_by(|a, b| a.clock == b.clock) {
        let upper = chunk
            .iter()
            .filter(|c| matches!(c.cmp, Cmp::Lt | Cmp::Le))
            .min_by(|a, b| {
                a.bound
                    .cmp(&b.bound)
                    .then((a.cmp == Cmp::Le).cmp(&(b.cmp == Cmp::Le)))
            });
        let lower = chunk
            .iter()
            .filter(|c| matches!(c.cmp, Cmp::Gt | Cmp::Ge))
            .max_by(|a, b| {
                a.bound
                    .cmp(&b.bound)
                    .then((a.cmp == Cmp::Gt).cmp(&(b.cmp == Cmp::Gt)))
            });
        if let (Some(l), Some(h)) = (lower, upper) {
            if l.bound > h.bound || (l.bound == h.bound && (l.cmp == Cmp::Gt || h.cmp == Cmp::Lt)) {
                return None;
            }
        }
        out.extend(lower.into_iter().chain(upper).copied());
    }
    Some(out)
}

/// The letters (valuations over `n` atoms) merged into cubes `(fixed atoms, their values)`.
fn cubes(letters: &[u64], n: usize) -> Vec<(u64, u64)> {
    let all = if n >= 64 { u64::MAX } else { (1u64 << n) - 1 };
    let mut cur: BTreeSet<(u64, u64)> = letters.iter().map(|&l| (all, l)).collect();
    loop {
        let mut merged = false;
        let items: Vec<_> = cur.iter().copied().collect();
        'outer: for &(m, v) in &items {
            for i in 0..n {
                let bit = 1u64 << i;
                if m & bit != 0 && cur.contains(&(m, v ^ bit)) {
                    cur.remove(&(m, v));
                    cur.remove(&(m, v ^ bit));
                    cur.insert((m & !bit, v & !bit));
                    merged = true;
                    break 'outer;
                }
            }
        }
        if !merged {
            return cur.into_iter().collect();
        }
    }
}
