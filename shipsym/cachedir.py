"""Where shipsym keeps what it can rebuild (compiled libraries, built models, loop records, the quantities already
read with pint), and the rules every entry is kept by.

The folder is $SHIPSYM_CACHE, else ~/.cache/shipsym. It is used only if it is the user's own and private (owned
by the user, not writable by group or others): a cache is code that shipsym loads and runs, so a folder another
user can write into is refused with one warning, as is one that cannot be written, and the run uses a private
temporary cache of its own (a new folder, mode 0700, removed at exit). Every entry but the compiled libraries
(which have SHA-256 records of their own) is *sealed*: written with a digest of its content and of what it
depends on (versions, source digest), checked on load; a mismatch is one warning, the entry removed and
rebuilt. Nothing here imports the rest of shipsym but its errors (every layer may ask for the cache)."""
from __future__ import annotations

import atexit
import hashlib
import json
import os
import shutil
import stat
import tempfile
import warnings
from pathlib import Path
from typing import Any

from .errors import SolverError

#: the compile cache's libraries beyond this size are removed, least recently used first (SHIPSYM_CACHE_MAX_GB)
DEFAULT_CACHE_MAX_BYTES = 2e9  # bytes: about a thousand loops of the wave case's size
#: the first line of a sealed entry; the second is the SHA-256 of the rest
SEAL = b"shipsym-sealed-entry 1\n"


def probe_write(folder: Path) -> None:
    """Create and remove a file in the folder: the one reliable test of writability (permissions, read-only and
    special file systems); raises OSError."""
    fd, probe = tempfile.mkstemp(prefix=".probe.", dir=folder)
    os.close(fd)
    os.unlink(probe)


def write_entry(path: Path, data: bytes) -> None:
    """Write a cache entry through a temporary file renamed into place (a reader never sees half of it; the
    temporary file is removed if the write fails); raises OSError."""
    path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem[:16]}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def cache_budget() -> float:
    """The most bytes of compiled libraries the compile cache keeps (SHIPSYM_CACHE_MAX_GB, GB); a value that is
    not a positive number is refused by name (asked at every use of the cache, warm or cold)."""
    text = os.environ.get("SHIPSYM_CACHE_MAX_GB")
    if text is None:
        return DEFAULT_CACHE_MAX_BYTES
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise SolverError(f"SHIPSYM_CACHE_MAX_GB: expected a positive number of GB; got {text!r}")
    return value * 1e9


def configured_cache() -> Path:
    """The cache folder asked for: $SHIPSYM_CACHE, else ~/.cache/shipsym (not necessarily the one used)."""
    return Path(os.environ.get("SHIPSYM_CACHE") or Path.home() / ".cache" / "shipsym")


def _mode(st: os.stat_result) -> str:
    return f"{stat.filemode(st.st_mode)} ({st.st_mode & 0o777:o}), owner uid {st.st_uid}"


def unsafe_reason(folder: Path) -> str | None:
    """Why the folder is not a private folder of this user (None if it is one): owned by the user, a folder,
    not writable by group or others. What shipsym loads from a cache is code it runs."""
    try:
        st = folder.stat()
    except OSError as exc:
        return f"cannot be read ({exc.strerror or exc})"
    if not stat.S_ISDIR(st.st_mode):
        return "is not a folder"
    if st.st_uid != os.getuid():
        return f"belongs to another user ({_mode(st)})"
    if st.st_mode & 0o022:
        return f"can be written by other users ({_mode(st)})"
    return None


_PROBED: set[str] = set()  #: cache folders already found writable (cache_dir is asked at every build)
_FALLBACK: dict[str, Path] = {}  #: configured folder -> the private temporary cache used instead


def _unusable(root: Path) -> str | None:
    """Why the configured cache cannot be used (None if it can): not creatable, not writable, not private."""
    if root.exists() and not root.is_dir():
        return "is not a folder"
    try:
        root.mkdir(mode=0o700, parents=True, exist_ok=True)
    except OSError as exc:
        return f"cannot be created ({exc.strerror or exc})"
    why = unsafe_reason(root)
    if why is not None:
        return why
    if str(root) not in _PROBED:
        try:
            probe_write(root)
        except OSError as exc:
            return f"cannot be written ({exc.strerror or exc})"
        _PROBED.add(str(root))
    return None


