"""Velocity maps (Fig. 7): from one bubble state, one environment step at every (PA0, PA1) of a grid.

Every cell starts from the same state (R/R0, its velocity, x/lambda0, its velocity, time and
step proposal: a case-study point) and is integrated for ``step_cycles`` cycles with
:func:`~bubblerep.solvers.batch.solve_batch`, on CPU threads or on the GPU (the same stepper
source). The agent's own action is simulated exactly too, as one more trajectory of the batch.
"""

from __future__ import annotations

import time

import numpy as np
import xarray as xr

from ..io import cf
from ..solvers.batch import solve_batch
from ..solvers.cuda import cuda_available, device_name
from .settings import VelocityMapSettings


def resolve_backend(name: str) -> str:
    """``auto`` -> ``cuda`` where a CUDA GPU (or the simulator) is present, else ``cpu``."""
    if name == "auto":
        return "cuda" if cuda_available() else "cpu"
    return name


def velocity_map(system, solver, state: np.ndarray, action_bar: np.ndarray, x_target: float, step_cycles: int,
                 settings: VelocityMapSettings, *, threads: int | None = None, progress: bool = False) -> xr.Dataset:
    """Dataset over (``pa0``, ``pa1``): mean translational velocity over one step, end position, R range, status.

    ``state``: [R/R0, d(R/R0)/dtau, x/lambda0, d(x/lambda0)/dtau, tau, h] (a case-study point);
    ``action_bar``: the agent's [PA0, PA1] there.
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
        {"velocity": (dims, grid_v, cf("lambda0 per cycle", "mean translational velocity over the step")),
         "velocity_m_s": (dims, grid_v * speed, cf("m s-1", "mean translational velocity over the step")),
         "x_final": (dims, result.state[:-1, 2].reshape(shape), cf("lambda0", "position at the step's end")),
         "r_min": (dims, result.r_min[:-1].min(axis=1).reshape(shape), cf("R0", "min R/R0 over the step")),
         "r_max": (dims, result.r_max[:-1].max(axis=1).reshape(shape), cf("R0", "max R/R0 over the step")),
         "status": (dims, result.status[:-1].reshape(shape), cf("1", "solver status (0: OK)"))},
        coords={"pa0": ("pa0", pa0_axis, cf("bar", "pressure amplitude at f0")),
                "pa1": ("pa1", pa1_axis, cf("bar", "pressure amplitude at f1"))},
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
    """Per map (point), a pandas DataFrame: the agent's action and velocity against the optimum, and the
    neighbourhood means (robustness)."""
    import pandas as pd

    rows = []
    for k, ds in enumerate(maps, start=1):
        a, o = ds.attrs["agent_pa_bar"], ds.attrs["optimum_pa_bar"]
        rows.append({"point": k, "x": float(ds.attrs["state"][2]), "agent_pa0_bar": float(a[0]),
                     "agent_pa1_bar": float(a[1]), "agent_velocity": ds.attrs["agent_velocity"],
                     "optimum_pa0_bar": float(o[0]), "optimum_pa1_bar": float(o[1]),
                     "optimum_velocity": ds.attrs["optimum_velocity"],
                     "agent_over_optimum": ds.attrs["agent_velocity"] / ds.attrs["optimum_velocity"],
                     "agent_neighbourhood_velocity": ds.attrs["agent_neighbourhood_velocity"],
                     "optimum_neighbourhood_velocity": ds.attrs["optimum_neighbourhood_velocity"],
                     "backend": ds.attrs["backend"], "compute_seconds": ds.attrs["compute_seconds"]})
    return pd.DataFrame(rows)
