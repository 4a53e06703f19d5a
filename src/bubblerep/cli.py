"""The ``bubblerep`` command: thin — parse, call the library, write.

Run ``bubblerep --help`` or ``bubblerep STAGE --help``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .config import Config, read_config, validate_config
from .params import InitialState, ParameterError, Solver

METHODS = tuple(Solver.__dataclass_fields__["method"].metadata["choices"])  # the compiled cores


class _Parser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr, exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _add_config_args(parser: argparse.ArgumentParser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--config", metavar="FILE.yaml",
                       help="config file (e.g. config/config.yaml); missing keys take the paper's values")
    group.add_argument("--config-json", metavar="JSON", help="the same as JSON text (what the Snakemake rules pass)")


def _config(args: argparse.Namespace) -> tuple[dict[str, Any], Config]:
    raw = read_config(args.config, args.config_json)
    return raw, validate_config(raw)


def _write(ds, out: str, title: str, raw_config: dict[str, Any], seed: int | None = None) -> Path:
    """Add the provenance attributes and write atomically."""
    from .io import provenance, write_netcdf

    ds.attrs.update(provenance(title, raw_config, seed=seed))
    return write_netcdf(ds, out)


def _env_settings(cfg: Config, threads: int | None):
    """The env section, with ``--threads`` (numba threads: how it runs, not what it computes) applied."""
    if threads is None:
        return cfg.env
    return type(cfg.env).from_dict({**cfg.env.to_dict(), "threads": threads})


def _simulate(args: argparse.Namespace) -> int:
    from .physics.model import coefficients, rhs_vector

    raw, cfg = _config(args)
    system = cfg.system
    method = args.solver if args.solver in METHODS else None
    solver = Solver.from_dict({**cfg.solver.to_dict(), **{k: v for k, v in (
        ("atol", args.atol), ("rtol", args.rtol), ("method", method)) if v is not None}})
    name = "lsoda" if args.solver == "lsoda" else solver.method
    pa0, pa1 = args.pa0, args.pa1
    coefficients(system, pa0, pa1)  # validates the amplitudes before any work
    initial = InitialState(x_over_lambda=args.x0)
    if args.cycles < 1:
        raise ParameterError(f"--cycles = {args.cycles} must be >= 1")

    if name != "lsoda":
        from .solvers.batch import solve_trajectory as integrate

        integrate(system, solver, initial, 0, pa0, pa1)  # compile (or load from cache) first
    else:
        from .solvers.reference import solve_trajectory_lsoda as integrate

        rhs_vector(0.0, np.array([1.0, 0.0, 0.1, 0.0, 0.0]), coefficients(system, pa0, pa1))
    start = time.perf_counter()
    trajectory = integrate(system, solver, initial, args.cycles, pa0, pa1)
    wall_s = time.perf_counter() - start

    summary = {"solver": name, "pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0, "cycles": args.cycles,
               **trajectory.summary(), "wall_s": wall_s}
    if args.out:
        from .io import cf

        ds = trajectory.to_dataset(first_cycle=0)
        ds["pa0_bar"] = ((), pa0, cf("bar", "pressure amplitude at f0"))
        ds["pa1_bar"] = ((), pa1, cf("bar", "pressure amplitude at f1"))
        ds["x0"] = ((), args.x0, cf("1", "initial position x/lambda0"))
        run = {"pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0, "cycles": args.cycles, "solver": name}
        summary["out"] = str(_write(ds, args.out, "bubblerep simulate: one trajectory from rest",
                                    {**system.to_dict(), "solver": solver.to_dict(), "run": run}))
    if args.json:
        print(json.dumps(summary))
    else:
        width = max(map(len, summary))
        for key, value in summary.items():
            print(f"{key:<{width}}  {value}")
    return 0 if trajectory.ok else 1


def _linear_theory(args: argparse.Namespace) -> int:
    from .experiments.linear_theory import linear_theory_dataset

    raw, cfg = _config(args)
    ds = linear_theory_dataset(cfg.system, cfg.linear_theory)
    print(f"wrote {_write(ds, args.out, 'Linear theory of the dual-frequency standing wave (Fig. 1)', raw)}")
    return 0


def _bifurcation(args: argparse.Namespace) -> int:
    from .experiments.bifurcation import run_bifurcation
    from .physics.model import coefficients

    raw, cfg = _config(args)
    if args.pa1 is None:
        raise ParameterError("--pa1 is required (one of bifurcation.pa1_bar)")
    coefficients(cfg.system, 0.0, args.pa1)  # validates the amplitude before any work
    start = time.perf_counter()
    ds = run_bifurcation(cfg.system, cfg.solver, cfg.bifurcation, args.pa1, threads=args.threads,
                         progress=not args.no_progress)
    print(f"{ds.x0.size * ds.pa0.size} runs of {cfg.bifurcation.transient_cycles + cfg.bifurcation.recorded_cycles} "
          f"cycles in {time.perf_counter() - start:.1f} s on {args.threads or 'all'} threads; "
          f"{ds.attrs['failed_runs']} failed")
    title = f"Bifurcation diagram of the mean position over PA0 at PA1 = {args.pa1:g} bar (Fig. 2)"
    print(f"wrote {_write(ds, args.out, title, raw)}")
    return 0


def _plot(args: argparse.Namespace) -> int:
    import importlib

    from .io import load_netcdf
    from .plots.style import save_figure

    raw, cfg = _config(args)
    datasets = [load_netcdf(path) for path in args.input]
    module = importlib.import_module(f".plots.{args.figure}", __package__)
    fig = module.plot(datasets[0]) if args.figure == "fig1" else module.plot(datasets)
    for path in save_figure(fig, args.out, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _train(args: argparse.Namespace) -> int:
    from .agents.policy import export_policy
    from .agents.train import train
    from .envs.vector_env import BubblePositionVectorEnv
    raw, cfg = _config(args)
    overrides = {k: v for k, v in (("total_env_steps", args.total_env_steps),
                                   ("checkpoint_every_env_steps", args.checkpoint_every)) if v is not None}
    training = type(cfg.training).from_dict({**cfg.training.to_dict(), **overrides})
    raw = {**raw, "training": training.to_dict()}
    env = BubblePositionVectorEnv(training.num_envs, cfg.system, cfg.solver, _env_settings(cfg, args.threads))
    resume = args.resume
    if args.resume_if_exists:
        if not args.checkpoint:
            raise ParameterError("--resume-if-exists needs --checkpoint")
        if Path(args.checkpoint).is_file():
            resume = args.checkpoint
            print(f"resuming from {resume}")
    start = time.perf_counter()
    result = train(env, cfg.agent, training, checkpoint=args.checkpoint, resume=resume,
                   progress=not args.no_progress)
    log = result.log
    print(f"{training.total_env_steps} environment steps in {time.perf_counter() - start:.1f} s; "
          f"{log.sizes['episode']} episodes, {int(log.failures[-1]) if log.sizes['step'] else 0} failed simulations")
    print(f"wrote {_write(log, args.log_out, 'DDPG training log', raw, seed=training.seed)}")
    if result.best is not None:
        print(f"best evaluation at step {result.best['step']}: success {result.best['success']:.3f}, "
              f"mean steps {result.best['mean_steps']:.2f}")
    if args.policy_out:
        selection = training.policy_selection
        meta = {"config": raw, "selection": selection, "best": result.best}
        print(f"wrote {export_policy(result.agent, args.policy_out, meta, result.export_state(selection))} "
              f"({selection} policy)")
    return 0


def _policy_act(args: argparse.Namespace) -> int:
    from .agents.policy import load_policy

    policy = load_policy(args.policy)
    try:
        action = policy(np.array(args.obs, np.float32))
    except ValueError as exc:
        raise ParameterError(str(exc)) from None
    print(json.dumps({"obs": args.obs, "action": action.tolist()}))
    return 0


def _controller_map(cfg: Config, controller, points: int, max_steps: int, threads: int | None):
    """One controller from every (x0, x_T) of a points x points map, with the config's physics and agent."""
    from .experiments.evaluation_map import evaluation_map

    return evaluation_map(controller, cfg.system, cfg.solver, _env_settings(cfg, threads), points, max_steps,
                          gamma=cfg.agent.gamma, success_absorbing=cfg.agent.success_end == "absorbing")


