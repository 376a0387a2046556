"""Where shipsym keeps what it can rebuild: compiled libraries, the quantities already read with pint.

$SHIPSYM_CACHE, else ~/.cache/shipsym; a place that cannot be written falls back to a temporary folder, with one
warning. Nothing here imports the rest of shipsym (every layer may ask for the cache)."""
from __future__ import annotations

import os
import tempfile
import warnings
from pathlib import Path


def probe_write(folder: Path) -> None:
    """Create and remove a file in the folder: the one reliable test of writability (permissions, read-only and
    special file systems); raises OSError."""
    fd, probe = tempfile.mkstemp(prefix=".probe.", dir=folder)
    os.close(fd)
    os.unlink(probe)


def write_entry(path: Path, data: bytes) -> None:
    """Write a cache entry through a temporary file renamed into place (a reader never sees half of it; the
    temporary file is removed if the write fails); raises OSError."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem[:16]}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


_WARNED_CACHE: set[str] = set()
_WRITABLE_CACHE: set[str] = set()  #: cache folders already probed (cache_dir is asked at every build)


def _writable_dir(path: Path) -> bool:
    try:
        path.mkdir(parents=True, exist_ok=True)
        if str(path) not in _WRITABLE_CACHE:
            probe_write(path)
            _WRITABLE_CACHE.add(str(path))
        return True
    except OSError:
        return False


def cache_dir() -> Path:
    """Where compiled libraries are kept: $SHIPSYM_CACHE, else ~/.cache/shipsym; a place that cannot be
    written (a file, no permission) falls back to a temporary cache, with one warning."""
    root = Path(os.environ.get("SHIPSYM_CACHE") or Path.home() / ".cache" / "shipsym")
    if _writable_dir(root):
        return root
    fallback = Path(tempfile.gettempdir()) / f"shipsym-cache-{os.getuid()}"
    if str(root) not in _WARNED_CACHE:
        _WARNED_CACHE.add(str(root))
        warnings.warn(f"the compile cache {root} cannot be written; using {fallback} for this run",
                      RuntimeWarning, stacklevel=2)
    fallback.mkdir(parents=True, exist_ok=True)
    return fallback


def installed_version(name: str) -> str:
    """The installed version of a distribution, '-' if none: read from its `NAME-VERSION.dist-info` folder
    beside the package, which costs one directory listing where importlib.metadata costs 25-60 ms of imports at
    every start (it is the fallback when the folder is not found, e.g. an egg or a renamed distribution)."""
    import importlib.util

    spec = importlib.util.find_spec(name)
    if spec is not None and spec.origin:
        site = Path(spec.origin).parent.parent
        prefix = name.replace("-", "_").lower() + "-"
        try:
            found = [e for e in os.listdir(site) if e.lower().startswith(prefix) and e.endswith(".dist-info")]
        except OSError:
            found = []
        if len(found) == 1:
            return found[0][len(prefix):-len(".dist-info")]
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(name)
    except PackageNotFoundError:
        return "-"
