"""Named sets of training runs: each run is the config's ``agent`` / ``training`` plus overrides.

The ``ablation`` config section (the learning study), the ``sweep`` section (the paper's
architectures and activations, Figs. 3-4) and the ``robustness`` section (the robust policy's
training, with the perturbation levels it is judged on) are such sets; a run's
resolved config (all sections a training job reads, its seed included) is what
its Snakemake job passes and hashes, so editing one run retrains that run only.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

from ..agents.settings import DDPGSettings, TrainingSettings
from ..envs.randomization import Randomization
from ..envs.settings import EnvSettings
from ..params import ParameterError, Solver, System

RUN_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")
OVERRIDDEN = ("env", "randomization", "agent", "training")  # the sections a run may override


@dataclass(frozen=True)
class RunSet:
    """A config section of runs: ``runs`` (name -> overrides), default ``seeds``, and the final evaluation.

    A run's overrides hold ``env``, ``randomization``, ``agent`` and/or ``training`` key overrides and
    optionally its own ``seeds``. The final evaluation plays the exported policy deterministically from every
    pair of an ``eval_grid_points`` x ``eval_grid_points`` grid of (x0, x_T) for at most
    ``eval_max_steps`` steps.
    """

    section: str
    runs: Mapping[str, Mapping[str, Any]]
    seeds: tuple[int, ...] = (1,)
    eval_grid_points: int = 21
    eval_max_steps: int = 15

    KEYS: ClassVar[tuple[str, ...]] = ("runs", "seeds", "eval_grid_points", "eval_max_steps")
    DEFAULT_RUNS: ClassVar[Mapping[str, Mapping[str, Any]]] = {}

    @classmethod
    def from_dict(cls, section: str, values: Mapping[str, Any] | None,
                  config: Mapping[str, Any]) -> RunSet:
        """Validate every run against the agent and training sections it overrides."""
        values = dict(values or {})
        unknown = sorted(set(values) - set(cls.KEYS))
        if unknown:
            raise ParameterError(f"unknown key(s) {', '.join(f'{section}.{k}' for k in unknown)}; "
                                 f"allowed: {', '.join(cls.KEYS)}")
        seeds = _seeds(f"{section}.seeds", values.get("seeds", [1]))
        for key in ("eval_grid_points", "eval_max_steps"):
            value = values.get(key, getattr(cls, key))
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ParameterError(f"{section}.{key} = {value!r} must be an integer >= 1")
        runs = values.get("runs", cls.DEFAULT_RUNS) or {}
        if not isinstance(runs, Mapping):
            raise ParameterError(f"{section}.runs must map run names to overrides, got {runs!r}")
        for name, spec in runs.items():
            where = f"{section}.runs.{name}"
            if not RUN_NAME.match(str(name)):
                raise ParameterError(f"{where}: a run name takes letters, digits, '_' and '-'")
            spec = spec or {}
            if not isinstance(spec, Mapping) or set(spec) - {*OVERRIDDEN, "seeds"}:
                raise ParameterError(f"{where} may hold {', '.join(OVERRIDDEN)} and seeds, got {spec!r}")
            if "seeds" in spec:
                _seeds(f"{where}.seeds", spec["seeds"])
            try:
                _merged(config, spec, seed=1)
            except ParameterError as err:
                raise ParameterError(f"{where}: {err}") from None
        runs = {k: dict(v or {}) for k, v in runs.items()}
        return cls(section=section, runs=runs, seeds=seeds,
                   eval_grid_points=values.get("eval_grid_points", cls.eval_grid_points),
                   eval_max_steps=values.get("eval_max_steps", cls.eval_max_steps),
                   **cls._extra_keys(section, values, runs))

    @classmethod
    def _extra_keys(cls, section: str, values: Mapping[str, Any], runs: Mapping[str, Any]) -> dict[str, Any]:
        """The keys a subclass adds to ``KEYS``, validated."""
        return {}

    def seeds_of(self, name: str) -> tuple[int, ...]:
        return tuple(self.runs[name].get("seeds", self.seeds))

    def jobs(self) -> list[tuple[str, int]]:
        """Every (run, seed), in the config's order."""
        return [(name, seed) for name in self.runs for seed in self.seeds_of(name)]

    def run_config(self, config: Mapping[str, Any], name: str, seed: int) -> dict[str, Any]:
        """The resolved config of one training job: every section it reads, overrides applied, defaults filled in."""
        if name not in self.runs:
            raise ParameterError(f"{self.section}.runs has no run {name!r}; runs: {', '.join(self.runs)}")
        return _merged(config, self.runs[name], seed)


def _seeds(key: str, value) -> tuple[int, ...]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__") or not list(value):
        raise ParameterError(f"{key} = {value!r} must be a non-empty list of integers >= 0")
    seeds = list(value)
    if any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seeds) or len(set(seeds)) != len(seeds):
        raise ParameterError(f"{key} = {value!r} must be distinct integers >= 0")
    return tuple(seeds)


def _merged(config: Mapping[str, Any], spec: Mapping[str, Any], seed: int) -> dict[str, Any]:
    env, randomization, agent = ({**(config.get(key) or {}), **(spec.get(key) or {})} for key in OVERRIDDEN[:3])
    training = {**(config.get("training") or {}), **(spec.get("training") or {}), "seed": int(seed)}
    # every section resolved (defaults filled in), so a key left out and a key at its default agree
    return {**System.from_dict(config).to_dict(), "solver": Solver.from_dict(config.get("solver")).to_dict(),
            "env": EnvSettings.from_dict(env).to_dict(),
            "randomization": Randomization.from_dict(randomization).to_dict(),
            "agent": DDPGSettings.from_dict(agent).to_dict(),
            "training": TrainingSettings.from_dict(training).to_dict()}


