"""Generated C code: CasADi functions → C source → shared library (gcc), cached by source hash.

`compile_functions` builds synchronously. `LoopBuild` is what the solvers use so that a first run is as
fast as the run itself: a library already in the cache is loaded at once; a small source is compiled
optimised (`-O2`) on the spot; a large one (the wave case's 1.1 MB loop: ~16 s at -O2 against ~4 s at -O0)
gets a quick unoptimised build to start with, while the optimised build runs in the background, detached,
niced, and lands in the cache atomically — the run switches to it between chunks when it is ready, and
the next run loads it. With a second core the quick build compiles beside the run too, which starts in
CasADi's interpreter (the same numbers, bit for bit) and switches to it between chunks. A caller that knows
how long its work takes in the interpreter (`interpreted=`) gets the interpreter, the optimised build in the
background, whenever the build it would wait for takes longer: a cold cache never makes a command wait longer
than the interpreted path would. Without a working C compiler the functions stay in CasADi's interpreter
(same results, slower), with one warning.
"""
from __future__ import annotations

import hashlib
import json
import os
import shlex
import shutil
import subprocess
import tempfile
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import casadi as ca

from ..cachedir import (DamagedEntry, cache_budget, cache_dir, discard_entry, is_private_file, read_sealed,
                        remove_entry, unseal, write_sealed)

DEFAULT_FLAGS = ("-O2", "-fPIC", "-shared")
QUICK_FLAGS = ("-O0",)
#: generated sources larger than this get a quick build first and the optimised one in the background
QUICK_FIRST_BYTES = 100_000
#: s per MB of generated C, measured on the 2-core reference machine with gcc 14 (loops of 0.09-0.14 MB and the
#: OCP's 3.4 MB interval map): what the announcement says and what a build is weighed at against the interpreter
SECONDS_PER_MB = {"-O0": 3.5, "-O1": 10.0, "-O2": 15.0}
#: the compile cache's libraries beyond `cachedir.cache_budget()` (SHIPSYM_CACHE_MAX_GB) are removed, least
#: recently used first, down to this fraction of it
PRUNE_TO = 0.8
_BACKGROUND: list[subprocess.Popen] = []
#: pid -> (lock file, work folder) of each background build
_BACKGROUND_FILES: dict[int, tuple[Path, Path]] = {}
_WARNED_NO_COMPILER = False


def compiler() -> str | None:
    """The C compiler ($CC, else gcc), or None if it cannot be found."""
    cc = os.environ.get("CC", "gcc")
    return shutil.which(cc)


def generate_source(functions: list[ca.Function], name: str, *, with_header: bool = False) -> dict[str, str]:
    """C source (and header) text for the functions, as {filename: text}."""
    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator(f"{name}.c", {"with_header": with_header})
        for f in functions:
            cg.add(f)
        cg.generate(tmp + os.sep)
        return {p.name: p.read_text() for p in Path(tmp).iterdir()}


def _flags(flags: tuple[str, ...] | None, native: bool = False) -> list[str]:
    return list(DEFAULT_FLAGS if flags is None else (*flags, "-fPIC", "-shared")) + (
        ["-march=native"] if native else []
    )


def _library(name: str, source: str, flags: list[str], cc: str) -> Path:
    digest = hashlib.sha256((source + " ".join(flags) + cc).encode()).hexdigest()[:20]
    return cache_dir() / f"{name}_{digest}.so"


def reset_compiler_warning() -> None:
    """Warn again on the next fallback to the interpreter (the warning is given once per process)."""
    global _WARNED_NO_COMPILER
    _WARNED_NO_COMPILER = False


def _warn_no_compiler(reason: str) -> None:
    global _WARNED_NO_COMPILER
    if not _WARNED_NO_COMPILER:
        warnings.warn(f"{reason}; using CasADi's interpreter (same results, slower)", RuntimeWarning, stacklevel=3)
        _WARNED_NO_COMPILER = True


