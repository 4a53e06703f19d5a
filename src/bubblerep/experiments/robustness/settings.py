"""The settings of the robustness stage (config section ``robustness``: the robust and the universal policy's
training runs, the perturbation levels they are judged on, the radii of the universal control)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

from ...envs.randomization import Randomization
from ...params import ParameterError, bounded, choice, free_field
from ..training.runs import RunSet, distinct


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
        distinct("robustness.noise_seeds", self.noise_seeds)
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
