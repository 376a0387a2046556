"""The ship FMU in the Open Simulation Platform (libcosim, through libcosimpy) with a second FMU, a heading
autopilot built here with PythonFMU: the closed loop holds the heading as shipsym's own PID autopilot does."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("libcosimpy")
pytest.importorskip("pythonfmu")
fmpy = pytest.importorskip("fmpy")

from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

import shipsym  # noqa: E402
from shipsym.fmi.export import co_simulation_scenario, export_fmu  # noqa: E402
from shipsym.forces.rudder import AutopilotCommand, ConstantCommand  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
HEADING, KP, KI, KD = np.radians(20.0), 1.5, 0.002, 30.0  # rad, -, 1/s, s: a 20 deg course change
STEP = 0.1  # s, the communication step (the scenario's RK4 step)


def _with_command(sc, command):
    return sc.replace(forces=tuple(f.with_command(command) if f.kind == "rudder" else f for f in sc.forces))


@pytest.fixture(scope="module")
def scenario():
    sc = shipsym.load_scenario(ROOT / "scenarios" / "kvlcc2_zigzag_10_stbd.yaml")
    sc = sc.replace(simulation=sc.simulation.replace(t_end=300.0, output_every=1))
    return _with_command(sc, AutopilotCommand(HEADING, KP, KI, KD))


def test_libcosim_closed_loop_equals_shipsyms_autopilot(scenario, tmp_path):
    log_output_level(CosimLogLevel.WARNING)
    ship_fmu = export_fmu(_with_command(scenario, ConstantCommand(0.0)), tmp_path / "ship.fmu")
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(ROOT / "tests/data/fmi/autopilot.py"),
                    "-d", str(tmp_path)], check=True, capture_output=True)
    pilot_fmu = tmp_path / "Autopilot.fmu"
    ship_vr = {v.name: v.valueReference for v in fmpy.read_model_description(str(ship_fmu)).modelVariables}
    pilot_vr = {v.name: v.valueReference for v in fmpy.read_model_description(str(pilot_fmu)).modelVariables}

    execution = CosimExecution.from_step_size(step_size=int(round(STEP * 1e9)))  # ns
    ship = execution.add_local_slave(CosimLocalSlave(fmu_path=str(ship_fmu), instance_name="ship"))
    pilot = execution.add_local_slave(CosimLocalSlave(fmu_path=str(pilot_fmu), instance_name="autopilot"))
    for name, value in (("heading", HEADING), ("kp", KP), ("ki", KI), ("kd", KD)):
        execution.real_initial_value(pilot, pilot_vr[name], value)
    execution.connect_real_variables(ship, ship_vr["psi"], pilot, pilot_vr["psi"])
    execution.connect_real_variables(ship, ship_vr["r"], pilot, pilot_vr["r"])
    execution.connect_real_variables(pilot, pilot_vr["command"], ship, ship_vr["rudder.command_angle"])
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    observer.start_time_series(ship, ship_vr["psi"], CosimVariableType.REAL)
    assert execution.simulate_until(int(300e9))
    times, _, psi = observer.time_series_real_samples(ship, ship_vr["psi"], from_step=0, sample_count=3001)
    t, psi = np.array(times) / 1e9, np.array(psi)
    assert t[-1] == pytest.approx(299.9)

    res = shipsym.simulate(shipsym.ShipModel(co_simulation_scenario(scenario)))
    ref = np.interp(t, res.t, res["psi"])
    assert np.degrees(ref.max()) > 22  # the course change overshoots: a real closed loop was compared
    # the sampled autopilot sees the heading one communication step late: 0.1 s of delay in a loop whose
    # period is minutes leaves the headings within 0.05 deg of each other
    assert np.degrees(np.abs(psi - ref).max()) < 0.05
    assert np.degrees(abs(psi[-1] - ref[-1])) < 0.02
