"""The scripts of examples/python run headless and draw what they say."""

import subprocess
import sys

import matplotlib.image
import numpy as np


def test_figure_4_8_writes_a_drawn_png(root, tmp_path):
    out = tmp_path / "figure_4_8.png"
    shown = subprocess.run([sys.executable, str(root / "examples/python/figure_4_8.py"), str(out)],
                           capture_output=True, text=True, timeout=600)
    assert shown.returncode == 0, shown.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    image = matplotlib.image.imread(out)
    assert image.shape[:2] == (720, 720)  # 6 in at 120 dpi
    rgb = image[..., :3].reshape(-1, 3)
    drawn = np.any(rgb < 0.9, axis=1).mean()
    colours = len(np.unique((rgb * 255).astype(np.uint8), axis=0))
    # Three trajectories, tubes, axes and text: neither blank nor filled.
    assert 0.02 < drawn < 0.6, drawn
    assert colours > 50, colours
