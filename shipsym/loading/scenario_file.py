"""Scenario files (YAML) → validated, SI-valued specifications.

Every dimensional value carries a unit ('15 kn', '15 deg'); errors name the YAML path of the field.
"""
from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..core.force_model import ForceModel
from ..errors import ScenarioError
from ..forces.damping import matrix_6x6_keys, read_matrix_6x6
from ..forces.registry import REGISTRY
from ..scenario.edit import edit_mapping
from ..scenario.initial import DOF_DIMENSION, INITIAL_KEYS, read_initial
from ..scenario.keys import Key, merged, point, table
from ..scenario.motions import MOTION_KEYS, Motion, parse_motion
from ..scenario.schema import Node
from ..scenario.spec import EnvironmentSpec, ForcingSpec, Scenario, SimulationSpec, VesselSpec, nearest_grid_ends
from ..names import DOF_NAMES
from ..scenario.units import FroudeScaling
from ..scenario.yamlfile import key_lines, located_in_file, path_argument, read_text, read_yaml
from ..solvers.names import SOLVER_NAMES
from .transforms import extra_force_column




_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")

#: the vessel's main particulars, which force models and studies read by name (each optional in the file; a
#: model that needs one says so)
PARTICULAR_KEYS = table(
    "particulars",
    lpp=Key("length between perpendiculars Lpp", "length", required=False, positive=True),
    beam=Key("moulded beam B", "length", required=False, positive=True),
    draught=Key("mean draught d", "length", required=False, positive=True),
    draught_aft=Key("draught at the aft perpendicular (trim by the stern: > draught_fore)", "length",
                    required=False, positive=True),
    draught_fore=Key("draught at the forward perpendicular", "length", required=False, positive=True),
    displacement_volume=Key("displaced volume", "volume", required=False, positive=True),
    block_coefficient=Key("block coefficient C_b = volume / (Lpp B d)", "number", required=False, positive=True),
    lcb_percent=Key("LCB forward of midship, % of Lpp", "number", required=False, positive=False),
    waterline_length=Key("length on the waterline L_wl", "length", required=False, positive=True),
    wetted_surface=Key("wetted surface of the bare hull", "area", required=False, positive=True),
)