def prune_libraries() -> list[Path]:
    """Remove the compile cache's least recently used libraries (a load or a build marks a library used),
    with their records, when they take more than `cache_budget()`, down to PRUNE_TO of it. A library another
    process has loaded stays usable by it (its pages outlive the file's name)."""
    remove_stale_work()
    budget = cache_budget()
    libs = []
    for lib in cache_dir().glob("*.so"):
        try:
            libs.append((lib, lib.stat()))
        except OSError:
            continue
    total = sum(st.st_size for _, st in libs)
    if total <= budget:
        return []
    removed = []
    for lib, st in sorted(libs, key=lambda item: item[1].st_mtime):
        if total <= PRUNE_TO * budget:
            break
        remove_entry(lib)
        remove_entry(_sidecar(lib))
        total -= st.st_size
        removed.append(lib)
    gone = {lib.name for lib in removed}
    for record in cache_dir().glob("loop_*.json"):
        try:
            if json.loads(unseal(record.read_bytes(), None)).get("library") in gone:
                record.unlink(missing_ok=True)
        except (OSError, ValueError, AttributeError, DamagedEntry):
            continue  # a damaged record is discarded when it is read
    return removed


#: a build's work folder older than this is what a killed process left (a build takes minutes at most)
STALE_WORK_SECONDS = 3600.0  # s


def remove_stale_work() -> list[Path]:
    """Remove the work folders and temporary files that builds killed outright left in the cache (a pool worker
    ended by SIGTERM runs no clean-up; a stop of the command itself removes its own at once)."""
    now, removed = time.time(), []
    root = cache_dir()
    for path in [*root.glob("tmp*"), *root.glob(".*.tmp"), *root.glob(".*_*.*")]:
        try:
            st = path.lstat()
        except OSError:
            continue
        if now - st.st_mtime > STALE_WORK_SECONDS and (path.is_dir() or path.suffix == ".tmp"):
            remove_entry(path)
            removed.append(path)
    return removed


def _used(lib: Path) -> None:
    """Mark a library as used now (its modification time: what the pruning orders by)."""
    try:
        os.utime(lib)
    except OSError:
        pass


def _sidecar(lib: Path) -> Path:
    """The record beside a cached library: its SHA-256 and size, written before the library lands."""
    return lib.with_suffix(".sha256")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _intact(lib: Path) -> bool:
    """The cached library is whole and this user's own: a private regular file (as its record) matching the size
    and hash recorded beside it."""
    if not (is_private_file(lib) and is_private_file(_sidecar(lib))):
        return False
    try:
        recorded = _sidecar(lib).read_text().split()
        return len(recorded) == 2 and int(recorded[1]) == lib.stat().st_size and recorded[0] == _digest(lib)
    except (OSError, ValueError):
        return False


def _discard(lib: Path, why: str) -> None:
    discard_entry(lib, why)
    remove_entry(_sidecar(lib))


def _compiler_env(work: Path) -> dict[str, str]:
    """The environment of a compiler whose temporary files (cc1's .s) belong in the work folder `work`."""
    return dict(os.environ, TMPDIR=str(work), TMP=str(work), TEMP=str(work))


def run_compiler(command: list[str], work: Path) -> subprocess.CompletedProcess:
    """Run a compiler in a process group of its own with its temporary files in `work` (a private folder the
    caller removes): when the command is stopped (SIGTERM, Ctrl-C) or fails, the whole group is ended (the
    driver and its cc1, as, ld), so that no compiler outlives it and no temporary file stays behind."""
    import signal

    proc = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=_compiler_env(work), process_group=0)
    try:
        out, err = proc.communicate()
    except BaseException:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
        proc.wait()
        raise
    return subprocess.CompletedProcess(command, proc.returncode, out, err)


def _build(source: str, lib: Path, flags: list[str], cc: str) -> str | None:
    """Compile into `lib` (atomically, its record first); the compiler's error text on failure."""
    prune_libraries()
    with tempfile.TemporaryDirectory(dir=cache_dir()) as tmp:  # mkdtemp: a private folder, removed on any exit
        src = Path(tmp) / "source.c"
        src.write_text(source)
        out = Path(tmp) / "lib.so"
        proc = run_compiler([cc, *flags, "-o", str(out), str(src), "-lm"], Path(tmp))
        if proc.returncode != 0:
            return proc.stderr.strip()[:300]
        record = Path(tmp) / "record"
        record.write_text(f"{_digest(out)} {out.stat().st_size}\n")
        os.replace(record, _sidecar(lib))
        os.replace(out, lib)  # atomic: a concurrent reader never sees a half-written library
    return None


def _load(functions: list[ca.Function], lib: Path) -> dict[str, ca.Function]:
    return {f.name(): ca.external(f.name(), str(lib)) for f in functions}


