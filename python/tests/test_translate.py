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


@pytest.mark.parametrize("formula", ["G F[1,3] green", "F green U red", "G (red -> G[0,2] !red)"])
@pytest.mark.parametrize("semantics", ["weak", "strict"])
def test_objects_are_the_command_lines_json(cli, formula, semantics):
    shown = cli("translate", "-f", formula, "--to", "json", "--semantics", semantics)
    assert shown.returncode == 0, shown.stderr
    expected = json.loads(shown.stdout)
    a = marmot.translate(formula, semantics)
    assert a.atoms == expected["atoms"] and a.clocks == expected["clocks"]
    constraint = lambda c: {"clock": c.clock, "op": c.op, "bound": c.bound}
    assert [
        {"id": l.id, "name": l.name, "initial": l.initial, "invariant": [constraint(c) for c in l.invariant]}
        for l in a.locations
    ] == expected["locations"]
    assert [
        {"source": e.source, "target": e.target, "letter": {"present": e.present, "absent": e.absent},
         "guard": [constraint(c) for c in e.guard], "resets": e.resets}
        for e in a.edges
    ] == expected["edges"]
    assert a.acceptance == [(s["kind"], s["members"]) for s in expected["acceptance"]]
    assert a.initial == [l["id"] for l in expected["locations"] if l["initial"]]


def test_objects_are_consistent():
    a = marmot.translate("G F[1,3] green")
    ids = {l.id for l in a.locations}
    assert [l.id for l in a.locations] == list(range(len(ids))) and a.initial and set(a.initial) <= ids
    for e in a.edges:
        assert {e.source, e.target} <= ids
        assert not set(e.present) & set(e.absent) and set(e.present) | set(e.absent) <= set(a.atoms)
        assert {c.clock for c in e.guard} | set(e.resets) <= set(a.clocks)
        assert all(c.op in {"<", "<=", ">", ">=", "=="} for c in e.guard)
    guarded = next(e for e in a.edges if e.guard)
    assert str(guarded.guard[0]) == f"{guarded.guard[0].clock} {guarded.guard[0].op} {guarded.guard[0].bound}"
    assert repr(guarded).startswith(f"Edge({guarded.source} -> {guarded.target}")


def test_an_automaton_read_back_is_the_same_automaton(cli, tmp_path):
    shown = cli("translate", "-f", FORMULA, "--to", "json", "--semantics", "strict")
    assert shown.returncode == 0, shown.stderr
    for given in [json.loads(shown.stdout), shown.stdout]:
        a = marmot.Automaton.from_json(given)
        assert a.json() == json.loads(shown.stdout)
        tck = cli("translate", "-f", FORMULA, "--to", "tck", "--semantics", "strict")
        assert a.tchecker() == tck.stdout
    broken = json.loads(shown.stdout)
    broken["edges"][0]["target"] = 10_000
    with pytest.raises(marmot.MarmotError, match=r"edges\[0\]\.target: 10000 is not a location"):
        marmot.Automaton.from_json(broken)
