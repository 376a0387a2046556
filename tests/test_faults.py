"""Faults: a damaged compile cache recovers, signals leave no temporary file and no orphan process, files get
the user's umask, and the time grid never moves the user's output step or end."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from shipsym.cli import Terminated, main
from shipsym.io.files import write_all
from shipsym.solvers import compiled
from shipsym.solvers.compiled import LoopBuild, compile_functions, wait_for_background_builds
from shipsym.solvers.simulate import simulate

from .conftest import SCENARIOS, scenario_with


def _children(pid: int) -> list[int]:
    out = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            text = status.read_text()
        except OSError:
            continue
        ppid = next((int(line.split()[1]) for line in text.splitlines() if line.startswith("PPid:")), -1)
        if ppid == pid:
            out.append(int(status.parent.name))
    return out


def _cmdline(pid: int) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return b""


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "State:\tZ" not in state


@pytest.mark.parametrize("damage", ["truncated", "random", "empty"])
def test_a_damaged_cache_entry_is_discarded_and_rebuilt(tmp_path, damage):
    """A library damaged between two runs (a truncated copy used to give 'Bus error' on every later run)."""
    env = dict(os.environ, SHIPSYM_CACHE=str(tmp_path / "cache"))
    cmd = [sys.executable, "-m", "shipsym.cli", "run", str(SCENARIOS / "towed_box.yaml"), "--t-end", "2", "--no-plot",
           "-o", str(tmp_path / "r.nc")]
    first = subprocess.run(cmd, env=env, capture_output=True, text=True)
    assert first.returncode == 0, first.stderr
    wait_until = time.monotonic() + 120
    while list((tmp_path / "cache").glob("*.building")) and time.monotonic() < wait_until:
        time.sleep(0.2)  # the first run's optimised build, detached, lands
    libs = sorted((tmp_path / "cache").glob("chunk_*.so"))
    assert libs
    originals = {lib: lib.read_bytes() for lib in libs}
    for lib, data in originals.items():
        lib.write_bytes({"truncated": data[: len(data) // 3], "random": os.urandom(len(data)), "empty": b""}[damage])
    second = subprocess.run(cmd, env=env, capture_output=True, text=True)
    assert second.returncode == 0, second.stderr
    assert "damaged compile-cache entry was discarded and is rebuilt" in second.stderr
    assert "Traceback" not in second.stderr


def test_an_unwritable_cache_falls_back_to_a_temporary_one(towed_box, monkeypatch, tmp_path):
    (tmp_path / "afile").write_text("not a folder")
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path / "afile"))
    with pytest.warns(RuntimeWarning, match="afile is not a folder; not used: a private temporary cache"):
        fn = compile_functions([towed_box.rhs], "rhs_fallback")["rhs"]
    assert fn.class_name() == "External"


def test_an_interrupted_write_leaves_no_file_at_all(tmp_path):
    def first(tmp):
        Path(tmp).write_text("complete")

    def second(tmp):
        Path(tmp).write_text("half")
        raise Terminated()  # what SIGTERM raises in the command line's main thread

    with pytest.raises(Terminated):
        write_all([(tmp_path / "r.nc", first), (tmp_path / "r.csv", second)])
    assert list(tmp_path.iterdir()) == []  # neither output, no temporary file


def test_files_get_the_users_umask(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    old = os.umask(0o022)
    try:
        assert main(["run", str(SCENARIOS / "towed_box.yaml"), "--t-end", "2", "-o", "r.nc", "--csv", "r.csv"]) == 0
    finally:
        os.umask(old)
    for name in ("r.nc", "r.csv", "r.png"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o644, name


def _rudder_design_on_a_pool(tmp_path) -> tuple[subprocess.Popen, list[int]]:
    """`shipsym rudder-design` with two areas started in tmp_path, once its two pool workers run."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "shipsym.cli",
            "rudder-design",
            str(SCENARIOS / "ocp_heading_wind.yaml"),
            "--areas",
            "10,112.5",
            "-o",
            str(tmp_path / "f.png"),
        ],
        env=env,
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    return proc, _pool_workers(proc)


