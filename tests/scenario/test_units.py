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
    return {**json.loads(out.stdout), "stderr": out.stderr}


def test_a_second_process_reads_the_same_values_without_pint(tmp_path):
    first = _read_in_fresh_process(tmp_path)
    second = _read_in_fresh_process(tmp_path)
    assert first["pint"] and not second["pint"]
    assert first["values"] == second["values"] == [15 * KNOT, pytest.approx(35 * 3.141592653589793 / 180, rel=1e-15),
                                                   1e6]
    assert first["values"][1] == second["values"][1]  # the same float, bit for bit


@pytest.mark.parametrize("edit", ["not json", "35 deg read as 3.5 deg", "a value added", "a bit flipped"])
def test_an_edited_or_damaged_memo_is_discarded_with_a_warning_and_rewritten(tmp_path, edit):
    """The table is sealed: `"angle|35 deg": 0.0611` written into it by hand made every scenario with `35 deg` run
    at 3.5 deg, exit 0; now it is discarded with one warning and every value read by pint again."""
    from shipsym.cachedir import unseal

    _read_in_fresh_process(tmp_path)
    (memo,) = tmp_path.glob("quantities-*.json")
    data = memo.read_bytes()
    table = json.loads(data[data.rindex(b"\n") + 1:])
    if edit == "not json":
        memo.write_text("{not json")
    elif edit == "a bit flipped":
        k = data.index(b"35 deg")
        memo.write_bytes(data[:k] + bytes([data[k] ^ 0x04]) + data[k + 1:])  # "35 deg" -> "31 deg"
    else:
        if edit == "a value added":
            table["angle|20 deg"] = 1.0
        else:
            table["angle|35 deg"] = 0.0611
        memo.write_bytes(data[:data.rindex(b"\n") + 1] + json.dumps(table).encode())
    again = _read_in_fresh_process(tmp_path)
    assert "damaged compile-cache entry was discarded and is rebuilt" in again["stderr"]
    assert again["pint"] and again["values"][:2] == [15 * KNOT, pytest.approx(35 * 3.141592653589793 / 180,
                                                                               rel=1e-15)]
    depends = {"kind": "quantities", "shipsym": memo.name.split("-")[1], "pint": memo.stem.split("-pint")[1]}
    rewritten = json.loads(unseal(memo.read_bytes(), depends))
    assert rewritten["speed|15 kn"] == 15 * KNOT and rewritten["angle|35 deg"] == again["values"][1]
    assert "angle|20 deg" not in rewritten
    assert "warning" not in _read_in_fresh_process(tmp_path)["stderr"]


def test_errors_are_never_remembered():
    """A refused value is refused every time with pint's full message (only conversions are kept)."""
    for _ in range(2):
        with pytest.raises(ScenarioError, match="angular speed with an angle unit"):
            parse_quantity("10 Hz", "angular_speed", "forces.propeller.speed")
        with pytest.raises(ScenarioError, match="missing unit"):
            parse_quantity(15, "speed", "initial.u")
