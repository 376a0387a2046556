"""Quantities with units: pint's conversions, remembered between runs so that a warm start does not import pint."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from shipsym.errors import ScenarioError
from shipsym.scenario.units import KNOT, parse_quantity

ROOT = Path(__file__).resolve().parents[2]
READ = ("import sys, json; from shipsym.scenario.units import parse_quantity; "
        "given = [('15 kn', 'speed'), ('35 deg', 'angle'), ('1000 t', 'mass')]; "
        "values = [parse_quantity(v, d, 'x') for v, d in given]; "
        "print(json.dumps({'values': values, 'pint': 'pint' in sys.modules}))")


def _read_in_fresh_process(cache: Path) -> dict:
    env = dict(os.environ, SHIPSYM_CACHE=str(cache))
    out = subprocess.run([sys.executable, "-c", READ], env=env, cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_a_second_process_reads_the_same_values_without_pint(tmp_path):
    first = _read_in_fresh_process(tmp_path)
    second = _read_in_fresh_process(tmp_path)
    assert first["pint"] and not second["pint"]
    assert first["values"] == second["values"] == [15 * KNOT, pytest.approx(35 * 3.141592653589793 / 180, rel=1e-15),
                                                   1e6]
    assert first["values"][1] == second["values"][1]  # the same float, bit for bit


def test_a_corrupt_memo_is_ignored_and_rewritten(tmp_path):
    _read_in_fresh_process(tmp_path)
    (memo,) = tmp_path.glob("quantities-*.json")
    memo.write_text("{not json")
    again = _read_in_fresh_process(tmp_path)
    assert again["pint"] and again["values"][0] == 15 * KNOT
    assert json.loads(memo.read_text())["speed|15 kn"] == 15 * KNOT


def test_errors_are_never_remembered():
    """A refused value is refused every time with pint's full message (only conversions are kept)."""
    for _ in range(2):
        with pytest.raises(ScenarioError, match="angular speed with an angle unit"):
            parse_quantity("10 Hz", "angular_speed", "forces.propeller.speed")
        with pytest.raises(ScenarioError, match="missing unit"):
            parse_quantity(15, "speed", "initial.u")
