"""Scenario files: pydantic models of the YAML format, and loading with errors that name the
file, the key path and the line.

Every field is documented in ``scenarios/README.md``; ``entrain schema`` writes the JSON
schema for editors.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from entrain.walkers import ParameterError, WalkerParams
from entrain.walkers import floor as floor_classes
from entrain.walkers.inputs import PUSH_TARGETS
from entrain.walkers.walker import MAX_STABLE_DT


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


# --- terrain ------------------------------------------------------------------------------
class FlatTerrain(Strict):
    type: Literal["flat"]


class SlopeTerrain(Strict):
    type: Literal["slope"]
    grade: float = Field(description="rise over run; 0.05 = 5% uphill, negative downhill")
    start: float | None = Field(None, description="x (m) where the slope begins; none: everywhere")

    @field_validator("grade")
    @classmethod
    def _grade(cls, v):
        if abs(v) > 1.0:
            raise ValueError("grade must be within [-1, 1] (100%)")
        return v


class SinusoidTerrain(Strict):
    type: Literal["sinusoid"]
    amplitude: float = Field(ge=0, description="m")
    wavelength: float = Field(gt=0, description="m")
    start: float | None = Field(None, description="x (m) where the waves begin")


class ProfileTerrain(Strict):
    type: Literal["profile"]
    points: list[tuple[float, float]] = Field(min_length=2, description="[[x, y], ...], x increasing")

    @field_validator("points")
    @classmethod
    def _increasing(cls, v):
        if any(b[0] <= a[0] for a, b in zip(v, v[1:])):
            raise ValueError("x values of the points must be strictly increasing")
        return v


class BumpsTerrain(Strict):
    type: Literal["bumps"]
    height: float = Field(ge=0, description="largest bump height (m)")
    width: float = Field(gt=0, description="bump width (m)")
    seed: int | None = Field(None, description="default: the scenario's seed")
    start: float = Field(1.0, description="x (m) where the bumps begin")
    length: float = Field(400.0, gt=0, description="m of bumpy floor")


TerrainSpec = Annotated[Union[FlatTerrain, SlopeTerrain, SinusoidTerrain, ProfileTerrain, BumpsTerrain],
                        Field(discriminator="type")]


# --- moving floor (walkers.floor validates the values; defaults live there) ----------------------
class _FloorPart(Strict):
    def given(self) -> dict:
        """The keys given in the file (the rest take the domain class's defaults)."""
        return {k: v for k, v in self.model_dump(exclude={"type"}).items() if v is not None}


class SineMotionSpec(_FloorPart):
    type: Literal["sine"]
    amplitude: float = Field(description="m")
    frequency: float = Field(description="Hz")
    phase: float | None = Field(None, description="rad (default 0)")
    onset: float | None = Field(None, description="s at which the motion starts (default 0)")
    fade: float | None = Field(None, description="s over which the amplitude fades in (default 0)")

    def build(self):
        return floor_classes.SineMotion(**self.given())


class TableMotionSpec(_FloorPart):
    type: Literal["table"]
    times: list[float] = Field(description="s, strictly increasing")
    heights: list[float] = Field(description="m, one per time")
    periodic: bool | None = Field(None, description="repeat the table (default false)")
    onset: float | None = Field(None, description="s (default 0)")
    fade: float | None = Field(None, description="s (default 0)")

    def build(self):
        g = self.given()
        g["times"], g["heights"] = tuple(g["times"]), tuple(g["heights"])
        return floor_classes.TableMotion(**g)


class PlatformSpec(_FloorPart):
    type: Literal["platform"]
    motion: Annotated[Union[SineMotionSpec, TableMotionSpec], Field(discriminator="type")]
    start: float | None = Field(None, description="x (m) where the moving stretch begins; none: the whole floor moves")
    length: float | None = Field(None, description="m of moving floor (with start)")
    ramp: float | None = Field(None, description="m of smooth ramp inside each edge (default 0.2)")

    def build(self):
        g = self.given()
        g["motion"] = self.motion.build()
        return floor_classes.Platform(**g)

    @model_validator(mode="after")
    def _valid(self):
        try:
            self.build()
        except ValueError as e:
            raise ValueError(str(e)) from None
        return self


class BridgeSpec(_FloorPart):
    type: Literal["bridge"]
    start: float = Field(description="x (m) of the span's first support")
    length: float = Field(description="span (m)")
    mass: float = Field(description="modal mass of the first mode (kg)")
    frequency: float = Field(description="first vertical mode (Hz)")
    damping_ratio: float | None = Field(None, description="of each mode (default 0.005)")
    modes: int | None = Field(None, description="simply supported modes (default 1)")
    shape_kind: Literal[floor_classes.BRIDGE_SHAPES] | None = Field(  # type: ignore[valid-type]
        None, description="simply_supported (default) or rigid (a deck on springs)")
    ramp: float | None = Field(None, description="m, ends of a rigid deck (default 0.2)")
    displacement: float | None = Field(None, description="initial first-mode displacement (m, up)")
    velocity: float | None = Field(None, description="initial first-mode velocity (m/s)")

    def build(self):
        return floor_classes.Bridge(**self.given())

    @model_validator(mode="after")
    def _valid(self):
        try:
            self.build()
        except ValueError as e:
            raise ValueError(str(e)) from None
        return self


FloorSpec = Annotated[Union[PlatformSpec, BridgeSpec], Field(discriminator="type")]


# --- walkers and inputs -----------------------------------------------------------------------
class StartSpec(Strict):
    x: float = Field(0.0, description="hip x at the start (m)")
    lead: Literal["right", "left"] = "right"
    spread: float = Field(0.3, ge=0.0, lt=1.5, description="thigh angle from vertical (rad)")


class WalkerSpec(Strict):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_\-]+$")
    u0: float = Field(5.5, description="tonic input of every neuron")
    params: dict[str, float | str] = Field(default_factory=dict,
                                           description="overrides of MODEL.md parameters by name")
    start: StartSpec = Field(default_factory=StartSpec)

    @model_validator(mode="after")
    def _params(self):
        try:
            WalkerParams(u0=self.u0).with_overrides(self.params)
        except ParameterError as e:
            raise ValueError(str(e)) from None
        return self

    def walker_params(self) -> WalkerParams:
        return WalkerParams(u0=self.u0).with_overrides(self.params)


