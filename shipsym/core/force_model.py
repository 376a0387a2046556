"""The one interface every force model implements, and the context it is built in.

A force model reads its own YAML section when constructed, then, in `build`, returns a symbolic
6-vector tau (at G, body axes) from time, state, environment and parameters, plus named outputs and,
if it has internal states (an actuator, radiation memory), their time derivatives.
"""
from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

from collections.abc import Mapping
from types import MappingProxyType

import casadi as ca

from .kinematics import EulerTrig, skew
from .parameters import Parameters
from ..scenario.keys import KeyTable
from ..scenario.schema import Node
from ..names import output_name, parameter_name, state_block_name

if TYPE_CHECKING:
    from ..scenario.spec import VesselSpec


@dataclass
class ForceContext:
    """Symbolic quantities available to force models. Vectors are CasADi column SX."""

    t: ca.SX
    X: ca.SX  #: [x, y, z, q_r, q_i, q_j, q_k]
    V: ca.SX  #: [u, v, w, p, q, r]: velocity of G and angular velocity, body axes
    q: ca.SX  #: unit quaternion
    R: ca.SX  #: R_NED,b
    euler: ca.SX  #: [phi, theta, psi]
    trig: EulerTrig  #: their cosines and sines (cheaper than trigonometric calls)
    r_G: ca.SX  #: G in body axes, from the body origin O_b
    mass: ca.SX
    rho: ca.SX  #: water density
    g: ca.SX  #: acceleration of gravity
    #: results of the models built before this one, by name (e.g. the rudder reads the propeller's)
    results: dict[str, "ForceResult"] = field(default_factory=dict)

    def output_of(self, model: str, name: str) -> ca.SX:
        """An output of a model built before this one (declared in `ForceModel.dependencies`)."""
        return self.results[model].outputs[name][0]

    @property
    def omega(self) -> ca.SX:
        return self.V[3:6]

    def velocity_at(self, point: ca.SX) -> ca.SX:
        """Velocity (body axes) of a body-fixed point given from O_b."""
        return self.V[0:3] + ca.cross(self.omega, point - self.r_G)

    def position_of(self, point: ca.SX) -> ca.SX:
        """NED position of a body-fixed point given from O_b."""
        return self.X[0:3] + ca.mtimes(self.R, point)

    def origin_transform(self) -> ca.SX:
        """T with V_O = T V_u (velocity of the body origin and omega); generalised forces at O map to G by T^T."""
        T = ca.SX.eye(6)
        T[0:3, 3:6] = skew(self.r_G)
        return T

    def at_G(self, force: ca.SX, point: ca.SX, moment: ca.SX | None = None) -> ca.SX:
        """A force (body axes) applied at a body point, plus a free moment, as a 6-vector at G."""
        m = ca.mtimes(skew(point - self.r_G), force)
        return ca.vertcat(force, m if moment is None else m + moment)


@dataclass(frozen=True)
class Validity:
    """A stated range of validity of a force model: a symbolic quantity and its admissible interval."""

    quantity: str  #: its name, as a warning names it (e.g. "advance ratio J")
    value: ca.SX
    low: float
    high: float
    unit: str
    source: str  #: why this range (the regression's data, a formula's branch)


@dataclass
class ForceResult:
    tau: ca.SX  #: 6-vector at G, body axes
    outputs: dict[str, tuple[ca.SX, str]] = field(default_factory=dict)  #: name -> (expression, unit)
    state_rates: ca.SX | None = None
    #: constant 6x6 added mass at G that this model brings into M_T (parameters only), if any
    added_mass: ca.SX | None = None
    #: states after a discrete update, applied after every RK4 step (switching logic), if any
    discrete_update: ca.SX | None = None
    #: times (expressions of the parameters) where the force has a kink or jump in time, e.g. a step
    #: command; adaptive integrators stop and restart there
    breakpoints: tuple = ()
    #: equations whose zero is the steady state of the internal states, without the saturations (rate
    #: limits) that make the rates flat far from it; None: the state rates themselves
    steady_rates: ca.SX | None = None
    #: the ranges in which the model is valid (checked by the steady-state, polar and trim solvers)
    validity: tuple[Validity, ...] = ()


#: the admissible ranges of the vessel particulars a force model copies into its own parameters (`mmg_hull.lpp`,
#: `mmg_hull.draught`): a sweep or an override of them is checked as the vessel file's keys are (a draught of 0
#: ran, dividing by it)
PARTICULAR_RANGES: dict[str, dict[str, Any]] = {"lpp": {"positive": True}, "draught": {"positive": True},
                                                "breadth": {"positive": True}}


