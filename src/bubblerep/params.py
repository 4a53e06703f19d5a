"""Typed, validated parameters: liquid, bubble, drive, model switches, solver, initial state.

Every dataclass is frozen, built from a plain dict (a config section) with
``from_dict``, and validated on construction: a value out of range raises
:class:`ParameterError` naming the key (``section.field``) and the allowed
range. Units are in the field names (``_bar``, ``_um``, ``_khz``) or, for the
dimensionless ones, in the docstrings.

:class:`System` combines the physical sections; :func:`bubblerep.physics.model.coefficients`
turns it into the dimensionless coefficients of the model (``docs/model.md``); :func:`read_config`
reads a config file's mapping.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from .units import KHZ_HZ, UM_M


def canonical_json(value: Any) -> str:
    """The one JSON text of a config (sorted keys, no spaces): rule params, CLI input, provenance, hashes."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


# keys that change how a job runs, not what it computes: kept out of the pipeline's hashed params and out of
# the comparison of a committed run's config with today's (env.threads comes from the rule's threads, the
# checkpoint interval from the pipeline; the CPU and CUDA velocity maps agree cell by cell, tested)
EXECUTION_KEYS = {"env": ("threads",), "training": ("checkpoint_every_env_steps",), "velocity_map": ("backend",)}


def results_only(config: Mapping[str, Any]) -> dict[str, Any]:
    """A config mapping without the :data:`EXECUTION_KEYS`."""
    return {name: {k: v for k, v in (section or {}).items() if k not in EXECUTION_KEYS.get(name, ())}
            if isinstance(section, Mapping) else section for name, section in config.items()}


class ParameterError(ValueError):
    """A parameter is missing, unknown or out of its allowed range."""


def bounded(default, lo=None, hi=None, *, lo_open=False, hi_open=False, unit="", doc="", may_be_empty=False):
    """A dataclass field with an allowed range ``[lo, hi]`` (open ends as flagged); a list field is non-empty
    unless ``may_be_empty``."""
    return field(
        default=default,
        metadata={"lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open,
                  "unit": unit, "doc": doc, "may_be_empty": may_be_empty},
    )


def free_field(default=dataclasses.MISSING, *, default_factory=dataclasses.MISSING, checked_by: str, doc: str = ""):
    """A dataclass field that is not a number, a list of numbers or a choice (a mapping of runs, a run's name):
    :class:`Section` leaves it to ``checked_by``, the section's own check, named for the reader."""
    return field(default=default, default_factory=default_factory, metadata={"checked_by": checked_by, "doc": doc})


def choice(default: str, options: tuple[str, ...], *, doc: str = ""):
    """A dataclass field taking one of ``options``."""
    return field(default=default, metadata={"choices": tuple(options), "doc": doc})


def _range_text(meta: Mapping[str, Any]) -> str:
    lo, hi, unit = meta["lo"], meta["hi"], meta["unit"]
    unit = f" {unit}" if unit else ""
    if lo is None and hi is None:
        return f"finite{unit}"
    if lo is not None and hi is not None:
        left = "(" if meta["lo_open"] else "["
        right = ")" if meta["hi_open"] else "]"
        return f"in {left}{lo}, {hi}{right}{unit}"
    if lo is not None:
        return f"{'>' if meta['lo_open'] else '>='} {lo}{unit}"
    return f"{'<' if meta['hi_open'] else '<='} {hi}{unit}"


def _check_number(key: str, value, meta: Mapping[str, Any], integer: bool) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterError(f"{key} = {value!r} must be a number {_range_text(meta)}")
    if integer and int(value) != value:
        raise ParameterError(f"{key} = {value!r} must be an integer {_range_text(meta)}")
    ok = math.isfinite(value)
    lo, hi = meta.get("lo"), meta.get("hi")
    if ok and lo is not None:
        ok = value > lo if meta["lo_open"] else value >= lo
    if ok and hi is not None:
        ok = value < hi if meta["hi_open"] else value <= hi
    if not ok:
        raise ParameterError(f"{key} = {value!r} is out of range: must be {_range_text(meta)}")