def _pool_workers(proc: subprocess.Popen) -> list[int]:
    """The pids of a command's two process-pool workers, once both have started (forked workers carry the
    parent's command line)."""
    workers: list[int] = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(workers) < 2:
        own = Path(f"/proc/{proc.pid}/cmdline").read_bytes() if proc.poll() is None else b""
        workers = [c for c in _children(proc.pid) if _cmdline(c) == own] if own else []
        time.sleep(0.2)
    assert proc.poll() is None and workers, "the pool did not start"
    return workers


def test_sigterm_stops_a_pool_run_in_one_line_with_no_orphan_and_no_temporary_file(tmp_path):
    """The rudder design study runs on a process pool: SIGTERM terminates the workers too."""
    proc, workers = _rudder_design_on_a_pool(tmp_path)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1] == "shipsym: terminated" and "Traceback" not in err
    time.sleep(0.5)
    assert not [w for w in workers if _alive(w)], "pool workers outlived the command"
    assert not list(tmp_path.rglob("*.tmp")) and not (tmp_path / "f.png").exists()


def test_an_end_off_the_grid_is_refused_and_a_dt_keeps_the_output_step():
    box = scenario_with("towed_box.yaml", set={"simulation.t_end": "2.1 s"})
    res = simulate(box, progress=False)
    assert res.t[-1] == pytest.approx(2.1, abs=1e-12) and len(res.t) == 22  # ends exactly at t_end
    fine = simulate(box, dt=0.01, progress=False)  # half the scenario's 0.02 s: the output step stays 0.1 s
    np.testing.assert_allclose(fine.t, res.t, rtol=0, atol=1e-12)
    assert fine.steps == 2 * res.steps


def test_background_builds_are_waited_for(towed_box, monkeypatch, tmp_path):
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setattr(compiled, "QUICK_FIRST_BYTES", 1000)
    LoopBuild([towed_box.rhs], "rhs_bg")
    wait_for_background_builds()
    assert not list(tmp_path.glob("*.building")) and len(list(tmp_path.glob("rhs_bg_*.so"))) == 2  # -O0 and -O2


def test_ctrl_c_ends_a_run_in_one_line_with_exit_130_and_no_file(tmp_path):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "shipsym.cli",
            "run",
            str(SCENARIOS / "forced_heading_waves_free.yaml"),
            "--t-end",
            "60000",
            "--no-plot",
            "-o",
            str(tmp_path / "r.nc"),
        ],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(6.0)  # the model is built and the run under way
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.rstrip().endswith("shipsym: interrupted") and "Traceback" not in err  # after the progress bar
    assert not list(tmp_path.rglob("*.nc")) and not list(tmp_path.rglob("*.tmp"))


