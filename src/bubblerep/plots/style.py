"""Shared look of the figures and the one way they are saved (PNG and PDF, atomically)."""

from __future__ import annotations

import functools
import os
from collections.abc import Callable
from pathlib import Path

import matplotlib as mpl
from matplotlib.figure import Figure

FORMATS = ("png", "pdf")
#: the paper colours the f0 component red and the f1 component blue
COMPONENT_COLORS = {"f0": "#c0392b", "f1": "#1f5fa8"}
RC = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "figure.constrained_layout.use": True,
    "savefig.bbox": "tight",
}


def house_style():
    """Context in which a whole figure is built and drawn (axes, legends, text take the style)."""
    return mpl.rc_context(RC)


def styled(plot: Callable[..., Figure]) -> Callable[..., Figure]:
    """Decorator of a figure module's ``plot``: the whole figure is built inside the house style."""
    @functools.wraps(plot)
    def build(*args, **kwargs) -> Figure:
        with house_style():
            return plot(*args, **kwargs)
    return build


def new_figure(width_in: float = 6.0, height_in: float = 4.0) -> Figure:
    """A figure without pyplot (no global state, no GUI backend); call it inside :func:`styled` code."""
    return Figure(figsize=(width_in, height_in))


def save_figure(fig: Figure, stem: str | os.PathLike, dpi: int = 200) -> list[Path]:
    """Write ``stem.png`` and ``stem.pdf``, each atomically."""
    from ..io import atomic_path

    stem = Path(stem)
    written = []
    with house_style():
        for ext in FORMATS:
            path = stem.with_name(f"{stem.name}.{ext}")
            with atomic_path(path, suffix=f".{ext}") as tmp:
                fig.savefig(tmp, dpi=dpi, format=ext, metadata=None if ext == "pdf" else {"Software": "bubblerep"})
            written.append(path)
    return written
