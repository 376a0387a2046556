"""FMUs of shipsym scenarios checked by a real client (FMPy): its validation, Co-Simulation against `shipsym run`
with the same step, Model Exchange with CVode, inputs from tables (the rudder command of a zig-zag, the heading
of a forced run), FMU states for rollback, and errors for calls out of order."""
from __future__ import annotations

import ctypes
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,  # noqa: E402
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.validation import validate_fmu  # noqa: E402

import shipsym  # noqa: E402
from shipsym.errors import ExportError  # noqa: E402
from shipsym.fmi.export import FmuOptions, co_simulation_scenario, export_fmu  # noqa: E402
from shipsym.forces.rudder import ConstantCommand  # noqa: E402
from shipsym.scenario.motions import Harmonic  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def _turn(t_end: float = 1000.0):
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    return sc.replace(simulation=sc.simulation.replace(t_end=t_end))


def _zigzag_from_start():
    """The 10/10 zig-zag with its first reversal logic active from t = 0 (no time gate inside a step)."""
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")
    forces = tuple(f.replace(command=replace(f.inputs.command, time=0.0)) if f.kind == "rudder" else f
                   for f in sc.forces)
    return sc.replace(forces=forces, simulation=sc.simulation.replace(t_end=300.0, output_every=1))


def _rudder_as_input(sc):
    """The same ship with the rudder command an input (a constant command, which the importer sets)."""
    forces = tuple(f.with_command(ConstantCommand(0.0)) if f.kind == "rudder" else f for f in sc.forces)
    return sc.replace(forces=forces)


def _forced_harmonic_heading():
    """Paper §3.3's forced heading (pure yaw moment, sails, wind), the heading a 5 deg, 120 s harmonic."""
    sc = shipsym.load_scenario(SCENARIOS / "forced_heading_yaw_moment.yaml")
    dof = 5
    motion = Harmonic(0.0, np.radians(5.0), 120.0, 0.0)
    forcing = replace(sc.forcing, motions={dof: motion})
    return sc.replace(forcing=forcing, simulation=sc.simulation.replace(t_end=200.0, output_every=1))


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    built = {
        "turn": export_fmu(_turn(), out / "turn.fmu"),
        "turn3": export_fmu(_turn(), out / "turn3.fmu", FmuOptions(fmi_version=3)),
        "rudder_input": export_fmu(_rudder_as_input(_zigzag_from_start()), out / "rudder_input.fmu"),
        "forced": export_fmu(_forced_harmonic_heading(), out / "forced.fmu"),
    }
    return built


def _states(out, names, times):
    """The rows of an FMPy result at the given times (the last row of a time an event repeats)."""
    t = out["time"]
    rows = [int(np.flatnonzero(np.abs(t - ti) < 1e-9)[-1]) for ti in times]
    return np.column_stack([out[n][rows] for n in names])


def _run(sc):
    model = shipsym.ShipModel(sc)
    return model, shipsym.simulate(model)


def test_fmpy_validation_finds_nothing(fmus):
    """FMPy validates each description (against the standard's schema, and its own consistency rules)."""
    for path in fmus.values():
        assert validate_fmu(str(path)) == []
    assert fmpy.read_model_description(str(fmus["turn3"])).fmiVersion == "3.0"


def test_description_declares_units_inputs_outputs(fmus):
    md = fmpy.read_model_description(str(fmus["turn"]))
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["rudder.command_angle"].causality == "input"
    assert by_name["rudder.command_angle"].unit == "rad"
    assert by_name["propeller.speed"].causality == "input"
    assert by_name["mmg_hull.Y_v"].causality == "parameter" and by_name["mmg_hull.Y_v"].variability == "tunable"
    assert by_name["u"].causality == "output" and by_name["u"].unit == "m/s"
    assert by_name["propeller_thrust"].unit == "N"
    assert by_name["der(u)"].derivative is by_name["u"]
    units = {u.name: u for u in md.unitDefinitions}
    assert (units["N"].baseUnit.kg, units["N"].baseUnit.m, units["N"].baseUnit.s) == (1, 1, -2)
    assert (units["rad/s"].baseUnit.rad, units["rad/s"].baseUnit.s) == (1, -1)
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert md.modelExchange.providesDirectionalDerivative
    forced = {v.name: v for v in fmpy.read_model_description(str(fmus["forced"])).modelVariables}
    assert {n for n, v in forced.items() if n.startswith("forcing.psi.")} == {
        "forcing.psi.value", "forcing.psi.rate", "forcing.psi.acceleration"}
    assert forced["forcing.psi.value"].causality == "input"
    assert forced["mu_psi"].causality == "output" and forced["mu_psi"].unit == "N*m"