class Perturbation(Strict):
    walker: str
    body: Literal[PUSH_TARGETS]  # type: ignore[valid-type]
    force: tuple[float, float] = Field(description="[fx, fy] in N")
    start: float = Field(ge=0, description="s")
    duration: float = Field(gt=0, description="s")


class ScheduleItem(Strict):
    walker: str
    time: float = Field(ge=0, description="s")
    set: dict[str, float] = Field(min_length=1, description="parameter name -> value")
    ramp: float = Field(0.0, ge=0, description="s over which the values move linearly")

    @field_validator("set")
    @classmethod
    def _names(cls, v):
        known = set(WalkerParams.names())
        bad = [k for k in v if k not in known]
        if bad:
            raise ValueError(f"unknown parameter {bad[0]!r}")
        return v


class Output(Strict):
    rerun: bool = Field(True, description="write <name>.rrd")
    log_rate: float = Field(100.0, gt=0, le=4000, description="Hz at which states are logged")
    figures: bool = Field(True, description="write PNG figures")


class Analysis(Strict):
    start: float | None = Field(None, ge=0, description="gait figures from this time (default: half the run)")
    end: float | None = Field(None, gt=0, description="gait figures up to this time (default: the end)")
    dynamics: bool = Field(False, description="classify each walker's final gait: period-k, quasi-periodic or "
                                              "chaotic, with Floquet multipliers and Lyapunov exponent (one to two "
                                              "minutes a walker; each continued alone, without coupling)")


class PulseSpec(Strict):
    amplitude: float = Field(1.5, description="peak input added to the target hip neurons (units of u)")
    latency: float = Field(0.2, ge=0, description="s after the partner's touchdown")
    duration: float = Field(0.05, gt=0, description="s")
    shape: Literal["rect", "hann"] = "rect"
    locking: Literal["in_phase", "anti_phase"] = "in_phase"


