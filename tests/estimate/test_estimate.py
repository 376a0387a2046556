"""Vessel files estimated from main particulars: each regression against a hand computation for the KVLCC2
(Lpp 320 m, B 58 m, d 20.8 m, C_b 0.81), the estimate beside the captive coefficients (Yasukawa & Yoshimura
2015), and the estimated model's manoeuvres beside the captive model's."""
import math
import warnings
from dataclasses import replace
from pathlib import Path

import pytest

from shipsym.cli import main
from shipsym.estimate import regressions as R
from shipsym.estimate.particulars import read_particulars
from shipsym.estimate.vessel import EstimateWarning, estimate_vessel, vessel_file_text

ROOT = Path(__file__).resolve().parents[2]
PARTICULARS = ROOT / "scenarios/vessels/kvlcc2_particulars.yaml"

# the KVLCC2's ratios, by hand: d/L = 0.065, k = 2 d/L = 0.13, B/L = 0.18125, C_b B/L = 0.1468125,
# d/B = 0.358621, C_b B/d = 2.258654, m' = 2 C_b B/L = 0.293625
KV = read_particulars(PARTICULARS)


def test_particulars_of_the_kvlcc2():
    assert KV.lpp == 320 and KV.beam == 58 and KV.draught == pytest.approx(20.8)
    assert KV.block_coefficient == pytest.approx(0.81)
    assert KV.service_speed == pytest.approx(15.5 * 1852 / 3600)
    assert R.mass_coefficient(KV) == pytest.approx(0.293625)


@pytest.mark.parametrize("function, expected", [
    # pi 0.065 (1 + 0.16 2.258654 - 5.1 0.18125^2) = 0.204204 (1 + 0.361385 - 0.167544)
    (R.sway_added_mass_clarke, 0.204204 * 1.193841),
    # 0.204204 (0.083333 + 0.017 2.258654 - 0.33 0.18125)
    (R.yaw_added_inertia_clarke, 0.204204 * (0.083333 + 0.038397 - 0.059813)),
    (R.surge_added_mass, 0.05 * 0.293625),
    (R.wake_fraction_taylor, 0.355),
    # Lambda = 15.8^2 / 112.5 = 2.219022; 6.13 Lambda / (Lambda + 2.25)
    (R.rudder_lift_gradient_fujii, 6.13 * 2.219022 / 4.469022),
    (R.waterplane_coefficient, 2.62 / 3),
    (R.midship_coefficient_kerlen, 1.006 - 0.0056 * 0.81**-3.56),
])
def test_one_value_regressions_by_hand(function, expected):
    assert function(KV).value == pytest.approx(expected, rel=5e-5)  # hand values to 6 digits


def test_kijima_linear_derivatives_by_hand():
    est = R.linear_derivatives_kijima(KV, m_x=0.0146813)
    assert est["Y_v"].value == pytest.approx(-(math.pi / 2 * 0.13 + 1.4 * 0.1468125), rel=1e-6)  # -0.409741
    assert est["Y_r"].value == pytest.approx(0.293625 + 0.0146813 - 1.5 * 0.1468125, rel=1e-5)
    assert est["N_v"].value == pytest.approx(-0.13)
    assert est["N_r"].value == pytest.approx(-(0.54 * 0.13 - 0.13**2))


def test_kijima_trim_correction_by_hand():
    """1 m by the stern on 20.8 m: tau' = 1/20.8; Y'_v (1 + 0.67 tau'), N'_r (1 + 0.3 tau'), N'_v (1 - 0.27
    tau' / l_beta) with l_beta = 0.13 / 0.409741."""
    trimmed = replace(KV, draught_fore=20.3, draught_aft=21.3)
    tau = 1 / 20.8
    even, est = R.linear_derivatives_kijima(KV, 0.0), R.linear_derivatives_kijima(trimmed, 0.0)
    assert est["Y_v"].value == pytest.approx(even["Y_v"].value * (1 + 0.67 * tau))
    assert est["N_r"].value == pytest.approx(even["N_r"].value * (1 + 0.3 * tau))
    assert est["N_v"].value == pytest.approx(-0.13 * (1 - 0.27 * tau / (0.13 / 0.409741)), rel=1e-5)
    assert est["Y_r"].value == pytest.approx(0.293625 - 1.5 * 0.1468125 * (1 + 0.8 * tau), rel=1e-5)


