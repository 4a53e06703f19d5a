"""``bubblerep two-bubbles``: the two-bubble task's fixed sample and the direct search played on it."""

from __future__ import annotations

import argparse

from .common import Parser, add_config_args, load_config, write_dataset


def _search(args: argparse.Namespace) -> int:
    from ..controllers.two_bubble_search import TwoBubbleDirectSearch
    from ..envs import two_bubble_config_objects
    from ..experiments.two_bubbles.sample import COUPLING_MATTERS, fixed_sample, play

    raw, cfg = load_config(args)
    objects = two_bubble_config_objects(raw)
    study = cfg.two_bubbles_study
    sample = fixed_sample(objects, study.sample_size, study.sample_seed)
    search = TwoBubbleDirectSearch(*objects, candidates=study.search_candidates, phases=study.search_phases,
                                   threads=args.threads)
    result = play(objects, search, sample, study.search_max_steps, progress=not args.no_progress)
    result.attrs["simulations_per_decision"] = search.simulations / max(search.decisions, 1)
    out = write_dataset(result, args.out, "bubblerep two-bubbles search: the direct search on the fixed sample", raw,
                        seed=study.sample_seed)
    reached = result.success.values
    steps = result.steps_to_target.values[reached]
    mean_steps = f"{steps.mean():.2f}" if steps.size else "none reached"
    print(f"{int(reached.sum())} of {reached.size} configurations reached ({100 * reached.mean():.1f} %), "
          f"{int(result.touching.sum())} touched; steps to target: mean {mean_steps}; "
          f"{1e3 * result.attrs['decision_seconds']:.0f} ms a decision; the coupling is over "
          f"{COUPLING_MATTERS:g} of a bubble's displacement in {100 * result.attrs['coupling_matters_share']:.0f} % "
          f"of the steps")
    print(f"wrote {out}")
    return 0


def _drift(args: argparse.Namespace) -> int:
    from ..envs import two_bubble_config_objects
    from ..experiments.two_bubbles.drift import drift_study
    from ..plots.style import save_figure
    from ..plots.two_bubble_drift import plot

    raw, cfg = load_config(args)
    system, solver, _, task = two_bubble_config_objects(raw)
    drift = drift_study(system, solver, task, cfg.two_bubbles_study)
    out = write_dataset(drift, args.out, "bubblerep two-bubbles drift: the drift against the separation", raw)
    print(f"wrote {out}")
    for path in save_figure(plot(drift), args.figure, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    pair = stages.add_parser("two-bubbles", help="two coupled bubbles: the task's sample and its direct search",
                             description="The two-bubble task (bubblerep/TwoBubblePosition-v0, the two_bubbles "
                                         "section): its fixed sample of configurations and the controllers on it.")
    actions = pair.add_subparsers(dest="two_bubbles_stage", required=True, metavar="ACTION", parser_class=Parser)
    search = actions.add_parser(
        "search", help="the direct search on the fixed sample: its success, steps and cost",
        description="Draws the fixed sample (two_bubbles_study.sample_size configurations from sample_seed, as the "
                    "environment draws them) and plays each as one episode of at most search_max_steps steps, "
                    "the direct search deciding each step (a search_candidates^2 amplitude grid, one step ahead, "
                    "the environment's reward). Writes per configuration its outcome and steps, per step the "
                    "positions and amplitudes.",
        epilog="example: bubblerep two-bubbles search --config config/config.yaml --out search.nc --threads 2")
    add_config_args(search)
    search.add_argument("--out", required=True, metavar="FILE.nc", help="the episodes")
    search.add_argument("--threads", type=int, default=1, metavar="N", help="numba threads (default 1)")
    search.add_argument("--no-progress", action="store_true", help="no progress bar")
    search.set_defaults(func=_search)
    drift = actions.add_parser(
        "drift", help="the drift against the separation at weak driving: simulated, linear theory, primary beside",
        description="At each of two_bubbles_study.drift_separations_over_lambda and each weak driving "
                    "(drift_pa0_bar, drift_pa1_bar), two bubbles of two_bubbles.radii_um about "
                    "drift_centre_over_lambda: the coupling's drift of "
                    "their distance simulated (coupled minus uncoupled, cycles 150-450) and from linear theory, and "
                    "the primary forces' drift of it; the dataset and its figure.",
        epilog="example: bubblerep two-bubbles drift --config config/config.yaml --out drift.nc --figure drift")
    add_config_args(drift)
    drift.add_argument("--out", required=True, metavar="FILE.nc", help="the drift study")
    drift.add_argument("--figure", required=True, metavar="STEM", help="the figure (STEM.png, STEM.pdf)")
    drift.set_defaults(func=_drift)
