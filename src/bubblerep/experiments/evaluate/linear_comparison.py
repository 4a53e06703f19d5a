"""The linear theory against the simulation: how long the constant push takes, predicted and simulated.

Linear theory (Fig. 1's drift) predicts the time of a constant push by integrating dx/dt = u(x)
(:func:`bubblerep.physics.linear.travel_cycles`) from x0 to the edge of the target's tolerance,
with u the linear drift at the amplitudes the push's rule applies at x. The drift scales with the
amplitude squared and the rules choose components independently of it, so the time at amplitude A
is the time at 1 bar over A^2. Beside it: the simulated push (the push scan, the constant-push
map) and the trained agent (the case study, the policy map). Where the two push times meet, the
linear theory holds; where they part, the radial dynamics are nonlinear.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ...controllers import ConstantPush
from ...io import cf_attrs
from ...physics.linear import drift_lambda_per_cycle, travel_cycles
from .ensemble import summarise
from .evaluation import push_scan_summary
from .evaluation_map import map_summary


def linear_push_cycles(system, x0, x_target, tolerance: float, rule: str, component: str) -> np.ndarray:
    """Linear-theory cycles of the push ``rule`` at 1 bar from each x0 to within ``tolerance`` of its x_T.

    Divide by A^2 for amplitude A (bar): the linear drift velocity is quadratic in the amplitude.

    The rule picks its component from the position and the direction to the target only, so the drift is
    one function per direction: the travel time between neighbouring start and end points is integrated
    once (one :func:`travel_cycles` per interval and direction) and summed along the way.

    Args:
        system: the physics.
        x0, x_target: arrays of starts and targets, λ0.
        tolerance: the success tolerance, λ0.
        rule: the push rule (:mod:`bubblerep.controllers.constant_push`).
        component: the component the rule drives when it drives one, ``pa0`` or ``pa1``.

    Returns:
        cycles per pair (inf: the push never gets there; 0: it starts there).
    """
    x0, x_target = (np.asarray(a, float) for a in np.broadcast_arrays(x0, x_target))
    direction = np.sign(x_target - x0)
    x_end = x_target - direction * tolerance
    nodes = np.unique(np.round(np.concatenate([x0.ravel(), x_end.ravel()]), 12))
    push = ConstantPush(system, 1.0, rule, component)

    def drift(sign):
        def u(x):
            pa = push.amplitudes(x, x + sign)
            return drift_lambda_per_cycle(system, x, pa[:, 0], pa[:, 1])
        return u

    def along(sign):
        """(cycles from nodes[0] to each node, index of the stretch free of stops it lies on) in direction sign."""
        legs = np.array([travel_cycles(drift(sign), *((a, b) if sign > 0 else (b, a)))
                         for a, b in zip(nodes[:-1], nodes[1:])])
        stopped = ~np.isfinite(legs)
        return (np.concatenate([[0.0], np.cumsum(np.where(stopped, 0.0, legs))]),
                np.concatenate([[0], np.cumsum(stopped)]))

    i, j = (np.searchsorted(nodes, np.round(a, 12)) for a in (x0, x_end))
    out = np.zeros(x0.shape)
    for sign in (1.0, -1.0):
        cycles, stretch = along(sign)
        rows = (direction == sign) & (i != j)
        same = stretch[i[rows]] == stretch[j[rows]]
        out[rows] = np.where(same, sign * (cycles[j[rows]] - cycles[i[rows]]), np.inf)
    out[np.abs(x_target - x0) < tolerance] = 0.0
    return out


def _reached(cycles) -> np.ndarray:
    """Cycles to the target as float, NaN where not reached (the files' -1)."""
    cycles = np.asarray(cycles, float)
    return np.where(cycles > 0, cycles, np.nan)


def linear_comparison(system, scan: xr.Dataset, push_map: xr.Dataset, policy_map: xr.Dataset,
                      case: xr.Dataset) -> xr.Dataset:
    """The linear theory's push times against the simulated ones, on the case study and on the push map.

    Args:
        system: the physics.
        scan: the push scan (:func:`~bubblerep.experiments.evaluate.evaluation.push_scan`).
        push_map: the constant push's evaluation map.
        policy_map: the policy's evaluation map.
        case: the case-study dataset.

    Returns:
        simulated and linear cycles per amplitude and per map cell; the summary as attributes (read by
        :func:`linear_summary`).
    """
    summary = push_scan_summary(scan)
    episode, component = summary.episode, summary.component
    tol, x0, x_target = episode.tolerance, episode.x0, episode.x_target
    amplitudes = scan.amplitude.values
    case_unit = np.array([linear_push_cycles(system, x0, x_target, tol, str(rule), component)
                          for rule in scan.rule.values])
    map_rule, map_amplitude = summary.configured_rule, summary.push_amplitude_bar
    gx0, gxt = np.meshgrid(push_map.x0.values, push_map.x_target.values, indexing="ij")
    map_linear = linear_push_cycles(system, gx0, gxt, tol, map_rule, component) / map_amplitude**2
    map_push = _reached(push_map.cycles.values)
    both = np.isfinite(map_push) & np.isfinite(map_linear) & (map_linear > 0)
    ratio = map_push[both] / map_linear[both]
    policy_cycles = summarise(case.ensemble_cycles.sel(controller="policy").values).median  # the ensemble's
    dims, case_dims = ("x0", "x_target"), ("rule", "amplitude")
    return xr.Dataset(
        {"case_linear_cycles": (case_dims, case_unit[:, None] / amplitudes[None, :] ** 2,
                                cf_attrs("acoustic cycles", "linear-theory cycles of the constant push, case study")),
         "case_simulated_cycles": (case_dims, _reached(scan.cycles.values),
                                   cf_attrs("acoustic cycles", "simulated cycles of the constant push, case study; "
                                                         "NaN: not reached")),
         "map_linear_cycles": (dims, map_linear, cf_attrs("acoustic cycles", "linear-theory cycles of the map's push")),
         "map_push_cycles": (dims, map_push, cf_attrs("acoustic cycles", "simulated cycles of the map's push; NaN: not "
                                                                   "reached within the map's steps")),
         "map_policy_cycles": (dims, _reached(policy_map.cycles.values),
                               cf_attrs("acoustic cycles", "the trained agent's cycles on the map; NaN: not reached"))},
        coords={"rule": ("rule", scan.rule.values), "amplitude": scan.amplitude,
                "x0": push_map.x0, "x_target": push_map.x_target},
        attrs={"x0": x0, "x_target": x_target, "tolerance": tol, "component": component,
               "case_policy_cycles": policy_cycles if np.isfinite(policy_cycles) else np.nan,
               "case_max_cycles": episode.max_steps * episode.step_cycles,
               "map_rule": map_rule, "map_amplitude_bar": map_amplitude,
               "map_max_cycles": map_summary(push_map).max_steps * episode.step_cycles,
               "map_cells_compared": int(both.sum()),
               "map_median_simulated_over_linear": float(np.median(ratio)) if ratio.size else np.nan},
    )


@dataclass(frozen=True)
class LinearSummary:
    """What a linear comparison's attributes say (written by :func:`linear_comparison`)."""

    x0: float                 # the case study's start, lambda0
    x_target: float           # its target, lambda0
    case_policy_cycles: float  # the trained agent's case-study cycles, its ensemble's median (NaN: not reached)
    case_max_cycles: int      # the push scan's limit, acoustic cycles
    map_rule: str             # the map's push rule
    map_amplitude_bar: float  # the map's push amplitude, bar
    map_max_cycles: int       # the map's step limit, acoustic cycles
    map_cells_compared: int   # cells where both the simulated and the linear push arrive
    map_median_simulated_over_linear: float


def linear_summary(ds: xr.Dataset) -> LinearSummary:
    """The summary of a :func:`linear_comparison` dataset.

    Args:
        ds: what :func:`linear_comparison` returned (or its NetCDF file, opened).

    Returns:
        the case study's ends, the agent's cycles, the limits, the map's push and the median ratio.
    """
    a = ds.attrs
    return LinearSummary(x0=float(a["x0"]), x_target=float(a["x_target"]),
                         case_policy_cycles=float(a["case_policy_cycles"]), case_max_cycles=int(a["case_max_cycles"]),
                         map_rule=str(a["map_rule"]), map_amplitude_bar=float(a["map_amplitude_bar"]),
                         map_max_cycles=int(a["map_max_cycles"]), map_cells_compared=int(a["map_cells_compared"]),
                         map_median_simulated_over_linear=float(a["map_median_simulated_over_linear"]))
