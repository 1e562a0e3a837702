"""The scripts of examples/python run, and with matplotlib (headless, Agg) draw their figures."""

import importlib.util
import os
import subprocess
import sys

import pytest

from test_pkmcore import SOURCE

EXAMPLES = sorted((SOURCE / "examples" / "python").glob("*.py"))
HAVE_MATPLOTLIB = importlib.util.find_spec("matplotlib") is not None


def test_examples_found():
    names = {p.name for p in EXAMPLES}
    assert {"ici_map.py", "workspace_slice.py", "closed_loop_run.py", "forward_simulation.py"} <= names


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(script, tmp_path):
    png = tmp_path / f"{script.stem}.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    cmd = [sys.executable, str(script)] + (["--plot", str(png)] if HAVE_MATPLOTLIB else [])
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stdout + done.stderr
    if HAVE_MATPLOTLIB:
        assert png.stat().st_size > 10000, done.stdout  # a drawn figure, not an empty file