@pytest.mark.parametrize("fmu", ["turn", "turn3"])
def test_co_simulation_equals_shipsym_run_with_the_same_step(fmus, fmu):
    """The 35 deg turn, FMI 2.0 and 3.0: the FMU's RK4 in doStep is `shipsym run`'s RK4, state for state (1e-10
    relative)."""
    model, res = _run(co_simulation_scenario(_turn()))
    out = fmpy.simulate_fmu(str(fmus[fmu]), fmi_type="CoSimulation", stop_time=1000.0, output_interval=0.5,
                            output=list(model.state_names) + ["propeller_thrust", "rudder_delta_command"])
    S = _states(out, model.state_names, res.t)
    scale = np.abs(res.states).max(axis=0) + 1e-12
    assert np.all(np.abs(S - res.states) <= 1e-10 * scale)
    assert out["propeller_thrust"] == pytest.approx(res["propeller_thrust"], rel=1e-10)
    assert np.unwrap(res["psi"])[-1] > np.radians(180)  # a real turn was compared


@pytest.mark.parametrize("fmu", ["turn", "turn3"])
def test_model_exchange_with_cvode_matches_shipsym_run(fmus, fmu):
    """The same turn integrated by FMPy's CVode through the Model Exchange interface, FMI 2.0 and 3.0
    (derivatives from the compiled right-hand side, the step command's kinks as time events) against
    shipsym's DOPRI5 run."""
    sc = _turn()
    model, res = _run(sc)
    out = fmpy.simulate_fmu(str(fmus[fmu]), fmi_type="ModelExchange", solver="CVode", stop_time=1000.0,
                            output_interval=0.5, relative_tolerance=1e-10, output=list(model.state_names))
    S = _states(out, model.state_names, res.t)
    err = np.abs(S - res.states)
    for block in model.states.values():  # 1e-6 of each block's scale: positions, attitude, velocities, …
        k = block.indices
        scale = max(np.abs(res.states[:, k]).max(), 1e-3)
        assert err[:, k].max() <= 1e-6 * scale, (block.name, err[:, k].max() / scale)


def test_zigzag_with_the_rudder_command_from_an_input_table(fmus):
    """shipsym's own zig-zag (its switching logic inside the model) against the FMU whose rudder command is an
    input fed from that run's commanded angle: the same motion."""
    sc = co_simulation_scenario(_zigzag_from_start())
    model, res = _run(sc)
    assert np.ptp(res["rudder_delta_command"]) > np.radians(19)  # it reversed
    table = np.array(list(zip(res.t, res["rudder_delta_command"])),
                     dtype=[("time", float), ("rudder.command_angle", float)])
    out = fmpy.simulate_fmu(str(fmus["rudder_input"]), fmi_type="CoSimulation", stop_time=300.0,
                            output_interval=sc.simulation.dt, input=table, output=list(model.state_names[:13]))
    S = _states(out, model.state_names[:13], res.t)
    scale = np.abs(res.states[:, :13]).max(axis=0)
    assert np.all(np.abs(S - res.states[:, :13]) <= 1e-9 * scale + 1e-12)