def _cached(functions: list[ca.Function], lib: Path) -> dict[str, ca.Function] | None:
    """The functions from a cached library, if it is there and whole (a damaged one is discarded)."""
    if not lib.exists() and not lib.is_symlink():
        return None
    if not is_private_file(lib):
        _discard(lib, "it is not a private regular file of this user's")
        return None
    if not _sidecar(lib).exists():  # an entry of an older shipsym, without a record: rebuilt quietly
        lib.unlink(missing_ok=True)
        return None
    if not _intact(lib):
        _discard(lib, "its size or hash does not match its record")
        return None
    try:
        loaded = _load(functions, lib)
    except RuntimeError as exc:
        _discard(lib, f"it does not load: {str(exc).splitlines()[0][:120]}")
        return None
    _used(lib)
    return loaded


def _compiled(functions: list[ca.Function], source: str, lib: Path, flags: list[str], cc: str,
              warn: bool = True) -> dict[str, ca.Function] | None:
    """The functions from the cached library, or built into it now; None (with one warning) if the build fails."""
    cached = _cached(functions, lib)
    if cached is not None:
        return cached
    error = _build(source, lib, flags, cc)
    if error is not None:
        if warn:
            _warn_no_compiler(f"C compilation failed ({error})")
        return None
    return _load(functions, lib)


def compile_functions(
    functions: list[ca.Function], name: str, *, native: bool = False, warn: bool = True,
    flags: tuple[str, ...] | None = None,
) -> dict[str, ca.Function]:
    """The functions compiled to C and loaded with casadi.external, keyed by function name.

    The shared library is cached under `cache_dir()` by a hash of the generated source and flags.
    """
    cc = compiler()
    if cc is None:
        if warn:
            _warn_no_compiler(f"no C compiler found (CC={os.environ.get('CC', 'gcc')!r})")
        return {f.name(): f for f in functions}
    fl = _flags(flags, native)
    source = generate_source(functions, name)[f"{name}.c"]
    built = _compiled(functions, source, _library(name, source, fl, cc), fl, cc, warn)
    return {f.name(): f for f in functions} if built is None else built


def _start_background(source: str, lib: Path, flags: list[str], cc: str, niceness: int = 10) -> bool:
    """Compile `lib` in a detached process (niced by `niceness`) that renames its result into place; False if
    one is running."""
    lock = lib.with_suffix(".building")
    try:
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        if time.time() - lock.stat().st_mtime < 900:  # another build of the same library is under way
            return False
        lock.unlink(missing_ok=True)  # a stale lock (a killed build)
        fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    os.close(fd)
    work = None
    try:  # a stop (Ctrl-C) before the build is registered must not leave its lock or its folder behind
        prune_libraries()
        work = Path(tempfile.mkdtemp(prefix=f".{lib.stem}.", dir=cache_dir()))
        (work / "source.c").write_text(source)
        _spawn_background(lib, work, lock, flags, cc, niceness)
    except BaseException:
        if not any(known == lock for known, _ in _BACKGROUND_FILES.values()):  # else stop_background_builds'
            if work is not None:
                shutil.rmtree(work, ignore_errors=True)
            lock.unlink(missing_ok=True)
        raise
    return True


def _spawn_background(lib: Path, work: Path, lock: Path, flags: list[str], cc: str, niceness: int) -> None:
    """Start the detached build of `lib` from `work/source.c` and register it for `stop_background_builds`."""
    q = {k: shlex.quote(str(v)) for k, v in {"out": work / "lib.so", "src": work / "source.c", "rec": work / "record",
                                             "side": _sidecar(lib), "lib": lib, "work": work, "lock": lock}.items()}
    # the record (hash and size) lands before the library, so a reader never takes a half-copied one as whole
    command = f"nice -n {int(niceness)} {shlex.quote(cc)} {' '.join(map(shlex.quote, flags))}"
    script = (f"{command} -o {q['out']} {q['src']} -lm && "
              f"echo \"$(sha256sum {q['out']} | cut -d' ' -f1) $(wc -c < {q['out']})\" > {q['rec']} && "
              f"mv -f {q['rec']} {q['side']} && mv -f {q['out']} {q['lib']}; rm -rf {q['work']} {q['lock']}")
    # its own process group (a stop of the command stops it: stop_background_builds), in the command's session:
    # with the kernel's autogroups a new session would be scheduled as a peer of the command, niced or not
    # the compiler's own temporary files go into the work folder, removed with it whatever happens
    proc = subprocess.Popen(["sh", "-c", script], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, process_group=0, env=_compiler_env(work))
    _BACKGROUND_FILES[proc.pid] = (lock, work)  # its files first: stop_background_builds removes them with it
    _BACKGROUND.append(proc)


