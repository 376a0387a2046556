"""WAMIT .1/.3fk/.3sc reader: hand-written records, and the committed KVLCC2 database round-tripped through
Capytaine's own WAMIT exporter (an independent writer of the format)."""
import sys

import numpy as np
import pytest
import xarray as xr

from shipsym.cli import main
from shipsym.errors import ScenarioError
from shipsym.hydro.hydrodb import merge_complex, read_database, write_plain
from shipsym.hydro.wamit import read_wamit

from ..conftest import SCENARIOS

DB = SCENARIOS / "hydrodb" / "kvlcc2.nc"


def _write(tmp_path, name, text):
    (tmp_path / name).write_text(text)


def test_hand_written_records_are_dimensionalised_and_conjugated(tmp_path):
    rho, g, L = 1000.0, 9.8, 2.0
    # heave-heave (k = 3), roll-sway (k = 4) and pitch-pitch (k = 5) at T = 2 pi (omega = 1), and the limits
    _write(tmp_path, "b.1", "-1.0 3 3 0.9\n 0.0 3 3 0.4\n6.283185307179586 3 3 0.5 0.25\n"
                            "6.283185307179586 4 2 0.1 0.2\n6.283185307179586 5 5 0.3 0.05\n")
    _write(tmp_path, "b.3fk", "6.283185307179586 90.0 3 1.0 90.0 0.0 1.0\n6.283185307179586 90.0 4 2.0 0.0 2.0 0.0\n")
    _write(tmp_path, "b.3sc", "6.283185307179586 90.0 2 0.5 0.0 0.5 0.0\n")
    ds = read_wamit(tmp_path / "b", rho=rho, g=g, length=L)
    np.testing.assert_allclose(ds.omega.values, [0.0, 1.0, np.inf])
    A, B = ds.added_mass.sel(omega=1.0), ds.radiation_damping.sel(omega=1.0)
    assert float(A.sel(influenced_dof="Heave", radiating_dof="Heave")) == pytest.approx(0.5 * rho * L**3)
    assert float(B.sel(influenced_dof="Heave", radiating_dof="Heave")) == pytest.approx(0.25 * rho * L**3 * 1.0)
    assert float(A.sel(influenced_dof="Roll", radiating_dof="Sway")) == pytest.approx(0.1 * rho * L**4)
    assert float(B.sel(influenced_dof="Pitch", radiating_dof="Pitch")) == pytest.approx(0.05 * rho * L**5)
    assert float(ds.added_mass.sel(omega=0.0, influenced_dof="Heave", radiating_dof="Heave")) == pytest.approx(
        0.9 * rho * L**3
    )
    assert float(ds.added_mass.sel(omega=np.inf, influenced_dof="Heave", radiating_dof="Heave")) == pytest.approx(
        0.4 * rho * L**3
    )
    fk = ds.Froude_Krylov_force.sel(omega=1.0).isel(wave_direction=0)
    # WAMIT's i (e^{+i omega t}) is Capytaine's -i; moments carry one more L
    assert complex(fk.sel(influenced_dof="Heave")) == pytest.approx(-1j * rho * g * L**2)
    assert complex(fk.sel(influenced_dof="Roll")) == pytest.approx(2.0 * rho * g * L**3)
    assert ds.wave_direction.values[0] == pytest.approx(np.pi / 2)


