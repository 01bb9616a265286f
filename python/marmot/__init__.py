"""Marmot from Python: MITL formulas, monitors, automata, timed plans and
every scenario kind of the ``marmot`` command, through the same Rust library.

Errors are :class:`MarmotError` (a :class:`ValueError`) carrying the message
``marmot`` prints after ``error:``. See docs/python.md.
"""

from ._marmot import (
    Automaton,
    Constraint,
    Edge,
    Formula,
    Location,
    MarmotError,
    Monitor,
    Nmpc,
    check,
    check_batch,
    plan,
    read_log,
    read_word,
    run,
    run_agents,
    run_traces,
    translate,
    word_from_log,
    word_from_signals,
)

__all__ = [
    "Automaton",
    "Constraint",
    "Edge",
    "Formula",
    "Location",
    "MarmotError",
    "Monitor",
    "Nmpc",
    "check",
    "check_batch",
    "plan",
    "read_log",
    "read_word",
    "run",
    "run_agents",
    "run_traces",
    "translate",
    "word_from_log",
    "word_from_signals",
]
