"""The cache's rules: only the user's own private folder is used (a shared or foreign one is refused with one
warning and a new private temporary cache serves the run); sealed entries refuse any change of their bytes; a
cache entry replaced by something else is discarded, never a traceback; the budget is checked at every start."""
from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from shipsym import cachedir
from shipsym.cachedir import DamagedEntry, seal, unseal
from shipsym.cli import main
from shipsym.solvers.compiled import LoopBuild, compile_functions

from .conftest import SCENARIOS

OTHER_UID = 54321  #: a user id that is not this process's (the tests chown to it: they run as root in CI, else skip)


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """A clean slate for the folder checks: no folder remembered, the system's temporary folder in tmp_path."""
    monkeypatch.setattr(cachedir, "_PROBED", set())
    monkeypatch.setattr(cachedir, "_FALLBACK", {})
    system_tmp = tmp_path / "system-tmp"
    system_tmp.mkdir(mode=0o1777)
    os.chmod(system_tmp, 0o1777)
    monkeypatch.setattr(tempfile, "tempdir", str(system_tmp))
    return system_tmp


def _private_temporary(folder: Path, system_tmp: Path) -> None:
    st = folder.stat()
    assert folder.parent == system_tmp and folder.name.startswith("shipsym-cache-")
    assert st.st_uid == os.getuid() and stat.S_IMODE(st.st_mode) == 0o700


def test_a_private_folder_of_the_users_is_used_and_made_private(fresh, tmp_path, monkeypatch):
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path / "new" / "cache"))
    assert cachedir.cache_dir() == tmp_path / "new" / "cache"
    assert stat.S_IMODE((tmp_path / "new" / "cache").stat().st_mode) & 0o077 == 0  # created 0700


def _planted_library(towed_box, good: Path, planted: Path, monkeypatch) -> str:
    """A library in `planted` under the name the towed box's rhs is looked up by, with a valid record, but
    computing twice the right-hand side: loaded, it would give other numbers."""
    import casadi as ca

    monkeypatch.setenv("SHIPSYM_CACHE", str(good))
    compile_functions([towed_box.rhs], "rhs_planted")
    (real,) = good.glob("rhs_planted_*.so")
    f = towed_box.rhs
    args = [f.mx_in(i) for i in range(3)]
    doubled = ca.Function("rhs", args, [2 * f(*args)], f.name_in(), f.name_out())
    monkeypatch.setenv("SHIPSYM_CACHE", str(good.parent / "doubled"))
    compile_functions([doubled], "rhs_doubled")
    (fake,) = (good.parent / "doubled").glob("rhs_doubled_*.so")
    planted.mkdir(exist_ok=True)
    shutil.copy(fake, planted / real.name)
    shutil.copy(fake.with_suffix(".sha256"), (planted / real.name).with_suffix(".sha256"))
    return real.name


@pytest.mark.parametrize("foreign", ["group-writable", "world-writable", "another user's"])
def test_a_folder_others_can_write_or_own_is_refused_and_nothing_in_it_is_loaded(towed_box, fresh, tmp_path,
                                                                                 monkeypatch, foreign):
    if foreign == "another user's" and os.getuid() != 0:
        pytest.skip("giving a folder to another user needs root")
    planted = tmp_path / "shared"
    name = _planted_library(towed_box, tmp_path / "good", planted, monkeypatch)
    if foreign == "another user's":
        for path in (planted, *planted.iterdir()):
            os.chown(path, OTHER_UID, OTHER_UID)
    else:
        planted.chmod(0o770 if foreign == "group-writable" else 0o777)
    monkeypatch.setenv("SHIPSYM_CACHE", str(planted))
    with pytest.warns(RuntimeWarning, match=rf"the compile cache {planted} (can be written by other users|belongs "
                                            rf"to another user) \(d.*; not used: a private temporary cache"):
        fn = compile_functions([towed_box.rhs], "rhs_planted")["rhs"]
    used = cachedir.cache_dir()
    assert used != planted
    _private_temporary(used, fresh)
    assert (used / name).exists()  # built anew in the private cache
    p = towed_box.parameter_values()
    s = towed_box.initial_state(p) + 0.1
    np.testing.assert_array_equal(fn(0.0, s, p).full(), towed_box.rhs(0.0, s, p).full())  # not the planted one


def test_the_fallback_never_takes_a_folder_it_did_not_create(fresh, tmp_path, monkeypatch):
    """The fallback used to be `<tmp>/shipsym-cache-<uid>`, taken as found: another local user could create it
    first and fill it. Now each run makes a new one (mkdtemp: unique name, 0700)."""
    squatted = fresh / f"shipsym-cache-{os.getuid()}"
    squatted.mkdir()
    (squatted / "planted.so").write_bytes(b"\x7fELF")
    if os.getuid() == 0:
        os.chown(squatted, OTHER_UID, OTHER_UID)
    squatted.chmod(0o777)
    (tmp_path / "afile").write_text("not a folder")
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path / "afile"))
    with pytest.warns(RuntimeWarning, match="afile is not a folder; not used"):
        used = cachedir.cache_dir()
    assert used != squatted
    _private_temporary(used, fresh)
    assert cachedir.cache_dir() == used  # one folder, one warning, for the whole run


def test_the_private_temporary_cache_is_removed_at_exit(tmp_path):
    (tmp_path / "afile").write_text("not a folder")
    env = dict(os.environ, SHIPSYM_CACHE=str(tmp_path / "afile"), TMPDIR=str(tmp_path))
    code = "from shipsym.cachedir import cache_dir; f = cache_dir(); (f / 'x').write_text('1'); print(f)"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    used = Path(out.stdout.strip())
    assert used.parent == tmp_path and not used.exists()
    assert "not used: a private temporary cache" in out.stderr


