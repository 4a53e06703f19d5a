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
from ..params import ParameterError, Section, Solver, System, bounded, choice, free_field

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
                _distinct(f"{where}.seeds", _seeds(f"{where}.seeds", spec["seeds"]))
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
        _distinct(f"{self.SECTION}.seeds", self.seeds)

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


def _distinct(key: str, seeds) -> None:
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
    evaluation is 4-14 % of a run).

    Args:
        job: a resolved job config (:meth:`RunSet.run_config`).

    Returns:
        the expected core-minutes.
    """
    layers = job["agent"]["hidden_layers"]
    weights = sum(a * b for a, b in zip(layers, layers[1:]))
    extra_sizes = max(len(job["training"]["eval_radii_um"]) - 1, 0)
    per_60k_steps = 8.0 + 6e-5 * weights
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

    SECTION: ClassVar[str] = "sweep"
    runs: Mapping[str, Mapping[str, Any]] = free_field(
        default_factory=lambda: Sweep.default_runs(), checked_by="RunSet.from_config",
        doc="run name -> overrides (and its own seeds); default: the paper's eight networks, one seed each")
    case_study: str = free_field("tanh_256_256", checked_by="Sweep.__post_init__",
                                 doc="the run whose policy the evaluation stages use")
    case_study_policy: str = choice("trained", ("trained", "committed"),
                                    doc="trained: the sweep's policy; committed: models/case_study_policy.pt")

    @classmethod
    def default_runs(cls) -> dict[str, dict[str, Any]]:
        """The paper's eight networks (Section 3.1).

        Returns:
            run name -> its ``agent`` overrides (hidden layers, activation).
        """
        return dict([_network_run("relu", *layers) for layers in ((64, 64), (128, 128), (256, 256), (128, 128, 128),
                                                                   (256, 256, 256), (128,))]
                    + [_network_run("tanh", *layers) for layers in ((128, 128), (256, 256))])

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.case_study not in self.runs:
            raise ParameterError(f"sweep.case_study = {self.case_study!r} is not one of its runs: "
                                 f"{', '.join(self.runs) or '(none)'}")


class Condition(NamedTuple):
    """One condition of the robustness stage: a perturbation at one level, with one noise seed."""

    perturbation: str           # nominal, radius, amplitude_error, position_noise, combined (the robust run's
                                # ranges) or combined_universal (the universal run's)
    level: float                # the perturbation's level (radius: relative change; combined: 1)
    noise_seed: int             # the seed of the evaluation's draws (0: nothing random)
    radius_change: float        # relative change of the bubble's R0 (exact, not drawn)
    randomization: Randomization


@dataclass(frozen=True)
class Robustness(RunSet):
    """The ``robustness`` section: the robust and the universal policy's training runs, the perturbation levels,
    the noise seeds, and the radii of the universal control (the direct search's maps, the velocity maps)."""

    SECTION: ClassVar[str] = "robustness"
    runs: Mapping[str, Mapping[str, Any]] = free_field(
        default_factory=lambda: Robustness.default_runs(), checked_by="RunSet.from_config",
        doc="run name -> overrides (and its own seeds); default: the robust policy's run")
    radius_levels: tuple[float, ...] = bounded((-0.1, -0.075, -0.05, -0.025, 0.025, 0.05, 0.075, 0.1), -0.5, 0.5,
                                               lo_open=True, doc="relative changes of R0, each evaluated alone "
                                                                 "(non-zero; 0.025 of 60 um: 1.5 um)")
    amplitude_error_levels: tuple[float, ...] = bounded((0.05, 0.1, 0.2), 0.0, 1.0, lo_open=True,
                                                        doc="relative amplitude errors, each alone")
    position_noise_levels: tuple[float, ...] = bounded((0.001, 0.002, 0.005), 0.0, 0.1, lo_open=True, unit="lambda0",
                                                       doc="stds of the observed positions' noise, each alone")
    noise_seeds: tuple[int, ...] = bounded((1, 2), 0, doc="seeds of each random level")
    robust_run: str = free_field("robust", checked_by="Robustness.__post_init__",
                                 doc="the run whose policy is the robust one; its randomization: the combined level")
    universal_run: str = free_field("universal", checked_by="Robustness.__post_init__",
                                    doc="the run whose policy is the universal one (it observes R0)")
    robust_policy: str = choice("trained", ("trained", "committed"),
                                doc="trained: the robust run's best-evaluated seed; committed: models/robust_policy.pt")
    universal_policy: str = choice("trained", ("trained", "committed"),
                                   doc="trained: the universal run's best-evaluated seed; committed: "
                                       "models/universal_policy.pt")
    search_radii_um: tuple[float, ...] = bounded((54.0, 57.0, 60.0, 63.0, 66.0), 0.0, lo_open=True, unit="um",
                                                 doc="at each R0: the direct search on its own map, every policy on "
                                                     "its cells")
    wide_radii_um: tuple[float, ...] = bounded((45.0, 50.0, 70.0, 75.0, 80.0), 0.0, lo_open=True, unit="um",
                                               may_be_empty=True,
                                               doc="more R0 for the universal policy and the direct search only "
                                                   "(does one frequency pair serve every size?)")
    search_max_steps: int = bounded(15, 1, unit="actions", doc="the step limit on the maps at each R0")

    @classmethod
    def default_runs(cls) -> dict[str, dict[str, Any]]:
        """The robust policy's run (the case-study recipe under the combined perturbation) and the universal
        policy's (the bubble's size observed, R0 over +-10 %, evaluated at three exact sizes).

        Returns:
            run name -> its overrides.
        """
        return {"robust": {"randomization": {"radius_relative_spread": 0.05, "amplitude_error": 0.1,
                                             "position_noise_over_lambda": 0.002}},
                "universal": {"env": {"observe_radius": True},
                              "randomization": {"radius_relative_spread": 0.1, "amplitude_error": 0.1,
                                                "position_noise_over_lambda": 0.002},
                              "training": {"eval_radii_um": [54.0, 60.0, 66.0]},
                              "seeds": [1, 2]}}

    def __post_init__(self) -> None:
        super().__post_init__()
        if 0.0 in self.radius_levels:
            raise ParameterError(f"robustness.radius_levels = {list(self.radius_levels)}: 0 is the nominal condition")
        _distinct("robustness.noise_seeds", self.noise_seeds)
        for key in ("robust_run", "universal_run"):
            if getattr(self, key) not in self.runs:
                raise ParameterError(f"robustness.{key} = {getattr(self, key)!r} is not one of its runs: "
                                     f"{', '.join(self.runs)}")

    def training_ranges(self, config: Mapping[str, Any]) -> dict[str, Randomization]:
        """The combined conditions' randomisations: the robust run's (``combined``, the journal version's
        perturbation) and the universal run's (``combined_universal``, R0 over the wider range).

        Args:
            config: the whole config (the ``randomization`` section it starts from).

        Returns:
            combined condition -> the randomisation its run trains under.
        """
        def ranges(run):
            return Randomization.from_dict(self.run_config(config, run, self.seeds_of(run)[0])["randomization"])

        return {"combined": ranges(self.robust_run), "combined_universal": ranges(self.universal_run)}

    def conditions(self, training: Mapping[str, Randomization]) -> list[Condition]:
        """Every condition, the nominal first: each perturbation's levels alone, then all at each training run's
        ranges.

        Args:
            training: :meth:`training_ranges`.

        Returns:
            the conditions (perturbation, level, noise seed, exact R0 change, randomisation).
        """
        off = Randomization()
        out = [Condition("nominal", 0.0, 0, 0.0, off)]
        out += [Condition("radius", level, 0, level, off) for level in self.radius_levels]
        for level in self.amplitude_error_levels:
            out += [Condition("amplitude_error", level, s, 0.0, Randomization(amplitude_error=level))
                    for s in self.noise_seeds]
        for level in self.position_noise_levels:
            out += [Condition("position_noise", level, s, 0.0, Randomization(position_noise_over_lambda=level))
                    for s in self.noise_seeds]
        out += [Condition(name, 1.0, s, 0.0, ranges) for name, ranges in training.items() for s in self.noise_seeds]
        return out
