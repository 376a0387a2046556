"""PMM added masses: frequency-dependent with radiation memory (and equal to the BEM database's A(w) at the
PMM frequency), constant without it (issue 12)."""
import numpy as np
import pytest
import xarray as xr
import yaml

from shipsym.captive.identify import identify
from shipsym.captive.programme import load_captive_spec
from shipsym.captive.run import run_programme

from ..conftest import SCENARIOS, study_file

FREQUENCIES = [1, 4, 8, 12, 16]


@pytest.fixture(scope="module")
def radiation_pmm(tmp_path_factory):
    path = study_file(tmp_path_factory.mktemp("pmm"), "kvlcc2_captive_radiation.yaml", replace={"tests": [
        {"type": "pure_sway", "amplitude": 0.005, "frequency": FREQUENCIES},
        {"type": "pure_yaw", "amplitude": "2 deg", "frequency": FREQUENCIES}]})
    return run_programme(load_captive_spec(path))


def test_added_masses_follow_the_bem_database_with_radiation_memory(radiation_pmm):
    ds = radiation_pmm
    ident = identify(ds, hull=False, rudder=False)
    db = xr.open_dataset(SCENARIOS / "hydrodb" / "kvlcc2.nc")
    L, d, rho, U = ds.attrs["lpp"], ds.attrs["draught"], ds.attrs["water_density"], float(ds["speed"][0])
    omega = db["omega"].values[:-1]  # the last is infinity
    for name, dof, scale in (("m_y", "Sway", 0.5 * rho * L**2 * d), ("J_z", "Yaw", 0.5 * rho * L**4 * d)):
        A = db["added_mass"].sel(influenced_dof=dof, radiating_dof=dof).values[:-1]
        pairs = ident.added_mass_by_frequency[name]
        assert [w for w, _ in pairs] == FREQUENCIES
        pmm = np.array([m for _, m in pairs])
        bem = np.interp(np.array(FREQUENCIES) * U / L, omega, A) / scale
        assert pmm == pytest.approx(bem, rel=0.05), name  # the state-space fit of the memory, within 5 %
        assert np.ptp(pmm) > 0.3 * pmm.min(), name  # and it does depend on the frequency


def test_added_masses_are_constant_without_radiation_memory(tmp_path):
    path = study_file(tmp_path, "kvlcc2_captive.yaml", replace={"tests": [
        {"type": "pure_sway", "amplitude": 0.02, "frequency": [0.5, 2.0, 4.0]},
        {"type": "pure_yaw", "amplitude": "4 deg", "frequency": [0.5, 2.0, 4.0]}]})
    ident = identify(run_programme(load_captive_spec(path)), hull=False, rudder=False)
    vessel = yaml.safe_load((SCENARIOS / "vessels" / "kvlcc2.yaml").read_text())["models"]["mmg_hull"]
    for name in ("m_y", "J_z"):
        m = np.array([v for _, v in ident.added_mass_by_frequency[name]])
        assert m == pytest.approx(vessel[name], rel=1e-4), name
        assert np.ptp(m) < 1e-6 * m.max(), name
