"""Built models kept on disk: a `ShipModel` whose scenario was built before is loaded from CasADi's own
serialization instead of rebuilt (the wave case: 0.5 s against 5.9 s of building).

An entry is CasADi's serialization of the model's functions plus plain data (JSON: numbers, strings, tuples and
the model's own records, by an explicit list of their classes), sealed with a digest of its content, its key and
the code digest (`cachedir.seal`): nothing in it is executed on load (no pickle), and a damaged entry is refused
with one warning and rebuilt, never loaded as a model of something else.

The key is a digest of everything the build reads: the whole `Scenario` record (every field of every record,
force model inputs, arrays by their bytes, files a record names by their contents), shipsym's own source and
data files, and the versions of Python, CasADi, numpy and SciPy. A record the digest does not know how to read
makes the model uncacheable (it is built, never guessed), so an edited scenario, a changed table, a changed
line of code or an upgraded library can only miss the cache, never load a model of something else.
`SHIPSYM_MODEL_CACHE=0` turns the cache off.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
import json
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ..cachedir import cache_dir, discard_entry, installed_version, read_sealed, remove_entry, write_sealed

#: a file a record names is hashed by content up to this size, above it by size and modification time
CONTENT_HASH_BYTES = 20_000_000
#: only models that took longer than this to build are kept (a quicker one is rebuilt: no disk for nothing); the
#: KVLCC2's 6-DOF MMG model builds in 40 ms and loads in 5 ms, an eighth of a warm `shipsym run`
MIN_BUILD_SECONDS = 0.02  # s
#: models larger than this (serialized) are not kept
MAX_ENTRY_BYTES = 200_000_000
#: the most models kept; the least recently stored go first
MAX_ENTRIES = 100
#: how deep a record may nest before the digest gives up (and the model is built)
MAX_DEPTH = 40


class Uncacheable(Exception):
    """A scenario part the digest cannot read: the model is built instead."""


@lru_cache(maxsize=1)
def code_digest() -> str:
    """A digest of shipsym's source and data files and of the versions of Python and of the libraries a build
    computes with (CasADi, numpy, SciPy): a changed line or an upgraded library rebuilds. The files' digest is
    remembered in the cache folder under their names, sizes and modification times, so that a warm start does
    not read them all again (20 ms); any change to one of those reads them."""
    import json
    import platform

    root = Path(__file__).resolve().parents[1]
    files = []
    for folder, subfolders, names in os.walk(root):  # os.walk: a third of Path.rglob's time
        subfolders[:] = sorted(d for d in subfolders if d != "__pycache__")
        files += [Path(folder, n) for n in sorted(names) if n.endswith((".py", ".csv"))]
    stats = hashlib.sha256()
    for path in files:
        st = path.stat()
        stats.update(f"{path.relative_to(root)}\0{st.st_size}\0{st.st_mtime_ns}\0".encode())
    memo = cache_dir() / "code-digest.json"
    depends = {"kind": "code digest"}
    try:
        known = json.loads(read_sealed(memo, depends) or b"{}")
    except ValueError:
        known = {}
    sources = known.get("sources") if isinstance(known, dict) and known.get("stats") == stats.hexdigest() else None
    if not isinstance(sources, str):
        h = hashlib.sha256()
        for path in files:
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
        sources = h.hexdigest()
        try:
            write_sealed(memo, json.dumps({"stats": stats.hexdigest(), "sources": sources}).encode(), depends)
        except OSError:
            pass  # a cache that cannot be written reads the files next time too
    versions = " ".join([platform.python_version(), *(installed_version(n) for n in ("casadi", "numpy", "scipy"))])
    return hashlib.sha256(f"{versions}\0{sources}".encode()).hexdigest()


def _feed(h, obj: Any, depth: int, seen: set[int]) -> None:
    if depth > MAX_DEPTH:
        raise Uncacheable("nested too deeply")
    h.update(type(obj).__qualname__.encode() + b"\x00")
    if obj is None or isinstance(obj, (bool, int, float, complex, str, bytes, np.generic)):
        h.update(repr(obj).encode() + b"\x00")
        return
    if isinstance(obj, np.ndarray):
        if obj.dtype == object:
            h.update(repr(obj.shape).encode())
            for item in obj.ravel():
                _feed(h, item, depth + 1, seen)
            return
        h.update(f"{obj.dtype.str}{obj.shape}".encode())
        h.update(np.ascontiguousarray(obj).tobytes())
        return
    if isinstance(obj, Path):
        _feed_file(h, obj)
        return
    if id(obj) in seen:  # a record reached twice (shared, or a cycle): its place is enough
        h.update(b"<seen>")
        return
    seen = seen | {id(obj)}
    if isinstance(obj, Mapping):
        for key in sorted(obj, key=repr):
            _feed(h, key, depth + 1, seen)
            _feed(h, obj[key], depth + 1, seen)
        return
    if isinstance(obj, (list, tuple, set, frozenset)):
        items = sorted(obj, key=repr) if isinstance(obj, (set, frozenset)) else obj
        h.update(f"[{len(items)}]".encode())
        for item in items:
            _feed(h, item, depth + 1, seen)
        return
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            h.update(f.name.encode())
            _feed(h, getattr(obj, f.name), depth + 1, seen)
        return
    module = type(obj).__module__
    if module.startswith("shipsym.") and hasattr(obj, "__dict__"):  # the project's own records and models
        _feed(h, vars(obj), depth + 1, seen)
        return
    if module.startswith("casadi") and hasattr(obj, "serialize"):
        h.update(obj.serialize().encode())
        return
    raise Uncacheable(f"a {module}.{type(obj).__qualname__} in the scenario")


def _feed_file(h, path: Path) -> None:
    h.update(str(path).encode())
    try:
        stat = path.stat()
    except OSError:
        h.update(b"<missing>")
        return
    if path.is_file():
        if stat.st_size <= CONTENT_HASH_BYTES:
            h.update(hashlib.sha256(path.read_bytes()).digest())
        else:
            h.update(f"{stat.st_size}:{stat.st_mtime_ns}".encode())
    # a folder is a place files are read from; those files enter the digest as what was read from them


def scenario_digest(scenario: Any) -> str | None:
    """The cache key of a scenario's model, or None if some part of it cannot be digested."""
    h = hashlib.sha256(code_digest().encode())
    try:
        _feed(h, scenario, 0, set())
    except (Uncacheable, RecursionError):
        return None
    return h.hexdigest()


