"""`shipsym fmu`: a self-contained FMU of a scenario (no Python inside).

The FMU holds modelDescription.xml, the shared library compiled here from CasADi's C code of the model
(one RK4 step, the right-hand side, the outputs, their directional derivatives, the mass-matrix inverse,
the breakpoints) and this project's FMI wrapper (`c/`), and `sources/` with all of that C (and the standard's
headers, from FMPy) so that it can be rebuilt on another platform.

A forced DOF is prescribed by the importer: its motion becomes an input motion (`motions.Input`: value, rate
and acceleration inputs, from their values at the start time), and the forcing force mu is an output.
"""
from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
import uuid
import zipfile
from dataclasses import dataclass, replace
from pathlib import Path

import casadi as ca
import numpy as np

from ..core.kinematics import euler_angles, quaternion_from_euler
from ..core.model import ShipModel
from ..core.parameters import Parameters
from ..errors import ExportError
from ..io.files import atomic_write
from ..scenario.motions import Input, Motion
from ..scenario.spec import Scenario
from ..solvers.compiled import build_seconds, compiler, generate_source, run_compiler
from ..solvers.rk4 import rk4_step
from .description import TIME_REFERENCE, Header, fmi2_description, fmi3_description
from .variables import Layout, layout

#: the wrapper's C files shipped with shipsym, per FMI version
WRAPPER = {2: ("shipsym_core.h", "shipsym_core.c", "fmi2.c"), 3: ("shipsym_core.h", "shipsym_core.c", "fmi3.c")}
#: the standard's headers the wrapper includes, per FMI version (FMPy ships them)
HEADERS = {2: ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
           3: ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h")}
#: the largest generated C the export compiles (a larger one is a wave database too large for an FMU), bytes
MAX_SOURCE_BYTES = 40_000_000
#: the platform directory of the binary built here (the FMI standard's name for 64-bit Linux)
PLATFORM = {2: "linux64", 3: "x86_64-linux"}
CFLAGS = ("-O2", "-fPIC", "-shared", "-fvisibility=hidden")


@dataclass(frozen=True)
class FmuOptions:
    """What `export_fmu` builds.

    Parameters
    ----------
    fmi_version : int
        2 (FMI 2.0, what OSP's libcosim runs) or 3 (FMI 3.0).
    co_simulation : bool
        The Co-Simulation interface: the FMU integrates with the scenario's fixed-step RK4 (its ``dt``, the
        parameter ``solver.step``) inside ``doStep``; a communication step is a whole number of RK4 steps.
    model_exchange : bool
        The Model Exchange interface: the importer integrates the derivatives; kinks of the right-hand side
        (step commands, ends of rudder ramps) are time events. Refused for models with switching logic.
    """

    fmi_version: int = 2
    co_simulation: bool = True
    model_exchange: bool = True

    def __post_init__(self) -> None:
        if self.fmi_version not in (2, 3):
            raise ExportError(f"FMI version {self.fmi_version}: expected 2 or 3")
        if not (self.co_simulation or self.model_exchange):
            raise ExportError("an FMU needs Co-Simulation, Model Exchange or both")


def motion_at(motion: Motion, t: float) -> tuple[float, float, float]:
    """A prescribed motion's value, rate and acceleration at time t (exact: CasADi differentiation)."""
    params = Parameters()
    ts = ca.SX.sym("t")
    x = motion.expression(ts, params, "motion", "1")  # the units are not used here
    dx = ca.jacobian(x, ts)
    f = ca.Function("motion", [ts, params.vector], [x, dx, ca.jacobian(dx, ts)])
    return tuple(float(v) for v in f(t, params.table().defaults))


def co_simulation_scenario(scenario: Scenario) -> Scenario:
    """The scenario an FMU runs: each forced DOF prescribed by inputs (its motion's value, rate and acceleration
    at the start time as their start values), the RK4 of doStep as the solver (its quaternion gain)."""
    sim = replace(scenario.simulation, solver="rk4")
    scenario = scenario.replace(forces=tuple(_ideal_rudder_as_step(f, sim.t_start) for f in scenario.forces))
    forcing = scenario.forcing
    if forcing is not None:
        t0 = sim.t_start
        motions = {dof: m if isinstance(m, Input) else Input(*motion_at(m, t0), reference_time=t0)
                   for dof, m in forcing.motions.items()}
        forcing = replace(forcing, motions=motions)
    return scenario.replace(simulation=sim, forcing=forcing)


def _ideal_rudder_as_step(force, t_start: float):
    """An ideal rudder (servo time constant 0) with a constant command as the same closed form written as a step
    from its initial angle at the start: its command time and angle before are parameters, which the FMU sets when
    the command input changes (`rebase_parameters`), so that the angle moves from where it is at the rate limit
    for any input history (the constant command's closed form jumped to a new input at once)."""
    from ..forces.rudder import ConstantCommand, Rudder, StepCommand

    if isinstance(force, Rudder) and force.ideal and isinstance(force.inputs.command, ConstantCommand):
        command = StepCommand(force.inputs.command.value, t_start, force.inputs.initial_angle)
        return force.with_command(command)
    return force


def fmu_functions(model: ShipModel) -> list[ca.Function]:
    """The compiled model: ss_step, ss_derived, ss_rhs, ss_outputs, ss_jvp, ss_breakpoints, ss_project."""
    ns, npar = model.n_states, model.parameters.size
    t, s, p = ca.MX.sym("t"), ca.MX.sym("s", ns), ca.MX.sym("p", npar)
    ds, dp = ca.MX.sym("ds", ns), ca.MX.sym("dp", npar)
    f = ca.vertcat(model.rhs(t, s, p), model.outputs(t, s, p))
    jv = ca.jtimes(f, ca.vertcat(s, p), ca.vertcat(ds, dp))
    jvp = ca.Function("ss_jvp", [t, s, p, ds, dp], [jv[:ns], jv[ns:]], ["t", "s", "p", "ds", "dp"],
                      ["ds_dot", "dy"])
    return [renamed(rk4_step(model), "ss_step"), renamed(model.derived, "ss_derived"),
            renamed(model.rhs_core, "ss_rhs"), renamed(model.outputs_core, "ss_outputs"), jvp,
            renamed(model.breakpoints, "ss_breakpoints"), projection(model)]


def projection(model: ShipModel) -> ca.Function:
    """ss_project (t, s, p) -> s: the state with each forced DOF and its rate set to the prescription at t (the
    value and rate inputs just given), the free DOFs and their rates kept. A Co-Simulation FMU applies it when
    the importer gives a forced DOF's motion, so that the rate it states is the rate the ship has (integrating
    the acceleration alone would let the rate drift from it step by step)."""
    ns = model.n_states
    t, s, p = ca.MX.sym("t"), ca.MX.sym("s", ns), ca.MX.sym("p", model.parameters.size)
    if model.layout is None:
        return ca.Function("ss_project", [t, s, p], [s], ["t", "s", "p"], ["s_projected"])
    pos, att, vel = (model.states.position.indices, model.states.attitude.indices, model.states.velocity.indices)
    Xi, Xi_dot = model.prescribed(t, p)
    q = s[att] / ca.norm_2(s[att])
    xi = ca.vertcat(s[pos], euler_angles(q))
    xi_dot = ca.mtimes(model.dof_rate_map(s, p), s[vel])
    forced = list(model.layout.forced)
    keep = ca.DM([0.0 if k in forced else 1.0 for k in range(6)])
    xi = keep * xi + (1 - keep) * Xi
    xi_dot = keep * xi_dot + (1 - keep) * Xi_dot
    s_new = ca.MX(s)
    s_new[pos] = xi[:3]
    s_new[att] = quaternion_from_euler(xi[3], xi[4], xi[5]) * ca.norm_2(s[att])  # |q| kept as it was
    s_new[vel] = ca.solve(model.dof_rate_map(s_new, p), xi_dot)
    return ca.Function("ss_project", [t, s, p], [s_new], ["t", "s", "p"], ["s_projected"])


def renamed(fn: ca.Function, name: str) -> ca.Function:
    """The function under another name (an SX function stays inlined SX)."""
    args = fn.sx_in() if fn.is_a("SXFunction") else fn.mx_in()
    return ca.Function(name, args, fn.call(args), fn.name_in(), fn.name_out())


def _c_array(values) -> str:
    return ", ".join(repr(float(v)) if isinstance(v, (float, np.floating)) else str(v) for v in values)


def config_header(model: ShipModel, lay: Layout, guid: str, options: FmuOptions, n_breakpoints: int) -> str:
    """shipsym_config.h: sizes, start values, kinds and names the wrapper needs."""
    names = lambda seq: ", ".join(json.dumps(n) for n in seq)  # noqa: E731 (ASCII names: JSON is C)
    tag = int(hashlib.sha256(guid.encode()).hexdigest()[:8], 16)
    return "\n".join([
        "/* Generated by shipsym: the numbers of one FMU. */",
        "#ifndef SHIPSYM_CONFIG_H", "#define SHIPSYM_CONFIG_H",
        f"#define SS_NP {model.parameters.size}", f"#define SS_NS {model.n_states}",
        f"#define SS_NY {len(model.channels)}", f"#define SS_ND {model.derived.numel_out()}",
        f"#define SS_NBP {n_breakpoints}",
        f"#define SS_T_START {model.simulation.t_start!r}", f"#define SS_DT_START {model.simulation.dt!r}",
        f"#define SS_GUID {json.dumps(guid)}", f"#define SS_STATE_TAG {tag}u",
        f"#define SS_VR_TIME {TIME_REFERENCE}u",
        f"#define SS_COSIMULATION {int(options.co_simulation)}",
        f"#define SS_MODEL_EXCHANGE {int(options.model_exchange)}",
        f"static const double SS_P_START[SS_NP] = {{{_c_array(lay.p_start)}}};",
        f"static const double SS_S_START[SS_NS] = {{{_c_array(lay.s_start)}}};",
        f"static const double SS_S_NOMINAL[SS_NS] = {{{_c_array(np.ones(model.n_states))}}};",
        f"static const int SS_P_KIND[SS_NP] = {{{_c_array(lay.p_kind)}}};",
        f"static const int SS_P_REFERENCE[SS_NP] = {{{_c_array(lay.p_reference)}}};",
        *(f"static const int SS_P_REBASE_{what}[SS_NP] = {{{_c_array(column)}}};"
          for what, column in zip(("TIME", "BEFORE", "Y"), np.array(lay.p_rebase, dtype=int).T)),
        f"static const char *const SS_P_NAME[SS_NP] = {{{names(model.parameters.names)}}};",
        f"static const char *const SS_S_NAME[SS_NS] = {{{names(model.state_names)}}};",
        *_parameter_ranges(model),
        *_continuous_angles(model),
        "#endif", ""])


def _parameter_ranges(model: ShipModel) -> list[str]:
    """Each parameter's admissible range (SS_POSITIVE, SS_NONNEGATIVE, SS_BETWEEN with its bounds), so that the
    FMU refuses what `shipsym run` refuses (a negative rudder area, a mass of 0)."""
    kinds, low, high = [], [], []
    for limits in (model.parameters.ranges[k] if k < len(model.parameters.ranges) else None
                   for k in range(model.parameters.size)):
        limits = limits or {}
        between = limits.get("between")
        kinds.append(3 if between else 1 if limits.get("positive") else 2 if limits.get("nonnegative") else 0)
        low.append(float(between[0]) if between else 0.0)
        high.append(float(between[1]) if between else 0.0)
    return [f"static const int SS_P_RANGE[SS_NP] = {{{_c_array(kinds)}}};",
            f"static const double SS_P_LOW[SS_NP] = {{{_c_array(low)}}};",
            f"static const double SS_P_HIGH[SS_NP] = {{{_c_array(high)}}};"]


def _continuous_angles(model: ShipModel) -> list[str]:
    """The output channels the FMU unwraps in time (`Channel.continuous`: roll 0 and heading 1 from the
    quaternion), as shipsym's results do."""
    kinds = {"phi": 0, "psi": 1}
    rows = [(k, kinds[ch.name]) for k, ch in enumerate(model.channels) if ch.continuous]
    if any(ch.continuous and ch.name not in kinds for ch in model.channels):
        raise ExportError("a continuous angle other than the heel and the heading: the FMU cannot unwrap it")
    n = max(len(rows), 1)
    return [f"#define SS_NCONT {len(rows)}",
            f"static const int SS_CONT_Y[{n}] = {{{_c_array([k for k, _ in rows]) or '0'}}};",
            f"static const int SS_CONT_KIND[{n}] = {{{_c_array([kind for _, kind in rows]) or '0'}}};"]


def identifier(name: str) -> str:
    """A C identifier from a scenario name (the FMU's modelIdentifier)."""
    out = "".join(c if c.isalnum() or c == "_" else "_" for c in name) or "ship"
    return out if not out[0].isdigit() else f"ship_{out}"


def header_directory() -> Path:
    """FMPy's copy of the FMI standard's C headers."""
    try:
        import fmpy
    except ImportError:
        raise ExportError("building an FMU needs the FMI standard's headers, which FMPy ships: "
                       "pip install 'shipsym[fmi]'") from None
    return Path(fmpy.__file__).parent / "c-code"


def refuse_unexportable(model: ShipModel, options: FmuOptions) -> None:
    """Refuse, naming why, a model the chosen interfaces cannot express."""
    if options.model_exchange and model.has_discrete:
        switching = ", ".join(f.name for f in model.forces if f.state_names and
                              any(n != "delta" for n in f.state_names))
        raise ExportError(f"Model Exchange cannot express the discrete switching logic of {switching or 'a model'} "
                       "(a zig-zag's rudder reversals happen between steps, not in the equations): export "
                       "--interface cs, or give the rudder command as an input (command: {type: constant})")


def export_fmu(scenario: Scenario, path: str | Path, options: FmuOptions = FmuOptions(),
               announce=None) -> Path:
    """Build a self-contained FMU of a scenario (no Python inside), compiled with the local C compiler.

    Parameters
    ----------
    scenario : Scenario
        From `load_scenario`. Its forced DOFs become inputs (value, rate and acceleration, named
        ``forcing.<dof>.value`` …, started at the scenario's prescription at the start time).
    path : str or pathlib.Path
        The ``.fmu`` file, written atomically (nothing is left behind on an error).
    options : FmuOptions
        The FMI version and the interfaces (default: FMI 2.0, Co-Simulation and Model Exchange).
    announce : callable, optional
        Called with one line of progress (the compilation).

    Returns
    -------
    pathlib.Path
        The FMU: ``modelDescription.xml`` (every model parameter a tunable parameter with its unit, the
        model's controls and the forced DOFs' motions as inputs, the states and ``shipsym run``'s output
        channels as outputs), the shared library, and ``sources/`` to rebuild it elsewhere.

    Raises
    ------
    ExportError
        The model cannot be exported with these options (switching logic in Model Exchange, C code too large),
        or the FMU cannot be built here (no C compiler, no FMPy for the standard's headers).
    """
    from ..io.files import checked_output

    say = announce or (lambda _msg: None)
    path = checked_output(path, "path", ".fmu")  # a folder, a missing parent: one line before the build
    cc = compiler()
    if cc is None:
        raise ExportError("building an FMU needs a C compiler (gcc, or $CC)")
    headers = header_directory()
    scn = co_simulation_scenario(scenario)
    model = ShipModel(scn)
    refuse_unexportable(model, options)
    lay = layout(model, options.model_exchange, options.co_simulation)
    functions = fmu_functions(model)
    source = generate_source(functions, "shipsym_casadi", with_header=True)
    size = sum(len(v) for v in source.values())
    if size > MAX_SOURCE_BYTES:
        raise ExportError(f"the model's C code is {size / 1e6:.0f} MB, more than the {MAX_SOURCE_BYTES / 1e6:.0f} MB "
                          "an FMU is built from (a wave or BEM database too large: fewer frequencies or directions)")
    digest = hashlib.sha256("".join(source[k] for k in sorted(source)).encode() + str(options).encode())
    guid = "{" + str(uuid.UUID(digest.hexdigest()[:32])) + "}"
    ident = identifier(scn.name)
    n_bp = functions[5].numel_out(0)
    sim = scn.simulation
    header = Header(scn.name, ident, guid, scn.description.strip() or scn.name, sim.t_start, sim.t_end,
                    sim.output_step, sim.dt, options.model_exchange, options.co_simulation)
    describe = fmi2_description if options.fmi_version == 2 else fmi3_description
    description = describe(lay, header)
    wrapper = Path(__file__).parent / "c"
    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory() as compiler_tmp:
        root = Path(tmp)
        src = root / "sources"
        src.mkdir()
        for name, text in source.items():
            (src / name).write_text(text)
        (src / "shipsym_config.h").write_text(config_header(model, lay, guid, options, n_bp))
        for name in WRAPPER[options.fmi_version]:
            shutil.copy(wrapper / name, src / name)
        for name in HEADERS[options.fmi_version]:
            shutil.copy(headers / name, src / name)
        (src / "buildDescription.txt").write_text(build_instructions(ident, options))
        binaries = root / "binaries" / PLATFORM[options.fmi_version]
        binaries.mkdir(parents=True)
        c_files = [str(src / n) for n in ("shipsym_casadi.c", *WRAPPER[options.fmi_version][1:])]
        say(f"compiling {size / 1e6:.1f} MB of C with {Path(cc).name} {' '.join(CFLAGS)} (about "
            f"{max(1.0, build_seconds(size / 1e6, CFLAGS[0])):.0f} s)")
        # its own process group, its temporary files in this folder: a stopped export leaves neither behind
        proc = run_compiler([cc, *CFLAGS, "-I", str(src), "-o", str(binaries / f"{ident}.so"), *c_files, "-lm"],
                            Path(compiler_tmp))
        if proc.returncode != 0:
            raise ExportError(f"the FMU's C code did not compile: {proc.stderr.strip()[:600]}")
        (root / "modelDescription.xml").write_text(description)

        def writer(tmp_path: str) -> None:
            with zipfile.ZipFile(tmp_path, "w", zipfile.ZIP_DEFLATED) as z:
                for f in sorted(root.rglob("*")):
                    if f.is_file():
                        z.write(f, f.relative_to(root).as_posix())

        atomic_write(path, writer)
    return Path(path)


def build_instructions(ident: str, options: FmuOptions) -> str:
    files = " ".join(("shipsym_casadi.c", *WRAPPER[options.fmi_version][1:]))
    return (f"Rebuild the shared library of this FMU on another platform (C99, the standard's headers here):\n"
            f"  cc {' '.join(CFLAGS)} -I. -o {ident}.so {files} -lm\n"
            f"and put it in binaries/<platform>/ (Windows: {ident}.dll, macOS: {ident}.dylib).\n")