def test_clarke_linear_derivatives_by_hand():
    est = R.linear_derivatives_clarke(KV)
    s = math.pi * 0.065
    assert est["Y_v"].value == pytest.approx(-s * (1 + 0.4 * 2.258654), rel=1e-5)  # -0.38869
    assert est["N_v"].value == pytest.approx(-s * (0.5 + 2.4 * 0.065), rel=1e-6)
    assert est["N_r"].value == pytest.approx(-s * (0.25 + 0.039 / 0.358621 - 0.56 * 0.18125), rel=1e-5)
    assert est["Y_r"].value == pytest.approx(-s * (-0.5 + 2.2 * 0.18125 - 0.08 / 0.358621), rel=1e-5)


def test_kijima_nonlinear_derivatives_by_hand():
    est = R.nonlinear_derivatives_kijima(KV)
    assert est["Y_vav"].value == pytest.approx(-(2.5 * 0.358621 * 0.19 + 0.5), rel=1e-5)
    assert est["Y_vrr"].value == pytest.approx(-5.95 * 0.358621 * 0.19, rel=1e-5)
    assert est["N_vvr"].value == pytest.approx(-(57.5 * 0.1468125**2 - 18.4 * 0.1468125 + 1.6), rel=1e-5)
    assert est["N_rar"].value == pytest.approx(0.5 * 0.1468125 - 0.09, rel=1e-5)


def test_interaction_by_hand():
    est = R.interaction_kijima(KV)
    assert est["t_R"].value == pytest.approx(1 - (0.28 * 0.81 + 0.55))
    assert est["a_H"].value == pytest.approx(0.627 * 0.81 - 0.153)
    assert est["gamma_R_positive"].value == pytest.approx(2.06 * 0.1468125 + 0.14)


#: Yasukawa & Yoshimura (2015), captive model tests of the KVLCC2 (scenarios/vessels/kvlcc2.yaml)
CAPTIVE = {"m_y": 0.223, "J_z": 0.011, "Y_v": -0.315, "N_v": -0.137, "N_r": -0.049, "Y_r": 0.083}


def test_estimate_beside_the_captive_coefficients():
    """The regressions land within 35 % of the KVLCC2's captive values for the linear terms and added masses;
    Kijima's sway derivative is 30 % larger in magnitude (the database's full hulls are more course-stable than
    the KVLCC2, which is near the database's C_b B/L limit of 0.155)."""
    v = estimate_vessel(KV)
    for key, captive in CAPTIVE.items():
        est = v.value(f"models.mmg_hull.{key}")
        assert math.copysign(1, est) == math.copysign(1, captive), key
        assert abs(est / captive - 1) < 0.35, (key, est, captive)
    assert v.value("models.mmg_hull.Y_v") / CAPTIVE["Y_v"] == pytest.approx(1.30, abs=0.01)


def test_the_gm_estimate_is_close_to_the_kvlcc2s():
    v = estimate_vessel(KV)
    assert v.value("models.linear_hydrostatics.gm_transverse") == pytest.approx(5.71, rel=0.12)
    assert v.value("models.linear_hydrostatics.waterplane_area") == pytest.approx(16160, rel=0.01)


def test_particulars_outside_the_database_warn_naming_them():
    full = replace(KV, volume=0.88 * KV.lpp * KV.beam * KV.draught)
    with pytest.warns(EstimateWarning, match=r"C_b = 0\.88 \(0\.5 … 0\.83\)"):
        v = estimate_vessel(full)
    assert any("C_b = 0.88" in w for w in v.warnings)
    assert "# WARNING: Kijima et al. (1990): C_b = 0.88" in vessel_file_text(v)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        estimate_vessel(KV)  # the KVLCC2 is inside


def test_committed_estimate_is_the_generated_one():
    """scenarios/vessels/kvlcc2_estimated.yaml is `shipsym vessel estimate kvlcc2_particulars.yaml`."""
    assert (ROOT / "scenarios/vessels/kvlcc2_estimated.yaml").read_text() == vessel_file_text(estimate_vessel(KV))


