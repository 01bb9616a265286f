"""Traces grouped per robot or agent (``run_agents``): every array is the
CSV column ``marmot run --out`` writes, or the difference of two of them for
computed errors, and every agent of the CSV files is there."""

import pathlib

import numpy as np
import pytest

import marmot

TEMPLATES = "crates/marmot/templates"


def shortened(root: pathlib.Path, tmp_path: pathlib.Path, name: str, old: str, new: str) -> pathlib.Path:
    """The scenario file ``name`` with ``old`` replaced by ``new`` (a shorter run), in tmp_path."""
    text = (root / name).read_text()
    assert old in text, f"{name} has no `{old}`"
    path = tmp_path / pathlib.Path(name).name
    path.write_text(text.replace(old, new))
    return path


def csv_columns(path: pathlib.Path) -> dict[str, np.ndarray]:
    header = path.read_text().splitlines()[0].split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {c: table[:, j] for j, c in enumerate(header)}


# kind: (scenario, (old, new) to shorten it or None, files of agent `a`, the agents' names
# read off the CSV files independently of the package)
CASES = {
    "tube-nmpc": (
        f"{TEMPLATES}/tube-nmpc.toml",
        ("duration = 10.0", "duration = 0.3"),
        lambda a: [f"traces/agent-{a}.csv"],
        lambda out: sorted(p.stem.removeprefix("agent-") for p in (out / "traces").glob("agent-*.csv")),
    ),
    "formation": (
        f"{TEMPLATES}/formation.toml",
        None,
        lambda a: ["agents.csv"],
        lambda out: sorted({c.rsplit("_", 1)[1] for c in csv_columns(out / "agents.csv") if c.startswith("x_")}),
    ),
    "navigation": (
        "scenarios/navigation-tube.toml",
        None,
        lambda a: ["trajectories.csv", "tube.csv"],
        lambda out: sorted({c.rsplit("_", 1)[0] for c in csv_columns(out / "trajectories.csv") if c != "t"}),
    ),
    "coupled-abstraction": (
        f"{TEMPLATES}/coupled-abstraction.toml",
        None,
        lambda a: ["traces/closed_loop.csv"],
        lambda out: sorted({c[1:].split("_")[0] for c in csv_columns(out / "traces/closed_loop.csv") if c != "t"}),
    ),
}


@pytest.mark.parametrize("kind", CASES)
def test_groups_are_the_command_lines_csv_columns(kind, cli, root, tmp_path):
    scenario, shorten, files, names = CASES[kind]
    path = root / scenario if shorten is None else shortened(root, tmp_path, scenario, *shorten)
    out = tmp_path / "out"
    shown = cli("run", str(path), "--out", str(out))
    assert shown.returncode in (0, 1), shown.stderr
    summary, agents = marmot.run_agents(path)
    assert summary["kind"] == kind
    assert sorted(agents) == names(out)
    for name, agent in agents.items():
        csv = {}
        for f in files(name):
            if (out / f).is_file():
                csv |= {c: v for c, v in csv_columns(out / f).items() if c != "t"} | {"t": csv_columns(out / f)["t"]}
        np.testing.assert_array_equal(agent["t"], csv["t"])
        assert {"states", "inputs", "errors"} <= set(agent["columns"])
        assert agent["columns"]["states"], f"{name} has no states"
        for group, columns in agent["columns"].items():
            array = agent[group]
            assert array.shape == (len(agent["t"]), len(columns)) and array.dtype == np.float64
            for j, column in enumerate(columns):
                a, _, b = column.partition("-")
                expected = csv[column] if column in csv else csv[a] - csv[b]
                np.testing.assert_array_equal(array[:, j], expected, err_msg=f"{name} {group} {column}")


def test_tube_nmpc_errors_are_the_distance_to_the_nominal(root, tmp_path):
    path = shortened(root, tmp_path, f"{TEMPLATES}/tube-nmpc.toml", "duration = 10.0", "duration = 0.3")
    _, agents = marmot.run_agents(path)
    assert len(agents) == 3
    for agent in agents.values():
        assert agent["columns"]["errors"] == ["x1-xbar1", "x2-xbar2"]
        np.testing.assert_array_equal(agent["errors"], agent["states"] - agent["nominal_states"])
        assert agent["inputs"].shape[1] == 2 and agent["disturbances"].shape[1] == 2


def test_kinds_that_simulate_nothing_have_no_agents(root):
    summary, agents = marmot.run_agents(root / TEMPLATES / "monitor.toml")
    assert summary["kind"] == "monitor" and agents == {}
