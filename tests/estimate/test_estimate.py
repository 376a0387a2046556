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


def test_the_kvlcc2_is_outside_only_the_fine_hulls_surge_regression():
    """The KVLCC2 is inside Kijima's database; the surge derivatives come from Yoshimura & Masumoto's fine hulls
    (no full-hull regression for them among the sources), which the warning names with the keys it gave."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        v = estimate_vessel(KV)
    assert [str(w.message) for w in caught] == list(v.warnings) == [
        "Yoshimura & Masumoto (2011/2012): C_b = 0.81 (0.51 … 0.65) outside the regression's database (used for "
        "X_vv, X_vr, X_rr, X_vvvv)"]


# an S175-like container ship (scenarios/vessels/s175_particulars.yaml), by hand: L/B = 6.889764,
# C_b B/L = 0.0830217, k = 2 d/L = 0.1085714, 1 - C_b = 0.428, w_P0 = 0.5 C_b - 0.05 = 0.236
S175 = read_particulars(ROOT / "scenarios/vessels/s175_particulars.yaml")


def test_yoshimura_masumoto_regressions_by_hand():
    cubic = R.cubic_derivatives_yoshimura(S175)
    assert cubic["Y_vvv"].value == pytest.approx(-(0.185 * 6.889764 + 0.48), rel=1e-6)  # -1.754606
    assert cubic["Y_vrr"].value == pytest.approx(-(0.26 * 0.428 * 6.889764 + 0.11), rel=1e-6)  # -0.876694
    assert cubic["N_vvv"].value == pytest.approx(0.39468 - 0.66)
    assert cubic["N_vvr"].value == pytest.approx(1.55 * 0.0830217 - 0.76, rel=1e-6)  # -0.631316
    assert cubic["N_vrr"].value == pytest.approx(-0.075 * 0.428 * 6.889764 + 0.098, rel=1e-5)  # -0.123161
    assert cubic["N_rrr"].value == pytest.approx(0.25 * 0.0830217 - 0.056, rel=1e-5)  # -0.0352446
    linear = R.linear_derivatives_yoshimura(S175, m_x=0.0)
    assert linear["Y_v"].value == pytest.approx(-(math.pi / 2 * 0.1085714 + 1.4 * 0.0830217), rel=1e-6)
    assert linear["Y_r"].value == pytest.approx(0.0415109, rel=1e-5)
    assert linear["N_r"].value == pytest.approx(-0.54 * 0.1085714 + 0.1085714**2, rel=1e-6)  # -0.0468409
    surge = R.surge_derivatives_yoshimura(S175, m_y=0.2, x_G=-0.014)
    assert surge["X_vv"].value == pytest.approx(-0.084525, rel=1e-5)
    assert surge["X_vvvv"].value == pytest.approx(0.545415, rel=1e-5)
    assert surge["X_vr"].value == pytest.approx(-0.2 + 1.91 * 0.0830217 - 0.08, rel=1e-6)
    assert surge["X_rr"].value == pytest.approx(-0.085 * 0.0830217 + 0.008 + 0.014 * 0.2, rel=1e-6)
    inter = R.interaction_yoshimura(S175, w_P0=0.236)
    assert inter["a_H"].value == pytest.approx(0.298878, rel=1e-5)
    assert inter["epsilon"].value == pytest.approx(2.26 - 1.82 * 0.764)  # 0.86952
    assert inter["kappa"].value == pytest.approx(0.55 / 0.86952, rel=1e-6)  # 0.632533
    assert (inter["t_R"].value, inter["x_H"].value, inter["l_R"].value) == (0.39, -0.4, -0.9)


def test_yoshimura_masumotos_linear_set_is_kijimas_even_keel_one():
    """Two transcriptions, one set: Kijima writes Y'_r = m' + m'_x - 1.5 C_b B/L, Yoshimura & Masumoto
    Y'_r - m'_x = 0.5 C_b B/L; with m' = 2 C_b B/L they are the same number (and Y'_v, N'_v, N'_r alike)."""
    for ship in (KV, S175):
        kijima, yoshimura = R.linear_derivatives_kijima(ship, 0.01), R.linear_derivatives_yoshimura(ship, 0.01)
        for key in ("Y_v", "Y_r", "N_v", "N_r"):
            assert yoshimura[key].value == pytest.approx(kijima[key].value, rel=1e-12), key


def test_a_fine_hull_is_inside_yoshimura_masumotos_database_only():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = estimate_vessel(S175, "yoshimura")
    assert v.value("models.mmg_hull.Y_vvv") == pytest.approx(-1.754606, rel=1e-6)
    assert v.value("models.rudder.epsilon") == pytest.approx(0.86952, rel=1e-5)
    finer = replace(S175, volume=0.45 / 0.572 * S175.volume)  # C_b 0.45
    with pytest.warns(EstimateWarning, match=r"Yoshimura & Masumoto \(2011/2012\): C_b = 0\.45 \(0\.51 … 0\.65\)"):
        estimate_vessel(finer, "yoshimura")
    with pytest.warns(EstimateWarning, match=r"Kijima et al\. \(1990\): C_b = 0\.45 \(0\.5 … 0\.83\)"):
        estimate_vessel(finer)
    with pytest.warns(EstimateWarning, match=r"Yoshimura & Masumoto \(2011/2012\): C_b = 0\.81 \(0\.51 … 0\.65\) "
                      r"outside the regression's database \(used for Y_v, Y_r, N_v, N_r, Y_vvv"):
        estimate_vessel(KV, "yoshimura")


def test_yoshimura_masumoto_say_their_formulas_ignore_trim():
    trimmed = replace(S175, draught_fore=9.0, draught_aft=10.0)
    with pytest.warns(EstimateWarning, match="trim 1 m not accounted for"):
        estimate_vessel(trimmed, "yoshimura")


def test_an_unknown_method_is_a_shipsym_error():
    from shipsym.errors import ScenarioError

    with pytest.raises(ScenarioError, match="method: expected one of kijima, yoshimura, clarke; got 'yoshimra'"):
        estimate_vessel(S175, "yoshimra")


def test_the_command_offers_every_method():
    from shipsym.cli import build_parser
    from shipsym.estimate.vessel import METHODS

    vessel = next(a for a in build_parser()._subparsers._group_actions[0].choices["vessel"]._actions
                  if a.dest == "vessel_command").choices["estimate"]
    assert next(a for a in vessel._actions if a.dest == "method").choices == METHODS


def test_committed_s175_estimate_is_the_generated_one_and_turns_within_imo():
    """scenarios/vessels/s175_estimated.yaml is `shipsym vessel estimate s175_particulars.yaml --method
    yoshimura`; its 35° turn (at the estimated self-propulsion point) meets the IMO criteria."""
    from shipsym.analysis.manoeuvres import indices
    from shipsym.core.model import ShipModel
    from shipsym.loading.scenario_file import load_scenario
    from shipsym.solvers.simulate import simulate

    text = vessel_file_text(estimate_vessel(S175, "yoshimura"))
    assert (ROOT / "scenarios/vessels/s175_estimated.yaml").read_text() == text
    sc = load_scenario(ROOT / "scenarios/s175_estimated_turning_35_stbd.yaml")
    values = indices(simulate(ShipModel(sc), progress=False).to_dataset()).values
    assert values["advance"] == pytest.approx(3.49, abs=0.01)
    assert values["tactical_diameter"] == pytest.approx(3.47, abs=0.01)
    assert values["advance"] < 4.5 and values["tactical_diameter"] < 5.0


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
    ("turning_35_stbd", {"tactical_diameter": 3.11, "advance": 3.08}, {"tactical_diameter": 4.16, "advance": 3.97}),
    ("zigzag_10_stbd", {"first_overshoot": 5.03, "second_overshoot": 13.97},
     {"first_overshoot": 3.57, "second_overshoot": 5.32}),
    ("zigzag_20_stbd", {"first_overshoot": 10.62}, {"first_overshoot": 7.76}),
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


WIND_PARTICULARS = """
windage: {frontal_area: 700 m^2, lateral_area: 3000 m^2, length_overall: 183 m, centre_x: -5 m,
          centre_height: 10 m, ship_type: container_loaded}