def test_forced_heading_given_as_an_input_gives_shipsym_runs_yaw_moment(fmus, tmp_path):
    """The forced heading's value, rate and acceleration set as inputs at each communication point, the outputs
    read there (mu feeds through from the prescribed acceleration): the forcing yaw moment mu equals `shipsym
    run`'s, which prescribes the same harmonic inside the model."""
    sc = _forced_harmonic_heading()
    model, res = _run(sc)
    messages: list = []
    md, fmu = _slave(fmus["forced"], tmp_path, messages)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    inputs = [vr["forcing.psi.value"], vr["forcing.psi.rate"], vr["forcing.psi.acceleration"]]
    w, a, h = 2 * np.pi / 120.0, np.radians(5.0), sc.simulation.dt
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    mu, psi = [], []
    for k, t in enumerate(res.t):
        fmu.setReal(inputs, [a * np.sin(w * t), a * w * np.cos(w * t), -a * w**2 * np.sin(w * t)])
        mu_k, psi_k = fmu.getReal([vr["mu_psi"], vr["psi"]])
        mu.append(mu_k)
        psi.append(psi_k)
        if k < len(res.t) - 1:
            fmu.doStep(t, h)
    fmu.freeInstance()
    ref = res["mu_psi"]
    assert np.ptp(ref) > 1e8  # a real yaw moment, N m
    # between communication points the motion is the second-order hold of what was given: its error (the jerk
    # times the 0.1 s step) leaves the yaw moment within 1e-4 of the prescription inside the model
    assert np.abs(np.array(mu) - ref).max() <= 1e-4 * np.abs(ref).max()
    assert np.abs(np.array(psi) - res["psi"]).max() < 1e-12  # the heading given is the heading the ship has
    # the paper's case, heading held at 0 deg: the hold is exact, so is the yaw moment
    constant = shipsym.load_scenario(SCENARIOS / "forced_heading_yaw_moment.yaml")
    model, res = _run(constant.replace(simulation=constant.simulation.replace(t_end=100.0, output_every=1)))
    md, fmu = _slave(fmus["forced"], tmp_path / "constant", messages)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    mu = []
    for k, t in enumerate(res.t):
        fmu.setReal(inputs, [0.0, 0.0, 0.0])
        mu.append(fmu.getReal([vr["mu_psi"]])[0])
        if k < len(res.t) - 1:
            fmu.doStep(t, h)
    fmu.freeInstance()
    assert np.ptp(res["mu_psi"]) > 1e7
    assert np.abs(np.array(mu) - res["mu_psi"]).max() <= 1e-10 * np.abs(res["mu_psi"]).max()


def _callbacks(messages: list):
    from fmpy.logging import addLoggerProxy

    def log(env, name, status, category, message):
        messages.append((status, message.decode()))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(ctypes.CDLL(None).calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(ctypes.CDLL(None).free)
    addLoggerProxy(ctypes.byref(callbacks))
    return callbacks


def _slave(path, tmp_path, messages, cls=FMU2Slave):
    md = fmpy.read_model_description(str(path))
    unzipped = fmpy.extract(str(path), str(tmp_path / "x"))
    ident = (md.coSimulation if cls is FMU2Slave else md.modelExchange).modelIdentifier
    fmu = cls(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=ident, instanceName="ship")
    callbacks = _callbacks(messages)
    fmu.instantiate(callbacks=callbacks)
    fmu._keep = callbacks  # the callbacks live as long as the instance
    return md, fmu


def test_fmu_state_rolls_back_and_serialises(fmus, tmp_path):
    messages: list = []
    md, fmu = _slave(fmus["turn"], tmp_path, messages)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    for k in range(100):
        fmu.doStep(k * 0.5, 0.5)
    saved = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(saved)
    fmu.doStep(50.0, 5.0)
    first = fmu.getReal([vr["psi"], vr["x"]])
    fmu.setFMUstate(saved)
    fmu.doStep(50.0, 5.0)
    assert fmu.getReal([vr["psi"], vr["x"]]) == first
    fmu.setFMUstate(fmu.deSerializeFMUstate(blob))
    fmu.doStep(50.0, 5.0)
    assert fmu.getReal([vr["psi"], vr["x"]]) == first
    assert first[0] > 0.1  # turning
    fmu.freeFMUstate(saved)
    fmu.terminate()
    fmu.freeInstance()


def test_calls_out_of_order_return_errors_with_a_logged_message(fmus, tmp_path):
    messages: list = []
    md, fmu = _slave(fmus["turn"], tmp_path, messages)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(0.0, 0.5)  # before initialisation
    assert any("fmi2DoStep may not be called in instantiated" in m for _, m in messages)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    with pytest.raises(Exception):
        fmu.doStep(0.0, 0.25)  # not a whole number of 0.1 s steps
    assert any("not a whole number of internal steps" in m for _, m in messages)
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 0.5)
    with pytest.raises(Exception):
        fmu.doStep(2.0, 0.5)  # not where the FMU is
    assert any("the FMU is at t = 0.5" in m for _, m in messages)
    with pytest.raises(Exception):
        fmu.doStep(0.5, 0.5)  # after an error, only a reset, an earlier FMU state or the end
    assert any("fmi2DoStep may not be called in error state" in m for _, m in messages)
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    with pytest.raises(Exception):
        fmu.setReal([vr["x"]], [10.0])  # a state after initialisation
    assert any("state x can be set before initialisation ends only" in m for _, m in messages)
    with pytest.raises(Exception):
        fmu.setReal([vr["mmg_hull.Y_v"]], [float("nan")])
    assert any("not a finite number" in m for _, m in messages)
    fmu.freeInstance()


