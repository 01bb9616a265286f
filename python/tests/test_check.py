"""Monitoring: the verdicts of Example 5.1 (Section 5.2), batches, errors."""

import json
import tomllib

import pytest

import marmot

# Example 5.1's words: agent 2's w2 (red at 2.5, 5, 7.5, ...) and the
# collective word w_G (Defs. 5.2-5.3).
W2 = {"prefix": [{"time": 0}], "cycle": [{"time": 2}, {"props": ["red"], "time": "5/2"}], "period": 2.5}
W_G = {
    "prefix": [
        {"props": ["green"], "time": 0},
        {"time": 1},
        {"time": 2},
        {"props": ["red"], "time": 2.5},
        {"props": ["red"], "time": 3},
        {"time": 4.5},
    ],
    "cycle": [
        {"props": ["green", "red"], "time": 5},
        {"props": ["red"], "time": 6},
        {"time": 7},
        {"props": ["red"], "time": 7.5},
        {"props": ["red"], "time": 8},
        {"time": 9.5},
    ],
    "period": 5,
}
NO_RED_WITHIN_2 = "G (red -> G[0,2] !red)"


@pytest.mark.parametrize(
    ("formula", "word", "weak", "strict"),
    [
        # Reds 2.5 apart: "no other red within 2" holds, but weakly the window
        # [0,2] holds the red position itself (docs/semantics.md).
        (NO_RED_WITHIN_2, W2, "violated", "satisfied"),
        # Reds at 2.5 and again at 5 are within 5.
        ("G (red -> G[0,5] !red)", W2, "violated", "violated"),
        # Red at 2.5 and 3 on w_G: fails in both, as the thesis says.
        (NO_RED_WITHIN_2, W_G, "violated", "violated"),
        # green and red together every 5 time units: the team task holds.
        ("G F[0,5] (green && red)", W_G, "satisfied", "satisfied"),
        # With the upper end open, the next one (exactly 5 later) is missed.
        ("G F[0,5) (green && red)", W_G, "violated", "violated"),
    ],
)
def test_example_5_1_verdicts(formula, word, weak, strict):
    assert marmot.check(formula, word) == weak
    assert marmot.check(formula, word, semantics="weak") == weak
    assert marmot.check(marmot.Formula(formula), word, semantics="strict") == strict


def test_a_finite_word_may_be_inconclusive_and_may_be_a_list():
    letters = [{"props": ["a"], "time": 0}, {"time": 1}]
    assert marmot.check("F[0,5] b", letters) == "inconclusive"
    assert marmot.check("a", letters) == "satisfied"
    assert marmot.check("a", {"prefix": letters}) == "satisfied"


def test_the_batch_agrees_with_single_checks_and_accepts_generators():
    words = [W2, W_G, [{"props": ["red"], "time": 0}]]
    monitor = marmot.Monitor(NO_RED_WITHIN_2, "strict")
    assert monitor.semantics == "strict"
    expected = [marmot.check(NO_RED_WITHIN_2, w, "strict") for w in words]
    assert monitor.check_batch(words) == expected
    assert marmot.check_batch(NO_RED_WITHIN_2, (w for w in words), "strict") == expected
    assert marmot.check_batch(NO_RED_WITHIN_2, []) == []


def test_a_batch_is_bounded():
    endless = iter(lambda: W2, None)
    with pytest.raises(marmot.MarmotError, match="max_words"):
        marmot.check_batch(NO_RED_WITHIN_2, endless, max_words=100)


def test_the_verdicts_are_those_of_marmot_check(cli, root, tmp_path):
    for name, word in [("w2", W2), ("wg", W_G)]:
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(word))
        for semantics in ["weak", "strict"]:
            shown = cli("check", "--formula", NO_RED_WITHIN_2, "--word", str(path),
                        "--semantics", semantics, "--format", "json")
            assert json.loads(shown.stdout)["verdict"] == marmot.check(NO_RED_WITHIN_2, word, semantics)


def test_errors_say_what_is_wrong():
    with pytest.raises(marmot.MarmotError, match="needs a `cycle`"):
        marmot.check("F a", {"prefix": [], "period": 1})
    with pytest.raises(marmot.MarmotError, match="unknown field `letters`"):
        marmot.check("F a", {"letters": []})
    with pytest.raises(marmot.MarmotError, match="unknown semantics `lax`"):
        marmot.check("F a", W2, semantics="lax")
    with pytest.raises(marmot.MarmotError, match=r"^word 1: word: "):
        marmot.check_batch("F a", [W2, {"period": 1}])
    with pytest.raises(marmot.MarmotError, match=r"^formula: 1:"):
        marmot.check("F[0,1", W2)


def test_read_word_gives_exact_times():
    word = marmot.read_word(W2)
    assert word["period"] == "2.5"
    assert word["cycle"][1] == {"props": ["red"], "time": "2.5"}


def test_words_cross_as_json():
    # Tuples are lists, floats and exact strings are times; NaN has no JSON form.
    assert marmot.check("a", ({"props": ("a",), "time": 0.0},)) == "satisfied"
    assert marmot.read_word([{"time": 0}, {"time": 2**40}])["prefix"][1]["time"] == str(2**40)
    with pytest.raises(marmot.MarmotError, match="no JSON form"):
        marmot.check("a", [{"time": float("nan")}])
    with pytest.raises(TypeError):
        marmot.check("a", [{"time": object()}])


EX21 = "examples/ex2.1.toml"


@pytest.mark.parametrize("run", ["r1", "r2", "s0 (s1 s2 s1 s0)"])
@pytest.mark.parametrize("formula", ["G F[0,3] green", "G F[0,2] green", "F[2,3] !green"])
def test_wts_runs_equal_check_wts(cli, root, run, formula):
    with open(root / EX21, "rb") as f:
        wts = tomllib.load(f)
    shown = cli("check", "-f", formula, "--wts", EX21, "--run", run, "--format", "json")
    assert shown.returncode in (0, 1, 3), shown.stderr
    assert marmot.check(formula, wts=wts, run=run) == json.loads(shown.stdout)["verdict"]


def test_wts_errors_name_the_run(root):
    with open(root / EX21, "rb") as f:
        wts = tomllib.load(f)
    with pytest.raises(marmot.MarmotError, match=r"^run `s0 s2`: "):
        marmot.check("F green", wts=wts, run="s0 s2")
    with pytest.raises(marmot.MarmotError, match=r"wts needs a run"):
        marmot.check("F green", wts=wts)
    with pytest.raises(marmot.MarmotError, match=r"^wts: "):
        marmot.check("F green", wts={"initial": ["s9"], "states": {}}, run="s9")
