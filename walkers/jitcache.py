"""Numba's on-disk cache tracks only each function's own source file: a cached function that
calls jitted code from another file keeps the old machine code when that file changes (a
developer would silently run the old physics).

Each module with cached functions declares the files it calls into with ``watch`` (no I/O: a
name in a table); the files those call into are followed from there (``closure``).
``refresh`` — called by the Python entry points into compiled code (``Batch.run``,
``kernel.rhs``, …) before their first call — deletes the cached entries of
every watched module whose dependencies changed since they were written, once per module and
process. So importing a module changes nothing on disk."""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

_watched: dict[str, tuple[str, ...]] = {}  # module file -> the files its compiled code calls into
_fresh: set[str] = set()  # modules already checked in this process


def watch(module_file: str, *dependencies: str) -> None:
    """Declare that the cached compiled code of ``module_file`` calls into ``dependencies``."""
    _watched[module_file] = dependencies


def refresh() -> None:
    """``drop_stale`` for every watched module not yet checked in this process (cheap after
    the first call: a set difference)."""
    for module_file in _watched.keys() - _fresh:
        drop_stale(module_file, *closure(module_file))
        _fresh.add(module_file)


def closure(module_file: str) -> tuple[str, ...]:
    """The files module_file's compiled code calls into, directly or through the watched files
    it calls (a module declares only the files it calls itself)."""
    seen: dict[str, None] = {}
    todo = list(_watched.get(module_file, ()))
    while todo:
        f = todo.pop(0)
        if f not in seen and f != module_file:
            seen[f] = None
            todo.extend(_watched.get(f, ()))
    return tuple(seen)


def drop_stale(module_file: str, *dependencies: str) -> None:
    """Delete module_file's cache entries if the dependencies' sources changed since the digest
    stamped beside them (then stamp the new digest)."""
    cache_dir = Path(module_file).parent / "__pycache__"
    stem = Path(module_file).stem
    digest = hashlib.sha256(b"".join(Path(d).read_bytes() for d in dependencies)).hexdigest()
    stamp = cache_dir / f"{stem}.deps"
    try:
        if stamp.read_text() == digest:
            return
    except OSError:
        pass
    try:
        cache_dir.mkdir(exist_ok=True)
        for f in cache_dir.glob(f"{stem}.*.nb[ic]"):
            f.unlink(missing_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f"{stem}.deps.", suffix=".tmp", dir=cache_dir)  # exclusive, unpredictable
        with os.fdopen(fd, "w") as f:
            f.write(digest)
        os.replace(tmp, stamp)
    except OSError:  # a read-only install: numba then caches elsewhere or not at all
        pass


# --- whether a command will compile (the CLI says so before it does) --------------------------------
def cached_closure(entries, leave_out=()) -> list:
    """The numba dispatchers ``entries`` call, themselves included: every dispatcher named in
    their code (directly or as ``module.function``), followed recursively; ``leave_out``
    dispatchers (code a run of this kind does not reach, e.g. the moving floor's step) and
    what only they call are not followed."""
    import types

    from numba.core.dispatcher import Dispatcher

    def names(code):
        yield from code.co_names
        for c in code.co_consts:
            if isinstance(c, types.CodeType):
                yield from names(c)

    seen, todo = [], list(entries)
    while todo:
        d = todo.pop()
        if d in seen or d in leave_out:
            continue
        seen.append(d)
        g = d.py_func.__globals__
        used = set(names(d.py_func.__code__))
        for n in used:
            obj = g.get(n)
            found = [obj] if isinstance(obj, Dispatcher) else (
                [getattr(obj, m) for m in used if isinstance(getattr(obj, m, None), Dispatcher)]
                if isinstance(obj, types.ModuleType) else [])
            todo += [f for f in found if f not in seen]
    return seen


def compile_needed(entries, leave_out=()) -> bool:
    """Whether any cached function a command runs has no compiled code in numba's cache for
    this machine: its index file (where numba looks, so NUMBA_CACHE_DIR counts) is absent or
    stale (its source changed); functions inlined into their callers have none of their own.
    Unknown (a numba without these internals, which it has no public API for): False. Entries whose dependencies changed are
    dropped first (``jitcache.refresh``, as the entry points would before their first call)."""
    refresh()
    try:
        for d in cached_closure(entries, leave_out):
            cache = getattr(d, "_cache", None)
            if cache is None or type(cache).__name__ == "NullCache" or d.targetoptions.get("inline") == "always":
                continue  # not cached, or compiled into its callers at numba's IR level: no entry of its own
            if not cache._cache_file._load_index():  # {} when absent or stale
                return True
        return False
    except Exception:  # numba internals moved: say nothing rather than something wrong
        return False
