"""Build the domain objects of a validated scenario: terrain, walkers (with their pushes and
schedules), the coupling, and from them the system that runs it (``build_system``: the one
scenario -> system factory of runs, sweeps, executors and continuation). Field values reach the
domain classes by name (``spec.domain_kwargs``), so a renamed or added field needs no change here."""

from __future__ import annotations

from entrain.coupling import CoupledSystem, Coupling, Edge, chain, leader_follower, mutual
from entrain.coupling.floor import FloorSystem
from entrain.walkers import ParamChange, Push, Start, Terrain, Walker
from entrain.walkers.terrain import TERRAINS

from .spec import Scenario, build_floor, coupling_rules, domain_kwargs


def build_system(scn: Scenario) -> CoupledSystem:
    """The system of a validated scenario, ready to run: its walkers (``system.walkers``) as a
    CoupledSystem, or a FloorSystem on its moving floor. (Its state goes to a file and back with
    ``snapshot()`` / ``restore()``.)"""
    walkers = build_walkers(scn)
    if scn.floor is not None:
        return FloorSystem(walkers, build_floor(scn.floor), build_coupling(scn))
    return CoupledSystem(walkers, build_coupling(scn))


def build_terrain(scn: Scenario) -> Terrain:
    """The scenario's terrain, of its type (``TERRAINS``); a terrain that takes a seed and is given
    none gets the scenario's ``seed``."""
    cls = TERRAINS[scn.terrain.type]
    fixed = {}
    if "seed" in cls.__dataclass_fields__ and scn.terrain.seed is None:
        fixed["seed"] = scn.seed
    return cls(**domain_kwargs(scn.terrain, cls, **fixed))


def build_walkers(scn: Scenario) -> list[Walker]:
    """The scenario's walkers on its terrain, each with its own pushes and parameter schedule,
    recording a row every 1 / ``output.log_rate`` s."""
    terrain = build_terrain(scn)
    record_interval = 1.0 / scn.output.log_rate
    out = []
    for spec in scn.walkers:
        pushes = [Push(**domain_kwargs(p, Push)) for p in scn.perturbations if p.walker == spec.name]
        schedule = [ParamChange(s.time, {k: v for k, v in s.set if v is not None}, s.ramp)
                    for s in scn.schedule if s.walker == spec.name]
        out.append(Walker(spec.walker_params(), terrain, Start(**domain_kwargs(spec.start, Start)),
                          dt=scn.dt, method=scn.integration.method, locate_events=scn.integration.locate_events,
                          fall_height=scn.integration.fall_height, record_interval=record_interval,
                          pushes=pushes, schedule=schedule, name=spec.name))
    return out


def build_coupling(scn: Scenario) -> Coupling | None:
    """The scenario's Coupling: its rules and edges (given, or from its topology: mutual,
    leader_follower, chain or chain_one_way); None when it has no coupling block."""
    c = scn.coupling
    if c is None:
        return None
    names = [w.name for w in scn.walkers]
    if c.edges is not None:
        edges = [Edge(**domain_kwargs(e, Edge)) for e in c.edges]
    elif c.topology == "mutual":
        edges = mutual(names)
    elif c.topology == "leader_follower":
        edges = leader_follower(names, c.leader)
    else:
        edges = chain(names, two_way=c.topology == "chain")
    return Coupling(**coupling_rules(c), edges=tuple(edges), start=c.start)
