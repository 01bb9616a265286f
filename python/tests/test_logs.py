"""Logs in: a run's own CSV trace and its ``run.mcap`` topic read by
``marmot.read_log`` and ``marmot.word_from_log`` as ``marmot check --log``
reads them."""

import json
from fractions import Fraction

import numpy as np
import pytest

import marmot

SCENARIO = "scenarios/thesis/ch4-tube-nmpc.toml"
PREDICATES = {"left": "x1 < -1", "tube": "e1^2 + e2^2 < 0.09"}
FORMULAS = ["F[0,3] !left", "G tube", "G (left -> F[0,4] !left)"]


@pytest.fixture(scope="module")
def out(root, tmp_path_factory):
    out = tmp_path_factory.mktemp("logs")
    marmot.run(str(root / SCENARIO), str(out))
    return out


def test_the_trace_and_its_topic_are_the_same_samples(out):
    csv = marmot.read_log(out / "traces" / "agent-1.csv")
    topic = marmot.read_log(out / "run.mcap", topic="/traces/agent-1")
    assert len(csv["t"]) == len(topic["log_time"]) == 1001
    assert np.allclose(topic["log_time"], csv["t"], rtol=0, atol=1e-9)
    for column in ["x1", "x2", "e1", "e2"]:
        assert np.array_equal(topic[column], csv[column]), column


@pytest.mark.parametrize("formula", FORMULAS)
def test_the_words_and_verdicts_are_the_command_lines(cli, out, formula):
    props = [a for name, p in PREDICATES.items() for a in ("--prop", f"{name}={p}")]
    for path, topic in [(out / "traces" / "agent-1.csv", None), (out / "run.mcap", "/traces/agent-1")]:
        word = marmot.word_from_log(path, PREDICATES, topic=topic)
        args = ["--topic", topic] if topic else []
        shown = cli("check", "-f", formula, "--log", str(path), *args, *props, "--format", "json")
        assert shown.returncode in (0, 1, 3), shown.stderr
        assert marmot.check(formula, word) == json.loads(shown.stdout)["verdict"], path


def test_the_csv_and_mcap_words_are_one_word(out):
    """The same letters; the times to a nanosecond, as the CSV's `t` is the
    float k h (0.030000000000000006) and the MCAP's log time its nanoseconds."""
    csv = marmot.word_from_log(out / "traces" / "agent-1.csv", PREDICATES)
    topic = marmot.word_from_log(out / "run.mcap", PREDICATES, topic="/traces/agent-1")
    assert [l.get("props", []) for l in csv["prefix"]] == [l.get("props", []) for l in topic["prefix"]]
    times = lambda w: np.array([float(Fraction(l["time"])) for l in w["prefix"]])
    np.testing.assert_allclose(times(csv), times(topic), rtol=0, atol=1e-9)
    assert any("tube" in letter.get("props", []) for letter in csv["prefix"])


def test_a_log_read_wrongly_is_refused_with_the_command_lines_message(out):
    with pytest.raises(marmot.MarmotError, match="an MCAP log needs --topic"):
        marmot.read_log(out / "run.mcap")
    with pytest.raises(marmot.MarmotError, match="--topic is for MCAP logs"):
        marmot.read_log(out / "traces" / "agent-1.csv", topic="/x")
    with pytest.raises(marmot.MarmotError, match="/nope"):
        marmot.read_log(out / "run.mcap", topic="/nope")
    with pytest.raises(marmot.MarmotError, match="predicates"):
        marmot.word_from_log(out / "traces" / "agent-1.csv", {"p": "nope < 1"})
