"""`shipsym codegen`: the standalone C example compiles with gcc and prints what Python computes."""
import shutil
import subprocess

import numpy as np
import pytest

from shipsym.cli import main
from shipsym.solvers.codegen import expected_output
from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import load_scenario

from ..conftest import SCENARIOS


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
def test_standalone_c_example_matches_python(tmp_path):
    scenario = SCENARIOS / "towed_box.yaml"
    assert main(["codegen", str(scenario), "-o", str(tmp_path)]) == 0
    for name in ("shipsym_model.c", "shipsym_model.h", "example.c", "Makefile", "parameters.txt"):
        assert (tmp_path / name).is_file()
    subprocess.run(["make", "-s", "CC=gcc"], cwd=tmp_path, check=True)
    out = subprocess.run(["./example"], cwd=tmp_path, check=True, capture_output=True, text=True).stdout
    lines = {line.split()[0]: line.split()[1:] for line in out.splitlines()}
    s_dot, jac = expected_output(ShipModel(load_scenario(scenario)))
    np.testing.assert_allclose(np.array(lines["s_dot"], float), s_dot, rtol=1e-12, atol=1e-12)
    assert int(lines["jacobian_nnz"][0]) == len(jac)
    np.testing.assert_allclose(np.array(lines["jacobian"], float), jac, rtol=1e-10, atol=1e-10 * np.abs(jac).max())