def background_builds() -> list[subprocess.Popen]:
    """The background builds this process started and has not waited for or stopped."""
    return list(_BACKGROUND)


def stop_background_builds() -> None:
    """End the background builds this process started (their process groups) and remove their locks and work
    folders: a stopped command leaves no compiler running."""
    import shutil
    import signal

    for proc in _BACKGROUND:
        if proc.poll() is None:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except OSError:
                pass
            proc.wait()
            lock, work = _BACKGROUND_FILES.get(proc.pid, (None, None))
            if work is not None:
                shutil.rmtree(work, ignore_errors=True)
                lock.unlink(missing_ok=True)
    _BACKGROUND.clear()
    _BACKGROUND_FILES.clear()


def wait_for_background_builds(timeout: float = 600.0) -> None:
    """Wait until the optimised builds this process started have finished (tests, benchmarks)."""
    deadline = time.monotonic() + timeout
    for proc in _BACKGROUND:
        proc.wait(timeout=max(0.0, deadline - time.monotonic()))
    _BACKGROUND.clear()


def spare_core() -> bool:
    """Whether a build can run on a core of its own beside the command (then the command need not wait)."""
    return (os.cpu_count() or 1) >= 2


def build_seconds(megabytes: float, level: str) -> float:
    """About how long gcc takes to build this much generated C at this optimisation level [s]."""
    return SECONDS_PER_MB.get(level, SECONDS_PER_MB["-O2"]) * megabytes


def _about(seconds: float) -> str:
    return "under a second" if seconds < 1 else f"about {seconds:.0f} s"


