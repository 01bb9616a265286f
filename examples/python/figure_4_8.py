"""Thesis Fig. 4.8 from Python: the workspace W with the trajectories of the
three agents of Section 4.4 (decentralized tube-based NMPC), real (solid)
and nominal (dashed), with the tube of radius r around the nominal every
second, the starts and the targets; from ``marmot.run_agents`` on
scenarios/thesis/ch4-tube-nmpc.toml, drawn headless (matplotlib's Agg).

Usage: python examples/python/figure_4_8.py [OUT.png]   (default out/figure_4_8.png)
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import marmot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "thesis" / "ch4-tube-nmpc.toml"
DPI = 120


def figure(summary: dict, agents: dict) -> tuple[plt.Figure, plt.Axes]:
    """The figure of a run of ``marmot.run_agents``: per agent its real
    trajectory (the solid line, its first line), the nominal one, the tubes,
    the start and the target."""
    fig, ax = plt.subplots(figsize=(6, 6))
    for info, (name, trace) in zip(summary["agents"], agents.items()):
        x, xbar, t = trace["states"], trace["nominal_states"], trace["t"]
        (line,) = ax.plot(x[:, 0], x[:, 1], lw=1.5, label=f"agent {name}")
        ax.plot(xbar[:, 0], xbar[:, 1], "--", lw=1, color=line.get_color())
        for k in range(0, len(t), max(1, len(t) // 10)):
            ax.add_patch(plt.Circle(xbar[k], info["tube_radius"], color="gray", alpha=0.25, lw=0))
        ax.plot(*info["initial"], "o", color=line.get_color())
        ax.plot(*info["target"], "x", ms=9, mew=2, color=line.get_color())
    lower, upper = summary["agents"][0]["tightened_state"]["lower"], summary["agents"][0]["tightened_state"]["upper"]
    ax.add_patch(plt.Rectangle(lower, upper[0] - lower[0], upper[1] - lower[1], fill=False, ls=":", color="k"))
    ax.set(xlim=(-5, 5), ylim=(-5, 5), aspect="equal", xlabel="$x_1$", ylabel="$x_2$",
           title="Section 4.4: the agents in W (cf. Fig. 4.8)")
    ax.legend(loc="upper right")
    return fig, ax


def main(out: pathlib.Path) -> None:
    fig, _ = figure(*marmot.run_agents(SCENARIO))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=DPI)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "figure_4_8.png")
