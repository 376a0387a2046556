"""The Python API refuses bad arguments with ShipsymError subclasses (which keep their built-in kind: a bad
value is also a ValueError, a missing name a KeyError), and a property test feeds random and extreme values to
the public functions: nothing but a ShipsymError escapes, and what is accepted runs."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import shipsym
from shipsym.analysis.equilibrium import self_propulsion_point, solve_equilibrium
from shipsym.analysis.manoeuvres import indices
from shipsym.analysis.polar import compute_polar, load_polar_spec
from shipsym.analysis.stability import analyse_stability, linearisations
from shipsym.captive.identify import identify
from shipsym.captive.programme import load_captive_spec
from shipsym.captive.run import run_programme
from shipsym.errors import ShipsymError
from shipsym.solvers import RK4, Cvodes, Dopri5

from .conftest import SCENARIOS

BOX = SCENARIOS / "towed_box.yaml"


@pytest.fixture(scope="module")
def box() -> shipsym.ShipModel:
    return shipsym.ShipModel(shipsym.load_scenario(BOX, overrides={"simulation.t_end": "1 s"}))


@pytest.fixture(scope="module")
def turn() -> shipsym.ShipModel:
    return shipsym.ShipModel(shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"))


@pytest.fixture(scope="module")
def short_run(box):
    return shipsym.simulate(box, progress=False)


def cases(box, turn, short_run):
    """(what, call, built-in kind the error also is, words of its message)."""
    sim = shipsym.simulate
    return [
        ("RK4(dt=0)", lambda: RK4(dt=0), ValueError, "must be positive"),
        ("RK4(dt=nan)", lambda: RK4(dt=math.nan), ValueError, "finite"),
        ("RK4(dt=-1)", lambda: RK4(dt=-1), ValueError, "must be positive"),
        ("RK4(dt='0 s')", lambda: RK4(dt="0 s"), ValueError, "must be positive"),
        ("RK4(dt='1 m')", lambda: RK4(dt="1 m"), ValueError, "time"),
        ("RK4(dt=[1])", lambda: RK4(dt=[1]), ValueError, "expected a number"),
        ("Dopri5(rtol=nan)", lambda: Dopri5(rtol=math.nan), ValueError, "finite"),
        ("Dopri5(atol=nan)", lambda: Dopri5(atol=math.nan), ValueError, "finite"),
        ("Dopri5(rtol=0, atol=0)", lambda: Dopri5(rtol=0, atol=0), ValueError, "both 0"),
        ("Dopri5(rtol=-1)", lambda: Dopri5(rtol=-1), ValueError, ">= 0"),
        ("Dopri5(rtol=1e-20)", lambda: Dopri5(rtol=1e-20), ValueError, "double precision"),
        ("Cvodes(rtol=nan)", lambda: Cvodes(rtol=math.nan), ValueError, "finite"),
        ("Cvodes(atol=inf)", lambda: Cvodes(atol=math.inf), ValueError, "finite"),
        ("simulate(solver=5)", lambda: sim(box, solver=5, progress=False), ValueError, "solver"),
        ("simulate(solver='euler')", lambda: sim(box, solver="euler", progress=False), ValueError, "unknown solver"),
        ("simulate(initial=5)", lambda: sim(box, initial=5, progress=False), ValueError, "initial"),
        ("simulate(initial={'u': 5})", lambda: sim(box, initial={"u": 5}, progress=False), ValueError, "missing unit"),
        ("simulate(initial={'q': '1 m'})", lambda: sim(box, initial={"qq": "1 m"}, progress=False), ValueError, "qq"),
        ("simulate(p=[1, 2])", lambda: sim(box, p=[1, 2], progress=False), ValueError, "vector of"),
        ("simulate(p=nan vector)", lambda: sim(box, p=np.full(box.parameters.size, np.nan), progress=False),
         ValueError, "not finite"),
        ("simulate(p='x')", lambda: sim(box, p="x", progress=False), ValueError, "numbers"),
        ("simulate(p=, parameters=)", lambda: sim(box, p=box.parameter_values(), parameters={}, progress=False),
         ValueError, "not both"),
        ("simulate(parameters=[1, 2])", lambda: sim(box, parameters=[1, 2], progress=False), ValueError, "mapping"),
        ("simulate(parameters={5: 1})", lambda: sim(box, parameters={5: 1}, progress=False), ValueError, "names"),
        ("simulate(parameters={'nope': 1})", lambda: sim(box, parameters={"nope": 1}, progress=False), KeyError,
         "no parameter 'nope'"),
        ("parameters rudder.area -5", lambda: sim(turn, parameters={"rudder.area": -5.0}, progress=False),
         ValueError, "parameters['rudder.area']: expected a positive value"),
        ("parameters rudder.area nan", lambda: turn.parameter_values({"rudder.area": math.nan}), ValueError, "finite"),
        ("parameters rudder.area '120 m'", lambda: turn.parameter_values({"rudder.area": "120 m"}), ValueError,
         "cannot read '120 m'"),
        ("parameters t_R 2", lambda: turn.parameter_values({"rudder.t_R": 2}), ValueError, "[0, 0.99]"),
        ("parameters vessel.mass 0", lambda: box.parameter_values({"vessel.mass": 0.0}), ValueError, "positive"),
        ("parameters gravity -9.81", lambda: box.parameter_values({"environment.gravity": -9.81}), ValueError,
         "positive"),
        ("parameters True", lambda: turn.parameter_values({"rudder.area": True}), ValueError, "expected a number"),
        ("simulate(t_end=nan)", lambda: sim(box, t_end=math.nan, progress=False), ValueError, "finite"),
        ("simulate(t_end='1 m')", lambda: sim(box, t_end="1 m", progress=False), ValueError, "time"),
        ("simulate(t_end=-1)", lambda: sim(box, t_end=-1.0, progress=False), ValueError, "shorter than one"),
        ("simulate(dt=0)", lambda: sim(box, dt=0, progress=False), ValueError, "must be positive"),
        ("simulate(rtol=nan, dopri5)", lambda: sim(box, solver="dopri5", rtol=math.nan, progress=False), ValueError,
         "finite"),
        ("simulate(None)", lambda: sim(None, progress=False), ValueError, "ShipModel"),
        ("res.at('u', nan)", lambda: short_run.at("u", math.nan), ValueError, "finite time"),
        ("res.at('u', 0.123)", lambda: short_run.at("u", 0.123), KeyError, "not an output time"),
        ("res.at('nope', 0)", lambda: short_run.at("nope", 0.0), KeyError, "no state or output named 'nope'"),
        ("res['nope']", lambda: short_run["nope"], KeyError, "no state or output"),
        ("res[3]", lambda: short_run[3], KeyError, "named by text"),
        ("load_scenario(None)", lambda: shipsym.load_scenario(None), ValueError, "expected a file path"),
        ("load_scenario(5)", lambda: shipsym.load_scenario(5), ValueError, "expected a file path"),
        ("load_scenario(missing)", lambda: shipsym.load_scenario(SCENARIOS / "none.yaml"), ValueError, "no such"),
        ("overrides={5: 1}", lambda: shipsym.load_scenario(BOX, overrides={5: 1}), ValueError, "YAML paths"),
        ("overrides=[1]", lambda: shipsym.load_scenario(BOX, overrides=[1]), ValueError, "mapping"),
        ("overrides unknown path", lambda: shipsym.load_scenario(BOX, overrides={"vessel.nothing.x": 1}), ValueError,
         "vessel.nothing"),
        ("overrides bad value", lambda: shipsym.load_scenario(BOX, overrides={"vessel.mass": "heavy"}), ValueError,
         "vessel.mass"),
        ("ShipModel(None)", lambda: shipsym.ShipModel(None), ValueError, "expected a Scenario"),
        ("identify(xr.Dataset())", lambda: identify(xr.Dataset()), ValueError, "not a captive-test result"),
        ("identify(None)", lambda: identify(None), ValueError, "expected an xarray Dataset"),
        ("solve_equilibrium(speed=nan)", lambda: solve_equilibrium(turn, solve=("rpm",), speed=math.nan), ValueError,
         "finite target speed"),
        ("solve_equilibrium(speed='8 kn')", lambda: solve_equilibrium(turn, solve=("rpm",), speed="8 kn"), ValueError,
         "m/s"),
        ("solve_equilibrium(solve='flaps')", lambda: solve_equilibrium(turn, solve="flaps"), ValueError, "flaps"),
        ("solve_equilibrium(None)", lambda: solve_equilibrium(None), ValueError, "ShipModel"),
        ("self_propulsion_point(None)", lambda: self_propulsion_point(None, 7.0), ValueError, "ShipModel"),
        ("self_propulsion_point(speed=nan)", lambda: self_propulsion_point(turn, math.nan), ValueError,
         "finite target speed"),
        ("self_propulsion_point(speed='8 kn')", lambda: self_propulsion_point(turn, "8 kn"), ValueError, "m/s"),
        ("self_propulsion_point(speed=-1)", lambda: self_propulsion_point(turn, -1.0), ValueError, "positive"),
        ("self_propulsion_point(speed=1000)", lambda: self_propulsion_point(turn, 1000.0), ValueError,
         "no self-propulsion point at 1000 m/s"),
        ("linearisations(None)", lambda: linearisations(None), ValueError, "Equilibrium"),
        ("analyse_stability(None)", lambda: analyse_stability(None), ValueError, "Scenario"),
        ("compute_polar(None)", lambda: compute_polar(None), ValueError, "PolarSpec"),
        ("load_polar_spec(None)", lambda: load_polar_spec(None), ValueError, "file path"),
        ("run_programme(None)", lambda: run_programme(None), ValueError, "CaptiveSpec"),
        ("load_captive_spec(3.5)", lambda: load_captive_spec(3.5), ValueError, "file path"),
        ("indices(None)", lambda: indices(None), ValueError, "Dataset"),
        ("indices(xr.Dataset())", lambda: indices(xr.Dataset()), ValueError, "not a manoeuvre"),
    ]


CASE_NAMES = [c[0] for c in cases(*(None,) * 3)]


@pytest.mark.parametrize("name", CASE_NAMES)
def test_bad_arguments_raise_a_shipsym_error(name, box, turn, short_run):
    _, call, kind, words = next(c for c in cases(box, turn, short_run) if c[0] == name)
    with pytest.raises(ShipsymError) as info:
        call()
    assert isinstance(info.value, kind), type(info.value).__mro__
    assert words in str(info.value)


def test_values_with_units_are_accepted(box, turn):
    """t_end, dt and parameters take units as the YAML does."""
    a = shipsym.simulate(box, t_end="1 s", dt="0.01 s", solver="rk4", progress=False)
    b = shipsym.simulate(box, t_end=1.0, dt=0.01, solver="rk4", progress=False)
    np.testing.assert_array_equal(a.states, b.states)
    assert turn.parameter_values({"rudder.area": "120 m^2"})[turn.parameters.index("rudder.area")] == 120.0
    assert turn.parameter_values({"propeller.speed": "99 rpm"})[turn.parameters.index("propeller.speed")] == \
        pytest.approx(99 * np.pi / 30)


numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**30, 10**30),
                    st.sampled_from([0, -0.0, 1e-300, -1e-300, 1e308, -1e308]), st.text(max_size=12),
                    st.sampled_from(["1 s", "0 s", "-1 s", "nan s", "1 m", "15 kn", "1e9 s", "0.05 s"]),
                    st.none(), st.booleans(), st.lists(st.floats(), max_size=3))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(dt=numbers, rtol=numbers, t_end=numbers, area=numbers, at=numbers)
def test_random_arguments_raise_only_shipsym_errors(box, turn, short_run, dt, rtol, t_end, area, at):
    """Random and extreme values to the solvers, simulate, parameter overrides and res.at: each call either
    works or raises a ShipsymError; nothing else escapes (no TypeError, no hang: t_end beyond 20 s is skipped)."""
    calls = [lambda: RK4(dt=dt), lambda: Dopri5(rtol=rtol, atol=rtol), lambda: Cvodes(rtol=rtol),
             lambda: turn.parameter_values({"rudder.area": area}), lambda: short_run.at("x", at),
             lambda: solve_equilibrium(turn, solve=("rpm",), speed=area) if _finite(area) is None else None]
    if _finite(t_end) is None or _finite(t_end) <= 20:
        calls.append(lambda: shipsym.simulate(box, t_end=t_end, dt=dt if _finite(dt) and _finite(dt) >= 0.01 else None,
                                              solver="rk4", progress=False))
    for call in calls:
        try:
            call()
        except ShipsymError:
            pass


def _finite(value) -> float | None:
    """The value as a finite float if it is a plain number, else None."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def test_the_studies_are_on_the_public_api_and_import_on_first_use():
    """shipsym exports the studies (imported when first used: `import shipsym` does not load scipy's
    optimisers or xarray), and manoeuvre indices are keyed by identifiers."""
    import subprocess
    import sys

    code = ("import sys, shipsym; assert 'scipy.optimize' not in sys.modules and 'xarray' not in sys.modules, "
            "sorted(m for m in sys.modules if m.startswith(('scipy', 'xarray')));"
            "shipsym.solve_equilibrium; assert 'scipy.optimize' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)
    for name in ("manoeuvre_indices", "solve_equilibrium", "self_propulsion_point", "linearise", "analyse_stability",
                 "load_polar_spec",
                 "compute_polar", "load_captive_spec", "run_captive", "read_measured", "identify"):
        assert name in shipsym.__all__ and callable(getattr(shipsym, name)), name
    with pytest.raises(AttributeError):
        shipsym.no_such_name  # noqa: B018


def test_manoeuvre_indices_by_identifier(turn):
    res = shipsym.simulate(turn, t_end=600.0, solver="dopri5", progress=False)
    idx = shipsym.manoeuvre_indices(res)
    assert set(idx.values) == {"advance", "transfer", "tactical_diameter", "time_to_90", "time_to_180",
                               "speed_ratio"}
    assert 2.8 < idx["advance"] < 3.5 and idx.criteria["advance"] == (idx["advance"], 4.5, True)
    assert idx["advance"] == shipsym.manoeuvre_indices(res.to_dataset())["advance"]
    with pytest.raises(ShipsymError, match="no index 'advance / Lpp'"):
        idx["advance / Lpp"]


def _vessel_with_list_particulars(tmp_path):
    import yaml

    data = yaml.safe_load((SCENARIOS / "vessels" / "kvlcc2.yaml").read_text())
    data["particulars"] = [1, 2]
    path = tmp_path / "v.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_what_gave_tracebacks_is_one_shipsym_error(tmp_path, turn):
    """Each of these was a bare Python or CasADi traceback (ZeroDivisionError, a CasADi slice assertion,
    IsADirectoryError, AttributeError)."""
    from shipsym.analysis.sensitivity import sensitivities
    from shipsym.studies.vessel_check import check_vessel

    cases = {
        "check_vessel(speed=inf)": (lambda: check_vessel(SCENARIOS / "vessels" / "kvlcc2.yaml", math.inf),
                                    "--speed: expected a positive, finite speed"),
        "sensitivities(of=[])": (lambda: sensitivities(turn.scenario, [], ["rudder.area"]),
                                 "of: expected a list of at least one quantity"),
        "a vessel file whose particulars are a list": (lambda: check_vessel(_vessel_with_list_particulars(tmp_path),
                                                                            7.0),
                                                       "v.yaml: particulars: expected a mapping of keys; got a list"),
    }
    try:
        from shipsym.fmi.export import export_fmu

        (tmp_path / "a.fmu").mkdir()
        cases["export_fmu to a folder"] = (lambda: export_fmu(turn.scenario, tmp_path / "a.fmu"),
                                           "path: .*a.fmu is a folder; give a file name")
    except ImportError:
        pass
    for name, (call, message) in cases.items():
        with pytest.raises(ShipsymError, match=message):
            call()


def test_a_cross_check_folder_that_is_a_file_or_read_only_is_refused_before_the_build(tmp_path, capsys):
    from shipsym.cli import main

    afile = tmp_path / "afile"
    afile.write_text("x")
    readonly = tmp_path / "ro"
    readonly.mkdir()
    readonly.chmod(0o555)
    cases = [(afile, "--cross-check: {} is a file, not a folder")]
    if os.getuid() != 0:  # root writes anywhere
        cases.append((readonly, "--cross-check: cannot write in {}"))
    for folder, message in cases:
        out = tmp_path / "t.fmu"
        assert main(["fmu", str(SCENARIOS / "towed_box.yaml"), "-o", str(out), "--cross-check", str(folder)]) == 2
        err = capsys.readouterr().err
        assert message.format(folder) in err and "Traceback" not in err and not out.exists()


def test_the_checks_the_command_line_had_alone_are_the_apis():
    """`hydrodb build`'s limits and `stability`'s spiral options are checked by the API (naming the argument);
    the command line names its option for the same check (tests/test_bad_input_studies.py)."""
    from shipsym.errors import ScenarioError
    from shipsym.loading.bem import check_bem_grid

    headings = np.radians([0.0, 90.0])
    for args, match in (((2.0, 1.0, 31, headings, 40, 10), "omega_min/omega_max: expected 0 < min < max"),
                        ((0.1, 1.6, 0, headings, 40, 10), "n_omega: expected 1 to 500"),
                        ((0.1, 1.6, 31, headings, 1, 10), "stations: expected 2 to 1000"),
                        ((0.1, 1.6, 31, [np.nan], 40, 10), "headings: expected finite angles"),
                        ((0.1, 1.6, 31, headings, 1000, 1000), "stations/levels: about 2,000,000 panels")):
        with pytest.raises(ScenarioError, match=match):
            check_bem_grid(*args)
    sc = shipsym.load_scenario(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")
    with pytest.raises(ScenarioError, match=r"spiral_range: expected an angle in \(0, 35\] deg"):
        analyse_stability(sc, spiral=True, spiral_range=np.radians(40))
    with pytest.raises(ScenarioError, match="hold: expected a positive time"):
        analyse_stability(sc, spiral=True, hold=-5.0)
