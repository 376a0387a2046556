"""Model assembly: a frozen `Scenario` becomes symbolic CasADi functions of (t, state, parameters).

State s = [X_u (7), V_u (6), force-model states]. Every number of the scenario is a parameter (see
`parameters`), so the functions built here, once compiled, serve any parameter values. The model is built
once, in named stages, and never changes afterwards; solvers (`shipsym.solvers`) integrate it.
"""
from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from ..errors import ForcingError, ParameterError, ScenarioError
from ..names import (BODY_VELOCITIES, DERIVED, DOF_NAMES, ENVIRONMENT, EXTRA_FORCE, FORCE_COMPONENTS,
                     FORCE_MODELS_ATTRIBUTE, FORCING, QUATERNION_GAIN, VESSEL, force_models_attribute,
                     forcing_force_name, motion_owner, output_name, parameter_name, prescribed_name,
                     state_block_name, state_variable_name)
from ..scenario.spec import InitialSpec, Scenario
from . import model_cache
from .dynamics import fictitious_force, free_acceleration, generalised_mass, total_mass
from .force_model import ForceContext, ForceModel, ForceResult, Scope, Validity, rigid_body_unit
from .forcing import (
    SINGULAR_RATIO,
    ForcingLayout,
    diagnose_singular,
    dof_acceleration_terms_autodiff,
    dof_acceleration_terms_closed_form,
    dof_rates,
    forcing_matrix,
    forcing_rhs,
    hadamard_ratio,
    solve_forcing_reduced,
)
from .kinematics import (
    T_qw,
    euler_angles,
    euler_trig,
    normalised,
    position_rate,
    quaternion_from_euler,
    rotation_body_to_ned,
    yaw_angle,
)
from .parameters import ParameterTable, Parameters

