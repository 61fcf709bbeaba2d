"""``Snapshot``: what a system's run goes on from, as plain data — named arrays and JSON-able
values, nothing that can execute code when read back (no pickle) — so that a run stopped, saved
and restored into a freshly built system goes on with the same numbers, bit for bit.

Systems make and take them (``Walker.snapshot`` / ``restore``, ``CoupledSystem``, ``FloorSystem``);
``to_bytes`` / ``from_bytes`` keep several in one ``.npz`` file (read with ``allow_pickle=False``).
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Snapshot:
    """``arrays``: name -> array (numbers only); ``meta``: JSON-able values (numbers, strings,
    lists, dicts with string keys, None)."""

    arrays: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)

    def part(self, prefix: str, meta_key: str | None = None, index: int | None = None) -> "Snapshot":
        """The snapshot of a part kept under ``prefix`` (its arrays' names start with it) and, in
        meta, under ``meta[meta_key][index]``."""
        arrays = {k[len(prefix):]: v for k, v in self.arrays.items() if k.startswith(prefix)}
        meta = self.meta if meta_key is None else self.meta[meta_key][index]
        if not isinstance(meta, dict):
            raise ValueError(f"snapshot part {prefix!r}: its values must be a mapping, got {type(meta).__name__}")
        return Snapshot(arrays, meta)

    @staticmethod
    def of_parts(parts: dict, arrays: dict | None = None, meta: dict | None = None) -> "Snapshot":
        """One snapshot of parts (prefix -> Snapshot; their arrays kept under prefix + name),
        with arrays and meta of its own."""
        joined = dict(arrays or {})
        for prefix, p in parts.items():
            joined.update({prefix + k: v for k, v in p.arrays.items()})
        return Snapshot(joined, dict(meta or {}))

    def check_fits(self, template: "Snapshot", what: str = "snapshot") -> None:
        """ValueError naming the first array that is missing, extra, or of another shape or kind
        than in ``template`` (a snapshot of the system it is to be restored into)."""
        for name in sorted(set(self.arrays) | set(template.arrays)):
            if name not in self.arrays:
                raise ValueError(f"{what}: array {name!r} is missing")
            if name not in template.arrays:
                raise ValueError(f"{what}: array {name!r} is not one of this system's")
            a, b = np.asarray(self.arrays[name]), template.arrays[name]
            if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
                raise ValueError(f"{what}: array {name!r} is {a.dtype.kind}{list(a.shape)}, "
                                 f"this system's is {b.dtype.kind}{list(b.shape)}")

    # --- in a file -------------------------------------------------------------------------
    @staticmethod
    def to_bytes(snapshots: list["Snapshot"], extra: dict | None = None) -> bytes:
        """Snapshots (and JSON-able ``extra`` values, kept beside them) as the bytes of one .npz file."""
        arrays, meta = {}, {**(extra or {}), "snaps": []}
        for j, s in enumerate(snapshots):
            arrays.update({f"s{j}_{k}": np.asarray(v) for k, v in s.arrays.items()})
            meta["snaps"].append({"meta": s.meta, "arrays": sorted(s.arrays)})
        buf = io.BytesIO()
        np.savez(buf, meta=np.array(json.dumps(meta, allow_nan=True)), **arrays)
        return buf.getvalue()

    @staticmethod
    def from_file(path) -> tuple[list["Snapshot"], dict]:
        """(snapshots, extra) of a file written from ``to_bytes``. Never unpickles (an object
        array is refused: ValueError); a malformed file raises ValueError, KeyError or TypeError."""
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            snaps = [Snapshot({k: z[f"s{j}_{k}"] for k in s["arrays"]}, s["meta"]) for j, s in enumerate(meta.pop("snaps"))]
        if not all(isinstance(s.meta, dict) for s in snaps):
            raise ValueError("malformed snapshot file")
        return snaps, meta
