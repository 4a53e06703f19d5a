"""Figure modules: Dataset in, Figure out; one panel per PA1; saved as PNG and PDF."""

import numpy as np
import xarray as xr

from bubblerep.experiments.linear_theory import LinearTheorySettings, linear_theory_dataset
from bubblerep.params import System
from bubblerep.plots import fig1, fig2
from bubblerep.plots.style import save_figure


def fake_bifurcation(pa1, failed=0):
    pa0 = np.linspace(0.1, 0.6, 4)
    x0 = np.array([0.1, 0.15])
    x_mean = np.broadcast_to(np.linspace(0.05, 0.2, 4)[:, None, None], (4, 2, 3)).copy()
    status = np.zeros((4, 2), np.int8)
    status.flat[:failed] = 2
    x_mean[status.astype(bool)] = np.nan
    return xr.Dataset({"x_mean": (("pa0", "x0", "cycle"), x_mean), "status": (("pa0", "x0"), status)},
                      coords={"pa0": pa0, "x0": x0, "cycle": [10, 11, 12], "pa1": pa1},
                      attrs={"transient_cycles": 10})


def test_fig2_one_panel_per_pa1_sorted_and_failures_reported(tmp_path):
    fig = fig2.plot([fake_bifurcation(0.3, failed=1), fake_bifurcation(0.1)])
    titles = [ax.get_title() for ax in fig.axes]
    assert len(titles) == 2 and "0.1" in titles[0] and "0.3" in titles[1]
    assert "1 failed" in titles[1]
    written = save_figure(fig, tmp_path / "f2", dpi=50)
    assert [p.suffix for p in written] == [".png", ".pdf"] and all(p.stat().st_size > 0 for p in written)


def test_fig1_draws_both_components_and_arrows():
    ds = linear_theory_dataset(System(), LinearTheorySettings(points=61))
    fig = fig1.plot(ds)
    top = fig.axes[0]
    arrows = [t for t in top.texts if getattr(t, "arrow_patch", None) is not None]
    # three regions (0.05-0.125-0.25-0.3) times two components
    assert len(arrows) == 6
    assert len(top.lines) >= 2
