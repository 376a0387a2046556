"""Outputs written all or none, read back checked, with the attributes every result file carries."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from shipsym.io.files import OutputError, checked_output, write_all
from shipsym.io.results import (csv_writer, parameters_of, read_results, result_attributes, simulation_dataset,
                                simulation_netcdf_writer)


def test_write_all_writes_all_or_none(tmp_path):
    """A failing second writer leaves neither file, nor a temporary one; two good writers leave both."""
    def good(tmp: str) -> None:
        Path(tmp).write_text("ok")

    def bad(tmp: str) -> None:
        raise OSError(5, "Input/output error")

    with pytest.raises(OutputError, match="b.txt: could not write it"):
        write_all([(tmp_path / "a.txt", good), (tmp_path / "b.txt", bad)])
    assert not list(tmp_path.iterdir())
    assert write_all([(tmp_path / "a.txt", good), (tmp_path / "b.txt", good)]) == [tmp_path / "a.txt",
                                                                                    tmp_path / "b.txt"]
    assert (tmp_path / "a.txt").read_text() == "ok" and not list(tmp_path.glob(".*.tmp"))


def test_checked_output_refuses_a_folder_and_another_suffix(tmp_path):
    (tmp_path / "d.nc").mkdir()
    with pytest.raises(OutputError, match="is a folder"):
        checked_output(tmp_path / "d.nc", "-o", ".nc")
    with pytest.raises(OutputError, match="expected a .nc file"):
        checked_output(tmp_path / "r.csv", "-o", ".nc")
    assert checked_output(tmp_path / "new" / "r.nc", "-o", ".nc") == tmp_path / "new" / "r.nc"
    assert (tmp_path / "new").is_dir()


def test_a_run_round_trips_through_netcdf_and_csv(towed_box, tmp_path):
    """The run's dataset written and read back: same values, units and result attributes; the CSV header
    names each column with its unit."""
    from shipsym.solvers.simulate import simulate

    res = simulate(towed_box, t_end=1.0, progress=False)
    ds = simulation_dataset(res)
    for key in ("title", "software", "shipsym_version", "casadi_version", "scenario", "conventions",
                "defaults_taken"):
        assert key in ds.attrs, key
    write_all([(tmp_path / "r.nc", lambda tmp: ds.to_netcdf(tmp)), (tmp_path / "r.csv", csv_writer(ds))])
    back = read_results(tmp_path / "r.nc")
    np.testing.assert_array_equal(back["psi"].values, res["psi"])
    assert back["u"].attrs["units"] == "m/s"
    header = (tmp_path / "r.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time [s]" and "u [m/s]" in header
    rows = np.loadtxt(tmp_path / "r.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(rows[:, header.index("u [m/s]")], res["u"], rtol=1e-9)


def test_the_direct_netcdf_writer_writes_the_file_xarray_writes(towed_box, tmp_path):
    """`shipsym run` writes its NetCDF without xarray: read back, it is identical to the dataset written by xarray
    (values, NaN as NaN, units, long names, every global attribute, the parameter vector), with each variable's
    attributes (the fill value too) as xarray writes them."""
    import netCDF4

    from shipsym.solvers.simulate import simulate

    res = simulate(towed_box, t_end=1.0, progress=False)
    res.outputs[3, 0] = np.nan  # a missing value must come back as one
    write_all([(tmp_path / "direct.nc", simulation_netcdf_writer(res)),
               (tmp_path / "xarray.nc", lambda tmp: simulation_dataset(res).to_netcdf(tmp))])
    with xr.open_dataset(tmp_path / "direct.nc") as direct, xr.open_dataset(tmp_path / "xarray.nc") as reference:
        xr.testing.assert_identical(direct.load(), reference.load())
        assert np.isnan(direct[res.model.channels[0].name].values[3])
        np.testing.assert_array_equal(direct["parameter_values"].values, res.p)
        assert parameters_of(direct)["forcing.x.rate"] == res.p[res.model.parameters["forcing.x.rate"].index]
        assert list(direct["parameter_unit"].values[:2]) == ["kg", "m"]  # vessel.mass, vessel.cog[0]
    with netCDF4.Dataset(tmp_path / "direct.nc") as a, netCDF4.Dataset(tmp_path / "xarray.nc") as b:
        assert set(a.variables) == set(b.variables) and a.data_model == b.data_model
        for name in a.variables:
            assert a[name].ncattrs() == b[name].ncattrs(), name


def test_reading_a_netcdf_that_is_not_a_result_names_it(tmp_path):
    xr.Dataset({"a": ("t", np.zeros(3))}).to_netcdf(tmp_path / "other.nc")
    with pytest.raises(OutputError, match="is not a shipsym results file"):
        read_results(tmp_path / "other.nc")


def test_result_attributes_name_the_kind_and_take_more():
    attrs = result_attributes("OCP", "case", "name: case\n", iterations=12)
    assert attrs["title"] == "shipsym OCP: case" and attrs["scenario"] == "name: case\n" and attrs["iterations"] == 12


def test_a_renamed_rudder_keeps_its_indices_and_its_figure_panel():
    """Studies and figures find the rudder by kind (the result's force_models attribute), not by the name
    'rudder': the same turn with the rudder named 'main_rudder' has the same indices and a rudder panel."""
    from shipsym import ShipModel, manoeuvre_indices
    from shipsym.io.plotting import run_figure
    from shipsym.loading.scenario_file import load_edited
    from shipsym.solvers.simulate import simulate

    path = Path(__file__).resolve().parents[2] / "scenarios" / "kvlcc2_turning_35_stbd.yaml"
    runs = {}
    for name in ("rudder", "main_rudder"):
        sc = load_edited(path, add={"forces.rudder.name": name}) if name != "rudder" else load_edited(path)
        res = simulate(ShipModel(sc), progress=False)
        runs[name] = res.to_dataset()
        assert f"{name}_delta" in runs[name] and runs[name].attrs["force_models"].count(":rudder") == 1
    a, b = (manoeuvre_indices(ds) for ds in runs.values())
    assert a.values == pytest.approx(b.values, rel=1e-12)
    labels = [ax.get_ylabel() for ax in run_figure(runs["main_rudder"]).axes]
    assert "rudder δ [deg]" in labels and "x / Lpp (North)" in labels  # the rudder panel, and the track