#: a vessel file: the rigid body, the particulars and each force model's data (a scenario's `forces:` entry of
#: the same model overrides them key by key)
VESSEL_KEYS = table(
    "vessel file",
    "A vessel file (`vessel: {file: vessels/NAME.yaml, scale: …}` in a scenario) describes the ship at full "
    "scale. Body origin O_b: midship, centreline, calm waterline; x forward, y starboard, z down.",
    name=Key("the vessel's name", "string", required=False, default="", default_varies=True,
             why_default="the file's name without .yaml"),
    source=Key("where the data come from (papers, tests)", "string", required=False, default="",
               why_default="unstated"),
    reference_density=Key("water density the file's masses are for (Froude scaling to the scenario's water)",
                          "density", required=False, default=1025.0, positive=True, why_default="sea water"),
    mass=Key("mass of the vessel", "mass"),
    centre_of_gravity=point("centre_of_gravity", "centre of gravity G (body axes from O_b)"),
    inertia=Key("inertia tensor at G {Ixx, Iyy, Izz, Ixy, Ixz, Iyz}", "mapping", required=False,
                condition="one of inertia or radii_of_gyration", keys=table("inertia", **{
                    k: Key(f"{k} at G", "inertia", required=k[1] == k[2], default=None if k[1] == k[2] else 0.0,
                           why_default="" if k[1] == k[2] else "principal axes along the body axes")
                    for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")})),
    radii_of_gyration=Key("radii of gyration at G {kxx, kyy, kzz} (principal axes along the body axes)",
                          "mapping", required=False, condition="one of inertia or radii_of_gyration",
                          keys=table("radii_of_gyration", **{
                              k: Key(f"radius of gyration {k}", "length", positive=True)
                              for k in ("kxx", "kyy", "kzz")})),
    added_mass=Key("constant added mass at G not brought by a force model (e.g. heave, roll, pitch)", "mapping",
                   required=False, why_default="none beyond the force models'", keys=table(
                       "added_mass", **matrix_6x6_keys("added_mass", "mass", "inertia", "added mass",
                                                      nonnegative=False))),
    particulars=Key("main particulars", "mapping", required=False, keys=PARTICULAR_KEYS),
    models=Key("each force model's data, under its model name", "mapping", required=False, keys=table(
        "models", **{kind: Key(f"data of the {kind} model", "mapping", required=False, keys=cls.KEYS)
                     for kind, cls in REGISTRY.items()})),
)


def read_vessel_file(node: Node, env: EnvironmentSpec) -> VesselSpec:
    """`vessel: {file: vessels/x.yaml, scale: 110}`: a vessel file at full scale, Froude-scaled."""
    path = node.path_to("file")
    scale = node.number("scale", 1.0, positive=True)
    node.finish()
    if not path.is_file():
        raise ScenarioError(node.sub("file"), f"no such vessel file: {path.name} in {path.parent.resolve()} "
                                              "(a path in a scenario is relative to the scenario's folder)")
    text = read_text(path, node.sub("file"))
    data = read_yaml(text, f"{node.sub('file')}: {path.name}")
    lines = key_lines(text)
    try:
        return _vessel_file_spec(data, path, lines, env, scale)
    except ScenarioError as exc:  # named in the vessel file, with the line of the key
        raise located_in_file(exc, path.name, lines) from None


#: `vessel:` in a scenario: a vessel file (Froude-scaled), or the vessel file's keys inline
SCENARIO_VESSEL_KEYS = merged(
    "vessel",
    table("vessel",
          file=Key("a vessel file (relative to the scenario file); `shipsym schema vessel` lists its keys", "file",
                   condition="a vessel file, or the vessel's keys (mass, …) inline"),
          scale=Key("Froude scale of the run: the file's full-scale ship at 1/scale", "number", required=False,
                    default=1.0, positive=True, why_default="full scale")),
    VESSEL_KEYS,
    summary="A vessel file {file, scale}, or the vessel file's keys inline (see the vessel-file reference).",
)


def _vessel_file_spec(data: Any, path: Path, lines: dict[str, int], env: EnvironmentSpec, scale: float) -> VesselSpec:
    """The vessel of a parsed vessel file; its models' data remember where each key is (file, path, line)."""
    vnode = Node(data, "", path.parent, schema=VESSEL_KEYS)
    rho_ref = vnode.quantity(
        "reference_density", "density", 1025.0, positive=True
    )  # read before scaling is switched on
    scaling = FroudeScaling(scale, env.rho / rho_ref) if (scale != 1.0 or env.rho != rho_ref) else None
    vnode.scaling = scaling
    name = vnode.string("name", path.stem)
    vnode.string("source", "")
    spec = _vessel(vnode, finish=False)  # mass, inertia, added mass and particulars, Froude-scaled
    models = vnode.node("models", {})
    model_data = {}
    for kind in list(models.data):
        if kind not in REGISTRY:
            import difflib

            near = difflib.get_close_matches(str(kind), sorted(REGISTRY), n=1)
            raise ScenarioError(f"models.{kind}", "unknown force model" + (f"; did you mean {near[0]!r}?" if near
                                else f" (known: {', '.join(sorted(REGISTRY))})"))
        models.raw(kind)
        block = models.data[kind] or {}
        if not isinstance(block, dict):
            raise ScenarioError(f"models.{kind}", f"expected a mapping of keys to values; got {block!r}")
        origins = {key: f"{path.name}:{lines.get(f'models.{kind}.{key}', '?')}: models.{kind}.{key}" for key in block}
        model_data[kind] = (block, scaling, origins)
    vnode.finish()
    return spec.replace(name=name, model_data=model_data, scaling=scaling, rho=env.rho, g=env.g, waves=env.waves)


def _vessel(node: Node, finish: bool = True) -> VesselSpec:
    mass = node.quantity("mass", "mass")
    if mass <= 0:
        raise ScenarioError(node.sub("mass"), f"mass must be positive; got {mass} kg")
    g = node.node("centre_of_gravity", {})
    cog = np.array([g.quantity(k, "length", 0.0) for k in ("x", "y", "z")])
    g.finish()
    if node.one_of("inertia", "radii_of_gyration") == "inertia":
        i = node.node("inertia")
        c = {k: i.quantity(k, "inertia") if k[1] == k[2] else i.quantity(k, "inertia", 0.0)
             for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
        i.finish()
        where = i.path
    else:
        r = node.node("radii_of_gyration")
        k = [r.quantity(n, "length", positive=True) for n in ("kxx", "kyy", "kzz")]
        r.finish()
        c = {
            "Ixx": mass * k[0] ** 2,
            "Iyy": mass * k[1] ** 2,
            "Izz": mass * k[2] ** 2,
            "Ixy": 0.0,
            "Ixz": 0.0,
            "Iyz": 0.0,
        }
        where = r.path
    inertia = np.array(
        [[c["Ixx"], c["Ixy"], c["Ixz"]], [c["Ixy"], c["Iyy"], c["Iyz"]], [c["Ixz"], c["Iyz"], c["Izz"]]]
    )
    eig = np.linalg.eigvalsh(inertia)
    if eig.min() <= 0:
        raise ScenarioError(
            where, f"inertia tensor is not positive definite (eigenvalues {eig.min():.4g} … {eig.max():.4g} kg m^2)"
        )
    if node.has("added_mass"):
        A = read_matrix_6x6(node.node("added_mass"), "mass", "inertia")
    else:
        A = np.zeros((6, 6))
    M_T = np.diag([mass] * 3 + [0.0] * 3) + A
    M_T[3:, 3:] += inertia
    if np.linalg.eigvalsh(0.5 * (M_T + M_T.T)).min() <= 0:
        raise ScenarioError(node.sub("added_mass"), "total mass matrix M + A is not positive definite")
    particulars = {}
    if node.has("particulars"):
        part = node.node("particulars")
        for key in list(part.data):
            if key not in PARTICULAR_KEYS:
                import difflib

                near = difflib.get_close_matches(str(key), list(PARTICULAR_KEYS), n=1)
                raise ScenarioError(part.sub(str(key)), "unknown particular" + (
                    f"; did you mean {near[0]!r}?" if near else f" (known: {', '.join(PARTICULAR_KEYS)})"))
            declared = PARTICULAR_KEYS[key]
            particulars[key] = part.number(key, None, positive=declared.positive) if declared.dimension is None \
                else part.quantity(key, declared.dimension, None, positive=declared.positive)
        part.finish()
    if finish:
        node.finish()
    return VesselSpec(mass, cog, inertia, A, particulars=particulars)


WAVES_KEYS = table(
    "environment.waves",
    "type: regular {height, period, direction, phase} | irregular {spectrum, hs, tp, gamma, direction, "
    "components, seed, spreading}",
    type=Key("regular (Airy) or irregular waves", "string", choices=("regular", "irregular")),
    water_depth=Key("water depth", "length", required=False, default=float("inf"), positive=True,
                    why_default="deep water"),
    direction=Key("direction the waves propagate towards (NED, clockwise from north)", "angle"),
    height=Key("wave height H", "length", positive=True, condition="required by regular"),
    period=Key("wave period T", "time", positive=True, condition="required by regular"),
    phase=Key("phase at the origin at t = 0", "angle", required=False, default=0.0, why_default="a crest at O"),
    spreading=Key("directional spreading cos^2s {s, directions}", "mapping", required=False,
                  why_default="long-crested", keys=table(
                      "spreading",
                      s=Key("spreading exponent s", required=False, positive=True, why_default="long-crested"),
                      directions=Key("number of directions", "integer", required=False, default=1, positive=True,
                                     why_default="long-crested"))),
    spectrum=Key("the spectrum", "string", required=False, default="jonswap",
                 choices=("jonswap", "pierson_moskowitz"), why_default="the North Sea's (DNV-RP-C205)"),
    hs=Key("significant wave height", "length", positive=True, condition="required by irregular"),
    tp=Key("peak period", "time", positive=True, condition="required by irregular"),
    gamma=Key("JONSWAP peak enhancement factor", required=False, default=3.3, positive=True,
              why_default="the JONSWAP experiment's mean"),
    components=Key("number of frequency components", "integer", required=False, default=50, positive=True,
                   why_default="a converged significant height within 1 %"),
    seed=Key("seed of the random phases", "integer", required=False, default=0, why_default="reproducible"),
)
ENVIRONMENT_KEYS = table(
    "environment",
    water_density=Key("density of the water", "density", required=False, default=1025.0,
                      why_default="sea water"),
    gravity=Key("acceleration of gravity", "acceleration", required=False, default=9.81,
                why_default="standard gravity, rounded"),
    waves=Key("incident waves", "mapping", required=False, why_default="calm water", keys=WAVES_KEYS),
)


def _waves(node: Node, g: float) -> "Waves":  # noqa: F821
    """`waves: {type: regular, height, period, direction}` or `{type: irregular, spectrum, hs, tp, …}`."""
    from ..hydro.waves import Waves

    kind = node.string("type", choices=("regular", "irregular"))
    depth = node.quantity("water_depth", "length", np.inf, positive=True)
    direction = node.quantity("direction", "angle")
    if kind == "regular":
        w = Waves.regular(
            node.quantity("height", "length", positive=True),
            node.quantity("period", "time", positive=True),
            direction,
            node.quantity("phase", "angle", 0.0),
            depth,
            g,
        )
    else:
        spread = node.node("spreading", {})
        s = spread.number("s", None, positive=True)
        nd = int(spread.number("directions", 1, positive=True, integer=True))
        spread.finish()
        w = Waves.irregular(node.string("spectrum", "jonswap", choices=("jonswap", "pierson_moskowitz")),
                            node.quantity("hs", "length", positive=True), node.quantity("tp", "time", positive=True),
                            direction,
                            gamma=node.number("gamma", 3.3, positive=True),
                            n_frequencies=int(node.number("components", 50, positive=True, integer=True)),
                            spreading_s=s, n_directions=nd, seed=int(node.number("seed", 0, integer=True)),
                            depth=depth, g=g)
    node.finish()
    return w


def _environment(node: Node) -> EnvironmentSpec:
    rho, g = node.quantity("water_density", "density", 1025.0), node.quantity("gravity", "acceleration", 9.81)
    if rho <= 0 or g <= 0:
        raise ScenarioError(node.path, "water_density and gravity must be positive")
    waves = _waves(node.node("waves"), g) if node.has("waves") else None
    node.finish()
    return EnvironmentSpec(rho, g, waves)


def _forces(items: list, path: str, base: Path, vessel: VesselSpec) -> tuple[ForceModel, ...]:
    models: list[ForceModel] = []
    names: set[str] = set()
    for k, item in enumerate(items):
        node = Node(item, f"{path}[{k}]", base)
        kind = node.string("model")
        if kind not in REGISTRY:
            import difflib

            near = difflib.get_close_matches(kind, sorted(REGISTRY), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ScenarioError(
                node.sub("model"), f"unknown force model {kind!r} (known: {', '.join(sorted(REGISTRY))}){hint}"
            )
        name = node.string("name", kind)
        if name in names:
            raise ScenarioError(node.sub("name"), f"two force models are named {name!r}; give one a different 'name'")
        names.add(name)
        if kind in vessel.model_data:
            # the vessel file's data for this model (Froude-scaled), overridden key by key by the scenario's
            defaults, scaling, origins = vessel.model_data[kind]
            for group in REGISTRY[kind].exclusive_keys:
                if group & set(item):
                    defaults = {k: v for k, v in defaults.items() if k not in group}
            merged = {**defaults, **item}
            from_file = {key for key in defaults if key not in item}
            node = Node(merged, f"{path}[{k}]", base, scaling, from_file,
                        origins={key: origins[key] for key in from_file},
                        missing_in=f"{vessel.name}'s vessel file, models.{kind}")
            node.raw("model"), node.raw("name", None)
        models.append(REGISTRY[kind].from_node(name, node, vessel))
    _check_dependencies(models, path)
    return tuple(models)


def _check_dependencies(models: list[ForceModel], path: str) -> None:
    """Every model another one reads (a rudder its propeller, sails their wind) is there and of the right kind."""
    by_name = {m.name: m for m in models}
    for k, model in enumerate(models):
        for key, (other, kinds) in model.dependencies().items():
            where = f"{path}[{k}].{key}"
            if other not in by_name:
                raise ScenarioError(where, f"{model.name} needs a force model named {other!r} "
                                    f"({' or '.join(kinds)}); there is none")
            if by_name[other].kind not in kinds:
                raise ScenarioError(where, f"{other!r} is a {by_name[other].kind} model; {model.name} needs "
                                    f"{' or '.join(kinds)}")


FORCING_KEYS = table(
    "forcing",
    "The prescribed DOFs and the columns of T_tau_mu, one per forced DOF (the forcing method).",
    dofs=Key("the prescribed motion of each forced DOF (x, y, z, phi, theta, psi)", "mapping", keys=table(
        "forcing.dofs", **{d: Key(f"the prescribed motion of {d}", "mapping", required=False, keys=MOTION_KEYS)
                           for d in DOF_NAMES})),
    extra_force=Key("the columns of T_tau_mu (shorthands such as moment_n, {side_force_at: -170 m}, or "
                    "6-vectors)", "list"),
    derivation=Key("how Lambda and sigma are computed: the paper's closed form or automatic differentiation",
                   "string", required=False, default="closed_form", choices=("closed_form", "autodiff"),
                   why_default="the paper's Eqs. 12-26"),
    stabilisation=Key("Baumgarte stabilisation of the forced DOFs {natural_period, damping_ratio}", "mapping",
                      required=False, why_default="the paper's method as published", keys=table(
                          "stabilisation",
                          natural_period=Key("natural period of the drift correction", "time", positive=True),
                          damping_ratio=Key("its damping ratio", required=False, default=1.0, positive=True,
                                            why_default="critically damped"))),
)


def _forcing(node: Node) -> ForcingSpec:
    dofs = node.node("dofs")
    motions: dict[int, Motion] = {}
    for key in list(dofs.data):
        if key not in DOF_NAMES:
            raise ScenarioError(dofs.sub(str(key)), f"unknown DOF; expected one of {', '.join(DOF_NAMES)}")
        motions[DOF_NAMES.index(key)] = parse_motion(dofs.node(key), DOF_DIMENSION[key])
    if not motions:
        raise ScenarioError(dofs.path, "no DOF is forced; remove the 'forcing' section for a free run")
    cols = node.list("extra_force")
    if len(cols) != len(motions):
        raise ScenarioError(node.sub("extra_force"),
                            f"expected {len(motions)} columns of T_tau_mu (one per forced DOF); got {len(cols)}")
    parsed = [extra_force_column(c, f"{node.sub('extra_force')}[{j}]") for j, c in enumerate(cols)]
    T = np.array([c for c, _ in parsed], dtype=float).T
    derivation = node.string("derivation", "closed_form", choices=("closed_form", "autodiff"))
    stab = node.raw("stabilisation", None)
    stabilisation = None
    if stab not in (None, "none"):
        s = Node(stab, node.sub("stabilisation"), node.base_dir, schema=node.schema_of("stabilisation"))
        period = s.quantity("natural_period", "time", positive=True)
        if period <= 0:
            raise ScenarioError(s.sub("natural_period"), "expected a positive period")
        zeta = s.number("damping_ratio", 1.0, positive=True)
        s.finish()
        stabilisation = (2 * np.pi / period, zeta)
    node.finish()
    return ForcingSpec(motions, T, [label for _, label in parsed], derivation, stabilisation)


SIMULATION_KEYS = table(
    "simulation",
    "The time grid and the solver (rk4: fixed step, in generated C; dopri5: adaptive, smooth runs; cvodes: "
    "BDF with the exact Jacobian, stiff models).",
    t_end=Key("end time (on the output grid)", "time"),
    dt=Key("RK4 step (and the adaptive solvers' first step)", "time", positive=True),
    t_start=Key("start time", "time", required=False, default=0.0, why_default="zero"),
    output_step=Key("time between outputs, a whole multiple of dt", "time", required=False, positive=True,
                    default_varies=True, why_default="dt"),
    solver=Key("the solver", "string", required=False, default="rk4", choices=tuple(SOLVER_NAMES),
               why_default="handles switching logic (zig-zags) and every model"),
    rtol=Key("relative tolerance of the adaptive solvers", required=False, default=1e-8, positive=True,
             why_default="manoeuvre indices converged to 1e-4"),
    atol=Key("absolute tolerance of the adaptive solvers (SI units of the states)", required=False, default=1e-8,
             positive=True, why_default="manoeuvre indices converged to 1e-4"),
    quaternion_gain=Key("gain k_q of the quaternion's norm stabilisation", "frequency", required=False,
                        nonnegative=True, default_varies=True,
                        why_default="1 1/s with RK4, 0 with the adaptive solvers"),
)
SCENARIO_KEYS = table(
    "scenario file",
    "A scenario file: the ship, its environment and force models, the forcing, the initial state and the run. "
    "Values with a dimension take units ('15 kn', '35 deg'); the unit column is the SI unit inside.",
    name=Key("the scenario's name (results are named after it)", "string", required=False, default="",
             default_varies=True, why_default="the file's name"),
    description=Key("what the scenario is", "string", required=False, default="", why_default="none"),
    environment=Key("water, gravity and waves", "mapping", required=False, why_default="calm sea water",
                    keys=ENVIRONMENT_KEYS),
    vessel=Key("the vessel: a vessel file {file, scale} or its keys inline", "mapping", keys=SCENARIO_VESSEL_KEYS),
    forces=Key("the force models, each {model: <name>, name: …, its keys} (one page per model)", "list",
               required=False, why_default="no force"),
    forcing=Key("the prescribed DOFs and T_tau_mu", "mapping", required=False, why_default="a free run",
                keys=FORCING_KEYS),
    initial=Key("the initial state", "mapping", required=False, why_default="at rest at the origin",
                keys=INITIAL_KEYS),
    simulation=Key("the time grid and the solver", "mapping", keys=SIMULATION_KEYS),
)


def _simulation(node: Node) -> SimulationSpec:
    t_end = node.quantity("t_end", "time")
    dt = node.quantity("dt", "time", positive=True)
    t_start = node.quantity("t_start", "time", 0.0)
    if dt <= 0:
        raise ScenarioError(node.sub("dt"), "time step must be positive")
    if t_end <= t_start:
        raise ScenarioError(node.sub("t_end"), "t_end must be after t_start")
    out_dt = node.quantity("output_step", "time", dt, positive=True)
    every = max(1, int(round(out_dt / dt)))
    if abs(every * dt - out_dt) > 1e-9 * max(out_dt, 1.0):
        raise ScenarioError(node.sub("output_step"), f"must be a whole multiple of dt = {dt:g} s")
    step = every * dt
    ends = nearest_grid_ends(t_start, t_end, step)
    if ends is not None:
        lo, hi = ends
        raise ScenarioError(node.sub("t_end"), f"{t_end:g} s is not on the output grid (output step {step:g} s from "
                            f"t_start = {t_start:g} s): give {lo:g} s or {hi:g} s")
    spec = SimulationSpec(
        t_end=t_end, dt=dt, t_start=t_start,
        solver=node.string("solver", "rk4", choices=tuple(SOLVER_NAMES)),
        output_every=every,
        rtol=node.number("rtol", 1e-8, positive=True),
        atol=node.number("atol", 1e-8, positive=True),
        quaternion_gain=node.quantity("quaternion_gain", "frequency", None, nonnegative=True),
    )
    node.finish()
    return spec


def parse_scenario(text: str, path: Path | None = None, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Read and check a scenario from its YAML text.

    Parameters
    ----------
    text : str
        The YAML text.
    path : pathlib.Path, optional
        Where the text would be: files it names are relative to its folder.
    overrides : mapping of str to value, optional
        Edits of the parsed mapping by YAML path before it is read (a list item by its ``name``, else its
        ``model``, or by index: ``"forces[3].area"``); values with units. A key may be new in a mapping that
        exists (a rudder area the vessel file gives) and is then checked like any key of the file.

    Returns
    -------
    Scenario
        The frozen, SI-valued scenario.
    """
    data = read_yaml(text)
    if overrides is not None:
        overrides = _checked_overrides(overrides)
    if overrides:
        data = edit_mapping(data, overrides, add=True)
        text = (f"# {path.name if path else 'scenario'} with overrides: "
                + ", ".join(f"{k} = {v}" for k, v in overrides.items()) + "\n"
                + yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return scenario_from_mapping(data, text, path)


#: keys only a main-particulars file has (`shipsym vessel estimate`'s input)
PARTICULARS_ONLY = frozenset({"block_coefficient", "lcb_percent", "kg", "service_speed"})


def refuse_particulars_file(data: Any, expected: str) -> None:
    """A main-particulars file given where a scenario or a vessel file belongs: say what it is and what makes
    a vessel file of it (its `name` with spaces was refused as a scenario name, pointing nowhere)."""
    if isinstance(data, dict) and len(PARTICULARS_ONLY & set(data)) >= 2 and "forces" not in data \
            and "models" not in data:
        raise ScenarioError("", f"this is a main-particulars file, not {expected}: make a vessel file of it with "
                                "`shipsym vessel estimate PARTICULARS.yaml -o VESSEL.yaml`, then name the vessel "
                                "file in a scenario (`vessel: {file: VESSEL.yaml}`)")


def scenario_from_mapping(data: Any, text: str, path: Path | None = None) -> Scenario:
    """A scenario from its parsed YAML mapping (`text`: what is recorded as its source)."""
    base = path.parent if path else Path(".")
    refuse_particulars_file(data, "a scenario")
    top = Node(data, "", base, schema=SCENARIO_KEYS)
    name = top.string("name", path.stem if path else "scenario")
    if not _NAME.fullmatch(name):
        raise ScenarioError(
            "name", f"expected letters, digits, '_', '-' or '.' (it names the output files); got {name!r}"
        )
    description = top.string("description", "")
    environment = _environment(top.node("environment", {}))
    vnode = top.node("vessel")
    vessel = read_vessel_file(vnode, environment) if vnode.has("file") else _vessel(vnode).replace(
        rho=environment.rho, g=environment.g, waves=environment.waves)
    forces = _forces(top.list("forces", []), "forces", base, vessel)
    forcing = _forcing(top.node("forcing")) if top.has("forcing") else None
    initial = read_initial(top.node("initial", {}), forcing.forced if forcing else ())
    simulation = _simulation(top.node("simulation"))
    top.finish()
    return Scenario(name, description, text, path, vessel, environment, forces, forcing, initial, simulation)


def load_scenario(path: str | Path, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Read and check a scenario file.

    Parameters
    ----------
    path : str or os.PathLike
        The YAML file; files it names are relative to it.
    overrides : mapping of str to value, optional
        Edits of the parsed mapping by YAML path, checked like the file: ``{"simulation.t_end": "600 s",
        "forces.rudder.area": "136.2 m^2"}`` (values with units).

    Returns
    -------
    Scenario
        The frozen, SI-valued scenario.

    Raises
    ------
    ScenarioError
        A field is missing, misspelt, of the wrong unit or out of its range; the message names its YAML path.
    """
    path = path_argument(path, "load_scenario")
    if not path.is_file():
        raise ScenarioError("", f"no such scenario file: {path}")
    return parse_scenario(read_text(path), path, overrides)


def _checked_overrides(overrides: Any) -> Mapping[str, Any]:
    """Overrides given to a public function: a mapping of YAML paths (text) to values."""
    if not isinstance(overrides, Mapping):
        raise ScenarioError("overrides", f"expected a mapping of YAML paths to values; got {type(overrides).__name__}")
    for key in overrides:
        if not isinstance(key, str) or not key:
            raise ScenarioError(
                "overrides", f"expected YAML paths (text, e.g. 'simulation.t_end') as keys; got {key!r}"
            )
    return overrides


def load_edited(path: str | Path, set: Mapping[str, Any] | None = None, add: Mapping[str, Any] | None = None,
                remove: tuple[str, ...] = ()) -> Scenario:
    """A scenario file with its parsed mapping edited by YAML path: `set` replaces values whose keys must exist,
    `add` puts new keys into existing mappings, `remove` deletes keys or list items that must exist (studies and
    tests change scenarios this way, never by editing text). The edits are recorded in the scenario's text."""
    path = Path(path)
    text = read_text(path)
    data = edit_mapping(read_yaml(text), set or {}, remove=remove)
    data = edit_mapping(data, add or {}, add=True)
    edits = [f"{k} = {v}" for k, v in {**(set or {}), **(add or {})}.items()] + [f"{k} removed" for k in remove]
    return scenario_from_mapping(data, f"# {path.name} edited: {'; '.join(edits)}\n" + text, path)
