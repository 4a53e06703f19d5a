"""The learning ablation: per run and seed, training cost, evaluation during training, final grid score, speed.

Reads what the training jobs wrote (``log.nc``), the final grid evaluation of the exported
policy (``grid.nc``) and its speed of control (``speed.nc``: steps over the direct search's,
the case study's cycles); :func:`summary_table` aggregates over seeds.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import xarray as xr

from ... import markdown


def _last_eval(log: xr.Dataset):
    """name -> the value at the last evaluation during training (NaN without any)."""
    return lambda name: float(log[name][-1]) if log.sizes.get("eval", 0) else np.nan


def _late_mean(log: xr.Dataset):
    """name -> its mean over the last tenth of the global steps."""
    def mean(name):
        values = log[name].values
        return float(np.nanmean(values[-max(1, values.size // 10):])) if values.size else np.nan
    return mean


def job_table(entries: Iterable[tuple[str, int, xr.Dataset, xr.Dataset, xr.Dataset]]) -> xr.Dataset:
    """One row (dim ``job``) per training job of the learning study.

    Args:
        entries: (run, seed, training log, ``evaluate policy-grid`` dataset, ``evaluate policy-speed`` dataset) per job.

    Returns:
        per job: grid success and mean steps, steps over the direct search's, case-study cycles, the
        training-time evaluations, late actor diagnostics, env steps, minutes and failed simulations.

    Raises:
        ValueError: no entries.
    """
    from ..evaluate.control_speed import speed_summary
    from ..evaluate.evaluation_map import map_summary

    rows = []
    for run, seed, log, grid_ds, speed_ds in entries:
        grid, speed = map_summary(grid_ds), speed_summary(speed_ds)
        seconds = sum(float(log.attrs[k]) for k in log.attrs if k.startswith("seconds_"))
        last_eval, late_mean = _last_eval(log), _late_mean(log)
        rows.append({
            "run": run, "seed": int(seed),
            "grid_success": grid.success_rate,
            "grid_mean_steps": grid.mean_steps_to_target,
            "grid_points": grid.points,
            "steps_over_direct_search": speed.mean_steps_over_reference,
            "case_cycles": speed.case_cycles,
            "best_eval_step": float(log.attrs.get("best_step", np.nan)),
            "best_eval_success": float(log.attrs.get("best_success", np.nan)),
            "last_eval_success": last_eval("eval_success"),
            "last_eval_q_over_mc": last_eval("eval_q_initial") / last_eval("eval_mc_return"),
            "last_eval_action_at_bound": last_eval("eval_action_at_bound"),
            "late_actor_saturation": late_mean("actor_saturation"),
            "late_actor_grad_norm": late_mean("actor_grad_norm"),
            "env_steps": int(log.step[-1]) if log.sizes["step"] else 0,
            "training_minutes": seconds / 60.0,
            "failed_simulations": int(log.failures[-1]) if log.sizes["step"] else 0,
        })
    if not rows:
        raise ValueError("no runs to summarise")
    return xr.Dataset({k: ("job", np.array([r[k] for r in rows])) for k in rows[0]})


def summary_table(jobs: xr.Dataset):
    """Per run (in first-seen order), over its seeds: grid success mean/min/max, mean steps, case-study cycles,
    diagnostics, minutes.

    Args:
        jobs: :func:`job_table`'s dataset.

    Returns:
        a pandas DataFrame, one row per run.
    """
    import pandas as pd

    df = jobs.to_dataframe()
    order = list(dict.fromkeys(df["run"]))
    grouped = df.groupby("run", sort=False)
    out = pd.DataFrame({
        "seeds": grouped["seed"].count(),
        "grid_success_mean": grouped["grid_success"].mean(),
        "grid_success_min": grouped["grid_success"].min(),
        "grid_success_max": grouped["grid_success"].max(),
        "grid_mean_steps": grouped["grid_mean_steps"].mean(),
        "steps_over_direct_search": grouped["steps_over_direct_search"].mean(),
        "case_cycles_mean": grouped["case_cycles"].mean(),
        "case_cycles_max": grouped["case_cycles"].apply(lambda c: c.max() if c.notna().all() else np.nan),
        "case_reached": grouped["case_cycles"].count(),
        "best_eval_step_mean": grouped["best_eval_step"].mean(),
        "last_eval_success_mean": grouped["last_eval_success"].mean(),
        "last_eval_q_over_mc": grouped["last_eval_q_over_mc"].mean(),
        "last_eval_action_at_bound": grouped["last_eval_action_at_bound"].mean(),
        "late_actor_saturation": grouped["late_actor_saturation"].mean(),
        "late_actor_grad_norm": grouped["late_actor_grad_norm"].mean(),
        "training_minutes_mean": grouped["training_minutes"].mean(),
        "failed_simulations": grouped["failed_simulations"].sum(),
    }).loc[order]
    return out.reset_index()


def markdown_table(summary, overrides) -> str:
    """The learning page's ablation table (docs/learning.md).

    Args:
        summary: :func:`summary_table`'s DataFrame.
        overrides: run -> its config overrides (as in the config), shown as the run's settings.

    Returns:
        the Markdown table.
    """
    def settings(run):
        spec = overrides.get(run, {})
        return ", ".join(f"{k}={v}" for section in ("env", "agent", "training")
                         for k, v in (spec.get(section) or {}).items())

    def case(row):
        if not row.case_reached:
            return "never"
        worst = f"{row.case_cycles_max:.0f}" if np.isfinite(row.case_cycles_max) else "never"
        return f"{row.case_cycles_mean:.0f} ({worst}; {row.case_reached}/{row.seeds} arrive)"

    header = ["run", "settings (env, agent, training)", "seeds", "21×21 success: mean (min–max)",
              "mean steps to target", "steps / direct search's", "case study cycles: mean (worst seed)",
              "critic / MC return (last eval)", "deterministic actions at a bound", "actor tanh saturation",
              "actor gradient norm", "minutes per run"]
    return markdown.table(header, [
        (row.run, settings(row.run), row.seeds,
         f"{row.grid_success_mean:.1%} ({row.grid_success_min:.1%}–{row.grid_success_max:.1%})",
         f"{row.grid_mean_steps:.2f}", f"{row.steps_over_direct_search:.2f}", case(row),
         f"{row.last_eval_q_over_mc:.2f}", f"{row.last_eval_action_at_bound:.0%}", f"{row.late_actor_saturation:.0%}",
         f"{row.late_actor_grad_norm:.3f}", f"{row.training_minutes_mean:.1f}") for row in summary.itertuples()])
