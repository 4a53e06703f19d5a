"""Velocity maps (Fig. 7): from one bubble state, one environment step at every (PA0, PA1) of a grid.

Every cell starts from the same state (R/R0, its velocity, x/lambda0, its velocity, time and
step proposal: a case-study point) and is integrated for ``step_cycles`` cycles with
:func:`~bubblerep.solvers.batch.solve_batch`, on CPU threads or on the GPU (the same stepper
source). The agent's own action is simulated exactly too, as one more trajectory of the batch.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ... import markdown
from ...io import cf_attrs
from ...solvers.batch import solve_batch
from ...solvers.cuda import cuda_available, device_name
from .settings import VelocityMapSettings


def resolve_backend(name: str) -> str:
    """The backend of ``velocity_map.backend``.

    Args:
        name: ``auto`` (``cuda`` where a CUDA GPU or the simulator is present, else ``cpu``), ``cpu`` or ``cuda``.

    Returns:
        ``cpu`` or ``cuda``.
    """
    if name == "auto":
        return "cuda" if cuda_available() else "cpu"
    return name


def velocity_map(system, solver, state: np.ndarray, action_bar: np.ndarray, x_target: float, step_cycles: int,
                 settings: VelocityMapSettings, *, threads: int | None = None, progress: bool = False) -> xr.Dataset:
    """One step from a case-study point at every (PA0, PA1) of a grid (Fig. 7's data).

    Args:
        system, solver: the physics and the integrator.
        state: [R/R0, d(R/R0)/dτ, x/λ0, d(x/λ0)/dτ, τ (cycles), h (cycles)], a case-study point.
        action_bar: the agent's [PA0, PA1] there, bar.
        x_target: the target, λ0 (the velocity's sign is toward it).
        step_cycles: cycles of one step.
        settings: the ``velocity_map`` section (grid, backend).
        threads: numba threads of the CPU backend.
        progress: show a progress bar.

    Returns:
        dims (pa0, pa1): mean translational velocity over the step (λ0 per cycle), end position, R range,
        status; the agent's and the optimum's actions and velocities as attributes (read by
        :func:`point_summary`).
    """
    backend = resolve_backend(settings.backend)
    pa0_axis = np.linspace(0.0, settings.pa_max_bar, settings.pa0_points)
    pa1_axis = np.linspace(0.0, settings.pa_max_bar, settings.pa1_points)
    pa0, pa1 = np.meshgrid(pa0_axis, pa1_axis, indexing="ij")
    pa0 = np.append(pa0.ravel(), action_bar[0])
    pa1 = np.append(pa1.ravel(), action_bar[1])
    n = pa0.size
    y0 = np.repeat(np.asarray(state[:4], float)[None], n, axis=0)
    start = time.perf_counter()
    result = solve_batch(system, solver, pa0, pa1, y0, step_cycles, step_cycles, tau0=state[4], h0_cycles=state[5],
                         threads=threads, backend=backend, progress=progress and "velocity map")
    seconds = time.perf_counter() - start
    x_start = float(state[2])
    velocity = (result.state[:, 2] - x_start) / step_cycles  # lambda0 per cycle
    velocity[result.status != 0] = np.nan
    shape, dims = (settings.pa0_points, settings.pa1_points), ("pa0", "pa1")
    direction = np.sign(x_target - x_start) or 1.0
    grid_v = velocity[:-1].reshape(shape)
    toward = np.where(np.isfinite(grid_v), direction * grid_v, -np.inf)
    best = np.unravel_index(np.argmax(toward), shape)
    speed = system.liquid.sound_speed_m_s  # lambda0 f0 = c: lambda0 per cycle -> m/s
    ds = xr.Dataset(
        {"velocity": (dims, grid_v, cf_attrs("lambda0 per cycle", "mean translational velocity over the step")),
         "velocity_m_s": (dims, grid_v * speed, cf_attrs("m s-1", "mean translational velocity over the step")),
         "x_final": (dims, result.state[:-1, 2].reshape(shape), cf_attrs("lambda0", "position at the step's end")),
         "r_min": (dims, result.r_min[:-1].min(axis=1).reshape(shape), cf_attrs("R0", "min R/R0 over the step")),
         "r_max": (dims, result.r_max[:-1].max(axis=1).reshape(shape), cf_attrs("R0", "max R/R0 over the step")),
         "status": (dims, result.status[:-1].reshape(shape), cf_attrs("1", "solver status (0: OK)"))},
        coords={"pa0": ("pa0", pa0_axis, cf_attrs("bar", "pressure amplitude at f0")),
                "pa1": ("pa1", pa1_axis, cf_attrs("bar", "pressure amplitude at f1"))},
        attrs={"backend": backend, "device": device_name() if backend == "cuda" else "cpu",
               "threads": -1 if threads is None else int(threads), "compute_seconds": seconds,
               "cells": int(n - 1), "step_cycles": int(step_cycles),
               "state": np.asarray(state, float), "x_target": float(x_target),
               "agent_pa_bar": np.asarray(action_bar, float), "agent_velocity": float(velocity[-1]),
               "optimum_pa_bar": np.array([pa0_axis[best[0]], pa1_axis[best[1]]]),
               "optimum_velocity": float(grid_v[best]), "failed": int(np.count_nonzero(result.status))},
    )
    r = settings.neighbourhood_bar
    for name, centre in (("agent", action_bar), ("optimum", ds.attrs["optimum_pa_bar"])):
        near = ((np.abs(pa0_axis[:, None] - centre[0]) <= r + 1e-12)
                & (np.abs(pa1_axis[None, :] - centre[1]) <= r + 1e-12))
        ds.attrs[f"{name}_neighbourhood_velocity"] = float(np.nanmean(grid_v[near])) if near.any() else np.nan
    return ds


def point_summary(maps):
    """The velocity maps' table: per point the agent's action and velocity against the optimum, and the
    neighbourhood means (robustness).

    Args:
        maps: the points' velocity maps, in order.

    Returns:
        a pandas DataFrame, one row per point.
    """
    import pandas as pd

    rows = []
    for k, ds in enumerate(maps, start=1):
        s = velocity_summary(ds)
        rows.append({"point": k, "x": s.x_over_lambda, "agent_pa0_bar": s.agent_pa_bar[0],
                     "agent_pa1_bar": s.agent_pa_bar[1], "agent_velocity": s.agent_velocity,
                     "optimum_pa0_bar": s.optimum_pa_bar[0], "optimum_pa1_bar": s.optimum_pa_bar[1],
                     "optimum_velocity": s.optimum_velocity,
                     "agent_over_optimum": s.agent_velocity / s.optimum_velocity,
                     "agent_neighbourhood_velocity": s.agent_neighbourhood_velocity,
                     "optimum_neighbourhood_velocity": s.optimum_neighbourhood_velocity,
                     "backend": s.backend, "compute_seconds": s.compute_seconds})
    return pd.DataFrame(rows)


def point_markdown(table, neighbourhood_bar: float) -> str:
    """The velocity-map page's table: per point the agent's action and velocity against the optimum, in
    10^-3 lambda0 per cycle, and the neighbourhood means.

    Args:
        table: :func:`point_summary`'s frame (or ``summary.csv`` read back).
        neighbourhood_bar: ``velocity_map.neighbourhood_bar``, the neighbourhood's half-width, bar.

    Returns:
        the Markdown table.
    """
    header = ["point", "x/λ0", "agent (PA0, PA1) bar", "its velocity", "optimum (PA0, PA1) bar", "its velocity",
              "agent / optimum", f"mean ±{neighbourhood_bar:g} bar around the agent", "… around the optimum"]
    return markdown.table(header, [
        (r.point, f"{r.x:.4f}", f"({r.agent_pa0_bar:.2f}, {r.agent_pa1_bar:.2f})", f"{1e3 * r.agent_velocity:.3f}",
         f"({r.optimum_pa0_bar:.2f}, {r.optimum_pa1_bar:.2f})", f"{1e3 * r.optimum_velocity:.3f}",
         f"{r.agent_over_optimum:.0%}", f"{1e3 * r.agent_neighbourhood_velocity:.3f}",
         f"{1e3 * r.optimum_neighbourhood_velocity:.3f}") for r in table.itertuples()])


@dataclass(frozen=True)
class VelocityMapSummary:
    """What a velocity map's attributes say (written by :func:`velocity_map`); velocities in lambda0 per cycle."""

    x_over_lambda: float                   # the point's position
    x_target: float                        # the target, lambda0
    agent_pa_bar: tuple[float, float]      # the agent's action there
    agent_velocity: float
    optimum_pa_bar: tuple[float, float]    # the grid's fastest action toward the target
    optimum_velocity: float
    agent_neighbourhood_velocity: float    # mean over the cells within velocity_map.neighbourhood_bar
    optimum_neighbourhood_velocity: float
    backend: str                           # cpu or cuda
    device: str
    cells: int
    compute_seconds: float
    failed: int                            # cells whose simulation failed


def velocity_summary(ds: xr.Dataset) -> VelocityMapSummary:
    """The summary of a :func:`velocity_map` dataset.

    Args:
        ds: what :func:`velocity_map` returned (or its NetCDF file, opened).

    Returns:
        the point, the agent's and the optimum's actions and velocities, and how it was computed.
    """
    a = ds.attrs
    agent, optimum = np.asarray(a["agent_pa_bar"], float), np.asarray(a["optimum_pa_bar"], float)
    return VelocityMapSummary(
        x_over_lambda=float(np.asarray(a["state"])[2]), x_target=float(a["x_target"]),
        agent_pa_bar=(float(agent[0]), float(agent[1])), agent_velocity=float(a["agent_velocity"]),
        optimum_pa_bar=(float(optimum[0]), float(optimum[1])), optimum_velocity=float(a["optimum_velocity"]),
        agent_neighbourhood_velocity=float(a["agent_neighbourhood_velocity"]),
        optimum_neighbourhood_velocity=float(a["optimum_neighbourhood_velocity"]),
        backend=str(a["backend"]), device=str(a["device"]), cells=int(a["cells"]),
        compute_seconds=float(a["compute_seconds"]), failed=int(a["failed"]))


def ensemble_velocity_maps(system, solver, case, settings: VelocityMapSettings, *, threads: int | None = None,
                           progress: bool = False) -> xr.Dataset:
    """Fig. 7's points 2 onward on the case-study ensemble: a coarse map at each of the first members' states.

    Point 1 is the common start (the members differ there by 1e-9 λ0 and nothing else); at the later points
    the members' states have drifted apart, and the optimum of one map is one draw.

    Args:
        system, solver: the physics and the integrator.
        case: the case study (:func:`~bubblerep.experiments.evaluate.evaluation.case_study`): its members' states and
        the
            policy's actions at each point.
        settings: the ``velocity_map`` section (``ensemble_members``, ``ensemble_points``, the backend).
        threads: numba threads of the CPU backend.
        progress: show a progress bar (one tick per map).

    Returns:
        dims (point, member): the member's position, the agent's action and velocity, the optimum's, their ratio.
    """
    from dataclasses import replace

    from ...progress import progress_bar

    members = min(settings.ensemble_members, case.sizes["member"])
    points = case.point.values[1:]
    coarse = replace(settings, pa0_points=settings.ensemble_points, pa1_points=settings.ensemble_points)
    x_target, step_cycles = float(case.attrs["x_target"]), int(case.attrs["step_cycles"])
    shape = (points.size, members)
    out = {key: np.full(shape, np.nan) for key in ("x", "agent_velocity", "optimum_velocity")}
    agent, optimum = np.full((*shape, 2), np.nan), np.full((*shape, 2), np.nan)
    seconds = 0.0
    with progress_bar(total=points.size * members, desc="ensemble velocity maps", unit="map",
                      disable=not progress) as bar:
        for i, point in enumerate(points):
            for m in range(members):
                member = case.sel(point=point, member=m)
                s = velocity_summary(velocity_map(system, solver, member.member_point_state.values,
                                                  member.member_point_action.values, x_target, step_cycles,
                                                  coarse, threads=threads))
                out["x"][i, m], out["agent_velocity"][i, m] = s.x_over_lambda, s.agent_velocity
                out["optimum_velocity"][i, m] = s.optimum_velocity
                agent[i, m], optimum[i, m] = s.agent_pa_bar, s.optimum_pa_bar
                seconds += s.compute_seconds
                bar.update()
    dims = ("point", "member")
    return xr.Dataset(
        {"x": (dims, out["x"], cf_attrs("lambda0", "the member's position at the point")),
         "agent_pa_bar": ((*dims, "component"), agent, cf_attrs("bar", "the agent's action there")),
         "agent_velocity": (dims, out["agent_velocity"],
                            cf_attrs("lambda0 per cycle", "the agent's one-step velocity")),
         "optimum_pa_bar": ((*dims, "component"), optimum,
                            cf_attrs("bar", "the map's fastest action toward the target")),
         "optimum_velocity": (dims, out["optimum_velocity"], cf_attrs("lambda0 per cycle", "its velocity")),
         "agent_over_optimum": (dims, out["agent_velocity"] / out["optimum_velocity"],
                                cf_attrs("1", "the agent's velocity over the optimum's"))},
        coords={"point": ("point", points), "member": ("member", np.arange(members)),
                "component": ("component", ["pa0", "pa1"])},
        attrs={"map_points": settings.ensemble_points, "compute_seconds": seconds, "x_target": x_target,
               "backend": resolve_backend(settings.backend)},
    )
