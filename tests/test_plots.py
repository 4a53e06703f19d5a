"""Figure modules: Dataset in, Figure out; one panel per PA1; saved as PNG and PDF."""

import numpy as np
import xarray as xr

from bubblerep.experiments.physics.linear_theory import linear_theory_dataset
from bubblerep.experiments.physics.settings import LinearTheorySettings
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


def _bbox(artist, fig):
    """The artist's extent on the drawn figure, in pixels."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return artist.get_window_extent(canvas.get_renderer())


def test_fig1_keeps_its_legends_off_the_curves_and_frames_the_window_swatch():
    ds = linear_theory_dataset(System(), LinearTheorySettings(points=61))
    fig = fig1.plot(ds)
    top = fig.axes[0]
    legend = top.get_legend()
    assert _bbox(legend, fig).y0 >= _bbox(top, fig).y1 - 1  # above the panel, not over the f1 antinode line
    window = [h for h in legend.legend_handles if h.get_label() == "control window"][0]
    assert window.get_edgecolor()[3] > 0 and window.get_edgecolor()[:3] != window.get_facecolor()[:3]


def test_fig2_draws_every_start_where_starts_coincide():
    ds = fake_bifurcation(0.1)  # both starts end on the same states
    sizes = [c.get_sizes()[0] for c in fig2.plot([ds]).axes[0].collections]
    assert sizes == sorted(sizes, reverse=True) and len(set(sizes)) == len(sizes)  # rings: later ones on top


def fake_map(points, controller):
    grid = np.linspace(0.05, 0.25, points)
    steps = np.ones((points, points), np.int64)
    return xr.Dataset({"steps": (("x0", "x_target"), steps)}, coords={"x0": grid, "x_target": grid},
                      attrs={"max_steps": 20, "controller": controller, "success_rate": 1.0,
                             "mean_steps_to_target": 1.0, "success_within_15_steps": 1.0, "failed_simulations": 0,
                             "seconds": 1.0, "seconds_per_decision": 1e-3})


def test_fig5_panels_share_the_window_and_the_colorbar_ticks_are_even():
    from bubblerep.plots import fig5

    fig = fig5.plot([fake_map(101, "policy"), fake_map(11, "direct_search")])
    panels = [ax for ax in fig.axes if ax.get_title(loc="left")]
    assert {ax.get_xlim() for ax in panels} == {(0.05, 0.25)} and {ax.get_ylim() for ax in panels} == {(0.05, 0.25)}
    ticks = [ax for ax in fig.axes if not ax.get_title(loc="left")][0].get_yticks()
    assert len(set(np.round(np.diff(ticks), 9))) == 1


def fake_case_study():
    cycles, steps = 300, 6
    x = np.linspace(0.05, 0.25, cycles)
    return xr.Dataset(
        {"pa": (("controller", "step", "component"), np.full((2, steps, 2), 0.5)),
         "x_mean": (("controller", "cycle"), np.stack([x, np.sqrt(np.linspace(0, 1, cycles)) * 0.2 + 0.05])),
         "cycles_needed": ("controller", [cycles, cycles]),
         "point_step": ("point", [1, 2, 3, 6]),
         "point_state": (("point", "state"), np.tile([1, 0, 0.1, 0, 0, 0], (4, 1))),
         # three members each, the last one a cycle later and off by 0.01
         "ensemble_x_mean": (("controller", "member", "ensemble_cycle"),
                             np.stack([np.stack([np.append(v, np.nan), np.append(v, np.nan), np.append(v + 0.01, 0.26)])
                                       for v in (x, x)])),
         "ensemble_cycles": (("controller", "member"), [[cycles, cycles, cycles + 50], [cycles, cycles, -1]])},
        coords={"controller": ["policy", "direct_search"], "cycle": np.arange(1, cycles + 1),
                "ensemble_cycle": np.arange(1, cycles + 2), "member": np.arange(3)},
        attrs={"x0": 0.05, "x_target": 0.25, "tolerance": 0.01, "step_cycles": 50, "max_steps": 60})


def test_fig6_keeps_the_controllers_legend_off_the_target_band():
    from bubblerep.plots import fig6

    fig = fig6.plot([fake_case_study()])
    bottom = fig.axes[-1]
    band = [p for p in bottom.patches if p.get_label().startswith("target")][0]
    assert not _bbox(bottom.get_legend(), fig).overlaps(_bbox(band, fig))


def test_fig6_draws_every_ensemble_member_faint_and_says_the_spread():
    from bubblerep.plots import fig6

    top = fig6.plot([fake_case_study()]).axes[0]
    faint = [line for line in top.lines if line.get_alpha() is not None and line.get_alpha() < 0.5]
    assert len(faint) == 6  # three members each of the policy and the direct search
    labels = [t.get_text() for t in top.get_legend().get_texts()]
    assert any("median 300 (300–350), 100% of 3 reach" in label for label in labels)
    assert any("direct search: median 300" in label and "67% of 3 reach" in label for label in labels)


def test_fig7_draws_the_optimum_whole_at_the_edge_and_gives_the_unit():
    from bubblerep.plots import fig7

    pa = np.linspace(0, 1, 5)
    ds = xr.Dataset({"velocity": (("pa0", "pa1"), np.outer(pa, 1 - pa) * 1e-3)}, coords={"pa0": pa, "pa1": pa},
                    attrs={"optimum_pa_bar": [1.0, 0.0], "agent_pa_bar": [0.5, 0.5], "optimum_velocity": 6e-4,
                           "agent_velocity": 2e-4, "state": [1, 0, 0.05, 0, 0, 0], "x_target": 0.25,
                           "agent_neighbourhood_velocity": 2e-4, "optimum_neighbourhood_velocity": 5e-4,
                           "backend": "cpu", "device": "cpu", "cells": 25, "compute_seconds": 1.0, "failed": 0})
    ax = fig7.plot([ds]).axes[0]
    markers = [line for line in ax.lines if line.get_label().startswith(("optimum", "agent"))]
    assert len(markers) == 2 and not any(m.get_clip_on() for m in markers)
    assert all("lambda_0$/cycle" in m.get_label() for m in markers)