STATE_NAMES = ("x", "y", "z", "qr", "qi", "qj", "qk", "u", "v", "w", "p", "q", "r")
STATE_UNITS = ("m", "m", "m", "1", "1", "1", "1", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
FORCE_UNITS = ("N", "N", "N", "N*m", "N*m", "N*m")
DOF_UNITS = ("m", "m", "m", "rad", "rad", "rad")
#: the |q| stabilisation gain k_q of fixed-step RK4 when the scenario gives none; adaptive solvers use 0
#: (their error control keeps |q| = 1, and k_q adds an eigenvalue -2 k_q that would limit the step)
FIXED_STEP_QUATERNION_GAIN = 1.0  # 1/s


def quaternion_gain(given: float | None, fixed_step: bool) -> float:
    """The k_q a run uses: the scenario's, else the fixed-step default, else 0 (adaptive solvers)."""
    if given is not None:
        return given
    return FIXED_STEP_QUATERNION_GAIN if fixed_step else 0.0


@dataclass(frozen=True)
class ValidityRange:
    """A force model's stated range of validity (see `ShipModel.validity_warnings`)."""

    model: str
    quantity: str
    low: float
    high: float
    unit: str
    source: str


@dataclass(frozen=True)
class Control:
    """An input a force model declares (`ForceModel.controls`), held in the parameter of the same name."""

    name: str  #: "<model>.<key>", the parameter's name
    model: str
    kind: str  #: the force model's kind (rudder, propeller, wind, …)
    key: str  #: its key in the force model (command_angle, speed, …)
    index: int  #: in the parameter vector p
    unit: str
    description: str


@dataclass(frozen=True)
class StateBlock:
    """Consecutive entries of the state vector s: a name, their indices, units and what they are."""

    name: str
    indices: slice
    units: tuple[str, ...]
    description: str

    @property
    def size(self) -> int:
        return self.indices.stop - self.indices.start

    @property
    def index(self) -> int:
        """The index of a one-entry block."""
        if self.indices.stop - self.indices.start != 1:
            raise ValueError(f"state block {self.name!r} has {self.indices.stop - self.indices.start} entries")
        return self.indices.start


class StateBlocks(Mapping[str, StateBlock]):
    """The model's state vector by name: `states.position` (x, y, z of the body origin, NED), `.attitude` (the
    quaternion), `.velocity` (u, v, w, p, q, r of G, body axes), and each force model's states as
    `states["rudder.delta"]`."""

    def __init__(self, blocks: tuple[StateBlock, ...]) -> None:
        self._blocks = {b.name: b for b in blocks}

    def __getitem__(self, name: str) -> StateBlock:
        try:
            return self._blocks[name]
        except KeyError:
            raise ParameterError(f"the model has no state {name!r}; it has {', '.join(self._blocks)}") from None

    def __iter__(self):
        return iter(self._blocks)

    def __len__(self) -> int:
        return len(self._blocks)

    def of(self, model: str, name: str) -> StateBlock | None:
        """The state `name` of the force model named `model` (None if it has none such)."""
        return self._blocks.get(state_block_name(model, name))

    @property
    def position(self) -> StateBlock:
        return self._blocks["position"]

    @property
    def attitude(self) -> StateBlock:
        return self._blocks["attitude"]

    @property
    def velocity(self) -> StateBlock:
        return self._blocks["velocity"]

    @property
    def rigid(self) -> StateBlock:
        """Position, attitude and velocity together (the 13 states every model has)."""
        return StateBlock("rigid", slice(0, len(STATE_NAMES)), STATE_UNITS, "position, attitude quaternion, velocity")

    @property
    def internal(self) -> StateBlock:
        """The force models' states together, after the rigid body's (an empty block if there are none)."""
        own = [b for name, b in self._blocks.items() if name not in ("position", "attitude", "velocity")]
        stop = own[-1].indices.stop if own else len(STATE_NAMES)
        return StateBlock("internal", slice(len(STATE_NAMES), stop), tuple(u for b in own for u in b.units),
                          "the force models' states (actuators, radiation memory)")

    def index_of(self, component: str) -> int:
        """The index of one rigid-body state by name: x, y, z, qr … qk, u, v, w, p, q, r."""
        if component not in STATE_NAMES:
            raise ParameterError(f"no rigid-body state {component!r}; they are {', '.join(STATE_NAMES)}")
        return STATE_NAMES.index(component)


@dataclass(frozen=True)
class Channel:
    """An output variable of the model: name, SI unit and description."""

    name: str
    unit: str
    long_name: str
    #: an angle made continuous in time in results (no 2 pi jumps: a turning ship's heading grows past 180 deg);
    #: the same angle in (-pi, pi] is the channel `wrapped_name(name)`
    continuous: bool = False


#: the angles a result gives continuous in time (unwrapped), each also as NAME_wrapped in (-pi, pi]: the heading
#: and the heel, which pass +-180 deg in a turn and a capsize (pitch stays within +-90 deg by the ZYX convention)
CONTINUOUS_ANGLES = ("phi", "psi")


def wrapped_name(name: str) -> str:
    """The output channel of a continuous angle in (-pi, pi] (``psi_wrapped``)."""
    return f"{name}_wrapped"


def refuse_duplicate_channels(channels: list[Channel]) -> None:
    """Every output channel has its own name (two of one name made `res[name]` one and the result file the
    other); a force model that declares a name twice, or one the model already has, is an error at build."""
    seen: set[str] = set()
    for ch in channels:
        if ch.name in seen:
            raise ScenarioError("forces", f"two output channels are named {ch.name!r} (a force model's output "
                                          "has the name of another channel): rename one")
        seen.add(ch.name)


def _vessel_source(name: str) -> str:
    """The key path of a vessel parameter, in the scenario's vessel section or its vessel file: 'vessel.cog[0]'
    was given by 'vessel.centre_of_gravity', the inertia by the radii of gyration."""
    key = name.partition(".")[2].partition("[")[0]
    given = {"cog": "centre_of_gravity", "Ixx": "radii_of_gyration", "Iyy": "radii_of_gyration",
             "Izz": "radii_of_gyration"}.get(key, key)
    return ".".join((VESSEL, given)) + (DERIVED if key.startswith("I") else "")


#: the forcing's matrix of extra-force columns, as its parameters are named ('forcing.T_tau_mu[1,0]')
T_TAU_MU = "T_tau_mu"


def _forcing_source(name: str) -> str:
    """The scenario key path of a forcing parameter: 'forcing.psi.value' was given at 'forcing.dofs.psi.value',
    the T_tau_mu entries by 'forcing.extra_force'."""
    owner, _, key = name.partition(".")[2].partition(".")
    if owner in DOF_NAMES:
        return ".".join((FORCING, "dofs", owner, key))
    if owner.startswith(T_TAU_MU):
        return f"{FORCING}.extra_force{DERIVED}"
    if key == "natural_frequency":
        return f"{FORCING}.stabilisation.natural_period{DERIVED}"
    return name


def _symmetric_inertia(params: Parameters, I: np.ndarray) -> ca.SX:
    """Inertia tensor parameters; zero products of inertia stay structural zeros."""
    out = ca.SX.zeros(3, 3)
    labels = "xyz"
    for i in range(3):
        for j in range(i, 3):
            if i == j or I[i, j] != 0.0:
                out[i, j] = params.add(parameter_name(VESSEL, f"I{labels[i]}{labels[j]}"), I[i, j], "kg*m^2",
                                       {"positive": True} if i == j else None)
                out[j, i] = out[i, j]
    return out


def _function(name: str, inputs: list, outputs: list, in_names: list[str], out_names: list[str],
              cse: bool = True) -> ca.Function:
    """A CasADi function with common-subexpression elimination (identical trig calls merged); `cse=False` for
    expressions already merged by `common_subexpressions`."""
    return ca.Function(name, inputs, outputs, in_names, out_names, {"cse": cse})


def common_subexpressions(*expressions: ca.SX | None) -> list[ca.SX | None]:
    """The expressions with their common subexpressions merged in one pass over all of them (None stays None):
    the model's large functions share most of their graph, and merging it once instead of once per function
    takes a wave case's build from 3.9 s to 1.2 s, for the same instruction counts."""
    present = [e for e in expressions if e is not None]
    merged = ca.cse(ca.vertcat(*[ca.vec(e) for e in present])) if present else None
    out, k = [], 0
    for e in expressions:
        if e is None:
            out.append(None)
            continue
        n = e.numel()
        out.append(ca.reshape(merged[k:k + n], e.shape[0], e.shape[1]))
        k += n
    return out


def build_order(models: tuple[ForceModel, ...]) -> list[int]:
    """Indices of the force models with every model after those it reads (listing order otherwise)."""
    index = {m.name: k for k, m in enumerate(models)}
    order: list[int] = []
    state: dict[int, int] = {}  # 1: being placed, 2: placed

    def place(k: int) -> None:
        if state.get(k) == 2:
            return
        if state.get(k) == 1:
            raise ScenarioError("forces", f"force models depend on each other in a loop through {models[k].name!r}")
        state[k] = 1
        for other, _ in models[k].dependencies().values():
            place(index[other])
        state[k] = 2
        order.append(k)

    for k in range(len(models)):
        place(k)
    return order


@dataclass
class _ForceTerms:
    """What the force models contribute: the sum at G, added mass, states, outputs (in listing order)."""

    tau: ca.SX
    added_mass: ca.SX
    state_rates: list[ca.SX] = field(default_factory=list)
    steady_rates: list[ca.SX] = field(default_factory=list)
    validity: list[tuple[str, Validity]] = field(default_factory=list)
    discrete: list[ca.SX] = field(default_factory=list)
    breakpoints: list[ca.SX] = field(default_factory=list)
    channels: list[Channel] = field(default_factory=list)
    outputs: list[ca.SX] = field(default_factory=list)


#: the record classes a model entry of the model cache may hold (its only non-built-in values: see
#: `model_cache.encode`); a model holding any other kind of value is built each time, never pickled
CACHED_RECORDS: dict[str, type] = {cls.__qualname__: cls
                                   for cls in (Channel, Control, StateBlock, ValidityRange, ForcingLayout)}


class ShipModel:
    """The symbolic ship model of a scenario, built once (or loaded from the model cache); immutable afterwards.

    Parameters
    ----------
    scenario : Scenario
        From `load_scenario`. The model never reads a changed scenario: build a new one.

    Attributes
    ----------
    rhs : casadi.Function
        ``(t, s, p) -> s_dot``: the right-hand side (SI), with named inputs and outputs.
    outputs : casadi.Function
        ``(t, s, p) -> y``: the output channels (forces in N and N m, the forcing force mu, model outputs).
    parameters : ParameterTable
        Names, units and default values (SI) of every number of the scenario; ``parameter_values({...})``.
    controls : tuple
        The inputs the force models declare (``rudder.command_angle`` in rad, ``propeller.speed`` in rad/s, ...).
    states : StateBlocks
        The state vector by name: ``states["rudder.delta"].index``, ``states.velocity.indices``.
    state_names, state_units : tuple of str
        Every state and its SI unit.
    channels : tuple
        The output variables (name, unit, long name).
    forced_dofs : tuple of str
        The DOFs the scenario's forcing prescribes.
    scenario : Scenario
        The frozen scenario it was built from (recorded in result files).
    """

    def __init__(self, scenario: Scenario) -> None:
        if not isinstance(scenario, Scenario):
            raise ScenarioError("", f"ShipModel: expected a Scenario (shipsym.load_scenario(path)); got "
                                    f"{type(scenario).__name__}")
        self.scenario = scenario
        self.name = scenario.name
        self.simulation = scenario.simulation
        self.initial = scenario.initial
        self.forces = scenario.forces
        self.forcing_spec = scenario.forcing
        start = time.perf_counter()
        digest = model_cache.scenario_digest(scenario) if model_cache.enabled() else None
        entry = model_cache.load(digest, CACHED_RECORDS) if digest else None
        #: whether the model was loaded from the model cache (`core/model_cache.py`) instead of built
        self.from_cache = entry is not None and self._restore(*entry)
        if entry is not None and not self.from_cache:
            model_cache.discard(digest, "its content is not that of a model")
        if not self.from_cache:
            self._build(scenario)
            if digest and time.perf_counter() - start > model_cache.MIN_BUILD_SECONDS:
                model_cache.store(digest, *self._built_state(), CACHED_RECORDS)
        #: the digest of what the model is built from (`model_cache.scenario_digest`; None with the cache off):
        #: the compiled loops' libraries are recorded under it
        self.digest = digest
        #: the time the model took to build or load, s
        self.build_seconds = time.perf_counter() - start
        self._frozen = True

    #: what a model keeps beside its scenario (`model_cache`); the symbols t, s and p are made afresh
    _SCENARIO_ATTRIBUTES = ("scenario", "name", "simulation", "initial", "forces", "forcing_spec")

    def _built_state(self) -> tuple[dict[str, Any], str]:
        """The model's attributes as plain data (`CACHED_RECORDS` and built-in values) and its functions in
        CasADi's serialization."""
        kept = {k: v for k, v in vars(self).items()
                if k not in self._SCENARIO_ATTRIBUTES and k not in ("t", "s", "parameters", "from_cache")}
        functions = {k: v for k, v in kept.items() if isinstance(v, ca.Function)}
        # one serializer for all: functions they share (an interpolant) stay shared, so the C code generated
        # from a loaded model is the built model's and the compiled loops' cache finds it
        packer = ca.StringSerializer()
        packer.pack(list(functions.values()))
        state = {k: v for k, v in kept.items() if k not in functions}
        state["states"] = tuple(self.states.values())
        state["function_names"] = tuple(functions)
        table = self.parameters
        state["parameter_table"] = (table.names, table.units, table.defaults, table.ranges, table.sources)
        state["n_states"] = self.s.numel()
        return state, packer.encode()

    def _restore(self, state: dict[str, Any], packed: str) -> bool:
        """Take the attributes of a model entry; False (nothing taken) if they are not those of a model."""
        try:
            names, units, defaults, ranges, sources = state.pop("parameter_table")
            n_states, function_names = int(state.pop("n_states")), state.pop("function_names")
            functions = ca.StringDeserializer(packed).unpack()
            blocks = StateBlocks(state.pop("states"))
            if len(functions) != len(function_names) or set(state) & set(self._SCENARIO_ATTRIBUTES):
                raise ValueError("not the attributes of a model")
            table = ParameterTable(names, units, defaults, ca.SX.sym("p", len(names)), ranges, sources)
        except (ValueError, TypeError, KeyError, AttributeError, RuntimeError):
            return False  # a sealed entry of this code is readable: this happens only with a planted one
        self.t = ca.SX.sym("t")
        self.s = ca.SX.sym("s", n_states)
        self.parameters = table
        for key, function in zip(function_names, functions):
            setattr(self, key, function)
        self.states = blocks
        for key, value in state.items():
            setattr(self, key, value)
        return True

    def _build(self, scenario: Scenario) -> None:
        """The assembly in its stages: vessel, force models, forcing, CasADi functions."""
        params = Parameters()
        self.t = ca.SX.sym("t")
        n_model_states = sum(len(m.state_names) for m in scenario.forces)
        self.s = ca.SX.sym("s", 13 + n_model_states)
        ctx, vessel_terms = self._vessel_terms(params, scenario)
        forces = self._force_terms(params, ctx, scenario, vessel_terms["added_mass"])
        M_T = total_mass(vessel_terms["mass"], vessel_terms["inertia"], forces.added_mass)
        # M_T depends on parameters only: its inverse is computed once per call of the time loop,
        # outside the right-hand side, as a "derived parameter" input d
        M_T_inv_of_p = ca.inv(M_T)
        M_T_inv = ca.SX.sym("M_T_inv", M_T_inv_of_p.sparsity())  # keeps structural zeros of the inverse
        V_dot = free_acceleration(
            M_T_inv, forces.tau, fictitious_force(vessel_terms["mass"], vessel_terms["inertia"], ctx.V)
        )
        V_dot, W_expr, prescribed = self._forcing_terms(params, ctx, scenario, M_T_inv, V_dot, forces)
        X, V = ctx.X, ctx.V
        q_raw = X[3:7]
        # the T_qw term keeps |q|; the gain term pulls |q| back to 1 (R and Xi use q/|q| anyway)
        q_dot = 0.5 * ca.mtimes(T_qw(q_raw), V[3:6]) + vessel_terms["k_q"] * (1 - ca.sumsqr(q_raw)) * q_raw
        s_dot = ca.vertcat(position_rate(ctx.q, V, ctx.r_G), q_dot, V_dot, *forces.state_rates)
        for k, angle in enumerate(("phi", "theta", "psi")):
            if angle in CONTINUOUS_ANGLES:
                forces.channels.append(Channel(wrapped_name(angle), "rad", f"{angle} in (-pi, pi] (wrapped)"))
                forces.outputs.append(ctx.euler[k])
        refuse_duplicate_channels(forces.channels)
        y = ca.vertcat(*forces.outputs)
        self.channels = tuple(forces.channels)
        self.state_names = tuple(STATE_NAMES) + tuple(
            state_variable_name(mo.name, n) for mo in scenario.forces for n in mo.state_names
        )
        self.state_units = tuple(STATE_UNITS) + tuple(u for mo in scenario.forces for u in mo.state_units)
        self.parameters: ParameterTable = params.table()
        #: the inputs the force models declare that are parameters of this model (a tabulated or commanded one
        #: is not), and the state vector by name
        self.controls = tuple(
            Control(mo.parameter(key), mo.name, mo.kind, key, self.parameters.index(mo.parameter(key)), unit,
                    description)
            for mo in scenario.forces for key, (unit, description) in mo.controls().items()
            if mo.parameter(key) in self.parameters)
        self.states = StateBlocks(self._state_blocks(scenario))
        #: where the centre of gravity r_G (body axes, from the body origin) is in the parameter vector
        self.cog_indices = tuple(self.vessel_parameter("cog", i) for i in range(3))
        self._functions(params.vector, M_T_inv, M_T_inv_of_p, s_dot, y, W_expr, prescribed, forces, ctx)
        #: p -> M_T, the 6x6 generalised mass at G (rigid body and added mass, Eq. 4), and its rigid-body part M
        self.mass_matrix = _function("mass_matrix", [params.vector], [M_T], ["p"], ["M_T"])
        self.rigid_mass = _function("rigid_mass", [params.vector],
                                    [generalised_mass(vessel_terms["mass"], vessel_terms["inertia"])], ["p"], ["M"])

    def __setattr__(self, key: str, value: Any) -> None:
        if getattr(self, "_frozen", False):
            raise AttributeError(f"a ShipModel is immutable (tried to set {key!r}); build a new one from "
                                 "scenario.replace(...)")
        super().__setattr__(key, value)

    # -- stages of the assembly ---------------------------------------------------------------------------

    @staticmethod
    def _state_blocks(scenario: Scenario) -> tuple[StateBlock, ...]:
        blocks = [StateBlock("position", slice(0, 3), STATE_UNITS[0:3], "x, y, z of the body origin, NED"),
                  StateBlock("attitude", slice(3, 7), STATE_UNITS[3:7], "attitude quaternion (qr, qi, qj, qk)"),
                  StateBlock("velocity", slice(7, 13), STATE_UNITS[7:13], "u, v, w of G and p, q, r, body axes")]
        k = 13
        for mo in scenario.forces:
            for name, unit in zip(mo.state_names, mo.state_units):
                blocks.append(
                    StateBlock(state_block_name(mo.name, name), slice(k, k + 1), (unit,), f"{mo.name}: {name}")
                )
                k += 1
        return tuple(blocks)

    def _vessel_terms(self, p: Parameters, scenario: Scenario) -> tuple[ForceContext, dict]:
        """Stage 1: vessel and environment parameters, and the kinematic context the force models see."""
        vessel, env = scenario.vessel, scenario.environment
        X, V = self.s[0:7], self.s[7:13]
        m = p.add(parameter_name(VESSEL, "mass"), vessel.mass, "kg", {"positive": True})
        r_G = p.add_vector(parameter_name(VESSEL, "cog"), vessel.cog, "m")
        I_G = _symmetric_inertia(p, vessel.inertia)
        replaced = sorted({d for f in scenario.forces for d in f.replaced_added_mass_dofs()})
        A_vessel = np.array(vessel.added_mass)
        A_vessel[np.ix_(replaced, replaced)] = 0.0  # e.g. a radiation database's A(inf) replaces them
        A = Scope(p, VESSEL).matrix("added_mass", A_vessel, rigid_body_unit("kg"))
        rho = p.add(parameter_name(ENVIRONMENT, "water_density"), env.rho, "kg/m^3", {"positive": True})
        g = p.add("environment.gravity", env.g, "m/s^2", {"positive": True})
        sim = scenario.simulation
        k_q = p.add(QUATERNION_GAIN, quaternion_gain(sim.quaternion_gain, sim.solver == "rk4"), "1/s",
                    {"nonnegative": True})
        p.claim(VESSEL, _vessel_source)
        p.claim(ENVIRONMENT, lambda name: name)
        p.claim(QUATERNION_GAIN, lambda name: "simulation.quaternion_gain")
        q = normalised(X[3:7])
        ctx = ForceContext(t=self.t, X=X, V=V, q=q, R=rotation_body_to_ned(q), euler=euler_angles(q),
                           trig=euler_trig(q), r_G=r_G, mass=m, rho=rho, g=g)
        return ctx, {"mass": m, "inertia": I_G, "added_mass": A, "k_q": k_q}

    def _force_terms(self, p: Parameters, ctx: ForceContext, scenario: Scenario, A: ca.SX) -> _ForceTerms:
        """Stage 2: every force model built, those read by others first; outputs in listing order."""
        models = scenario.forces
        offsets = np.cumsum([13] + [len(m.state_names) for m in models])
        results: dict[int, ForceResult] = {}
        for k in build_order(models):
            model = models[k]
            states = self.s[int(offsets[k]):int(offsets[k + 1])]
            results[k] = ctx.results[model.name] = model.build(ctx, Scope(p, model.name, model.admissible,
                                                                             model.sources, model.KEYS), states)
        euler = ctx.euler
        terms = _ForceTerms(ca.SX.zeros(6), A)
        terms.channels += [Channel(name, "rad", long_name + (" (continuous in time)" if name in CONTINUOUS_ANGLES
                                                             else ""), continuous=name in CONTINUOUS_ANGLES)
                           for name, long_name in (("phi", "roll angle"), ("theta", "pitch angle"),
                                                   ("psi", "yaw angle, the heading"))]
        terms.outputs += [euler[0], euler[1], euler[2]]
        for k, model in enumerate(models):
            res = results[k]
            states = self.s[int(offsets[k]):int(offsets[k + 1])]
            if res.added_mass is not None:
                terms.added_mass = terms.added_mass + res.added_mass
            terms.discrete.append(res.discrete_update if res.discrete_update is not None else states)
            terms.breakpoints.extend(res.breakpoints)
            terms.tau += res.tau
            for c, unit, i in zip(FORCE_COMPONENTS, FORCE_UNITS, range(6)):
                terms.channels.append(
                    Channel(output_name(model.name, c), unit, f"{model.name} force, component {c} at G, body axes")
                )
                terms.outputs.append(res.tau[i])
            for key, (expr, unit) in res.outputs.items():
                terms.channels.append(Channel(output_name(model.name, key), unit, f"{model.name}: {key}"))
                terms.outputs.append(expr)
            if model.state_names:
                terms.state_rates.append(res.state_rates)
                terms.steady_rates.append(res.state_rates if res.steady_rates is None else res.steady_rates)
            terms.validity.extend((model.name, v) for v in res.validity)
        return terms

    def _forcing_terms(self, p: Parameters, ctx: ForceContext, scenario: Scenario, M_T_inv: ca.SX, V_dot: ca.SX,
                       terms: _ForceTerms):
        """Stage 3: the forcing method (Eqs. 9–31): mu, the extra force and the forced acceleration."""
        forcing = scenario.forcing
        tau_hat = ca.SX.zeros(6)
        if forcing is None:
            self.layout = None
            for k, c in enumerate(FORCE_COMPONENTS):
                terms.channels.append(
                    Channel(output_name(EXTRA_FORCE, c), FORCE_UNITS[k], f"forcing extra force, {c} (no forcing: zero)")
                )
                terms.outputs.append(tau_hat[k])
            return V_dot, None, None
        t, X, V, q, r_G = self.t, ctx.X, ctx.V, ctx.q, ctx.r_G
        layout = self.layout = ForcingLayout(forcing.forced)
        Xi_hat = ca.SX.zeros(6)
        for dof, motion in forcing.motions.items():
            Xi_hat[dof] = motion.expression(t, p, motion_owner(DOF_NAMES[dof]), DOF_UNITS[dof])
        Xi_hat_dot = ca.jacobian(Xi_hat, t)
        Xi_hat_ddot = ca.jacobian(Xi_hat_dot, t)
        T_tau_mu = Scope(p, FORCING).matrix(T_TAU_MU, forcing.T_tau_mu)
        if forcing.derivation == "closed_form":
            A_L, B_s = dof_acceleration_terms_closed_form(q, V, r_G)
        else:
            A_L, B_s = dof_acceleration_terms_autodiff(X, V, r_G)
        cos_theta = ctx.trig.c_theta
        target = Xi_hat_ddot
        if forcing.stabilisation is not None:
            # Baumgarte terms pull drifted forced DOFs back onto the prescription
            wn = p.add("forcing.stabilisation.natural_frequency", forcing.stabilisation[0], "rad/s")
            zeta = p.add("forcing.stabilisation.damping_ratio", forcing.stabilisation[1])
            error = Xi_hat - ca.vertcat(X[0:3], ctx.euler)
            error[3:6] = ca.atan2(ca.sin(error[3:6]), ca.cos(error[3:6]))
            rate_error = Xi_hat_dot - dof_rates(q, V, r_G)
            sel = ca.DM(layout.forced_selection() @ layout.forced_selection().T)
            target = target + ca.mtimes(sel, 2 * zeta * wn * rate_error + wn**2 * error)
        p.claim(FORCING, _forcing_source)
        W = forcing_matrix(A_L, M_T_inv, T_tau_mu, layout.T_Xi_lambda(), cos_theta)
        mu = solve_forcing_reduced(A_L, M_T_inv, T_tau_mu, forcing_rhs(target, cos_theta, A_L, V_dot, B_s), layout)
        tau_hat = ca.mtimes(T_tau_mu, mu)
        V_dot = V_dot + ca.mtimes(M_T_inv, tau_hat)
        for k, c in enumerate(FORCE_COMPONENTS):
            terms.channels.append(
                Channel(
                    output_name(EXTRA_FORCE, c), FORCE_UNITS[k], f"forcing extra force tau_hat, {c} at G, body axes"
                )
            )
            terms.outputs.append(tau_hat[k])
        for j, dof in enumerate(layout.forced):
            col = forcing.T_tau_mu[:, j]
            unit = "N" if np.any(col[:3]) else "N*m"
            terms.channels.append(
                Channel(
                    forcing_force_name(DOF_NAMES[dof]), unit, f"forcing force mu_{j + 1}: {forcing.column_labels[j]}"
                )
            )
            terms.outputs.append(mu[j])
        for dof in layout.forced:
            terms.channels.append(
                Channel(prescribed_name(DOF_NAMES[dof]), DOF_UNITS[dof], f"prescribed {DOF_NAMES[dof]}")
            )
            terms.outputs.append(Xi_hat[dof])
        return V_dot, W, (Xi_hat, Xi_hat_dot)

    def _functions(self, P, M_T_inv, M_T_inv_of_p, s_dot, y, W_expr, prescribed, forces: _ForceTerms, ctx) -> None:
        """Stage 4: the CasADi functions: the `_core` ones take M_T^-1 as an input d (solvers compute it once
        per call of their loop), the others compute it inside (for users, Jacobians and generated code)."""
        t, s = self.t, self.s
        d = M_T_inv.nz[:]
        self.derived = _function("derived", [P], [M_T_inv_of_p.nz[:]], ["p"], ["d"])
        tau, s_dot, y, W_expr = common_subexpressions(forces.tau, s_dot, y, W_expr)
        self.force_sum = _function("force_sum", [t, s, P], [tau], ["t", "s", "p"], ["tau"], cse=False)
        self.rhs_core = _function("rhs_core", [t, s, P, d], [s_dot], ["t", "s", "p", "d"], ["s_dot"], cse=False)
        self.outputs_core = _function("outputs_core", [t, s, P, d], [y], ["t", "s", "p", "d"], ["y"], cse=False)
        #: both from one graph: a loop that calls it for its steps and its outputs carries the model's C once
        self.rhs_outputs_core = _function("rhs_outputs_core", [t, s, P, d], [s_dot, y], ["t", "s", "p", "d"],
                                          ["s_dot", "y"], cse=False)
        d_of_p = self.derived(P)
        self.rhs = _function("rhs", [t, s, P], [ca.substitute(s_dot, d, d_of_p)], ["t", "s", "p"], ["s_dot"],
                             cse=False)
        self.outputs = _function("outputs", [t, s, P], [ca.substitute(y, d, d_of_p)], ["t", "s", "p"], ["y"],
                                 cse=False)
        #: (t, s, p) -> the internal states' steady equations (zero in a steady state; smooth where the state
        #: rates saturate) and the models' validity quantities (`validity_ranges`)
        steady = ca.vertcat(*forces.steady_rates) if forces.steady_rates else ca.SX(0, 1)
        self.steady_rates = _function("steady_rates", [t, s, P], [ca.substitute(steady, d, d_of_p)], ["t", "s", "p"],
                                      ["g"])
        self.validity_ranges = tuple(ValidityRange(name, v.quantity, v.low, v.high, v.unit, v.source)
                                     for name, v in forces.validity)
        values = ca.vertcat(*[v.value for _, v in forces.validity]) if forces.validity else ca.SX(0, 1)
        self.validity = _function("validity", [t, s, P], [ca.substitute(values, d, d_of_p)], ["t", "s", "p"], ["v"])
        self.W = self.W_core = self.prescribed = None
        if W_expr is not None:
            self.prescribed = _function("prescribed", [t, P], list(prescribed), ["t", "p"], ["Xi", "Xi_dot"])
            self.W_core = _function("forcing_matrix_core", [t, s, P, d], [W_expr], ["t", "s", "p", "d"], ["W"],
                                    cse=False)
            self.W = _function("forcing_matrix", [t, s, P], [ca.substitute(W_expr, d, d_of_p)], ["t", "s", "p"], ["W"],
                               cse=False)
        #: times of kinks in the right-hand side (step commands, ends of rudder ramps), for adaptive solvers
        bp = forces.breakpoints
        self.breakpoints = _function("breakpoints", [P], [ca.SX(ca.vertcat(*bp)) if bp else ca.SX(0, 1)], ["p"], ["t"])
        s_new = ca.vertcat(s[:13], *forces.discrete)
        self.has_discrete = any(m.state_names for m in self.forces) and not ca.is_equal(s_new, s, 2)
        self.discrete = _function("discrete_update", [t, s, P], [s_new], ["t", "s", "p"], ["s_new"])
        self.dof_rate_map = _function("dof_rate_map", [s, P], [ca.jacobian(dof_rates(ctx.q, ctx.V, ctx.r_G), ctx.V)],
                                      ["s", "p"], ["G"])

    # -- what solvers and users ask of a built model ------------------------------------------------------

    @property
    def n_states(self) -> int:
        return self.s.numel()

    @property
    def forced_dofs(self) -> tuple[str, ...]:
        return tuple(DOF_NAMES[d] for d in self.layout.forced) if self.layout else ()

    def control(self, kind: str, key: str) -> Control | None:
        """The first declared control of a force model of this kind with this key (None if there is none)."""
        return next((c for c in self.controls if c.kind == kind and c.key == key), None)

    def first_force(self, kind: str) -> ForceModel:
        """The model's first force model of a kind (`model.first_force("rudder").output("Y")`)."""
        return self.scenario.first_force(kind)

    def find_force(self, kind: str) -> ForceModel | None:
        """The model's first force model of a kind, or None if it has none."""
        return self.scenario.find_force(kind)

    def environment_parameter(self, key: str) -> int:
        """The index in p of an environment parameter: `environment_parameter("water_density")`."""
        return self.parameters.index(parameter_name(ENVIRONMENT, key))

    def vessel_parameter(self, key: str, index: int | tuple[int, ...] | None = None) -> int:
        """The index in p of a vessel parameter: `vessel_parameter("mass")`, `vessel_parameter("cog", 2)`."""
        return self.parameters.index(parameter_name(VESSEL, key, index))

    def heading(self, s):
        """Eq. 3: the heading psi of states, from the normalised attitude quaternion: CasADi states one per column
        (a symbolic expression, for an NLP), or numpy states one per row (continuous in time, as in results)."""
        att = self.states.attitude.indices
        f = ca.Function("heading", [self.s], [yaw_angle(normalised(self.s[att]))])
        if isinstance(s, (ca.SX, ca.MX, ca.DM)):
            return f.map(s.size2())(s)
        rows = np.atleast_2d(np.asarray(s, float))
        return np.unwrap(np.asarray(f.map(rows.shape[0])(rows.T)).ravel())

    def channel_index(self, name: str) -> int:
        for k, ch in enumerate(self.channels):
            if ch.name == name:
                return k
        raise KeyError(name)

    def parameter_values(self, overrides: Mapping[str, float] | None = None) -> np.ndarray:
        """The parameter vector p (SI), defaults with some values replaced by name."""
        return self.parameters.value_vector(overrides)

    def initial_state(self, p_values: np.ndarray | None = None, initial: InitialSpec | None = None,
                      t0: float | None = None) -> np.ndarray:
        """s(t0): forced DOFs and their rates from the prescription, free ones from `initial` (default: the
        scenario's)."""
        init = self.initial if initial is None else initial
        p_values = self.parameter_values() if p_values is None else p_values
        t0 = self.simulation.t_start if t0 is None else t0
        xi = np.array([init.dofs.get(k, 0.0) for k in DOF_NAMES])
        xi_dot_presc = np.zeros(6)
        forced: tuple[int, ...] = ()
        if self.layout is not None:
            forced = self.layout.forced
            Xi_hat, Xi_hat_dot = (v.full().ravel() for v in self.prescribed(t0, p_values))
            xi[list(forced)] = Xi_hat[list(forced)]
            xi_dot_presc = Xi_hat_dot
        quat = ca.DM(quaternion_from_euler(*xi[3:6])).full().ravel()
        s0 = np.zeros(self.n_states)
        s0[0:3], s0[3:7] = xi[0:3], quat
        offset = 13
        for model in self.forces:
            s0[offset:offset + len(model.state_names)] = model.initial_states()
            offset += len(model.state_names)
        G = self.dof_rate_map(s0, p_values).full()
        if init.velocity is not None:
            V_user = np.array([init.velocity[k] for k in BODY_VELOCITIES])
            xi_dot = G @ V_user
        else:
            xi_dot = np.array([(init.rates or {}).get(f"{k}_dot", 0.0) for k in DOF_NAMES])
        if not forced and init.velocity is not None:
            s0[7:13] = V_user
        else:
            xi_dot[list(forced)] = xi_dot_presc[list(forced)]
            s0[7:13] = np.linalg.solve(G, xi_dot)
        return s0

    def validity_warnings(self, t: float, s: np.ndarray, p_values: np.ndarray) -> list[str]:
        """One line per force-model quantity outside its stated range of validity at (t, s, p)."""
        values = self.validity(t, s, p_values).full().ravel()
        lines = []
        for rng, value in zip(self.validity_ranges, values):
            if not (rng.low <= value <= rng.high):
                lines.append(f"{rng.model}: {rng.quantity} = {value:.4g} {rng.unit}".rstrip() +
                             f" is outside its range of validity [{rng.low:g}, {rng.high:g}] ({rng.source})")
        return lines

    def check_forcing(self, t: float, s: np.ndarray, p_values: np.ndarray) -> None:
        """Refuse a forcing whose Eq. 31 matrix is singular or ill-conditioned at (t, s)."""
        if self.W is None:
            return
        W = self.W(t, s, p_values).full()
        W = np.where(np.isfinite(W), W, 0.0)
        if hadamard_ratio(W) < SINGULAR_RATIO:
            raise ForcingError(f"forcing at t = {t:g} s: " + self.diagnose_forcing(W))

    def diagnose_forcing(self, W: np.ndarray) -> str:
        """Which forced DOFs a singular Eq. 31 matrix W cannot achieve, and which T_tau_mu columns are involved."""
        return diagnose_singular(W, self.layout, list(self.forcing_spec.column_labels))

    def dataset_attributes(self) -> dict[str, object]:
        """Global attributes of a result file that describe the model (beside those of the run)."""
        sc = self.scenario
        attrs: dict[str, object] = {
            "scenario_name": sc.name,
            "scenario": sc.text,
            "scenario_path": str(sc.path) if sc.path else "",
        }
        if "lpp" in sc.vessel.particulars:
            attrs["vessel_lpp"] = sc.vessel.particulars["lpp"]
        attrs[FORCE_MODELS_ATTRIBUTE] = force_models_attribute(self.forces)
        for f in self.forces:
            attrs.update(f.dataset_attributes())
        taken = [f"{f.name}.{k} = {v:g}" if isinstance(v, float) else f"{f.name}.{k} = {v}"
                 for f in self.forces for k, v in f.defaults_taken.items()]
        # the documented defaults a run relied on: nothing that changes the physics is silent
        attrs["defaults_taken"] = "; ".join(taken) if taken else "none"
        if self.layout is not None:
            attrs["forced_dofs"] = " ".join(self.forced_dofs)
            attrs["T_tau_mu"] = np.asarray(self.forcing_spec.T_tau_mu).ravel()
            attrs["forcing_derivation"] = self.forcing_spec.derivation
        return attrs