class Section:
    """Shared validation and dict conversion for the parameter sections."""

    SECTION: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            key = f"{self.SECTION}.{f.name}"
            if "checked_by" in f.metadata:  # a mapping or a name: its section checks it (free_field)
                continue
            if f.type in ("bool", bool):
                if not isinstance(value, (bool, np.bool_)):
                    raise ParameterError(f"{key} = {value!r} must be true or false")
            elif "choices" in f.metadata:
                if value not in f.metadata["choices"]:
                    raise ParameterError(f"{key} = {value!r} must be one of {', '.join(f.metadata['choices'])}")
            elif str(f.type).startswith("tuple"):
                if isinstance(value, (str, bytes)) or not np.iterable(value) or (
                        len(value) == 0 and not f.metadata["may_be_empty"]):
                    kind = "a list" if f.metadata["may_be_empty"] else "a non-empty list"
                    raise ParameterError(f"{key} = {value!r} must be {kind}, each {_range_text(f.metadata)}")
                integer = "int" in str(f.type)
                for item in value:
                    _check_number(f"{key}[]", item, f.metadata, integer=integer)
                cast = int if integer else float
                object.__setattr__(self, f.name, tuple(cast(v) for v in value))  # frozen and hashable
            else:
                _check_number(key, value, f.metadata, integer=f.type in ("int", int))

    @classmethod
    def from_dict(cls, values: Mapping[str, Any] | None = None):
        """Build from a config section; unknown keys are an error, missing ones take defaults."""
        values = dict(values or {})
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise ParameterError(
                f"unknown key(s) {', '.join(f'{cls.SECTION}.{k}' for k in unknown)}; "
                f"allowed: {', '.join(names)}"
            )
        return cls(**values)

    def to_dict(self) -> dict[str, Any]:
        """Plain types only (tuples become lists), as in a config file."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}


@dataclass(frozen=True)
class Liquid(Section):
    """Liquid properties (water at room temperature, paper Section 2)."""

    SECTION: ClassVar[str] = "liquid"
    density_kg_m3: float = bounded(998.0, 0.0, lo_open=True, unit="kg/m^3")
    sound_speed_m_s: float = bounded(1500.0, 0.0, lo_open=True, unit="m/s")
    surface_tension_n_m: float = bounded(0.0725, 0.0, unit="N/m")
    viscosity_pa_s: float = bounded(1.0e-3, 0.0, lo_open=True, unit="Pa s")
    ambient_pressure_bar: float = bounded(1.0, 0.0, lo_open=True, unit="bar")
    vapour_pressure_bar: float = bounded(0.0, 0.0, unit="bar")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.vapour_pressure_bar >= self.ambient_pressure_bar:
            raise ParameterError(
                f"liquid.vapour_pressure_bar = {self.vapour_pressure_bar} must be below "
                f"liquid.ambient_pressure_bar = {self.ambient_pressure_bar}"
            )


@dataclass(frozen=True)
class Bubble(Section):
    """The gas bubble: equilibrium size and polytropic gas law."""

    SECTION: ClassVar[str] = "bubble"
    equilibrium_radius_um: float = bounded(60.0, 0.0, lo_open=True, unit="um")
    polytropic_exponent: float = bounded(1.4, 1.0, 5.0 / 3.0)


@dataclass(frozen=True)
class Drive(Section):
    """The dual-frequency standing wave: its two frequencies.

    The pressure amplitudes are not part of the system: they are the agent's action,
    or a stage's scan variable, given per trajectory (:meth:`System.coefficients`).
    """

    SECTION: ClassVar[str] = "drive"
    f0_khz: float = bounded(25.0, 0.0, lo_open=True, unit="kHz")
    f1_khz: float = bounded(50.0, 0.0, lo_open=True, unit="kHz")


@dataclass(frozen=True)
class ModelSwitches(Section):
    """Choices where the paper is silent (docs/model.md); defaults as documented there."""

    SECTION: ClassVar[str] = "model"
    convective_pressure_derivative: bool = field(
        default=False, metadata={"doc": "add dx/dt * dp/dx to d/dt p in Keller-Miksis"})
    liquid_velocity_in_drag: bool = field(
        default=True, metadata={"doc": "Levich drag acts on x' - v_ex (else on x')"})


@dataclass(frozen=True)
class Solver(Section):
    """Adaptive Runge-Kutta settings; times are in acoustic cycles of f0 (tau = t f0)."""

    SECTION: ClassVar[str] = "solver"
    method: str = choice("rkck45", ("rkck45", "dop853"),
                         doc="rkck45: Cash-Karp 4(5), the pair of the paper's GPU direct search (its environment "
                             "stepped with SciPy's LSODA, kept as the reference); dop853: Dormand-Prince 8(5,3), "
                             "the paper config's, fewer steps at tight tolerances (docs: Simulation and solvers)")
    atol: float = bounded(1.0e-10, 0.0, 1.0, lo_open=True)
    rtol: float = bounded(1.0e-10, 0.0, 1.0, lo_open=True)
    h_init_cycles: float = bounded(1.0e-4, 0.0, 1.0, lo_open=True, unit="cycles")
    h_min_cycles: float = bounded(1.0e-13, 0.0, 1.0, lo_open=True, unit="cycles")
    h_max_cycles: float = bounded(5.0e-2, 0.0, 1.0, lo_open=True, unit="cycles")
    max_steps: int = bounded(50_000_000, 1, unit="steps per trajectory")

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.h_min_cycles <= self.h_init_cycles <= self.h_max_cycles:
            raise ParameterError(
                "solver step sizes must satisfy h_min_cycles <= h_init_cycles <= h_max_cycles, got "
                f"{self.h_min_cycles}, {self.h_init_cycles}, {self.h_max_cycles}"
            )


@dataclass(frozen=True)
class InitialState(Section):
    """Start of a trajectory. Default: at rest, R = R0, at the node x = 0."""

    SECTION: ClassVar[str] = "initial"
    x_over_lambda: float = bounded(0.1, 0.0, 0.5, unit="lambda0")
    radius_over_r0: float = bounded(1.0, 0.0, lo_open=True, unit="R0")
    radius_velocity_m_s: float = bounded(0.0, unit="m/s")
    x_velocity_m_s: float = bounded(0.0, unit="m/s")

    def dimensionless(self, system: System) -> np.ndarray:
        """State vector [R/R0, (R/R0)', x/lambda0, (x/lambda0)'] with ' = d/d(t f0)."""
        r0_m = system.bubble.equilibrium_radius_um * UM_M
        f0_hz = system.drive.f0_khz * KHZ_HZ
        return np.array([
            self.radius_over_r0,
            self.radius_velocity_m_s / (r0_m * f0_hz),
            self.x_over_lambda,
            self.x_velocity_m_s / system.liquid.sound_speed_m_s,
        ])


