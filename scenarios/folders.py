"""Output folders that say what produced them.

Every run or sweep folder holds a manifest (``run.json`` / ``sweep.json``) with the digest of
what produced it: the resolved scenario or sweep (every default filled in) and the code's
version. A folder is reused only by the same digest; anything else is refused with a
message naming the folder and the way out (``--fresh``, which moves the old folder aside to
``<name>.old-N``; nothing is deleted).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import entrain
from entrain.recording.files import atomic_write_json, move_aside

MANIFESTS = ("run.json", "sweep.json")


class FolderInUse(Exception):
    """The output folder holds results of something else; the message says what to do."""


def code_version() -> str:
    return entrain.__version__


def digest(obj) -> str:
    """sha256 of the canonical JSON of ``obj`` and the code's version."""
    text = json.dumps({"entrain": code_version(), "what": obj}, sort_keys=True, separators=(",", ":"),
                      allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def read_manifest(folder: Path) -> dict | None:
    """The folder's manifest, or None when it has none (or one that is not a JSON object)."""
    for name in MANIFESTS:
        p = Path(folder) / name
        if p.is_file() and not p.is_symlink():
            try:
                data = json.loads(p.read_text())
            except (OSError, ValueError):
                return {"kind": "unreadable", "digest": None}
            return data if isinstance(data, dict) else {"kind": "unreadable", "digest": None}
    return None


def claim(folder: Path, kind: str, what_digest: str, fresh: bool = False) -> str:
    """Make ``folder`` usable for a ``kind`` ("run"/"sweep") with this digest: "new" (absent or
    empty), "same" (holds the same thing: resume or replace) or "moved" (``fresh``: the old
    folder was moved aside). Raises FolderInUse for a folder of anything else."""
    folder = Path(folder)
    if os.path.islink(folder):
        raise FolderInUse(f"{folder} is a symbolic link; give an output folder that is a real folder (--out)")
    if folder.exists() and not folder.is_dir():
        raise FolderInUse(f"{folder} exists and is not a folder; choose another --out")
    if not folder.exists() or not any(folder.iterdir()):
        return "new"
    m = read_manifest(folder)
    if m is not None and m.get("kind") == kind and m.get("digest") == what_digest and not fresh:
        return "same"
    if fresh:
        aside = move_aside(folder)
        return f"moved to {aside}"
    what = ("results of an unknown run (no manifest)" if m is None else
            f"results of a different {m.get('kind')} ({m.get('name', '?')}, digest {str(m.get('digest'))[:12]})")
    raise FolderInUse(f"{folder} holds {what}; this {kind} (digest {what_digest[:12]}) will not mix with them: "
                      f"rerun with --fresh to move the old folder aside to {folder.name}.old-N, or choose "
                      "another --out")


def write_manifest(folder: Path, kind: str, name: str, what_digest: str, status: str, **extra) -> None:
    atomic_write_json(Path(folder) / f"{kind}.json",
                      {"kind": kind, "name": name, "digest": what_digest, "entrain": code_version(),
                       "status": status, **extra})
