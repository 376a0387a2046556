"""Bad input to the study commands (equilibrium, stability, trim, polar, captive, identify, ocp): each case ends
in one line naming the key, column or option, exit status 2, no traceback and no output left behind."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from .conftest import DATA, SCENARIOS
from .test_bad_input import captive_file, ocp_file, polar_file, run_case, scenario

TURN, FREE = "kvlcc2_turning_35_stbd.yaml", "forced_heading_free.yaml"
#: the columns of a measured captive table, and one valid static-drift row (U m/s, beta deg, …, L m, d m, rho)
HEADER = ["type", "U", "beta", "r_prime", "delta", "X", "Y", "N", "L", "d", "rho", "X_P", "m_x", "m_y"]
#: the cells of the PMM columns when a case adds them
PMM_CELLS = {"omega_prime": "1.0", "Y_quadrature": "-0.5", "acceleration_amplitude": "0.1"}
ROW = ["static_drift", "1.0", "4", "0", "0", "-1.2", "3.1", "-0.8", "3.0", "0.2", "1000", "0.1", "0.02", "0.2"]


def measured(tmp, edits: dict | None = None, header: list[str] | None = None, rows: int = 4, extra: str = "",
             name: str = "m.csv", prefix: str = "") -> str:
    """A measured captive table with `edits` {(row, column): text} on copies of ROW (rows numbered from 0)."""
    header = header or HEADER
    lines = [",".join(header)]
    for k in range(rows):
        row = {**PMM_CELLS, **dict(zip(HEADER, ROW))}
        row["beta"] = str([-8, -4, 4, 8][k % 4])
        for (i, col), text in (edits or {}).items():
            if i == k:
                row[col] = text
        lines.append(",".join(row.get(h.split(" [")[0], "0") for h in header))
    path = tmp / name
    path.write_text(prefix + "\n".join(lines) + "\n" + extra, encoding="utf-8")
    return str(path)


def identify(tmp, path: str, *flags: str) -> list[str]:
    return ["identify", path, *flags, "-o", str(tmp / "c.yaml")]


def captive_nc(tmp, drop: tuple[str, ...] = (), attrs_drop: tuple[str, ...] = (), nan_x: bool = False) -> str:
    """A small captive-test Dataset as `shipsym captive` writes it, with parts removed or spoilt."""
    n = 4
    ds = xr.Dataset({"X": ("test", np.full(n, -1.0)), "Y": ("test", np.arange(n) - 1.5),
                     "N": ("test", np.arange(n) * 0.1), "propeller_surge_force": ("test", np.full(n, 0.1))},
                    coords={"test": np.arange(n), "type": ("test", ["static_drift"] * n),
                            "speed": ("test", np.ones(n)), "drift_angle": ("test", np.radians([-8, -4, 4, 8])),
                            "yaw_rate": ("test", np.zeros(n)), "rudder_angle": ("test", np.zeros(n)),
                            "frequency": ("test", np.zeros(n))},
                    attrs={"lpp": 3.0, "draught": 0.2, "water_density": 1000.0, "m_x": 0.02, "m_y": 0.2})
    if nan_x:
        ds["X"].values[2] = np.nan
    ds = ds.drop_vars(list(drop))
    for a in attrs_drop:
        del ds.attrs[a]
    path = tmp / "c.nc"
    ds.to_netcdf(path)
    return str(path)


def eq(tmp, *extra, name=TURN, set=None, add=None):
    return ["equilibrium", scenario(tmp, name, set, add) if (set or add) else str(SCENARIOS / name), *extra]


POLAR = {"tws": ["10 m/s"], "twa": ["90 deg"], "rpm": ["99 rpm"]}

CASES = {
    # equilibrium, trim, stability: options
    "equilibrium --solve ,": (lambda t: eq(t, "--solve", ","), "--solve: expected comma-separated names"),
    "equilibrium --solve rudder,rudder": (
        lambda t: eq(t, "--solve", "rudder,rudder"),
        "--solve: 'rudder,rudder' names",
    ),
    "equilibrium --solve flaps": (lambda t: eq(t, "--solve", "flaps"), "--solve: cannot solve for 'flaps'"),
    "equilibrium --solve rpm without a speed": (lambda t: eq(t, "--solve", "rpm"), "needs the target speed or the "),
    "equilibrium --speed nan": (lambda t: eq(t, "--solve", "rpm", "--speed", "nan kn"), "--speed: expected a finite"),
    "equilibrium --speed without a unit": (lambda t: eq(t, "--solve", "rpm", "--speed", "8"), "--speed: missing unit"),
    "equilibrium --speed as a length": (lambda t: eq(t, "--solve", "rpm", "--speed", "8 m"), "--speed: "),
    "equilibrium --solve rpm,speed": (lambda t: eq(t, "--solve", "rpm,speed", "--speed", "8 kn"), "not both"),
    "equilibrium of a missing file": (lambda t: ["equilibrium", str(t / "none.yaml")], "no such scenario file"),
    "trim --speed inf": (lambda t: ["trim", str(SCENARIOS / TURN), "--speed", "inf kn"], "--speed: expected a finite"),
    "trim without a propeller": (
        lambda t: ["trim", str(SCENARIOS / "towed_box.yaml"), "--speed", "2 kn"],
        "solving for the rpm needs a propeller model",
    ),
    "stability --solve rudder,rudder": (
        lambda t: ["stability", str(SCENARIOS / TURN), "--solve", "rudder,rudder"],
        "--solve: 'rudder,rudder' names",
    ),
    "stability --spiral-range beyond the rudder": (
        lambda t: ["stability", str(SCENARIOS / TURN), "--spiral", "--spiral-range", "40 deg", "-o", str(t / "s.png")],
        "--spiral-range: expected an angle in (0, 35]",
    ),
    "stability --spiral figure in /proc": (
        lambda t: ["stability", str(SCENARIOS / TURN), "--spiral", "-o", "/proc/s.png"],
        "-o/--output: cannot write in /proc",
    ),
    "stability of a ship in waves": (
        lambda t: ["stability", str(SCENARIOS / "forced_heading_waves_free.yaml")],
        "waves",
    ),
    # quiet defaults and included vessel files
    "resistance mmg without R_0": (
        lambda t: eq(t, name=TURN, set={"vessel.file": str(_vessel_without(t, "R_0"))}),
        "R_0: missing required field",
    ),
    # a coefficient missing from the vessel file is missing, not a misspelling of its neighbour (Y_rrr, Y_r, …)
    **{
        f"missing {key} in the vessel file": (
            lambda t, key=key: eq(t, name=TURN, set={"vessel.file": str(_vessel_without(t, key))}),
            f"forces[3].{key}: missing required field (give it here or in KVLCC2's vessel file, models.mmg_hull)",
        )
        for key in ("N_rrr", "Y_v", "N_r", "m_y", "Y_rrr", "X_vvvv")
    },
    "misspelt key in the vessel file": (
        lambda t: eq(t, name=TURN, set={"vessel.file": str(_vessel_renamed(t, "gm_transverse", "gm_tranverse"))}),
        "k.yaml:",
    ),
    "B-series without blades": (
        lambda t: eq(
            t,
            name=TURN,
            set={"vessel.file": str(_vessel_without(t, "blades"))},
            add={"forces.propeller.kt_model": "wageningen"},
        ),
        "blades: missing required field",
    ),
    "critical damping with a negative GM": (
        lambda t: eq(
            t,
            name=TURN,
            set={"vessel.file": str(_vessel_renamed(t, "gm_transverse: 5.71 m", "gm_transverse: -1 m"))},
            add={"forces.linear_damping.critical_fraction": {"roll": 0.05}},
        ),
        "a fraction of critical damping needs a positive restoring stiffness",
    ),
    "froude_range reversed": (
        lambda t: eq(t, name=TURN, add={"forces.mmg_hull.froude_range": [0.3, 0.1]}),
        "froude_range: expected [low, high]",
    ),
    # polar files
    "polar duplicate rpm": (
        lambda t: ["polar", polar_file(t, {**POLAR, "rpm": ["99 rpm", "99 rpm"]}), "-o", str(t / "p.nc")],
        "polar: a condition is given twice",
    ),
    "polar duplicate twa": (
        lambda t: ["polar", polar_file(t, {**POLAR, "twa": ["90 deg", "90 deg"]}), "-o", str(t / "p.nc")],
        "polar: a wind speed or angle is given twice",
    ),
    "polar tiny step": (
        lambda t: [
            "polar",
            polar_file(t, {**POLAR, "twa": {"from": "0 deg", "to": "180 deg", "step": "1e-9 deg"}}),
            "-o",
            str(t / "p.nc"),
        ],
        "polar.twa.step: ",
    ),
    "polar negative tws": (
        lambda t: ["polar", polar_file(t, {**POLAR, "tws": ["-5 m/s"]}), "-o", str(t / "p.nc")],
        "polar.tws[0]: expected values in",
    ),
    "polar twa beyond 360": (
        lambda t: ["polar", polar_file(t, {**POLAR, "twa": ["400 deg"]}), "-o", str(t / "p.nc")],
        "polar.twa[0]: expected values in",
    ),
    "polar without conditions": (
        lambda t: ["polar", polar_file(t, {"tws": ["5 m/s"], "twa": ["90 deg"]}), "-o", str(t / "p.nc")],
        "polar: give the propeller speeds held",
    ),
    "polar unknown key": (
        lambda t: ["polar", polar_file(t, {**POLAR, "furling": True}), "-o", str(t / "p.nc")],
        "polar.furling: unknown key",
    ),
    "polar figure is a folder": (
        lambda t: ((t / "p.png").mkdir(), ["polar", polar_file(t, POLAR), "-o", str(t / "p.nc")])[1],
        "-o/--output (its figure): ",
    ),
    "polar --csv in /proc": (
        lambda t: ["polar", polar_file(t, POLAR), "-o", str(t / "p.nc"), "--csv", "/proc/p.csv"],
        "--csv: cannot write in /proc",
    ),
    "polar -o with another suffix": (
        lambda t: ["polar", polar_file(t, POLAR), "-o", str(t / "p.csv")],
        "-o/--output: expected a .nc file",
    ),
    "polar edit of the initial state": (
        lambda t: [
            "polar",
            _study_with_ship_edit(t, "kvlcc2_sails_polar.yaml", "set", {"initial.u": "10 kn"}),
            "-o",
            str(t / "p.nc"),
        ],
        "ship.set.initial.u: this edit would change nothing",
    ),
    "polar edit of the wind speed": (
        lambda t: [
            "polar",
            _study_with_ship_edit(t, "kvlcc2_sails_polar.yaml", "set", {"forces.wind.speed": "5 m/s"}),
            "-o",
            str(t / "p.nc"),
        ],
        "ship.set.forces.wind.speed: this edit would change nothing",
    ),
    "polar add and set on one key": (
        lambda t: [
            "polar",
            _study_with_ship_edit(t, "kvlcc2_sails_polar.yaml", "set", {"forces.propeller.kt_model": "wageningen"}),
            "-o",
            str(t / "p.nc"),
        ],
        "both set and added",
    ),
    "polar ship.add error at the study key": (
        lambda t: [
            "polar",
            _study_with_ship_edit(t, "kvlcc2_sails_polar.yaml", "add", {"forces.rudder.area": "-5 m^2"}),
            "-o",
            str(t / "p.nc"),
        ],
        "ship.add.forces.rudder.area: expected a positive value",
    ),
    "polar ship without sails": (
        lambda t: ["polar", _polar_on(t, TURN), "-o", str(t / "p.nc")],
        "the polar's ship needs a wind model",
    ),
    "polar power not a power": (
        lambda t: ["polar", polar_file(t, {**POLAR, "power": ["5 kn"]}), "-o", str(t / "p.nc")],
        "polar.power[0]: ",
    ),
    # captive programmes
    "captive w' 1e-6 (memory)": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "pure_sway", "amplitude": 0.02, "frequency": [1e-6]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "tests[0]: the pure_sway test lasts",
    ),
    "captive settle_lengths 1e9 (memory)": (
        lambda t: [
            "captive",
            captive_file(t, {"settle_lengths": 1e9}, tests=[{"type": "static_drift", "drift_angle": ["4 deg"]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "RK4 steps of",
    ),
    "captive carriage at 1e-6 m/s (memory)": (
        lambda t: [
            "captive",
            captive_file(t, {"speed": "1e-6 m/s"}, tests=[{"type": "static_drift", "drift_angle": ["4 deg"]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "RK4 steps of",
    ),
    "captive free heave twice": (
        lambda t: ["captive", captive_file(t, {"free": ["heave", "heave"]}), "-o", str(t / "c.nc")],
        "carriage.free[1]: heave is listed twice",
    ),
    "captive free yaw": (
        lambda t: ["captive", captive_file(t, {"free": ["yaw"]}), "-o", str(t / "c.nc")],
        "carriage.free[0]: expected heave, roll or pitch",
    ),
    "captive samples 10": (
        lambda t: ["captive", captive_file(t, {"samples": 10}), "-o", str(t / "c.nc")],
        "carriage.samples: expected a value in [50",
    ),
    "captive negative sway amplitude (of L)": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "pure_sway", "amplitude": -0.02, "frequency": [1.0]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "tests[0].amplitude[0]: expected a positive amplitude; got -0.02 (of L)",
    ),
    "captive zero frequency": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "pure_yaw", "amplitude": "4 deg", "frequency": [0.0]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "tests[0].frequency[0]: expected a positive frequency",
    ),
    "captive drift angle 90 deg": (
        lambda t: [
            "captive",
            captive_file(t, tests=[{"type": "static_drift", "drift_angle": ["90 deg"]}]),
            "-o",
            str(t / "c.nc"),
        ],
        "tests[0].drift_angle[0]: expected |angle| < 89 deg",
    ),
    "captive no tests": (
        lambda t: ["captive", captive_file(t, tests=[]), "-o", str(t / "c.nc")],
        "tests: expected at least one test",
    ),
    "captive edit of the initial speed": (
        lambda t: [
            "captive",
            _study_with_ship_edit(t, "kvlcc2_captive.yaml", "set", {"initial.u": "100 kn"}),
            "-o",
            str(t / "c.nc"),
        ],
        "ship.set.initial.u: this edit would change nothing: the carriage sets",
    ),
    "captive edit of the rudder command": (
        lambda t: [
            "captive",
            _study_with_ship_edit(
                t, "kvlcc2_captive.yaml", "add", {"forces.rudder.command": {"type": "constant", "angle": "5 deg"}}
            ),
            "-o",
            str(t / "c.nc"),
        ],
        "each test sets the rudder angle",
    ),
    "captive edit of t_end": (
        lambda t: [
            "captive",
            _study_with_ship_edit(t, "kvlcc2_captive.yaml", "set", {"simulation.t_end": "5 s"}),
            "-o",
            str(t / "c.nc"),
        ],
        "ship.set.simulation.t_end: this edit would change nothing",
    ),
    "captive tabulated propeller speed": (
        lambda t: [
            "captive",
            _study_with_ship_edit(
                t,
                "kvlcc2_captive.yaml",
                "set",
                {"forces.propeller.speed": {"file": str(_rpm_table(t)), "value_unit": "rpm"}},
            ),
            "-o",
            str(t / "c.nc"),
        ],
        "ship.file: the propeller's speed is a table",
    ),
    "captive figure is a folder": (
        lambda t: ((t / "c.png").mkdir(), ["captive", captive_file(t), "-o", str(t / "c.nc")])[1],
        "-o/--output (its figure): ",
    ),
    "captive --csv in /proc": (
        lambda t: ["captive", captive_file(t), "-o", str(t / "c.nc"), "--csv", "/proc/c.csv"],
        "--csv: cannot write in /proc",
    ),
    "captive --dask not a scheduler": (
        lambda t: ["captive", captive_file(t), "-o", str(t / "c.nc"), "--dask", "tcp://127.0.0.1:1"],
        "--dask: cannot reach a Dask scheduler",
    ),
    # identify: measured CSV
    "identify U = 0": (lambda t: identify(t, measured(t, {(1, "U"): "0"})), "m.csv:3: column U: expected a positive"),
    "identify U < 0": (lambda t: identify(t, measured(t, {(2, "U"): "-1"})), "m.csv:4: column U: expected a positive"),
    "identify U in knots (Fn)": (
        lambda t: identify(t, measured(t, {(k, "U"): "19" for k in range(4)})),
        "column U: 19 m/s is Froude number",
    ),
    "identify rho negative": (
        lambda t: identify(t, measured(t, {(k, "rho"): "-1000" for k in range(4)})),
        "m.csv: rho: expected a value in [950, 1100]",
    ),
    "identify rho varies": (
        lambda t: identify(t, measured(t, {(1, "rho"): "1025"})),
        "m.csv: column rho: expected one finite value in every row",
    ),
    "identify L = 0": (
        lambda t: identify(t, measured(t, {(k, "L"): "0" for k in range(4)})),
        "m.csv: L: expected a positive value",
    ),
    "identify delta in radians": (
        lambda t: identify(t, measured(t, {(k, "delta"): "0.35" for k in range(4)})),
        "m.csv: column delta: the largest |delta| is 0.35 deg: these look like radians",
    ),
    "identify beta in radians": (
        lambda t: identify(t, measured(t, {(k, "beta"): str(0.07 * (k - 1.5)) for k in range(4)})),
        "column beta: the largest |beta|",
    ),
    "identify delta 120 deg": (
        lambda t: identify(t, measured(t, {(0, "delta"): "120"})),
        "m.csv:2: column delta: expected a value in [-90, 90] deg; got 120 deg",
    ),
    "identify NaN X": (lambda t: identify(t, measured(t, {(2, "X"): "nan"})), "m.csv:4: column X: expected a finite"),
    "identify empty Y cell": (
        lambda t: identify(t, measured(t, {(1, "Y"): ""})),
        "m.csv:3: column Y: expected a finite",
    ),
    "identify X 1e308": (
        lambda t: identify(t, measured(t, {(1, "X"): "1e308"})),
        "m.csv:3: column X: 1e+308 is beyond",
    ),
    "identify text in X": (
        lambda t: identify(t, measured(t, {(1, "X"): "abc"})),
        "m.csv:3: column X: expected a number",
    ),
    "identify r' 50": (lambda t: identify(t, measured(t, {(0, "r_prime"): "50"})), "m.csv:2: column r_prime: expected"),
    "identify unknown type": (
        lambda t: identify(t, measured(t, {(0, "type"): "oblique"})),
        "m.csv:2: unknown test type",
    ),
    "identify unknown column": (lambda t: identify(t, measured(t, header=HEADER + ["Z"])), "unknown column 'Z'"),
    "identify misspelt column": (
        lambda t: identify(t, measured(t, header=[h if h != "X_P" else "X_p" for h in HEADER])),
        "unknown column 'X_p'; did you mean 'X_P'?",
    ),
    "identify column twice": (lambda t: identify(t, measured(t, header=HEADER + ["U"])), "columns given twice: U"),
    "identify wrong unit": (
        lambda t: identify(t, measured(t, header=["U [m]" if h == "U" else h for h in HEADER])),
        "column U: ",
    ),
    "identify unit on a non-dimensional column": (
        lambda t: identify(t, measured(t, header=["r_prime [deg]" if h == "r_prime" else h for h in HEADER])),
        "column r_prime is non-dimensional",
    ),
    "identify short row": (
        lambda t: identify(t, measured(t, extra="static_drift,1,2\n")),
        "m.csv:6: expected 14 values",
    ),
    "identify header only": (
        lambda t: (t.joinpath("h.csv").write_text(",".join(HEADER) + "\n"), identify(t, str(t / "h.csv")))[1],
        "h.csv: expected a header and at least one",
    ),
    "identify 2 MB line": (
        lambda t: (
            t.joinpath("long.csv").write_text(",".join(HEADER) + "\n" + "1" * (2 << 20) + "\n"),
            identify(t, str(t / "long.csv")),
        )[1],
        "long.csv:2: a line longer than",
    ),
    "identify latin-1": (
        lambda t: (
            t.joinpath("l.csv").write_bytes((",".join(HEADER) + "\ncaf\xe9\n").encode("latin-1")),
            identify(t, str(t / "l.csv")),
        )[1],
        "l.csv: not UTF-8 text",
    ),
    "identify missing columns": (
        lambda t: identify(t, measured(t, header=[h for h in HEADER if h not in ("N", "rho")])),
        "m.csv: missing columns: N, rho",
    ),
    "identify PMM without acceleration amplitude": (
        lambda t: identify(
            t,
            measured(t, {(k, "type"): "pure_sway" for k in range(4)}, header=HEADER + ["omega_prime", "Y_quadrature"]),
        ),
        "pure_sway tests need the column acceleration_amplitude",
    ),
    "identify PMM empty acceleration amplitude": (
        lambda t: identify(
            t,
            measured(
                t,
                {**{(k, "type"): "pure_sway" for k in range(4)}, (1, "acceleration_amplitude"): ""},
                header=HEADER + ["omega_prime", "Y_quadrature", "acceleration_amplitude"],
            ),
        ),
        "column acceleration_amplitude: expected a finite number",
    ),
    "identify PMM zero amplitude": (
        lambda t: identify(
            t,
            measured(
                t,
                {
                    **{(k, "type"): "pure_sway" for k in range(4)},
                    **{(k, "acceleration_amplitude"): "0" for k in range(4)},
                },
                header=HEADER + ["omega_prime", "Y_quadrature", "acceleration_amplitude"],
            ),
        ),
        "column acceleration_amplitude: expected a positive value",
    ),
    "identify --rudder without F_N": (
        lambda t: identify(t, measured(t), "--rudder"),
        "--rudder: the data have no rudder normal force (F_N)",
    ),
    "identify --added-mass without PMM": (
        lambda t: identify(t, measured(t), "--added-mass"),
        "--added-mass: the data have no PMM tests",
    ),
    "identify --hull with too few tests": (lambda t: identify(t, measured(t), "--hull"), "too few tests to identify"),
    "identify a .nc without X": (
        lambda t: identify(t, captive_nc(t, drop=("X",))),
        "not a captive-test result: missing X",
    ),
    "identify a .nc without lpp": (lambda t: identify(t, captive_nc(t, attrs_drop=("lpp",))), "missing L"),
    "identify a .nc with a NaN X": (
        lambda t: identify(t, captive_nc(t, nan_x=True)),
        "c.nc: test 2 (static_drift), X: expected a finite number",
    ),
    "identify a text file named .nc": (
        lambda t: (t.joinpath("x.nc").write_text("not netcdf"), identify(t, str(t / "x.nc")))[1],
        "x.nc: not a NetCDF file",
    ),
    "identify --vessel invalid YAML": (
        lambda t: (
            t.joinpath("v.yaml").write_text("a: [1, 2\n"),
            identify(t, str(DATA / "captive_hull.csv"), "--vessel", str(t / "v.yaml")),
        )[1],
        "--vessel: v.yaml: line",
    ),
    "identify --vessel missing": (
        lambda t: identify(t, str(DATA / "captive_hull.csv"), "--vessel", str(t / "no.yaml")),
        "--vessel: no such vessel file",
    ),
    "identify -o with another suffix": (
        lambda t: ["identify", str(DATA / "captive_hull.csv"), "-o", str(t / "c.txt")],
        "-o/--output: expected a .yaml file",
    ),
    # OCP
    "OCP interval 1e-5 s": (
        lambda t: ["ocp", ocp_file(t, {"ocp.interval": "1e-5 s"}), "-o", str(t / "o.nc")],
        "ocp.interval: 300 s in intervals of 1e-05 s is 30,000,000 shooting nodes",
    ),
    "OCP horizon 1e9 s": (
        lambda t: ["ocp", ocp_file(t), "--horizon", "1e9", "-o", str(t / "o.nc")],
        "ocp.interval: 1e+09 s in intervals of 1 s",
    ),
    "OCP substeps 100000": (
        lambda t: ["ocp", ocp_file(t, {"ocp.substeps": 100000}), "-o", str(t / "o.nc")],
        "ocp.substeps: 100,000 RK4 steps per interval",
    ),
    "OCP heading without a unit": (
        lambda t: ["ocp", ocp_file(t, {"ocp.heading": 10}), "-o", str(t / "o.nc")],
        "ocp.heading: missing unit",
    ),
    "OCP unknown hessian": (
        lambda t: ["ocp", ocp_file(t, {"ocp.hessian": "bfgs"}), "-o", str(t / "o.nc")],
        "ocp.hessian: expected one of",
    ),
    "OCP -o in /proc": (lambda t: ["ocp", ocp_file(t), "-o", "/proc/o.nc"], "-o/--output: cannot write in /proc"),
    "OCP missing ship": (
        lambda t: ["ocp", ocp_file(t, {"ship": str(t / "none.yaml")}), "-o", str(t / "o.nc")],
        "ship: no such scenario file",
    ),
    # the BEM database
    "hydrodb build --n-omega 0": (lambda t: _bem(t, "--n-omega", "0"), "--n-omega: expected 1 to 500"),
    "hydrodb build --omega-min above max": (
        lambda t: _bem(t, "--omega-min", "2", "--omega-max", "1"),
        "--omega-min/--omega-max: expected 0 < min < max",
    ),
    "hydrodb build --headings not numbers": (
        lambda t: _bem(t, "--headings", "0,north"),
        "--headings: expected comma-separated angles",
    ),
    "hydrodb build --stations 1": (lambda t: _bem(t, "--stations", "1"), "--stations: expected 2 to 1000"),
    "hydrodb build 1000 x 1000 panels (memory)": (
        lambda t: _bem(t, "--stations", "1000", "--levels", "1000"),
        "--stations/--levels: about 2,000,000 panels",
    ),
    "rudder-design areas not numbers": (
        lambda t: ["rudder-design", ocp_file(t), "--areas", "5,x", "-o", str(t / "f.png")],
        "--areas: ",
    ),
}


def _bem(tmp, *options: str) -> list[str]:
    return ["hydrodb", "build", str(SCENARIOS / "vessels" / "kvlcc2.yaml"), "-o", str(tmp / "db.nc"), *options]


def _vessel_without(tmp, key: str):
    """The KVLCC2 vessel file without one key (a line `    key: value`)."""
    text = (SCENARIOS / "vessels" / "kvlcc2.yaml").read_text()
    lines = [line for line in text.splitlines() if not line.strip().startswith(f"{key}:")]
    path = tmp / "k.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _vessel_renamed(tmp, old: str, new: str):
    text = (SCENARIOS / "vessels" / "kvlcc2.yaml").read_text()
    assert old in text
    path = tmp / "k.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def _study_with_ship_edit(tmp, name: str, kind: str, edit: dict) -> str:
    """A committed study file whose ship block gets an edit of one kind (set or add)."""
    import yaml

    from shipsym.scenario.yamlfile import read_yaml

    data = read_yaml((SCENARIOS / name).read_text())
    data["ship"]["file"] = str(SCENARIOS / data["ship"]["file"])
    data["ship"].setdefault(kind, {}).update(edit)
    path = tmp / "study.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def _polar_on(tmp, ship: str) -> str:
    import yaml

    path = tmp / "polar.yaml"
    path.write_text(yaml.safe_dump({"ship": {"file": str(SCENARIOS / ship)}, "polar": POLAR}))
    return str(path)


def _rpm_table(tmp):
    path = tmp / "rpm.csv"
    path.write_text("time,rpm\n0,600\n100,600\n200,600\n300,600\n")
    return path


@pytest.mark.parametrize("case", sorted(CASES), ids=sorted(CASES))
def test_bad_study_input_is_one_line_exit_2_and_leaves_nothing(case, tmp_path, capsys, monkeypatch):
    build, message = CASES[case]
    run_case(build, message, tmp_path, capsys, monkeypatch)


def test_measured_table_with_units_in_its_header_identifies_the_coefficients(tmp_path, capsys):
    """A measured table (tests/data/captive_hull.csv: static drift and rotating-arm rows made from the KVLCC2's
    MMG polynomials, U in knots, beta in radians, N in kN m) gives back the polynomials' coefficients."""
    import yaml

    from shipsym.cli import main

    out = tmp_path / "c.yaml"
    assert main(["identify", str(DATA / "captive_hull.csv"), "--hull", "-o", str(out)]) == 0
    hull = yaml.safe_load(out.read_text())["models"]["mmg_hull"]
    vessel = yaml.safe_load((SCENARIOS / "vessels" / "kvlcc2.yaml").read_text())["models"]["mmg_hull"]
    for name in ("R_0", "X_vv", "X_vr", "X_rr", "X_vvvv", "Y_v", "Y_r", "Y_vvv", "Y_vvr", "Y_vrr", "Y_rrr",
                 "N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr"):
        assert hull[name] == pytest.approx(vessel[name], abs=1e-7), name
    assert "warning" not in capsys.readouterr().out


