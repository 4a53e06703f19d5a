"""What an integration returns: one trajectory, or a batch of them (arrays with a leading run axis)."""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np
import xarray as xr

from ..io import cf_attrs
from .status import STATUS_FLAG_ATTRS, Status

STATE_NAMES = ("R/R0", "d(R/R0)/dtau", "x/lambda0", "d(x/lambda0)/dtau")


@dataclass(frozen=True)
class Trajectory:
    """One integrated trajectory (dimensionless; tau in acoustic cycles of f0)."""

    #: final state [R/R0, d(R/R0)/dtau, x/lambda0, d(x/lambda0)/dtau]
    state: np.ndarray
    #: final time in cycles (the failure time if status is not OK)
    tau: float
    #: step proposal (cycles) to continue with
    h_next_cycles: float
    #: per recorded cycle: mean x/lambda0, min and max R/R0 over the step points
    x_mean: np.ndarray
    r_min: np.ndarray
    r_max: np.ndarray
    accepted_steps: int
    #: None where the integrator does not report it (LSODA)
    rejected_steps: int | None
    status: Status
    #: right-hand side evaluations
    rhs_evaluations: int

    @property
    def x_final(self) -> float:
        return float(self.state[2])

    @property
    def ok(self) -> bool:
        return self.status == Status.OK

    def summary(self) -> dict:
        """Plain-type summary (JSON-ready).

        Returns:
            final position (λ0) and radius (R/R0), radius extrema (None for NaN-only records), final time
            (cycles), step counts, RHS evaluations and the status name.
        """
        def extreme(fn, values):
            values = values[np.isfinite(values)]
            return float(fn(values)) if values.size else None

        return {
            "x_final": self.x_final,
            "r_final": float(self.state[0]),
            "r_min": extreme(np.min, self.r_min),
            "r_max": extreme(np.max, self.r_max),
            "tau_final": float(self.tau),
            "accepted_steps": int(self.accepted_steps),
            "rejected_steps": None if self.rejected_steps is None else int(self.rejected_steps),
            "rhs_evaluations": int(self.rhs_evaluations),
            "status": self.status.name,
        }

    def to_dataset(self, first_cycle: int) -> xr.Dataset:
        """Per-cycle record as a Dataset.

        Args:
            first_cycle: the index of the first recorded cycle (0 = the start).

        Returns:
            ``x_mean``, ``r_min``, ``r_max`` on dim ``cycle``, ``final_state`` and ``status``; step counts,
            RHS evaluations and the final time as attributes.
        """
        cycle = np.arange(first_cycle, first_cycle + self.x_mean.size)
        ds = xr.Dataset(
            {
                "x_mean": ("cycle", self.x_mean, cf_attrs("1", "cycle-mean bubble position x/lambda0")),
                "r_min": ("cycle", self.r_min, cf_attrs("1", "minimum bubble radius R/R0 in the cycle")),
                "r_max": ("cycle", self.r_max, cf_attrs("1", "maximum bubble radius R/R0 in the cycle")),
                "final_state": ("state", np.asarray(self.state, float),
                                cf_attrs("1", "dimensionless state at the end")),
                "status": ((), np.int8(self.status), {"long_name": "integration status", **STATUS_FLAG_ATTRS}),
            },
            coords={
                "cycle": ("cycle", cycle, cf_attrs("1", "acoustic cycle of f0 (0 = start)")),
                "state": ("state", list(STATE_NAMES), {"long_name": "state component"}),
            },
        )
        ds.attrs.update({
            "accepted_steps": int(self.accepted_steps),
            "rejected_steps": -1 if self.rejected_steps is None else int(self.rejected_steps),
            "rhs_evaluations": int(self.rhs_evaluations),
            "tau_final": float(self.tau),
        })
        return ds


@dataclass(frozen=True)
class BatchResult:
    """Many independent trajectories; every array has the run axis first."""

    state: np.ndarray  # (n, 4)
    tau: np.ndarray  # (n,)
    h_next_cycles: np.ndarray  # (n,)
    x_mean: np.ndarray  # (n, n_record)
    r_min: np.ndarray
    r_max: np.ndarray
    accepted_steps: np.ndarray  # (n,) int64
    rejected_steps: np.ndarray
    status: np.ndarray  # (n,) int64, Status codes
    stages: int = 6  # RHS evaluations per accepted step of the method (a rejected step takes one fewer)

    def __len__(self) -> int:
        return self.tau.shape[0]

    def take(self, rows: np.ndarray) -> BatchResult:
        """Some runs as a new batch.

        Args:
            rows: indices (repeats allowed).

        Returns:
            the batch of those runs, in that order.
        """
        return replace(self, **{f.name: getattr(self, f.name)[rows] for f in fields(self) if f.name != "stages"})

    @property
    def n_failed(self) -> int:
        return int(np.count_nonzero(self.status != Status.OK))

    def trajectory(self, i: int) -> Trajectory:
        """One run as a :class:`Trajectory`.

        Args:
            i: the run's index.

        Returns:
            its trajectory (copies), RHS evaluations counted from the method's stages.
        """
        return Trajectory(
            state=self.state[i].copy(), tau=float(self.tau[i]), h_next_cycles=float(self.h_next_cycles[i]),
            x_mean=self.x_mean[i].copy(), r_min=self.r_min[i].copy(), r_max=self.r_max[i].copy(),
            accepted_steps=int(self.accepted_steps[i]), rejected_steps=int(self.rejected_steps[i]),
            status=Status(int(self.status[i])),
            rhs_evaluations=self.stages * int(self.accepted_steps[i])
            + (self.stages - 1) * int(self.rejected_steps[i]),
        )
