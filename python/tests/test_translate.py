"""Translation (Def. 2.15): the texts of ``marmot translate`` and consistent counts."""

import json

import pytest

import marmot

FORMULA = "G (red -> F[0,2] green)"


def test_the_texts_are_those_of_the_command_line(cli):
    automaton = marmot.translate(FORMULA, "strict")
    for to, text in [("tck", automaton.tchecker()), ("dot", automaton.dot())]:
        shown = cli("translate", "--formula", FORMULA, "--semantics", "strict", "--to", to)
        assert shown.returncode == 0
        assert shown.stdout == text
    shown = cli("translate", "--formula", FORMULA, "--semantics", "strict", "--to", "json", "--format", "json")
    summary = json.loads(shown.stdout)
    assert summary["automaton"] == automaton.json()
    assert summary["stats"] == automaton.stats()


def test_the_counts_count_the_automaton():
    automaton = marmot.translate(marmot.Formula(FORMULA))
    data, stats = automaton.json(), automaton.stats()
    assert stats["locations"] == len(data["locations"]) > 0
    assert stats["edges"] == len(data["edges"]) > 0
    assert stats["clocks"] == len(data["clocks"])
    assert stats["acceptance_sets"] == len(data["acceptance"])
    assert automaton.dot().startswith("digraph")
    assert "system:team" in automaton.tchecker("team")


def test_a_bad_formula_is_refused():
    with pytest.raises(marmot.MarmotError, match="formula"):
        marmot.translate("G (red ->")
