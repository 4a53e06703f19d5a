"""``bubblerep plot``: a figure of the paper from its NetCDF input(s)."""

from __future__ import annotations

import argparse

from .common import add_config_args, load_config

FIGURES = {"fig1": "linear theory: field and drift directions (input: linear_theory.nc)",
           "fig2": "bifurcation diagrams (inputs: one bifurcation NetCDF per PA1)",
           "fig5": "evaluation maps, steps to the target (inputs: one evaluate-map NetCDF per controller)",
           "fig6": "case-study trajectories (input: the evaluate case-study NetCDF)",
           "push_scan": "constant push, cycles against amplitude (input: the push-scan NetCDF)",
           "linear_vs_simulated": "the constant push's time, linear theory against simulation (input: the "
                                  "evaluate linear-comparison NetCDF)",
           "robustness": "success under each perturbation, both policies (input: the robustness NetCDF)",
           "fig7": "velocity maps at the case study's points (inputs: one velocity-map NetCDF per point)"}

SINGLE_INPUT = ("fig1", "linear_vs_simulated", "robustness")  # figures of one Dataset (the others take a list)


def _plot(args: argparse.Namespace) -> int:
    import importlib

    from ..io import load_netcdf
    from ..plots.style import save_figure

    raw, cfg = load_config(args)
    datasets = [load_netcdf(path) for path in args.input]
    module = importlib.import_module(f"..plots.{args.figure}", __package__)
    fig = module.plot(datasets[0]) if args.figure in SINGLE_INPUT else module.plot(datasets)
    for path in save_figure(fig, args.out, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    plot = stages.add_parser("plot", help="render a figure from its NetCDF input(s) as PNG and PDF",
                             description="Render one figure: " + "; ".join(f"{k}: {v}" for k, v in FIGURES.items()))
    plot.add_argument("figure", choices=sorted(FIGURES))
    plot.add_argument("--input", nargs="+", required=True, metavar="FILE.nc", help="the figure's NetCDF input(s)")
    plot.add_argument("--out", required=True, metavar="STEM", help="output path without extension")
    add_config_args(plot)
    plot.set_defaults(func=_plot)

