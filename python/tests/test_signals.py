"""Words from NumPy signals with predicates: the word and the verdict of
``marmot check --log FILE.csv --prop NAME=PREDICATE`` on the same numbers."""

import json

import numpy as np
import pytest

import marmot

# A robot approaching a goal and leaving it: dist falls below 0.3 for a while.
T = np.arange(0, 60) * 0.1
DIST = np.abs(3 - T) + 0.05 * np.sin(7 * T)
SPEED = np.cos(T)
PREDICATES = {"near_goal": "dist < 0.3", "fast": "speed >= 0.5 && dist > 1"}
FORMULAS = ["F[0,4] near_goal", "F[0,2] near_goal", "G (fast -> F[0,3] near_goal)", "G !near_goal"]


def write_csv(path, columns: dict) -> None:
    """The columns as CSV, numbers in Python's shortest round-trip form."""
    names = list(columns)
    lines = [",".join(names)] + [",".join(repr(float(v)) for v in row) for row in zip(*columns.values())]
    path.write_text("\n".join(lines) + "\n")


def cli_check(cli, tmp_path, formula, semantics="weak"):
    log = tmp_path / "log.csv"
    write_csv(log, {"t": T, "dist": DIST, "speed": SPEED})
    props = [a for name, p in PREDICATES.items() for a in ("--prop", f"{name}={p}")]
    shown = cli("check", "-f", formula, "--log", str(log), *props, "--semantics", semantics, "--format", "json")
    assert shown.returncode in (0, 1, 3), shown.stderr
    return json.loads(shown.stdout)


@pytest.mark.parametrize("formula", FORMULAS)
@pytest.mark.parametrize("semantics", ["weak", "strict"])
def test_verdict_and_word_equal_check_log(cli, tmp_path, formula, semantics):
    expected = cli_check(cli, tmp_path, formula, semantics)
    signals = {"t": T, "dist": DIST, "speed": SPEED}
    verdict = marmot.check(formula, semantics=semantics, signals=signals, predicates=PREDICATES)
    assert verdict == expected["verdict"]
    assert marmot.word_from_signals(signals, PREDICATES) == expected["word"]


def test_the_word_holds_near_goal_exactly_where_dist_is_small():
    word = marmot.word_from_signals({"t": T, "dist": DIST}, {"near_goal": "dist < 0.3"})
    letters = word["prefix"]
    assert len(letters) == len(T) and "cycle" not in word or not word.get("cycle")
    near = [("near_goal" in letter.get("props", [])) for letter in letters]
    assert near == list(DIST < 0.3) and any(near) and not all(near)
    assert letters[3]["time"] == "0.30000000000000004"  # 3 * 0.1 in binary, read exactly


def test_signals_may_be_lists_and_ints():
    verdict = marmot.check("F near", signals={"t": [0, 1, 2], "d": [5, 3, 1]}, predicates={"near": "d < 2"})
    assert verdict == "satisfied"


def test_bad_signals_say_what_is_wrong():
    with pytest.raises(marmot.MarmotError, match=r"`dist` has 2 samples, `t` has 3"):
        marmot.word_from_signals({"t": [0, 1, 2], "dist": [1, 2]})
    with pytest.raises(marmot.MarmotError, match=r"<signals>:4:1: time 1 does not increase"):
        marmot.word_from_signals({"t": [0, 2, 1]})
    with pytest.raises(marmot.MarmotError, match=r"predicates: `near=dst < 1`, column 6"):
        marmot.word_from_signals({"t": [0], "dist": [1]}, {"near": "dst < 1"})
    with pytest.raises(marmot.MarmotError, match=r"`dist` has shape \(1, 2\)"):
        marmot.word_from_signals({"t": [0], "dist": [[1, 2]]})
    with pytest.raises(marmot.MarmotError, match=r"more than 2; raise the limit with max_samples"):
        marmot.word_from_signals({"t": [0, 1, 2]}, max_samples=2)
    with pytest.raises(marmot.MarmotError, match=r"give one of a word, signals"):
        marmot.check("F a", [{"time": 0}], signals={"t": [0]})
