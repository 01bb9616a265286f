"""Traces as NumPy arrays: the numbers of the CSV files ``marmot run --out`` writes."""

import numpy as np

import marmot

FORMATION = "crates/marmot/templates/formation.toml"


def test_the_arrays_are_the_command_lines_csv(cli, root, tmp_path):
    summary, traces = marmot.run_traces(root / FORMATION)
    assert summary["kind"] == "formation"
    shown = cli("run", FORMATION, "--out", str(tmp_path))
    assert shown.returncode == 0, shown.stderr
    for name in ["agents", "edges"]:
        path = tmp_path / f"{name}.csv"
        header = path.read_text().splitlines()[0].split(",")
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        assert list(traces[name]) == header
        for j, column in enumerate(header):
            array = traces[name][column]
            assert array.dtype == np.float64 and array.flags.writeable
            np.testing.assert_array_equal(array, table[:, j])
    t = traces["agents"]["t"]
    assert t[0] == 0 and np.all(np.diff(t) > 0)


def test_out_is_written_with_traces_too(root, tmp_path):
    summary, traces = marmot.run_traces(root / FORMATION, out=tmp_path)
    assert (tmp_path / "agents.csv").is_file()
    assert summary == marmot.run(root / FORMATION) | {"wall_time_s": summary["wall_time_s"]}
    assert set(traces) == {p.stem for p in tmp_path.glob("*.csv") if p.read_text().startswith("t,")}
