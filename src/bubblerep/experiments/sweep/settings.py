"""The settings of the sweep stage (config section ``sweep``: the paper's networks, Section 3.1, Figs. 3-4)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ...params import ParameterError, choice, free_field
from ..training.runs import RunSet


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