def _policy_grid(args: argparse.Namespace) -> int:
    from .agents.policy import load_policy
    from .controllers import PolicyController

    raw, cfg = _config(args)
    for name in ("points", "max_steps"):
        if getattr(args, name) < 1:
            raise ParameterError(f"--{name.replace('_', '-')} = {getattr(args, name)} must be >= 1")
    ds = _controller_map(cfg, PolicyController(load_policy(args.policy)), args.points, args.max_steps, args.threads)
    print(f"{args.points}x{args.points} pairs in {ds.attrs['seconds']:.1f} s: success "
          f"{ds.attrs['success_rate']:.3f}, mean steps to target {ds.attrs['mean_steps_to_target']:.2f}, "
          f"{ds.attrs['failed_simulations']} failed simulations")
    print(f"wrote {_write(ds, args.out, f'Policy {args.policy} on an x0 x x_T grid', raw)}")
    return 0


def _policy_card(args: argparse.Namespace) -> int:
    import shutil

    import torch

    from .io import git_commit, load_netcdf, write_text

    spec = torch.load(args.policy, map_location="cpu", weights_only=True)
    log, grid = load_netcdf(args.log), load_netcdf(args.grid)
    seconds = {k.removeprefix("seconds_"): float(v) for k, v in log.attrs.items() if k.startswith("seconds_")}
    card = {
        "policy": Path(args.out).with_suffix(".pt").name,
        "network": {"hidden_layers": spec["hidden_layers"], "activation": spec["activation"],
                    "action_low_bar": spec["action_low"], "action_high_bar": spec["action_high"]},
        "selection": spec["metadata"].get("selection"), "best_evaluation": spec["metadata"].get("best"),
        "training": {"env_steps": int(log.step[-1]), "episodes": int(log.sizes["episode"]),
                     "failed_simulations": int(log.failures[-1]), "seconds": seconds,
                     "git_commit": log.attrs.get("git_commit"), "created": log.attrs.get("created")},
        "grid_evaluation": {"points": int(grid.sizes["x0"]), "max_steps": int(grid.attrs["max_steps"]),
                            "success_rate": float(grid.attrs["success_rate"]),
                            "mean_steps_to_target": float(grid.attrs["mean_steps_to_target"])},
        "config": json.loads(log.attrs["config"]),
        "written_by": git_commit(),
    }
    out = Path(args.out)
    if Path(args.policy).resolve() != out.with_suffix(".pt").resolve():
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(args.policy, out.with_suffix(".pt"))
    written = write_text(out, json.dumps(card, indent=1) + "\n")
    print(f"wrote {written}")
    return 0


