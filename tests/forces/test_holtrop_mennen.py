"""Holtrop & Mennen (1982): the paper's worked example, component by component."""
import pytest

from shipsym.forces.holtrop_mennen import HoltropMennenHull, holtrop_mennen_components

from ..conftest import SCENARIOS

EXAMPLE = HoltropMennenHull(L=205.0, B=32.0, T=10.0, T_F=10.0, volume=37500.0, lcb=-0.75, A_BT=20.0, h_B=4.0,
                            C_M=0.98, C_WP=0.75, A_T=16.0, S=7381.45, S_app=50.0, k2_app=1.5, C_stern=10.0)
V = 25 * 1852 / 3600


def test_worked_example_components():
    c = holtrop_mennen_components(EXAMPLE, V, rho=1025.0, nu=1.18831e-6, g=9.81)
    f = {k: float(v) for k, v in c.items()}
    assert EXAMPLE.C_P == pytest.approx(0.5833, abs=5e-5)
    assert f["Fn"] == pytest.approx(0.2868, abs=5e-5)
    published = {"coef_L_R": 81.385, "coef_c12": 0.5102, "coef_c13": 1.03, "k1": 1.156, "C_F": 0.00139,
                 "coef_c1": 1.398, "coef_c2": 0.7595, "coef_c3": 0.02119, "coef_c5": 0.9592, "coef_c7": 0.1561,
                 "coef_m1": -2.1274, "m2": -0.17087, "coef_lam": 0.6513, "coef_P_B": 0.6261, "F_ni": 1.5084,
                 "F_nT": 5.433, "coef_C_A": 0.000352}
    for key, value in published.items():
        assert f[key] == pytest.approx(value, rel=2e-3), key
    forces_kN = {"R_F": 869.63, "R_W": 557.11, "R_A": 221.98, "R_APP": 8.83}
    for key, value in forces_kN.items():
        assert f[key] / 1e3 == pytest.approx(value, rel=2e-3), key
    assert f["R_B"] / 1e3 == pytest.approx(0.049, abs=0.005)
    assert f["R_TR"] == 0.0
    assert f["R_T"] / 1e3 == pytest.approx(1793, rel=1e-3)


def _resistance_at_start(overrides=None) -> dict[str, float]:
    """The Holtrop-Mennen outputs of the 1/110 oblique-towing model at its towing speed."""
    import shipsym

    sc = shipsym.load_scenario(SCENARIOS / "oblique_towing.yaml", overrides=overrides)
    model = shipsym.ShipModel(sc)
    p = model.parameter_values()
    y = model.outputs(0.0, model.initial_state(p), p).full().ravel()
    return {c.name.removeprefix("holtrop_mennen_"): y[k] for k, c in enumerate(model.channels)
            if c.name.startswith("holtrop_mennen_R")}, sc


def test_a_froude_scaled_model_has_no_correlation_allowance_unless_given():
    """A model's own resistance has no model-ship correlation: C_A = 0 at model scale (it was the full-scale
    formula's 0.81e-3 for the 2.9 m model, 13 % of R_T); an explicit value is used as given."""
    auto, sc = _resistance_at_start()
    assert auto["R_A"] == 0.0
    k1 = sc.force("holtrop_mennen").inputs.hull.geometry_coefficients()["k1"]
    assert auto["R_T"] == pytest.approx(auto["R_F"] * k1 + sum(auto[k] for k in ("R_APP", "R_W", "R_B", "R_TR")),
                                        rel=1e-12)
    given, sc = _resistance_at_start({"forces.holtrop_mennen.correlation_allowance": 0.00081})
    hull = sc.force("holtrop_mennen").inputs.hull
    import numpy as np

    u = 0.763 * np.cos(np.radians(15.0))  # m/s: the towing speed (15 kn full scale) along the hull at 15 deg drift
    rho = sc.environment.rho
    V2 = u**2 + 1e-6 * sc.environment.g * hull.L  # the model's regularised speed V^2 = u^2 + (1e-3 sqrt(g L))^2
    hand = 0.5 * rho * V2 * (hull.S + hull.S_app) * 0.00081  # R_A = q (S + S_app) C_A, by hand
    assert given["R_A"] == pytest.approx(hand, rel=1e-6)
    assert given["R_T"] - auto["R_T"] == pytest.approx(given["R_A"], rel=1e-12)
    assert given["R_A"] / given["R_T"] == pytest.approx(0.13, abs=0.02)


def test_full_scale_keeps_the_formula_correlation_allowance():
    assert EXAMPLE.geometry_coefficients()["C_A"] == pytest.approx(0.000352, rel=2e-3)
