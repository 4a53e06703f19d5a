"""The paper's six training findings (:mod:`bubblerep.experiments.sweep.findings`) and their verdicts on many seeds.

The criteria were fixed before any of the runs were read:

* per comparison of networks X and Y on a metric, P(X > Y) with its stratified bootstrap interval
  (:mod:`.bootstrap`);
* a verdict from the interval alone: **reproduced** when it lies on the finding's side of the
  threshold (P(X > Y) above 0.5; for "does not converge", the late success below 50 %),
  **contradicted** when it lies on the other side, **unresolved** when it spans the threshold. A
  finding made of several comparisons is reproduced when all are, contradicted when any is.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from ..sweep.findings import Finding, Network, label
from .bootstrap import generator, improvement_interval, mean_interval, seeds_to_resolve

REPRODUCED, CONTRADICTED, UNRESOLVED = "reproduced", "contradicted", "unresolved"

NOT_COMPUTED = "not computed"  # the sweep has no run of a network the finding names

CHANCE = 0.5  # P(X > Y) of two networks that learn equally well

def verdict(low: float, high: float, threshold: float, finding_above: bool) -> str:
    """The criterion of a finding on its interval.

    Args:
        low, high: the interval.
        threshold: 0.5 for P(X > Y), the bound for an absolute finding.
        finding_above: whether the finding says the quantity lies above the threshold.

    Returns:
        reproduced (the interval on the finding's side), contradicted (on the other side) or unresolved
        (across it, or touching it).
    """
    above, below = low > threshold, high < threshold
    if above or below:
        return REPRODUCED if above == finding_above else CONTRADICTED
    return UNRESOLVED


def combined_verdict(verdicts: Sequence[str]) -> str:
    """The verdict of a finding made of several comparisons.

    Args:
        verdicts: its comparisons' verdicts.

    Returns:
        reproduced if every one is, contradicted if any is, not computed if none is contradicted and a
        network it names was not trained, else unresolved.
    """
    if any(v == CONTRADICTED for v in verdicts):
        return CONTRADICTED
    if any(v == NOT_COMPUTED for v in verdicts):
        return NOT_COMPUTED
    return REPRODUCED if all(v == REPRODUCED for v in verdicts) else UNRESOLVED


def _values(jobs: xr.Dataset, net: Network, metric: str) -> np.ndarray:
    run = run_of_network(jobs, net)
    values = jobs[metric].sel(run=run).values
    return values[np.isfinite(values)]


def run_of_network(jobs: xr.Dataset, net: Network) -> str:
    """The run that trained a network.

    Args:
        jobs: :func:`job_table`'s dataset.
        net: (activation, hidden layers).

    Returns:
        the run's name.

    Raises:
        KeyError: the sweep has no run of that network.
    """
    layers = "-".join(map(str, net[1]))
    match = [r for r, a, h in zip(jobs.run.values, jobs.activation.values, jobs.hidden_layers.values)
             if a == net[0] and h == layers]
    if not match:
        raise KeyError(f"no {label(net)} run in the sweep")
    return str(match[0])


def comparison_table(jobs: xr.Dataset, findings: Sequence[Finding], confidence: float, resamples: int, seed: int):
    """Per comparison (and per absolute bound): the point estimate, its interval, verdict, seeds to resolve.

    Args:
        jobs: :func:`job_table`'s dataset.
        findings: the findings (:func:`paper_findings`).
        confidence, resamples, seed: the interval's level, resamples and bootstrap seed.

    Returns:
        a pandas DataFrame, one row per comparison.
    """
    import pandas as pd

    rows = []
    for finding in findings:
        for c in finding.comparisons:
            if not has_values(jobs, c.metric, c.x, c.y):
                rows.append(_missing(finding, f"P({label(c.x)} > {label(c.y)})", c.metric, CHANCE))
                continue
            sign = -1.0 if c.lower_is_better else 1.0
            x, y = sign * _values(jobs, c.x, c.metric), sign * _values(jobs, c.y, c.metric)
            name = f"{label(c.x)} > {label(c.y)} on {c.metric}"
            point, low, high = improvement_interval(x, y, confidence, resamples, generator(seed, name))
            rows.append(_row(finding, f"P({label(c.x)} > {label(c.y)})", c.metric, point, low, high, CHANCE, True,
                             min(x.size, y.size)))
        if finding.absolute is not None:
            net, metric, bound = finding.absolute
            if not has_values(jobs, metric, net):
                rows.append(_missing(finding, f"mean {metric} of {label(net)}", metric, bound))
                continue
            values = _values(jobs, net, metric)
            point, low, high = mean_interval(values, confidence, resamples, generator(seed, f"{label(net)}/{metric}"))
            rows.append(_row(finding, f"mean {metric} of {label(net)}", metric, point, low, high, bound, False,
                             values.size))
    return pd.DataFrame(rows)


def has_values(jobs: xr.Dataset, metric: str, *nets: Network) -> bool:
    """Whether every network named was trained, with a value of ``metric`` on at least one seed.

    Args:
        jobs: :func:`job_table`'s dataset (or a selection of its seeds).
        metric: one of :data:`METRICS`.
        *nets: (activation, hidden layers) each.

    Returns:
        True if each has a run and a finite value.
    """
    try:
        return all(_values(jobs, net, metric).size for net in nets)
    except KeyError:
        return False


def _missing(finding, quantity, metric, threshold):
    return {"finding": finding.name, "quantity": quantity, "metric": metric, "estimate": np.nan, "low": np.nan,
            "high": np.nan, "threshold": threshold, "seeds": 0, "verdict": NOT_COMPUTED, "seeds_to_resolve": np.nan}


def _row(finding, quantity, metric, point, low, high, threshold, above, seeds):
    result = verdict(low, high, threshold, above)
    return {"finding": finding.name, "quantity": quantity, "metric": metric, "estimate": point, "low": low,
            "high": high, "threshold": threshold, "seeds": seeds, "verdict": result,
            "seeds_to_resolve": seeds_to_resolve(point, low, high, threshold, seeds) if result == UNRESOLVED
            else np.nan}


def finding_table(jobs: xr.Dataset, findings: Sequence[Finding], confidence: float, resamples: int, seed: int):
    """Per finding: the verdict on every seed together, the verdict each single seed would give (the paper's
    design), and, when unresolved, the seeds per network its unresolved comparisons need.

    Args:
        jobs: :func:`job_table`'s dataset.
        findings: the findings.
        confidence, resamples, seed: the interval's level, resamples and bootstrap seed.

    Returns:
        (:func:`comparison_table` on every seed, a pandas DataFrame with one row per finding).
    """
    import pandas as pd

    many = comparison_table(jobs, findings, confidence, resamples, seed)
    single = {s: comparison_table(jobs.sel(seed=[s]), findings, confidence, resamples, seed)
              for s in jobs.seed.values}
    rows = []
    for finding in findings:
        mine = many[many.finding == finding.name]
        one_seed = {int(s): combined_verdict(t[t.finding == finding.name].verdict.tolist()) for s, t in single.items()}
        result = combined_verdict(mine.verdict.tolist())
        rows.append({"finding": finding.name, "criterion": finding.criterion, "seeds": int(mine.seeds.min()),
                     "verdict": result, "comparisons": len(mine),
                     "comparisons_reproduced": int((mine.verdict == REPRODUCED).sum()),
                     "comparisons_contradicted": int((mine.verdict == CONTRADICTED).sum()),
                     "seeds_to_resolve": float(mine.seeds_to_resolve.max()) if result == UNRESOLVED else np.nan,
                     "one_seed_verdicts": " ".join(f"{s}:{v}" for s, v in one_seed.items()),
                     "first_seed_verdict": one_seed[min(one_seed)]})
    return many, pd.DataFrame(rows)