def test_fmi3_calls_out_of_order_are_errors_with_a_logged_message(fmus, tmp_path):
    from fmpy.fmi3 import FMU3Slave

    md = fmpy.read_model_description(str(fmus["turn3"]))
    messages: list = []
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(fmus["turn3"]), str(tmp_path / "x")),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ship")
    fmu.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()))
    with pytest.raises(Exception):
        fmu.doStep(0.0, 0.5)
    assert any("fmi3DoStep may not be called in instantiated" in m for m in messages)
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 0.5)
    with pytest.raises(Exception):
        fmu.doStep(0.5, 0.05)
    assert any("not a whole number of internal steps" in m for m in messages)
    fmu.freeInstance()


def test_directional_derivative_is_the_exact_jacobian(fmus, tmp_path):
    """Model Exchange's getDirectionalDerivative against central differences of getDerivatives."""
    messages: list = []
    md, fmu = _slave(fmus["turn"], tmp_path, messages, cls=FMU2Model)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    states = [v for v in md.modelVariables if v.derivative is not None]
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    fmu.setTime(30.0)
    x = np.zeros(len(states))
    fmu.getContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(states))
    x[7] += 0.3  # some sway v, so that the hull forces are not at their symmetric point
    x[12] += 0.002
    fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(x))
    unknowns = [v.valueReference for v in states]
    for name, h in (("v", 1e-4), ("r", 1e-6), ("propeller.speed", 1e-4)):
        exact = np.array(fmu.getDirectionalDerivative(unknowns, [vr[name]], [1.0]))

        speed = fmu.getReal([vr["propeller.speed"]])[0]

        def rates(delta):
            if name == "propeller.speed":
                fmu.setReal([vr[name]], [speed + delta])
            else:
                xx = x.copy()
                xx[[v.derivative.name for v in states].index(name)] += delta
                fmu.setContinuousStates(xx.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(xx))
            out = np.zeros(len(states))
            fmu.getDerivatives(out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(out))
            return out

        fd = (rates(h) - rates(-h)) / (2 * h)
        rates(0.0)
        assert np.abs(exact - fd).max() <= 1e-5 * np.abs(exact).max(), name
        assert np.abs(exact).max() > 0
    fmu.freeInstance()


def test_model_exchange_refuses_switching_logic(tmp_path):
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_zigzag_10_stbd.yaml")
    with pytest.raises(ExportError, match="Model Exchange cannot express.*--interface cs"):
        export_fmu(sc, tmp_path / "zz.fmu", FmuOptions(2, True, True))
    assert not (tmp_path / "zz.fmu").exists()
    path = export_fmu(sc, tmp_path / "zz.fmu", FmuOptions(2, True, False))
    assert validate_fmu(str(path)) == []