def test_coefficients_against_the_sign_conventions_are_named(tmp_path, capsys):
    """The same table with Y and N of the wrong sign: Y'_v > 0 and N'_r > 0 are warned about by name."""
    from shipsym.cli import main

    text = (DATA / "captive_hull.csv").read_text().splitlines()
    header = text[0].split(",")
    iy, i_n = header.index("Y"), header.index("N [kN*m]")
    rows = [text[0]]
    for line in text[1:]:
        cells = line.split(",")
        cells[iy], cells[i_n] = repr(-float(cells[iy])), repr(-float(cells[i_n]))
        rows.append(",".join(cells))
    path = tmp_path / "flipped.csv"
    path.write_text("\n".join(rows) + "\n")
    assert main(["identify", str(path), "--hull", "-o", str(tmp_path / "c.yaml")]) == 0
    out = capsys.readouterr().out
    assert "warning: Y_v = +0.315" in out and "warning: N_r = +0.049" in out


def test_the_committed_measured_table_is_the_generated_one():
    from .conftest import captive_hull_table

    assert (DATA / "captive_hull.csv").read_text() == captive_hull_table()


def test_a_byte_order_mark_and_the_default_output(tmp_path, capsys, monkeypatch):
    """A table saved with a byte-order mark reads like the plain one; without -o, identify writes
    out/<data>_coefficients.yaml like every other command writes under out/."""
    from shipsym.cli import main

    monkeypatch.chdir(tmp_path)
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + (DATA / "captive_hull.csv").read_bytes())
    assert main(["identify", str(bom), "--hull"]) == 0
    assert main(["identify", str(DATA / "captive_hull.csv"), "--hull", "-o", str(tmp_path / "plain.yaml")]) == 0
    written = (tmp_path / "out" / "bom_coefficients.yaml").read_text().splitlines()
    assert written[1:] == (tmp_path / "plain.yaml").read_text().splitlines()[1:]  # the first line names the source
