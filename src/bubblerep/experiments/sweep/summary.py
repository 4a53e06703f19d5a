"""The training sweep (paper Section 3.1): learning curves, the per-run summary, the paper's findings.

Everything here reads the training logs (``log.nc``) the sweep's jobs wrote; a
run's network comes from the resolved config stored in its log. A curve is the
exponential moving average (EMA) over episodes, against the global step at each
episode's end; a run with several seeds is summarised by the mean over seeds.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr
from scipy.signal import lfilter

from ... import markdown
from .findings import label, one_seed_findings

# a run's late success: over "the last 10 % of episodes" (converged: sweep.findings.CONVERGED_SUCCESS)
LATE_FRACTION = 0.1


def ema(values, alpha: float) -> np.ndarray:
    """Exponential moving average y_i = α x_i + (1 - α) y_(i-1), started at y_0 = x_0.

    Args:
        values: the series x.
        alpha: the weight α of the newest value, in (0, 1].

    Returns:
        y, float64, the length of ``values``.
    """
    x = np.asarray(values, float)
    if x.size == 0:
        return x
    return lfilter([alpha], [1.0, alpha - 1.0], x, zi=[(1.0 - alpha) * x[0]])[0]


def network(log: xr.Dataset) -> tuple[str, tuple[int, ...]]:
    """The network of the run that wrote ``log``.

    Args:
        log: a training log.

    Returns:
        (activation, hidden layers).
    """
    agent = json.loads(log.attrs["config"])["agent"]
    return agent["activation"], tuple(agent["hidden_layers"])


def by_network(logs: Mapping[str, Sequence[xr.Dataset]]) -> dict[str, Sequence[xr.Dataset]]:
    """The runs ordered by activation, then depth, then width (the config's order is not kept by its JSON).

    Args:
        logs: run -> its seeds' training logs.

    Returns:
        the same mapping, reordered.
    """
    def key(run):
        activation, layers = network(logs[run][0])
        return activation, len(layers), layers, run

    return {run: logs[run] for run in sorted(logs, key=key)}


def network_label(log: xr.Dataset) -> str:
    """A run's network as the figures and tables name it (:func:`~bubblerep.experiments.sweep.findings.label`).

    Args:
        log: a training log.

    Returns:
        e.g. ``128-128 ReLU``.
    """
    return label(network(log))


def job_metrics(log: xr.Dataset, alpha: float) -> dict[str, float]:
    """One training job's summary.

    Args:
        log: its training log.
        alpha: the EMA weight (the paper's curves).

    Returns:
        final EMA return and episode length, late success rate, episodes, failed simulations, wall
        seconds, environment steps and their rate, and the best evaluation's success and mean steps.
    """
    n_late = max(1, int(np.ceil(LATE_FRACTION * log.sizes["episode"])))
    seconds = sum(float(v) for k, v in log.attrs.items() if k.startswith("seconds_"))
    steps = int(log.step[-1]) if log.sizes["step"] else 0
    has_episodes = log.sizes["episode"] > 0
    return {
        "final_ema_return": float(ema(log.episode_return, alpha)[-1]) if has_episodes else np.nan,
        "final_ema_length": float(ema(log.episode_length, alpha)[-1]) if has_episodes else np.nan,
        "late_success_rate": float(np.nanmean(log.episode_success[-n_late:])) if has_episodes else np.nan,
        "episodes": int(log.sizes["episode"]),
        "failed_simulations": int(log.failures[-1]) if steps else 0,
        "wall_seconds": seconds,
        "env_steps": steps,
        "env_steps_per_second": steps / seconds if seconds else np.nan,
        "best_eval_success": float(log.attrs.get("best_success", np.nan)),
        "best_eval_mean_steps": float(log.attrs.get("best_mean_steps", np.nan)),
    }


def summary_table(logs: Mapping[str, Sequence[xr.Dataset]], alpha: float):
    """Per run (:func:`by_network` order): network, seeds, mean over seeds of :func:`job_metrics`, findings.

    Args:
        logs: run -> its seeds' training logs.
        alpha: the EMA weight.

    Returns:
        a pandas DataFrame, one row per run.
    """
    import pandas as pd

    rows = []
    for run, seeds in by_network(logs).items():
        metrics = pd.DataFrame([job_metrics(log, alpha) for log in seeds])
        activation, layers = network(seeds[0])
        rows.append({"run": run, "activation": activation, "hidden_layers": "-".join(map(str, layers)),
                     "seeds": len(seeds), **metrics.mean().to_dict(),
                     "wall_seconds_total": float(metrics["wall_seconds"].sum()),
                     "failed_simulations": int(metrics["failed_simulations"].sum())})
    table = pd.DataFrame(rows)
    findings = one_seed_findings(table)
    table["paper_finding"] = [findings.get(run, ("", ""))[0] for run in table["run"]]
    table["verdict"] = [findings.get(run, ("", ""))[1] for run in table["run"]]
    return table


BEST_BY = {"success": "late_success_rate", "return": "final_ema_return"}


def best_runs(table, by: str = "success", k: int = 3) -> list[str]:
    """Fig. 4's rule: the ``k`` runs of highest late success or final EMA return (see :data:`BEST_BY`), ties
    broken by the shorter final EMA episode length.

    Args:
        table: :func:`summary_table`'s DataFrame.
        by: ``success`` or ``return``.
        k: how many.

    Returns:
        the runs' names, best first.
    """
    ranked = table.sort_values([BEST_BY[by], "final_ema_length"], ascending=[False, True], kind="stable")
    return ranked["run"].head(k).tolist()


def pick_by_ensemble(logs: Mapping[int, xr.Dataset], seeds: xr.Dataset) -> int:
    """The case-study policy's seed, by the rule fixed before the paper run: on the selection episode's ensemble
    (:func:`~bubblerep.experiments.evaluate.ensemble.seed_ensembles`, not the case study it is judged by) the largest
    share
    of members reaching the target, then the lowest median cycles, then
    :func:`~bubblerep.experiments.training.selection.pick_best_evaluated_seed`'s order.

    Args:
        logs: seed -> the case-study network's training log.
        seeds: the seeds' ensembles (``selection_cycles`` per seed and member).

    Returns:
        the chosen seed.
    """
    from ..evaluate.ensemble import summarise

    def key(seed):
        e, attrs = summarise(seeds.selection_cycles.sel(seed=seed).values), logs[seed].attrs
        return (-e.reached, e.median, -float(attrs.get("best_success", -np.inf)),
                float(attrs.get("best_mean_steps", np.inf)), seed)

    return min(logs, key=key)


def markdown_table(table) -> str:
    """The sweep page's table (docs/results/sweep.md).

    Args:
        table: :func:`summary_table`'s DataFrame.

    Returns:
        the Markdown table.
    """
    header = ["run", "network", "seeds", "final EMA return", "final EMA episode length", "late success", "failed sims",
              "wall min", "env steps/s", "paper's finding", "verdict"]
    return markdown.table(header, [
        (row.run, f"{row.hidden_layers} {row.activation}", row.seeds, f"{row.final_ema_return:.2f}",
         f"{row.final_ema_length:.2f}", f"{row.late_success_rate:.0%}", row.failed_simulations,
         f"{row.wall_seconds / 60:.1f}", f"{row.env_steps_per_second:.0f}", row.paper_finding, row.verdict)
        for row in table.itertuples()])
