"""numba's on-disk cache follows edits of the compiled sources, also across files."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import bubblerep

SCRIPT = """
import numpy as np
from bubblerep.params import Solver, System
from bubblerep.solvers.batch import solve_trajectory
print(solve_trajectory(System(), Solver(), np.array([1.0, 0.0, 0.1, 0.0]), 3, 0.3, 0.1).x_final)
"""


@pytest.mark.slow  # three fresh compilations of the solver, about a minute
def test_editing_the_model_recompiles_the_solver_that_inlines_it(tmp_path):
    package = tmp_path / "src" / "bubblerep"
    shutil.copytree(Path(bubblerep.__file__).parent, package, ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "src"), "XDG_CACHE_HOME": str(tmp_path / "cache")}
    env.pop("NUMBA_CACHE_DIR", None)

    def x_final():
        out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, out.stderr
        return float(out.stdout.strip())

    moving = x_final()
    assert moving != 0.1
    model = package / "physics" / "model.py"
    # switch off the translational acceleration: the bubble, starting at rest, must stay at x = 0.1
    source = model.read_text()
    line = "return y2, numerator / denominator, y4, translational_acceleration(y1, y2, y4, c, trig), y3"
    assert line in source
    model.write_text(source.replace(line, line.replace("y4, translational", "y4, 0.0 * translational")))
    assert x_final() == 0.1
    model.write_text(source)
    assert x_final() == moving  # and back, from the first cache folder
    assert len(list((tmp_path / "cache" / "bubblerep").iterdir())) == 2
