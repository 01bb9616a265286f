"""Type stubs of the ``marmot`` package (the extension module ``marmot._marmot``)."""

from collections.abc import Iterable, Mapping, Sequence
from os import PathLike
from typing import Any, Literal, TypedDict

import numpy

Verdict = Literal["satisfied", "violated", "inconclusive"]
Semantics = Literal["weak", "strict"]
#: A timed word in the JSON word format of ``marmot check --word``:
#: ``{"prefix": [{"props": ["a"], "time": 0}, ...], "cycle": [...], "period": 3}``
#: (``cycle`` and ``period`` absent for a finite word), or a bare list of
#: letters for a finite word. Times are numbers or exact strings like ``"5/2"``.
Word = dict[str, Any] | list[dict[str, Any]]

class MarmotError(ValueError):
    """Bad input; the message is the one ``marmot`` prints after ``error:``."""

class Formula:
    """An MITL formula (Section 2.6 of the thesis)."""

    def __init__(self, text: str) -> None:
        """Parses ``text``; raises :class:`MarmotError` with a caret under the problem."""
    def __str__(self) -> str:
        """The canonical text (``marmot formula``)."""
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def nnf(self, max_nodes: int = 1_000_000) -> Formula:
        """The negation normal form, negations on atoms only; more than
        ``max_nodes`` nodes is an error (``--max-nnf-nodes``)."""
    def size(self) -> int:
        """The number of nodes of the syntax tree."""
    def depth(self) -> int:
        """The nesting depth of the syntax tree."""
    def atoms(self) -> list[str]:
        """The atomic propositions, sorted."""

class Monitor:
    """A formula's monitor under one semantics, built once for many words."""

    def __init__(self, formula: Formula | str, semantics: Semantics = "weak") -> None: ...
    @property
    def semantics(self) -> Semantics: ...
    def check(self, word: Word) -> Verdict:
        """The verdict on one word."""
    def check_batch(self, words: Iterable[Word], max_words: int = 1_000_000) -> list[Verdict]:
        """The verdicts on every word; more than ``max_words`` words is an error."""

class Automaton:
    """The timed Büchi automaton of a formula (Def. 2.15)."""

    @staticmethod
    def from_json(json: dict[str, Any] | str) -> Automaton:
        """An automaton read back from ``json()``'s dict or its JSON text."""
    def dot(self) -> str:
        """Graphviz DOT text (``marmot translate --to dot``)."""
    def tchecker(self, name: str = "mitl") -> str:
        """TChecker input (``marmot translate --to tck``)."""
    def json(self) -> dict[str, Any]:
        """The automaton as ``marmot translate --to json`` prints it."""
    def stats(self) -> dict[str, Any]:
        """Counts: locations, edges, clocks, largest_constant, acceptance_sets."""
    @property
    def atoms(self) -> list[str]:
        """The atomic propositions the letters speak of, sorted."""
    @property
    def clocks(self) -> list[str]:
        """The clocks, by name."""
    @property
    def locations(self) -> list[Location]:
        """The locations; ``locations[i].id == i``."""
    @property
    def initial(self) -> list[int]:
        """The ids of the initial locations."""
    @property
    def edges(self) -> list[Edge]:
        """The edges, in order; an edge's position is its id in ``acceptance``."""
    @property
    def acceptance(self) -> list[tuple[str, list[int]]]:
        """The generalized Büchi acceptance (Def. 2.15): per set its kind
        (``"edges"`` or ``"locations"``) and its members' ids; a run is
        accepting when it meets every set infinitely often."""

class Constraint:
    """A clock constraint ``clock op bound`` (``str()`` gives that text)."""

    clock: str
    op: str
    #: An exact rational as text, e.g. ``"5/2"``.
    bound: str

class Location:
    """A location of an :class:`Automaton`."""

    id: int
    #: What the location remembers of the formula.
    name: str
    initial: bool
    invariant: list[Constraint]

class Edge:
    """An edge, taken on a letter holding every ``present`` and no ``absent``
    proposition when every ``guard`` constraint holds; resets ``resets``."""

    source: int
    target: int
    present: list[str]
    absent: list[str]
    guard: list[Constraint]
    resets: list[str]

#: Sampled signals: name to a 1-D array (or sequence) of numbers, all of one
#: length, among them the time (default ``"t"``, seconds, strictly increasing).
Signals = Mapping[str, numpy.ndarray | Sequence[float]]

ArrayLike = numpy.ndarray | Sequence[float] | float

