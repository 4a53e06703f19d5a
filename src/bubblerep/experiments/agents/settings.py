"""The settings of the agents stage (config section ``agents``: the study's variants of the recipe, each a
training run, screened on two seeds; docs/results/agents.md holds the plan)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ...params import ParameterError, bounded, free_field
from ..training.runs import RunSet


@dataclass(frozen=True)
class AgentsStudy(RunSet):
    """The ``agents`` section: the study's variants, each one change from the recipe (the config's ``agent`` and
    ``training``), trained on ``seeds``; the measure is each run's best evaluation during training."""

    SECTION: ClassVar[str] = "agents"
    runs: Mapping[str, Mapping[str, Any]] = free_field(default_factory=dict, checked_by="RunSet.from_config",
                                                       doc="variant name -> overrides (and its own seeds)")
    seeds: tuple[int, ...] = bounded((1, 2), 0, doc="the screening's seeds of every variant without its own")
    chosen: str = free_field("", checked_by="AgentsStudy.__post_init__",
                             doc="the plan's pick, once the screening has run ('' before): its every seed is played "
                                 "on the goals and the seed its selection ensemble picks is shipped")
    cross_check: str = free_field("", checked_by="AgentsStudy.__post_init__",
                                  doc="a run that is not a candidate ('' for none): SB3's TD3 as the recipe's DDPG, "
                                      "whose P(> recipe) is P(SB3 > in-house)")

    def __post_init__(self) -> None:
        super().__post_init__()
        for key in ("cross_check", "chosen"):
            name = getattr(self, key)
            if name and name not in self.runs:
                raise ParameterError(f"agents.{key} = {name!r} is not one of its runs: "
                                     f"{', '.join(self.runs) or '(none)'}")
