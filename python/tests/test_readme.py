"""The examples of python/README.md run as written: Figure 1 of the paper scenario (its
figure written, with matplotlib's non-interactive backend, to a temporary folder instead of
/tmp) and the controller stepped on a state. The distributed-sweep example, which needs a
spec file and four worker processes, is covered by test_sweep.py instead."""

import re
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")

REPO = Path(__file__).resolve().parents[2]

BLOCKS = re.findall(r"```python\n(.*?)```", (REPO / "python" / "README.md").read_text(), re.S)
FIGURE = "/tmp/figure1-nn.png"


def test_the_readme_has_its_examples():
    """The two examples below and the sweep's: a changed README fails here, not silently."""
    assert len(BLOCKS) == 3
    assert FIGURE in BLOCKS[0]
    assert "controller.step(" in BLOCKS[1]
    assert "spec.toml" in BLOCKS[2]


def test_figure_1_example_runs(tmp_path, capsys):
    """The Figure 1 example: both variants stable, their RMS errors printed, the PNG written."""
    figure = tmp_path / "figure1-nn.png"
    exec(compile(BLOCKS[0].replace(FIGURE, str(figure)), "README.md: Figure 1", "exec"), {})
    printed = capsys.readouterr().out
    assert "nn-consistent-sea: stable True" in printed
    assert "nn-consistent-rigid: stable True" in printed
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_controller_example_runs():
    """The controller example: a finite command, written into `out` (made by `np.empty`)."""
    namespace: dict = {}
    exec(compile(BLOCKS[1], "README.md: the controller", "exec"), namespace)
    out = namespace["out"]
    assert out.shape == (2,)
    assert np.isfinite(out).all()
