"""The two-bubble task's fixed sample of configurations, and a controller played on it episode by episode."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...agents.evaluate import evaluate_pairs
from ...controllers.base import TimedController
from ...envs.two_bubble_env import TwoBubblePositionVectorEnv, checked_action
from ...io import cf_attrs
from ...params import ParameterError
from ...solvers.pair import solve_pair_batch
from ...solvers.status import Status

COUPLING_MATTERS = 0.1  # the coupling's share of a step's displacement above which it is said to matter


def fixed_sample(objects, size: int, seed: int) -> xr.Dataset:
    """``size`` (start, target) configurations, as the environment draws them: row i of a batch seeded ``seed``.

    Args:
        objects: (system, solver, env settings, task) (:func:`bubblerep.envs.two_bubble_config_objects`).
        size: how many configurations.
        seed: the batch's seed.

    Returns:
        ``x0`` and ``x_target`` on (config, bubble), lambda0.
    """
    x0, x_target = TwoBubblePositionVectorEnv(1, *objects).drawn_configurations(size, seed)
    dims = ("config", "bubble")
    return xr.Dataset({"x0": (dims, x0, cf_attrs("1", "start position x/lambda0")),
                       "x_target": (dims, x_target, cf_attrs("1", "target position x/lambda0"))},
                      coords={"bubble": ("bubble", ["a", "b"]), "config": np.arange(size)})


def target_slice(objects, study) -> xr.Dataset:
    """The success map's configurations: the start pair ``map_start_over_lambda`` and targets over a grid of
    bubble a's target (``map_target_points`` across the window, less the largest separation) and the pair's
    separation (``map_separation_points``), bubble b's target on the side of a where it starts.

    Args:
        objects: (system, solver, env settings, task).
        study: the ``two_bubbles_study`` section.

    Returns:
        ``x0`` and ``x_target`` on (config, bubble), with each configuration's ``target_a`` and ``separation``
        (lambda0); config is target_a-major.
    """
    _, _, settings, task = objects
    lo, hi = settings.x_min_over_lambda, settings.x_max_over_lambda
    start = np.asarray(study.map_start_over_lambda, float)
    task.check_pair("two_bubbles_study.map_start_over_lambda", start, lo, hi)
    side = 1.0 if start[1] > start[0] else -1.0
    gap = np.linspace(task.separation_min_over_lambda, task.separation_max_over_lambda, study.map_separation_points)
    reach = task.separation_max_over_lambda
    target_a = np.linspace(lo, hi - reach, study.map_target_points) if side > 0 else \
        np.linspace(lo + reach, hi, study.map_target_points)
    grid_a, grid_gap = (g.ravel() for g in np.meshgrid(target_a, gap, indexing="ij"))
    dims = ("config", "bubble")
    return xr.Dataset({"x0": (dims, np.tile(start, (grid_a.size, 1)), cf_attrs("1", "start position x/lambda0")),
                       "x_target": (dims, np.column_stack([grid_a, grid_a + side * grid_gap]),
                                    cf_attrs("1", "target position x/lambda0")),
                       "target_a": ("config", grid_a, cf_attrs("1", "bubble a's target x/lambda0")),
                       "separation": ("config", grid_gap, cf_attrs("1", "the targets' separation D/lambda0"))},
                      coords={"bubble": ("bubble", ["a", "b"]), "config": np.arange(grid_a.size)})


def configurations(objects, study, which: str, part: int | None = None) -> xr.Dataset:
    """A set of configurations the stage plays, whole or one part of it.

    Args:
        objects: (system, solver, env settings, task).
        study: the ``two_bubbles_study`` section.
        which: ``sample`` (:func:`fixed_sample`) or ``slice`` (:func:`target_slice`).
        part: only part ``part`` (0-based): its ``search_chunk`` configurations; None: all.

    Returns:
        the configurations (``x0``, ``x_target`` on (config, bubble)).

    Raises:
        ParameterError: an unknown set, or a part beyond the set's last.
    """
    if which not in study.sizes():
        raise ParameterError(f"configurations {which!r}: sample or slice")
    chosen = fixed_sample(objects, study.sample_size, study.sample_seed) if which == "sample" else \
        target_slice(objects, study)
    if part is None:
        return chosen
    parts = study.parts(which)
    if not 0 <= part < parts:
        raise ParameterError(f"part {part}: the {which}'s {study.sizes()[which]} configurations make {parts} parts "
                             f"of two_bubbles_study.search_chunk = {study.search_chunk} (0 to {parts - 1})")
    return chosen.isel(config=slice(part * study.search_chunk, (part + 1) * study.search_chunk))


def play(objects, controller, sample: xr.Dataset, max_steps: int, progress: bool = False) -> xr.Dataset:
    """Each configuration of ``sample`` as one episode of at most ``max_steps`` steps, the controller deciding for
    the episodes still running (all in one batched environment, :func:`~bubblerep.agents.evaluate.evaluate_pairs`).

    Args:
        objects: (system, solver, env settings, task).
        controller: ``controller(obs, state) -> (n, 2)`` amplitudes in bar (:mod:`bubblerep.controllers`).
        sample: :func:`fixed_sample`'s configurations.
        max_steps: the episode's limit.
        progress: show a bar over the steps.

    Returns:
        the sample's variables; per configuration ``success``, ``touching``, ``failed``, ``steps`` (the steps
        taken), ``steps_to_target`` (NaN where not reached); per cycle the mean positions ``x_cycles``; and per step
        the positions ``x`` (after the step; step 0 the start), the
        controller's ``action`` and ``coupling_share``: per bubble |dx - dx_uncoupled| / |dx_uncoupled|, the step's
        displacement with the coupling against the same step without it (the secondary force's effect over the
        primary's); as attributes the controller's ``decision_seconds`` per decision and the share of steps in
        which the coupling matters (above :data:`COUPLING_MATTERS` for either bubble).
    """
    system, solver, settings, task = objects
    timed = TimedController(controller)
    played = evaluate_pairs(timed, TwoBubblePositionVectorEnv(1, *objects), sample.x0.values,
                            sample.x_target.values, max_steps, record_trajectories=True, progress=progress)
    n, steps = played.steps.size, played.steps
    # the positions after each step: the next step's start, and the episode's end after its last step
    x = np.full((n, max_steps + 1, 2), np.nan)
    x[:, 0] = played.x0
    x[:, 1:max_steps] = played.start_states[:, 1:, 2:8:4]
    taken = np.isfinite(played.actions[..., 0])
    last = np.arange(max_steps)[None, :] == (steps - 1)[:, None]
    x[:, 1:][last] = played.x_final[steps > 0]
    x[:, 1:][~taken] = np.nan
    share = np.full((n, max_steps, 2), np.nan)
    # every step again without the coupling, in one batch; a step that failed (an episode's last) is not measured
    measured = taken & ~(last & played.failed[:, None])
    rows, ks = np.nonzero(measured)
    if rows.size:
        start = played.start_states[rows, ks]
        action = checked_action(played.actions[rows, ks], settings, task, rows.size)
        alone = solve_pair_batch(system, solver, action[:, 0], action[:, 1], start[:, :8], settings.step_cycles, 0,
                                 tau0=start[:, 8], h0_cycles=start[:, 9], radii_um=task.radii_um, coupled=False,
                                 phase1_rad=action[:, 2])
        ok = alone.status == Status.OK
        moved_alone = alone.state[:, 2::4] - x[rows, ks]
        with np.errstate(divide="ignore", invalid="ignore"):
            share[rows[ok], ks[ok]] = (np.abs(x[rows, ks + 1] - x[rows, ks] - moved_alone) / np.abs(moved_alone))[ok]
    decisions = int(taken.sum())
    width = played.actions.shape[2]
    dims = ("config",)
    return xr.Dataset(
        {**{name: sample[name] for name in sample.data_vars},
         "success": (dims, played.success, {"long_name": "both bubbles reached their targets"}),
         "touching": (dims, played.touching, {"long_name": "the bubbles touched (coalescence: a failure)"}),
         "failed": (dims, played.failed, {"long_name": "the episode ended in a failed step (touching included)"}),
         "steps": (dims, steps, cf_attrs("1", "environment steps taken")),
         "steps_to_target": (dims, np.where(played.success, steps, np.nan).astype(float),
                             cf_attrs("1", "environment steps to both targets (NaN: not reached)")),
         "x": (("config", "step", "bubble"), x, cf_attrs("1", "position x/lambda0 after each step (0: the start)")),
         "x_cycles": (("config", "cycle", "bubble"), played.x_cycles,
                      cf_attrs("1", "each acoustic cycle's mean position x/lambda0 (NaN after the episode)")),
         "action": (("config", "action_step", "component"), played.actions.astype(float),
                    {"long_name": "the action: PA0, PA1 (bar) and with phase_control the 50 kHz phase (cycles)"}),
         "coupling_share": (("config", "action_step", "bubble"), share,
                            cf_attrs("1", "|displacement - uncoupled displacement| / |uncoupled displacement|"))},
        coords={"step": np.arange(max_steps + 1), "action_step": np.arange(max_steps),
                "cycle": ("cycle", np.arange(1, played.x_cycles.shape[1] + 1), cf_attrs("1", "acoustic cycle of f0")),
                "component": ["pa0_bar", "pa1_bar", "phase1_cycles"][:width]},
        attrs={"decision_seconds": timed.seconds / max(decisions, 1), "decisions": decisions,
               "coupling_matters_share": _matters_share(share),
               "success_rate": float(played.success.mean()), "max_steps": max_steps})


def play_summary(played: xr.Dataset) -> dict[str, float | int]:
    """A play's summary in the keys of a one-bubble grid's (:func:`~bubblerep.experiments.evaluate.
    evaluation_map.map_summary`) that a policy's card reads.

    Args:
        played: :func:`play`'s result (a policy's play of the fixed sample, for its card).

    Returns:
        ``points`` (the configurations), ``max_steps``, ``success_rate`` and ``mean_steps_to_target`` (over
        the configurations reached; NaN where none).
    """
    reached = played.steps_to_target.values[played.success.values]
    return {"points": int(played.sizes["config"]), "max_steps": int(played.attrs["max_steps"]),
            "success_rate": float(played.success.mean()),
            "mean_steps_to_target": float(reached.mean()) if reached.size else float("nan")}


def merged_parts(parts: list[xr.Dataset]) -> xr.Dataset:
    """The parts of one sample played separately (:func:`play` on consecutive slices) as one play of it.

    Args:
        parts: the parts, in the sample's order.

    Returns:
        the configurations concatenated, with the attributes of the whole: decisions, the mean decision's
        seconds, the coupling's share and the success rate over every part.
    """
    whole = xr.concat(parts, dim="config", data_vars="minimal", coords="minimal", compat="override",
                      combine_attrs="override")
    decisions = sum(int(part.attrs["decisions"]) for part in parts)
    seconds = sum(part.attrs["decision_seconds"] * int(part.attrs["decisions"]) for part in parts)
    whole.attrs.update(decisions=decisions, decision_seconds=seconds / max(decisions, 1),
                       coupling_matters_share=_matters_share(whole.coupling_share.values),
                       success_rate=float(whole.success.mean()))
    return whole


def _matters_share(share: np.ndarray) -> float:
    """The share of the measured steps in which the coupling's share of either bubble's displacement is above
    :data:`COUPLING_MATTERS` (0 without a measured step)."""
    measured = np.isfinite(share).any(axis=2)
    if not measured.any():
        return 0.0
    return float(np.mean((np.nan_to_num(share, nan=0.0) > COUPLING_MATTERS).any(axis=2)[measured]))
