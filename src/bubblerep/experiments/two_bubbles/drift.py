"""How the two bubbles drift against their separation at weak driving: the secondary Bjerknes force's drift of
their distance, simulated (the coupling on minus off) and from linear theory, beside the primary force's."""

from __future__ import annotations

import dataclasses

import numpy as np
import xarray as xr

from ...io import cf_attrs
from ...physics.linear import drift_lambda_per_cycle, relative_drift_lambda_per_cycle
from ...solvers.pair import solve_pair_batch

TRANSIENT_CYCLES, MEASURED_CYCLES = 150, 300  # the drift is read after the start's transient


def drift_study(system, solver, task, study) -> xr.Dataset:
    """The distance's drift at every separation and driving of the study's drift settings.

    Each pair starts at rest about ``drift_centre_over_lambda``; the simulated secondary drift is the change of
    (D with the coupling) - (D without) from cycle 150 to cycle 450 (cycle means), over 300 cycles; the linear
    theory's is :func:`~bubblerep.physics.linear.relative_drift_lambda_per_cycle`; the primary force's is the
    difference of the two bubbles' own linear drifts at their start positions (each with its radius).

    Args:
        system, solver: the physics and the integrator.
        task: the ``two_bubbles`` section (the radii).
        study: the ``two_bubbles_study`` section (the centre, the separations, the drivings).

    Returns:
        ``secondary_simulated``, ``secondary_linear``, ``primary_linear`` on (driving, separation), lambda0 per
        cycle (positive: the distance grows).
    """
    d = np.asarray(study.drift_separations_over_lambda, float)
    pa0, pa1 = np.asarray(study.drift_pa0_bar, float), np.asarray(study.drift_pa1_bar, float)
    grid_pa0, grid_d = np.meshgrid(pa0, d, indexing="ij")
    grid_pa1 = np.meshgrid(pa1, d, indexing="ij")[0]
    x_a, x_b = study.drift_centre_over_lambda - grid_d / 2, study.drift_centre_over_lambda + grid_d / 2
    y0 = np.zeros((grid_d.size, 8))
    y0[:, 0] = y0[:, 4] = 1.0
    y0[:, 2], y0[:, 6] = x_a.ravel(), x_b.ravel()
    n_cycles = TRANSIENT_CYCLES + MEASURED_CYCLES
    gaps = []
    for coupled in (True, False):
        batch = solve_pair_batch(system, solver, grid_pa0.ravel(), grid_pa1.ravel(), y0, n_cycles,
                                 MEASURED_CYCLES + 1, radii_um=task.radii_um, coupled=coupled)
        gaps.append(batch.x_mean[:, :, 1] - batch.x_mean[:, :, 0])
    excess = gaps[0] - gaps[1]
    simulated = ((excess[:, -1] - excess[:, 0]) / MEASURED_CYCLES).reshape(grid_d.shape)
    secondary = np.vectorize(lambda a, b, p0, p1: relative_drift_lambda_per_cycle(system, task.radii_um, (a, b), p0,
                                                                                 p1))(x_a, x_b, grid_pa0, grid_pa1)
    sized = [dataclasses.replace(system, bubble=dataclasses.replace(system.bubble, equilibrium_radius_um=r))
             for r in task.radii_um]
    primary = np.vectorize(lambda a, b, p0, p1: float(drift_lambda_per_cycle(sized[1], b, p0, p1))
                           - float(drift_lambda_per_cycle(sized[0], a, p0, p1)))(x_a, x_b, grid_pa0, grid_pa1)
    dims = ("driving", "separation")
    units = "lambda0 per cycle of f0"
    return xr.Dataset(
        {"secondary_simulated": (dims, simulated, cf_attrs(units, "the coupling's drift of the distance, simulated")),
         "secondary_linear": (dims, secondary, cf_attrs(units, "the secondary Bjerknes force's, linear theory")),
         "primary_linear": (dims, primary, cf_attrs(units, "the primary Bjerknes forces' drift of the distance, "
                                                           "linear theory"))},
        coords={"separation": ("separation", d, cf_attrs("1", "separation D/lambda0")),
                "pa0_bar": ("driving", pa0, cf_attrs("bar", "PA0")),
                "pa1_bar": ("driving", pa1, cf_attrs("bar", "PA1"))},
        attrs={"radii_um": list(task.radii_um), "centre_over_lambda": study.drift_centre_over_lambda,
               "transient_cycles": TRANSIENT_CYCLES, "measured_cycles": MEASURED_CYCLES})
