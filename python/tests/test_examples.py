"""The scripts of examples/python run headless and draw what they say."""

import importlib.util
import subprocess
import sys

import matplotlib.colors
import matplotlib.image
import numpy as np

SCENARIO = "scenarios/thesis/ch4-tube-nmpc.toml"


def load(path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_figure_4_8_draws_the_command_lines_trajectories(cli, root, tmp_path):
    script = root / "examples/python/figure_4_8.py"
    out = tmp_path / "figure_4_8.png"
    shown = subprocess.run([sys.executable, str(script), str(out)], capture_output=True, text=True, timeout=600)
    assert shown.returncode == 0, shown.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(out)[..., :3]
    assert image.shape[:2] == (720, 720)  # 6 in at 120 dpi

    # The trajectories of `marmot run`, read from its CSV traces.
    run = cli("run", SCENARIO, "--out", str(tmp_path / "run"))
    assert run.returncode == 0, run.stderr
    figure = load(script)
    fig, ax = figure.figure(*figure.marmot.run_agents(root / SCENARIO))
    fig.set_dpi(figure.DPI)
    fig.canvas.draw()  # the axes' equal aspect is applied when drawn
    solid = [line for line in ax.lines if line.get_linestyle() == "-" and len(line.get_xdata()) > 2]
    assert len(solid) == 3
    for label, line in zip(["1", "2", "3"], solid):
        trace = np.genfromtxt(tmp_path / "run" / "traces" / f"agent-{label}.csv", delimiter=",", names=True)
        np.testing.assert_allclose(line.get_xydata(), np.column_stack([trace["x1"], trace["x2"]]), atol=1e-9)
        # Where the figure maps each sample, the PNG has the line's colour
        # (within a pixel, as antialiasing and the tubes blend it).
        colour = np.array(matplotlib.colors.to_rgb(line.get_color()))
        pixels = ax.transData.transform(line.get_xydata()[::50])
        for px, py in pixels:
            row, col = int(round(720 - py)), int(round(px))
            patch = image[max(row - 1, 0):row + 2, max(col - 1, 0):col + 2].reshape(-1, 3)
            assert np.abs(patch - colour).sum(axis=1).min() < 0.35, (label, px, py, patch)
