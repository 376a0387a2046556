"""The scripts of scenarios/examples run from a clean interpreter and print what they claim."""
from __future__ import annotations

import re
import subprocess
import sys

import pytest

from .conftest import SCENARIOS

EXAMPLES = sorted((SCENARIOS / "examples").glob("*.py"))


def test_every_example_is_listed():
    assert {p.name for p in EXAMPLES} == {"turning_circle.py", "forced_run.py", "ocp_heading.py",
                                          "steady_and_captive.py", "own_ship.py", "zigzag.py",
                                          "stability.py", "sailing_polar.py", "rudder_sweep.py", "fmu_turn.py",
                                          "sensitivity.py"}


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.stem)
def test_example_runs(script, tmp_path):
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    if script.stem == "turning_circle":
        # the larger rudder turns tighter: tactical diameters of both areas, in Lpp
        td = [float(v) for v in re.findall(r"tactical diameter ([\d.]+) L", out)]
        assert len(td) == 2 and 2.5 < td[1] < td[0] < 4.0
    elif script.stem == "steady_and_captive":
        savings = [float(v) for v in re.findall(r"power saving ([\d.]+) %", out)]
        assert len(savings) == 2 and savings[0] > savings[1] > 0  # more from a close reach than a broad one
        assert re.search(r"Y'_v = -0\.3150, N'_r = -0\.0490, a_H = 0\.312, m'_y = 0\.223", out), out
    elif script.stem == "rudder_sweep":
        rows = re.findall(r"rudder area +([\d.]+) m\^2: tactical diameter ([\d.]+), ([\d.]+), ([\d.]+) Lpp", out)
        assert len(rows) == 6, out
        first = [float(v) for v in rows[0][1:]]
        assert float(rows[-1][1]) < float(rows[0][1]) and first[0] > first[1] > first[2]
    elif script.stem == "sailing_polar":
        savings = [float(v) for v in re.findall(r"power saving +([\d.]+) %", out)]
        assert len(savings) == 5 and max(savings) == savings[2]  # the beam reach saves the most
    elif script.stem == "zigzag":
        # the shipped scenarios' overshoots (reports/paper_reproduction.md), and the IMO verdicts
        assert "first overshoot: starboard first 5.03 deg, port first 7.17 deg" in out, out
        assert out.count("pass") == 2
    elif script.stem == "stability":
        assert "starboard: C' = 0.0025 (stable)" in out and "port: C' = -0.0035 (unstable)" in out, out
        assert float(re.search(r"Dieudonné loop width ([\d.]+) deg", out)[1]) > 0.3
    elif script.stem == "own_ship":
        assert "Y'_v = -0.4097, N'_r = -0.0533" in out
        assert re.search(r"tactical diameter 4\.1[67] L at 15\.5 kn", out), out
    elif script.stem == "sensitivity":
        ranked = re.findall(r"tactical diameter: (\S+) +([-+][\d.]+)", out)
        assert [n for n, _ in ranked][:3] == ["rudder.epsilon", "mmg_hull.N_v", "mmg_hull.N_r"], out
        m = re.search(r"sigma ([\d.]+) \(first order\), ([\d.]+) \(Monte Carlo\)", out)
        assert m and float(m[2]) == pytest.approx(float(m[1]), rel=0.1)  # 500 samples: about 3 % error
    elif script.stem == "fmu_turn":
        assert "inputs propeller.speed, rudder.command_angle" in out, out
        assert "CoSimulation: the track within 0.0e+00 m" in out  # the same RK4 steps: the same numbers
        me = float(re.search(r"ModelExchange: the track within ([\d.e+-]+) m", out)[1])
        assert me < 0.05  # CVode at rtol 1e-8 against RK4 at 0.1 s: centimetres over a 600 s turn
    elif script.stem == "forced_run":
        forces = [float(v) for v in re.findall(r"(-?\d+) kN", out)]
        assert len(forces) == 2 and abs(forces[1]) > abs(forces[0]) > 50  # more wind, more rudder force
        assert re.search(r"yaw moment to hold the heading instead: -?[\d.]+ MN m", out), out
    else:
        m = re.search(r"side force \[kN\]: optimal rudder vs forced_heading_perfect_rudder: optimal (-?[\d.]+), "
                      r"forcing (-?[\d.]+)", out)
        assert m and float(m[1]) == pytest.approx(float(m[2]), rel=0.02)