def _ablation_summary(args: argparse.Namespace) -> int:
    from .experiments.ablation import job_table, markdown_table, summary_table
    from .io import load_netcdf, write_text
    from .plots.learning_ablation import plot
    from .plots.style import save_figure

    raw, cfg = _config(args)
    entries, logs = [], {}
    for run, seed in cfg.ablation.jobs():
        folder = Path(args.results) / run / f"seed{seed}"
        log = load_netcdf(folder / "log.nc")
        entries.append((run, seed, log, load_netcdf(folder / "grid.nc")))
        logs.setdefault(run, []).append(log)
    jobs = job_table(entries)
    table = summary_table(jobs)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_name("jobs.csv"), jobs.to_dataframe().to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table, cfg.ablation.runs))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    for path in save_figure(plot(logs), args.figure, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _evaluation_controller(args: argparse.Namespace, cfg: Config, name: str):
    from .agents.policy import load_policy
    from .experiments.evaluation import make_controller
    from .io import load_netcdf

    policy = load_policy(args.policy) if name == "policy" else None
    push = None
    if name == "constant_push":
        if not args.push_scan:
            raise ParameterError("the constant push takes its amplitude from --push-scan "
                                 "(see bubblerep evaluate push-scan)")
        push = float(load_netcdf(args.push_scan).attrs["push_amplitude_bar"])
    return make_controller(name, cfg.system, cfg.solver, _env_settings(cfg, args.threads), cfg.evaluation,
                           policy=policy, push_amplitude_bar=push, threads=args.threads)


def _evaluate_map(args: argparse.Namespace) -> int:
    raw, cfg = _config(args)
    ev = cfg.evaluation
    points = ev.search_map_points if args.controller == "direct_search" else ev.map_points
    ds = _controller_map(cfg, _evaluation_controller(args, cfg, args.controller), points, ev.max_steps, args.threads)
    print(f"{args.controller}: {points}x{points} map, success {ds.attrs['success_rate']:.3f}, within 15 steps "
          f"{ds.attrs['success_within_15_steps']:.3f}, {ds.attrs['seconds']:.0f} s, "
          f"{1e3 * ds.attrs['seconds_per_decision']:.3f} ms per decision")
    print(f"wrote {_write(ds, args.out, f'Evaluation map of the {args.controller} controller (Fig. 5)', raw)}")
    return 0


def _evaluate_push_scan(args: argparse.Namespace) -> int:
    from .experiments.evaluation import push_scan

    raw, cfg = _config(args)
    ds = push_scan(cfg.system, cfg.solver, _env_settings(cfg, args.threads), cfg.evaluation)
    print(f"fastest constant push: {ds.attrs['fastest_amplitude_bar']} bar, {ds.attrs['fastest_cycles']} cycles")
    print(f"wrote {_write(ds, args.out, 'Constant push: cycles to the target against amplitude', raw)}")
    return 0


def _evaluate_case_study(args: argparse.Namespace) -> int:
    from .experiments.evaluation import CONTROLLERS, case_study

    raw, cfg = _config(args)
    controllers = {name: _evaluation_controller(args, cfg, name) for name in CONTROLLERS}
    ds = case_study(controllers, cfg.system, cfg.solver, _env_settings(cfg, args.threads), cfg.evaluation)
    for name, cycles in zip(ds.controller.values, ds.cycles_needed.values):
        print(f"{name}: {cycles} cycles")
    print(f"wrote {_write(ds, args.out, 'Case-study trajectories (Fig. 6) and the points of Fig. 7', raw)}")
    return 0


def _evaluate_table(args: argparse.Namespace) -> int:
    from .experiments.comparison import comparison_table, markdown_table
    from .io import load_netcdf, write_text

    maps = [load_netcdf(path) for path in args.maps]
    table = comparison_table(maps, load_netcdf(args.case_study))
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    print(table.to_string(index=False))
    return 0


def _velocity_map(args: argparse.Namespace) -> int:
    from .experiments.velocity_map import velocity_map
    from .io import load_netcdf

    raw, cfg = _config(args)
    settings = cfg.velocity_map if args.backend is None else type(cfg.velocity_map).from_dict(
        {**cfg.velocity_map.to_dict(), "backend": args.backend})
    case = load_netcdf(args.case_study)
    if not 1 <= args.point <= case.sizes["point"]:
        raise ParameterError(f"--point = {args.point} must be in [1, {case.sizes['point']}] (the case study's points)")
    point = case.sel(point=args.point)
    ds = velocity_map(cfg.system, cfg.solver, point.point_state.values, point.point_action.values,
                      float(case.attrs["x_target"]), int(case.attrs["step_cycles"]), settings,
                      threads=args.threads, progress=not args.no_progress)
    print(f"point {args.point}: {ds.attrs['cells']} cells on {ds.attrs['backend']} ({ds.attrs['device']}) in "
          f"{ds.attrs['compute_seconds']:.1f} s; optimum {ds.attrs['optimum_pa_bar']} bar, agent "
          f"{ds.attrs['agent_pa_bar']} bar; velocity {ds.attrs['optimum_velocity']:.3e} vs "
          f"{ds.attrs['agent_velocity']:.3e} lambda0/cycle; {ds.attrs['failed']} failed")
    print(f"wrote {_write(ds, args.out, f'Velocity map at case-study point {args.point} (Fig. 7)', raw)}")
    return 0


def _velocity_summary(args: argparse.Namespace) -> int:
    from .experiments.velocity_map import point_summary
    from .io import load_netcdf, write_text

    table = point_summary([load_netcdf(path) for path in args.maps])
    write_text(args.csv, table.to_csv(index=False, float_format="%.5g"))
    print(table.to_string(index=False))
    return 0


def _stage_times(args: argparse.Namespace) -> int:
    from .io import write_text
    from .stage_times import markdown_table, read_benchmarks

    rows = read_benchmarks(args.logs)
    if not rows:
        raise ParameterError(f"no *.benchmark.tsv under {args.logs}")
    table = markdown_table(rows)
    if args.out:
        print(f"wrote {write_text(args.out, table)}")
    else:
        print(table, end="")
    return 0


def _claims(args: argparse.Namespace) -> int:
    from .experiments.claims import evaluate_claims, markdown_table
    from .io import write_text

    table = evaluate_claims(args.results, args.benchmarks)
    write_text(args.csv, table.to_csv(index=False))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    counts = table["verdict"].value_counts().to_dict()
    print(", ".join(f"{v}: {n}" for v, n in counts.items()))
    return 0


def _sweep_logs(cfg: Config, results: str, runs=None) -> dict[str, list]:
    """run -> its seeds' training logs, read from RESULTS/{run}/seed{seed}/log.nc."""
    from .io import load_netcdf

    return {run: [load_netcdf(Path(results) / run / f"seed{seed}" / "log.nc") for seed in cfg.sweep.seeds_of(run)]
            for run in (runs or cfg.sweep.runs)}


def _sweep_summary(args: argparse.Namespace) -> int:
    from .experiments.sweep import markdown_table, summary_table
    from .io import write_text

    raw, cfg = _config(args)
    table = summary_table(_sweep_logs(cfg, args.results), cfg.figures.ema_alpha)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    return 0


def _sweep_figure(args: argparse.Namespace) -> int:
    from .experiments.sweep import best_runs, summary_table
    from .plots.style import save_figure

    raw, cfg = _config(args)
    logs = _sweep_logs(cfg, args.results)
    if args.figure == "fig3":
        from .plots.fig3 import plot

        fig = plot(logs, cfg.figures.ema_alpha)
    else:
        from .plots.fig4 import plot

        best = best_runs(summary_table(logs, cfg.figures.ema_alpha), by=cfg.figures.fig4_best_by)
        print(f"three best runs by {cfg.figures.fig4_best_by}: {', '.join(best)}")
        episode_limit = json.loads(logs[best[0]][0].attrs["config"])["env"]["max_episode_steps"]
        fig = plot({run: logs[run] for run in best}, cfg.figures.ema_alpha, episode_limit, cfg.figures.fig4_best_by)
    for path in save_figure(fig, args.out, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _sweep_case_study(args: argparse.Namespace) -> int:
    import shutil

    from .experiments.sweep import pick_case_study_seed
    from .io import atomic_path, write_text

    raw, cfg = _config(args)
    sweep = cfg.sweep
    if sweep.case_study_policy == "committed":
        source, selection = Path(args.committed), {"source": "committed", "policy": args.committed}
    else:
        logs = dict(zip(sweep.seeds_of(sweep.case_study), _sweep_logs(cfg, args.results, [sweep.case_study])[
            sweep.case_study]))
        seed = pick_case_study_seed(logs)
        source = Path(args.results) / sweep.case_study / f"seed{seed}" / "policy.pt"
        selection = {"source": "trained", "run": sweep.case_study, "seed": seed, "policy": str(source),
                     "rule": "the seed with the best evaluation during training (success, then fewer steps)",
                     "best_evaluation": {s: {k.removeprefix("best_"): float(v) for k, v in log.attrs.items()
                                             if k.startswith("best_")} for s, log in logs.items()}}
    if not source.is_file():
        raise ParameterError(f"case-study policy not found: {source}")
    with atomic_path(args.out, suffix=".pt") as tmp:
        shutil.copyfile(source, tmp)
    write_text(Path(args.out).with_suffix(".json"), json.dumps(selection, indent=1) + "\n")
    print(f"case-study policy: {source} -> {args.out}")
    return 0


def _schema(args: argparse.Namespace) -> int:
    import yaml

    from .config import json_schema

    text = yaml.safe_dump(json_schema(), sort_keys=False, width=100)
    if args.out:
        Path(args.out).write_text(text)
        print(f"wrote {args.out}")
    else:
        print(text, end="")
    return 0


FIGURES = {"fig1": "linear theory: field and drift directions (input: linear_theory.nc)",
           "fig2": "bifurcation diagrams (inputs: one bifurcation NetCDF per PA1)",
           "fig5": "evaluation maps, steps to the target (inputs: one evaluate-map NetCDF per controller)",
           "fig6": "case-study trajectories (input: the evaluate case-study NetCDF)",
           "push_scan": "constant push, cycles against amplitude (input: the push-scan NetCDF)",
           "fig7": "velocity maps at the case study's points (inputs: one velocity-map NetCDF per point)"}


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="bubblerep",
        description="Reproduce 'Position control of an acoustic cavitation bubble by reinforcement learning'.",
    )
    parser.add_argument("--version", action="version", version=f"bubblerep {__version__}")
    stages = parser.add_subparsers(dest="stage", required=True, metavar="STAGE", parser_class=_Parser)

    sim = stages.add_parser(
        "simulate",
        help="integrate one trajectory from rest and report where it went",
        description="Integrate one bubble from rest (R = R0, both velocities 0) at acoustic phase 0 for "
                    "N cycles of f0 at fixed pressure amplitudes. Exit status 1 if the integration failed.",
        epilog="example: bubblerep simulate --pa0 0.5 --pa1 0.3 --x0 0.1 --cycles 50 --json",
    )
    sim.add_argument("--pa0", type=float, default=0.0, metavar="BAR", help="amplitude at f0, bar (>= 0; default 0)")
    sim.add_argument("--pa1", type=float, default=0.0, metavar="BAR", help="amplitude at f1, bar (>= 0; default 0)")
    sim.add_argument("--x0", type=float, required=True, metavar="X_OVER_LAMBDA",
                     help="initial position x/lambda0, in [0, 0.5]")
    sim.add_argument("--cycles", type=int, required=True, metavar="N", help="acoustic cycles of f0 (>= 1)")
    sim.add_argument("--solver", choices=(*METHODS, "lsoda"),
                     help="rkck45: compiled adaptive Cash-Karp 4(5), the paper's method; dop853: compiled "
                          "Dormand-Prince 8(5,3); lsoda: SciPy solve_ivp, the paper's path (default: the "
                          "config's solver.method, rkck45)")
    sim.add_argument("--atol", type=float, help="absolute tolerance (default 1e-10)")
    sim.add_argument("--rtol", type=float, help="relative tolerance (default 1e-10)")
    _add_config_args(sim)
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    sim.add_argument("--out", metavar="FILE.nc", help="write the per-cycle trajectory as NetCDF")
    sim.set_defaults(func=_simulate)

    lin = stages.add_parser("linear-theory", help="Fig. 1 data: field profiles and linear drift (NetCDF)",
                            description="Linear theory of the two standing waves: pressure-amplitude profiles, "
                                        "antinodes, resonance radii, the drift velocity of each component.")
    _add_config_args(lin)
    lin.add_argument("--out", required=True, metavar="FILE.nc", help="where to write the Fig. 1 data")
    lin.set_defaults(func=_linear_theory)

    bif = stages.add_parser(
        "bifurcation", help="Fig. 2 data: mean positions over PA0 at one PA1 (NetCDF)",
        description="For each PA0 of bifurcation.pa0_* and each x0 of bifurcation.x0_over_lambda, start from "
                    "rest, discard bifurcation.transient_cycles cycles and record the per-cycle mean position "
                    "of the next bifurcation.recorded_cycles.",
        epilog="example: bubblerep bifurcation --config config/quick.yaml --pa1 0.1 --threads 2 --out b.nc")
    _add_config_args(bif)
    bif.add_argument("--pa1", type=float, metavar="BAR", help="the fixed amplitude at f1, bar")
    bif.add_argument("--threads", type=int, help="CPU threads (default: all)")
    bif.add_argument("--no-progress", action="store_true", help="no progress bar")
    bif.add_argument("--out", required=True, metavar="FILE.nc", help="where to write the diagram's data")
    bif.set_defaults(func=_bifurcation)

    plot = stages.add_parser("plot", help="render a figure from its NetCDF input(s) as PNG and PDF",
                             description="Render one figure: " + "; ".join(f"{k}: {v}" for k, v in FIGURES.items()))
    plot.add_argument("figure", choices=sorted(FIGURES))
    plot.add_argument("--input", nargs="+", required=True, metavar="FILE.nc", help="the figure's NetCDF input(s)")
    plot.add_argument("--out", required=True, metavar="STEM", help="output path without extension")
    _add_config_args(plot)
    plot.set_defaults(func=_plot)

    tr = stages.add_parser(
        "train", help="train DDPG on the position-control environment",
        description="Train DDPG (sections agent, training, env) on the batched environment; writes the "
                    "training log (NetCDF) and, with --policy-out, the trained actor.",
        epilog="example: bubblerep train --config config/quick.yaml --total-env-steps 2000 --log-out log.nc "
               "--policy-out policy.pt")
    _add_config_args(tr)
    tr.add_argument("--total-env-steps", type=int, metavar="N", help="override training.total_env_steps")
    tr.add_argument("--log-out", required=True, metavar="FILE.nc",
                    help="training log: per episode return, length, success, failure; per step losses")
    tr.add_argument("--policy-out", metavar="FILE.pt", help="the trained actor (see bubblerep policy act)")
    tr.add_argument("--checkpoint", metavar="FILE.pt", help="write checkpoints here (see --checkpoint-every)")
    tr.add_argument("--checkpoint-every", type=int, metavar="N",
                    help="override training.checkpoint_every_env_steps (0: only at the end)")
    tr.add_argument("--threads", type=int, metavar="N", help="numba threads of the batched env (env.threads)")
    resume = tr.add_mutually_exclusive_group()
    resume.add_argument("--resume", metavar="FILE.pt", help="continue from this checkpoint")
    resume.add_argument("--resume-if-exists", action="store_true",
                        help="continue from --checkpoint if that file exists (a restarted pipeline job)")
    tr.add_argument("--no-progress", action="store_true", help="no progress bar")
    tr.set_defaults(func=_train)

    pol = stages.add_parser("policy", help="use an exported policy")
    pol_stages = pol.add_subparsers(dest="policy_stage", required=True, metavar="ACTION", parser_class=_Parser)
    act = pol_stages.add_parser("act", help="print the action for one observation",
                                description="Observation [4 x_T, 4 x_t, 4 x_(t-1)] (x in lambda0) -> "
                                            "[PA0, PA1] in bar, as JSON.",
                                epilog="example: bubblerep policy act --policy p.pt --obs 0.8 0.4 0.4")
    act.add_argument("--policy", required=True, metavar="FILE.pt")
    act.add_argument("--obs", required=True, type=float, nargs="+", metavar="X")
    act.set_defaults(func=_policy_act)
    grid = pol_stages.add_parser(
        "grid", help="play the policy deterministically from every (x0, x_T) of a grid",
        description="One episode from rest per pair of an N x N grid over the env window, all pairs batched; "
                    "writes success, steps and cycles to the target, final distance and failures (NetCDF).",
        epilog="example: bubblerep policy grid --policy p.pt --config config/config.yaml --points 21 "
               "--max-steps 15 --out grid.nc")
    grid.add_argument("--policy", required=True, metavar="FILE.pt")
    _add_config_args(grid)
    grid.add_argument("--points", type=int, default=21, metavar="N", help="grid points per axis (default 21)")
    grid.add_argument("--max-steps", type=int, default=15, metavar="M", help="actions per episode (default 15)")
    grid.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    grid.add_argument("--out", required=True, metavar="FILE.nc")
    grid.set_defaults(func=_policy_grid)

    card = pol_stages.add_parser(
        "card", help="ship a policy: copy it beside a JSON card of its settings, training and grid score",
        description="Copies --policy to OUT.pt and writes OUT.json: network, selection, training summary "
                    "(from the training log), grid score (from a policy-grid file) and the run's config.",
        epilog="example: bubblerep policy card --policy results/paper/ablation/RUN/seed1/policy.pt "
               "--log .../log.nc --grid .../grid.nc --out models/case_study_policy.json")
    card.add_argument("--policy", required=True, metavar="FILE.pt")
    card.add_argument("--log", required=True, metavar="FILE.nc", help="its training log")
    card.add_argument("--grid", required=True, metavar="FILE.nc", help="its policy-grid evaluation")
    card.add_argument("--out", required=True, metavar="FILE.json")
    card.set_defaults(func=_policy_card)

    abl = stages.add_parser(
        "ablation-summary", help="summarise the learning ablation: CSV tables and the learning-curve figure",
        description="Reads RESULTS/{run}/seed{seed}/log.nc and grid.nc for every job of the config's ablation "
                    "section; writes the per-run table (CSV, and as Markdown beside it), jobs.csv, and the figure.")
    _add_config_args(abl)
    abl.add_argument("--results", required=True, metavar="DIR", help="the ablation's results folder")
    abl.add_argument("--csv", required=True, metavar="FILE.csv", help="per-run summary")
    abl.add_argument("--figure", required=True, metavar="STEM", help="figure path without extension")
    abl.set_defaults(func=_ablation_summary)

    ev = stages.add_parser("evaluate", help="the controllers: evaluation map (Fig. 5), case study (Fig. 6), table",
                           description="Controllers: policy (the trained actor), constant_push (the paper's naive "
                                       "approach), linear_feedback (linear theory), direct_search (one-step "
                                       "simulated search). Settings: config section evaluation.")
    ev_stages = ev.add_subparsers(dest="evaluate_stage", required=True, metavar="ACTION", parser_class=_Parser)
    ev_map = ev_stages.add_parser(
        "map", help="one controller from every (x0, x_T) of the map, all cells batched (NetCDF)",
        epilog="example: bubblerep evaluate map --controller policy --policy models/case_study_policy.pt "
               "--config config/quick.yaml --out map.nc")
    ev_map.add_argument("--controller", required=True,
                        choices=("policy", "constant_push", "linear_feedback", "direct_search"))
    ev_map.add_argument("--out", required=True, metavar="FILE.nc")
    ev_map.set_defaults(func=_evaluate_map)
    ev_scan = ev_stages.add_parser("push-scan", help="constant push on the case study: cycles against amplitude")
    ev_scan.add_argument("--out", required=True, metavar="FILE.nc")
    ev_scan.set_defaults(func=_evaluate_push_scan)
    ev_case = ev_stages.add_parser("case-study", help="every controller from the case study's start to its target, "
                                                      "and the states of Fig. 7's points on the policy's run")
    ev_case.add_argument("--out", required=True, metavar="FILE.nc")
    ev_case.set_defaults(func=_evaluate_case_study)
    for sub in (ev_map, ev_scan, ev_case):
        _add_config_args(sub)
        sub.add_argument("--policy", metavar="FILE.pt", help="the trained policy (controller policy)")
        sub.add_argument("--push-scan", metavar="FILE.nc", help="the push scan (its fastest amplitude)")
        sub.add_argument("--threads", type=int, metavar="N", help="numba threads")
    ev_table = ev_stages.add_parser("table", help="per controller: success, steps, cycles, failures, cost (CSV, MD)")
    ev_table.add_argument("--maps", nargs="+", required=True, metavar="MAP.nc")
    ev_table.add_argument("--case-study", required=True, metavar="CASE.nc")
    ev_table.add_argument("--csv", required=True, metavar="FILE.csv")
    ev_table.set_defaults(func=_evaluate_table)

    vm = stages.add_parser(
        "velocity-map", help="Fig. 7 data: one-step velocity over a PA0 x PA1 grid from a case-study point",
        description="From the state of a case-study point (bubblerep evaluate case-study), integrate one "
                    "environment step at every (PA0, PA1) of the velocity_map grid, on the CPU threads or on a "
                    "CUDA GPU (velocity_map.backend); the agent's own action is simulated too.",
        epilog="example: bubblerep velocity-map --case-study case.nc --point 1 --threads 2 --out point1.nc")
    _add_config_args(vm)
    vm.add_argument("--case-study", required=True, metavar="CASE.nc")
    vm.add_argument("--point", type=int, required=True, metavar="K", help="the point, 1-4")
    vm.add_argument("--threads", type=int, metavar="N", help="CPU threads (cpu backend)")
    vm.add_argument("--backend", choices=("auto", "cpu", "cuda"), help="override velocity_map.backend")
    vm.add_argument("--no-progress", action="store_true", help="no progress bar")
    vm.add_argument("--out", required=True, metavar="FILE.nc")
    vm.set_defaults(func=_velocity_map)
    vms = stages.add_parser("velocity-summary", help="per point: the agent against the optimum, robustness (CSV)")
    vms.add_argument("--maps", nargs="+", required=True, metavar="POINT.nc", help="the maps, point 1 first")
    vms.add_argument("--csv", required=True, metavar="FILE.csv")
    vms.set_defaults(func=_velocity_summary)

    sweep = stages.add_parser(
        "sweep", help="the training sweep (Figs. 3-4): summary table, figures, the case-study policy",
        description="Reads RESULTS/{run}/seed{seed}/log.nc for every job of the config's sweep section.")
    sweep_stages = sweep.add_subparsers(dest="sweep_stage", required=True, metavar="ACTION", parser_class=_Parser)
    summ = sweep_stages.add_parser(
        "summary", help="per run: final EMA return and length, late success, cost, the paper's finding",
        epilog="example: bubblerep sweep summary --config config/config.yaml --results results/paper/train "
               "--csv summary.csv")
    summ.set_defaults(func=_sweep_summary)
    summ.add_argument("--csv", required=True, metavar="FILE.csv", help="the table (also written as FILE.md)")
    figs = sweep_stages.add_parser(
        "plot", help="fig3 (EMA return, ReLU and Tanh panels) or fig4 (EMA length of the three best runs)")
    figs.add_argument("figure", choices=("fig3", "fig4"))
    figs.add_argument("--out", required=True, metavar="STEM", help="output path without extension")
    figs.set_defaults(func=_sweep_figure)
    case = sweep_stages.add_parser(
        "case-study", help="the policy every later stage uses (sweep.case_study, sweep.case_study_policy)",
        description="trained: copies the case-study run's policy from the seed with the best evaluation during "
                    "training; committed: copies --committed. Writes OUT and OUT.json (what was chosen, why).")
    case.add_argument("--committed", default="models/case_study_policy.pt", metavar="FILE.pt",
                      help="the shipped policy (default models/case_study_policy.pt)")
    case.add_argument("--out", required=True, metavar="FILE.pt")
    case.set_defaults(func=_sweep_case_study)
    for sub in (summ, figs, case):
        _add_config_args(sub)
        sub.add_argument("--results", required=True, metavar="DIR", help="the sweep's results folder")

    st = stages.add_parser("stage-times", help="the stage-time table (Markdown) from Snakemake's benchmark files",
                           description="Reads LOGS/**/*.benchmark.tsv (every rule's benchmark: file) and prints one "
                                       "row per job with wall time, CPU time and peak memory, subtotals per stage.",
                           epilog="example: bubblerep stage-times --logs logs/paper")
    st.add_argument("--logs", required=True, metavar="DIR", help="a run's log folder, e.g. logs/paper")
    st.add_argument("--out", metavar="FILE.md", help="write here instead of printing")
    st.set_defaults(func=_stage_times)

    cl = stages.add_parser("claims", help="every claim of the paper against ours: CSV and Markdown",
                           description="Reads the run's results (linear theory, bifurcation, sweep summary, "
                                       "evaluation, velocity maps) and the benchmark records; one row per claim: "
                                       "paper value, ours, criterion, verdict (reproduced / differs / not computed).",
                           epilog="example: bubblerep claims --results results/paper --benchmarks benchmarks/results "
                                  "--csv results/paper/claims.csv")
    cl.add_argument("--results", required=True, metavar="DIR", help="a run's results folder")
    cl.add_argument("--benchmarks", default="benchmarks/results", metavar="DIR", help="the benchmark records")
    cl.add_argument("--csv", required=True, metavar="FILE.csv", help="the table (also written as FILE.md)")
    cl.set_defaults(func=_claims)

    schema = stages.add_parser("schema", help="print (or write) the config's JSON schema, as YAML",
                               description="The schema Snakemake validates the config with, generated from "
                                           "the parameter classes: bubblerep schema --out "
                                           "workflow/schemas/config.schema.yaml")
    schema.add_argument("--out", metavar="FILE.yaml", help="write here instead of printing")
    schema.set_defaults(func=_schema)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, FileNotFoundError) as exc:
        print(f"bubblerep {args.stage}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
