"""Summary blocks: the figures an analysis reports, declared once as dataclasses.

A block's fields are its figures: name, type, unit and meaning (``figure``). Everything else is
derived from them: the block's part of summary.json (``to_json``), a sweep row's columns and
their CSV types (``row_fields``, ``kind``), the tables a run's end shows (``table_fields``,
``unit``). ``from_json`` reads a block back from summary.json's data: known keys only, each
value checked against its field's type, so what is read from a run folder is data, never code,
and a wrong value is named by its key path.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing

import numpy as np

# The kinds of figure (a field's type, None aside): the CSV columns of a sweep are typed by them.
TEXT, COUNT, FLAG, NUMBER, LIST, BLOCK, MAPPING = "text", "count", "flag", "number", "list", "block", "mapping"


def figure(doc: str, unit: str = "", *, row: bool = True, table: bool = False, required: bool = False,
           default=None):
    """A block's field: ``doc`` says what it is, ``unit`` its unit; ``row`` puts it in a sweep's
    rows, ``table`` in the table a run's end shows; ``required``: a summary.json block without
    it is refused (a verdict such as a walker's status must never be taken from a default).
    Figures default to None (not measured)."""
    meta = {"doc": doc, "unit": unit, "row": row, "table": table, "required": required}
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _strip_none(tp):
    """A field's type without its ``| None``."""
    if typing.get_origin(tp) in (types.UnionType, typing.Union):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return args[0] if len(args) == 1 else tp
    return tp


def kind_of(tp) -> str:
    """The kind of a field's type (``float | None`` -> NUMBER, ``list[float]`` -> LIST, ...)."""
    tp = _strip_none(tp)
    origin = typing.get_origin(tp)
    if origin is list:
        return LIST
    if origin is dict:
        return MAPPING
    if tp is bool:
        return FLAG
    if tp is int:
        return COUNT
    if tp is str:
        return TEXT
    if tp is float:
        return NUMBER
    if isinstance(tp, type) and issubclass(tp, Block):
        return BLOCK
    raise TypeError(f"a summary field of type {tp!r} has no kind (bool, int, str, float, list, dict or a Block)")


class Block:
    """Base of every summary block (each a ``@dataclass`` whose fields are made with ``figure``)."""

    @classmethod
    def _types(cls) -> dict:
        return _type_hints(cls)

    @classmethod
    def _metadata(cls, name: str) -> dict:
        return next(f.metadata for f in dataclasses.fields(cls) if f.name == name)

    @classmethod
    def field_kind(cls, name: str) -> str:
        """The kind of field ``name`` (TEXT, COUNT, FLAG, NUMBER, LIST, BLOCK or MAPPING)."""
        return kind_of(cls._types()[name])

    @classmethod
    def row_fields(cls) -> tuple[str, ...]:
        """The fields a sweep row carries, in column order."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.metadata.get("row"))

    @classmethod
    def table_fields(cls) -> tuple[str, ...]:
        """The fields the table at a run's end shows, in order."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.metadata.get("table"))

    @classmethod
    def field_unit(cls, name: str) -> str:
        """The unit of field ``name`` ("" if it has none)."""
        return cls._metadata(name).get("unit", "")

    @classmethod
    def field_doc(cls, name: str) -> str:
        """What field ``name`` is: the meaning its ``figure`` declares."""
        return cls._metadata(name).get("doc", "")

    def to_json(self) -> dict:
        """The block as summary.json holds it (NaN and inf as None)."""
        return {f.name: to_json(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_json(cls, data, where: str = ""):
        """The block from summary.json's data (``where``: its key path, for messages); ValueError
        names the key path of a wrong value or a missing required one. Keys the block does not
        know are left out; other missing ones take their defaults."""
        if not isinstance(data, dict):
            raise ValueError(f"{where or cls.__name__}: expected an object, got {type(data).__name__}")
        tps = cls._types()
        fields = dataclasses.fields(cls)
        kw = {f.name: _read(tps[f.name], data[f.name], _join(where, f.name)) for f in fields if f.name in data}
        missing = [f.name for f in fields if f.metadata.get("required") and f.name not in data]
        if missing:
            raise ValueError(f"{where or cls.__name__}: no {missing[0]!r} (a {cls.__name__} always has it)")
        return cls(**kw)


@functools.cache
def _type_hints(cls) -> dict:
    """A block's resolved field types, once per class (``from_json`` asks for every block it reads)."""
    return typing.get_type_hints(cls)


def _join(where: str, key) -> str:
    """A key path: ``walkers.a.speed``; a key that is not a plain word in brackets (``walkers['a b']``)."""
    k = str(key)
    part = k if k.replace("_", "").replace("~", "").replace("-", "").isalnum() and k.isascii() else f"[{k!r}]"
    return part if not where else (f"{where}{part}" if part.startswith("[") else f"{where}.{part}")


def to_json(v):
    """A block, mapping, list or value as JSON data (NaN and inf as None, numpy as Python)."""
    if isinstance(v, Block):
        return v.to_json()
    if isinstance(v, dict):
        return {str(k): to_json(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [to_json(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v


def _read(tp, v, where: str):
    """A JSON value as a field of type ``tp`` (checked; ints read as floats where floats are due)."""
    inner = _strip_none(tp)
    if v is None:
        if inner is tp:  # not optional
            raise ValueError(f"{where}: null, but it must be a {kind_of(tp)}")
        return None
    kind = kind_of(inner)

    def bad(problem=None):
        shown = repr(v) if isinstance(v, (bool, int, float)) and len(repr(v)) <= 40 else type(v).__name__
        return ValueError(f"{where}: {shown} is {problem or f'not a {kind}'}")

    if kind == FLAG:
        if not isinstance(v, bool):
            raise bad()
        return v
    if kind == COUNT:
        if isinstance(v, bool) or not isinstance(v, int):
            raise bad()
        if v < 0:
            raise bad("negative: a count is at least 0")
        return v
    if kind == NUMBER:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise bad()
        try:
            x = float(v)
        except OverflowError:
            raise bad("too large for a number") from None
        if not math.isfinite(x):  # summary.json writes a missing figure as null, never NaN or inf
            raise bad("not a finite number (a missing figure is null)")
        return x
    if kind == TEXT:
        if not isinstance(v, str):
            raise bad()
        return v
    if kind == LIST:
        if not isinstance(v, list):
            raise bad()
        (item,) = typing.get_args(inner) or (typing.Any,)
        return [x if item is typing.Any else _read(item, x, f"{where}[{i}]") for i, x in enumerate(v)]
    if kind == MAPPING:
        if not isinstance(v, dict):
            raise bad()
        _, value = typing.get_args(inner) or (str, typing.Any)
        return {k: (x if value is typing.Any else _read(value, x, _join(where, k))) for k, x in v.items()}
    if not isinstance(v, dict):
        raise ValueError(f"{where}: {type(v).__name__} is not an object ({inner.__name__})")
    return inner.from_json(v, where)


def cell(v) -> str:
    """A figure as a table cell: 4 significant digits, "–" where it is missing."""
    if isinstance(v, float):
        return "–" if not math.isfinite(v) else f"{v:.4g}"
    return "–" if v is None else str(v)


def markdown_table(label: str, blocks: dict, cls: type[Block]) -> list[str]:
    """The blocks of one class (by name) as a Markdown table of its ``table_fields``, each
    header with its unit."""
    keys = cls.table_fields()
    head = [f"{k} ({cls.field_unit(k)})" if cls.field_unit(k) else k for k in keys]
    lines = [f"| {label} | " + " | ".join(head) + " |", "|" + "---|" * (len(keys) + 1)]
    return lines + [f"| {name} | " + " | ".join(cell(getattr(b, k)) for k in keys) + " |" for name, b in blocks.items()]
