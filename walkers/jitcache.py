"""Numba's on-disk cache tracks only each function's own source file: a cached function that
calls jitted code from another file keeps the old machine code when that file changes (a
developer would silently run the old physics). ``drop_stale`` is called by each module with
cached functions, before any of them compiles: it deletes the module's cache entries when
the source of a file it calls into has changed since they were written."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def drop_stale(module_file: str, *dependencies: str) -> None:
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
