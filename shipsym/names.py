"""shipsym's vocabulary, on the ground floor: the DOFs, body velocities and force components, and how the model
names what it exposes (parameters, outputs and states of the vessel, the force models and the forcing).

One place for the convention: the scenario records, the model assembly, the force models, the solvers, the
analyses and the result files ask these names and functions (or a force model's `parameter`/`output`/`state`),
never format a name of their own. This module imports nothing of shipsym's, so that every layer may use it.
"""
from __future__ import annotations

#: the DOFs as scenario files name them, in the order of the position state (x, y, z, then the Euler angles)
DOF_NAMES: tuple[str, ...] = ("x", "y", "z", "phi", "theta", "psi")
#: the body-axis velocities u, v, w (surge, sway, heave) and p, q, r (roll, pitch, yaw rates), in state order
BODY_VELOCITIES: tuple[str, ...] = ("u", "v", "w", "p", "q", "r")
#: a force at G in body axes: the forces X, Y, Z and the moments K, M, N, in that order
FORCE_COMPONENTS: tuple[str, ...] = ("X", "Y", "Z", "K", "M", "N")

VESSEL = "vessel"  #: the prefix of the vessel's parameters (mass, cog, inertia, added mass)
ENVIRONMENT = "environment"  #: the prefix of the environment's parameters (water density)
EXTRA_FORCE = "extra_force"  #: the prefix of the forcing's extra force tau_hat = T_tau_mu mu, as outputs
FORCING = "forcing"  #: the prefix of the forcing's parameters (prescribed motions, T_tau_mu)
#: the source of a parameter that a model computes from its keys rather than reads from one (damping B[i,j] from
#: critical fractions, a waterplane from a mesh): the model's YAML path, then this
DERIVED = " (derived)"
#: the quaternion stabilisation gain k_q (1/s): a parameter, so that one compiled loop serves every solver
QUATERNION_GAIN = "numerics.quaternion_gain"


def key_path(parent: str, key: str) -> str:
    """'forces[3].area', 'simulation.t_end': a key of a YAML mapping by its path (the path every message names)."""
    return f"{parent}.{key}" if parent else key


def indexed_name(name: str, index: int | tuple[int, ...]) -> str:
    """'vessel.cog[0]', 'linear_damping.B[1,1]': an entry of a vector or matrix parameter."""
    at = ",".join(str(i) for i in index) if isinstance(index, tuple) else str(index)
    return f"{name}[{at}]"


def indexed_source(source: str, index: int | tuple[int, ...]) -> str:
    """The key path of entry `index` of a vector or matrix given at `source` ('forces[1].reference_point[0]');
    a derived one ('forces[2] (derived)') or none ('') stays as it is."""
    return indexed_name(source, index) if source and not source.endswith(DERIVED) else source


def parameter_name(owner: str, key: str, index: int | tuple[int, ...] | None = None) -> str:
    """'rudder.area', 'vessel.cog[0]', 'linear_damping.B[1,1]': a parameter of a force model or of the vessel."""
    name = f"{owner}.{key}"
    return name if index is None else indexed_name(name, index)


def motion_owner(dof: str) -> str:
    """'forcing.psi': the owner of a forced DOF's prescribed-motion parameters ('forcing.psi.value', …)."""
    return f"{FORCING}.{dof}"


def output_name(owner: str, key: str) -> str:
    """'propeller_thrust', 'rudder_delta_command': an output of a force model (or of the forcing)."""
    return f"{owner}_{key}"


def force_output_names(owner: str) -> tuple[str, ...]:
    """The six outputs X … N of a force model's force at G, body axes (or of the forcing's extra force)."""
    return tuple(output_name(owner, c) for c in FORCE_COMPONENTS)


def state_block_name(owner: str, key: str) -> str:
    """'rudder.delta': a force model's internal state in `model.states`."""
    return f"{owner}.{key}"


def state_variable_name(owner: str, key: str) -> str:
    """'rudder_delta': a force model's internal state as a variable of `model.state_names` and result files."""
    return f"{owner}_{key}"


def prescribed_name(dof: str) -> str:
    """'psi_prescribed': the prescribed motion of a forced DOF, as an output."""
    return f"{dof}_prescribed"


def extra_force_name(component: str) -> str:
    """'extra_force_N': a component X … N of the forcing's extra force tau_hat at G, as an output."""
    return output_name(EXTRA_FORCE, component)


def forcing_force_name(dof: str) -> str:
    """'mu_psi': the forcing force of the column that drives `dof`, as an output."""
    return f"mu_{dof}"


#: the result-file attribute that lists the run's force models as "name:kind" words, in listing order
FORCE_MODELS_ATTRIBUTE = "force_models"


def force_models_attribute(models) -> str:
    """'gravity:gravity mmg_hull:mmg_hull main_rudder:rudder …' for a model's force models."""
    return " ".join(f"{m.name}:{m.kind}" for m in models)


def force_of_kind(attributes, kind: str) -> str | None:
    """The name of a result's first force model of that kind (from its `force_models` attribute); a file
    written before the attribute existed names its models by their kinds."""
    listed = attributes.get(FORCE_MODELS_ATTRIBUTE)
    if listed is None:
        return kind
    return next((name for name, _, of in (w.partition(":") for w in str(listed).split()) if of == kind), None)
