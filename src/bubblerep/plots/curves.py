"""Learning curves over seeds: the mean as a line, the range across seeds as a band."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def band(ax, curves: Sequence[tuple[np.ndarray, np.ndarray]], color, label: str, **line) -> None:
    """Plot the mean of ``(x, y)`` curves (on the union of their x) and, for several, their min-max band."""
    grid = np.unique(np.concatenate([x for x, _ in curves]))
    ys = np.array([np.interp(grid, x, y, right=np.nan) for x, y in curves])
    suffix = f" ({len(curves)} seeds)" if len(curves) > 1 else ""
    ax.plot(grid, np.nanmean(ys, axis=0), color=color, lw=1.4, label=label + suffix, **line)
    if len(curves) > 1:
        ax.fill_between(grid, np.nanmin(ys, axis=0), np.nanmax(ys, axis=0), color=color, alpha=0.2, lw=0)
