"""The training findings judged on many seeds: intervals over seeds, probabilities of improvement, verdicts.

The paper drew six findings from one training run per network. Here every network is trained on
several seeds and each finding is judged by an interval, with criteria fixed in this module before
any of the runs were read:

* per network, the **mean over seeds** of the final EMA return, the final EMA episode length and the
  late training success, with a percentile bootstrap confidence interval over seeds. The mean, not the
  interquartile mean: a run either learns or it does not, and the findings are about that split
  ("does not converge"); the IQM of five seeds drops the best and the worst, which are the runs the
  findings are about (docs: *Sweep on many seeds*);
* per comparison of networks X and Y on a metric, the **probability of improvement**

      P(X > Y) = (1 / (n_x n_y)) * sum_i sum_j ( [x_i > y_j] + 0.5 [x_i = y_j] ),

  the Mann-Whitney U statistic over n_x n_y (Agarwal et al. 2021), with a stratified bootstrap
  interval: the seeds of X and of Y are resampled independently;
* a verdict from the interval alone: **reproduced** when it lies on the finding's side of the
  threshold (P(X > Y) above 0.5; for "does not converge", the late success below 50 %),
  **contradicted** when it lies on the other side, **unresolved** when it spans the threshold. A
  finding made of several comparisons is reproduced when all are, contradicted when any is.

Every resampling draws from its own generator, seeded by the configured bootstrap seed and the name of
what it resamples, so each number is exactly reproducible and independent of the order of computation.
"""

from __future__ import annotations

import warnings
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy import stats

from .sweep import CONVERGED_SUCCESS, LATE_FRACTION, by_network, ema, network

REPRODUCED, CONTRADICTED, UNRESOLVED = "reproduced", "contradicted", "unresolved"
NOT_COMPUTED = "not computed"  # the sweep has no run of a network the finding names
CHANCE = 0.5  # P(X > Y) of two networks that learn equally well
METRICS = ("final_ema_return", "final_ema_length", "late_success_rate")

Network = tuple[str, tuple[int, ...]]  # (activation, hidden layers)


@dataclass(frozen=True)
class Comparison:
    """P(X > Y) on ``metric``; ``lower_is_better`` compares -metric (shorter episodes are better)."""

    x: Network
    y: Network
    metric: str
    lower_is_better: bool = False


@dataclass(frozen=True)
class Finding:
    """A paper finding: comparisons that must all hold, or (``threshold``) an absolute bound on a mean."""

    name: str
    criterion: str
    comparisons: tuple[Comparison, ...] = ()
    absolute: tuple[Network, str, float] | None = None  # (network, metric, the mean must lie below this)


def _relu(*layers: int) -> Network:
    return "relu", tuple(layers)


RELU_NETWORKS = (_relu(64, 64), _relu(128, 128), _relu(256, 256), _relu(128, 128, 128), _relu(256, 256, 256),
                 _relu(128))
BEST_RELU, TANH_BEST = _relu(128, 128), ("tanh", (256, 256))


def paper_findings() -> tuple[Finding, ...]:
    """The six training findings of the paper (Section 3.1), as comparisons between networks.

    Returns:
        the findings, each with its criterion in words.
    """
    others = [n for n in RELU_NETWORKS if n != BEST_RELU]
    larger = [_relu(256, 256), _relu(128, 128, 128), _relu(256, 256, 256)]
    return (
        Finding("two hidden layers of 128 is the best ReLU network",
                "P(128-128 > Y) above 0.5 on the final EMA return for every other ReLU network Y",
                tuple(Comparison(BEST_RELU, y, "final_ema_return") for y in others)),
        *(Finding(f"larger ReLU networks did worse ({'-'.join(map(str, y[1]))})",
                  f"P(128-128 > {label(y)}) above 0.5 on the final EMA return",
                  (Comparison(BEST_RELU, y, "final_ema_return"),)) for y in larger),
        Finding("one hidden layer does not converge", "mean late training success of 128 ReLU below 50 %",
                absolute=(_relu(128), "late_success_rate", CONVERGED_SUCCESS)),
        Finding("Tanh converges slightly better, with the shortest episodes (256-256)",
                "P(256-256 Tanh > Y) above 0.5 on the final EMA return and on the final EMA episode length "
                "(shorter is better) for every ReLU network Y",
                tuple(Comparison(TANH_BEST, y, metric, metric == "final_ema_length")
                      for y in RELU_NETWORKS for metric in ("final_ema_return", "final_ema_length"))),
    )