sails:
  effective_height: 40 m
  sails:
    - {area: 500 m^2, x: 40 m, y: 0 m, z: -30 m}
    - {area: 500 m^2, x: -40 m, y: 0 m, z: -30 m}
"""


def test_wind_areas_and_sails_go_into_the_vessel_file(tmp_path):
    """The particulars' windage and sails become the vessel file's models; a scenario adding `wind`, `windage`
    and `sails` feels them: a 20 m/s beam wind from starboard on the ship at rest gives Blendermann's side force
    -q A_L CD_t (container ship loaded: CD_t 0.90) and the sails' force."""
    from shipsym.core.model import ShipModel
    from shipsym.loading.scenario_file import parse_scenario

    particulars = tmp_path / "p.yaml"
    particulars.write_text((ROOT / "scenarios/vessels/s175_particulars.yaml").read_text() + WIND_PARTICULARS)
    vessel = tmp_path / "v.yaml"
    assert main(["vessel", "estimate", str(particulars), "-o", str(vessel), "--method", "yoshimura"]) == 0
    text = vessel.read_text()
    assert "ship_type: container_loaded" in text and "- {area: 500 m^2, x: -40 m, y: 0 m, z: -30 m}" in text
    scenario = f"""
name: windy
vessel: {{file: {vessel}}}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - {{model: wind, speed: 20 m/s, direction: 270 deg}}
  - model: windage
  - model: sails
initial: {{u: 0 m/s}}
simulation: {{t_end: 1 s, dt: 0.1 s}}
"""
    model = ShipModel(parse_scenario(scenario, tmp_path / "windy.yaml"))
    p = model.parameter_values()
    y = model.outputs(0.0, model.initial_state(p), p).full().ravel()
    out = {c.name: v for c, v in zip(model.channels, y)}
    assert out["windage_Y"] == pytest.approx(-0.5 * 1.225 * 20.0**2 * 3000 * 0.90, rel=1e-12)
    assert out["windage_N_midship"] == pytest.approx(-5 * out["windage_Y"], rel=1e-12)  # about the body origin
    x_G, y_G = (p[model.parameters.index(f"vessel.cog[{i}]")] for i in (0, 1))
    # about G (what res["windage_N"] and the result file give: the same channel now): N_G = N_O - x_G Y + y_G X
    assert out["windage_N"] == pytest.approx(out["windage_N_midship"] - x_G * out["windage_Y"]
                                             + y_G * out["windage_X"], rel=1e-12)
    assert x_G != 0 and out["windage_N"] != pytest.approx(out["windage_N_midship"], rel=1e-3)
    assert out["sails_sail1_awa"] == pytest.approx(math.pi / 2)
    assert out["sails_X"] > 0  # a beam reach drives the ship forward