class Neighbour(TypedDict, total=False):
    """A neighbour of one :meth:`Nmpc.solve`: its predicted positions and the
    distances kept from it."""

    positions: ArrayLike
    min_distance: float | None
    max_distance: float | None

class Nmpc:
    """The NMPC solver of one DFHOCP (4.17), built once; every solve runs in
    Rust (``control``'s engine, the settings of the tube-nmpc kind)."""

    def __init__(
        self,
        model: Sequence[str],
        *,
        horizon: int,
        dt: float,
        Q: ArrayLike | Sequence[Sequence[float]],
        R: ArrayLike | Sequence[Sequence[float]],
        u_min: ArrayLike,
        u_max: ArrayLike,
        P: ArrayLike | Sequence[Sequence[float]] | None = None,
        x_min: ArrayLike | None = None,
        x_max: ArrayLike | None = None,
        target: ArrayLike | None = None,
        input_reference: ArrayLike | None = None,
        params: Mapping[str, float] | None = None,
        substeps: int = 1,
        integral: bool = True,
        terminal_scaling: float | None = None,
        position: Sequence[int] | None = None,
        neighbours: int = 0,
        solver: Mapping[str, float] | None = None,
    ) -> None:
        """The DFHOCP of ``ẋ = f(x, u)``, ``model`` one expression per state over
        ``x1…``, ``u1…``, ``t`` and ``params`` (the syntax of a tube-nmpc
        scenario's ``[model] f``; the inputs ``u1…`` are as many as ``u_min``
        has bounds), built as the tube-nmpc kind builds an agent's:
        horizon ``N`` steps of ``dt`` (RK4, ``substeps`` per step), stage cost
        centred on ``target`` (default 0) and ``input_reference`` (default the
        equilibrium input at the target), weights a number (times I), a
        diagonal or a matrix, ``Q`` and ``R`` times ``dt`` when ``integral``
        (``weights.integral``), ``P`` default ``Q``, quasi-infinite terminal
        ingredients with ``terminal_scaling``. ``position`` lists the state
        components (0-based) the distances to neighbours measure (default every
        state), ``neighbours`` the most a solve may be given; ``solver`` changes
        settings by name (``tolerance``, ``initial_tolerance``,
        ``constraint_tolerance``, ``max_inner_iterations``,
        ``max_outer_iterations``, ``initial_penalty``, ``penalty_growth``).
        Raises :class:`MarmotError` naming the argument."""
    @property
    def dims(self) -> tuple[int, int, int]:
        """``(n, m, N)``: states, inputs, horizon steps."""
    def solve(
        self,
        x0: ArrayLike,
        warm_start: ArrayLike | None = None,
        t0: float = 0.0,
        *,
        neighbours: Sequence[Neighbour] | None = None,
    ) -> dict[str, Any]:
        """Solves from ``x0`` at ``t0``, cold (from the input reference) or from
        the N x m inputs ``warm_start``, keeping the distances (4.16) to each of
        ``neighbours`` at the instants k = 1..K its ``positions`` ((K+1) x p,
        1 <= K <= N) cover: ``min_distance`` (collision) and ``max_distance``
        (connectivity), either may be None. Returns ``inputs`` (N x m), ``states`` ((N+1) x
        n, predicted), ``status`` (``"converged"``, ``"max_iterations"``,
        ``"infeasible"``, ``"not_finite"``), ``iterations`` (inner),
        ``outer_iterations``, ``solve_time`` (s), ``cost`` (4.17a), ``violation``."""
    def cost(self, x0: ArrayLike, inputs: ArrayLike, t0: float = 0.0) -> float:
        """The cost (4.17a) of the N x m ``inputs`` from ``x0``, no constraint term."""

def check(
    formula: Formula | str,
    word: Word | None = None,
    semantics: Semantics = "weak",
    *,
    signals: Signals | None = None,
    predicates: Mapping[str, str] | None = None,
    time: str = "t",
    max_samples: int = 1_000_000,
    wts: dict[str, Any] | None = None,
    run: str | None = None,
) -> Verdict:
    """The verdict of ``formula`` under ``semantics`` on one of: ``word``; the
    word of ``signals`` under ``predicates`` (see :func:`word_from_signals`;
    ``marmot check --log``); the run ``run`` (a name in the WTS's ``runs``,
    or an inline run such as ``"s0 (s1 s2)"``) of ``wts``, a weighted
    transition system in the file format of ``marmot check --wts`` as a dict
    (``--wts FILE --run RUN``)."""

