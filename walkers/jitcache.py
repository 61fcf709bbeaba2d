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
        tmp = stamp.with_name(f"{stamp.name}.{os.getpid()}.tmp")
        tmp.write_text(digest)
        os.replace(tmp, stamp)
    except OSError:  # a read-only install: numba then caches elsewhere or not at all
        pass
