"""Planning (Problem 5.1) and scenario runs, compared with ``marmot run``."""

import json
import tomllib

import pytest

import marmot

PLAN = "scenarios/thesis/ex5.1-timed-plan.toml"
WORDS = "scenarios/thesis/ex5.1-collective-words.toml"


def problem(root) -> dict:
    with open(root / PLAN, "rb") as f:
        return tomllib.load(f)


def test_example_5_1_plan_equals_the_command_line(cli, root):
    summary = marmot.plan(problem(root))
    shown = cli("run", PLAN, "--format", "json")
    assert shown.returncode == 0, shown.stderr
    expected = json.loads(shown.stdout)
    assert summary["status"] == "satisfiable"
    # The example's runs: prefix 2, cycle 5 (the scenario file's comment, Example 5.1).
    assert (summary["prefix_duration"], summary["cycle_duration"]) == ("2", "5")
    for key in ["makespan", "runs", "words", "team_word", "cost"]:
        assert summary[key] == expected[key], key
    assert summary["stats"]["search_states_expanded"] == expected["stats"]["search_states_expanded"]


def test_kind_may_be_left_out_but_not_mistaken(root):
    p = problem(root)
    del p["kind"]
    assert marmot.plan(p)["kind"] == "timed-plan"
    with pytest.raises(marmot.MarmotError, match="run\\(\\) takes every kind"):
        marmot.plan({**p, "kind": "monitor"})


def test_run_of_a_file_writes_what_marmot_run_writes(cli, root, tmp_path):
    summary = marmot.run(root / WORDS, out=tmp_path / "py")
    assert summary["kind"] == "monitor"
    assert json.loads((tmp_path / "py" / "summary.json").read_text()) == summary
    shown = cli("run", WORDS, "--out", str(tmp_path / "cli"), "--format", "json")
    expected = json.loads(shown.stdout)
    files = lambda d: sorted(p.relative_to(d).as_posix() for p in d.rglob("*"))
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    volatile = {"wall_time_s", "inputs"}
    assert {k: v for k, v in summary.items() if k not in volatile} == {
        k: v for k, v in expected.items() if k not in volatile
    }
    assert summary["inputs"][0]["sha256"] == expected["inputs"][0]["sha256"]


def test_a_table_runs_like_its_file(root):
    with open(root / WORDS, "rb") as f:
        table = tomllib.load(f)
    from_file, from_table = marmot.run(str(root / WORDS)), marmot.run(table)
    assert from_table["checks"] == from_file["checks"]
    assert from_table["passed"] == from_file["passed"]


def test_scenario_errors_are_located(root, tmp_path):
    with pytest.raises(marmot.MarmotError, match="cannot read"):
        marmot.run(tmp_path / "missing.toml")
    with pytest.raises(marmot.MarmotError, match="unknown scenario kind `juggling`"):
        marmot.run({"kind": "juggling"})
    p = problem(root)
    p["agents"][0]["formula"] = "G F[0,10 green"
    # Located by the entry's key path, not a line of the TOML the dict becomes.
    with pytest.raises(marmot.MarmotError, match=r"^<scenario table> at `agents\[0\]\.formula`: "):
        marmot.plan(p)
    p = problem(root)
    p["agents"][1]["transitions"][0]["weight"] = -1.0
    with pytest.raises(marmot.MarmotError, match=r"^<scenario table> at `agents\[1\]\.transitions\[0\]"):
        marmot.plan(p)
    with pytest.raises(marmot.MarmotError, match="a scenario is a table"):
        marmot.run([1, 2])


def test_run_options_are_the_command_line_options(cli, root):
    strict = marmot.run(root / WORDS, semantics="strict")
    shown = cli("run", WORDS, "--semantics", "strict", "--format", "json")
    assert shown.returncode == 0, shown.stderr
    expected = json.loads(shown.stdout)
    assert strict["semantics"] == ["strict"]
    assert strict["checks"] == expected["checks"]
    assert strict["checks"] != marmot.run(root / WORDS)["checks"]
    # The state limit refuses as --max-states does, with the same message.
    shown = cli("run", PLAN, "--max-states", "3")
    assert shown.returncode == 2
    message = shown.stderr.removeprefix("error: ").strip()
    with pytest.raises(marmot.MarmotError) as refused:
        marmot.run(root / PLAN, max_states=3)
    assert str(refused.value).endswith(message.split(": ", 1)[1])
    with pytest.raises(marmot.MarmotError, match="exceeds 3 states"):
        marmot.plan(problem(root), max_states=3)
    assert marmot.plan(problem(root), max_states=10_000, max_memory=64)["status"] == "satisfiable"
    with pytest.raises(marmot.MarmotError, match="does not apply to kind `formation`"):
        marmot.run(root / "scenarios/thesis/ch3-formation.toml", semantics="strict")
    with pytest.raises(marmot.MarmotError, match="semantics"):
        marmot.run(root / WORDS, semantics="pointwise")


SECTION_4_4 = "scenarios/thesis/ch4-tube-nmpc.toml"


def without_clock(summary: dict) -> dict:
    """``summary`` without what the clock measures (wall and solve times) and
    the input's path (relative on the command line, absolute here)."""
    s = {k: v for k, v in summary.items() if k not in {"wall_time_s", "inputs"}}
    s["solver"] = {k: v for k, v in s["solver"].items() if not k.endswith("_ms")}
    s["simulation"] = {k: v for k, v in s["simulation"].items() if k != "wall_time_s"}
    return s


def test_section_4_4_numbers_equal_the_command_line(cli, root, tmp_path):
    shown = cli("run", SECTION_4_4, "--out", str(tmp_path))
    assert shown.returncode == 0, shown.stderr
    expected = json.loads((tmp_path / "summary.json").read_text())
    summary = marmot.run(root / SECTION_4_4)
    assert without_clock(summary) == without_clock(expected)
    # The thesis's printed constants (Section 4.4): tube radius 0.3 and
    # U tightened to [-1.075, 1.075]^2, three agents, 100 solves each (10 s of h = 0.1 s).
    assert summary["passed"] and len(summary["agents"]) == 3
    for agent in summary["agents"]:
        assert agent["tube_radius"] == pytest.approx(0.3)
        assert agent["tightened_input"]["upper"] == pytest.approx([1.075, 1.075])
        assert agent["solves"] == 100
