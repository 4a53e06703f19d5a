"""Named sets of training runs: each run is the config's ``agent`` / ``training`` plus overrides.

The ``ablation`` config section (the learning study) is such a set, and so are the ``sweep`` section
(:mod:`~bubblerep.experiments.sweep.settings`) and the ``robustness`` section
(:mod:`~bubblerep.experiments.robustness.settings`); a run's
resolved config (all sections a training job reads, its seed included) is what
its Snakemake job passes and hashes, so editing one run retrains that run only.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ...agents.settings import DDPGSettings, TrainingSettings
from ...envs.randomization import Randomization
from ...envs.settings import EnvSettings
from ...params import ParameterError, Section, Solver, System, bounded, free_field

RUN_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")
OVERRIDDEN = ("env", "randomization", "agent", "training")  # the sections a run may override


@dataclass(frozen=True)
class RunSet(Section):
    """A config section of training runs (the ``ablation`` section: the learning study).

    ``runs`` maps a run's name to its overrides of ``env``, ``randomization``, ``agent`` and/or
    ``training`` keys and optionally its own ``seeds``. The final evaluation plays the exported policy
    deterministically from every pair of an ``eval_grid_points`` x ``eval_grid_points`` grid of
    (x0, x_T) for at most ``eval_max_steps`` steps. Build it with :meth:`from_config`, which checks
    every run against the sections it overrides.
    """

    SECTION: ClassVar[str] = "ablation"
    runs: Mapping[str, Mapping[str, Any]] = free_field(default_factory=dict, checked_by="RunSet.from_config",
                                                       doc="run name -> overrides (and its own seeds)")
    seeds: tuple[int, ...] = bounded((1,), 0, doc="the seeds of every run without its own")
    eval_grid_points: int = bounded(21, 1, doc="the final grid: this many x0 times this many x_T")
    eval_max_steps: int = bounded(15, 1, unit="actions per final-grid episode")

    @classmethod
    def from_config(cls, values: Mapping[str, Any] | None, config: Mapping[str, Any]) -> RunSet:
        """The section from its config mapping, every run validated against the sections it overrides.

        Args:
            values: the section's mapping (None: the defaults).
            config: the whole config (the base sections the runs override).

        Returns:
            the validated section.

        Raises:
            ParameterError: an unknown key, a bad value, or a run overriding a key its sections lack.
        """
        values = dict(values or {})
        runs = values.get("runs", cls.default_runs())
        if runs is None:
            runs = {}
        if not isinstance(runs, Mapping):
            raise ParameterError(f"{cls.SECTION}.runs must map run names to overrides, got {runs!r}")
        for name, spec in runs.items():
            where = f"{cls.SECTION}.runs.{name}"
            if not RUN_NAME.match(str(name)):
                raise ParameterError(f"{where}: a run name takes letters, digits, '_' and '-'")
            spec = spec or {}
            if not isinstance(spec, Mapping) or set(spec) - {*OVERRIDDEN, "seeds"}:
                raise ParameterError(f"{where} may hold {', '.join(OVERRIDDEN)} and seeds, got {spec!r}")
            if "seeds" in spec:
                distinct(f"{where}.seeds", _seeds(f"{where}.seeds", spec["seeds"]))
            try:
                _merged(config, spec, seed=1)
            except ParameterError as err:
                raise ParameterError(f"{where}: {err}") from None
        return cls.from_dict({**values, "runs": {k: dict(v or {}) for k, v in runs.items()}})

    @classmethod
    def default_runs(cls) -> dict[str, dict[str, Any]]:
        """The section's runs when the config names none.

        Returns:
            run name -> its overrides.
        """
        return {}

    def __post_init__(self) -> None:
        super().__post_init__()
        distinct(f"{self.SECTION}.seeds", self.seeds)

    def seeds_of(self, name: str) -> tuple[int, ...]:
        """The seeds of one run.

        Args:
            name: the run.

        Returns:
            its own seeds, or the section's.
        """
        return tuple(self.runs[name].get("seeds", self.seeds))

    def jobs(self) -> list[tuple[str, int]]:
        """Every training job of the section.

        Returns:
            (run, seed) pairs, in the config's order.
        """
        return [(name, seed) for name in self.runs for seed in self.seeds_of(name)]

    def run_config(self, config: Mapping[str, Any], name: str, seed: int) -> dict[str, Any]:
        """The resolved config of one training job: every section it reads, overrides applied, defaults filled in.

        Args:
            config: the whole config mapping (the base sections the run overrides).
            name: the run.
            seed: its ``training.seed``.

        Returns:
            the job's config, as ``bubblerep train --config-json`` takes it.
        """
        if name not in self.runs:
            raise ParameterError(f"{self.SECTION}.runs has no run {name!r}; runs: {', '.join(self.runs)}")
        return _merged(config, self.runs[name], seed)


def distinct(key: str, seeds) -> None:
    """Raise a :class:`ParameterError` naming ``key`` where ``seeds`` repeat one."""
    if len(set(seeds)) != len(seeds):
        raise ParameterError(f"{key} = {list(seeds)} must be distinct")


def _seeds(key: str, value) -> tuple[int, ...]:
    """A run's own seeds: a non-empty list of integers >= 0."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__") or not list(value):
        raise ParameterError(f"{key} = {value!r} must be a non-empty list of integers >= 0")
    seeds = list(value)
    if any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seeds):
        raise ParameterError(f"{key} = {value!r} must be integers >= 0")
    return tuple(seeds)


