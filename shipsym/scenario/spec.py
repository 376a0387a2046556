"""The frozen, SI-valued records a scenario file becomes; edits go through `replace()`, never mutation."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping, Protocol

import numpy as np

from ..errors import ScenarioError
from .motions import Motion
from .units import FroudeScaling


class ForceRecord(Protocol):
    """A scenario's force model as its records see it: a name and a kind (`core.force_model.ForceModel`, parsed
    by the loader; the scenario records sit below the force-model contract and only hold them)."""

    name: str
    kind: str


class WaveRecord(Protocol):
    """The scenario's incident waves as its records see them (`hydro.waves.Waves`, built by the loader)."""

    amplitude: np.ndarray  #: m, of each Airy component
    omega: np.ndarray  #: rad/s
    direction: np.ndarray  #: rad, the direction the component travels to
    phase: np.ndarray  #: rad
    depth: float  #: m (inf: deep water)


def _frozen_array(a) -> np.ndarray:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out


def _frozen_mapping(m: Mapping | None) -> Mapping | None:
    return None if m is None else MappingProxyType(dict(m))


def nearest_grid_ends(t0: float, t_end: float, step: float) -> tuple[float, float] | None:
    """None if t_end is on the output grid t0 + k step (to round-off); else the two grid times around it."""
    span = t_end - t0
    if abs(round(span / step) * step - span) <= 1e-9 * max(span, 1.0):
        return None
    return t0 + np.floor(span / step) * step, t0 + np.ceil(span / step) * step


