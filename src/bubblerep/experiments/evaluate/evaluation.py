"""The evaluation stage: the controllers built from the config, the constant-push scan, the case study.

Each function returns an xarray Dataset; the evaluation map itself is
:func:`bubblerep.experiments.evaluate.evaluation_map.evaluation_map`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr
from gymnasium.vector import AutoresetMode

from ...agents.evaluate import evaluate_pairs
from ...controllers import ConstantPush, DirectSearch, LinearFeedback, PolicyController, TimedController
from ...controllers.constant_push import RULES
from ...envs.vector_env import BubblePositionVectorEnv
from ...io import cf_attrs
from .ensemble import play_ensemble
from .settings import ConstantPushSettings, EvaluationSettings

CONTROLLERS = ("policy", "constant_push", "linear_feedback", "direct_search")


def make_controller(name: str, system, solver, env_settings, evaluation: EvaluationSettings, *, policy=None,
                    push_amplitude_bar: float | None = None, push: ConstantPushSettings | None = None,
                    threads: int | None = None):
    """The controller ``name`` (one of :data:`CONTROLLERS`) with the config's settings.

    Args:
        name: ``policy``, ``direct_search``, ``constant_push`` or ``linear_feedback``.
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section.
        policy: the loaded policy (for ``policy``).
        push_amplitude_bar: the constant push's amplitude, bar (from the push scan).
        push: the ``constant_push`` section.
        threads: numba threads of the controllers that simulate (the direct search).

    Returns:
        a callable (batched observations, simulation state) -> actions in bar.
    """
    if name == "policy":
        if policy is None:
            raise ValueError("the policy controller needs a policy")
        return PolicyController(policy)
    if name == "constant_push":
        if push_amplitude_bar is None:
            raise ValueError("the constant push needs its amplitude (the scan's fastest)")
        push = push or ConstantPushSettings()
        return ConstantPush(system, push_amplitude_bar, push.rule, push.component)
    if name == "linear_feedback":
        return LinearFeedback(system, evaluation.linear_pa_max_bar, env_settings.step_cycles,
                              env_settings.success_tolerance_over_lambda)
    if name == "direct_search":
        return DirectSearch(system, solver, evaluation.search_candidates,
                            (env_settings.pa_min_bar, env_settings.pa_max_bar), env_settings.step_cycles, threads)
    raise ValueError(f"unknown controller {name!r}; one of {', '.join(CONTROLLERS)}")


def push_scan(system, solver, env_settings, evaluation: EvaluationSettings,
              push: ConstantPushSettings | None = None) -> xr.Dataset:
    """Cycles from the case study's start to its target under a constant push, per rule and amplitude.

    Both rules of :mod:`bubblerep.controllers.constant_push` run over the same amplitudes (one batch each);
    ``push_amplitude_bar`` is the amplitude the configured rule's controller then uses: its fastest, or
    (none arriving) the closest.

    Args:
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section (the case study's start, target and step limit).
        push: the ``constant_push`` section (rule and amplitudes).

    Returns:
        dims (rule, amplitude): cycles to the target and final distance; attributes ``configured_rule``,
        ``push_amplitude_bar`` and the case's start, target, tolerance and step limit.
    """
    push = push or ConstantPushSettings()
    amps = evaluation.push_grid_bar
    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    x0, x_target = evaluation.case_x0_over_lambda, evaluation.case_x_target_over_lambda
    results = [evaluate_pairs(ConstantPush(system, amps, rule, push.component), env, np.full(amps.size, x0),
                              np.full(amps.size, x_target), evaluation.push_max_steps) for rule in RULES]
    success = np.array([r.success for r in results])
    cycles = np.where(success, np.array([r.steps for r in results]) * env_settings.step_cycles, -1)
    final_distance = np.array([r.final_distance for r in results])
    fastest = np.where(success.any(axis=1), np.where(success, cycles, np.iinfo(cycles.dtype).max).argmin(axis=1), -1)
    configured = RULES.index(push.rule)
    chosen = fastest[configured] if fastest[configured] >= 0 else int(np.argmin(final_distance[configured]))
    # each rule's fastest push again as an ensemble of starts (one trajectory is one draw where the drive is chaotic)
    members, spacing = evaluation.case_ensemble_members, evaluation.case_ensemble_spacing_over_lambda
    ensemble_cycles = np.full((len(RULES), members), -1)
    for r, rule in enumerate(RULES):
        if fastest[r] >= 0:
            e = play_ensemble(ConstantPush(system, amps[fastest[r]], rule, push.component), env, x0, x_target,
                              evaluation.push_max_steps, members, spacing)
            ensemble_cycles[r] = e.cycles_to_target(env_settings.step_cycles)
    dims = ("rule", "amplitude")
    return xr.Dataset(
        {"success": (dims, success.astype(np.int8), cf_attrs("1", "target reached (1) or not (0)")),
         "cycles": (dims, cycles, cf_attrs("acoustic cycles", "cycles to the target (steps x step_cycles); -1: not")),
         "final_distance": (dims, final_distance, cf_attrs("lambda0", "|x - x_T| at the end")),
         "failed": (dims, np.array([r.failed for r in results]).astype(np.int8), cf_attrs("1", "a simulation failed")),
         "fastest_amplitude_bar": ("rule", np.where(fastest >= 0, amps[fastest], np.nan),
                                   cf_attrs("bar", "the amplitude that arrives first; NaN: none arrives")),
         "fastest_cycles": ("rule", np.where(fastest >= 0, cycles[np.arange(len(RULES)), fastest], -1),
                            cf_attrs("acoustic cycles", "cycles of the fastest push; -1: none arrives")),
         "fastest_ensemble_cycles": (("rule", "member"), ensemble_cycles,
                                     cf_attrs("acoustic cycles", "the fastest push from each ensemble member's start "
                                                           "(x0 + member spacing); -1: not reached or none arrives"))},
        coords={"rule": ("rule", list(RULES)), "member": ("member", np.arange(members)),
                "amplitude": ("amplitude", amps, cf_attrs("bar", "constant amplitude of the pushing component"))},
        attrs={"x0": x0, "x_target": x_target, "max_steps": evaluation.push_max_steps,
               "step_cycles": env_settings.step_cycles, "tolerance": env_settings.success_tolerance_over_lambda,
               "component": push.component, "configured_rule": push.rule,
               "push_amplitude_bar": float(amps[chosen]), "ensemble_spacing_over_lambda": spacing},
    )


def run_episode(controller, system, solver, env_settings, x0: float, x_target: float, max_steps: int) -> dict:
    """One episode with one controller, recorded per step. Ends at success, failure or ``max_steps``.

    Args:
        controller: (batched observations, simulation state) -> actions in bar.
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        x0, x_target: start and target, λ0.
        max_steps: the step limit.

    Returns:
        ``start`` (steps, 6) the state and time at each step's start (:data:`STATE_COMPONENTS`), ``action``
        (steps, 2) bar, ``x_cycles`` the per-cycle mean positions (λ0), ``success``, ``failed``, ``steps``
        and ``seconds_per_decision`` (the controller's own time).
    """
    env = BubblePositionVectorEnv(1, system, solver, env_settings, max_episode_steps=max_steps,
                                  autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(seed=0, options={"x0": x0, "x_target": x_target})
    starts, actions, x_cycles = [], [], []
    success = failed = False
    timed = TimedController(controller)
    for _ in range(max_steps):
        state = env.simulation_state()
        action = np.asarray(timed(obs, state), float)
        starts.append(np.concatenate([state["y"][0], [state["tau"][0], state["h"][0]]]))
        obs, _, terminated, truncated, info = env.step(action.astype(np.float32))
        actions.append(info["pa_bar"][0])
        x_cycles.append(info["x_mean_cycles"][0])
        success, failed = bool(info["success"][0]), bool(info["failed"][0])
        if terminated[0] or truncated[0]:
            break
    return {"start": np.array(starts), "action": np.array(actions), "x_cycles": np.concatenate(x_cycles),
            "success": success, "failed": failed, "steps": len(actions),
            "seconds_per_decision": timed.seconds / len(actions)}


STATE_COMPONENTS = ["R/R0", "d(R/R0)/dtau", "x/lambda0", "d(x/lambda0)/dtau", "tau", "h"]


def point_steps(points_at_steps, n_steps: int) -> list[int]:
    """The steps whose starts are Fig. 7's points on one run.

    Args:
        points_at_steps: ``evaluation.case_points_at_steps``: from 1, or negative from the end (-1: the last step).
        n_steps: the run's steps.

    Returns:
        the steps, from 1; a point past the run's end falls on its last step's start.
    """
    return [min(max(s if s > 0 else n_steps + 1 + s, 1), n_steps) for s in points_at_steps]


def _ensemble_steps(ensembles) -> int:
    return max(int(e.steps.max()) for e in ensembles.values())


def ensemble_coords(ensembles, cycles: int) -> dict:
    """The case study's ensemble coordinates.

    Args:
        ensembles: controller name -> :func:`~bubblerep.experiments.evaluate.ensemble.play_ensemble`'s outcome.
        cycles: cycles per step.

    Returns:
        ``member``, and the per-cycle and per-step axes of the longest member.
    """
    steps = _ensemble_steps(ensembles)
    members = next(iter(ensembles.values())).x0.size
    return {"member": ("member", np.arange(members)),
            "ensemble_cycle": ("ensemble_cycle", np.arange(1, steps * cycles + 1),
                               cf_attrs("1", "acoustic cycle (end)")),
            "case_step": ("case_step", np.arange(1, steps + 1))}


def ensemble_variables(ensembles, evaluation: EvaluationSettings, cycles: int) -> dict:
    """The case study's ensemble variables: per controller and member the cycles needed and the positions, each
    controller's unperturbed member step by step, and on the first controller each member's points.

    Args:
        ensembles: controller name -> :func:`~bubblerep.experiments.evaluate.ensemble.play_ensemble`'s outcome, the
        trained
            policy first.
        evaluation: the ``evaluation`` section (the points' steps).
        cycles: cycles per step.

    Returns:
        the Dataset's data variables.
    """
    steps = _ensemble_steps(ensembles)
    first = next(iter(ensembles))
    lead = ensembles[first]
    members = lead.x0.size
    member_steps = np.array([point_steps(evaluation.case_points_at_steps, int(n)) for n in lead.steps]) - 1
    rows = np.arange(members)[:, None]
    ens = ("controller", "member")
    runs = ensembles.values()
    return {
        "member_start": ("member", lead.x0, cf_attrs("lambda0", "the member's start")),
        "ensemble_cycles": (ens, np.stack([e.cycles_to_target(cycles) for e in runs]),
                            cf_attrs("acoustic cycles", "cycles to the target; -1: not reached")),
        "ensemble_failed": (ens, np.stack([e.failed for e in runs]).astype(np.int8),
                            cf_attrs("1", "a simulation failed")),
        "ensemble_x_mean": ((*ens, "ensemble_cycle"),
                            np.stack([e.x_cycles[:, :steps * cycles] for e in runs]).astype(np.float32),
                            cf_attrs("lambda0", "per-cycle mean position of each member (NaN after its end)")),
        "step_state": (("controller", "case_step", "state"), np.stack([e.start_states[0, :steps] for e in runs]),
                       cf_attrs("1", "the unperturbed member's state at each step's start (NaN after its end)")),
        "step_action": (("controller", "case_step", "component"), np.stack([e.actions[0, :steps] for e in runs]),
                        cf_attrs("bar", "the unperturbed member's action at each step")),
        "member_point_state": (("member", "point", "state"), lead.start_states[rows, member_steps],
                               cf_attrs("1", f"each member's state at the points, on the {first}'s ensemble")),
        "member_point_action": (("member", "point", "component"), lead.actions[rows, member_steps],
                                cf_attrs("bar", f"the {first}'s action there")),
    }


def case_study(controllers, system, solver, env_settings, evaluation: EvaluationSettings) -> xr.Dataset:
    """Every controller from the case study's start to its target, alone and as an ensemble; the points (Fig. 7's
    states) on the first.

    Args:
        controllers: name -> controller, the trained policy first (the points are taken on it).
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section (start, target, step limit, the points' steps, the ensemble).

    Returns:
        per controller the amplitudes per step (bar), the per-cycle mean positions (λ0), the steps and
        cycles needed (-1: not reached), failures and seconds per decision; the points' states; per controller
        and ensemble member (starts ``case_ensemble_spacing_over_lambda`` apart, member 0 the unperturbed
        start) the cycles needed and the positions, and on the first controller each member's points.
    """
    x0, x_target, max_steps = (evaluation.case_x0_over_lambda, evaluation.case_x_target_over_lambda,
                               evaluation.case_max_steps)
    runs = {name: run_episode(c, system, solver, env_settings, x0, x_target, max_steps)
            for name, c in controllers.items()}
    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    members, spacing = evaluation.case_ensemble_members, evaluation.case_ensemble_spacing_over_lambda
    ensembles = {name: play_ensemble(c, env, x0, x_target, max_steps, members, spacing)
                 for name, c in controllers.items()}
    names = list(runs)
    n_steps = max(r["steps"] for r in runs.values())
    cycles = env_settings.step_cycles
    pa = np.full((len(names), n_steps, 2), np.nan)
    x = np.full((len(names), n_steps * cycles), np.nan)
    for i, r in enumerate(runs.values()):
        pa[i, :r["steps"]] = r["action"]
        x[i, :r["x_cycles"].size] = r["x_cycles"]
    first = runs[names[0]]
    steps = point_steps(evaluation.case_points_at_steps, first["steps"])
    point_state = first["start"][[s - 1 for s in steps]]
    needed = np.array([r["steps"] if r["success"] else -1 for r in runs.values()])
    return xr.Dataset(
        {"pa": (("controller", "step", "component"), pa, cf_attrs("bar", "amplitudes chosen at each step")),
         "x_mean": (("controller", "cycle"), x, cf_attrs("lambda0", "per-cycle mean position")),
         "steps_needed": ("controller", needed, cf_attrs("1", "steps to the target; -1: not reached")),
         "cycles_needed": ("controller", np.where(needed > 0, needed * cycles, -1),
                           cf_attrs("acoustic cycles", "cycles to the target; -1: not reached")),
         "failed": ("controller", np.array([r["failed"] for r in runs.values()], np.int8),
                    cf_attrs("1", "a simulation failed")),
         "seconds_per_decision": ("controller", np.array([r["seconds_per_decision"] for r in runs.values()]),
                                  cf_attrs("s", "wall time of one decision in a single environment (the online cost)")),
         "point_step": ("point", np.array(steps), cf_attrs("1", f"the {names[0]} step starting at each point")),
         "point_state": (("point", "state"), point_state,
                         cf_attrs("1", "state at the point: R/R0, its tau-derivative, x/lambda0, its tau-derivative, "
                                 "tau (cycles; the acoustic phase is its fraction), the step proposal h (cycles)")),
         "point_action": (("point", "component"), first["action"][[s - 1 for s in steps]],
                          cf_attrs("bar", f"the {names[0]}'s action at the point")),
         **ensemble_variables(ensembles, evaluation, cycles)},
        coords={"controller": ("controller", names), "step": ("step", np.arange(1, n_steps + 1)),
                "cycle": ("cycle", np.arange(1, n_steps * cycles + 1), cf_attrs("1", "acoustic cycle (end)")),
                "component": ("component", ["pa0", "pa1"]), "point": ("point", np.arange(1, len(steps) + 1)),
                "state": ("state", STATE_COMPONENTS), **ensemble_coords(ensembles, cycles)},
        attrs={"x0": x0, "x_target": x_target, "tolerance": env_settings.success_tolerance_over_lambda,
               "step_cycles": cycles, "max_steps": max_steps, "ensemble_members": members,
               "ensemble_spacing_over_lambda": spacing},
    )


@dataclass(frozen=True)
class CaseEpisode:
    """The case study's episode as a push scan's or a case study's attributes record it."""

    x0: float          # start, lambda0
    x_target: float    # target, lambda0
    tolerance: float   # success tolerance, lambda0
    step_cycles: int   # acoustic cycles per step
    max_steps: int     # the step limit


def case_episode(ds: xr.Dataset) -> CaseEpisode:
    """The episode of a :func:`push_scan` or :func:`case_study` dataset.

    Args:
        ds: either dataset (or its NetCDF file, opened).

    Returns:
        its start, target, tolerance, cycles per step and step limit.
    """
    a = ds.attrs
    return CaseEpisode(x0=float(a["x0"]), x_target=float(a["x_target"]), tolerance=float(a["tolerance"]),
                       step_cycles=int(a["step_cycles"]), max_steps=int(a["max_steps"]))


@dataclass(frozen=True)
class PushScanSummary:
    """What a push scan's attributes say beside its episode (written by :func:`push_scan`)."""

    episode: CaseEpisode
    component: str             # the component a rule drives when it drives one
    configured_rule: str       # the config's constant_push.rule
    push_amplitude_bar: float  # the amplitude the configured rule's controller uses, bar


def push_scan_summary(ds: xr.Dataset) -> PushScanSummary:
    """The summary of a :func:`push_scan` dataset.

    Args:
        ds: what :func:`push_scan` returned (or its NetCDF file, opened).

    Returns:
        its episode, component, configured rule and chosen amplitude.
    """
    a = ds.attrs
    return PushScanSummary(episode=case_episode(ds), component=str(a["component"]),
                           configured_rule=str(a["configured_rule"]), push_amplitude_bar=float(a["push_amplitude_bar"]))
