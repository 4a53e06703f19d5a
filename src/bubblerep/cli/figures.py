"""``bubblerep plot FIGURE``: a figure of the paper from its NetCDF input(s), each input checked first."""

from __future__ import annotations

import argparse
from dataclasses import dataclass

from ..params import ParameterError
from .common import Parser, add_config_args, load_config


@dataclass(frozen=True)
class FigureSpec:
    """What a figure shows, the variables (and coordinates) each of its inputs must hold, the stage writing them."""

    shows: str
    needs: tuple[str, ...]
    written_by: str
    single: bool = False  # one Dataset (else a list of them)


FIGURES = {
    "fig1": FigureSpec("linear theory: field and drift directions", ("pressure_amplitude", "drift_velocity",
                       "antinode", "resonance_radius", "stable_equilibrium", "x", "component"),
                       "bubblerep linear-theory (rule linear_theory: results/RUN/linear_theory.nc)", single=True),
    "fig2": FigureSpec("bifurcation diagrams, one panel per PA1", ("x_mean", "status", "pa0", "pa1", "x0"),
                       "bubblerep bifurcation (rule bifurcation: results/RUN/bifurcation/pa1_*.nc)"),
    "fig5": FigureSpec("evaluation maps, steps to the target, one input per controller", ("steps", "x0", "x_target"),
                       "bubblerep evaluate map (rule evaluation_map: results/RUN/evaluate/map_*.nc)"),
    "fig6": FigureSpec("case-study trajectories", ("x_mean", "cycles_needed", "point_state", "point_step", "cycle",
                                                   "controller"),
                       "bubblerep evaluate case-study (rule case_study: results/RUN/evaluate/case_study.nc)"),
    "push_scan": FigureSpec("constant push, cycles against amplitude", ("cycles", "fastest_cycles",
                                                                         "fastest_amplitude_bar", "amplitude", "rule"),
                            "bubblerep evaluate push-scan (rule push_scan: results/RUN/evaluate/push_scan.nc)"),
    "linear_vs_simulated": FigureSpec(
        "the constant push's time, linear theory against simulation",
        ("map_linear_cycles", "map_push_cycles", "case_simulated_cycles", "amplitude", "rule", "x0", "x_target"),
        "bubblerep evaluate linear-comparison (rule linear_comparison: results/RUN/evaluate/linear_vs_simulated.nc)",
        single=True),
    "robustness": FigureSpec("success under each perturbation, both policies", ("success", "perturbation", "level",
                                                                               "policy"),
                             "bubblerep robustness (rule robustness: results/RUN/robustness/robustness.nc)",
                             single=True),
    "universal": FigureSpec("universal control: success against R0, the policies and the direct search",
                            ("grid_success", "map_success", "grid_radius_um", "map_radius_um", "policy", "controller"),
                            "bubblerep radius-study summary (rule radius_study: results/RUN/universal/universal.nc)",
                            single=True),
    "universal_budget": FigureSpec(
        "universal control's budget: eval success at each R0 against training steps, one input per seed",
        ("eval_success_by_radius", "eval_step", "eval_radius_um"),
        "bubblerep train with training.eval_radii_um (rule train: results/RUN/robustness/universal/seed*/log.nc; "
        "shipped: models/universal_training/seed*.nc, bubblerep policy episodes)"),
    "universal_velocity": FigureSpec(
        "universal control: one-step velocity maps from rest, one input per R0", ("velocity", "pa0", "pa1"),
        "bubblerep velocity-map --from-rest (rule radius_velocity_map: results/RUN/universal/velocity_*um.nc)"),
    "fig7": FigureSpec("velocity maps at the case study's points, one input per point", ("velocity", "pa0", "pa1"),
                       "bubblerep velocity-map (rule velocity_map: results/RUN/velocity_maps/point*.nc)"),
    "chaos": FigureSpec("the predictability horizon: growth of a 1e-9 shift over one step, and along the case study",
                        ("growth", "trajectory_growth", "x0", "pa0", "pa1", "controller"),
                        "bubblerep chaos (rule chaos: results/RUN/chaos/chaos.nc)", single=True),
}


def checked_inputs(figure: str, paths) -> list:
    """The inputs as Datasets; a file that is not NetCDF, or lacks what the figure reads, is a one-line error
    naming what is missing and the stage that writes the right file."""
    from ..io import load_netcdf

    spec, datasets = FIGURES[figure], []
    for path in paths:
        try:
            ds = load_netcdf(path)
        except (OSError, ValueError) as exc:
            if isinstance(exc, FileNotFoundError):
                raise
            raise ParameterError(f"{path} is not a NetCDF file ({type(exc).__name__}); {figure} reads the output "
                                 f"of {spec.written_by}") from None
        missing = [name for name in spec.needs if name not in ds.variables]
        if missing:
            raise ParameterError(f"{path} lacks {', '.join(missing)}: not a {figure} input; {figure} reads the "
                                 f"output of {spec.written_by}")
        datasets.append(ds)
    if spec.single and len(datasets) != 1:
        raise ParameterError(f"{figure} takes one input, got {len(datasets)}")
    return datasets


def _plot(args: argparse.Namespace) -> int:
    import importlib

    from ..plots.style import save_figure

    raw, cfg = load_config(args)
    datasets = checked_inputs(args.figure, args.input)
    module = importlib.import_module(f"..plots.{args.figure}", __package__)
    fig = module.plot(datasets[0]) if FIGURES[args.figure].single else module.plot(datasets)
    for path in save_figure(fig, args.out, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    plot = stages.add_parser("plot", help="render a figure from its NetCDF input(s) as PNG and PDF",
                             description="Render one figure: " + "; ".join(f"{k}: {v.shows}"
                                                                           for k, v in FIGURES.items()),
                             epilog="example: bubblerep plot fig2 --input results/paper/bifurcation/pa1_0.100bar.nc "
                                    "--out figures/fig2_bifurcation")
    plot.hint = "the figure comes first: bubblerep plot FIGURE --input FILE.nc --out STEM"
    figures = plot.add_subparsers(dest="figure", required=True, metavar="FIGURE", parser_class=Parser)
    for name, spec in sorted(FIGURES.items()):
        sub = figures.add_parser(name, help=spec.shows, description=f"{name}: {spec.shows}. Input: the output of "
                                                                     f"{spec.written_by}.")
        sub.add_argument("--input", nargs="+" if not spec.single else 1, required=True, metavar="FILE.nc",
                         help="the figure's NetCDF input" + ("" if spec.single else "s"))
        sub.add_argument("--out", required=True, metavar="STEM", help="output path without extension")
        add_config_args(sub)
        sub.set_defaults(func=_plot)