def test_cross_check_artefacts_pass_the_fmi_cross_check_rules(fmus, tmp_path):
    """The cross-check folders validate (fmpy's checker of the rules' repository), and FMPy's result from the
    `_in.csv` inputs and `_ref.opt` experiment lies in the rules' band around `_ref.csv`, for both interfaces;
    a track moved by 30 % of its range is rejected by the same check (its band is 10 % of the range)."""
    from fmpy.cross_check import validate_result
    from fmpy.cross_check.validate_vendor_repo import read_csv, validate_test_fmu
    from fmpy.util import read_ref_opt_file

    from shipsym.fmi.crosscheck import write_cross_check

    written = write_cross_check(_turn(), fmus["turn"], tmp_path)
    folders = sorted({p.parent for p in written})
    assert [f.parts[-5] for f in folders] == ["cs", "me"]
    for folder in folders:
        assert validate_test_fmu(str(folder)) == []
        name = folder.name
        ref = read_csv(folder / f"{name}_ref.csv")
        opts = read_ref_opt_file(folder / f"{name}_ref.opt")
        kind = "CoSimulation" if folder.parts[-5] == "cs" else "ModelExchange"
        res = fmpy.simulate_fmu(str(folder / f"{name}.fmu"), fmi_type=kind, start_time=opts["StartTime"],
                                stop_time=opts["StopTime"], output_interval=opts["StepSize"],
                                input=read_csv(folder / f"{name}_in.csv"), output=list(ref.dtype.names[1:]))
        assert validate_result(res, ref, opts["StartTime"], opts["StopTime"]) is None
        bad = res.copy()
        bad["x"] += 0.3 * np.ptp(ref["x"])
        assert "outside epsilon band" in validate_result(bad, ref, opts["StartTime"], opts["StopTime"])


@pytest.mark.parametrize("fmu", ["turn", "turn3"])
@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
def test_the_heading_output_is_continuous_as_in_shipsym_run(fmus, fmu, interface):
    """The FMU's `psi` wrapped to +-pi while `shipsym run` gives the heading of a turn continuous: now both give
    2 pi more after a full turn, and `psi_wrapped` the angle in (-pi, pi]; in Co-Simulation even across one
    doStep of 1000 s (the turns are followed at every internal step)."""
    model, res = _run(co_simulation_scenario(_turn()))
    options = {"relative_tolerance": 1e-10, "solver": "CVode"} if interface == "ModelExchange" else {}
    out = fmpy.simulate_fmu(str(fmus[fmu]), fmi_type=interface, stop_time=1000.0, output_interval=0.5,
                            output=["psi", "psi_wrapped", "phi"], **options)
    rows = _states(out, ["psi", "psi_wrapped", "phi"], res.t)
    assert res["psi"][-1] > 2 * np.pi
    tolerance = 1e-9 if interface == "CoSimulation" else 1e-5
    np.testing.assert_allclose(rows[:, 0], res["psi"], rtol=0, atol=tolerance)
    np.testing.assert_allclose(rows[:, 1], res["psi_wrapped"], rtol=0, atol=tolerance)
    assert np.all((rows[:, 1] > -np.pi) & (rows[:, 1] <= np.pi))
    if interface == "CoSimulation":
        # the rudder angle the FMU reports is the angle the forces use: it differed from shipsym run's by 0.00175
        # rad and passed the 35 deg limit (35.1 deg) while it was an integrated copy of it
        out = fmpy.simulate_fmu(str(fmus[fmu]), fmi_type=interface, stop_time=1000.0, output_interval=0.5,
                                output=["rudder_delta"])
        delta = _states(out, ["rudder_delta"], res.t)[:, 0]
        np.testing.assert_allclose(delta, res["rudder_delta"], rtol=0, atol=1e-12)
        assert np.degrees(delta.max()) <= 35.0 + 1e-9
        one_step = fmpy.simulate_fmu(str(fmus[fmu]), fmi_type=interface, stop_time=1000.0, output_interval=1000.0,
                                     output=["psi"])
        assert one_step["psi"][-1] == pytest.approx(res["psi"][-1], abs=1e-9)


