"""Fig. 2: one-parameter bifurcation diagrams of the mean bubble position over PA0 at fixed PA1.

For every (PA0, x0) the bubble starts from rest, runs ``transient_cycles``
cycles that are discarded, then ``recorded_cycles`` cycles whose per-cycle mean
position is kept (paper: 151 PA0 values in [0.1, 0.6] bar, 5 initial
positions in (0.05, 0.2), 8192 + 256 cycles).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...io import cf_attrs
from ...params import Solver, System
from ...solvers.batch import solve_batch
from ...solvers.status import STATUS_FLAG_ATTRS
from .settings import BifurcationSettings


def run_bifurcation(system: System, solver: Solver, settings: BifurcationSettings, pa1_bar: float,
                    threads: int | None = None, progress: bool = True) -> xr.Dataset:
    """All (PA0, x0) runs at one PA1 in one batch: the transient, then the recorded cycles (Fig. 2's data).

    Args:
        system: the physics.
        solver: the method and tolerances.
        settings: the ``bifurcation`` section (PA0 grid in bar, start positions in λ0, cycles).
        pa1_bar: the f1 component's amplitude, bar.
        threads: numba threads (default: numba's setting).
        progress: show a progress bar.

    Returns:
        dims (pa0, x0, cycle): the per-cycle mean position x/λ0 and R/R0 extrema of the recorded cycles,
        and the statuses.
    """
    pa0 = settings.pa0_grid_bar
    x0 = np.asarray(settings.x0_over_lambda)
    grid_pa0, grid_x0 = np.meshgrid(pa0, x0, indexing="ij")
    n = grid_pa0.size
    y0 = np.zeros((n, 4))
    y0[:, 0] = 1.0
    y0[:, 2] = grid_x0.ravel()
    total = settings.transient_cycles + settings.recorded_cycles
    result = solve_batch(system, solver, grid_pa0.ravel(), pa1_bar, y0, total, settings.recorded_cycles,
                         threads=threads,
                         progress=f"bifurcation PA1={pa1_bar:g} bar" if progress else False)
    shape = (pa0.size, x0.size)
    cycles = np.arange(settings.transient_cycles, total)
    rec = (*shape, settings.recorded_cycles)
    return xr.Dataset(
        {
            "x_mean": (("pa0", "x0", "cycle"), result.x_mean.reshape(rec),
                       cf_attrs("1", "cycle-mean bubble position x/lambda0")),
            "r_min": (("pa0", "x0", "cycle"), result.r_min.reshape(rec),
                      cf_attrs("1", "minimum bubble radius R/R0 in the cycle")),
            "r_max": (("pa0", "x0", "cycle"), result.r_max.reshape(rec),
                      cf_attrs("1", "maximum bubble radius R/R0 in the cycle")),
            "status": (("pa0", "x0"), result.status.reshape(shape).astype(np.int8),
                       {"long_name": "integration status", **STATUS_FLAG_ATTRS}),
            "steps": (("pa0", "x0"), result.accepted_steps.reshape(shape),
                      cf_attrs("1", "accepted RKCK steps")),
        },
        coords={
            "pa0": ("pa0", pa0, cf_attrs("bar", "pressure amplitude at f0")),
            "x0": ("x0", x0, cf_attrs("1", "initial position x/lambda0")),
            "cycle": ("cycle", cycles, cf_attrs("1", "acoustic cycle of f0 since the start")),
            "pa1": ((), float(pa1_bar), cf_attrs("bar", "pressure amplitude at f1")),
        },
        attrs={"failed_runs": int(result.n_failed), "transient_cycles": settings.transient_cycles},
    )