def _entry(digest: str) -> Path:
    return cache_dir() / "models" / f"{digest}.model"


def enabled() -> bool:
    return os.environ.get("SHIPSYM_MODEL_CACHE", "1") != "0"


def _depends(digest: str) -> dict[str, str]:
    """What an entry is for, sealed into it: its key and the code and versions it was built with."""
    return {"kind": "model", "key": digest, "code": code_digest()}


def encode(obj: Any, records: Mapping[str, type]) -> Any:
    """Plain data as JSON values: tuples, lists, dicts, slices and the record classes named in `records` (frozen
    dataclasses) tagged; anything else is Uncacheable (the model is then not kept)."""
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    if isinstance(obj, tuple):
        return {"$tuple": [encode(x, records) for x in obj]}
    if isinstance(obj, list):
        return [encode(x, records) for x in obj]
    if isinstance(obj, dict):
        return {"$dict": [[encode(k, records), encode(v, records)] for k, v in obj.items()]}
    if isinstance(obj, slice):
        return {"$slice": [obj.start, obj.stop, obj.step]}
    name = type(obj).__qualname__
    if records.get(name) is type(obj) and dataclasses.is_dataclass(obj):
        return {"$record": name, "fields": {f.name: encode(getattr(obj, f.name), records)
                                            for f in dataclasses.fields(obj)}}
    raise Uncacheable(f"a {type(obj).__module__}.{name} in the model")


def decode(obj: Any, records: Mapping[str, type]) -> Any:
    """The inverse of `encode`; ValueError for anything `encode` does not write."""
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    if isinstance(obj, list):
        return [decode(x, records) for x in obj]
    if isinstance(obj, dict) and len(obj) in (1, 2):
        if set(obj) == {"$tuple"} and isinstance(obj["$tuple"], list):
            return tuple(decode(x, records) for x in obj["$tuple"])
        if set(obj) == {"$dict"} and isinstance(obj["$dict"], list):
            return {decode(k, records): decode(v, records) for k, v in obj["$dict"]}
        if set(obj) == {"$slice"} and isinstance(obj["$slice"], list) and len(obj["$slice"]) == 3 \
                and all(x is None or type(x) is int for x in obj["$slice"]):
            return slice(*obj["$slice"])
        if set(obj) == {"$record", "fields"} and obj["$record"] in records and isinstance(obj["fields"], dict):
            cls = records[obj["$record"]]
            fields = {f.name for f in dataclasses.fields(cls)}
            if set(obj["fields"]) != fields:
                raise ValueError(f"a {obj['$record']} with fields {sorted(obj['fields'])}")
            return cls(**{k: decode(v, records) for k, v in obj["fields"].items()})
    raise ValueError(f"an unexpected value {str(obj)[:60]}")


def load(digest: str, records: Mapping[str, type]) -> tuple[dict[str, Any], str] | None:
    """The plain attributes and the serialized functions of a model built before (None if there is none; a
    damaged entry is discarded with one warning)."""
    path = _entry(digest)
    content = read_sealed(path, _depends(digest))
    if content is None:
        return None
    plain, _, functions = content.partition(b"\n")
    try:
        state = decode(json.loads(plain), records)
        if not isinstance(state, dict):
            raise ValueError("not a mapping")
        return state, functions.decode("ascii")
    except (ValueError, TypeError, UnicodeDecodeError) as exc:  # sealed by this code, yet unreadable: refuse it
        discard_entry(path, f"its content cannot be read ({exc})")
        return None


def store(digest: str, state: dict[str, Any], functions: str, records: Mapping[str, type]) -> None:
    """Keep a model's attributes (atomically; a cache that cannot be written costs a rebuild next time, a model
    with a value `encode` does not know is not kept)."""
    try:
        plain = json.dumps(encode(state, records), separators=(",", ":")).encode()
    except Uncacheable:
        return
    if len(plain) + len(functions) > MAX_ENTRY_BYTES:
        return
    try:
        path = _entry(digest)
        write_sealed(path, plain + b"\n" + functions.encode("ascii"), _depends(digest))
        _prune(path.parent)
    except OSError:
        pass


def discard(digest: str, why: str) -> None:
    """Remove an entry its reader refused, with one warning (the model is rebuilt)."""
    discard_entry(_entry(digest), why)


def _prune(folder: Path) -> None:
    """Keep at most MAX_ENTRIES models (a sweep over edited scenarios must not fill the disk); entries of an
    older shipsym (pickles) are removed."""
    for old in folder.glob("*.pkl"):
        remove_entry(old)
    entries = sorted(folder.glob("*.model"), key=lambda p: p.stat().st_mtime)
    for old in entries[:max(0, len(entries) - MAX_ENTRIES)]:
        old.unlink(missing_ok=True)