def label(net: Network) -> str:
    """A network as the tables name it.

    Args:
        net: (activation, hidden layers).

    Returns:
        e.g. ``128-128 ReLU``.
    """
    activation, layers = net
    return f"{'-'.join(map(str, layers))} {'Tanh' if activation == 'tanh' else 'ReLU'}"


def episode_log(log: xr.Dataset) -> xr.Dataset:
    """The per-episode part of a training log (what the statistics read), its attributes kept.

    The per-step series (losses, throughput) are dropped, so that a shipped run is about a tenth of its log.

    Args:
        log: a whole training log.

    Returns:
        the ``episode`` variables, with the total steps and failed simulations kept as attributes
        ``env_steps`` and ``failed_simulations``.
    """
    steps = log.sizes.get("step", 0)
    out = log.drop_dims("step") if "step" in log.dims else log.copy()
    out.attrs.update({"env_steps": int(log.step[-1]) if steps else 0,
                      "failed_simulations": int(log.failures[-1]) if steps else 0})
    return out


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


def generator(seed: int, name: str) -> np.random.Generator:
    """The generator of one resampling: the configured seed and a stable hash (CRC-32) of what is resampled.

    Args:
        seed: ``sweep_statistics.bootstrap_seed``.
        name: what is resampled (a run and metric, or a comparison).

    Returns:
        a fresh generator, the same for the same arguments on every machine.
    """
    return np.random.default_rng([seed, zlib.crc32(name.encode())])


def mean_interval(values: Sequence[float], confidence: float, resamples: int,
                  rng: np.random.Generator) -> tuple[float, float, float]:
    """The mean over seeds and its percentile bootstrap interval.

    Args:
        values: one value per seed.
        confidence: the interval's level, e.g. 0.95.
        resamples: bootstrap resamples.
        rng: the resampling's generator (:func:`generator`).

    Returns:
        (mean, low, high); one seed (or equal values) gives the value three times.
    """
    x = np.asarray(values, float)
    if x.size == 1 or np.all(x == x[0]):
        return float(x.mean()), float(x.mean()), float(x.mean())
    res = stats.bootstrap((x,), np.mean, confidence_level=confidence, n_resamples=resamples,
                          method="percentile", rng=rng, vectorized=True)
    return float(x.mean()), float(res.confidence_interval.low), float(res.confidence_interval.high)


def probability_of_improvement(x, y, axis: int = -1) -> np.ndarray:
    """P(X > Y) = U / (n_x n_y), U the Mann-Whitney statistic of X against Y: ties count one half.

    Args:
        x, y: samples along ``axis``, any leading (batch) axes broadcast.
        axis: the axis of the samples.

    Returns:
        P(X > Y), the shape of the leading axes.
    """
    x, y = np.moveaxis(np.asarray(x, float), axis, -1), np.moveaxis(np.asarray(y, float), axis, -1)
    greater = x[..., :, None] > y[..., None, :]
    ties = x[..., :, None] == y[..., None, :]
    return (greater + 0.5 * ties).mean(axis=(-2, -1))


