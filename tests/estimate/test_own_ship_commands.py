"""An estimated vessel is ready for every shipsym command: the virtual captive rig measures its own coefficients
back (identification), the OCP holds a heading, the polar balances sailing steady states, the linearisation finds
it course-stable. The S175-like container ship of scenarios/vessels/s175_particulars.yaml, estimated by
Yoshimura & Masumoto's regressions."""
from pathlib import Path

import pytest
import yaml

from shipsym.cli import main

ROOT = Path(__file__).resolve().parents[2]
TURN = ROOT / "scenarios/s175_estimated_turning_35_stbd.yaml"
ESTIMATED = yaml.safe_load((ROOT / "scenarios/vessels/s175_estimated.yaml").read_text())["models"]

CAPTIVE = f"""
name: s175_captive
ship: {{file: {TURN}}}
carriage: {{speed: 20 kn, propeller_speed: 99.475 rpm, free: [heave, pitch]}}
tests:
  - {{type: static_drift, drift_angle: {{from: -16 deg, to: 16 deg, step: 4 deg}}}}
  - {{type: static_rudder, rudder_angle: {{from: -30 deg, to: 30 deg, step: 10 deg}}}}
  - {{type: circular_motion, yaw_rate: [0.2, 0.4, 0.6], drift_angle: {{from: 0 deg, to: 16 deg, step: 8 deg}}}}
  - {{type: pure_sway, amplitude: 0.02, frequency: [1.0, 2.0]}}
  - {{type: pure_yaw, amplitude: 4 deg, frequency: [1.0, 2.0]}}
  - {{type: pure_surge, amplitude: 0.02, frequency: [0.5, 1.0]}}
"""


def test_the_captive_rig_measures_the_estimated_coefficients_back(tmp_path):
    """Estimate -> vessel file -> model -> virtual captive tests -> least squares: the same numbers (the rig's
    forcing and the identification are independent of the estimate), to 1e-4 of each coefficient's scale."""
    (tmp_path / "captive.yaml").write_text(CAPTIVE)
    assert main(["captive", str(tmp_path / "captive.yaml"), "-o", str(tmp_path / "c.nc"), "--no-plot"]) == 0
    assert main(["identify", str(tmp_path / "c.nc"), "-o", str(tmp_path / "id.yaml")]) == 0
    found = yaml.safe_load((tmp_path / "id.yaml").read_text())["models"]
    hull = [k for k in found["mmg_hull"] if not k.startswith("R_")]
    assert len(hull) == 19  # masses, surge, sway and yaw polynomials
    for key in hull:
        assert found["mmg_hull"][key] == pytest.approx(ESTIMATED["mmg_hull"][key], rel=1e-4, abs=1e-6), key
    assert found["mmg_hull"]["R_0"] == pytest.approx(ESTIMATED["mmg_hull"]["R_0"], rel=1e-4)
    for key in ("t_R", "a_H", "x_H", "gamma_R_positive", "gamma_R_negative", "l_R"):
        assert found["rudder"][key] == pytest.approx(ESTIMATED["rudder"][key], rel=1e-4), key


WINDY = """
name: s175_windy
vessel: {file: v.yaml}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - model: linear_damping
  - {model: mmg_hull, resistance: mmg}
  - {model: propeller, speed: 99.475 rpm}
  - {model: rudder, command: {type: constant, angle: 0 deg}}
  - {model: wind, speed: 10 m/s, direction: 90 deg}
  - model: windage
  - model: sails
initial: {u: 20 kn}
simulation: {t_end: 60 s, dt: 0.1 s, output_step: 1 s}
"""
WIND = """
windage: {frontal_area: 700 m^2, lateral_area: 3000 m^2, length_overall: 183 m, centre_x: -5 m,
          centre_height: 10 m, ship_type: container_loaded}
sails: {effective_height: 40 m, sails: [{area: 500 m^2, x: 40 m, y: 0 m, z: -30 m},
                                        {area: 500 m^2, x: -40 m, y: 0 m, z: -30 m}]}
"""


def test_an_estimated_ship_with_wind_areas_and_sails_through_polar_ocp_and_stability(tmp_path, capsys):
    (tmp_path / "p.yaml").write_text((ROOT / "scenarios/vessels/s175_particulars.yaml").read_text() + WIND)
    assert main(["vessel", "estimate", str(tmp_path / "p.yaml"), "-o", str(tmp_path / "v.yaml"),
                 "--method", "yoshimura"]) == 0
    (tmp_path / "ship.yaml").write_text(WINDY)
    (tmp_path / "polar.yaml").write_text("name: s175_polar\nship: {file: ship.yaml}\n"
                                         "polar: {tws: [10 m/s], twa: [60 deg, 90 deg, 120 deg], speed: [20 kn]}\n")
    (tmp_path / "ocp.yaml").write_text("name: s175_ocp\nship: ship.yaml\nocp: {horizon: 40 s, interval: 2 s, "
                                       "substeps: 4, heading: 0 deg, weights: {heading: 1.0, rudder_rate: 0.1}}\n")
    capsys.readouterr()
    assert main(["polar", str(tmp_path / "polar.yaml"), "-o", str(tmp_path / "polar.nc"), "--no-plot"]) == 0
    assert "3 balanced" in capsys.readouterr().out
    assert main(["ocp", str(tmp_path / "ocp.yaml"), "-o", str(tmp_path / "ocp.nc")]) == 0
    out = capsys.readouterr().out
    assert "Solve_Succeeded" in out
    assert float(out.split("max |psi - psi_ref| = ")[1].split(" deg")[0]) < 0.1
    assert main(["stability", str(tmp_path / "ship.yaml")]) == 0
    assert "(course-stable, C' > 0 is stable)" in capsys.readouterr().out
