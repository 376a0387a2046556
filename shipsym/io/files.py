"""Files written whole or not at all: temporary files in the target's folder, renamed into place.

A run's outputs (results, CSV, figure) are written as a set: every temporary file first, then all renamed,
so an interrupted or failed run leaves none of them (and no temporary file: they are removed on any
exception, SIGTERM and Ctrl-C included, and stale ones of a killed process are removed by the next write).
Written files get the user's umask, like any other file they write.
"""
from __future__ import annotations

import os
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from ..errors import ShipsymError
from ..cachedir import probe_write

#: a temporary file older than this beside a target was left by a killed process
STALE_SECONDS = 600.0


class OutputError(ShipsymError, OSError):
    """An output path that cannot be written (a folder, a file in the way, no permission, a clash)."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def checked_output(path: str | Path, option: str, suffix: str | None = None) -> Path:
    """An output path that can be written: its folder exists or can be made, it is not a folder itself, and it
    has the expected suffix; otherwise an error naming the option."""
    path = Path(path)
    if suffix is not None and path.suffix.lower() != suffix:
        raise OutputError(f"{option}: expected a {suffix} file; got {str(path)!r}")
    if path.is_dir():
        raise OutputError(f"{option}: {path} is a folder; give a file name")
    if path.exists() and not path.stat().st_mode & 0o222:  # by its mode: root's access() would say writable
        raise OutputError(f"{option}: {path} is write-protected (mode {path.stat().st_mode & 0o777:o}); remove it "
                          "or give another file")
    checked_folder(path.parent, option)
    return path


def checked_folder(path: str | Path, option: str) -> Path:
    """An output folder that exists or can be made and can be written; otherwise an error naming the option."""
    path = Path(path)
    for p in [path, *path.parents]:
        if p.exists():
            if not p.is_dir():
                raise OutputError(f"{option}: {p} is a file, not a folder")
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{option}: cannot create the folder {path} ({exc.strerror})") from None
    try:
        probe_write(path)
    except OSError as exc:
        raise OutputError(f"{option}: cannot write in {path} ({exc.strerror})") from None
    return path


def _remove_stale(path: Path) -> None:
    now = time.time()
    for old in path.parent.glob(f".{path.name}.*.tmp"):
        try:
            if now - old.stat().st_mtime > STALE_SECONDS:
                old.unlink()
        except OSError:
            pass


def write_all(items: Sequence[tuple[str | Path, Callable[[str], None]]]) -> list[Path]:
    """Write several files all or none: each `writer(tmp)` into a temporary file, then every one renamed."""
    temps: list[tuple[str, Path]] = []
    mode = 0o666 & ~_umask()
    try:
        for target, writer in items:
            target = Path(target)
            target.parent.mkdir(parents=True, exist_ok=True)
            _remove_stale(target)
            fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
            os.close(fd)
            temps.append((tmp, target))
            try:
                writer(tmp)
            except (OSError, RuntimeError) as exc:  # netCDF4 reports a full disk as RuntimeError "HDF error"
                raise _write_error(target, exc) from None
            os.chmod(tmp, mode)  # mkstemp makes 0600; the rename keeps the temporary file's mode
        for tmp, target in temps:
            os.replace(tmp, target)
    except BaseException:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)
        raise
    return [target for _, target in temps]


#: a folder with less free space than this after a failed write was full
FULL_MARGIN = 1 << 20  # bytes


def _write_error(target: Path, exc: BaseException) -> OutputError:
    """The one-line error of a failed write: 'no space left' when the disk is (or was) full."""
    import errno
    import shutil

    full = getattr(exc, "errno", None) == errno.ENOSPC
    if not full:
        try:
            full = shutil.disk_usage(target.parent).free < FULL_MARGIN
        except OSError:
            pass
    if full:
        return OutputError(f"{target}: no space left on the device (nothing written)")
    reason = getattr(exc, "strerror", None) or (str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
    return OutputError(f"{target}: could not write it ({reason}; nothing written)")


def atomic_write(path: str | Path, writer: Callable[[str], None]) -> None:
    """Call `writer(tmp)` on a temporary path beside `path`, then rename it to `path` (removed on failure)."""
    write_all([(path, writer)])
