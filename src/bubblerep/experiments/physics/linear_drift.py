"""How far linear theory carries: the simulated drift against the linear drift, each component alone.

For each component at each of its amplitudes (``linear_theory.drift_pa0_bar``, ``drift_pa1_bar``; the other
component off) and each start (``drift_x0_over_lambda``), the bubble starts from rest and runs
``drift_settle_cycles`` cycles, which the radial oscillation and the translation's start-up take, then
``drift_measure_cycles`` more. The simulated drift is the slope of the cycle-mean position over the measured
cycles; linear theory's is :func:`bubblerep.physics.linear.drift_lambda_per_cycle` at the bubble's mean
position over them, where the bubble was while it drifted (not at its start, which it has left by then).
Their ratio says where the linear-feedback controller's amplitude limits (``evaluation.linear_pa_max_bar``)
may sit: where it is near one.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...io import cf_attrs
from ...params import Solver, System
from ...physics import linear
from ...solvers.batch import solve_batch
from ...solvers.status import STATUS_FLAG_ATTRS
from .settings import LinearTheorySettings

COMPONENTS = ("f0", "f1")


def _cases(settings: LinearTheorySettings) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every run's (component index, PA0 in bar, PA1 in bar), component by component, amplitude by amplitude."""
    cases = [(0, pa, 0.0) for pa in settings.drift_pa0_bar] + [(1, 0.0, pa) for pa in settings.drift_pa1_bar]
    return tuple(np.array(column) for column in zip(*cases))


def linear_drift_check(system: System, solver: Solver, settings: LinearTheorySettings,
                       threads: int | None = None) -> xr.Dataset:
    """The drift check's runs, in one batch.

    Args:
        system: the physics.
        solver: the method and tolerances.
        settings: the ``linear_theory`` section (its ``drift_*`` keys: starts in λ0, amplitudes in bar, cycles).
        threads: numba threads (default: numba's setting).

    Returns:
        dims (case, x0), a case being one component at one amplitude: the simulated and the linear drift
        (λ0 per cycle of f0), their ratio, the mean position over the measured cycles and the statuses.
    """
    component, pa0, pa1 = _cases(settings)
    x0 = np.asarray(settings.drift_x0_over_lambda, float)
    y0 = np.zeros((component.size * x0.size, 4))
    y0[:, 0] = 1.0
    y0[:, 2] = np.tile(x0, component.size)
    measured = settings.drift_measure_cycles
    result = solve_batch(system, solver, np.repeat(pa0, x0.size), np.repeat(pa1, x0.size), y0,
                         settings.drift_settle_cycles + measured, measured + 1, threads=threads)
    shape = (component.size, x0.size)
    x_mean = result.x_mean.reshape(*shape, measured + 1)  # the last settling cycle and the measured ones
    simulated = (x_mean[..., -1] - x_mean[..., 0]) / measured
    position = x_mean[..., 1:].mean(axis=-1)
    lin = np.array([[float(linear.drift_lambda_per_cycle(system, x, a, b)) for x in row]
                    for row, a, b in zip(position, pa0, pa1)])
    return xr.Dataset(
        {
            "simulated_drift": (("case", "x0"), simulated,
                                cf_attrs("1", "simulated drift over the measured cycles, lambda0 per cycle of f0")),
            "linear_drift": (("case", "x0"), lin,
                             cf_attrs("1", "linear drift at the mean position, lambda0 per cycle of f0")),
            "simulated_over_linear": (("case", "x0"), simulated / lin,
                                      cf_attrs("1", "simulated over linear drift (1: linear theory holds)")),
            "mean_position": (("case", "x0"), position,
                              cf_attrs("1", "mean position x/lambda0 over the measured cycles")),
            "status": (("case", "x0"), result.status.reshape(shape).astype(np.int8),
                       {"long_name": "integration status", **STATUS_FLAG_ATTRS}),
        },
        coords={
            "component": ("case", [COMPONENTS[i] for i in component], {"long_name": "the component driving"}),
            "pa": ("case", np.where(component == 0, pa0, pa1), cf_attrs("bar", "its pressure amplitude")),
            "x0": ("x0", x0, cf_attrs("1", "initial position x/lambda0")),
        },
        attrs={"settle_cycles": settings.drift_settle_cycles, "measure_cycles": measured,
               "failed_runs": int(result.n_failed)},
    )
