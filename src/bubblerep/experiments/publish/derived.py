"""Tables a publish derives from a run's datasets too large to commit, so that a page's numbers have a source.

The case study's dataset (``results/RUN/evaluate/case_study.nc``, megabytes: every ensemble member's per-cycle
positions) is where the evaluation page's account of each controller's steps comes from; the publish commits
the per-step part of it as ``docs/evaluate/case_study_steps.csv``: per controller and step, the amplitudes it
chose and where the bubble was at the step's end.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from ...io import load_netcdf, write_text

CASE_STUDY = "results/{run}/evaluate/case_study.nc"
CASE_STUDY_STEPS = "docs/evaluate/case_study_steps.csv"
CASE_STUDY_COLUMNS = ("controller", "step", "cycle_end", "pa0_bar", "pa1_bar", "x_end_over_lambda")


def case_study_steps_csv(ds) -> str:
    """The case study's steps as CSV text (:data:`CASE_STUDY_COLUMNS`), the steps each controller played only.

    Args:
        ds: the case study's dataset (:func:`~bubblerep.experiments.evaluate.evaluation.case_study`).

    Returns:
        one row per controller and step, amplitudes in bar to 4 digits, positions in λ0 to 5.
    """
    cycles = int(ds.attrs["step_cycles"])
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CASE_STUDY_COLUMNS)
    for name in ds.controller.values:
        pa = ds.pa.sel(controller=name).values
        x_mean = ds.x_mean.sel(controller=name).values
        for step, (pa0, pa1) in zip(ds.step.values, pa):
            if np.isnan(pa0):  # past this controller's last step
                break
            cycle_end = int(step) * cycles
            writer.writerow([str(name), int(step), cycle_end, f"{pa0:.4f}", f"{pa1:.4f}",
                             f"{x_mean[cycle_end - 1]:.5f}"])
    return out.getvalue()


def derived_tables(run: str, root: Path) -> list[tuple[Path, Path]]:
    """The derived tables a publish of the run writes, each with the run's dataset it comes from (none where
    the run has not made that dataset).

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        (source, table) pairs.
    """
    source = root / CASE_STUDY.format(run=run)
    return [(source, root / CASE_STUDY_STEPS)] if source.is_file() else []


def write_derived_tables(run: str, root: Path) -> list[Path]:
    """Write :func:`derived_tables`.

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        the tables written.
    """
    return [write_text(table, case_study_steps_csv(load_netcdf(source))) for source, table in derived_tables(run, root)]