def _network_run(activation: str, *layers: int) -> tuple[str, dict[str, Any]]:
    return f"{activation}_{'_'.join(map(str, layers))}", {"agent": {"hidden_layers": list(layers),
                                                                     "activation": activation}}


@dataclass(frozen=True)
class Sweep(RunSet):
    """The ``sweep`` section: network sizes and activations with Table 1 fixed (paper Section 3.1, Figs. 3-4).

    ``case_study`` names the run whose policy every later stage uses (the seed with the best
    evaluation during training, when the run has several); ``case_study_policy: committed``
    makes those stages use the shipped ``models/case_study_policy.pt`` instead of training.
    """

    case_study: str = "tanh_256_256"
    case_study_policy: str = "trained"

    KEYS: ClassVar[tuple[str, ...]] = (*RunSet.KEYS, "case_study", "case_study_policy")
    POLICY_SOURCES: ClassVar[tuple[str, ...]] = ("trained", "committed")
    # the paper's eight networks, one seed each (Section 3.1)
    DEFAULT_RUNS: ClassVar[Mapping[str, Mapping[str, Any]]] = dict(
        [_network_run("relu", *layers) for layers in ((64, 64), (128, 128), (256, 256), (128, 128, 128),
                                                       (256, 256, 256), (128,))]
        + [_network_run("tanh", *layers) for layers in ((128, 128), (256, 256))])

    @classmethod
    def _extra_keys(cls, section, values, runs):
        case_study = values.get("case_study", cls.case_study)
        if case_study not in runs:
            raise ParameterError(f"{section}.case_study = {case_study!r} is not one of its runs: "
                                 f"{', '.join(runs) or '(none)'}")
        policy = values.get("case_study_policy", cls.case_study_policy)
        if policy not in cls.POLICY_SOURCES:
            raise ParameterError(f"{section}.case_study_policy = {policy!r} must be one of "
                                 f"{', '.join(cls.POLICY_SOURCES)}")
        return {"case_study": case_study, "case_study_policy": policy}


class Condition(NamedTuple):
    """One condition of the robustness stage: a perturbation at one level, with one noise seed."""

    perturbation: str           # nominal, radius, amplitude_error, position_noise or combined
    level: float                # the perturbation's level (radius: relative change; combined: 1)
    noise_seed: int             # the seed of the evaluation's draws (0: nothing random)
    radius_change: float        # relative change of the bubble's R0 (exact, not drawn)
    randomization: Randomization


@dataclass(frozen=True)
class Robustness(RunSet):
    """The ``robustness`` section: the robust policy's training run, the perturbation levels, the noise seeds."""

    radius_levels: tuple[float, ...] = (-0.1, -0.05, 0.05, 0.1)
    amplitude_error_levels: tuple[float, ...] = (0.05, 0.1, 0.2)
    position_noise_levels: tuple[float, ...] = (0.001, 0.002, 0.005)
    noise_seeds: tuple[int, ...] = (1, 2)
    robust_run: str = "robust"

    KEYS: ClassVar[tuple[str, ...]] = (*RunSet.KEYS, "radius_levels", "amplitude_error_levels",
                                       "position_noise_levels", "noise_seeds", "robust_run")
    DEFAULT_RUNS: ClassVar[Mapping[str, Mapping[str, Any]]] = {
        "robust": {"randomization": {"radius_relative_spread": 0.05, "amplitude_error": 0.1,
                                     "position_noise_over_lambda": 0.002}}}

    LEVELS: ClassVar[Mapping[str, tuple[float, float]]] = {  # (lo, hi] of each level list
        "radius_levels": (-0.5, 0.5), "amplitude_error_levels": (0.0, 1.0), "position_noise_levels": (0.0, 0.1)}

    @classmethod
    def _extra_keys(cls, section, values, runs):
        out = {}
        for key, (lo, hi) in cls.LEVELS.items():
            levels = values.get(key, getattr(cls, key))
            numbers = isinstance(levels, (list, tuple)) and levels and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and lo < v <= hi and v != 0 for v in levels)
            if not numbers:
                raise ParameterError(f"{section}.{key} = {levels!r} must be a non-empty list of non-zero numbers "
                                     f"in ({lo}, {hi}]")
            out[key] = tuple(float(v) for v in levels)
        out["noise_seeds"] = _seeds(f"{section}.noise_seeds", values.get("noise_seeds", cls.noise_seeds))
        robust_run = values.get("robust_run", cls.robust_run)
        if robust_run not in runs:
            raise ParameterError(f"{section}.robust_run = {robust_run!r} is not one of its runs: {', '.join(runs)}")
        return {**out, "robust_run": robust_run}

    def training_ranges(self, config: Mapping[str, Any]) -> Randomization:
        """The robust run's randomisation: the combined condition."""
        run = self.run_config(config, self.robust_run, self.seeds_of(self.robust_run)[0])
        return Randomization.from_dict(run["randomization"])

    def conditions(self, training: Randomization) -> list[Condition]:
        """Every condition, the nominal first: each perturbation's levels alone, then all at the training ranges."""
        off = Randomization()
        out = [Condition("nominal", 0.0, 0, 0.0, off)]
        out += [Condition("radius", level, 0, level, off) for level in self.radius_levels]
        for level in self.amplitude_error_levels:
            out += [Condition("amplitude_error", level, s, 0.0, Randomization(amplitude_error=level))
                    for s in self.noise_seeds]
        for level in self.position_noise_levels:
            out += [Condition("position_noise", level, s, 0.0, Randomization(position_noise_over_lambda=level))
                    for s in self.noise_seeds]
        out += [Condition("combined", 1.0, s, 0.0, training) for s in self.noise_seeds]
        return out
