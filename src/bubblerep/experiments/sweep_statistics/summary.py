"""The training findings judged on many seeds: the jobs' metrics, their curves, the stage's tables.

The paper drew six findings from one training run per network. Here every network is trained on
several seeds and each finding is judged by an interval (:mod:`.sweep_findings`, on the intervals of
:mod:`.bootstrap`). Per network this module gives the **mean over seeds** of the final EMA return, the
final EMA episode length and the late training success, with its bootstrap interval. The mean, not
the interquartile mean: a run either learns or it does not, and the findings are about that split
("does not converge"); the IQM of five seeds drops the best and the worst, which are the runs the
findings are about (docs: *Sweep on many seeds*).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from ... import markdown
from ..sweep.findings import paper_findings
from ..sweep.summary import LATE_FRACTION, by_network, ema, network
from .bootstrap import generator, mean_interval
from .findings import finding_table

METRICS = ("final_ema_return", "final_ema_length", "late_success_rate")


def episode_metrics(log: xr.Dataset, alpha: float) -> dict[str, float]:
    """One training job's three metrics.

    Args:
        log: its training log (whole, or :func:`episode_log`).
        alpha: the EMA weight of the paper's curves.

    Returns:
        final EMA return, final EMA episode length (steps) and late success (the last 10 % of episodes).
    """
    n = log.sizes["episode"]
    if n == 0:
        return dict.fromkeys(METRICS, np.nan)
    late = max(1, int(np.ceil(LATE_FRACTION * n)))
    return {"final_ema_return": float(ema(log.episode_return.values, alpha)[-1]),
            "final_ema_length": float(ema(log.episode_length.values, alpha)[-1]),
            "late_success_rate": float(np.nanmean(log.episode_success.values[-late:]))}


def job_table(logs: Mapping[str, Mapping[int, xr.Dataset]], alpha: float) -> xr.Dataset:
    """Per (run, seed): the network and the three metrics of :func:`episode_metrics`.

    Args:
        logs: run -> seed -> training log.
        alpha: the EMA weight.

    Returns:
        dims (run, seed); NaN where a run lacks a seed.
    """
    runs = list(logs)
    seeds = sorted({s for by_seed in logs.values() for s in by_seed})
    data = {m: np.full((len(runs), len(seeds)), np.nan) for m in METRICS}
    for i, run in enumerate(runs):
        for j, seed in enumerate(seeds):
            if seed in logs[run]:
                for m, v in episode_metrics(logs[run][seed], alpha).items():
                    data[m][i, j] = v
    nets = [network(next(iter(logs[run].values()))) for run in runs]
    return xr.Dataset({m: (("run", "seed"), v) for m, v in data.items()},
                      coords={"run": runs, "seed": seeds, "activation": ("run", [a for a, _ in nets]),
                              "hidden_layers": ("run", ["-".join(map(str, layers)) for _, layers in nets])})


def network_table(jobs: xr.Dataset, confidence: float, resamples: int, seed: int):
    """Per run: seeds, and per metric the mean over seeds with its bootstrap interval.

    Args:
        jobs: :func:`job_table`'s dataset.
        confidence, resamples, seed: the interval's level, resamples and bootstrap seed.

    Returns:
        a pandas DataFrame, one row per run.
    """
    import pandas as pd

    rows = []
    for run in jobs.run.values:
        row = {"run": str(run), "activation": str(jobs.activation.sel(run=run).values),
               "hidden_layers": str(jobs.hidden_layers.sel(run=run).values)}
        for m in METRICS:
            values = jobs[m].sel(run=run).values
            values = values[np.isfinite(values)]
            row["seeds"] = int(values.size)
            row[m], row[f"{m}_low"], row[f"{m}_high"] = mean_interval(
                values, confidence, resamples, generator(seed, f"{run}/{m}"))
        rows.append(row)
    return pd.DataFrame(rows)


def curves(logs: Mapping[str, Mapping[int, xr.Dataset]], alpha: float, points: int) -> xr.Dataset:
    """EMA return and episode length of every job on a common grid of global steps.

    Args:
        logs: run -> seed -> training log.
        alpha: the EMA weight.
        points: grid points from 0 to the earliest last episode's end over the jobs, so that every seed
            has a value at the last point (one seed alone there would make the mean jump).

    Returns:
        dims (run, seed, global_step); NaN before a job's first episode.
    """
    runs = list(logs)
    seeds = sorted({s for by_seed in logs.values() for s in by_seed})
    last = min(int(log.episode_end_step.values[-1]) for by_seed in logs.values() for log in by_seed.values()
               if log.sizes["episode"])
    grid = np.linspace(0, last, points)
    out = {name: np.full((len(runs), len(seeds), points), np.nan) for name in ("ema_return", "ema_length")}
    for i, run in enumerate(runs):
        for j, seed in enumerate(seeds):
            log = logs[run].get(seed)
            if log is None or not log.sizes["episode"]:
                continue
            x = log.episode_end_step.values
            for name, values in (("ema_return", log.episode_return), ("ema_length", log.episode_length)):
                out[name][i, j] = np.interp(grid, x, ema(values.values, alpha), left=np.nan, right=np.nan)
    return xr.Dataset({k: (("run", "seed", "global_step"), v) for k, v in out.items()},
                      coords={"run": runs, "seed": seeds, "global_step": grid})


def headline_table(scores: Mapping[int, tuple[float, float]], selected_seed: int, confidence: float,
                   resamples: int, seed: int):
    """The agent's headline results over the case-study network's seeds beside the selected policy's.

    Args:
        scores: seed -> (success on the final grid, case-study cycles; NaN when it never arrives).
        selected_seed: the seed whose policy Figs. 5–7 use.
        confidence, resamples, seed: the interval's level, resamples and bootstrap seed.

    Returns:
        a pandas DataFrame, one row per score: the selected policy's value, the mean over seeds (the
        cycles' over the seeds that arrive) and its interval, and how many seeds arrive.
    """
    import pandas as pd

    rows = []
    for column, name in enumerate(("grid_success", "case_cycles")):
        values = np.array([scores[s][column] for s in sorted(scores)], float)
        reached = values[np.isfinite(values)]
        mean, low, high = (mean_interval(reached, confidence, resamples, generator(seed, f"headline/{name}"))
                           if reached.size else (np.nan, np.nan, np.nan))
        rows.append({"quantity": name, "seeds": len(values), "seeds_with_value": int(reached.size), "mean": mean,
                     "low": low, "high": high, "min": float(np.nanmin(values)) if reached.size else np.nan,
                     "max": float(np.nanmax(values)) if reached.size else np.nan,
                     "selected_seed": selected_seed, "selected": float(scores[selected_seed][column]),
                     "per_seed": " ".join(f"{s}:{scores[s][column]:.4g}" for s in sorted(scores))})
    return pd.DataFrame(rows)


TABLES = ("network", "comparison", "finding", "headline")  # each a dimension of the statistics dataset


def statistics_dataset(logs: Mapping[str, Mapping[int, xr.Dataset]], scores: Mapping[int, tuple[float, float]],
                       selected_seed: int, *, alpha: float, confidence: float, resamples: int, seed: int,
                       curve_points: int) -> xr.Dataset:
    """Everything the stage computes, in one dataset.

    Args:
        logs: run -> seed -> training log.
        scores: seed -> the case-study network's (grid success, case-study cycles).
        selected_seed: the seed of the case-study policy.
        alpha: the EMA weight.
        confidence, resamples, seed: the interval's level, resamples and bootstrap seed.
        curve_points: points of the common step grid of the curves.

    Returns:
        the jobs' metrics (run, seed), their EMA curves (run, seed, global_step), and the tables of
        :data:`TABLES`, each along its own dimension with its columns prefixed by the table's name (read
        them back with :func:`tables`).
    """
    ordered = by_network({run: list(by_seed.values()) for run, by_seed in logs.items()})
    logs = {run: logs[run] for run in ordered}  # the sweep's order (activation, depth, width) in every table
    jobs = job_table(logs, alpha)
    findings = paper_findings()
    comparisons, verdicts = finding_table(jobs, findings, confidence, resamples, seed)
    frames = {"network": network_table(jobs, confidence, resamples, seed), "comparison": comparisons,
              "finding": verdicts, "headline": headline_table(scores, selected_seed, confidence, resamples, seed)}
    out = xr.merge([jobs, curves(logs, alpha, curve_points)])
    for name, frame in frames.items():
        for column in frame.columns:
            out[f"{name}_{column}"] = (name, frame[column].to_numpy())
    out.attrs.update({"confidence": confidence, "bootstrap_resamples": resamples, "bootstrap_seed": seed,
                      "ema_alpha": alpha, "statistic": "mean over seeds, percentile bootstrap interval"})
    return out


def tables(ds: xr.Dataset) -> dict:
    """The tables :func:`statistics_dataset` wrote.

    Args:
        ds: the statistics dataset (or its NetCDF file, opened).

    Returns:
        name -> pandas DataFrame.
    """
    import pandas as pd

    out = {}
    for name in TABLES:
        columns = {v.removeprefix(f"{name}_"): ds[v].values for v in ds.data_vars if ds[v].dims == (name,)}
        out[name] = pd.DataFrame(columns)
    return out


def check_run_config(stored: Mapping, expected: Mapping, where: str) -> None:
    """Refuse a run trained elsewhere unless it is the same job.

    It is the same job only if its config equals today's (execution keys aside), both resolved by today's
    code (a key added since, at its default, changes nothing a run computes).

    Args:
        stored: the run's recorded config.
        expected: the config today's pipeline would give the job.
        where: the run's file, named in the error.

    Raises:
        ParameterError: the configs differ (the differing keys named).
    """
    from ...params import ParameterError, canonical_json, results_only
    from ..training.runs import resolved_job_config

    stored, expected = resolved_job_config(stored), resolved_job_config(expected)
    if canonical_json(results_only(stored)) != canonical_json(results_only(expected)):
        differ = sorted(k for k in set(stored) | set(expected)
                        if canonical_json(results_only({k: stored.get(k)})) != canonical_json(
                            results_only({k: expected.get(k)})))
        raise ParameterError(f"{where} was trained on another config (sections {', '.join(differ)} differ): "
                             f"retrain it with sweep_statistics.runs_from: trained")


def _interval(value, low, high, fmt="{:.2f}") -> str:
    return f"{fmt.format(value)} [{fmt.format(low)}, {fmt.format(high)}]"


def _seeds_needed(value) -> str:
    if np.isnan(value):
        return ""
    return "no effect seen" if np.isinf(value) else f"{value:.0f}"


def markdown_tables(frames: Mapping[str, object]) -> str:
    """The documentation's tables: findings, comparisons, networks, the headline results.

    Args:
        frames: :func:`tables`'s frames.

    Returns:
        the Markdown, one table per frame with a heading.
    """
    pct = "{:.0%}"
    findings, comparisons, networks, headline = (frames[k] for k in ("finding", "comparison", "network", "headline"))
    tables = [
        markdown.table(["finding", "criterion", "seeds", "verdict", "comparisons reproduced / contradicted",
                        "one seed each (seed: verdict)", "seeds per network to resolve"],
                       [(r.finding, r.criterion, r.seeds, f"**{r.verdict}**",
                         f"{r.comparisons_reproduced} / {r.comparisons_contradicted} of {r.comparisons}",
                         r.one_seed_verdicts, _seeds_needed(r.seeds_to_resolve)) for r in findings.itertuples()]),
        markdown.table(["finding", "quantity", "metric", "estimate [95 % CI]", "verdict", "seeds to resolve"],
                       [(r.finding, r.quantity, r.metric, _interval(r.estimate, r.low, r.high), r.verdict,
                         _seeds_needed(r.seeds_to_resolve)) for r in comparisons.itertuples()]),
        markdown.table(["network", "seeds", "final EMA return", "final EMA episode length", "late success"],
                       [(f"{r.hidden_layers} {r.activation}", r.seeds,
                         _interval(r.final_ema_return, r.final_ema_return_low, r.final_ema_return_high, "{:.1f}"),
                         _interval(r.final_ema_length, r.final_ema_length_low, r.final_ema_length_high),
                         _interval(r.late_success_rate, r.late_success_rate_low, r.late_success_rate_high, pct))
                        for r in networks.itertuples()]),
    ]
    headline_rows = []
    for r in headline.itertuples():
        fmt = "{:.1%}" if r.quantity == "grid_success" else "{:.0f}"
        headline_rows.append((r.quantity, f"{r.seeds} ({r.seeds_with_value})", _interval(r.mean, r.low, r.high, fmt),
                              f"{fmt.format(r.min)}-{fmt.format(r.max)}",
                              f"{fmt.format(r.selected)} ({r.selected_seed})", r.per_seed))
    tables.append(markdown.table(["quantity", "seeds (with a value)", "mean [95 % CI]", "min-max",
                                  "selected policy (seed)", "per seed"], headline_rows))
    return "\n".join(tables)
