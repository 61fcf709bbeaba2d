"""Property tests: scenarios and sweeps generated from the JSON schema (``entrain schema``),
then mutated (a hostile value anywhere, a key removed or added); validation either accepts
them or rejects them with ``FILE:LINE: key.path: message`` lines — never another exception;
accepted generated scenarios run to a summary."""

import math
import re
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from entrain.scenarios.load import ScenarioError, parse_scenario
from entrain.scenarios.run import run_scenario
from entrain.scenarios.spec import Scenario

SCHEMA = Scenario.model_json_schema()
DEFS = SCHEMA["$defs"]
LINE = re.compile(r"^f\.yaml:\d+: .+?: .+$")
HOSTILE = [math.nan, math.inf, -math.inf, True, False, None, "x", "5.5", [], {}, [1, 2], 1e308, -1e308, 5e-324,
           10**30, -1, 0, "\x07\n", "a" * 300]


def _number(s):
    lo = s.get("minimum", s.get("exclusiveMinimum"))
    hi = s.get("maximum", s.get("exclusiveMaximum"))
    lo = -1e3 if lo is None else lo
    hi = min(1e3, hi) if hi is not None else 1e3
    hi = max(hi, lo)
    strat = st.floats(lo, hi, exclude_min="exclusiveMinimum" in s, exclude_max="exclusiveMaximum" in s,
                      allow_nan=False, allow_infinity=False)
    return st.one_of(st.just(s["default"]), strat) if "default" in s and s["default"] is not None else strat


def from_schema(s, depth=0):
    """A Hypothesis strategy for the values a JSON schema (pydantic's) describes."""
    if "$ref" in s:
        return from_schema(DEFS[s["$ref"].rsplit("/", 1)[-1]], depth + 1)
    for key in ("anyOf", "oneOf"):
        if key in s:  # bounds beside the alternatives apply to the numbers among them
            bounds = {k: v for k, v in s.items() if k in ("minimum", "maximum", "exclusiveMinimum",
                                                           "exclusiveMaximum", "default")}
            return st.one_of([from_schema({**bounds, **x}, depth + 1) for x in s[key]])
    if "const" in s:
        return st.just(s["const"])
    if "enum" in s:
        return st.sampled_from(s["enum"])
    t = s.get("type")
    if t == "number":
        return _number(s)
    if t == "integer":
        return st.integers(int(s.get("minimum", 0)), int(min(s.get("maximum", 10), 10)))
    if t == "boolean":
        return st.booleans()
    if t == "null":
        return st.none()
    if t == "string":
        if "pattern" in s:
            return st.from_regex(s["pattern"], fullmatch=True).filter(lambda x: 0 < len(x) <= 20)
        return st.text(max_size=5)
    if t == "array":
        if "prefixItems" in s:
            return st.tuples(*[from_schema(x, depth + 1) for x in s["prefixItems"]]).map(list)
        items = from_schema(s.get("items", {}), depth + 1)
        lo = s.get("minItems", 0)
        return st.lists(items, min_size=lo, max_size=max(lo, min(s.get("maxItems", 3), 3 if depth < 3 else lo)))
    if t == "object":
        props = s.get("properties", {})
        required = {k: from_schema(v, depth + 1) for k, v in props.items() if k in s.get("required", [])}
        optional = {k: from_schema(v, depth + 1) for k, v in props.items() if k not in required}
        return st.fixed_dictionaries(required, optional=optional)
    return st.just(None)


def _coherent(d):
    """Walker names unique and every reference to a walker naming one (most generated files
    then pass the checks across sections and reach the interesting ones)."""
    d = dict(d)
    names = [f"w{i}" for i in range(len(d.get("walkers", [])))] or ["w0"]
    d["walkers"] = [{**w, "name": n} for w, n in zip(d.get("walkers", []), names)]
    for section in ("perturbations", "schedule"):
        d[section] = [{**x, "walker": names[i % len(names)]} for i, x in enumerate(d.get(section) or [])]
    c = d.get("coupling")
    if isinstance(c, dict):
        c = {**c, "leader": names[0] if c.get("leader") is not None else None}
        if c.get("edges"):
            c["edges"] = [{**e, "listener": names[i % len(names)], "source": names[(i + 1) % len(names)]}
                          for i, e in enumerate(c["edges"])]
        d["coupling"] = c
    return d


