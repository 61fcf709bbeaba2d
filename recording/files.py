"""Writing outputs so that a crash leaves no half-written file: write to a temporary file in the
same folder, then rename it onto the final name.

Temporary files are created exclusively (``O_CREAT | O_EXCL``, random names from
``tempfile``), so an existing file or a symlink planted under a predictable name is never
written through; the final rename replaces a name (a symlink there is replaced, not followed).
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path


def _exclusive_temporary(path: Path, suffix: str = "") -> tuple[int, Path]:
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".tmp{suffix}", dir=path.parent)
    return fd, Path(name)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path = Path(path)
    fd, tmp = _exclusive_temporary(path)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_json(path: Path, obj) -> None:
    atomic_write_bytes(path, (json.dumps(obj, indent=2, allow_nan=False) + "\n").encode())


def atomic_write_csv(path: Path, header: list[str], rows) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    atomic_write_bytes(path, buf.getvalue().encode())


@contextmanager
def atomic_path(path: Path):
    """A fresh temporary path beside ``path`` for writers that need a name (Rerun, matplotlib):
    created exclusively, renamed onto ``path`` when the block ends without error, removed
    otherwise."""
    path = Path(path)
    fd, tmp = _exclusive_temporary(path, path.suffix)
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def temporary_path(path: Path) -> Path:
    """A temporary sibling name, created exclusively (empty) so that no one else holds it;
    the caller renames it onto ``path`` (prefer ``atomic_path``, which also cleans up)."""
    fd, tmp = _exclusive_temporary(Path(path), Path(path).suffix)
    os.close(fd)
    return tmp


def move_aside(path: Path, tag: str = "old") -> Path:
    """Rename a folder or file to the first free ``<name>.<tag>-N`` beside it (never deletes);
    returns the new name."""
    path = Path(path)
    for n in range(1, 10_000):
        target = path.with_name(f"{path.name}.{tag}-{n}")
        if not os.path.lexists(target):
            os.rename(path, target)
            return target
    raise OSError(f"no free name to move {path} aside")