def improvement_interval(x: Sequence[float], y: Sequence[float], confidence: float, resamples: int,
                         rng: np.random.Generator) -> tuple[float, float, float]:
    """P(X > Y) with a stratified percentile bootstrap: X's and Y's seeds resampled apart.

    Args:
        x, y: one value per seed of each network.
        confidence: the interval's level.
        resamples: bootstrap resamples.
        rng: the resampling's generator.

    Returns:
        (P(X > Y), low, high); a network of one seed has nothing to resample, so only the other's seeds are.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    point = float(probability_of_improvement(x, y))
    if x.size == 1 and y.size == 1:
        return point, point, point
    if x.size == 1 or y.size == 1:  # scipy resamples only samples of two or more: resample the other alone
        one, many = (x, y) if x.size == 1 else (y, x)

        def statistic(resampled, axis=-1):
            resampled = np.moveaxis(resampled, axis, -1)
            fixed = np.broadcast_to(one, resampled.shape[:-1] + (1,))
            pair = (fixed, resampled) if x.size == 1 else (resampled, fixed)
            return probability_of_improvement(*pair)

        data = (many,)
    else:
        data, statistic = (x, y), probability_of_improvement
    res = stats.bootstrap(data, statistic, confidence_level=confidence, n_resamples=resamples, method="percentile",
                          rng=rng, vectorized=True, paired=False)
    return point, float(res.confidence_interval.low), float(res.confidence_interval.high)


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


def seeds_to_resolve(point: float, low: float, high: float, threshold: float, seeds: int) -> float:
    """Seeds per network that would resolve an unresolved interval at the observed effect.

    The interval's half-width toward the threshold shrinks as 1/sqrt(n): it clears the threshold once
    n > seeds (half-width / |point - threshold|)^2.

    Args:
        point, low, high: the estimate and its interval.
        threshold: the finding's threshold.
        seeds: the seeds per network behind the interval.

    Returns:
        the seeds per network (rounded up, at least one more than now); infinite when no effect is observed.
    """
    effect = abs(point - threshold)
    if effect == 0:
        return np.inf
    half_width = point - low if point > threshold else high - point
    needed = seeds * (half_width / effect) ** 2
    return float(max(seeds + 1, int(np.ceil(needed - 1e-9))))  # 1e-9: 9.000000001 seeds are 9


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


def _values(jobs: xr.Dataset, net: Network, metric: str) -> np.ndarray:
    run = run_of(jobs, net)
    values = jobs[metric].sel(run=run).values
    return values[np.isfinite(values)]


def run_of(jobs: xr.Dataset, net: Network) -> str:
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


def pointwise_band(values: np.ndarray, confidence: float, resamples: int, rng: np.random.Generator):
    """Mean over seeds (axis 0) at every point, and its pointwise percentile bootstrap interval.

    Args:
        values: (seeds, points); NaN where a seed has no value.
        confidence: the interval's level.
        resamples: bootstrap resamples.
        rng: the resampling's generator.

    Returns:
        (mean, low, high), each (points,).
    """
    values = np.asarray(values, float)
    with warnings.catch_warnings():  # a point where every seed is NaN (before the first episode)
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(values, axis=0)
        if values.shape[0] == 1:
            return mean, mean, mean
        picks = rng.integers(0, values.shape[0], size=(resamples, values.shape[0]))
        means = np.nanmean(values[picks], axis=1)
        tail = 100 * (1 - confidence) / 2
        low, high = np.nanpercentile(means, [tail, 100 - tail], axis=0)
    return mean, low, high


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
    from ..params import ParameterError, canonical_json, results_only
    from .runs import resolved_job_config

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
    lines = ["| finding | criterion | seeds | verdict | comparisons reproduced / contradicted | one seed each "
             "(seed: verdict) | seeds per network to resolve |", "|---|---|---|---|---|---|---|"]
    for r in findings.itertuples():
        lines.append(f"| {r.finding} | {r.criterion} | {r.seeds} | **{r.verdict}** | {r.comparisons_reproduced} / "
                     f"{r.comparisons_contradicted} of {r.comparisons} | {r.one_seed_verdicts} "
                     f"| {_seeds_needed(r.seeds_to_resolve)} |")
    lines += ["", "| finding | quantity | metric | estimate [95 % CI] | verdict | seeds to resolve |",
              "|---|---|---|---|---|---|"]
    for r in comparisons.itertuples():
        lines.append(f"| {r.finding} | {r.quantity} | {r.metric} | {_interval(r.estimate, r.low, r.high)} "
                     f"| {r.verdict} | {_seeds_needed(r.seeds_to_resolve)} |")
    lines += ["", "| network | seeds | final EMA return | final EMA episode length | late success |",
              "|---|---|---|---|---|"]
    for r in networks.itertuples():
        lines.append(f"| {r.hidden_layers} {r.activation} | {r.seeds} "
                     f"| {_interval(r.final_ema_return, r.final_ema_return_low, r.final_ema_return_high, '{:.1f}')} "
                     f"| {_interval(r.final_ema_length, r.final_ema_length_low, r.final_ema_length_high)} "
                     f"| {_interval(r.late_success_rate, r.late_success_rate_low, r.late_success_rate_high, pct)} |")
    lines += ["", "| quantity | seeds (with a value) | mean [95 % CI] | min-max | selected policy (seed) | per seed |",
              "|---|---|---|---|---|---|"]
    for r in headline.itertuples():
        fmt = "{:.1%}" if r.quantity == "grid_success" else "{:.0f}"
        lines.append(f"| {r.quantity} | {r.seeds} ({r.seeds_with_value}) | {_interval(r.mean, r.low, r.high, fmt)} "
                     f"| {fmt.format(r.min)}-{fmt.format(r.max)} | {fmt.format(r.selected)} ({r.selected_seed}) "
                     f"| {r.per_seed} |")
    return "\n".join(lines) + "\n"