def _private_temporary() -> Path:
    """A new private cache for this process (mkdtemp: a unique name, mode 0700, never a folder found there),
    removed when the process ends."""
    folder = Path(tempfile.mkdtemp(prefix="shipsym-cache-"))
    atexit.register(_remove_if_mine, folder, os.getpid())
    return folder


def _remove_if_mine(folder: Path, creator: int) -> None:
    """Remove a private temporary cache at exit, in the process that made it only (a forked worker inherits the
    exit handler, not the folder)."""
    if os.getpid() == creator:
        shutil.rmtree(folder, ignore_errors=True)


def cache_dir() -> Path:
    """The cache folder to use: the configured one if it is usable and private, else (with one warning naming
    the folder and why) a private temporary cache for this run. Refuses a bad SHIPSYM_CACHE_MAX_GB."""
    cache_budget()
    root = configured_cache()
    if str(root) in _FALLBACK:
        return _FALLBACK[str(root)]
    why = _unusable(root)
    if why is None:
        return root
    fallback = _FALLBACK[str(root)] = _private_temporary()
    warnings.warn(f"the compile cache {root} {why}; not used: a private temporary cache {fallback} serves this run",
                  RuntimeWarning, stacklevel=2)
    return fallback


def is_private_file(path: Path) -> bool:
    """A regular file (not a link, a folder or a device) of this user's that nobody else can write: the only
    kind of cache entry shipsym loads."""
    try:
        st = path.lstat()
    except OSError:
        return False
    return stat.S_ISREG(st.st_mode) and st.st_uid == os.getuid() and not st.st_mode & 0o022


class DamagedEntry(Exception):
    """A sealed entry whose content does not match its digest (or is not a sealed entry at all)."""


def _depends_line(depends: dict[str, Any]) -> bytes:
    """What an entry depends on, as the one line sealed before its content (canonical JSON)."""
    return json.dumps(depends, sort_keys=True, separators=(",", ":")).encode()


def seal(content: bytes, depends: dict[str, Any]) -> bytes:
    """A cache entry's bytes: content and what it depends on (versions, keys), under the SHA-256 of both."""
    body = _depends_line(depends) + b"\n" + content
    return SEAL + hashlib.sha256(body).hexdigest().encode() + b"\n" + body


def unseal(data: bytes, depends: dict[str, Any] | None) -> bytes:
    """The content of a sealed entry made for `depends` (None: whatever it was made for); DamagedEntry if it is
    not whole or made for other versions or keys."""
    if not data.startswith(SEAL):
        raise DamagedEntry("it is not a sealed entry")
    digest, _, body = data[len(SEAL):].partition(b"\n")
    if hashlib.sha256(body).hexdigest().encode() != digest:
        raise DamagedEntry("its content does not match its digest")
    head, _, content = body.partition(b"\n")
    if depends is not None and head != _depends_line(depends):
        raise DamagedEntry("it was made for other versions or another key")
    return content


def discard_entry(path: Path, why: str) -> None:
    """Remove a cache entry that cannot be trusted, with one warning (it is rebuilt: the result is the one an empty
    cache gives)."""
    warnings.warn(f"a damaged compile-cache entry was discarded and is rebuilt ({path.name}: {why})", RuntimeWarning,
                  stacklevel=3)
    remove_entry(path)


def remove_entry(path: Path) -> None:
    """Remove whatever stands at a cache entry's place (a file, a link, or a folder put there)."""
    try:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
    except OSError:
        pass


def read_sealed(path: Path, depends: dict[str, Any]) -> bytes | None:
    """The content of a sealed entry (None if there is none); an entry that is damaged, not a private file of this
    user's or made for other versions is discarded with one warning."""
    try:
        st = path.lstat()
    except OSError:
        return None
    if not is_private_file(path):
        discard_entry(path, f"not a private file of this user's ({_mode(st)})")
        return None
    try:
        return unseal(path.read_bytes(), depends)
    except OSError:
        return None
    except DamagedEntry as exc:
        discard_entry(path, str(exc))
        return None


def write_sealed(path: Path, content: bytes, depends: dict[str, Any]) -> None:
    """Write a sealed entry atomically; raises OSError."""
    write_entry(path, seal(content, depends))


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
