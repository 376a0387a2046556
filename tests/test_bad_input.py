"""Bad input: every case ends in one line naming the YAML path or the option, exit status 2, no traceback,
and no output file (nor a temporary one) left behind."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from shipsym.cli import main
from shipsym.scenario.edit import edit_mapping
from shipsym.scenario.yamlfile import read_yaml

from .conftest import DATA, SCENARIOS, study_file


def _absolute(data: dict) -> dict:
    """File references of a committed scenario made absolute, so that an edited copy runs from elsewhere."""
    vessel = data.get("vessel", {})
    if isinstance(vessel, dict) and "file" in vessel:
        vessel["file"] = str(SCENARIOS / vessel["file"])
    for f in data.get("forces", []):
        if isinstance(f, dict) and "database" in f:
            f["database"] = str(SCENARIOS / f["database"])
    return data


def scenario(tmp: Path, name: str, set: dict | None = None, add: dict | None = None, remove=(), to="bad.yaml") -> str:
    """A committed scenario, its parsed mapping edited, written to tmp."""
    data = _absolute(read_yaml((SCENARIOS / name).read_text()))
    data = edit_mapping(data, set or {}, remove=remove)
    data = edit_mapping(data, add or {}, add=True)
    path = tmp / to
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return str(path)


def ocp_file(tmp: Path, set: dict | None = None, text_extra: str = "") -> str:
    data = read_yaml((SCENARIOS / "ocp_heading_wind.yaml").read_text())
    data["ship"] = str(SCENARIOS / data["ship"])
    data["compare"] = [str(SCENARIOS / c) for c in data["compare"]]
    data = edit_mapping(data, set or {}, add=True)
    path = tmp / "ocp.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False) + text_extra)
    return str(path)


def polar_file(tmp: Path, polar: dict, ship_add: dict | None = None) -> str:
    return str(study_file(tmp, "kvlcc2_sails_polar.yaml", replace={"polar": polar}, ship_add=ship_add, to="polar.yaml"))


def captive_file(tmp: Path, carriage: dict | None = None, tests: list | None = None) -> str:
    return str(study_file(tmp, "kvlcc2_captive.yaml", update={"carriage": carriage or {}},
                          replace=None if tests is None else {"tests": tests}, to="captive.yaml"))


def run(tmp, name, set=None, add=None, remove=(), extra=()):
    return ["run", scenario(tmp, name, set, add, remove), "-o", str(tmp / "out.nc"), *extra]


TOW, TURN, WAVES = "towed_box.yaml", "kvlcc2_turning_35_stbd.yaml", "forced_heading_waves_free.yaml"

CASES = {
    # silent wrong answers before: NaN, inf, absurd magnitudes
    "rudder angle nan": (
        lambda t: run(t, TURN, {"forces.rudder.command": {"type": "step", "angle": "nan deg", "time": "10 s"}}),
        "forces[5].command.angle: expected a finite value",
    ),
    "mass nan": (lambda t: run(t, TOW, {"vessel.mass": "nan t"}), "vessel.mass: expected a finite value"),
    "mass inf": (lambda t: run(t, TOW, {"vessel.mass": "inf t"}), "vessel.mass: expected a finite value"),
    "mass 1e308 t": (
        lambda t: run(t, TOW, {"vessel.mass": "1e308 t"}),
        "vessel.mass: expected a finite value; got '1e308 t'",
    ),
    "dt nan": (lambda t: run(t, TOW, {"simulation.dt": "nan s"}), "simulation.dt: expected a finite value"),
    "t_end inf": (lambda t: run(t, TOW, {"simulation.t_end": "inf s"}), "simulation.t_end: expected a finite value"),
    "water density nan": (
        lambda t: run(t, TOW, add={"environment": {"water_density": "nan kg/m^3"}}),
        "environment.water_density: expected a finite value",
    ),
    "gravity inf": (
        lambda t: run(t, TOW, add={"environment": {"gravity": "inf m/s^2"}}),
        "environment.gravity: expected a finite value",
    ),
    "mass 1e20 kg (out of range)": (
        lambda t: run(t, TOW, {"vessel.mass": "1e20 kg"}),
        "vessel.mass: '1e20 kg' is out of range",
    ),
    "misspelt alternative key": (
        lambda t: run(
            t,
            TOW,
            add={"vessel.radii_of_gyraton": {"kxx": "3.5 m", "kyy": "6 m", "kzz": "6.5 m"}},
            remove=("vessel.radii_of_gyration",),
        ),
        "vessel.radii_of_gyraton: unknown key; did you mean 'radii_of_gyration'?",
    ),
    "rtol nan": (lambda t: run(t, TOW, add={"simulation.rtol": "nan"}), "simulation.rtol: expected a number"),
    # non-physical values
    "negative rudder area": (
        lambda t: run(t, TURN, add={"forces.rudder.area": "-112 m^2"}),
        "forces[5].area: expected a positive value",
    ),
    "zero rudder span": (
        lambda t: run(t, TURN, add={"forces.rudder.span": "0 m"}),
        "forces[5].span: expected a positive value",
    ),
    "rudder limit beyond 90 deg": (
        lambda t: run(t, TURN, add={"forces.rudder.max_angle": "100 deg"}),
        "forces[5].max_angle: expected a value in",
    ),
    "rudder t_R > 1": (lambda t: run(t, TURN, add={"forces.rudder.t_R": 1.5}), "forces[5].t_R: expected a value in"),
    "negative servo time": (
        lambda t: run(t, TURN, add={"forces.rudder.servo_time_constant": "-1 s"}),
        "forces[5].servo_time_constant: expected a value >= 0",
    ),
    "zero propeller diameter": (
        lambda t: run(t, TURN, add={"forces.propeller.diameter": "0 m"}),
        "forces[4].diameter: expected a positive value",
    ),
    "negative thrust deduction": (
        lambda t: run(t, TURN, add={"forces.propeller.thrust_deduction": -0.1}),
        "forces[4].thrust_deduction: expected a value in",
    ),
    "astern propeller speed": (
        lambda t: run(t, TURN, {"forces.propeller.speed": "-99 rpm"}),
        "forces[4].speed: expected a value >= 0",
    ),
    "propeller speed in Hz (would be rad/s)": (
        lambda t: run(t, TURN, {"forces.propeller.speed": "10.4 Hz"}),
        "forces[4].speed: expected an angular speed with an angle unit",
    ),
    "B-series pitch ratio outside its domain": (
        lambda t: run(t, TURN, add={"forces.propeller.kt_model": "wageningen", "forces.propeller.pitch_ratio": 2.0}),
        "forces[4].pitch_ratio: expected a value in [0.5, 1.4]",
    ),
    "negative wave height": (
        lambda t: run(t, WAVES, {"environment.waves.height": "-2 m"}),
        "environment.waves.height: expected a positive value",
    ),
    "zero wave period": (
        lambda t: run(t, WAVES, {"environment.waves.period": "0 s"}),
        "environment.waves.period: expected a positive value",
    ),
    "negative significant height": (
        lambda t: run(
            t, WAVES, {"environment.waves": {"type": "irregular", "hs": "-1 m", "tp": "10 s", "direction": "0 deg"}}
        ),
        "environment.waves.hs: expected a positive value",
    ),
    "negative radius of gyration": (
        lambda t: run(t, TOW, {"vessel.radii_of_gyration.kxx": "-3.5 m"}),
        "vessel.radii_of_gyration.kxx: expected a positive value",
    ),
    "zero radius of gyration": (
        lambda t: run(t, TOW, {"vessel.radii_of_gyration.kzz": "0 m"}),
        "vessel.radii_of_gyration.kzz: expected a positive value",
    ),
    "negative damping": (
        lambda t: run(t, TOW, {"forces.damping.diagonal.roll": "-1.5e6 N*m*s"}),
        "forces[2].diagonal.roll: expected a value >= 0",
    ),
    "absurd damping": (
        lambda t: run(t, TOW, {"forces.damping.diagonal.heave": "1e300 N*s/m"}),
        "forces[2].diagonal.heave: '1e300 N*s/m' is out of range",
    ),
    "negative quadratic damping": (
        lambda t: run(t, TOW, {"forces.drag.diagonal.surge": "-5e3 N*s^2/m^2"}),
        "forces[3].diagonal.surge: expected a value >= 0",
    ),
    "negative critical fraction": (
        lambda t: run(t, TURN, add={"forces.linear_damping.critical_fraction": {"roll": -0.05}}),
        "forces[2].critical_fraction.roll: expected a value >= 0",
    ),
    "zero waterplane area": (
        lambda t: run(t, TOW, {"forces.hydrostatics.waterplane_area": "0 m^2"}),
        "forces[1].waterplane_area: expected a positive value",
    ),
    "infinite GM": (
        lambda t: run(t, TOW, {"forces.hydrostatics.gm_transverse": "inf m"}),
        "forces[1].gm_transverse: expected a finite value",
    ),
    "negative R_0": (
        lambda t: run(t, TURN, add={"forces.mmg_hull.R_0": -0.02}),
        "forces[3].R_0: expected a value >= 0",
    ),
    "negative wind speed": (
        lambda t: run(t, "forced_heading_free.yaml", {"forces.wind.speed": "-10 m/s"}),
        "forces[7].speed: expected a value >= 0",
    ),
    "zero sail area": (
        lambda t: run(
            t,
            "forced_heading_free.yaml",
            add={"forces.sails.sails": [{"area": "0 m^2", "x": "0 m", "y": "0 m", "z": "-40 m"}]},
        ),
        "forces[8].sails[0].area: expected a positive value",
    ),
    "zero air density": (
        lambda t: run(t, "forced_heading_free.yaml", add={"forces.sails.air_density": "0 kg/m^3"}),
        "forces[8].air_density: expected a positive value",
    ),
    "Holtrop-Mennen midship coefficient > 1": (
        lambda t: run(t, "forced_heading_free.yaml", add={"forces.holtrop_mennen.midship_coefficient": 1.5}),
        "forces[4].midship_coefficient: expected a value in",
    ),
    "zero harmonic period": (
        lambda t: run(t, TOW, {"forcing.dofs.y": {"motion": "harmonic", "amplitude": "2 m", "period": "0 s"}}),
        "forcing.dofs.y.period: expected a positive value",
    ),
    "negative smooth-step duration": (
        lambda t: run(t, TOW, {"forcing.dofs.y": {"motion": "smooth_step", "to": "2 m", "duration": "-1 s"}}),
        "forcing.dofs.y.duration: expected a positive value",
    ),
    "zero output step": (
        lambda t: run(t, TOW, {"simulation.output_step": "0 s"}),
        "simulation.output_step: expected a positive",
    ),
    "zero vessel scale": (
        lambda t: run(t, "oblique_towing_bare_hull.yaml", {"vessel.scale": 0}),
        "vessel.scale: expected a positive number",
    ),
    "unknown solver": (
        lambda t: run(t, TOW, add={"simulation.solver": "euler"}),
        "simulation.solver: expected one of rk4",
    ),
    # the time grid
    "t_end off the output grid": (
        lambda t: run(t, TOW, {"simulation.t_end": "2.06 s"}),
        "simulation.t_end: 2.06 s is not on the output grid",
    ),
    "--dt not dividing the output step": (
        lambda t: run(t, TOW, extra=("--dt", "0.03")),
        "dt = 0.03 s does not divide the output step 0.1 s",
    ),
    "--t-end off the output grid": (
        lambda t: run(t, TOW, extra=("--t-end", "10.05")),
        "t_end = 10.05 s is not on the output grid",
    ),
    "--t-end inf": (
        lambda t: run(t, TOW, extra=("--t-end", "inf")),
        "argument --t-end: expected a positive, finite time",
    ),
    "--dt 0": (lambda t: run(t, TOW, extra=("--dt", "0")), "argument --dt: expected a positive, finite time"),
    "--dt with a length": (lambda t: run(t, TOW, extra=("--dt", "1 m")), "argument --dt: expected a time"),
    "t_end 1e9 s (memory)": (
        lambda t: run(t, TOW, {"simulation.t_end": "1e9 s"}),
        "give a larger simulation.output_step",
    ),
    "scenario name with a path": (lambda t: run(t, TOW, {"name": "../../x"}), "name: expected letters, digits"),
    # wrong diagnoses before
    "negative quaternion gain": (
        lambda t: run(t, TOW, add={"simulation.quaternion_gain": "-1000 1/s"}),
        "simulation.quaternion_gain: expected a value >= 0",
    ),
    "initial z nan": (lambda t: run(t, TOW, {"initial.z": "nan m"}), "initial.z: expected a finite value"),
    "CSV table with nan": (
        lambda t: (
            t.joinpath("nan.csv").write_text("time,psi\n0,15\n10,nan\n20,15\n30,15\n"),
            run(t, TOW, {"forcing.dofs.psi": {"motion": "table", "file": str(t / "nan.csv"), "value_unit": "deg"}}),
        )[1],
        "forcing.dofs.psi.file: nan.csv: a value that is not a finite number at line 3",
    ),
    "paper's literal Eq. 39 (box)": (
        lambda t: run(t, TOW, {"forcing.extra_force": ["force_x", "force_y", "moment_k", "moment_m"]}),
        "forced DOF(s) psi cannot be achieved; T_tau_mu column 4 (moment_m) acts along the free DOF theta",
    ),
    "paper's literal Eq. 39 (KVLCC2)": (
        lambda t: run(
            t, "oblique_towing.yaml", {"forcing.extra_force": ["force_x", "force_y", "moment_k", "moment_m"]}
        ),
        "forced DOF(s) psi cannot be achieved; T_tau_mu column 4 (moment_m) acts along the free DOF theta",
    ),
    # outputs
    "-o with another suffix": (
        lambda t: ["run", str(SCENARIOS / TOW), "-o", str(t / "o" / "r.png")],
        "-o/--output: expected a .nc file",
    ),
    "--csv equal to -o": (
        lambda t: ["run", str(SCENARIOS / TOW), "-o", str(t / "r.nc"), "--csv", str(t / "r.nc")],
        "--csv: expected a .csv file",
    ),
    "--csv named like the figure": (
        lambda t: ["run", str(SCENARIOS / TOW), "-o", str(t / "r.nc"), "--csv", str(t / "r.png")],
        "--csv: expected a .csv file",
    ),
    "-o in /proc": (lambda t: ["run", str(SCENARIOS / TOW), "-o", "/proc/r.nc"], "-o/--output: cannot write in /proc"),
    "-o an existing folder": (
        lambda t: (t.joinpath("d.nc").mkdir(), ["run", str(SCENARIOS / TOW), "-o", str(t / "d.nc")])[1],
        "-o/--output: ",
    ),
    "-o under a file": (
        lambda t: (t.joinpath("afile").write_text("x"), ["run", str(SCENARIOS / TOW), "-o", str(t / "afile" / "r.nc")])[
            1
        ],
        "is a file, not a folder",
    ),
    "--csv in /proc (no .nc left)": (
        lambda t: ["run", str(SCENARIOS / TOW), "-o", str(t / "r.nc"), "--csv", "/proc/r.csv"],
        "--csv: cannot write in /proc",
    ),
    "plot a NetCDF that is not a result": (
        lambda t: (
            __import__("xarray").Dataset({"a": ("t", np.zeros(3))}).to_netcdf(t / "other.nc"),
            ["plot", str(t / "other.nc")],
        )[1],
        "RESULTS: ",
    ),
    "plot a missing file": (lambda t: ["plot", str(t / "missing.nc")], "RESULTS: no such results file"),
    "plot -o in /proc": (
        lambda t: ["plot", str(DATA / "towed_box_short.nc"), "-o", "/proc/f.png"],
        "-o/--output: cannot write",
    ),
    "codegen -o an existing file": (
        lambda t: (t.joinpath("c").write_text("x"), ["codegen", str(SCENARIOS / TOW), "-o", str(t / "c")])[1],
        "-o/--output: ",
    ),
    "hydrodb convert --ulen negative": (
        lambda t: ["hydrodb", "convert", str(t / "run"), "-o", str(t / "db.nc"), "--ulen", "-1 m"],
        "--ulen: expected a positive value",
    ),
    # files that are not scenarios
    "20000-level nested list": (
        lambda t: (
            t.joinpath("deep.yaml").write_text("a: " + "[" * 20000 + "]" * 20000 + "\n"),
            ["run", str(t / "deep.yaml"), "-o", str(t / "out.nc")],
        )[1],
        "nested",
    ),
    "YAML alias bomb": (
        lambda t: (
            t.joinpath("bomb.yaml").write_text(
                'a: &a ["x","x","x","x","x","x","x","x","x"]\n'
                + "".join(
                    f"{c}: &{c} [*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p}]\n"
                    for p, c in zip("abcdefgh", "bcdefghi")
                )
            ),
            ["run", str(t / "bomb.yaml"), "-o", str(t / "out.nc")],
        )[1],
        "expands to",
    ),
    "binary file": (
        lambda t: (t.joinpath("bin.yaml").write_bytes(bytes(range(256))), ["run", str(t / "bin.yaml")])[1],
        "not a UTF-8 text file",
    ),
    "latin-1 file": (
        lambda t: (t.joinpath("l1.yaml").write_bytes("name: caf\xe9\n".encode("latin-1")), ["run", str(t / "l1.yaml")])[
            1
        ],
        "l1.yaml: not a UTF-8 text file",
    ),
    "missing scenario file": (lambda t: ["run", str(t / "nothing.yaml")], "no such scenario file"),
    # OCP files
    "OCP negative weight": (
        lambda t: ["ocp", ocp_file(t, {"ocp.weights.rudder_rate": -0.1}), "-o", str(t / "o.nc")],
        "ocp.weights.rudder_rate: expected a value >= 0",
    ),
    "OCP zero heading tolerance": (
        lambda t: ["ocp", ocp_file(t, {"ocp.heading_tolerance": "0 deg"}), "-o", str(t / "o.nc")],
        "ocp.heading_tolerance: expected a positive value",
    ),
    "OCP interval not dividing the horizon": (
        lambda t: ["ocp", ocp_file(t, {"ocp.interval": "7 s"}), "-o", str(t / "o.nc")],
        "ocp.horizon: 300 s is not a whole number of intervals",
    ),
    "OCP --horizon 0": (lambda t: ["ocp", ocp_file(t), "--horizon", "0", "-o", str(t / "o.nc")], "argument --horizon"),
    "OCP --horizon -5": (
        lambda t: ["ocp", ocp_file(t), "--horizon", "-5", "-o", str(t / "o.nc")],
        "argument --horizon",
    ),
    "OCP duplicate keys": (
        lambda t: ["ocp", ocp_file(t, text_extra="name: again\n"), "-o", str(t / "o.nc")],
        "name: given twice",
    ),
    "rudder-design --dask unreachable": (
        lambda t: ["rudder-design", ocp_file(t), "--areas", "5", "--dask", "tcp://127.0.0.1:1", "-o", str(t / "f.png")],
        "--dask: cannot reach a Dask scheduler at 'tcp://127.0.0.1:1'",
    ),
    # steady states and stability
    "stability of a forced ship": (
        lambda t: ["stability", str(SCENARIOS / "forced_heading_perfect_rudder.yaml")],
        "a stability analysis needs the free ship: this scenario forces psi",
    ),
    "stability without a rudder": (
        lambda t: ["stability", str(SCENARIOS / "towed_box.yaml")],
        "the course-stability analysis needs a rudder model",
    ),
    "stability --spiral-range 0": (
        lambda t: ["stability", str(SCENARIOS / TURN), "--spiral", "--spiral-range", "0 deg", "-o", str(t / "s.png")],
        "--spiral-range: expected an angle in (0, 35] deg",
    ),
    "stability --hold negative": (
        lambda t: ["stability", str(SCENARIOS / TURN), "--spiral", "--hold", "-5 s", "-o", str(t / "s.png")],
        "--hold: expected a positive time",
    ),
    "equilibrium: a turn in wind": (
        lambda t: ["equilibrium", scenario(t, "forced_heading_free.yaml", {"forces.rudder.command.angle": "10 deg"})],
        "a turn is not a steady state",
    ),
    "equilibrium beyond the rudder's limit": (
        lambda t: [
            "equilibrium",
            scenario(
                t, "forced_heading_free.yaml", add={"forces.rudder.area": "5 m^2", "forces.rudder.max_angle": "10 deg"}
            ),
            "--solve",
            "rudder",
        ],
        "no steady state within the rudder's limits: it would need 16.5°, beyond ±10°",
    ),
    "polar with an empty grid": (
        lambda t: ["polar", polar_file(t, {"tws": [], "twa": ["90 deg"], "rpm": ["99 rpm"]}), "-o", str(t / "p.nc")],
        "polar.tws: empty grid",
    ),
    "polar with a quadratic-K_T propeller": (
        lambda t: [
            "polar",
            polar_file(t, {"tws": ["10 m/s"], "twa": ["90 deg"], "rpm": ["99 rpm"]}, ship_add={}),
            "-o",
            str(t / "p.nc"),
        ],
        "the propeller must be kt_model: wageningen",
    ),
    # captive tests and identification
    "captive: a rig that cannot hold the heading": (
        lambda t: [
            "captive",
            captive_file(t, {"rig": ["force_x", {"side_force_at": "1 m"}, {"side_force_at": "1 m"}]}),
            "-o",
            str(t / "c.nc"),
        ],
        "carriage.rig: forcing at t = 0 s",
    ),
    "captive: r' of zero in a circular motion": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "circular_motion", "yaw_rate": [0.2, 0.0]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "tests[0].yaw_rate[1]: a circular motion needs r' != 0",
    ),
    "captive: rudder beyond its limit": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "static_rudder", "rudder_angle": ["40 deg"]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "beyond the rudder's limit of ±35 deg",
    ),
    "captive: unknown test type": (
        lambda t: ["captive", captive_file(t, tests=[{"type": "oblique_tow"}]), "-o", str(t / "c.nc")],
        "tests[0].type: expected one of static_drift",
    ),
    "captive: PMM without a frequency": (
        lambda t: ["captive", captive_file(t, tests=[{"type": "pure_sway", "amplitude": 0.02}]), "-o", str(t / "c.nc")],
        "tests[0].frequency: missing required field",
    ),
    "identify: CSV with missing columns": (
        lambda t: (
            t.joinpath("m.csv").write_text("type,U,beta,delta,X,Y\nstatic_drift,1,5,0,1,2\n"),
            ["identify", str(t / "m.csv"), "-o", str(t / "c.yaml")],
        )[1],
        "m.csv: missing columns: r_prime, N",
    ),
    "identify: not a captive result": (
        lambda t: ["identify", str(DATA / "towed_box_short.nc"), "-o", str(t / "c.yaml")],
        "not a captive-test result",
    ),
    "equilibrium at a negative speed": (
        lambda t: ["equilibrium", str(SCENARIOS / TURN), "--solve", "rpm", "--speed", "-5 kn"],
        "--speed: expected a positive value; got -2.57222 m/s",
    ),
    "trim at zero speed": (
        lambda t: ["trim", str(SCENARIOS / TURN), "--speed", "0 kn"],
        "--speed: expected a positive value",
    ),
    "captive: negative yaw amplitude": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "pure_yaw", "amplitude": "-4 deg", "frequency": [1.0]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "tests[0].amplitude[0]: expected a positive amplitude; got -4 deg",
    ),
    "equilibrium in waves": (
        lambda t: ["equilibrium", str(SCENARIOS / WAVES), "--solve", "rudder"],
        "waves make the forces oscillate in time: there is no steady state",
    ),
    "identify: hull without the propeller force": (
        lambda t: (
            t.joinpath("m.csv").write_text(
                "type,U,beta,r_prime,delta,X,Y,N,L,d,rho,m_x,m_y\n"
                + "".join(f"static_drift,1.0,{b},0,0,-1,{b},{b / 3},7,0.46,1000,0.022,0.223\n" for b in (-8, -4, 4, 8))
            ),
            ["identify", str(t / "m.csv"), "--hull", "-o", str(t / "c.yaml")],
        )[1],
        "need the propeller's surge force X_P",
    ),
    "rudder-design areas not positive": (
        lambda t: ["rudder-design", ocp_file(t), "--areas", "5,-1", "-o", str(t / "f.png")],
        "--areas: areas must be positive",
    ),
    "sweep --workers 0": (
        lambda t: ["sweep", str(SCENARIOS / "kvlcc2_rudder_sweep.yaml"), "--workers", "0", "-o", str(t / "s.nc")],
        "--workers: expected a whole number of processes, at least 1; got 0",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES), ids=sorted(CASES))
def test_bad_input_is_one_line_exit_2_and_leaves_nothing(case, tmp_path, capsys, monkeypatch):
    build, message = CASES[case]
    run_case(build, message, tmp_path, capsys, monkeypatch)


def run_case(build, message: str, tmp_path, capsys, monkeypatch) -> None:
    """Run one bad-input case: exit 2, the message in the one error line, no traceback, nothing left."""
    monkeypatch.chdir(tmp_path)  # a default output folder (out/) would appear here
    argv = build(tmp_path)
    before = {p for p in tmp_path.rglob("*")}
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own error for a bad command-line value: usage and one error line
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    lines = [line for line in err.strip().splitlines() if not line.startswith("shipsym: warning:")]
    assert lines and message in lines[-1], err
    assert "Traceback" not in err
    assert len([line for line in lines if "error" in line]) == 1, err
    after = {p for p in tmp_path.rglob("*")} - before
    left = [p for p in after if p.is_file()]
    assert not left, f"left behind: {left}"
    assert not list(tmp_path.rglob("*.tmp"))


def test_there_are_at_least_sixty_cases():
    assert len(CASES) >= 60


def test_commands_write_under_out_unless_told_otherwise():
    from shipsym.cli import build_parser

    parser = build_parser()
    assert parser.parse_args(["rudder-design", "x.yaml", "--areas", "5"]).output == "out/rudder_design.png"
    assert parser.parse_args(["reproduce"]).output == "out/reproduce"
    assert parser.parse_args(["run", "x.yaml"]).output is None  # out/<name>.nc


def test_every_argument_has_help():
    from shipsym.cli import build_parser

    parser = build_parser()
    missing = []
    for action in parser._subparsers._group_actions[0].choices.items():  # argparse keeps them there
        name, sub = action
        for a in sub._actions:
            if a.help is None and a.dest != "help" and not a.option_strings == [] and a.choices is None:
                missing.append(f"{name} {a.option_strings}")
            if a.option_strings == [] and a.help is None and a.dest not in ("hydrodb_command",):
                missing.append(f"{name} {a.dest}")
    assert not missing, missing


def test_messages_point_the_right_way(tmp_path, capsys):
    """A particulars file without `draught` said "draught_fore: missing required field"; `shipsym run` and
    `vessel check` on a particulars file said "name: expected letters, digits…"; a missing vessel file did not say
    the folder it was looked for in (paths in a scenario are relative to the scenario's folder)."""
    particulars = SCENARIOS / "vessels" / "s175_particulars.yaml"
    no_draught = tmp_path / "p.yaml"
    no_draught.write_text("".join(line for line in particulars.read_text().splitlines(keepends=True)
                                  if not line.startswith("draught:")))
    scenario = tmp_path / "s.yaml"
    scenario.write_text("name: s\nvessel: {file: vessels/kcs.yaml}\nforces: [{model: gravity}]\n"
                        "simulation: {t_end: 1 s, dt: 0.1 s}\n")
    cases = [
        (["vessel", "estimate", str(no_draught), "-o", str(tmp_path / "v.yaml")],
         "p.yaml: draught: missing: give draught (even keel), or draught_fore and draught_aft"),
        (["run", str(particulars), "-o", str(tmp_path / "r.nc")],
         "this is a main-particulars file, not a scenario: make a vessel file of it with `shipsym vessel estimate"),
        (["vessel", "check", str(particulars), "--speed", "20 kn"],
         "this is a main-particulars file, not a vessel file"),
        (["run", str(scenario), "-o", str(tmp_path / "r.nc")],
         f"vessel.file: no such vessel file: kcs.yaml in {tmp_path / 'vessels'} (a path in a scenario is relative "
         "to the scenario's folder)"),
    ]
    for argv, message in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, (argv, err)
    assert list(tmp_path.glob("*.nc")) == [] and not (tmp_path / "v.yaml").exists()
