"""The NMPC solver as an object: the Section 4.4 agent's DFHOCP (4.17) from
its expression model, against the first input the tube-nmpc run applies."""

import json

import numpy as np
import pytest

import marmot

TEMPLATE = "crates/marmot/templates/tube-nmpc.toml"
# The template's [model] f, Section 4.4's dynamics.
F = ["(0.1 - 0.1*exp(-x2))/(1 + exp(-x2)) + 0.25*x1^2 + 2*u1", "0.25*x1^2 + u2 + 0.1*u2^3"]


@pytest.fixture(scope="module")
def one_agent(cli, root, tmp_path_factory):
    """The template with its third agent alone (no neighbours, so its first
    DFHOCP is the Nmpc's), run by the command line: its summary's agent and
    the nominal input it applied at t = 0 (traces/agent-1.csv, ubar)."""
    tmp = tmp_path_factory.mktemp("nmpc")
    head, *agents = (root / TEMPLATE).read_text().split("[[agents]]")
    last = agents[-1].split("[thesis]")[0]
    (tmp / "one.toml").write_text(head + "[[agents]]" + last)
    shown = cli("run", str(tmp / "one.toml"), "--out", str(tmp / "out"))
    assert shown.returncode == 0, shown.stderr
    agent = json.loads((tmp / "out" / "summary.json").read_text())["agents"][0]
    csv = tmp / "out" / "traces" / "agent-1.csv"
    header = csv.read_text().splitlines()[0].split(",")
    row = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)[0]
    applied = np.array([row[header.index("ubar1")], row[header.index("ubar2")]])
    assert row[header.index("t")] == 0
    return agent, applied


def nmpc(agent, **changes) -> marmot.Nmpc:
    """The agent's DFHOCP as the template states it: Q = R = P = 0.5 I, N = 10, h = 0.1,
    the tightened boxes the summary reports."""
    u, x = agent["dfhocp_input_bounds"], agent["dfhocp_state_bounds"]
    args = dict(horizon=10, dt=0.1, Q=0.5, R=0.5, P=0.5, u_min=u["lower"], u_max=u["upper"],
                x_min=x["lower"], x_max=x["upper"], target=agent["target"])
    return marmot.Nmpc(F, **(args | changes))


def test_first_input_is_the_one_the_run_applies(one_agent):
    agent, applied = one_agent
    s = nmpc(agent).solve(agent["initial"])
    assert s["status"] == "converged"
    np.testing.assert_array_equal(s["inputs"][0], applied)


def test_solution_keeps_the_bounds_and_beats_zero_input(one_agent):
    agent, _ = one_agent
    solver = nmpc(agent)
    s = solver.solve(agent["initial"])
    assert s["inputs"].shape == (10, 2) and s["states"].shape == (11, 2)
    lo, hi = agent["dfhocp_input_bounds"]["lower"], agent["dfhocp_input_bounds"]["upper"]
    assert np.all(s["inputs"] >= lo) and np.all(s["inputs"] <= hi)
    xlo, xhi = agent["dfhocp_state_bounds"]["lower"], agent["dfhocp_state_bounds"]["upper"]
    assert np.all(s["states"] >= np.array(xlo) - 1e-6) and np.all(s["states"] <= np.array(xhi) + 1e-6)
    np.testing.assert_array_equal(s["states"][0], agent["initial"])
    zero = solver.cost(agent["initial"], np.zeros((10, 2)))
    assert s["cost"] < zero
    assert solver.cost(agent["initial"], s["inputs"]) == pytest.approx(s["cost"], rel=1e-9)
    assert s["solve_time"] > 0 and s["violation"] <= 1e-6


def test_predicted_states_follow_the_model(one_agent):
    """x_1 from x_0 and u_0 by RK4 with h = 0.1 (the discretisation of (4.17b)), computed here."""
    agent, _ = one_agent
    s = nmpc(agent).solve(agent["initial"])

    def f(x, u):
        return np.array([(0.1 - 0.1 * np.exp(-x[1])) / (1 + np.exp(-x[1])) + 0.25 * x[0] ** 2 + 2 * u[0],
                         0.25 * x[0] ** 2 + u[1] + 0.1 * u[1] ** 3])

    x, u, h = s["states"][0], s["inputs"][0], 0.1
    k1 = f(x, u); k2 = f(x + h / 2 * k1, u); k3 = f(x + h / 2 * k2, u); k4 = f(x + h * k3, u)
    np.testing.assert_allclose(s["states"][1], x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), rtol=1e-12)


def test_warm_start_takes_no_more_iterations(one_agent):
    agent, _ = one_agent
    solver = nmpc(agent)
    cold = solver.solve(agent["initial"])
    warm = solver.solve(agent["initial"], warm_start=cold["inputs"])
    assert warm["status"] == "converged" and warm["iterations"] <= cold["iterations"]
    np.testing.assert_allclose(warm["inputs"], cold["inputs"], atol=1e-6)


