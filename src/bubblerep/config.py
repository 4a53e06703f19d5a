"""The whole configuration: every section, validated before any work starts.

A config is a mapping of sections (``config/config.yaml`` holds the paper's
settings, every key commented). Missing sections and keys take the package
defaults (Tables 1-2 as read, the shaped reward alone and the RKCK45 pair; the
paper config differs where its comments say, listed in docs/reference/configuration.md);
an unknown section or key, or a value out of range, is a
:class:`~bubblerep.params.ParameterError` naming it.
"""

from __future__ import annotations

import functools
import importlib
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .params import ParameterError, Solver, System, canonical_json, read_config  # noqa: F401 (read_config: the config's reader)

if TYPE_CHECKING:  # the classes are imported where a section is built (section_classes): see there
    from .agents.settings import DDPGSettings, TrainingSettings
    from .envs.randomization import Randomization
    from .envs.settings import EnvSettings
    from .envs.two_bubble_settings import TwoBubbleTask
    from .experiments.agents.settings import AgentsStudy
    from .experiments.evaluate.settings import ConstantPushSettings, EvaluationSettings
    from .experiments.maps.settings import ChaosSettings, VelocityMapSettings
    from .experiments.physics.settings import BifurcationSettings, LinearTheorySettings
    from .experiments.robustness.settings import Robustness
    from .experiments.sweep.settings import Sweep
    from .experiments.sweep_statistics.settings import SweepStatisticsSettings
    from .experiments.training.runs import RunSet
    from .experiments.two_bubbles.settings import TwoBubbleStudy
    from .plots.settings import FigureSettings

PHYSICS_SECTIONS = ("liquid", "bubble", "drive", "model")


RUN_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class Config:
    run_name: str  # the output root: results/<run_name>/, figures/<run_name>/, logs/<run_name>/
    system: System
    solver: Solver
    linear_theory: LinearTheorySettings
    bifurcation: BifurcationSettings
    figures: FigureSettings
    env: EnvSettings
    randomization: Randomization
    agent: DDPGSettings
    training: TrainingSettings
    evaluation: EvaluationSettings
    constant_push: ConstantPushSettings
    velocity_map: VelocityMapSettings
    chaos: ChaosSettings
    sweep_statistics: SweepStatisticsSettings
    two_bubbles: TwoBubbleTask
    ablation: RunSet
    sweep: Sweep
    robustness: Robustness
    agents: AgentsStudy
    two_bubbles_study: TwoBubbleStudy


# each section's class, by module: a stage's code imports its own sections' classes, and this module imports
# them only when a whole config is built, so a rule's code hash (bubblerep.bookkeeping.stage_sources, which reads
# import statements) covers the settings its stage runs and no other stage's
STAGE_SECTION_CLASSES = {
    "solver": "bubblerep.params:Solver",
    "linear_theory": "bubblerep.experiments.physics.settings:LinearTheorySettings",
    "bifurcation": "bubblerep.experiments.physics.settings:BifurcationSettings",
    "figures": "bubblerep.plots.settings:FigureSettings",
    "env": "bubblerep.envs.settings:EnvSettings",
    "randomization": "bubblerep.envs.randomization:Randomization",
    "agent": "bubblerep.agents.settings:DDPGSettings",
    "training": "bubblerep.agents.settings:TrainingSettings",
    "evaluation": "bubblerep.experiments.evaluate.settings:EvaluationSettings",
    "constant_push": "bubblerep.experiments.evaluate.settings:ConstantPushSettings",
    "velocity_map": "bubblerep.experiments.maps.settings:VelocityMapSettings",
    "chaos": "bubblerep.experiments.maps.settings:ChaosSettings",
    "sweep_statistics": "bubblerep.experiments.sweep_statistics.settings:SweepStatisticsSettings",
    "two_bubbles": "bubblerep.envs.two_bubble_settings:TwoBubbleTask",
}
RUN_SET_SECTION_CLASSES = {
    "ablation": "bubblerep.experiments.training.runs:RunSet",
    "sweep": "bubblerep.experiments.sweep.settings:Sweep",
    "robustness": "bubblerep.experiments.robustness.settings:Robustness",
    "agents": "bubblerep.experiments.agents.settings:AgentsStudy",
    "two_bubbles_study": "bubblerep.experiments.two_bubbles.settings:TwoBubbleStudy",
}
SECTIONS = (*PHYSICS_SECTIONS, *STAGE_SECTION_CLASSES, *RUN_SET_SECTION_CLASSES)


@functools.cache
def section_class(name: str) -> type:
    """The class of config section ``name`` (a stage or run-set section), imported on first use.

    Args:
        name: a key of :data:`STAGE_SECTION_CLASSES` or :data:`RUN_SET_SECTION_CLASSES`.

    Returns:
        the section's dataclass.
    """
    module, _, cls = {**STAGE_SECTION_CLASSES, **RUN_SET_SECTION_CLASSES}[name].partition(":")
    return getattr(importlib.import_module(module), cls)


DEFAULT_RUN_NAME = "paper"


def validate_config(config: Mapping[str, Any] | None) -> Config:
    """Build every section from a plain mapping; raise :class:`ParameterError` on the first bad key."""
    config = dict(config or {})
    run_name = config.pop("run_name", DEFAULT_RUN_NAME)
    if not isinstance(run_name, str) or not RUN_NAME.match(run_name):
        raise ParameterError(f"run_name = {run_name!r} must be a folder name: letters, digits, '_', '-', '.'")
    unknown = sorted(set(config) - set(SECTIONS))
    if unknown:
        raise ParameterError(f"unknown config section(s) {', '.join(unknown)}; allowed: run_name, "
                             f"{', '.join(SECTIONS)}")
    for name, value in config.items():
        if value is not None and not isinstance(value, Mapping):
            raise ParameterError(f"config section {name} must be a mapping of keys, got {value!r}")
    # the base sections first, so that an error in one is reported there, not in the first run that reads it
    system = System.from_dict(config)
    stages = {name: section_class(name).from_dict(config.get(name)) for name in STAGE_SECTION_CLASSES}
    run_sets = {name: section_class(name).from_config(config.get(name), config)
                for name in RUN_SET_SECTION_CLASSES}
    return Config(run_name=run_name, system=system, **stages, **run_sets)