def state_vector(system: System, initial: InitialState | np.ndarray) -> np.ndarray:
    """The dimensionless 4-state of an :class:`InitialState`, or a given 4-vector checked for shape."""
    y0 = initial.dimensionless(system) if isinstance(initial, InitialState) else np.asarray(initial, float)
    if y0.shape != (4,):
        raise ParameterError(f"initial state has shape {y0.shape}; expected (4,)")
    return y0


@dataclass(frozen=True)
class System:
    """The physical system: liquid, bubble, drive and the model switches."""

    liquid: Liquid = Liquid()
    bubble: Bubble = Bubble()
    drive: Drive = Drive()
    model: ModelSwitches = ModelSwitches()

    @classmethod
    def from_dict(cls, config: Mapping[str, Any] | None = None) -> System:
        """Build from a config holding (some of) the sections liquid, bubble, drive, model."""
        config = config or {}
        return cls(
            liquid=Liquid.from_dict(config.get("liquid")),
            bubble=Bubble.from_dict(config.get("bubble")),
            drive=Drive.from_dict(config.get("drive")),
            model=ModelSwitches.from_dict(config.get("model")),
        )

    def to_dict(self) -> dict[str, Any]:
        return {"liquid": self.liquid.to_dict(), "bubble": self.bubble.to_dict(),
                "drive": self.drive.to_dict(), "model": self.model.to_dict()}

    def with_radius(self, radius_um: float) -> System:
        """The same system with another bubble.

        Args:
            radius_um: the equilibrium radius R0, µm.

        Returns:
            the system, its ``bubble.equilibrium_radius_um`` replaced (validated).
        """
        return dataclasses.replace(self, bubble=dataclasses.replace(self.bubble, equilibrium_radius_um=radius_um))

    @property
    def wavelength_m(self) -> float:
        """lambda0 = c / f0."""
        return self.liquid.sound_speed_m_s / (self.drive.f0_khz * KHZ_HZ)


def read_config(path: str | Path | None = None, text: str | None = None) -> dict[str, Any]:
    """The raw mapping from a YAML file, or from JSON text (what the Snakemake rules pass).

    In YAML write floats with a dot or a sign in the exponent's mantissa (``1.0e-10``):
    YAML 1.1 reads ``1e-10`` as a string, which validation then rejects.
    """
    import yaml

    if path is not None and text is not None:
        raise ParameterError("give a config file or config text, not both")
    if path is not None:
        file = Path(path)
        if not file.is_file():
            raise ParameterError(f"config file not found: {file}")
        text = file.read_text()
    if not text:
        raw = {}
    elif path is None:
        try:
            raw = json.loads(text)  # YAML would read 1e-10 (no dot) as a string
        except json.JSONDecodeError as err:
            raise ParameterError(f"config JSON: line {err.lineno}, column {err.colno}: {err.msg}") from None
    else:
        try:
            raw = yaml.safe_load(text) or {}
        except yaml.YAMLError as err:
            mark = getattr(err, "problem_mark", None)
            where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
            problem = getattr(err, "problem", None) or str(err).splitlines()[0]
            raise ParameterError(f"{file}: {where}{problem}") from None
    if not isinstance(raw, dict):
        raise ParameterError("a config must hold a mapping of sections")
    return raw