def test_bad_wind_areas_name_the_particulars_key(tmp_path, capsys):
    bad = tmp_path / "p.yaml"
    bad.write_text((ROOT / "scenarios/vessels/s175_particulars.yaml").read_text()
                   + WIND_PARTICULARS.replace("lateral_area: 3000 m^2", "lateral_area: 3000 m"))
    assert main(["vessel", "estimate", str(bad), "-o", str(tmp_path / "v.yaml")]) == 2
    line = next(k + 1 for k, t in enumerate(bad.read_text().splitlines()) if t.startswith("windage:"))
    assert f"p.yaml:{line}: windage.lateral_area: wrong unit" in capsys.readouterr().err
    assert not (tmp_path / "v.yaml").exists()


S175_FILE = ROOT / "scenarios/vessels/s175_particulars.yaml"


def test_the_particulars_file_is_never_its_own_output(tmp_path, capsys):
    particulars = tmp_path / "p.yaml"
    particulars.write_text(S175_FILE.read_text())
    before = particulars.read_text()
    assert main(["vessel", "estimate", str(particulars), "-o", str(tmp_path / "." / "p.yaml"),
                 "--method", "yoshimura"]) == 2
    assert "is the particulars file itself" in capsys.readouterr().err
    assert particulars.read_text() == before