class TonicSpec(Strict):
    kx: float = Field(6.0, description="u0 change per metre the partner is ahead (1/m)")
    kv: float = Field(0.0, description="u0 change per m/s the partner is faster (s/m)")
    speed_tau: float = Field(1.0, gt=0, description="low-pass time constant of the speed estimate (s)")
    ramp: float = Field(5.0, ge=0, description="gain ramp-in after switch-on (s)")
    u0_min: float = 4.5
    u0_max: float = 7.5
    target: Literal["hip", "all"] = "hip"

    @model_validator(mode="after")
    def _range(self):
        if self.u0_min > self.u0_max:
            raise ValueError("u0_min must be <= u0_max")
        return self


class EdgeSpec(Strict):
    listener: str
    source: str
    pulse_gain: float = 1.0
    tonic_gain: float = 1.0
    offset: float = Field(0.0, description="desired lead of the source (m)")


class CouplingSpec(Strict):
    start: float = Field(3.0, ge=0, description="s at which the coupling is switched on (after the start transient)")
    pulse: PulseSpec | None = Field(default_factory=PulseSpec, description="null: no contact pulse")
    tonic: TonicSpec | None = Field(default_factory=TonicSpec, description="null: no tonic adjustment")
    topology: Literal["mutual", "leader_follower", "chain", "chain_one_way"] = "mutual"
    leader: str | None = Field(None, description="for leader_follower")
    edges: list[EdgeSpec] | None = Field(None, description="explicit graph; replaces topology")

    @model_validator(mode="after")
    def _leader(self):
        if self.topology == "leader_follower" and self.leader is None and self.edges is None:
            raise ValueError("topology leader_follower needs a leader")
        return self


class Integration(Strict):
    method: Literal["rk4", "gill"] = "rk4"
    locate_events: bool = Field(False, description="split steps at contact changes (exact event times)")
    fall_height: float = Field(0.6, description="hip height above the floor (m) below which a walker has fallen")


class Scenario(Strict):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_\-]+$", description="used for output file names")
    kind: Literal["simulation", "sweep"] = "simulation"
    description: str = ""
    duration: float = Field(gt=0, description="simulated seconds")
    dt: float = Field(2.5e-4, gt=0, description="RK step (s)")
    seed: int = Field(0, description="for anything random (bumpy terrain, randomized starts)")
    terrain: TerrainSpec = Field(default_factory=lambda: FlatTerrain(type="flat"))
    floor: FloorSpec | None = Field(None, description="a moving floor over the terrain: an oscillating platform or a "
                                                      "lively bridge (docs/moving_floor.md)")
    walkers: list[WalkerSpec] = Field(min_length=1)
    coupling: CouplingSpec | None = None
    perturbations: list[Perturbation] = Field(default_factory=list)
    schedule: list[ScheduleItem] = Field(default_factory=list)
    integration: Integration = Field(default_factory=Integration)
    analysis: Analysis = Field(default_factory=Analysis)
    output: Output = Field(default_factory=Output)

    @field_validator("dt")
    @classmethod
    def _dt(cls, v):
        if v > MAX_STABLE_DT:
            raise ValueError(f"dt = {v} s is too coarse to be stable (at most {MAX_STABLE_DT} s; 2.5e-4 recommended)")
        return v

    @model_validator(mode="after")
    def _cross_references(self):
        names = [w.name for w in self.walkers]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"walker names must be unique; repeated: {sorted(dup)}")
        if self.floor is not None and (self.integration.locate_events or self.integration.method != "rk4"):
            raise ValueError("a moving floor needs integration.method rk4 and locate_events false "
                             "(contact changes are taken at step ends)")
        if self.floor is not None and self.analysis.dynamics:
            raise ValueError("analysis.dynamics continues each walker alone on the static terrain: "
                             "not available with a moving floor")
        return self


