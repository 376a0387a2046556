"""The command line: a run writes results and a figure; bad input gets one line, exit 2, no file."""
import shutil

import numpy as np
import pytest
import xarray as xr

from shipsym import __version__
from shipsym.cli import main
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import load_scenario

from .conftest import DATA, SCENARIOS


def test_run_writes_netcdf_csv_and_figure(tmp_path, capsys):
    out = tmp_path / "towed.nc"
    assert main(["run", str(SCENARIOS / "towed_box.yaml"), "-o", str(out), "--t-end", "20 s", "--csv",
                 str(tmp_path / "towed.csv")]) == 0
    assert out.is_file() and (tmp_path / "towed.png").stat().st_size > 10_000
    with xr.open_dataset(out) as ds:
        for name in "x y z phi theta psi u v w p q r qr qi qj qk".split():
            assert name in ds and "units" in ds[name].attrs
        for c in "XYZKMN":
            assert f"extra_force_{c}" in ds and f"damping_{c}" in ds
        assert {"mu_x", "mu_y", "mu_phi", "mu_psi"} <= set(ds.data_vars)
        assert ds.attrs["shipsym_version"] == __version__
        assert "towed_box" in ds.attrs["scenario"]
        assert float(ds.time[-1]) == pytest.approx(20.0)
        # the run's parameters by name, with their units (not by position in an attribute)
        rate = ds.parameter_values.sel(parameter="forcing.x.rate")
        assert float(rate) == pytest.approx(load_scenario(SCENARIOS / "towed_box.yaml").forcing.motions[0].rate)
        assert str(ds.parameter_unit.sel(parameter="forcing.x.rate").values) == "m/s"
        assert str(ds.parameter_unit.sel(parameter="hydrostatics.waterplane_area").values) == "m^2"
        assert "parameter_names" not in ds.attrs
    header = (tmp_path / "towed.csv").read_text().splitlines()[0]
    assert header.startswith("time [s],x [m]")
    assert main(["plot", str(out), "-o", str(tmp_path / "fig.png")]) == 0


def _bad(tmp_path, old, new, extra_files=()):
    text = (SCENARIOS / "towed_box.yaml").read_text()
    assert old in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(old, new, 1))
    for f in extra_files:
        shutil.copy(DATA / f, tmp_path / f)
    return path


BAD_INPUTS = [
    ("misspelt key", "vessel:", "vesel:", "vesel: unknown key; did you mean 'vessel'?"),
    ("missing field", "  mass: 1025 t\n", "", "vessel.mass: missing required field"),
    ("wrong unit", "mass: 1025 t", "mass: 1025 m", "vessel.mass: wrong unit"),
    ("missing unit", "mass: 1025 t", "mass: 1025000", "vessel.mass: missing unit"),
    ("non-positive mass", "mass: 1025 t", "mass: -5 t", "vessel.mass: mass must be positive"),
    ("inertia not positive definite", "radii_of_gyration: {kxx: 3.5 m, kyy: 6 m, kzz: 6.5 m}",
     "inertia: {Ixx: 1e6 kg*m^2, Iyy: 1e6 kg*m^2, Izz: 1e6 kg*m^2, Ixy: 2e6 kg*m^2}",
     "vessel.inertia: inertia tensor is not positive definite"),
    ("DOF forced twice", "    psi: {motion: constant, value: 15 deg}\n",
     "    psi: {motion: constant, value: 15 deg}\n    psi: {motion: constant, value: 10 deg}\n",
     "forcing.dofs.psi: given twice"),
    ("T_tau_mu of wrong length", "[force_x, force_y, moment_k, moment_n]",
     "[force_x, force_y, moment_k, {vector: [0, 0, 0, 0, 1]}]", "forcing.extra_force[3].vector: expected a 6-vector"),
    ("non-monotonic CSV time", "psi: {motion: constant, value: 15 deg}",
     "psi: {motion: table, file: psi_nonmonotonic.csv, value_unit: deg}",
     "forcing.dofs.psi.file: psi_nonmonotonic.csv: time column not strictly increasing at data row 3"),
    ("unknown force model", "model: linear_damping", "model: linear_dampin", "forces[2].model: unknown force model"),
    ("paper's literal Eq. 39", "[force_x, force_y, moment_k, moment_n]", "[force_x, force_y, moment_k, moment_m]",
     "the motion of forced DOF(s) psi cannot be achieved; T_tau_mu column 4 (moment_m) acts along the free DOF theta"),
]


@pytest.mark.parametrize("case, old, new, message", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_bad_input_one_line_exit_2_no_output(tmp_path, capsys, case, old, new, message):
    path = _bad(tmp_path, old, new, extra_files=["psi_nonmonotonic.csv"])
    out = tmp_path / "out.nc"
    assert main(["run", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert message in err and "Traceback" not in err
    assert list(tmp_path.glob("out*")) == [] and not list(tmp_path.glob(".out*"))


def test_tabulated_motion_is_interpolated_with_two_derivatives(tmp_path):
    path = _bad(tmp_path, "psi: {motion: constant, value: 15 deg}",
                "psi: {motion: table, file: psi_table.csv, value_unit: deg}", extra_files=["psi_table.csv"])
    model = ShipModel(load_scenario(path))
    p = model.parameter_values()
    w = 2 * np.pi / 60
    for t in (7.3, 22.0, 41.7):
        xi, xi_dot = (v.full().ravel() for v in model.prescribed(t, p))
        assert xi[5] == pytest.approx(np.radians(15 + 3 * np.sin(w * t)), abs=2e-5)
        assert xi_dot[5] == pytest.approx(np.radians(3 * w * np.cos(w * t)), abs=2e-5)


def test_a_built_in_command_skips_the_plug_in_entry_points():
    """`shipsym run` does not read the installed packages' entry points (60-80 ms at every start); `shipsym ocp`,
    which the ocp package adds, and `shipsym --help` do."""
    from shipsym.cli import parser_for

    def commands(parser):
        return set(next(a for a in parser._subparsers._group_actions if a.dest == "command").choices)

    assert "ocp" not in commands(parser_for(["run", "x.yaml", "--no-plot"]))
    assert {"ocp", "rudder-design"} <= commands(parser_for(["ocp", "x.yaml"]))
    assert {"ocp", "run"} <= commands(parser_for(["--help"]))