def test_a_write_protected_output_is_not_replaced(tmp_path, capsys):
    out = tmp_path / "v.yaml"
    out.write_text("kept\n")
    out.chmod(0o444)
    assert main(["vessel", "estimate", str(S175_FILE), "-o", str(out), "--method", "yoshimura"]) == 2
    assert "v.yaml is write-protected (mode 444)" in capsys.readouterr().err
    assert out.read_text() == "kept\n"


@pytest.mark.parametrize("name", ["St. Mary's: 2", "[A] ship", "*star", "yes", "123", "a # b", " padded ",
                                  "Ærø — ferry"])
def test_any_ships_name_reloads_as_itself(tmp_path, name):
    """A name with an apostrophe and a colon, a leading [ or *, `yes` or `123` wrote a vessel file that was not
    valid YAML or reloaded with another name or type."""
    import yaml

    from shipsym.loading.scenario_file import parse_scenario

    particulars = tmp_path / "p.yaml"
    data = yaml.safe_load(S175_FILE.read_text())
    data["name"] = name
    particulars.write_text(yaml.safe_dump(data, allow_unicode=True))
    out = tmp_path / "v.yaml"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["vessel", "estimate", str(particulars), "-o", str(out), "--method", "yoshimura"]) == 0
    assert yaml.safe_load(out.read_text())["name"] == name
    scenario = parse_scenario(f"name: t\nvessel: {{file: {out}}}\nforces: [{{model: gravity}}]\n"
                              "simulation: {t_end: 1 s, dt: 0.1 s}\n", tmp_path / "t.yaml")
    assert scenario.vessel is not None


@pytest.mark.parametrize("name", ["two\nlines", "a\ttab", ""])
def test_a_name_that_is_not_one_line_of_text_is_refused(tmp_path, capsys, name):
    import yaml

    particulars = tmp_path / "p.yaml"
    data = yaml.safe_load(S175_FILE.read_text())
    data["name"] = name
    particulars.write_text(yaml.safe_dump(data))
    assert main(["vessel", "estimate", str(particulars), "-o", str(tmp_path / "v.yaml")]) == 2
    err = capsys.readouterr().err
    assert "name: expected a ship's name on one line of printable text" in err and "Traceback" not in err
    assert not (tmp_path / "v.yaml").exists()