def _ideal_rudder(command, initial_deg: float):
    """The 35 deg turn's ship with its ideal rudder (servo 0) at `initial_deg` and another command, to 500 s."""
    sc = _turn(500.0)
    forces = tuple(f.with_command(command).replace(initial_angle=np.radians(initial_deg)) if f.kind == "rudder"
                   else f for f in sc.forces)
    return sc.replace(forces=forces)


@pytest.mark.parametrize("version", [2, 3])
def test_an_ideal_rudder_follows_a_command_input_at_its_rate_limit_as_shipsym_run(tmp_path, version):
    """With the ideal actuator (servo time constant 0) a command input going +20 -> -20 deg at 300 s moved the
    angle of attack from +11.2 to -28.1 deg within 1 s (the rate limit is 2.34 deg/s) and `rudder_delta` read 0:
    the closed form ignored the input's history. Now the FMU restarts it from the angle the rudder has when the
    input changes: the same run as shipsym's step command +20 -> -20 deg at 300 s, state for state."""
    from shipsym.forces.rudder import StepCommand

    run = co_simulation_scenario(_ideal_rudder(StepCommand(np.radians(-20.0), 300.0, np.radians(20.0)), 20.0))
    model, res = _run(run)
    fmu = export_fmu(_ideal_rudder(ConstantCommand(np.radians(20.0)), 20.0), tmp_path / "ideal.fmu",
                     FmuOptions(fmi_version=version))
    table = np.array([(0.0, np.radians(20.0)), (300.0 - 1e-9, np.radians(20.0)), (300.0, np.radians(-20.0)),
                      (500.0, np.radians(-20.0))], dtype=[("time", float), ("rudder.command_angle", float)])
    names = list(model.state_names) + ["rudder_delta", "rudder_angle_of_attack", "rudder_delta_command"]
    assert "rudder_delta" not in model.state_names  # the ideal actuator's angle is a closed form, not a state
    out = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=500.0, output_interval=0.5, input=table,
                            output=names)
    S = _states(out, model.state_names, res.t)
    scale = np.abs(res.states).max(axis=0) + 1e-12
    assert np.all(np.abs(S - res.states) <= 1e-9 * scale)
    delta = np.degrees(_states(out, ["rudder_delta"], res.t)[:, 0])
    assert np.max(np.abs(np.diff(delta))) <= 2.34 * 0.5 * (1 + 1e-6)  # deg per 0.5 s output: the rate limit
    k = int(np.flatnonzero(np.abs(res.t - 310.0) < 1e-9)[0])
    assert delta[k] == pytest.approx(20.0 - 2.34 * 10.0, abs=0.1)  # half way through the reversal
    alpha = np.degrees(_states(out, ["rudder_angle_of_attack"], res.t)[:, 0])
    assert np.max(np.abs(np.diff(alpha))) < 2.0  # no jump of the angle of attack


def test_an_ideal_rudder_follows_a_command_input_in_model_exchange_too(tmp_path):
    """The same reversal through Model Exchange (FMPy's CVode; the input's change a time event) against
    shipsym's DOPRI5 run of the step command."""
    from shipsym.forces.rudder import StepCommand

    run = _ideal_rudder(StepCommand(np.radians(-20.0), 300.0, np.radians(20.0)), 20.0)
    model, res = _run(run)
    fmu = export_fmu(_ideal_rudder(ConstantCommand(np.radians(20.0)), 20.0), tmp_path / "ideal_me.fmu")
    table = np.array([(0.0, np.radians(20.0)), (300.0, np.radians(20.0)), (300.0, np.radians(-20.0)),
                      (500.0, np.radians(-20.0))], dtype=[("time", float), ("rudder.command_angle", float)])
    out = fmpy.simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="CVode", stop_time=500.0, output_interval=0.5,
                            relative_tolerance=1e-10, input=table, output=list(model.state_names) + ["rudder_delta"])
    S = _states(out, model.state_names, res.t)
    err = np.abs(S - res.states)
    for block in model.states.values():
        k = block.indices
        scale = max(np.abs(res.states[:, k]).max(), 1e-3)
        assert err[:, k].max() <= 1e-6 * scale, (block.name, err[:, k].max() / scale)
    delta = np.degrees(_states(out, ["rudder_delta"], res.t)[:, 0])
    np.testing.assert_allclose(delta, np.degrees(res["rudder_delta"]), rtol=0, atol=1e-6)