class _Replaceable:
    def replace(self, **changes: Any):
        """A copy with some fields changed (the original is left as it is)."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class VesselSpec(_Replaceable):
    mass: float
    cog: np.ndarray  #: G from the body origin, body axes
    inertia: np.ndarray  #: 3x3 inertia tensor at G (matrix entries, I_xy = -∫ x y dm)
    added_mass: np.ndarray  #: 6x6, at G, body axes
    name: str = ""
    #: main particulars in SI at the simulated scale (lpp, beam, draught, displacement_volume, …)
    particulars: Mapping[str, float] = field(default_factory=dict)
    #: force-model data of a vessel file: kind -> (mapping, scaling of its values)
    model_data: Mapping[str, tuple[dict, FroudeScaling | None]] = field(default_factory=dict)
    scaling: FroudeScaling | None = None
    rho: float = 1025.0  #: water density of the scenario (for derived vessel data)
    g: float = 9.81
    waves: "WaveRecord | None" = None  #: the scenario's incident waves, for wave force models

    def __post_init__(self) -> None:
        for name in ("cog", "inertia", "added_mass"):
            object.__setattr__(self, name, _frozen_array(getattr(self, name)))
        object.__setattr__(self, "particulars", _frozen_mapping(self.particulars))
        object.__setattr__(self, "model_data", _frozen_mapping(self.model_data))

    def particular(self, key: str, path: str) -> float:
        """A main particular a force model needs: an error naming it when the vessel does not give it."""
        if key not in self.particulars:
            raise ScenarioError(
                path, f"this force model needs the vessel particular {key!r} (vessel.particulars.{key})"
            )
        return self.particulars[key]


@dataclass(frozen=True)
class EnvironmentSpec(_Replaceable):
    rho: float = 1025.0
    g: float = 9.81
    waves: "WaveRecord | None" = None


@dataclass(frozen=True)
class ForcingSpec(_Replaceable):
    motions: Mapping[int, Motion]  #: DOF index -> prescribed motion
    T_tau_mu: np.ndarray  #: 6 x n
    column_labels: tuple[str, ...]
    derivation: str = "closed_form"
    stabilisation: tuple[float, float] | None = None  #: (natural frequency [rad/s], damping ratio)

    def __post_init__(self) -> None:
        object.__setattr__(self, "motions", _frozen_mapping(self.motions))
        object.__setattr__(self, "T_tau_mu", _frozen_array(self.T_tau_mu))
        object.__setattr__(self, "column_labels", tuple(self.column_labels))

    @property
    def forced(self) -> tuple[int, ...]:
        return tuple(sorted(self.motions))


@dataclass(frozen=True)
class InitialSpec(_Replaceable):
    dofs: Mapping[str, float]  #: given values of x, y, z, phi, theta, psi
    velocity: Mapping[str, float] | None  #: body velocities u … r, or None
    rates: Mapping[str, float] | None  #: DOF rates x_dot … psi_dot, or None

    def __post_init__(self) -> None:
        object.__setattr__(self, "dofs", _frozen_mapping(self.dofs))
        object.__setattr__(self, "velocity", _frozen_mapping(self.velocity))
        object.__setattr__(self, "rates", _frozen_mapping(self.rates))

    @property
    def approach_speed(self) -> float | None:
        """u (or x_dot) of the initial state, if given."""
        return (self.velocity or {}).get("u") or (self.rates or {}).get("x_dot")


@dataclass(frozen=True)
class SimulationSpec(_Replaceable):
    t_end: float
    dt: float
    t_start: float = 0.0
    solver: str = "rk4"
    output_every: int = 1
    rtol: float = 1e-8
    atol: float = 1e-8
    #: k_q of the |q| stabilisation; None: the solver's own default (1/s for RK4, 0 for the adaptive ones)
    quaternion_gain: float | None = None

    @property
    def output_step(self) -> float:
        return self.dt * self.output_every


@dataclass(frozen=True)
class Scenario(_Replaceable):
    """A scenario file, read and checked: frozen records with SI values.

    Attributes
    ----------
    name, description : str
        From the file.
    text : str
        The YAML text it was read from (recorded in result files).
    path : pathlib.Path or None
        The file.
    vessel : VesselSpec
        Mass (kg), centre of gravity (m), inertia (kg m^2), added mass, particulars, water density.
    environment : EnvironmentSpec
        Water density (kg/m^3), gravity (m/s^2), waves.
    forces : tuple of ForceModel
        The force models, in the order built.
    forcing : ForcingSpec or None
        The prescribed DOFs and the T_tau_mu columns.
    initial : InitialSpec
        The initial state.
    simulation : SimulationSpec
        Time grid (s), solver and its options.

    Notes
    -----
    ``replace(...)`` returns a new scenario; ``force(name)`` one force model; ``with_force(model)`` a scenario
    with that model replaced.
    """
    name: str
    description: str
    text: str  #: the YAML text it was read from (recorded in result files)
    path: Path | None
    vessel: VesselSpec
    environment: EnvironmentSpec
    forces: tuple[ForceRecord, ...]
    forcing: ForcingSpec | None
    initial: InitialSpec
    simulation: SimulationSpec = field(default_factory=lambda: SimulationSpec(10.0, 0.01))

    def __post_init__(self) -> None:
        object.__setattr__(self, "forces", tuple(self.forces))

    def force(self, name: str) -> Any:
        """The force model of that name."""
        for f in self.forces:
            if f.name == name:
                return f
        raise ScenarioError(
            "forces", f"no force model named {name!r} (models: {', '.join(f.name for f in self.forces)})"
        )

    def first_force(self, kind: str) -> Any:
        """The first force model of a kind (a scenario may name its rudder `main_rudder`)."""
        for f in self.forces:
            if f.kind == kind:
                return f
        raise ScenarioError("forces", f"no {kind} force model (models: {', '.join(f.name for f in self.forces)})")

    def find_force(self, kind: str) -> Any:
        """The first force model of a kind, or None if the scenario has none (`first_force` refuses)."""
        return next((f for f in self.forces if f.kind == kind), None)

    def with_force(self, model: ForceRecord) -> "Scenario":
        """A copy with the force model of the same name replaced by `model`."""
        self.force(model.name)
        return self.replace(forces=tuple(model if f.name == model.name else f for f in self.forces))
