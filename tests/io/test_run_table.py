"""`shipsym run` writes its CSV and figure from the run's arrays (RunTable), without xarray: the same CSV as the
Dataset gives, and no xarray import in the command."""
import subprocess
import sys
from pathlib import Path

import numpy as np

import shipsym
from shipsym.io.results import RunTable, csv_writer

ROOT = Path(__file__).resolve().parents[2]


def test_the_run_table_writes_the_datasets_csv(tmp_path):
    result = shipsym.simulate(shipsym.ShipModel(shipsym.load_scenario(ROOT / "scenarios/towed_box.yaml")),
                              t_end=20.0, progress=False)
    csv_writer(RunTable(result))(str(tmp_path / "a.csv"))
    csv_writer(result.to_dataset())(str(tmp_path / "b.csv"))
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()
    table, ds = RunTable(result), result.to_dataset()
    assert list(table.data_vars) == list(ds.data_vars) and table.attrs.keys() == ds.attrs.keys()
    np.testing.assert_array_equal(table["psi"].values, ds["psi"].values)


def test_the_run_command_does_not_import_xarray(tmp_path):
    code = ("import sys; from shipsym.cli import main; "
            f"main(['run', {str(ROOT / 'scenarios/towed_box.yaml')!r}, '-o', {str(tmp_path / 'r.nc')!r}, "
            f"'--csv', {str(tmp_path / 'r.csv')!r}, '--t-end', '20']); print('xarray' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip().splitlines()[-1] == "False"
    assert (tmp_path / "r.png").stat().st_size > 10_000 and (tmp_path / "r.csv").is_file()