def _initialised(fmus, tmp_path, name, cls=FMU2Slave):
    messages: list = []
    md, fmu = _slave(fmus[name], tmp_path / name, messages, cls)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return fmu, vr, messages


@pytest.mark.parametrize("case, message", [
    ("rudder area -112.5 m^2", "rudder.area = -112.5: expected a positive value (SI)"),
    ("mass 0", "vessel.mass = 0: expected a positive value (SI)"),
    ("a NaN start time", "fmi2SetupExperiment: time nan s: not a finite number"),
    ("a NaN state in initialisation", "state u: not a finite number"),
    ("a NaN communication point", "doStep from t = nan s by 0.5 s: not finite numbers"),
    ("a solver step of 1e-12 s", "more than the 1000000 one doStep takes"),
    ("one doStep of 1e7 s", "a communication step of 10000000 s is 1e+08 internal steps"),
])
def test_the_fmu_refuses_what_shipsym_run_refuses_and_never_hangs(fmus, tmp_path, case, message):
    """Each returned OK and computed on, or gave no answer in 25 s; now fmi2Error with a logged message, at
    once."""
    import time

    fmu, vr, messages = _initialised(fmus, tmp_path, "turn")
    start = time.monotonic()
    with pytest.raises(Exception, match="status 3"):
        if case == "a NaN start time":
            fmu.setupExperiment(startTime=float("nan"))
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        if case.startswith("rudder area"):
            fmu.setReal([vr["rudder.area"]], [-112.5])
        if case == "mass 0":
            fmu.setReal([vr["vessel.mass"]], [0.0])
        if case == "a NaN state in initialisation":
            fmu.setReal([vr["u"]], [float("nan")])
        if case == "a solver step of 1e-12 s":
            fmu.setReal([vr["solver.step"]], [1e-12])
        fmu.exitInitializationMode()
        fmu.doStep(float("nan") if case == "a NaN communication point" else 0.0,
                   1e7 if case == "one doStep of 1e7 s" else 0.5)
    assert time.monotonic() - start < 5
    assert any(message in m for _, m in messages), messages
    fmu.freeInstance()


def test_model_exchange_refuses_a_nan_time(fmus, tmp_path):
    fmu, vr, messages = _initialised(fmus, tmp_path, "turn", FMU2Model)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    with pytest.raises(Exception, match="status 3"):
        fmu.setTime(float("nan"))
    assert any("fmi2SetTime: time nan s: not a finite number" in m for _, m in messages)
    fmu.freeInstance()


def test_fmi3_refuses_a_negative_rudder_area_and_a_nan_start(fmus, tmp_path):
    from fmpy.fmi3 import FMU3Slave

    md = fmpy.read_model_description(str(fmus["turn3"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    for case in ("area", "start"):
        messages: list = []
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(fmus["turn3"]), str(tmp_path / case)),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ship")
        fmu.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()))
        with pytest.raises(Exception):
            fmu.enterInitializationMode(startTime=float("nan") if case == "start" else 0.0)
            fmu.setFloat64([vr["rudder.area"]], [-112.5])
        expected = ("rudder.area = -112.5: expected a positive value" if case == "area" else
                    "fmi3EnterInitializationMode: time nan s: not a finite number")
        assert any(expected in m for m in messages), messages
        fmu.freeInstance()
