"""Bootstrap intervals over seeds, and the probability of improvement between two sets of seeds.

* the **mean over seeds** with a percentile bootstrap confidence interval;
* the **probability of improvement**

      P(X > Y) = (1 / (n_x n_y)) * sum_i sum_j ( [x_i > y_j] + 0.5 [x_i = y_j] ),

  the Mann-Whitney U statistic over n_x n_y (Agarwal et al. 2021), with a stratified bootstrap
  interval: the seeds of X and of Y are resampled independently;
* how many seeds would resolve an interval that spans its threshold, at the observed effect.

Every resampling draws from its own generator, seeded by the configured bootstrap seed and the name of
what it resamples, so each number is exactly reproducible and independent of the order of computation.
"""

from __future__ import annotations

import warnings
import zlib
from collections.abc import Sequence

import numpy as np
from scipy import stats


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