def test_a_sealed_entry_refuses_every_single_bit_flip():
    depends = {"kind": "test", "version": "1"}
    data = seal(json.dumps({"angle|35 deg": 0.6108652381980153}).encode(), depends)
    assert json.loads(unseal(data, depends)) == {"angle|35 deg": 0.6108652381980153}
    for k in range(len(data)):
        for bit in range(8):
            flipped = data[:k] + bytes([data[k] ^ (1 << bit)]) + data[k + 1:]
            with pytest.raises(DamagedEntry):
                unseal(flipped, depends)
    with pytest.raises(DamagedEntry, match="other versions"):
        unseal(data, {**depends, "version": "2"})


def test_a_library_replaced_by_a_folder_is_discarded_and_rebuilt(towed_box, tmp_path, monkeypatch):
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    compile_functions([towed_box.rhs], "rhs_folder")
    (lib,) = tmp_path.glob("rhs_folder_*.so")
    lib.unlink()
    lib.mkdir()
    (lib / "inside").write_text("x")
    with pytest.warns(RuntimeWarning, match="damaged compile-cache entry.*not a private regular file"):
        fn = compile_functions([towed_box.rhs], "rhs_folder")["rhs"]
    assert fn.class_name() == "External" and lib.is_file()


def test_a_link_in_place_of_a_library_is_not_followed(towed_box, tmp_path, monkeypatch):
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path / "c"))
    compile_functions([towed_box.rhs], "rhs_link")
    (lib,) = (tmp_path / "c").glob("rhs_link_*.so")
    shutil.move(lib, tmp_path / "elsewhere.so")
    lib.symlink_to(tmp_path / "elsewhere.so")
    with pytest.warns(RuntimeWarning, match="not a private regular file"):
        compile_functions([towed_box.rhs], "rhs_link")
    assert lib.is_file() and not lib.is_symlink()


def test_an_edited_loop_record_is_discarded_and_never_names_another_library(towed_box, tmp_path, monkeypatch):
    """A loop record names the library a warm start loads without generating C: pointed at another library (or
    outside the cache), it would load other functions. Sealed, an edit is refused with a warning."""
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    ref = ("towed box rhs", 1)
    LoopBuild([towed_box.rhs], "rhs_rec", ref=ref)
    assert LoopBuild.recorded(ref).code == "C -O2 (cached)"
    (record,) = tmp_path.glob("loop_*.json")
    data = record.read_bytes()
    head, content = data[:data.rindex(b"\n") + 1], json.loads(data[data.rindex(b"\n") + 1:])
    for library in ("../elsewhere.so", "rhs_other_0123.so"):
        record.write_bytes(head + json.dumps({**content, "library": library}).encode())
        with pytest.warns(RuntimeWarning, match="loop_.*its content does not match its digest"):
            assert LoopBuild.recorded(ref) is None
        assert not record.exists()
        LoopBuild([towed_box.rhs], "rhs_rec", ref=ref)  # recorded again
    assert LoopBuild.recorded(ref).code == "C -O2 (cached)"


def test_a_bad_budget_is_refused_on_a_warm_start_too(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    args = ["run", str(SCENARIOS / "towed_box.yaml"), "--t-end", "1", "--no-plot", "-o", str(tmp_path / "r.nc")]
    assert main(args) == 0  # the cache is warm now
    (tmp_path / "r.nc").unlink()
    monkeypatch.setenv("SHIPSYM_CACHE_MAX_GB", "lots")
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "shipsym: error: SHIPSYM_CACHE_MAX_GB: expected a positive number of GB; got 'lots'" in err
    assert "Traceback" not in err and not (tmp_path / "r.nc").exists()


def test_what_a_killed_build_left_is_removed_once_stale(tmp_path, monkeypatch):
    """A pool worker ended by SIGTERM runs no clean-up: its build's work folder stays in the cache; builds remove
    such folders (and temporary files) once older than an hour, and leave a fresh one (a build under way)."""
    import time

    from shipsym.solvers import compiled

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    old, fresh = tmp_path / "tmpold123", tmp_path / "tmpnew456"
    background, temp = tmp_path / ".chunk_0123.abcd", tmp_path / ".loop_0123.x9.tmp"
    for folder in (old, fresh, background):
        folder.mkdir()
        (folder / "source.c").write_text("int x;")
    temp.write_text("half")
    past = time.time() - 2 * compiled.STALE_WORK_SECONDS
    for path in (old, background, temp):
        os.utime(path, (past, past))
    compiled.prune_libraries()  # what every build calls first
    assert not old.exists() and not background.exists() and not temp.exists() and fresh.exists()


def test_a_stop_before_a_background_build_is_registered_leaves_no_lock(tmp_path, monkeypatch):
    """Ctrl-C between a background build's lock and its registration (here while the cache is pruned) left the
    `.building` lock (a stopped cold run's cache kept it, and the library was not built again for 15 min); now
    the lock and the work folder go with the interrupted start."""
    import pytest

    from shipsym.solvers import compiled

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))

    def interrupted():
        raise KeyboardInterrupt()

    monkeypatch.setattr(compiled, "prune_libraries", interrupted)
    lib = tmp_path / "outputs_map_0123.so"
    before = compiled.background_builds()
    with pytest.raises(KeyboardInterrupt):
        compiled._start_background("int x;", lib, ["-O1"], "gcc")
    assert list(tmp_path.iterdir()) == [] and compiled.background_builds() == before