def test_estimate_command_writes_a_loadable_vessel(tmp_path, capsys):
    out = tmp_path / "v.yaml"
    assert main(["vessel", "estimate", str(PARTICULARS), "-o", str(out), "--method", "clarke"]) == 0
    text = out.read_text()
    assert "method clarke" in text and "Y_v: -0.38" in text
    from shipsym.loading.scenario_file import load_scenario

    scenario = (ROOT / "scenarios/kvlcc2_estimated_turning_35_stbd.yaml").read_text().replace(
        "vessels/kvlcc2_estimated.yaml", str(out))
    (tmp_path / "s.yaml").write_text(scenario)
    sc = load_scenario(tmp_path / "s.yaml")
    assert sc.force("mmg_hull").inputs.coef["Y_vav"] == pytest.approx(-0.670345, rel=1e-5)


def test_bad_particulars_name_file_key_and_line(tmp_path, capsys):
    bad = tmp_path / "p.yaml"
    bad.write_text(PARTICULARS.read_text().replace("kg: 18.6 m", "kg: 18.6 kg"))
    out = tmp_path / "v.yaml"
    assert main(["vessel", "estimate", str(bad), "-o", str(out)]) == 2
    line = next(k + 1 for k, t in enumerate(bad.read_text().splitlines()) if t.startswith("kg:"))
    assert f"p.yaml:{line}: kg: wrong unit" in capsys.readouterr().err
    assert not out.exists()
    bad.write_text(PARTICULARS.read_text().replace("beam:", "beem:"))
    assert main(["vessel", "estimate", str(bad), "-o", str(out)]) == 2
    assert "beem: unknown key; did you mean 'beam'?" in capsys.readouterr().err


@pytest.mark.parametrize("old, new, message", [
    ("beam: 58 m", "beam: 580 m", "beam: gives L/B = 0.552; no ship has it outside 2 … 15"),
    ("draught: 20.8 m", "draught: 208 m", "beam: gives B/d = 0.279"),
    ("diameter: 9.86 m", "diameter: 98.6 m", "propeller.diameter: gives propeller diameter / aft draught = 4.74"),
    ("area: 112.5 m^2", "area: 112.5 cm^2", "rudder.area: gives rudder area / (Lpp d) = 1.69e-06"),
])
def test_absurd_particulars_are_refused(tmp_path, capsys, old, new, message):
    """Proportions no ship has are a mistake (a unit, a swapped key): refused, not only warned."""
    bad = tmp_path / "p.yaml"
    bad.write_text(PARTICULARS.read_text().replace(old, new))
    assert main(["vessel", "estimate", str(bad), "-o", str(tmp_path / "v.yaml")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "v.yaml").exists()


@pytest.mark.parametrize("name, captive, estimated", [
    ("turning_35_stbd", {"tactical_diameter": 3.11, "advance": 3.08}, {"tactical_diameter": 4.03, "advance": 3.95}),
    ("zigzag_10_stbd", {"first_overshoot": 5.03, "second_overshoot": 13.97},
     {"first_overshoot": 3.57, "second_overshoot": 5.34}),
    ("zigzag_20_stbd", {"first_overshoot": 10.62}, {"first_overshoot": 7.79}),
])
def test_estimated_model_manoeuvres_beside_the_captive_models(name, captive, estimated):
    """The estimated model turns wider and overshoots less than the captive one: its larger |Y'_v| and N'_r
    (Kijima's database) make it more course-stable. Values as run today (the report tables them with the
    free-running data)."""
    from shipsym.analysis.manoeuvres import indices
    from shipsym.core.model import ShipModel
    from shipsym.loading.scenario_file import load_scenario
    from shipsym.solvers.simulate import simulate

    for prefix, expected in (("kvlcc2", captive), ("kvlcc2_estimated", estimated)):
        sc = load_scenario(ROOT / f"scenarios/{prefix}_{name}.yaml")
        values = indices(simulate(ShipModel(sc), progress=False).to_dataset()).values
        for key, value in expected.items():
            assert values[key] == pytest.approx(value, abs=0.01), (prefix, key)
