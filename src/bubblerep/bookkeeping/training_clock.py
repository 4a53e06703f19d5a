"""What each training job of a study cost by its own clock: the trainer's four timers (simulation, updates,
evaluation, the rest; ``seconds_*`` in every training log, shipped in each job's ``episodes.nc``), summed per
run and over the runs given, as a table the study's page embeds. A job resumed from a checkpoint counts every
segment up to it (the timers travel with the checkpoint); work lost to a stop after the last checkpoint is not
counted.
"""

from __future__ import annotations

from pathlib import Path

from .. import markdown

TIMERS = ("seconds_simulation", "seconds_updates", "seconds_evaluation", "seconds_other")


def job_minutes(log: str | Path) -> float:
    """A training log's own clock in minutes: the sum of its :data:`TIMERS`.

    Raises:
        ValueError: a log without them (not a training log).
    """
    import netCDF4

    with netCDF4.Dataset(log) as ds:
        missing = [name for name in TIMERS if name not in ds.ncattrs()]
        if missing:
            raise ValueError(f"{log}: not a training log (no {', '.join(missing)})")
        return sum(float(getattr(ds, name)) for name in TIMERS) / 60.0


def run_logs(folder: str | Path, name: str = "episodes.nc") -> list[Path]:
    """A run's jobs' logs, ``folder/seed*/NAME``, in seed order."""
    logs = sorted(Path(folder).glob(f"seed*/{name}"), key=lambda p: int(p.parent.name.removeprefix("seed")))
    if not logs:
        raise FileNotFoundError(f"no seed*/{name} under {folder}")
    return logs


def clock_table(runs: dict[str, str | Path]) -> str:
    """One row per run (its seeds, each seed's minutes, the run's sum) and the sum over them all.

    Args:
        runs: run name -> its folder (``seed*/episodes.nc`` under it), in the table's order.

    Returns:
        the Markdown table.
    """
    rows, total = [], 0.0
    for run, folder in runs.items():
        logs = run_logs(folder)
        minutes = [job_minutes(log) for log in logs]
        total += sum(minutes)
        rows.append([f"`{run}`", ", ".join(p.parent.name.removeprefix("seed") for p in logs),
                     " + ".join(f"{m:.1f}" for m in minutes), f"{sum(minutes):.1f}"])
    rows.append(["**all**", "", "", f"**{total:.1f}**"])
    return markdown.table(["run", "seeds", "minutes per seed (its own clock)", "minutes"], rows)
