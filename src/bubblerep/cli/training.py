"""The training stage (workflow/rules/training.smk): ``train``, and the exported policy: ``policy act``,
``policy card``, ``policy select``, ``policy ship``, ``policy episodes`` (a policy is scored by ``evaluate
policy-grid`` and ``policy-speed``)."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from ..params import ParameterError
from .common import Parser, add_config_args, add_selection_args, env_settings, load_config, write_dataset


def _training_env(args: argparse.Namespace, raw, cfg, training, autoreset: dict):
    """The batched environment a run trains on: one bubble (with the randomisation), or with ``--two-bubbles``
    the pair of the two_bubbles section."""
    if not args.two_bubbles:
        from ..envs.vector_env import BubblePositionVectorEnv

        return BubblePositionVectorEnv(training.num_envs, cfg.system, cfg.solver, env_settings(cfg, args.threads),
                                       randomization=cfg.randomization, **autoreset)
    from ..envs import two_bubble_config_objects
    from ..envs.two_bubble_env import TwoBubblePositionVectorEnv

    if training.eval_radii_um or args.demonstrations:
        raise ParameterError("--two-bubbles: the pair's radii are the task's (no training.eval_radii_um) and the "
                             "demonstrations are one bubble's (no --demonstrations)")
    system, solver, _, task = two_bubble_config_objects(raw)
    return TwoBubblePositionVectorEnv(training.num_envs, system, solver, env_settings(cfg, args.threads), task,
                                      **autoreset)


def _train(args: argparse.Namespace) -> int:
    from ..agents.settings import SB3_ALGORITHMS

    raw, cfg = load_config(args)
    overrides = {k: v for k, v in (("total_env_steps", args.total_env_steps),
                                   ("checkpoint_every_env_steps", args.checkpoint_every)) if v is not None}
    training = type(cfg.training).from_dict({**cfg.training.to_dict(), **overrides})
    raw = {**raw, "training": training.to_dict()}
    sb3 = cfg.agent.algorithm in SB3_ALGORITHMS
    if sb3:  # Stable-Baselines3 resets an ended episode in the step that ended it
        from gymnasium.vector import AutoresetMode

        from ..agents.sb3_train import policy_output
        from ..agents.sb3_train import train_sb3 as train
        autoreset = {"autoreset_mode": AutoresetMode.SAME_STEP}
    else:
        from ..agents.train import train
        autoreset = {}
    env = _training_env(args, raw, cfg, training, autoreset)
    resume = args.resume
    if args.resume_if_exists:
        if not args.checkpoint:
            raise ParameterError("--resume-if-exists needs --checkpoint")
        if Path(args.checkpoint).is_file():
            resume = args.checkpoint
            print(f"resuming from {resume}")
    extra = {}
    if args.demonstrations:
        from ..experiments.training.demonstrations import transitions
        from ..io import load_netcdf

        extra["demonstrations"] = transitions(load_netcdf(args.demonstrations))
    start = time.perf_counter()
    result = train(env, cfg.agent, training, checkpoint=args.checkpoint, resume=resume,
                   progress=not args.no_progress, **extra)
    log = result.log
    print(f"{training.total_env_steps} environment steps in {time.perf_counter() - start:.1f} s; "
          f"{log.sizes['episode']} episodes, {int(log.failures[-1]) if log.sizes['step'] else 0} failed simulations")
    title = f"{cfg.agent.algorithm.upper()} training log"
    print(f"wrote {write_dataset(log, args.log_out, title, raw, seed=training.seed)}")
    if result.best is not None:
        print(f"best evaluation at step {result.best['step']}: success {result.best['success']:.3f}, "
              f"mean steps {result.best['mean_steps']:.2f}")
    if args.policy_out:
        _write_trained_policy(args.policy_out, result, cfg, raw, training, policy_output(cfg.agent) if sb3 else "tanh")
    return 0


def _write_trained_policy(path, result, cfg, raw, training, output: str) -> None:
    """The trained policy's file (the best or the last weights); a recurrent policy's, which the portable inference
    cannot play, holds its last SB3 model (:func:`~bubblerep.agents.policy.write_recurrent_model`)."""
    from ..agents.policy import write_policy, write_recurrent_model

    if result.actor is None:
        print(f"wrote {write_recurrent_model(path, result.model, {'config': raw, 'best': result.best})} "
              "(the last model: a recurrent policy, which the portable inference does not play)")
        return
    selection = training.policy_selection
    actor = result.actor
    low, high = (actor.action_bias - actor.action_scale).cpu(), (actor.action_bias + actor.action_scale).cpu()
    meta = {"config": raw, "selection": selection, "best": result.best}
    written = write_policy(path, obs_dim=actor.net[0].in_features, act_dim=actor.net[-1].out_features,
                           hidden_layers=cfg.agent.hidden_layers, activation=cfg.agent.activation,
                           action_low=low.numpy(), action_high=high.numpy(),
                           state_dict=result.export_state(selection), metadata=meta, output=output)
    print(f"wrote {written} ({selection} policy)")


def _demonstrations(args: argparse.Namespace) -> int:
    from ..experiments.training.demonstrations import demonstrations

    raw, cfg = load_config(args)
    ds = demonstrations(cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.training.demonstration_episodes,
                        cfg.evaluation.search_candidates, cfg.training.demonstration_seed, threads=args.threads)
    print(f"{ds.sizes['transition']} transitions from {ds.attrs['episodes']} episodes "
          f"({ds.attrs['successes']} reached) in {ds.attrs['seconds']:.1f} s")
    print(f"wrote {write_dataset(ds, args.out, 'Demonstrations of the direct search', raw)}")
    return 0


def _register_demonstrations(stages) -> None:
    demos = stages.add_parser(
        "demonstrations", help="the direct search's transitions, to start a replay buffer with",
        description="Plays the direct search (evaluation.search_candidates per amplitude, one step ahead from the "
                    "true state) from training.demonstration_episodes uniform random (x0, x_T) pairs of the window, "
                    "from rest, until each reaches its target or the episode's limit; writes every step as a "
                    "transition (observation, action, reward, next observation, terminated, success) with its "
                    "cost in seconds, for training.demonstrations: direct_search.",
        epilog="example: bubblerep demonstrations --config config/config.yaml --threads 2 --out demos.nc")
    add_config_args(demos)
    demos.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    demos.add_argument("--out", required=True, metavar="FILE.nc")
    demos.set_defaults(func=_demonstrations)


def _policy_act(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..envs.bubble_env import spaces
    from ..envs.settings import EnvSettings

    policy = load_policy(args.policy)
    obs = np.array(args.obs, np.float32)
    space = spaces(EnvSettings.from_dict(policy.config.get("env")))[0]
    if obs.shape == space.shape and np.isfinite(obs).all() and not space.contains(obs):
        raise ParameterError(f"observation {args.obs} is outside the policy's observation space [{space.low[0]:g}, "
                             f"{space.high[0]:g}] (env.observation_scale x the window in lambda0): the policy "
                             f"never saw such a state")
    try:
        action = policy(obs)
    except ValueError as exc:
        raise ParameterError(str(exc)) from None
    print(json.dumps({"obs": args.obs, "action": action.tolist()}))
    return 0


def _policy_card(args: argparse.Namespace) -> int:
    import dataclasses

    from ..agents.policy_card import write_card
    from ..experiments.evaluate.evaluation_map import map_summary
    from ..io import load_netcdf

    scored = load_netcdf(args.grid)
    if "config" in scored.dims:  # a two-bubble policy: its play of the task's fixed sample
        from ..experiments.two_bubbles.sample import play_summary

        grid = play_summary(scored)
    else:
        grid = dataclasses.asdict(map_summary(scored))
    card = write_card(args.policy, load_netcdf(args.log), grid, args.out, args.robustness, args.robustness_policy)
    print(f"wrote {card}")
    return 0


def _policy_episodes(args: argparse.Namespace) -> int:
    from ..experiments.training.jobs import episode_log
    from ..io import load_netcdf, write_netcdf

    print(f"wrote {write_netcdf(episode_log(load_netcdf(args.log)), args.out, compress=True)}")
    return 0


def _policy_select(args: argparse.Namespace) -> int:
    from ..experiments.training.selection import select_policy

    select_policy(args.log, args.committed, args.run, args.out)
    return 0


def _register_select(pol_stages) -> None:
    select = pol_stages.add_parser(
        "select", help="choose a run's policy among its seeds: the best evaluation during training, or a shipped one",
        description="Copies the policy of the seed whose best evaluation during training was best (highest success, "
                    "then fewest steps; each seed's policy.pt beside its log), or --committed, to OUT; writes "
                    "OUT.json (what was chosen, why).",
        epilog="example: bubblerep policy select --run universal --log results/paper/robustness/universal/seed1/"
               "log.nc results/paper/robustness/universal/seed2/log.nc --out results/paper/universal/policy.pt")
    add_selection_args(select)
    select.set_defaults(func=_policy_select)


def _policy_ship(args: argparse.Namespace) -> int:
    from ..experiments.training.jobs import ship_finished

    runs, out = Path(args.runs), Path(args.out)
    jobs = [(source, out / source.relative_to(runs), True) for source in sorted(runs.glob("*/seed*"))]
    print(f"{ship_finished(jobs)} finished jobs newly shipped to {out}")
    return 0


def _register_ship(pol_stages) -> None:
    ship = pol_stages.add_parser(
        "ship", help="copy a study's finished training jobs to commit: per-episode logs, policies, cards",
        description="For every RUN/seedK under --runs whose job finished (log.nc and policy.pt), writes "
                    "OUT/RUN/seedK/episodes.nc (the log's per-episode part, with trained_on: this machine's CPU "
                    "and torch capability), policy.pt and its card policy.json; a job shipped already is left as "
                    "it is.",
        epilog="example: bubblerep policy ship --runs results/paper/robustness --out docs/universal/study")
    ship.add_argument("--runs", required=True, metavar="DIR", help="the study's results folder (RUN/seedK/)")
    ship.add_argument("--out", required=True, metavar="DIR", help="where to ship them")
    ship.set_defaults(func=_policy_ship)


def _register_episodes(pol_stages) -> None:
    episodes = pol_stages.add_parser(
        "episodes", help="a training log's per-episode and evaluation part, to commit beside a shipped policy",
        description="Writes the training log without its per-step series (losses, throughput), compressed: the "
                    "episodes and the evaluations during training (at each exact R0 where the run had "
                    "training.eval_radii_um), about a tenth of the log; what a shipped policy's figures read.",
        epilog="example: bubblerep policy episodes --log results/paper/robustness/universal/seed1/log.nc "
               "--out models/universal_training/seed1.nc")
    episodes.add_argument("--log", required=True, metavar="FILE.nc", help="a training log")
    episodes.add_argument("--out", required=True, metavar="FILE.nc", help="its per-episode part")
    episodes.set_defaults(func=_policy_episodes)


def _policy_actions(stages):
    """The ``policy`` command's parser, with its examples; returns its actions' subparsers."""
    pol = stages.add_parser(
        "policy", help="use an exported policy", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Use an exported policy (a .pt file with its settings: models/*.pt, or a training job's\n"
                    "policy.pt): act, ship it with a card, choose among seeds, ship a study's jobs.",
        epilog="examples:\n"
               "  bubblerep policy act --policy models/case_study_policy.pt --obs 0.8 0.4 0.4\n"
               "  bubblerep evaluate policy-grid --policy models/case_study_policy.pt --config config/config.yaml \\\n"
               "      --points 21 --max-steps 15 --out grid.nc\n"
               "  bubblerep policy card --help")
    return pol.add_subparsers(dest="policy_stage", required=True, metavar="ACTION", parser_class=Parser)


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    tr = stages.add_parser(
        "train", help="train an agent (DDPG, TD3, or SB3's PPO, SAC, TD3, RecurrentPPO) on the control problem",
        description="Train agent.algorithm (sections agent, training, env) on the batched environment: DDPG or "
                    "TD3 in-house, or with the sb3 extra Stable-Baselines3's sb3_td3, sac, ppo, recurrent_ppo; "
                    "writes the training log (NetCDF) and, with --policy-out, the trained actor. With "
                    "--two-bubbles the environment is the two-bubble task (bubblerep/TwoBubblePosition-v0, "
                    "the two_bubbles section), evaluated on training.eval_grid_points^2 configurations drawn "
                    "from two_bubbles.validation_seed.",
        epilog="example: bubblerep train --config config/quick.yaml --total-env-steps 2000 --log-out log.nc "
               "--policy-out policy.pt")
    add_config_args(tr)
    tr.add_argument("--total-env-steps", type=int, metavar="N", help="override training.total_env_steps")
    tr.add_argument("--log-out", required=True, metavar="FILE.nc",
                    help="training log: per episode return, length, success, failure; per step losses")
    tr.add_argument("--policy-out", metavar="FILE.pt", help="the trained actor (see bubblerep policy act)")
    tr.add_argument("--checkpoint", metavar="FILE.pt", help="write checkpoints here (see --checkpoint-every)")
    tr.add_argument("--checkpoint-every", type=int, metavar="N",
                    help="override training.checkpoint_every_env_steps (0: only at the end)")
    tr.add_argument("--threads", type=int, metavar="N", help="numba threads of the batched env (env.threads)")
    tr.add_argument("--two-bubbles", action="store_true",
                    help="train on two coupled bubbles (the two_bubbles section) instead of one")
    tr.add_argument("--demonstrations", metavar="FILE.nc",
                    help="the direct search's transitions (bubblerep demonstrations), for "
                         "training.demonstrations: direct_search")
    resume = tr.add_mutually_exclusive_group()
    resume.add_argument("--resume", metavar="FILE.pt", help="continue from this checkpoint")
    resume.add_argument("--resume-if-exists", action="store_true",
                        help="continue from --checkpoint if that file exists (a restarted pipeline job)")
    tr.add_argument("--no-progress", action="store_true", help="no progress bar")
    tr.set_defaults(func=_train)
    _register_demonstrations(stages)

    pol_stages = _policy_actions(stages)
    act = pol_stages.add_parser("act", help="print the action for one observation",
                                description="Observation [4 x_T, 4 x_t, 4 x_(t-1)] (x in lambda0) -> "
                                            "[PA0, PA1] in bar, as JSON.",
                                epilog="example: bubblerep policy act --policy p.pt --obs 0.8 0.4 0.4")
    act.add_argument("--policy", required=True, metavar="FILE.pt", help="an exported policy (models/*.pt)")
    act.add_argument("--obs", required=True, type=float, nargs="+", metavar="X",
                     help="the observation: scale x target, scale x now, scale x one step before (scale "
                          "env.observation_scale, 4 in the paper config; x in lambda0, within the env window)")
    act.set_defaults(func=_policy_act)

    card = pol_stages.add_parser(
        "card", help="ship a policy: copy it beside a JSON card of its settings, training and grid score",
        description="Copies --policy to OUT.pt and writes OUT.json: network, selection, training summary "
                    "(from the training log), grid score (from a policy-grid file) and the run's config.",
        epilog="example: bubblerep policy card --policy results/paper/ablation/RUN/seed1/policy.pt "
               "--log .../log.nc --grid .../grid.nc --out models/case_study_policy.json")
    card.add_argument("--policy", required=True, metavar="FILE.pt", help="the exported policy to ship")
    card.add_argument("--log", required=True, metavar="FILE.nc", help="its training log")
    card.add_argument("--grid", required=True, metavar="FILE.nc",
                      help="its policy-grid evaluation (a two-bubble policy: its two-bubbles play of the sample)")
    card.add_argument("--robustness", metavar="SUMMARY.csv",
                      help="the robustness stage's summary: the card gets the policy's success under every condition")
    card.add_argument("--robustness-policy", default="universal", metavar="NAME",
                      help="the policy's name in that summary (default universal)")
    card.add_argument("--out", required=True, metavar="FILE.json", help="the card; the policy is copied to FILE.pt")
    card.set_defaults(func=_policy_card)
    _register_select(pol_stages)
    _register_episodes(pol_stages)
    _register_ship(pol_stages)