def _handles_sigterm(pid: int) -> bool:
    """Whether the process has installed a SIGTERM handler (bit 15 of SigCgt in /proc/PID/status)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("SigCgt:"):
                return bool(int(line.split()[1], 16) >> (signal.SIGTERM - 1) & 1)
    except OSError:
        pass
    return False


@pytest.mark.parametrize("delay", [0.5, 2.0, 3.5])
def test_sigterm_at_any_phase_of_an_ocp_is_a_stop_not_a_failed_solve(tmp_path, delay):
    """SIGTERM while the 1200 s OCP builds, compiles, runs the forcing comparisons or sits in IPOPT (`delay` after
    the command is up; warm, the command takes about 6 s here, IPOPT about 4 of them from the first second):
    exit 143 and 'shipsym: terminated' (IPOPT used to report the signal as NonIpopt_Exception_Thrown, exit 1),
    no file."""
    proc = subprocess.Popen([sys.executable, "-m", "shipsym.cli", "ocp", str(SCENARIOS / "ocp_heading_wind.yaml"),
                             "--horizon", "1200", "-o", str(tmp_path / "o.nc")], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None and not _handles_sigterm(proc.pid):
        time.sleep(0.05)
    time.sleep(delay)
    if proc.poll() is not None:
        pytest.skip("the OCP finished before the signal")
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1] == "shipsym: terminated" and "Traceback" not in err
    assert not (tmp_path / "o.nc").exists() and not list(tmp_path.rglob("*.tmp"))


def test_a_killed_pool_command_leaves_no_worker(tmp_path):
    """SIGKILL of the command (no handler runs): its pool workers die with it (parent-death signal)."""
    proc, workers = _rudder_design_on_a_pool(tmp_path)
    proc.kill()
    proc.communicate(timeout=30)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and [w for w in workers if _alive(w)]:
        time.sleep(0.2)
    assert not [w for w in workers if _alive(w)], "pool workers outlived the killed command"


@pytest.mark.parametrize("report", ["ENOSPC", "HDF error"])
def test_a_full_disk_is_one_line_naming_the_file(report, tmp_path, capsys, monkeypatch):
    """A write that fails for lack of space is one line naming the file and 'no space left', exit 2, nothing
    left: as OSError ENOSPC, or as netCDF4 reports it (RuntimeError 'NetCDF: HDF error', the free space then
    deciding the message)."""
    import errno
    import shutil
    from collections import namedtuple

    import netCDF4

    from shipsym.cli import main

    def full(*args, **kwargs):
        if report == "ENOSPC":
            raise OSError(errno.ENOSPC, "No space left on device")
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(netCDF4, "Dataset", full)  # what `shipsym run` writes its NetCDF with
    if report == "HDF error":
        usage = namedtuple("usage", "total used free")
        monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**9, 10**9, 0))
    code = main(["run", str(SCENARIOS / "towed_box.yaml"), "--no-plot", "-o", str(tmp_path / "r.nc")])
    err = capsys.readouterr().err
    assert code == 2 and "r.nc: no space left on the device" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_a_dask_address_that_is_not_a_scheduler_is_one_line_within_the_timeout(tmp_path, capsys, monkeypatch):
    """A server on loopback that answers like a web server: one line naming --dask within the connect timeout."""
    import socket
    import threading

    from shipsym.cli import main

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    port = server.getsockname()[1]
    stop = threading.Event()

    def answer() -> None:
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                continue
            conn.sendall(b"HTTP/1.0 200 OK\r\n\r\n" + b"\xff" * 64)
            time.sleep(0.5)
            conn.close()

    thread = threading.Thread(target=answer, daemon=True)
    thread.start()
    monkeypatch.setenv("SHIPSYM_DASK_TIMEOUT", "3")
    monkeypatch.chdir(tmp_path)
    start = time.monotonic()
    try:
        code = main(["captive", str(SCENARIOS / "kvlcc2_captive.yaml"), "--dask", f"tcp://127.0.0.1:{port}",
                     "--no-plot", "-o", str(tmp_path / "c.nc")])
    finally:
        stop.set()
        thread.join()
        server.close()
    err = capsys.readouterr().err
    assert code == 2 and "--dask: cannot reach a Dask scheduler" in err and "Traceback" not in err
    assert time.monotonic() - start < 60  # the rig is built first; the connection gives up after 3 + 2 s
    assert not (tmp_path / "c.nc").exists()


@pytest.mark.parametrize("cores", [1, 2])
def test_a_stopped_command_ends_its_background_compilers(towed_box, monkeypatch, tmp_path, cores):
    """What a SIGTERM or Ctrl-C does to the builds running in the background (the optimised one; on two cores the
    quick one too): their process groups are killed and their locks and work folders removed, so no compiler
    writes into the cache after the command."""
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setattr(compiled, "QUICK_FIRST_BYTES", 1000)
    monkeypatch.setattr(compiled.os, "cpu_count", lambda: cores)
    LoopBuild([towed_box.rhs], "rhs_stop")
    running = compiled.background_builds()
    assert len(running) == cores and all(p.poll() is None for p in running)
    compiled.stop_background_builds()
    assert all(p.poll() is not None for p in running)
    time.sleep(0.5)
    assert not list(tmp_path.glob("*.building")) and not [p for p in tmp_path.iterdir() if p.is_dir()]
    # one core: the quick -O0 build was made before the command went on; two: it was stopped with the other
    assert len(list(tmp_path.glob("rhs_stop_*.so"))) == (1 if cores == 1 else 0)


def test_a_closed_pipe_is_a_quiet_exit_141(monkeypatch, capfd):
    """The reader went away (`shipsym … | head`): exit 141, no traceback."""
    from shipsym import cli
    from shipsym.commands import trim

    def closed(args):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(trim, "main", closed)
    assert cli.main(["trim", str(SCENARIOS / "kvlcc2_turning_35_stbd.yaml")]) == 141
    assert "Traceback" not in capfd.readouterr().err


def test_a_stop_belongs_to_its_command(capsys):
    """A stop recorded by an earlier command in the same process does not turn a later error into 'terminated'."""
    from shipsym import stopping
    from shipsym.cli import main

    stopping.request("terminated")
    assert main(["trim", str(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"), "--speed", "0 kn"]) == 2
    assert "shipsym: error: --speed" in capsys.readouterr().err and stopping.requested() is None


def _processes_with(marker: str) -> list[int]:
    """Processes whose command line names `marker` (a test's own folder: its compilers' sources and outputs)."""
    return [int(p.parent.name) for p in Path("/proc").glob("[0-9]*/cmdline")
            if marker.encode() in _cmdline(int(p.parent.name)) and _alive(int(p.parent.name))]


def _compiler_running(marker: str) -> bool:
    return any(b"cc1" in _cmdline(pid) or b"/as\x00" in _cmdline(pid) for pid in _processes_with(marker))


SHIPSYM = [sys.executable, "-m", "shipsym.cli"]
#: a build in the foreground through the API (the command line's builds of loops run in the background), in a
#: script that makes SIGTERM an exit as the command line does (Python's default is to die without any clean-up)
#: and Ctrl-C Python's KeyboardInterrupt (stated: a child started while its parent ignores SIGINT would inherit
#: the ignoring, and Python then keeps it)
FOREGROUND_BUILD = (
    "import signal, sys; signal.signal(signal.SIGTERM, lambda *_: sys.exit(143)); "
    "signal.signal(signal.SIGINT, signal.default_int_handler); import shipsym; "
    "from shipsym.solvers.compiled import compile_functions; "
    f"m = shipsym.ShipModel(shipsym.load_scenario({str(SCENARIOS / 'forced_heading_waves_free.yaml')!r})); "
    "compile_functions([m.rhs, m.outputs], 'foreground')")
COMPILING_COMMANDS = {
    "fmu": lambda out: [*SHIPSYM, "fmu", str(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"), "-o", str(out / "turn.fmu")],
    "cold run, background builds": lambda out: [*SHIPSYM, "run", str(SCENARIOS / "forced_heading_waves_free.yaml"),
                                                "--no-plot", "-o", str(out / "r.nc")],
    "cold small run": lambda out: [*SHIPSYM, "run", str(SCENARIOS / "kvlcc2_turning_35_stbd.yaml"), "--no-plot", "-o",
                                   str(out / "r.nc")],
    "foreground build in the API": lambda out: [sys.executable, "-c", FOREGROUND_BUILD],
}


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
@pytest.mark.parametrize("command", sorted(COMPILING_COMMANDS))
def test_a_command_stopped_while_it_compiles_leaves_no_compiler_and_no_file(tmp_path, command, sig):
    """SIGTERM or Ctrl-C while gcc runs (the FMU's build; a cold run's builds, in the foreground or background):
    the command ended the gcc driver only, cc1 ran on and its `cc*.s` stayed in the temporary folder. Now the
    compiler's whole process group is ended and its temporary files were in a private folder, removed."""
    system_tmp, cache, out = tmp_path / "tmp", tmp_path / "cache", tmp_path / "out"
    for folder in (system_tmp, out):
        folder.mkdir()
    env = dict(os.environ, SHIPSYM_CACHE=str(cache), TMPDIR=str(system_tmp), SHIPSYM_MODEL_CACHE="0")
    proc = subprocess.Popen(COMPILING_COMMANDS[command](out), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.monotonic() + 120
    while not _compiler_running(str(tmp_path)) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, "the command ended before its compiler was seen"
    assert _compiler_running(str(tmp_path))
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    if command.endswith("API"):  # the script's own handling: Ctrl-C a KeyboardInterrupt, SIGTERM an exit
        assert proc.returncode == (143 if sig == signal.SIGTERM else -signal.SIGINT), err
    else:
        assert proc.returncode == (143 if sig == signal.SIGTERM else 130), err
        assert "Traceback" not in err
    time.sleep(0.3)
    assert _processes_with(str(tmp_path)) == []
    assert list(system_tmp.iterdir()) == []
    assert list(out.iterdir()) == []
    left = [p for p in cache.rglob("*") if p.is_dir() or p.suffix in (".building", ".tmp", ".c", ".s")]
    assert left == []
