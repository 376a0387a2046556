"""`shipsym fmu` on the command line: the FMU and its cross-check folders written, and every refusal one line
naming why, exit status 2, no traceback and no file left behind."""
from __future__ import annotations

import pytest

from shipsym.cli import main

from ..conftest import SCENARIOS
from ..test_bad_input import run_case, scenario

pytest.importorskip("fmpy")

TURN, ZIGZAG = "kvlcc2_turning_35_stbd.yaml", "kvlcc2_zigzag_10_stbd.yaml"

CASES = {
    "switching logic in Model Exchange": (
        lambda t: ["fmu", str(SCENARIOS / ZIGZAG), "-o", str(t / "zz.fmu")],
        "Model Exchange cannot express the discrete switching logic of rudder",
    ),
    "not a .fmu": (lambda t: ["fmu", str(SCENARIOS / TURN), "-o", str(t / "ship.zip")],
                   "-o/--output: expected a .fmu file"),
    "FMI version": (lambda t: ["fmu", str(SCENARIOS / TURN), "-o", str(t / "s.fmu"), "--fmi", "1"],
                    "argument --fmi: invalid choice: '1'"),
    "bad scenario": (
        lambda t: ["fmu", scenario(t, TURN, {"forces.rudder.command": {"type": "step", "angle": "nan deg"}}), "-o",
                   str(t / "s.fmu")],
        "forces[5].command.angle: expected a finite value",
    ),
    "input motion with a length": (
        lambda t: ["fmu", scenario(t, "forced_heading_yaw_moment.yaml",
                                   {"forcing.dofs.psi": {"motion": "input", "value": "3 m"}}), "-o", str(t / "s.fmu")],
        "forcing.dofs.psi.value",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_refusals_are_one_line_exit_2_and_leave_nothing(case, tmp_path, capsys, monkeypatch):
    build, message = CASES[case]
    run_case(build, message, tmp_path, capsys, monkeypatch)


def test_no_compiler_is_refused_before_anything_is_written(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    run_case(lambda t: ["fmu", str(SCENARIOS / TURN), "-o", str(t / "s.fmu")], "needs a C compiler", tmp_path,
             capsys, monkeypatch)


def test_fmu_and_cross_check_written(tmp_path, capsys):
    code = main(["fmu", str(SCENARIOS / ZIGZAG), "-o", str(tmp_path / "zz.fmu"), "--interface", "cs",
                 "--cross-check", str(tmp_path / "xc")])
    out = capsys.readouterr().out
    assert code == 0
    assert "(FMI 2.0, Co-Simulation)" in out
    assert (tmp_path / "zz.fmu").stat().st_size > 10_000
    folder = tmp_path / "xc" / "2.0" / "cs" / "linux64" / "shipsym"
    files = sorted(p.name for p in folder.rglob("*") if p.is_file())
    assert files == ["ReadMe.txt", "kvlcc2_zigzag_10_stbd.fmu", "kvlcc2_zigzag_10_stbd_in.csv",
                     "kvlcc2_zigzag_10_stbd_ref.csv", "kvlcc2_zigzag_10_stbd_ref.opt"]
    assert not (tmp_path / "xc" / "2.0" / "me").exists()