def replace_run_sets(config: dict[str, Any], configfiles) -> None:
    """Make each ``--configfile``'s run sets replace the paper config's, in place.

    Snakemake merges a ``--configfile`` into ``config/config.yaml`` key by key, so a run set's ``runs`` would be
    the paper's runs plus the file's (``config/quick.yaml``'s learning ablation scheduled the paper's 29
    paper-sized jobs). A config file that gives a run set's ``runs`` replaces them whole, and with them the
    names that point into them (``sweep.case_study``, ``robustness.robust_run``, ``universal_run``) where the
    file gives those too.

    Args:
        config: Snakemake's merged config (changed in place).
        configfiles: the ``--configfile`` paths, in the order given.
    """
    for path in configfiles:
        raw = read_config(path)
        for name in RUN_SET_SECTION_CLASSES:
            section = raw.get(name) or {}
            if "runs" in section:
                config[name]["runs"] = section["runs"]


def resolved_sections(cfg: Config) -> dict[str, Any]:
    """Every physics and stage section with its defaults filled in (the run-set sections left out):
    a key left out and a key at its default give the same text."""
    return {**cfg.system.to_dict(), **{name: getattr(cfg, name).to_dict() for name in STAGE_SECTION_CLASSES}}


def sections_json(config: Mapping[str, Any], *names: str) -> str:
    """Canonical JSON of the named sections (absent ones as {}): a rule's params and its CLI input."""
    return canonical_json({name: config.get(name) or {} for name in names})


def _field_schema(field) -> dict[str, Any]:
    meta = field.metadata
    kind = str(field.type)
    if kind == "bool":
        schema: dict[str, Any] = {"type": "boolean"}
    elif "choices" in meta:
        schema = {"type": "string", "enum": list(meta["choices"])}
    else:
        number: dict[str, Any] = {"type": "integer" if kind == "int" or "int" in kind else "number"}
        if meta.get("lo") is not None:
            number["exclusiveMinimum" if meta["lo_open"] else "minimum"] = meta["lo"]
        if meta.get("hi") is not None:
            number["exclusiveMaximum" if meta["hi_open"] else "maximum"] = meta["hi"]
        schema = ({"type": "array", "items": number, "minItems": 0 if meta.get("may_be_empty") else 1}
                  if kind.startswith("tuple") else number)
    default = field.default
    schema["default"] = list(default) if isinstance(default, tuple) else default
    description = " ".join(part for part in (meta.get("doc", ""), meta.get("unit", "")) if part)
    if description:
        schema["description"] = description
    return schema


def _free_schema(field, overrides: dict[str, Any]) -> dict[str, Any]:
    """The schema of a run set's free field: the runs (name -> overrides) or a run's name."""
    doc = field.metadata.get("doc", "")
    if field.name == "runs":
        return {"type": "object", "additionalProperties": overrides, "description": doc}
    return {"type": "string", "default": field.default, "description": doc}


def json_schema() -> dict[str, Any]:
    """JSON schema of the whole config, generated from the parameter dataclasses.

    ``workflow/schemas/config.schema.yaml`` is this, written by ``bubblerep schema``
    (a test keeps the two equal), so ranges are defined once, in the dataclasses.
    """
    import dataclasses

    from .params import Bubble, Drive, Liquid, ModelSwitches

    classes = {"liquid": Liquid, "bubble": Bubble, "drive": Drive, "model": ModelSwitches,
               **{name: section_class(name) for name in STAGE_SECTION_CLASSES}}
    properties = {}
    for name, cls in classes.items():
        properties[name] = {
            "type": "object",
            "description": (cls.__doc__ or "").strip().splitlines()[0],
            "additionalProperties": False,
            "properties": {f.name: _field_schema(f) for f in dataclasses.fields(cls)},
        }
    def without_defaults(section: dict) -> dict:
        # Snakemake's validate fills in defaults: an override must hold only what the config says
        return {**section, "properties": {k: {kk: vv for kk, vv in v.items() if kk != "default"}
                                          for k, v in section["properties"].items()}}

    overrides = {"type": "object", "additionalProperties": False, "properties": {
        **{key: without_defaults(properties[key]) for key in ("env", "randomization", "agent", "training")},
        "seeds": {"type": "array", "items": {"type": "integer", "minimum": 0}, "minItems": 1}}}
    for name in RUN_SET_SECTION_CLASSES:
        cls = section_class(name)
        # every key from its field; the run mapping's overrides and the run names by hand
        fields = {f.name: (_free_schema(f, overrides) if "checked_by" in f.metadata else _field_schema(f))
                  for f in dataclasses.fields(cls)}
        properties[name] = {"type": "object", "description": (cls.__doc__ or "").strip().splitlines()[0],
                            "additionalProperties": False, "properties": fields}
    properties = {"run_name": {"type": "string", "pattern": RUN_NAME.pattern, "default": DEFAULT_RUN_NAME,
                               "description": "output root: results/RUN_NAME/, figures/RUN_NAME/ and logs/RUN_NAME/"},
                  **properties}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "bubblerep configuration",
        "description": "Generated by `bubblerep schema` from src/bubblerep; do not edit by hand.",
        "type": "object",
        "additionalProperties": False,
        "properties": properties,
    }
