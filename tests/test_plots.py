"""Figure modules: Dataset in, Figure out; one panel per PA1; saved as PNG and PDF."""

import numpy as np
import xarray as xr

from bubblerep.experiments.linear_theory import linear_theory_dataset
from bubblerep.experiments.settings import LinearTheorySettings
from bubblerep.params import System
from bubblerep.plots import fig1, fig2, learning_ablation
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


def test_every_figure_is_built_in_the_house_style():
    import matplotlib as mpl

    ds = linear_theory_dataset(System(), LinearTheorySettings(points=61))
    with mpl.rc_context({"axes.spines.top": True, "legend.frameon": True}):  # global defaults say otherwise
        figures = [fig1.plot(ds), fig2.plot([fake_bifurcation(0.1)]), learning_ablation.plot(fake_logs())]
    for fig in figures:
        for ax in fig.axes:
            assert not ax.spines["top"].get_visible() and not ax.spines["right"].get_visible()
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
        assert legends and not any(leg.get_frame_on() for leg in legends)


def fake_logs():
    def log(shift):
        return xr.Dataset({"eval_success": ("eval", np.array([0.1, 0.5, 0.9]) - shift),
                           "episode_success": ("episode", np.array([0.0, 1.0, 1.0, 0.0]))},
                          coords={"eval_step": ("eval", [10, 20, 30]),
                                  "episode_end_step": ("episode", [5, 12, 20, 31])})
    return {"a": [log(0.0), log(0.1)], "b": [log(0.05)]}


def test_ablation_figure_draws_a_mean_line_and_band_per_run():
    fig = learning_ablation.plot(fake_logs())
    top = fig.axes[0]
    assert [line.get_label() for line in top.lines] == ["a (2 seeds)", "b"]
    np.testing.assert_allclose(top.lines[0].get_ydata(), [0.05, 0.45, 0.85])
    assert len(top.collections) == 1  # the band only where there are several seeds