SCENARIOS = from_schema(SCHEMA).map(_coherent)


def _paths(node, path=()):
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, path + (i,))


def _replace(node, path, value):
    if not path:
        return value
    node = list(node) if isinstance(node, list) else dict(node)
    node[path[0]] = _replace(node[path[0]], path[1:], value)
    return node


@st.composite
def mutated(draw, base=SCENARIOS):
    data = draw(base)
    paths = list(_paths(data))
    path = draw(st.sampled_from(paths))
    how = draw(st.sampled_from(["value", "value", "drop", "add"]))
    if how == "value" or not path:
        return _replace(data, path, draw(st.sampled_from(HOSTILE)))
    parent = path[:-1]
    node = data
    for p in parent:
        node = node[p]
    if how == "drop" and isinstance(node, dict):
        return _replace(data, parent, {k: v for k, v in node.items() if k != path[-1]})
    if isinstance(node, dict):
        return _replace(data, parent, {**node, "surprise\x1b": draw(st.sampled_from(HOSTILE))})
    return data


def _assert_contract(data):
    text = yaml.safe_dump(data, allow_unicode=False)
    try:
        return parse_scenario(text, "f.yaml")
    except ScenarioError as e:
        assert e.problems and all(LINE.match(p) and p.isprintable() for p in e.problems), e.problems
        return None


SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@settings(max_examples=300, **SETTINGS)
@given(SCENARIOS)
def test_generated_scenarios_meet_the_contract(data):
    _assert_contract(data)


@settings(max_examples=400, **SETTINGS)
@given(mutated())
def test_mutated_scenarios_meet_the_contract(data):
    _assert_contract(data)


@st.composite
def sweeps(draw):
    base = draw(SCENARIOS)
    leaves = [p for p in _paths(base) if p and isinstance(_get(base, p), (int, float))
              and not isinstance(_get(base, p), bool)]
    if not leaves:
        leaves = [("duration",)]
    axes = []
    for _ in range(draw(st.integers(1, 2))):
        leaf = draw(st.sampled_from(leaves))
        path = ".".join(map(str, leaf))
        v = _get(base, leaf)
        near = st.sampled_from([v, v * 1.01, v * 0.99 if v else 0.01])  # mostly values the field accepts
        values = draw(st.lists(st.one_of(near, near, st.floats(-10, 10, allow_nan=False), st.sampled_from(HOSTILE[:4])),
                               min_size=0, max_size=4))
        axis = {"path": path, "values": values} if draw(st.booleans()) else \
            {"path": path, "from": draw(st.floats(-10, 10)), "to": draw(st.floats(-10, 10)),
             "step": draw(st.sampled_from([0.5, -0.5, 0.0, 1e-12, math.nan]))}
        axes.append(axis)
    sweep = {"name": "s", "kind": "sweep", "base": base, "vary": axes,
             "mode": draw(st.sampled_from(["independent", "continuation"]))}
    if draw(st.booleans()):
        path = draw(st.sampled_from(list(_paths(sweep))))
        sweep = _replace(sweep, path, draw(st.sampled_from(HOSTILE)))
    return sweep


def _get(node, path):
    for p in path:
        node = node[p]
    return node


@settings(max_examples=300, **SETTINGS)
@given(sweeps())
def test_generated_and_mutated_sweeps_meet_the_contract(data):
    _assert_contract(data)


@settings(max_examples=40, **SETTINGS)
@given(SCENARIOS)
def test_accepted_generated_scenarios_run_to_a_summary(data):
    scn = _assert_contract({**data, "duration": 0.05, "output": {"rerun": False, "figures": False},
                            "analysis": {"dynamics": False}})  # classification: minutes a walker
    assume(scn is not None)
    with tempfile.TemporaryDirectory() as d:
        summary = run_scenario(scn, Path(d) / "out", log=lambda m: None)
    assert set(summary.walkers) == {w.name for w in scn.walkers}
    assert all(s.status in ("ok", "fell", "diverged") for s in summary.walkers.values())