def _particulars_with_gm(tmp_path, gm: float) -> Path:
    """The S175-like particulars with KG chosen for the given GM_T (KB + BM_T from the estimate itself)."""
    import yaml

    base = read_particulars(S175_FILE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        kb_bm = estimate_vessel(base, "yoshimura").value("models.linear_hydrostatics.gm_transverse") + base.kg
    data = yaml.safe_load(S175_FILE.read_text())
    data["kg"] = f"{kb_bm - gm!r} m"
    path = tmp_path / f"p_{gm:g}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_negative_or_tiny_gm_is_refused_unless_asked_for(tmp_path, capsys):
    """`vessel estimate` wrote `gm_transverse: -0.75 m` with exit 0, and `vessel check` then failed on a line the
    estimate had written."""
    out = tmp_path / "v.yaml"
    for gm in (-0.75, 0.01):
        assert main(["vessel", "estimate", str(_particulars_with_gm(tmp_path, gm)), "-o", str(out),
                     "--method", "yoshimura"]) == 2
        err = capsys.readouterr().err
        assert "kg: GM_T = KB + BM_T - KG = " in err and f"= {gm:.3g} m, below the IMO intact-stability minimum " \
            "of 0.15 m" in err and "--allow-low-gm" in err
        assert not out.exists()
    assert main(["vessel", "estimate", str(_particulars_with_gm(tmp_path, -0.75)), "-o", str(out), "--method",
                 "yoshimura", "--allow-low-gm"]) == 0
    assert "the ship is unstable upright); written as asked" in capsys.readouterr().err
    assert "# WARNING: GM_T = " in out.read_text()


def test_vessel_check_reports_the_heel_of_a_low_gm_turn(tmp_path, capsys):
    """At GM 0.6 m the 35 deg turn heels far and still rolls at its end, and `vessel check` said "ok" everywhere;
    now it reports the steady and largest heel and the roll left, and flags them."""
    out = tmp_path / "v.yaml"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["vessel", "estimate", str(_particulars_with_gm(tmp_path, 0.6)), "-o", str(out),
                     "--method", "yoshimura"]) == 0
    capsys.readouterr()
    from shipsym.studies.vessel_check import check_vessel

    report = check_vessel(out, 20 * 1852 / 3600)
    checks = {c.name: c for c in report.checks}
    assert checks["GM_T"].value == pytest.approx(0.6, abs=1e-9) and checks["GM_T"].ok
    largest = checks["largest heel in the turn"]
    assert abs(largest.value) > 10 and largest.ok is False
    assert "largest heel in the turn" in report.report() and "CHECK" in report.report()


@pytest.mark.parametrize("edit, message", [
    ({"kg": "95 m"}, "kg: GM_T = KB + BM_T - KG"),
    ({"service_speed": "200 kn"}, "service_speed: gives Froude number V / sqrt(g Lpp) = 2.48"),
    ({"water_density": "1 kg/m^3"}, "water_density: gives water density [kg/m^3] = 1"),
    ({"propeller": {"diameter": "12 m"}}, "propeller.diameter: gives propeller diameter / aft draught = 1.26"),
    ({"draught_fore": "0.5 m", "draught_aft": "18.5 m", "draught": None}, "draught_aft: gives trim / Lpp = 0.103"),
    ({"windage": {"centre_x": "5 km"}}, "windage.centre_x: gives windage centre_x / Lpp = 28.6"),
    ({"windage": {"length_overall": "150 m"}}, "windage.length_overall: gives windage length_overall / Lpp = 0.857"),
    ({"windage": {"air_density": "1025 kg/m^3"}}, "windage.air_density: gives air density [kg/m^3] = 1.02e+03"),
    ({"sails": {"z": "5 m"}}, "sails.sails[0].z: z = 5 m puts the sail's centre of effort at or below the waterline"),
    ({"sails": {"area": "1e9 m^2"}}, "sails.sails[0].area: gives sail area / Lpp^2 = 3.27e+04"),
])
def test_physically_absurd_particulars_are_refused_by_their_key(tmp_path, capsys, edit, message):
    """Each was accepted without a word (a 175 m ship of 24 t in water of 1 kg/m^3, a sail under water, ...)."""
    import yaml

    data = yaml.safe_load(S175_FILE.read_text() + WIND_PARTICULARS)
    for key, value in edit.items():
        if key == "sails":
            data["sails"]["sails"][0].update(value)
        elif isinstance(value, dict):
            data[key].update(value)
        elif value is None:
            data.pop(key)
        else:
            data[key] = value
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "v.yaml"
    assert main(["vessel", "estimate", str(path), "-o", str(out), "--method", "yoshimura"]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err
    assert not out.exists()


def test_particulars_made_in_python_with_a_nan_are_refused():
    """`estimate_vessel` with lpp = nan returned NaN coefficients."""
    from shipsym.errors import ScenarioError

    with pytest.raises(ScenarioError, match="lpp: expected a finite number; got nan"):
        estimate_vessel(replace(read_particulars(S175_FILE), lpp=float("nan")), "yoshimura")
