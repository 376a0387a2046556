"""Independent units of work mapped in parallel: on a local process pool, or on a Dask cluster given its
scheduler's address (`--dask ADDRESS` of the commands that sweep: rudder-design, polar).

The work function and its arguments must be picklable (module-level functions, plain data); results come
back in the order of the work.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

from .errors import ScenarioError

#: how long `--dask ADDRESS` waits for the scheduler before it says it cannot reach it
DASK_CONNECT_TIMEOUT = 10.0  # s
#: local worker processes (this project's reference machine has 2 cores)
LOCAL_WORKERS = 2


def parallel_map(fn: Callable[[Any], Any], work: Sequence[Any], *, dask_address: str | None = None,
                 executor: Executor | None = None, workers: int = LOCAL_WORKERS) -> list[Any]:
    """[fn(w) for w in work], in parallel; a Dask scheduler that cannot be reached is a one-line error."""
    work = list(work)
    if dask_address:
        try:
            from distributed import Client
        except ImportError:
            raise ScenarioError("--dask", "Dask is needed: pip install -e '.[dask]'") from None
        try:
            client = Client(dask_address, timeout=DASK_CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ScenarioError("--dask", f"cannot reach a Dask scheduler at {dask_address!r} within "
                                f"{DASK_CONNECT_TIMEOUT:g} s ({exc.__class__.__name__})") from None
        with client:
            return client.gather(client.map(fn, work, pure=False))
    if executor is not None:
        return list(executor.map(fn, work))
    if len(work) <= 1 or workers <= 1:
        return [fn(w) for w in work]
    with ProcessPoolExecutor(max_workers=min(len(work), workers)) as pool:
        return list(pool.map(fn, work))
