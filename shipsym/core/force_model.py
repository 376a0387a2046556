"""The one interface every force model implements, and the context it is built in.

A force model reads its own YAML section when constructed, then, in `build`, returns a symbolic
6-vector tau (at G, body axes) from time, state, environment and parameters, plus named outputs and,
if it has internal states (an actuator, radiation memory), their time derivatives.
"""
from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, ClassVar

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import casadi as ca

from .kinematics import EulerTrig, skew
from .parameters import Parameters
from ..scenario.keys import Key, KeyTable, UndeclaredKey
from ..scenario.units import same_unit
from ..scenario.schema import Node
from ..names import DERIVED, indexed_name, indexed_source, key_path, output_name, parameter_name, state_block_name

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


#: where the vessel particulars are given (in the vessel file), as a key path
PARTICULARS = "vessel.particulars"


class Scope:
    """Parameters of one force-model instance, named '<instance>.<name>'. `sources`: the YAML path of each of the
    model's keys (and '' the model's own), recorded as where each parameter of the same name came from."""

    def __init__(
        self, params: Parameters, prefix: str, admissible: Mapping[str, Mapping[str, Any]] | None = None,
        sources: Mapping[str, str] | None = None, keys: KeyTable | None = None,
    ) -> None:
        self.params = params
        self.prefix = prefix
        self.admissible = admissible or {}
        self.sources = sources or {}
        #: the model's declared keys: a parameter of a key's name takes the key's unit (checked if one is given)
        self.keys = keys

    def declared(self, name: str) -> Key | None:
        """The key a parameter of this name stands for ('area'; 'command_ki' is the key 'ki' of the mapping
        'command'), if the model declares it with a dimension."""
        if self.keys is None:
            return None
        key = self.keys.entries.get(name)
        if key is None:
            outer, _, inner = name.partition("_")
            nested = self.keys.entries.get(outer)
            key = nested.keys.entries.get(inner) if nested is not None and nested.keys is not None else None
        return key if key is not None and key.dimension is not None else None

    def unit(self, name: str, unit: str | None) -> str:
        """The unit of parameter `name`: its declared key's; one written in the build must be the same (a
        build that registers a declared key in another unit is a defect, caught on the first build)."""
        key = self.declared(name)
        if key is None:
            return unit or ""
        if unit is not None and not same_unit(unit, key.unit):
            raise UndeclaredKey(f"{self.prefix}.{name}: built in {unit!r}, but its key is declared in {key.unit!r}")
        return key.unit

    def source(self, name: str) -> str:
        """Where the parameter `name` of this model came from: its key's YAML path ('equilibrium_z' from the key
        'equilibrium', as 'forces[1].equilibrium.z'), a vessel particular's, else the model's, derived."""
        if name in self.sources:
            return self.sources[name]
        key, _, sub = name.partition("_")
        if sub and key in self.sources:
            return key_path(self.sources[key], sub)
        if name in PARTICULAR_RANGES:
            return key_path(PARTICULARS, name)
        return self.sources[""] + DERIVED if "" in self.sources else ""  # '': a model made in Python

    def scalar(self, name: str, value: float, unit: str | None = None, *, source: str | None = None) -> ca.SX:
        """A parameter '<model>.<name>'; its unit is its declared key's (or `unit`, for one that is no key);
        `source`: the key path it came from when it is no key of the model's own (an item of a list)."""
        limits = self.admissible.get(name, PARTICULAR_RANGES.get(name))
        return self.params.add(parameter_name(self.prefix, name), value, self.unit(name, unit), limits,
                               self.source(name) if source is None else source)

    def item(self, key: str, index: int) -> str:
        """The key path of item `index` of the model's list under `key` ('forces[8].sails[0]'), or '' for a
        model made in Python."""
        return indexed_name(self.sources[key], index) if key in self.sources else ""

    def symbol(self, name: str) -> ca.SX:
        """The symbol of a parameter this scope already defined."""
        return self.params.symbol(parameter_name(self.prefix, name))

    def vector(self, name: str, values, unit: str | None = None, *, sources: Sequence[str] | None = None) -> ca.SX:
        """Parameters '<model>.<name>[i]'; `sources`: the key path of each entry when they are no key of the
        model's own (a sail's x, y, z)."""
        if sources is None:
            return self.params.add_vector(parameter_name(self.prefix, name), values, self.unit(name, unit),
                                          self.source(name))
        return ca.vertcat(*[self.params.add(parameter_name(self.prefix, name, i), v, self.unit(name, unit),
                                            source=where) for i, (v, where) in enumerate(zip(values, sources))])

    def matrix(self, name: str, values, unit: str | Callable[[int, int], str] = "") -> ca.SX:
        """Non-zero entries become parameters; zeros stay structural zeros (sparser, faster code). `unit`: one
        for all entries, or a function of (i, j) (`rigid_body_unit` for a 6x6 matrix of the six DOFs)."""
        import numpy as np

        values = np.atleast_2d(np.asarray(values, dtype=float))
        out = ca.SX.zeros(*values.shape)
        source = self.source(name)
        for i in range(values.shape[0]):
            for j in range(values.shape[1]):
                if values[i, j] != 0.0:
                    out[i, j] = self.params.add(parameter_name(self.prefix, name, (i, j)), values[i, j],
                                                unit(i, j) if callable(unit) else unit,
                                                source=indexed_source(source, (i, j)))
        return out


def rigid_body_unit(base: str, column_power: int = 1) -> Callable[[int, int], str]:
    """The unit of entry (i, j) of a 6x6 matrix over the six DOFs whose translational block is in `base`, the
    column's DOF entering to `column_power`: an added mass ('kg': kg, kg*m, kg*m^2), a linear damping ('kg/s'),
    a stiffness ('N/m'), a quadratic damping ('kg/m', power 2). A moment row adds a metre, a rotation column one
    per power (a radian is no unit)."""
    def unit(i: int, j: int) -> str:
        metres = (i >= 3) + column_power * (j >= 3)
        return base if metres == 0 else f"{base}*m" if metres == 1 else f"{base}*m^{metres}"
    return unit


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
                 defaults_taken: Mapping[str, Any] | None = None, sources: Mapping[str, str] | None = None) -> None:
        if not isinstance(inputs, self.Inputs):
            raise TypeError(f"{type(self).__name__} takes a {self.Inputs.__name__} record")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "inputs", inputs)
        #: the admissible ranges its YAML keys state (the parameters of the same names are checked against them)
        object.__setattr__(self, "admissible", MappingProxyType(dict(admissible or {})))
        #: the keys its YAML did not give whose documented defaults it took (recorded in result files)
        object.__setattr__(self, "defaults_taken", MappingProxyType(dict(defaults_taken or {})))
        #: the YAML path of each of its keys ('' its own), where its parameters came from (`Parameter.source`)
        object.__setattr__(self, "sources", MappingProxyType(dict(sources or {})))

    @classmethod
    @abstractmethod
    def parse(cls, node: Node, vessel: "VesselSpec") -> Any:
        """The model's inputs from its YAML node (every key read, `node.finish()` called)."""

    @classmethod
    def from_node(cls, name: str, node: Node, vessel: "VesselSpec") -> "ForceModel":
        node.schema = cls.KEYS
        inputs = cls.parse(node, vessel)
        sources = {"": node.path, **{key: node.sub(key) for key in cls.KEYS}}
        return cls(name, inputs, node.ranges, node.defaults_taken, sources)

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
                          {k: v for k, v in self.defaults_taken.items() if k not in changes}, self.sources)

    @abstractmethod
    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        """The symbolic force of this model."""
