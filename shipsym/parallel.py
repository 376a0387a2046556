"""Independent units of work mapped in parallel: on a local process pool, or on a Dask cluster given its
scheduler's address (`--dask ADDRESS` of the commands that sweep: rudder-design, polar).

The work function and its arguments must be picklable (module-level functions, plain data); results come
back in the order of the work.
"""
from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

from .errors import ScenarioError

#: how long `--dask ADDRESS` waits for the scheduler before it says it cannot reach it
DASK_CONNECT_TIMEOUT = 10.0  # s
#: local worker processes (this project's reference machine has 2 cores)
LOCAL_WORKERS = 2


def parallel_map(fn: Callable[[Any], Any], work: Sequence[Any], *, dask_address: str | None = None,
                 executor: Executor | None = None, workers: int = LOCAL_WORKERS,
                 progress: Callable[[int, int], None] | None = None) -> list[Any]:
    """[fn(w) for w in work], in parallel; a Dask scheduler that cannot be reached is a one-line error.
    `progress(done, total)` is called as units finish (in order)."""
    work = list(work)
    n = len(work)
    report = progress or (lambda done, total: None)
    if dask_address:
        try:
            from distributed import Client, as_completed
        except ImportError:
            raise ScenarioError("--dask", "Dask is needed: pip install -e '.[dask]'") from None
        client = _dask_client(Client, dask_address)
        with client:
            futures = client.map(fn, work, pure=False)
            for done, _ in enumerate(as_completed(futures), start=1):
                report(done, n)
            return client.gather(futures)
    if executor is not None:
        return _collect(executor.map(fn, work), n, report)
    if n <= 1 or workers <= 1:
        return _collect(map(fn, work), n, report)
    with ProcessPoolExecutor(max_workers=min(n, workers), initializer=_quiet_worker, initargs=(os.getpid(),)) as pool:
        return _collect(pool.map(fn, work), n, report)


def check_scheduler(address: str) -> None:
    """Refuse, before any work, a Dask address where no scheduler answers (one line, within the connect timeout):
    a command with little work must not run it locally and exit 0 as if it had used the scheduler."""
    try:
        from distributed import Client
    except ImportError:
        raise ScenarioError("--dask", "Dask is needed: pip install -e '.[dask]'") from None
    _dask_client(Client, address).close()


def _dask_client(Client, address: str):
    """A client of the Dask scheduler at `address`, or a one-line error within the connect timeout: the
    connection runs in a thread given DASK_CONNECT_TIMEOUT (+ 2 s), since a server that is not a Dask scheduler
    may never answer, or answer with bytes that Dask reads as an absurd message length."""
    import threading

    timeout = float(os.environ.get("SHIPSYM_DASK_TIMEOUT", DASK_CONNECT_TIMEOUT))
    box: dict[str, Any] = {}

    def connect() -> None:
        try:
            box["client"] = Client(address, timeout=timeout)
        except BaseException as exc:  # anything a non-scheduler provokes (MemoryError included)
            box["error"] = exc

    thread = threading.Thread(target=connect, daemon=True, name="dask-connect")
    thread.start()
    thread.join(timeout + 2.0)
    if "client" in box:
        return box["client"]
    why = type(box["error"]).__name__ if "error" in box else "no answer"
    raise ScenarioError("--dask", f"cannot reach a Dask scheduler at {address!r} within {timeout:g} s ({why})")


def _quiet_worker(parent: int) -> None:
    """A forked worker must not inherit the command's signal handling: SIGTERM (sent by the command when it
    stops) ends it at once, and Ctrl-C, which the terminal sends to the whole group, is the command's to handle;
    otherwise each worker would print a traceback of its own. It dies with the command, even a killed one
    (Linux: a parent-death signal)."""
    import signal

    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    die_with_parent(parent)


def die_with_parent(parent: int, sig: int = 9) -> None:
    """Ask the kernel to send `sig` (default SIGKILL) to this process when its parent dies (Linux prctl
    PR_SET_PDEATHSIG; elsewhere nothing); if the parent is already gone, exit now."""
    import ctypes
    import sys

    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, sig, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:
        os._exit(1)


def _collect(results, n: int, report: Callable[[int, int], None]) -> list[Any]:
    out = []
    for done, result in enumerate(results, start=1):
        out.append(result)
        report(done, n)
    return out