class ScenarioError(Exception):
    """A scenario file is invalid; ``problems`` is a list of 'FILE:LINE: key.path: message'."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("\n".join(problems))


def _line_index(node, path=(), out=None):
    """Map each key path (tuple of str/int) of a composed YAML node tree to its 1-based line."""
    out = {} if out is None else out
    out[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            key = k.value
            out[path + (key,)] = k.start_mark.line + 1
            _line_index(v, path + (key,), out)
            out[path + (key,)] = k.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _line_index(v, path + (i,), out)
    return out


def _line_for(lines: dict, loc: tuple) -> int:
    loc = tuple(loc)
    while loc and loc not in lines:
        loc = loc[:-1]
    return lines.get(loc, 1)


def _fmt_loc(loc) -> str:
    parts = []
    for p in loc:
        if isinstance(p, int):
            parts.append(f"[{p}]")
        else:
            parts.append(("." if parts else "") + str(p))
    return "".join(parts) or "(top level)"


def _cross_checks(data: dict) -> list[tuple[tuple, str]]:
    """Checks across sections that pydantic's per-field validation cannot see."""
    problems = []
    names = {w.get("name") for w in data.get("walkers") or [] if isinstance(w, dict)}
    known = ", ".join(sorted(map(str, names)))
    for section in ("perturbations", "schedule"):
        for i, item in enumerate(data.get(section) or []):
            if isinstance(item, dict) and "walker" in item and item["walker"] not in names:
                problems.append(((section, i, "walker"), f"no walker named {item['walker']!r} (walkers: {known})"))
    coupling = data.get("coupling")
    if isinstance(coupling, dict):
        if coupling.get("leader") is not None and coupling["leader"] not in names:
            problems.append((("coupling", "leader"), f"no walker named {coupling['leader']!r} (walkers: {known})"))
        for i, e in enumerate(coupling.get("edges") or []):
            for key in ("listener", "source"):
                if isinstance(e, dict) and key in e and e[key] not in names:
                    problems.append((("coupling", "edges", i, key), f"no walker named {e[key]!r} (walkers: {known})"))
    return problems


def parse_scenario(text: str, filename: str = "<string>", model=None) -> Scenario:
    """Validate scenario text; raise ScenarioError listing every problem with its line."""
    try:
        node = yaml.compose(text)
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = mark.line + 1 if mark else 1
        msg = getattr(e, "problem", None) or str(e)
        raise ScenarioError([f"{filename}:{line}: (yaml): malformed YAML: {msg}"]) from None
    if not isinstance(data, dict):
        raise ScenarioError([f"{filename}:1: (top level): a scenario must be a mapping of keys, got {type(data).__name__}"])
    lines = _line_index(node) if node is not None else {}
    problems = []
    if model is None:
        from .sweep import Sweep  # sweeps are scenarios of their own kind

        model = Sweep if data.get("kind") == "sweep" else Scenario
    try:
        scn = model.model_validate(data)
    except ValidationError as e:
        scn = None
        for err in e.errors():
            loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p in _UNION_TAGS))
            msg = err["msg"].removeprefix("Value error, ")
            if err["type"] == "extra_forbidden":
                msg = "unknown key"
            problems.append(f"{filename}:{_line_for(lines, loc)}: {_fmt_loc(loc)}: {msg}")
    extra = _cross_checks(data)
    if isinstance(data.get("base"), dict) and data.get("kind") == "sweep":
        extra += [(("base",) + loc, msg) for loc, msg in _cross_checks(data["base"])]
    if scn is not None and getattr(scn, "kind", None) == "sweep" and not extra:
        from .sweep import sweep_problems

        extra += sweep_problems(scn)
    for loc, msg in extra:
        problems.append(f"{filename}:{_line_for(lines, loc)}: {_fmt_loc(loc)}: {msg}")
    if problems:
        raise ScenarioError(problems)
    return scn


_UNION_TAGS = {"flat", "slope", "sinusoid", "profile", "bumps", "platform", "bridge", "sine", "table"}


def load_scenario(path: str | Path) -> Scenario:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ScenarioError([f"{path}:0: (file): cannot read: {e.strerror}"]) from None
    return parse_scenario(text, str(path))