def test_kvlcc2_database_round_trips_through_capytaines_wamit_export(tmp_path):
    cpt = pytest.importorskip("capytaine")
    from capytaine.io.xarray import merge_complex_values
    from capytaine.io.wamit import export_to_wamit

    with xr.open_dataset(DB) as raw:
        original = merge_complex_values(raw.load())
    export_to_wamit(original, str(tmp_path / "kvlcc2"), exports=("1", "3fk", "3sc"))
    assert cpt is not None
    ds = read_wamit(tmp_path / "kvlcc2", rho=float(original.rho), g=float(original.g))
    write_plain(ds, tmp_path / "from_wamit.nc")
    a, b = read_database(DB), read_database(tmp_path / "from_wamit.nc")
    np.testing.assert_allclose(b.omega, a.omega, rtol=1e-6)
    np.testing.assert_allclose(b.heading, a.heading, atol=1e-6)
    # Capytaine's exporter writes the radiating DOF as WAMIT's I, where WAMIT's A_ij is the force in mode i due
    # to motion in mode j; the theory makes A and B symmetric, so compare the symmetric parts (the BEM's
    # asymmetry is a few per cent of some couplings), to the exporter's 7 significant digits
    def sym(M):
        return 0.5 * (M + np.swapaxes(M, -1, -2))

    for name in ("added_mass", "damping", "added_mass_inf", "added_mass_zero"):
        x, y = sym(getattr(a, name)), sym(getattr(b, name))
        scale = np.max(np.abs(x), axis=0) if x.ndim == 3 else np.abs(x)
        np.testing.assert_allclose(y, x, rtol=1e-5, atol=1e-5 * np.max(scale))
        np.testing.assert_allclose(np.diagonal(y, axis1=-2, axis2=-1), np.diagonal(x, axis1=-2, axis2=-1), rtol=1e-5)
    for name in ("froude_krylov", "diffraction"):
        x, y = getattr(a, name), getattr(b, name)
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-5 * np.max(np.abs(x)))


def test_database_reading_needs_no_capytaine(monkeypatch):
    monkeypatch.setitem(sys.modules, "capytaine", None)  # import capytaine now raises ImportError
    monkeypatch.setitem(sys.modules, "capytaine.io.xarray", None)
    db = read_database(DB)
    with xr.open_dataset(DB) as raw:
        merged = merge_complex(raw.load())
    assert np.iscomplexobj(merged.diffraction_force.values)
    assert db.diffraction.shape == (31, 7, 6)


def test_a_total_only_wamit_run_is_refused_with_the_reason(tmp_path, capsys):
    _write(tmp_path, "c.1", "6.28 3 3 0.5 0.25\n")
    _write(tmp_path, "c.3", "6.28 0.0 3 1.0 0.0 1.0 0.0\n")
    with pytest.raises(ScenarioError, match=r"missing WAMIT file.*c\.3fk.*scattering part"):
        read_wamit(tmp_path / "c")
    assert main(["hydrodb", "convert", str(tmp_path / "c"), "-o", str(tmp_path / "c.nc")]) == 2
    assert "missing WAMIT file" in capsys.readouterr().err
    assert not (tmp_path / "c.nc").exists()


def test_convert_command_writes_a_database_the_force_models_read(tmp_path, capsys):
    _write(tmp_path, "d.1", "0.0 3 3 0.4\n6.283185307179586 3 3 0.5 0.25\n3.141592653589793 3 3 0.45 0.3\n")
    for ext in (".3fk", ".3sc"):
        _write(
            tmp_path, "d" + ext, "6.283185307179586 0.0 3 1.0 0.0 1.0 0.0\n3.141592653589793 0.0 3 0.8 0.0 0.8 0.0\n"
        )
    out = tmp_path / "d.nc"
    assert main(["hydrodb", "convert", str(tmp_path / "d"), "-o", str(out), "--ulen", "10 m"]) == 0
    db = read_database(out)
    np.testing.assert_allclose(db.omega, [1.0, 2.0])
    assert db.added_mass[0, 2, 2] == pytest.approx(0.5 * 1025 * 1000)
    assert db.added_mass_inf[2, 2] == pytest.approx(0.4 * 1025 * 1000)
    # heave in shipsym's axes (z down) has the opposite sign of WAMIT's (z up)
    assert db.froude_krylov[0, 0, 2] == pytest.approx(-1.0 * 1025 * 9.81 * 100)
    assert "2 frequencies" in capsys.readouterr().out
