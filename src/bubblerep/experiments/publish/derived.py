"""Tables a publish derives from a run's datasets too large to commit, so that a page's numbers have a source.

Each table is a few hundred bytes to a few kilobytes of CSV, made from one or more of the run's datasets
(:data:`TABLES`), and the manifest names them as its sources:

- ``docs/physics/bifurcation_ends.csv``: per PA1 level and PA0 of Fig. 2, the lowest and highest end position
  over the starts (the mean over the recorded cycles; the bifurcation datasets keep every recorded cycle);
- ``docs/physics/linear_drift.csv``: the drift check, per component, amplitude and start: the simulated and the
  linear drift, their ratio and its distance from one (``linear_drift.nc``: NetCDF, as every stage writes);
- ``docs/evaluate/case_study_steps.csv``: per controller and step of the case study, the amplitudes it chose and
  where the bubble was at the step's end (``case_study.nc``, megabytes: every ensemble member's per-cycle
  positions);
- ``docs/evaluate/linear_vs_simulated.csv``: per constant-push rule and amplitude, the case study's simulated
  and linear-theory cycles and their ratio; ``docs/evaluate/push_map_summary.csv``: what the 101 × 101 map says
  of the push against linear theory and of the trained agent against both (``linear_vs_simulated.nc``);
- ``docs/chaos/integrators.csv``: per start of the integrators' comparison, how many cells of the one-step map
  the two integrators end apart, by how much, and each one's optimum (``chaos.nc``: its maps are too large for
  a page's sources);
- ``docs/universal/velocity_by_radius.csv``: per bubble size of the radius study, the one-step velocity map's
  fastest pair, the universal policy's action on it, the share of pairs that move toward the target and the
  map's correlation with the nominal size's (the 256 × 256 maps, megabytes each).
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...io import load_netcdf, write_text

BIFURCATION = "results/{run}/bifurcation/pa1_*bar.nc"
LINEAR_DRIFT = "results/{run}/linear_drift.nc"
CASE_STUDY = "results/{run}/evaluate/case_study.nc"
LINEAR = "results/{run}/evaluate/linear_vs_simulated.nc"
CHAOS = "results/{run}/chaos/chaos.nc"
RADIUS_MAPS = "results/{run}/universal/velocity_*um.nc"
BIFURCATION_COLUMNS = ("pa1_bar", "pa0_bar", "starts", "x_end_min_over_lambda", "x_end_max_over_lambda")
DRIFT_COLUMNS = ("component", "pa_bar", "x0_over_lambda", "mean_position_over_lambda",
                 "simulated_drift_lambda_per_kcycle", "linear_drift_lambda_per_kcycle", "simulated_over_linear",
                 "relative_difference")
CASE_STUDY_COLUMNS = ("controller", "step", "cycle_end", "pa0_bar", "pa1_bar", "x_end_over_lambda")
LINEAR_COLUMNS = ("rule", "amplitude_bar", "simulated_cycles", "linear_cycles", "simulated_over_linear")
INTEGRATOR_COLUMNS = ("start", "x_over_lambda", "policy_pa0_bar", "policy_pa1_bar", "cells_apart_share",
                      "max_apart_over_lambda", "policy_cell_apart_over_lambda")
RADIUS_COLUMNS = ("radius_um", "optimum_pa0_bar", "optimum_pa1_bar", "optimum_velocity_lambda_per_kcycle",
                  "policy_pa0_bar", "policy_pa1_bar", "policy_velocity_lambda_per_kcycle",
                  "share_toward_target", "correlation_with_middle_radius")
PREDICTION_STEPS = 3  # the agent against linear theory where its prediction exceeds this many steps


def _csv(header, rows) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return out.getvalue()


def bifurcation_ends_csv(datasets) -> str:
    """Fig. 2's end states, per PA1 level and PA0, as CSV text (:data:`BIFURCATION_COLUMNS`).

    Args:
        datasets: the bifurcation stage's datasets (:func:`~bubblerep.experiments.physics.bifurcation.bifurcation`),
            one per PA1 level.

    Returns:
        per level (ascending) and PA0: how many starts, and the lowest and highest of their mean positions over
        the recorded cycles (what Fig. 2 plots), in λ0 to 5 digits.
    """
    rows = []
    for ds in sorted(datasets, key=lambda d: float(d.pa1)):
        ends = ds.x_mean.mean("cycle").values  # (pa0, x0)
        for pa0, row in zip(ds.pa0.values, ends):
            rows.append([f"{float(ds.pa1):.3f}", f"{pa0:.4f}", row.size, f"{np.nanmin(row):.5f}",
                         f"{np.nanmax(row):.5f}"])
    return _csv(BIFURCATION_COLUMNS, rows)


def linear_drift_csv(ds) -> str:
    """The drift check as CSV text (:data:`DRIFT_COLUMNS`), one row per component, amplitude and start.

    Args:
        ds: the drift check (:func:`~bubblerep.experiments.physics.linear_drift.linear_drift_check`).

    Returns:
        the rows in the dataset's order; drifts in 10⁻³ λ0 per cycle of f0, the relative difference being the
        ratio less one (negative past -1 where the two drifts point opposite ways).
    """
    rows = []
    for case in range(ds.case.size):
        one = ds.isel(case=case)
        for x0, position, sim, lin, ratio in zip(one.x0.values, one.mean_position.values, one.simulated_drift.values,
                                                 one.linear_drift.values, one.simulated_over_linear.values):
            rows.append([str(one.component.values), f"{float(one.pa):g}", f"{x0:g}", f"{position:.5f}",
                         f"{1e3 * sim:.6g}", f"{1e3 * lin:.6g}", f"{ratio:.4f}", f"{ratio - 1:.4f}"])
    return _csv(DRIFT_COLUMNS, rows)


def case_study_steps_csv(ds) -> str:
    """The case study's steps as CSV text (:data:`CASE_STUDY_COLUMNS`), the steps each controller played only.

    Args:
        ds: the case study's dataset (:func:`~bubblerep.experiments.evaluate.evaluation.case_study`).

    Returns:
        one row per controller and step, amplitudes in bar to 4 digits, positions in λ0 to 5.
    """
    cycles = int(ds.attrs["step_cycles"])
    rows = []
    for name in ds.controller.values:
        pa = ds.pa.sel(controller=name).values
        x_mean = ds.x_mean.sel(controller=name).values
        for step, (pa0, pa1) in zip(ds.step.values, pa):
            if np.isnan(pa0):  # past this controller's last step
                break
            cycle_end = int(step) * cycles
            rows.append([str(name), int(step), cycle_end, f"{pa0:.4f}", f"{pa1:.4f}", f"{x_mean[cycle_end - 1]:.5f}"])
    return _csv(CASE_STUDY_COLUMNS, rows)


def linear_push_csv(ds) -> str:
    """The case study's constant push, simulated against linear theory, as CSV text (:data:`LINEAR_COLUMNS`).

    Args:
        ds: the linear comparison (:func:`~bubblerep.experiments.evaluate.linear_comparison.linear_comparison`).

    Returns:
        one row per rule and amplitude that linear theory says arrives; the simulated cycles (and the ratio) are
        empty where the simulation does not arrive.
    """
    rows = []
    for rule in ds.rule.values:
        simulated = ds.case_simulated_cycles.sel(rule=rule).values
        linear = ds.case_linear_cycles.sel(rule=rule).values
        for amplitude, sim, lin in zip(ds.amplitude.values, simulated, linear):
            if not (np.isfinite(lin) and lin > 0):
                continue
            arrived = np.isfinite(sim)
            rows.append([str(rule), f"{amplitude:.2f}", f"{sim:.0f}" if arrived else "", f"{lin:.0f}",
                         f"{sim / lin:.4f}" if arrived else ""])
    return _csv(LINEAR_COLUMNS, rows)


def push_map_summary_csv(ds, step_cycles: int) -> str:
    """What the 101 × 101 map says of the constant push and the trained agent against linear theory, as
    ``quantity,value`` CSV text.

    Args:
        ds: the linear comparison (its map variables over x0 × x_T).
        step_cycles: cycles of one step.

    Returns:
        the cells both the push and linear theory reach and the median of their ratio; the cells where linear
        theory predicts more than :data:`PREDICTION_STEPS` steps and the agent arrives, and the share of them
        where the agent is faster; the cells with x_T > x0, the share of them the push reaches, and the lowest
        x0 where it misses more than half of them (where the strong push turns the bubble back).
    """
    linear, push, policy = (ds[f"map_{name}_cycles"].values for name in ("linear", "push", "policy"))
    long = np.isfinite(linear) & (linear > PREDICTION_STEPS * step_cycles) & np.isfinite(policy)
    x0 = ds.x0.values
    rightward = x0[:, None] < ds.x_target.values[None, :]
    reached = np.isfinite(push) & rightward
    # where the strong push turns back: the first row in which it misses most of the cells to its right
    with np.errstate(invalid="ignore", divide="ignore"):
        missed = 1 - reached.sum(axis=1) / rightward.sum(axis=1)
    turning = np.flatnonzero(missed > 0.5)
    turns_at = x0[turning[0]] if turning.size else np.nan
    rows = [("cells the push and linear theory both reach", int(ds.attrs["map_cells_compared"])),
            ("median simulated over linear cycles on them",
             f"{float(ds.attrs['map_median_simulated_over_linear']):.4f}"),
            (f"cells where linear theory predicts more than {PREDICTION_STEPS} steps, the agent arriving",
             int(long.sum())),
            ("share of them where the agent is faster than the prediction",
             f"{np.mean(policy[long] < linear[long]):.4f}" if long.any() else ""),
            ("cells with x_T > x0", int(rightward.sum())),
            ("share of them the push reaches", f"{reached.sum() / rightward.sum():.4f}"),
            ("lowest x0 where the push misses more than half of the cells with x_T > x0 (lambda0)",
             f"{turns_at:.4f}" if np.isfinite(turns_at) else "")]
    return _csv(("quantity", "value"), rows)


def _start(case, label: str) -> tuple[np.ndarray, np.ndarray]:
    """The state and the policy's action at a start of the integrators' comparison ("point 2", "step 5")."""
    kind, number = label.split()
    if kind == "point":
        return case.point_state.sel(point=int(number)).values, case.point_action.sel(point=int(number)).values
    step = dict(controller=0, case_step=int(number) - 1)
    return case.step_state.isel(**step).values, case.step_action.isel(**step).values


def integrators_csv(chaos, case) -> str:
    """Per start of the chaos stage's integrators' comparison, how the two integrators' one-step maps differ,
    as CSV text (:data:`INTEGRATOR_COLUMNS`, then each integrator's optimum toward the case study's target).

    Args:
        chaos: the chaos stage's dataset (:func:`~bubblerep.experiments.maps.chaos.chaos_study`).
        case: the case study it was taken on.

    Returns:
        one row per start: its position, the policy's action there, the share of cells further apart than the
        stage's threshold, the largest distance, the distance at the grid cell nearest the policy's action, and
        the pair each integrator ends closest to the target from.
    """
    pa0, pa1 = chaos.pa0.values, chaos.pa1.values
    names = [str(n) for n in chaos.integrator.values]
    header = (*INTEGRATOR_COLUMNS, *(f"optimum_{n}_pa{k}_bar" for n in names for k in (0, 1)))
    rows = []
    for label in chaos.start.values:
        state, action = _start(case, str(label))
        x = float(state[2])
        apart = chaos.integrator_apart.sel(start=label).values
        cell = (np.abs(pa0 - action[0]).argmin(), np.abs(pa1 - action[1]).argmin())
        row = [str(label), f"{x:.5f}", f"{action[0]:.4f}", f"{action[1]:.4f}",
               f"{float(chaos.integrators_disagree.sel(start=label)):.4f}", f"{np.nanmax(apart):.3g}",
               f"{apart[cell]:.3g}"]
        toward = np.sign(float(case.attrs["x_target"]) - x)
        for name in names:
            ends = chaos.integrator_x_final.sel(start=label, integrator=name).values
            best = np.unravel_index(np.nanargmax(toward * (ends - x)), ends.shape)
            row += [f"{pa0[best[0]]:.4f}", f"{pa1[best[1]]:.4f}"]
        rows.append(row)
    return _csv(header, rows)


def _radius_um(path: Path) -> float:
    return float(re.fullmatch(r"velocity_(\d+(?:\.\d+)?)um\.nc", path.name).group(1))


def velocity_by_radius_csv(paths: list[Path]) -> str:
    """The radius study's one-step velocity maps, one row per bubble size, as CSV text (:data:`RADIUS_COLUMNS`).

    Args:
        paths: the maps (``velocity_{R0}um.nc``, :func:`~bubblerep.experiments.maps.velocity_map.velocity_map`
            with the universal policy's action), at sizes symmetric about the nominal one.

    Returns:
        per size: the fastest pair toward the target and its velocity, the policy's pair and its velocity
        (10⁻³ λ0 per cycle), the share of the map's pairs that move the bubble toward the target, and the map's
        correlation with the middle size's map (the nominal R0: the radius study's sizes are ±10 % about it).
    """
    maps = sorted(((_radius_um(p), load_netcdf(p)) for p in paths), key=lambda item: item[0])
    middle = maps[len(maps) // 2][1].velocity.values.ravel()
    rows = []
    for radius, ds in maps:
        a = ds.attrs
        toward = np.sign(float(a["x_target"]) - float(np.asarray(a["state"])[2]))
        velocity = ds.velocity.values.ravel()
        both = np.isfinite(velocity) & np.isfinite(middle)
        rows.append([f"{radius:g}", *(f"{v:.4f}" for v in np.asarray(a["optimum_pa_bar"])),
                     f"{1e3 * float(a['optimum_velocity']):.4f}", *(f"{v:.4f}" for v in np.asarray(a["agent_pa_bar"])),
                     f"{1e3 * float(a['agent_velocity']):.4f}", f"{np.mean(toward * velocity[both] > 0):.4f}",
                     f"{np.corrcoef(velocity[both], middle[both])[0, 1]:.4f}"])
    return _csv(RADIUS_COLUMNS, rows)


@dataclass(frozen=True)
class DerivedTable:
    """One table a publish derives: where it goes, the run files it reads (patterns, ``{run}`` the run's name,
    a glob for several) and how it is made from their paths."""

    table: str
    sources: tuple[str, ...]
    make: Callable[[list[Path]], str]


TABLES = (
    DerivedTable("docs/physics/bifurcation_ends.csv", (BIFURCATION,),
                 lambda paths: bifurcation_ends_csv([load_netcdf(path) for path in paths])),
    DerivedTable("docs/physics/linear_drift.csv", (LINEAR_DRIFT,),
                 lambda paths: linear_drift_csv(load_netcdf(paths[0]))),
    DerivedTable("docs/evaluate/case_study_steps.csv", (CASE_STUDY,),
                 lambda paths: case_study_steps_csv(load_netcdf(paths[0]))),
    DerivedTable("docs/evaluate/linear_vs_simulated.csv", (LINEAR,),
                 lambda paths: linear_push_csv(load_netcdf(paths[0]))),
    DerivedTable("docs/evaluate/push_map_summary.csv", (LINEAR, CASE_STUDY),
                 lambda paths: push_map_summary_csv(load_netcdf(paths[0]),
                                                    int(load_netcdf(paths[1]).attrs["step_cycles"]))),
    DerivedTable("docs/chaos/integrators.csv", (CHAOS, CASE_STUDY),
                 lambda paths: integrators_csv(load_netcdf(paths[0]), load_netcdf(paths[1]))),
    DerivedTable("docs/universal/velocity_by_radius.csv", (RADIUS_MAPS,), velocity_by_radius_csv),
)


def _made(run: str, root: Path):
    """Each table of :data:`TABLES` whose datasets the run has made, with their paths."""
    for derived in TABLES:
        matches = [sorted(root.glob(pattern.format(run=run))) for pattern in derived.sources]
        if all(matches):
            yield derived, [path for group in matches for path in group]


def derived_tables(run: str, root: Path) -> list[tuple[list[Path], Path]]:
    """The derived tables a publish of the run writes, each with the run's datasets it comes from (none where
    the run has not made one of them).

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        (sources, table) pairs, in the order of :data:`TABLES`.
    """
    return [(sources, root / derived.table) for derived, sources in _made(run, root)]


def write_derived_tables(run: str, root: Path) -> list[Path]:
    """Write :func:`derived_tables`.

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        the tables written.
    """
    return [write_text(root / derived.table, derived.make(sources)) for derived, sources in _made(run, root)]