def test_bad_arguments_say_which(one_agent):
    agent, _ = one_agent
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: Q: need a number, 2 diagonal entries or a 2 x 2 matrix"):
        nmpc(agent, Q=[1, 2, 3])
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: f: "):
        marmot.Nmpc(["x1 + v"], horizon=5, dt=0.1, Q=1, R=1, u_min=[-1], u_max=[1])
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: .*finite"):
        nmpc(agent, R=float("nan"))
    # The inputs are those u_min bounds: one here, so the model's u2 is unknown.
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: f: expression 1, column 13: `u2` does not exist: the input has 1 component"):
        nmpc(agent, u_min=[-1])
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: u_max has 2 entries, need 1"):
        marmot.Nmpc(["u1", "x1"], horizon=5, dt=0.1, Q=1, R=1, u_min=[-1], u_max=[1, 1])
    assert marmot.Nmpc(["u1", "x1"], horizon=5, dt=0.1, Q=1, R=1, u_min=[-1], u_max=[1]).dims == (2, 1, 5)
    solver = nmpc(agent)
    with pytest.raises(marmot.MarmotError, match=r"^solve: x0 has 3 entries, need 2"):
        solver.solve([0, 0, 0])
    with pytest.raises(marmot.MarmotError, match=r"^solve: x0\[0\] is inf, not finite"):
        solver.solve([np.inf, 0])
    with pytest.raises(marmot.MarmotError, match=r"^solve: warm_start has 4 entries, need 20"):
        solver.solve([0, 0], warm_start=np.zeros((2, 2)))


@pytest.fixture(scope="module")
def team(cli, root, tmp_path_factory):
    """The template's whole team run by the command line: its summary and
    the nominal input agent 1 (the first to solve, Sec. 4.3.2) applied at
    t = 0, when it reads its neighbours' initial positions held over the
    horizon."""
    out = tmp_path_factory.mktemp("team")
    shown = cli("run", str(root / TEMPLATE), "--out", str(out))
    assert shown.returncode == 0, shown.stderr
    summary = json.loads((out / "summary.json").read_text())
    csv = out / "traces" / "agent-1.csv"
    header = csv.read_text().splitlines()[0].split(",")
    row = np.loadtxt(csv, delimiter=",", skiprows=1, ndmin=2)[0]
    return summary, np.array([row[header.index("ubar1")], row[header.index("ubar2")]])


def test_the_first_agents_first_input_with_its_neighbours_is_the_runs(team):
    summary, applied = team
    first, *others = summary["agents"]
    by_label = {a["label"]: a for a in others}
    links = first["links"]
    assert links, "agent 1 has neighbours"
    neighbours = [
        {"positions": np.tile(by_label[l["neighbour"]]["initial"], (11, 1)),
         "min_distance": l["min_distance"], "max_distance": l["max_distance"]}
        for l in links
    ]
    solver = nmpc(first, position=[0, 1], neighbours=len(neighbours))
    s = solver.solve(first["initial"], neighbours=neighbours)
    assert s["status"] == "converged"
    np.testing.assert_array_equal(s["inputs"][0], applied)


def integrator(**changes) -> marmot.Nmpc:
    """ẋ = u in the plane, from the origin to (2, 0) in T = 1 s."""
    args = dict(horizon=10, dt=0.1, Q=1, R=0.1, P=10, u_min=[-4, -4], u_max=[4, 4], target=[2, 0])
    return marmot.Nmpc(["u1", "u2"], **(args | changes))


def distances(states, point) -> np.ndarray:
    """The distances of the predicted positions x_1..x_N to ``point``, computed here."""
    return np.hypot(*(states[1:] - np.asarray(point)).T)


def test_neighbours_are_kept_at_their_distances():
    obstacle, start = [1.0, -0.1], [0.0, 0.0]
    free = integrator().solve(start)
    assert distances(free["states"], obstacle).min() < 0.5, "the free path passes the obstacle"
    assert distances(free["states"], start).max() > 1.9
    solver = integrator(neighbours=2)
    s = solver.solve(start, neighbours=[
        {"positions": np.tile(obstacle, (11, 1)), "min_distance": 0.5},
        {"positions": np.tile(start, (11, 1)), "max_distance": 1.2, "min_distance": None},
    ])
    assert s["status"] == "converged"
    assert distances(s["states"], obstacle).min() >= 0.5 - 1e-5
    assert distances(s["states"], start).max() <= 1.2 + 1e-5


def test_solver_settings_change_the_solve():
    full = integrator(neighbours=1).solve([0, 0], neighbours=[{"positions": np.tile([1, -0.1], (11, 1)), "min_distance": 0.5}])
    capped = integrator(neighbours=1, solver={"max_inner_iterations": 1, "max_outer_iterations": 1})
    one = capped.solve([0, 0], neighbours=[{"positions": np.tile([1, -0.1], (11, 1)), "min_distance": 0.5}])
    assert full["status"] == "converged" and one["status"] != "converged"
    assert one["iterations"] <= 1 < full["iterations"]


def test_bad_neighbours_and_settings_say_which():
    solver = integrator(neighbours=1)
    standing = {"positions": np.tile([1, 1], (11, 1)), "max_distance": 3}
    with pytest.raises(marmot.MarmotError, match=r"^solve: neighbours: 2 given, the Nmpc was built for at most 1"):
        solver.solve([0, 0], neighbours=[standing, standing])
    with pytest.raises(marmot.MarmotError, match=r"^solve: neighbours\[0\]: positions has 2 numbers"):
        solver.solve([0, 0], neighbours=[{"positions": [1, 1], "max_distance": 3}])
    with pytest.raises(marmot.MarmotError, match=r"^solve: neighbours\[0\]: unknown key `radius`"):
        solver.solve([0, 0], neighbours=[standing | {"radius": 1}])
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: position\[1\] = 2: not a state component"):
        integrator(position=[0, 2])
    with pytest.raises(marmot.MarmotError, match=r"^Nmpc: solver: unknown setting `tol`"):
        integrator(solver={"tol": 1e-3})
