"""Formulas: printing, NNF, size, and parse errors worded as by ``marmot formula``."""

import pytest

import marmot


def test_prints_canonically_and_normalises():
    f = marmot.Formula("G (red -> G[0,2] !red)")
    assert marmot.Formula(str(f)) == f
    assert f.atoms() == ["red"]
    # not (F[0,2] p) is G[0,2] not p (Section 2.6's dualities).
    assert marmot.Formula("!(F[0,2] p)").nnf() == marmot.Formula("G[0,2] !p")
    # G, ->, G, !, red, red: six nodes.
    assert f.size() == 6
    assert "Formula(" in repr(f)


def test_a_formula_is_hashable_by_value():
    assert len({marmot.Formula("F a"), marmot.Formula("F a"), marmot.Formula("G a")}) == 2


def test_a_parse_error_is_the_command_line_message(cli):
    text = "G (red -> G[0,2 !red)"
    with pytest.raises(marmot.MarmotError) as caught:
        marmot.Formula(text)
    shown = cli("formula", text)
    assert shown.returncode == 2
    assert shown.stderr.strip() == f"error: {caught.value}"
    assert "^" in str(caught.value)


def test_marmot_error_is_a_value_error():
    with pytest.raises(ValueError):
        marmot.Formula("(")


def test_the_nnf_limit_is_that_of_the_command_line(cli):
    text = "!(F[0,2] p)"
    with pytest.raises(marmot.MarmotError, match="the limit is 2") as caught:
        marmot.Formula(text).nnf(max_nodes=2)
    shown = cli("formula", text, "--nnf", "--max-nnf-nodes", "2")
    assert shown.returncode == 2
    assert shown.stderr.strip() == f"error: {caught.value}"
