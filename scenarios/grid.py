"""A sweep's grid: the points, the fields each point sets (dot paths into the base
scenario), the scenario at a point, and what a continuation along a path changes."""

from __future__ import annotations

import itertools
import math

from entrain.walkers.terrain import TERRAINS

from .spec import MAX_GRID_POINTS, Scenario, Sweep, key_of


def with_path(data, path: str, value):
    """A copy of scenario data with the dot path (ints index lists) set; only the containers
    along the path are copied. KeyError names the part of the path that does not exist."""
    parts = path.split(".")

    def put(node, i):
        p = parts[i]
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise KeyError(f"{'.'.join(parts[:i + 1])}: no item {p} (the list has {len(node)})")
            out = list(node)
            out[int(p)] = value if last else put(node[int(p)], i + 1)
            return out
        if isinstance(node, dict):
            if not last and (p not in node or node[p] is None):
                raise KeyError(f"{'.'.join(parts[:i + 1])}: no such section")
            out = dict(node)
            out[p] = value if last else put(node[p], i + 1)
            return out
        raise KeyError(f"{'.'.join(parts[:i])} is a value, not a section")

    return put(data, 0)


def completed(base: dict) -> dict:
    """The base scenario with every default filled in, so that a path may name any field
    (e.g. integration.locate_events)."""
    return Scenario.model_validate(base).model_dump(mode="json")


def point_data(base_data: dict, assignment: dict) -> dict:
    """``base_data`` with each path of ``assignment`` set to its value (``with_path``), not validated."""
    data = base_data
    for path, value in assignment.items():
        data = with_path(data, path, value)
    return data


def point_scenario(base: dict, assignment: dict) -> Scenario:
    """The base scenario with the sweep's values set (validated)."""
    return Scenario.model_validate(point_data(completed(base), assignment))


def points(sw: Sweep) -> list[tuple]:
    """The grid: the product of the axes' values, the last axis fastest."""
    return list(itertools.product(*[v.grid() for v in sw.vary]))


def assignment(sw: Sweep, point: tuple, strides: dict | None = None) -> dict:
    """Every field the point sets (``strides``: axis -> reference stride, see Vary.assignment)."""
    out = {}
    for i, (v, value) in enumerate(zip(sw.vary, point)):
        out.update(v.assignment(value, (strides or {}).get(i)))
    return out


def continued_parameter(path: str, base: Scenario | None = None):
    """What a continuation along ``path`` changes: (walker index, parameter name) for
    walkers.N.u0 and walkers.N.params.NAME, (None, terrain field) for terrain.KEY; None for
    any other path (a continuation cannot vary it). With ``base``, a terrain key must be a
    field of the base's terrain that a continuation may change (``Terrain.continued_fields``)."""
    parts = path.split(".")
    if parts[0] == "walkers" and len(parts) == 3 and parts[2] == "u0" and parts[1].isdigit():
        return int(parts[1]), "u0"
    if parts[0] == "walkers" and len(parts) == 4 and parts[2] == "params" and parts[1].isdigit():
        return int(parts[1]), parts[3]
    if parts[0] == "terrain" and len(parts) == 2:
        types = [TERRAINS[base.terrain.type]] if base is not None else list(TERRAINS.values())
        for cls in types:
            for name in cls.continued_fields():
                if key_of(cls, name) == parts[1]:
                    return None, name
    return None


def continuation_values(sw: Sweep) -> list[tuple[float, str]]:
    """(value, "up"/"down") in the order a continuation holds them: up the grid, then back down
    to ``down_to`` in the grid's step."""
    v = sw.vary[0]
    up = v.grid()
    step = abs(up[1] - up[0]) if len(up) > 1 else abs(v.step or 0.1)
    down = []
    if sw.continuation.down_to is not None and step > 0:
        n = (up[-1] - sw.continuation.down_to) / step + 1e-9
        if not n <= MAX_GRID_POINTS:
            raise ValueError(f"coming down from {up[-1]} to {sw.continuation.down_to} in steps of {step:g} is "
                             f"{n:.3g} values; the limit is {MAX_GRID_POINTS} (MAX_GRID_POINTS)")
        n = int(math.floor(n))
        down = [round(up[-1] - k * step, 12) for k in range(1, n + 1)]
    return [(x, "up") for x in up] + [(x, "down") for x in down]