def word_from_signals(
    signals: Signals,
    predicates: Mapping[str, str] | None = None,
    time: str = "t",
    max_samples: int = 1_000_000,
) -> dict[str, Any]:
    """The timed word of ``signals`` under ``predicates`` (proposition name to a
    predicate over the signals' names, e.g. ``{"near_goal": "dist < 0.3"}``):
    one letter per sample, holding the propositions true there, as ``marmot
    check --log FILE.csv --prop near_goal='dist < 0.3'`` reads the same numbers
    in a CSV file (the signals are written as Marmot's CSV and read by its log
    reader). In the JSON word format, times as exact strings. Errors are located
    in that CSV text, ``<signals>:LINE:COL``, line k + 2 being sample k."""

def word_from_log(
    path: str | PathLike[str],
    predicates: Mapping[str, str] | None = None,
    *,
    topic: str | None = None,
    time: str | None = None,
    max_samples: int = 1_000_000,
) -> dict[str, Any]:
    """The timed word of the log file ``path`` under ``predicates``, as ``marmot
    check --log PATH --prop NAME=PREDICATE`` reads it: a CSV file timed by its
    column ``time`` (default ``t``), or the topic ``topic`` of an MCAP file
    (JSON, protobuf or ROS 2 CDR messages) timed by its log times. In the JSON
    word format, times as exact strings."""

def read_log(
    path: str | PathLike[str],
    *,
    topic: str | None = None,
    time: str | None = None,
    max_samples: int = 1_000_000,
) -> dict[str, numpy.ndarray]:
    """The log file ``path``, read as ``word_from_log`` reads it: column name to
    its samples, with ``log_time`` (seconds) for an MCAP topic."""

def check_batch(
    formula: Formula | str,
    words: Iterable[Word],
    semantics: Semantics = "weak",
    max_words: int = 1_000_000,
) -> list[Verdict]:
    """The verdicts of ``formula`` on every word; the formula is parsed once."""

def translate(formula: Formula | str, semantics: Semantics = "weak") -> Automaton:
    """The automaton of ``formula`` under ``semantics``."""

def plan(
    problem: dict[str, Any],
    *,
    semantics: Semantics | None = None,
    max_states: int | None = None,
    max_memory: int | None = None,
) -> dict[str, Any]:
    """Plans a timed-plan problem given as the scenario file's fields (``kind``
    may be left out); returns ``summary.json`` (runs, words, makespan, stats).
    ``semantics``, ``max_states`` and ``max_memory`` (MiB) are ``marmot run``'s
    options of those names."""

def run(
    scenario: str | PathLike[str] | dict[str, Any],
    out: str | PathLike[str] | None = None,
    *,
    semantics: Semantics | None = None,
    max_states: int | None = None,
    max_memory: int | None = None,
) -> dict[str, Any]:
    """Runs a scenario of any kind (a file, or a dict of its fields) as
    ``marmot run`` does; with ``out``, writes its files there; ``semantics``,
    ``max_states`` and ``max_memory`` (MiB) are ``marmot run``'s options of
    those names, refused by the kinds that do not read them. Returns
    ``summary.json``."""

def run_traces(
    scenario: str | PathLike[str] | dict[str, Any],
    out: str | PathLike[str] | None = None,
    *,
    semantics: Semantics | None = None,
    max_states: int | None = None,
    max_memory: int | None = None,
) -> tuple[dict[str, Any], dict[str, dict[str, numpy.ndarray]]]:
    """Runs a scenario as :func:`run` does; returns ``(summary, traces)``, each
    trace (a CSV file of ``--out`` timed by its ``t`` column, keyed by its path
    without ``.csv``) a dict of column name to a ``float64`` array. Needs NumPy."""

def run_agents(
    scenario: str | PathLike[str] | dict[str, Any],
    out: str | PathLike[str] | None = None,
    *,
    semantics: Semantics | None = None,
    max_states: int | None = None,
    max_memory: int | None = None,
) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """Runs a scenario as :func:`run` does; returns ``(summary, agents)``: per
    robot or agent of the CSV traces (keyed by its name) ``t`` (1-D),
    ``states``, ``inputs``, ``errors`` and the kind's own groups
    (``nominal_states``, ``nominal_inputs``, ``disturbances``, ``bounds``,
    ``tube_states``), each a ``float64`` array of one row per sample, and
    ``columns``: each group's CSV column names (``"a-b"`` for an error
    computed as column a minus column b). Kinds that simulate nothing have
    no agents. Needs NumPy."""

def read_word(word: Word) -> dict[str, Any]:
    """``word`` validated and in the JSON word format, times as exact strings."""