class Scope:
    """Parameters of one force-model instance, named '<instance>.<name>'."""

    def __init__(
        self, params: Parameters, prefix: str, admissible: Mapping[str, Mapping[str, Any]] | None = None
    ) -> None:
        self.params = params
        self.prefix = prefix
        self.admissible = admissible or {}

    def scalar(self, name: str, value: float, unit: str = "") -> ca.SX:
        limits = self.admissible.get(name, PARTICULAR_RANGES.get(name))
        return self.params.add(parameter_name(self.prefix, name), value, unit, limits)

    def symbol(self, name: str) -> ca.SX:
        """The symbol of a parameter this scope already defined."""
        return self.params.symbol(parameter_name(self.prefix, name))

    def vector(self, name: str, values, unit: str = "") -> ca.SX:
        return self.params.add_vector(parameter_name(self.prefix, name), values, unit)

    def matrix(self, name: str, values, unit: str = "") -> ca.SX:
        """Non-zero entries become parameters; zeros stay structural zeros (sparser, faster code)."""
        import numpy as np

        values = np.atleast_2d(np.asarray(values, dtype=float))
        out = ca.SX.zeros(*values.shape)
        for i in range(values.shape[0]):
            for j in range(values.shape[1]):
                if values[i, j] != 0.0:
                    out[i, j] = self.params.add(parameter_name(self.prefix, name, (i, j)), values[i, j], unit)
        return out


class ForceModel(ABC):
    """Base of all force models; each is listed in `forces/registry.py`.

    A model first parses its YAML node into a typed, frozen record of its inputs (`parse`: checked, SI
    values, nothing symbolic yet), kept as `inputs`; `build` then makes its symbolic force. The model is
    immutable (`replace` returns a new one) and never changes another model's data nor the vessel's: what
    it brings into the model assembly (added mass, the added-mass DOFs it replaces, states) it returns or
    declares. Its inputs are read as `self.inputs.D` (each subclass annotates `inputs` with its record type).
    """

    kind: ClassVar[str]
    #: the frozen dataclass of the model's inputs
    Inputs: ClassVar[type]
    #: the model's YAML keys: meaning, unit, default and why, range (`shipsym schema`); the parse may read no other
    KEYS: ClassVar[KeyTable]
    #: groups of alternative keys: a scenario giving one drops the vessel file's others (e.g. damping given
    #: as a diagonal replaces the file's critical fractions)
    exclusive_keys: ClassVar[tuple[frozenset[str], ...]] = ()

    def __init__(self, name: str, inputs: Any, admissible: Mapping[str, Mapping[str, Any]] | None = None,
                 defaults_taken: Mapping[str, Any] | None = None) -> None:
        if not isinstance(inputs, self.Inputs):
            raise TypeError(f"{type(self).__name__} takes a {self.Inputs.__name__} record")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "inputs", inputs)
        #: the admissible ranges its YAML keys state (the parameters of the same names are checked against them)
        object.__setattr__(self, "admissible", MappingProxyType(dict(admissible or {})))
        #: the keys its YAML did not give whose documented defaults it took (recorded in result files)
        object.__setattr__(self, "defaults_taken", MappingProxyType(dict(defaults_taken or {})))

    @classmethod
    @abstractmethod
    def parse(cls, node: Node, vessel: "VesselSpec") -> Any:
        """The model's inputs from its YAML node (every key read, `node.finish()` called)."""

    @classmethod
    def from_node(cls, name: str, node: Node, vessel: "VesselSpec") -> "ForceModel":
        node.schema = cls.KEYS
        inputs = cls.parse(node, vessel)
        return cls(name, inputs, node.ranges, node.defaults_taken)

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError(f"a force model is immutable (tried to set {key!r}); use replace()")

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, {self.inputs!r})"

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the model's internal states (none by default)."""
        return ()

    @property
    def state_units(self) -> tuple[str, ...]:
        return ()

    def initial_states(self) -> list[float]:
        return [0.0] * len(self.state_names)

    def parameter(self, key: str, index: int | tuple[int, ...] | None = None) -> str:
        """The name of this model's parameter `key` in `model.parameters` ('rudder.area')."""
        return parameter_name(self.name, key, index)

    def output(self, key: str) -> str:
        """The name of this model's output `key` among the model's outputs ('propeller_thrust'); the force's
        components are the keys X … N."""
        return output_name(self.name, key)

    def state(self, key: str) -> str:
        """The name of this model's internal state `key` in `model.states` ('rudder.delta')."""
        return state_block_name(self.name, key)

    def controls(self) -> dict[str, tuple[str, str]]:
        """The inputs an operator or a controller sets, as parameters of this model: {parameter key (the
        `<name>.<key>` parameter): (unit, description)}; a control given as a table or by logic has no
        parameter and is left out by the model."""
        return {}

    def dependencies(self) -> dict[str, tuple[str, tuple[str, ...]]]:
        """Other models this one reads outputs of: {YAML key: (model name, accepted kinds)}; checked when the
        scenario is loaded, and the model assembly builds them first, whatever the listing order."""
        return {}

    def replaced_added_mass_dofs(self) -> tuple[int, ...]:
        """DOFs (0–5) whose added mass of the vessel this model's own added mass replaces (rows and columns)."""
        return ()

    def dataset_attributes(self) -> dict[str, object]:
        """Global attributes this model adds to a result file (e.g. a rudder's command)."""
        return {}

    def replace(self, **changes: Any) -> "ForceModel":
        """A copy with some inputs changed (fields of `inputs`); the original is left as it is."""
        return type(self)(self.name, dataclasses.replace(self.inputs, **changes), self.admissible,
                          {k: v for k, v in self.defaults_taken.items() if k not in changes})

    @abstractmethod
    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        """The symbolic force of this model."""