def resolved_job_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """A training job's config with every section resolved by today's code (defaults filled in).

    A job recorded before a key existed compares equal to today's when the key is at its default.

    Args:
        config: a job's config (as a training log records it).

    Returns:
        the resolved config.
    """
    return _merged(config, {}, int((config.get("training") or {}).get("seed", 1)))


def expected_core_minutes(job: Mapping[str, Any]) -> float:
    """A training job's expected cost, the pipeline's packing model (longest jobs first).

    Fitted to the Xeon paper run's stage times (docs/paper_run_xeon/stage_times.md, one job per core): at
    60 000 steps about 8 core-minutes for the simulation and a small network, plus the updates, which grow
    with the hidden layers' weights (64-64: 8.0, 128-128: 9.0, 256-256-256: 15.4 measured); an evaluation
    at several exact sizes (``training.eval_radii_um``) adds about a tenth of a run per extra size (the
    evaluation is 4-14 % of a run). A job on two bubbles (its config holds ``two_bubbles``) simulates at about
    2.8 times the cost (benchmarks/results/two_bubbles.json: the env step).

    Args:
        job: a resolved job config (:meth:`RunSet.run_config`).

    Returns:
        the expected core-minutes.
    """
    layers = job["agent"]["hidden_layers"]
    weights = sum(a * b for a, b in zip(layers, layers[1:]))
    extra_sizes = max(len(job["training"]["eval_radii_um"]) - 1, 0)
    simulation = 8.0 * (2.8 if "two_bubbles" in job else 1.0)
    per_60k_steps = simulation + 6e-5 * weights
    return job["training"]["total_env_steps"] / 60_000 * per_60k_steps * (1.0 + 0.1 * extra_sizes)


def _merged(config: Mapping[str, Any], spec: Mapping[str, Any], seed: int) -> dict[str, Any]:
    env, randomization, agent = ({**(config.get(key) or {}), **(spec.get(key) or {})} for key in OVERRIDDEN[:3])
    training = {**(config.get("training") or {}), **(spec.get("training") or {}), "seed": int(seed)}
    # every section resolved (defaults filled in), so a key left out and a key at its default agree
    return {**System.from_dict(config).to_dict(), "solver": Solver.from_dict(config.get("solver")).to_dict(),
            "env": EnvSettings.from_dict(env).to_dict(),
            "randomization": Randomization.from_dict(randomization).to_dict(),
            "agent": DDPGSettings.from_dict(agent).to_dict(),
            "training": TrainingSettings.from_dict(training).to_dict()}