class LoopBuild:
    """Compiled versions of a solver's loop functions, upgraded to the optimised build when it is ready.

    `code` says what runs now: "C -O2 (cached)", "C -O2", "C -O0 (optimised build in the background)",
    "interpreted".
    """

    def __init__(self, functions: list[ca.Function], name: str, compiled: bool = True,
                 announce: Callable[[str], None] | None = None, flags: tuple[str, ...] | None = None,
                 quick: str = "-O0", ref: tuple | None = None,
                 interpreted: Callable[[], float] | None = None) -> None:
        """`quick`: what runs while a large source's optimised build is under way: "-O0" (a quick build, the
        better choice for long time loops) or "interpreted" (no wait at all: for a few evaluations of a large
        function, such as an OCP's interval map over a handful of IPOPT iterations). `ref`: what determines
        the functions' source (see `recorded`): the optimised library is recorded under it. `interpreted`:
        the caller's estimate of how long its work takes in CasADi's interpreter [s], asked only when the
        library must be built: when the build the command would wait for (the optimised one of a small source,
        the quick one of a large source) takes longer, the work runs interpreted and the optimised build runs
        in the background, so that a cold cache never makes the command wait longer than the interpreter."""
        self._functions = functions
        self._ref, self._flags = ref, flags
        self._pending: Path | None = None
        self._pending_quick: Path | None = None  #: the quick build's library while it compiles beside the run
        self._level = next((f for f in _flags(flags) if f.startswith("-O")), "-O2")
        self._current = {f.name(): f for f in functions}
        self.code = "interpreted"
        if not compiled:
            return
        cc = compiler()
        if cc is None:
            _warn_no_compiler(f"no C compiler found (CC={os.environ.get('CC', 'gcc')!r})")
            return
        source = generate_source(functions, name)[f"{name}.c"]
        fl = _flags(flags)
        lib = _library(name, source, fl, cc)
        level = self._level
        cached = _cached(functions, lib)
        if cached is not None:
            self._current, self.code = cached, f"C {level} (cached)"
            _record(ref, lib, functions, level, flags)
            return
        size = len(source.encode()) / 1e6
        small = len(source) <= QUICK_FIRST_BYTES
        if quick != "interpreted" and interpreted is not None:
            wait = build_seconds(size, level if small else QUICK_FLAGS[0])
            if interpreted() < wait:
                quick, small = "interpreted", False
        if small:
            built = _compiled(functions, source, lib, fl, cc)
            if built is not None:
                self._current, self.code = built, f"C {level}"
                _record(ref, lib, functions, level, flags)
            return
        started = _start_background(source, lib, fl, cc)
        self._pending = lib
        quick_flags = _flags(QUICK_FLAGS)
        quick_lib = _library(name, source, quick_flags, cc)
        quick_fns = None if quick == "interpreted" else _cached(functions, quick_lib)
        # with a second core, the quick build compiles beside the run, which starts in the interpreter
        beside = quick != "interpreted" and quick_fns is None and spare_core()
        if beside:
            _start_background(source, quick_lib, quick_flags, cc, niceness=0)
            self._pending_quick = quick_lib
        quick_wait = build_seconds(size, QUICK_FLAGS[0])
        now = ("CasADi's interpreter meanwhile" if quick == "interpreted" else
               f"CasADi's interpreter until a quick -O0 build is ready ({_about(quick_wait)})" if beside else
               "the quick -O0 build from the cache" if quick_fns is not None else
               f"a quick -O0 build now ({_about(quick_wait)})")
        if announce is not None:
            announce(
                f"compiling {name} ({size:.1f} MB of C): {now}, the optimised {level} build in the background "
                f"({_about(build_seconds(size, level))}{'' if started else ', already under way'}; "
                f"cached in {cache_dir()}, used as soon as it is ready)"
            )
        if quick == "interpreted" or beside:
            self.code = ("interpreted (optimised build in the background)" if not beside else
                         "interpreted (quick and optimised builds in the background)")
            return
        if quick_fns is None:
            quick_fns = _compiled(functions, source, quick_lib, quick_flags, cc, warn=False)
        if quick_fns is None:
            self.code = "interpreted (optimised build in the background)"
            return
        self._current, self.code = quick_fns, "C -O0 (optimised build in the background)"

    def get(self, name: str) -> ca.Function:
        """The best available version of a function (the optimised one once its build has landed)."""
        if self._pending is not None and self._pending.exists() and _intact(self._pending):
            self._current = _load(self._functions, self._pending)
            _record(self._ref, self._pending, self._functions, self._level, self._flags)
            self.code, self._pending, self._pending_quick = f"C {self._level}", None, None
        elif self._pending_quick is not None and self._pending_quick.exists() and _intact(self._pending_quick):
            self._current = _load(self._functions, self._pending_quick)
            self.code, self._pending_quick = "C -O0 (optimised build in the background)", None
        return self._current[name]

    @classmethod
    def recorded(cls, ref: tuple, flags: tuple[str, ...] | None = None) -> "LoopBuild | None":
        """The functions of the optimised library recorded under `ref` (see `_record`), loaded without building
        them or generating their C; None if there is no record, or its library is gone or damaged."""
        cc = compiler()
        if cc is None:
            return None
        path = _record_path(ref, _flags(flags), cc)
        content = read_sealed(path, _record_depends(ref, _flags(flags), cc))
        if content is None:
            return None
        try:
            record = json.loads(content)
            name, names, level = record["library"], [str(n) for n in record["functions"]], str(record["level"])
            if not isinstance(name, str) or Path(name).name != name or not name.endswith(".so"):
                raise ValueError(f"library {name!r}")
        except (ValueError, KeyError, TypeError) as exc:
            discard_entry(path, f"an unreadable record ({exc})")
            return None
        lib = cache_dir() / name
        if not (lib.exists() and _intact(lib)):
            path.unlink(missing_ok=True)
            return None
        try:
            current = {n: ca.external(n, str(lib)) for n in names}
        except RuntimeError:
            return None
        _used(lib)
        self = cls.__new__(cls)
        self._functions, self._ref, self._flags, self._pending, self._level = None, ref, flags, None, level
        self._pending_quick = None
        self._current, self.code = current, f"C {level} (cached)"
        return self


def _record_depends(ref: tuple, flags: list[str], cc: str) -> dict[str, str]:
    """What a loop record is for (sealed into it): the whole key its file name is a prefix of the hash of."""
    return {"kind": "loop record", "key": hashlib.sha256(repr((ref, flags, cc)).encode()).hexdigest()}


def _record_path(ref: tuple, flags: list[str], cc: str) -> Path:
    return cache_dir() / f"loop_{_record_depends(ref, flags, cc)['key'][:24]}.json"


def _record(ref: tuple | None, lib: Path, functions: list[ca.Function], level: str,
            flags: tuple[str, ...] | None = None) -> None:
    """Note which optimised library holds the functions `ref` determines (best effort: a cache that cannot be
    written only costs the next start the code generation)."""
    cc = compiler()
    if ref is None or cc is None:
        return
    text = json.dumps({"library": lib.name, "functions": [f.name() for f in functions], "level": level})
    fl = _flags(flags)
    try:
        write_sealed(_record_path(ref, fl, cc), text.encode(), _record_depends(ref, fl, cc))
    except OSError:
        pass
