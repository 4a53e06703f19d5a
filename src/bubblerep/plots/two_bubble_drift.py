"""The two bubbles' drift against their separation at weak driving: left, the secondary Bjerknes force's drift of
their distance, simulated (markers) and from linear theory (lines), log-log; right, its size over the primary
forces' drift of the distance (linear theory), the range where the coupling matters."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .style import new_figure, styled


@styled
def plot(study: xr.Dataset) -> Figure:
    """The figure of :func:`bubblerep.experiments.two_bubbles.drift.drift_study`'s dataset.

    Args:
        study: the drift study.

    Returns:
        the figure.
    """
    fig = new_figure(10.0, 4.0)
    left, right = fig.subplots(1, 2)
    d = study.separation.values
    for i in range(study.sizes["driving"]):
        label = f"PA0 = {float(study.pa0_bar[i]):g}, PA1 = {float(study.pa1_bar[i]):g} bar"
        theory = np.abs(study.secondary_linear.values[i])
        line = left.loglog(d, theory, label=f"{label} (linear theory)")[0]
        left.loglog(d, np.abs(study.secondary_simulated.values[i]), "o", color=line.get_color())
        ratio = theory / np.abs(study.primary_linear.values[i])
        right.loglog(d, ratio, "-o", color=line.get_color(), label=label)
    left.set(xlabel="separation D / λ0", ylabel="|dD/dt| from the coupling (λ0 per cycle)",
             title="secondary Bjerknes drift: simulated (o), linear theory (—)")
    right.axhline(0.1, color="0.5", lw=0.8, ls="--")
    right.set(xlabel="separation D / λ0", ylabel="secondary / primary drift of D",
              title=f"R0 = {study.attrs['radii_um'][0]:g} and {study.attrs['radii_um'][1]:g} µm about "
                    f"{study.attrs['centre_over_lambda']:g} λ0")
    left.legend(fontsize=7)
    right.legend(fontsize=7)
    return fig
