"""The agents study's goals, measured on one policy through the portable inference (docs/results/agents.md):
the 21 x 21 grid, the speed against the direct search on its own map, the case study as an ensemble, and Fig. 7's
point 1 against the optimum. None of these takes part in picking a variant or a seed.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

import numpy as np
import xarray as xr

from ... import markdown
from ...controllers import PolicyController
from ...envs.vector_env import BubblePositionVectorEnv
from ...solvers.batch import solve_batch
from ..evaluate.comparison import mean_steps_over_reference
from ..evaluate.ensemble import play_ensemble, summarise
from ..evaluate.evaluation_map import evaluation_map, map_summary


@dataclass(frozen=True)
class Goals:
    """One policy on the goals' four measures."""

    grid_points: int             # the grid: grid_points x grid_points (x0, x_T) pairs...
    grid_steps: int              # ...each within this many actions
    grid_success: float          # share of the grid's pairs reached
    steps_over_search: float     # mean over the cells both reach of its steps over the direct search's
    cells_both_reach: int
    cells_search_only: int       # cells the direct search reaches and the policy does not
    case_median_cycles: float    # the case study's ensemble: median cycles (inf: fewer than half arrive)
    case_reached: int            # members that arrive
    case_members: int
    point1_action_bar: tuple[float, float]
    point1_over_optimum: float   # its velocity over the optimum's at Fig. 7's point 1


def point1_velocity(policy, system, solver, env_settings, x0: float, x_target: float) -> tuple[np.ndarray, float]:
    """The policy's first action of the case study and the bubble's mean velocity over that step (Fig. 7's point 1:
    from rest at ``x0``), as the velocity map computes it.

    Args:
        policy: observation -> action in bar.
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        x0, x_target: the case study's start and target, λ0.

    Returns:
        (the action in bar, the velocity toward the target in λ0 per cycle).
    """
    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    obs, _ = env.reset(options={"x0": np.array([x0]), "x_target": np.array([x_target])})
    action = np.asarray(policy(obs), float)[0]
    now = env.simulation_state()
    cycles = env_settings.step_cycles
    result = solve_batch(system, solver, action[:1], action[1:], now["y"], cycles, cycles, tau0=now["tau"],
                         h0_cycles=now["h"])
    velocity = (result.state[0, 2] - x0) / cycles if result.status[0] == 0 else np.nan
    return action, float(np.sign(x_target - x0) * velocity)


def measure_goals(policy, system, solver, env_settings, evaluation, search_map: xr.Dataset, optimum_velocity: float,
                  grid_points: int = 21, grid_steps: int = 15) -> Goals:
    """One policy on the goals' measures.

    Args:
        policy: a loaded policy (:func:`bubblerep.agents.policy.load_policy`: the portable inference).
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section (the case study, its ensemble, its step limit).
        search_map: the direct search's evaluation map (its cells and step limit).
        optimum_velocity: the velocity map's optimum at point 1, λ0 per cycle.
        grid_points, grid_steps: the grid and its step limit.

    Returns:
        the measures.
    """
    controller = PolicyController(policy)
    grid = map_summary(evaluation_map(controller, system, solver, env_settings, grid_points, grid_steps))
    reference = map_summary(search_map)
    on_map = evaluation_map(controller, system, solver, env_settings, int(search_map.sizes["x0"]),
                            reference.max_steps)
    ratio, cells = mean_steps_over_reference(on_map, search_map)
    search_only = int(((search_map.steps.values >= 0) & (on_map.steps.values < 0)).sum())
    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    members = evaluation.case_ensemble_members
    ensemble = play_ensemble(controller, env, evaluation.case_x0_over_lambda, evaluation.case_x_target_over_lambda,
                             evaluation.case_max_steps, members, evaluation.case_ensemble_spacing_over_lambda)
    cycles = ensemble.cycles_to_target(env_settings.step_cycles)
    action, velocity = point1_velocity(policy, system, solver, env_settings, evaluation.case_x0_over_lambda,
                                       evaluation.case_x_target_over_lambda)
    return Goals(grid_points=grid_points, grid_steps=grid_steps, grid_success=grid.success_rate,
                 steps_over_search=ratio, cells_both_reach=cells,
                 cells_search_only=search_only, case_median_cycles=summarise(cycles).median,
                 case_reached=int((cycles >= 0).sum()), case_members=members,
                 point1_action_bar=(float(action[0]), float(action[1])),
                 point1_over_optimum=velocity / optimum_velocity)


def goals_table(rows: dict[str, Goals], shipped: str | None = None):
    """The goals' measures as a table, one policy a row (the claims' source, ``docs/agents/goals.csv``).

    Args:
        rows: a policy's name -> its measures.
        shipped: the name of the shipped policy's row (its ``shipped`` column true), if any.

    Returns:
        a pandas DataFrame: policy, shipped, and every field of :class:`Goals` (the point-1 action as
        point1_pa0_bar, point1_pa1_bar).
    """
    import pandas as pd

    records = []
    for name, g in rows.items():
        measures = asdict(g)
        pa0, pa1 = measures.pop("point1_action_bar")
        records.append({"policy": name, "shipped": name == shipped, **measures, "point1_pa0_bar": pa0,
                        "point1_pa1_bar": pa1})
    return pd.DataFrame(records)


def goals_from_table(table) -> tuple[dict[str, Goals], str | None]:
    """:func:`goals_table`'s rows as measures again (the page's table from the committed CSV).

    Args:
        table: a DataFrame as :func:`goals_table` writes it.

    Returns:
        (a policy's name -> its measures, the shipped policy's name or None).
    """
    names = [f.name for f in fields(Goals) if f.name != "point1_action_bar"]
    rows = {r["policy"]: Goals(**{n: r[n] for n in names},
                               point1_action_bar=(float(r["point1_pa0_bar"]), float(r["point1_pa1_bar"])))
            for r in table.to_dict("records")}
    shipped = table.policy[table.shipped.astype(bool)]
    return rows, (str(shipped.iloc[0]) if len(shipped) else None)


def goals_markdown(rows: dict[str, Goals], shipped: str | None = None) -> str:
    """The agents page's table of the goals' measures, one policy a row.

    Args:
        rows: a policy's name -> its measures.
        shipped: the name of the shipped policy's row (marked), if any.

    Returns:
        the Markdown table.
    """
    first = next(iter(rows.values()))
    lines = [[f"{name} (shipped)" if name == shipped else name, f"{100 * g.grid_success:.1f} %",
              f"{g.steps_over_search:.2f} ({g.cells_both_reach})",
              g.cells_search_only, f"{g.case_median_cycles:.0f}", f"{g.case_reached} of {g.case_members}",
              f"({g.point1_action_bar[0]:.2f}, {g.point1_action_bar[1]:.2f})", f"{100 * g.point1_over_optimum:.0f} %"]
             for name, g in rows.items()]
    return markdown.table(["policy", f"{first.grid_points} × {first.grid_points} grid, {first.grid_steps} steps",
                           "steps / direct search's (cells both reach)",
                           "cells only the search reaches", "case study: median cycles", "members arriving",
                           "point 1 action, bar", "point 1 velocity / optimum's"], lines)
