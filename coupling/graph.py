"""Who listens to whom: a coupling graph of directed edges, listener ← source, each with its
own gains. ``mutual`` (everyone to everyone), ``leader_follower``, ``chain`` build the usual
graphs; any other graph is a list of ``Edge``."""

from __future__ import annotations

from dataclasses import dataclass

from entrain.walkers.fields import ParameterError, check, param


@dataclass(frozen=True)
class Edge:
    """``listener`` receives pulses and tonic adjustment from ``source``: pulse_gain and
    tonic_gain scale the rules' amplitudes; offset is the desired lead of the source (m)."""

    listener: str = param(doc="the walker that receives")
    source: str = param(doc="the walker it listens to")
    pulse_gain: float = param(1.0, doc="scales the pulse amplitude")
    tonic_gain: float = param(1.0, doc="scales the tonic adjustment")
    offset: float = param(0.0, doc="desired lead of the source (m)")

    def __post_init__(self):
        check(self, "edge")
        if self.listener == self.source:
            raise ParameterError(f"coupling edge from {self.source!r} to itself")


def mutual(names) -> list[Edge]:
    """Everyone listens to everyone (for two walkers: symmetric coupling)."""
    return [Edge(a, b) for a in names for b in names if a != b]


def leader_follower(names, leader: str) -> list[Edge]:
    """Everyone listens to the leader only; the leader listens to no one (one-way)."""
    if leader not in names:
        raise ValueError(f"leader {leader!r} is not one of the walkers {list(names)}")
    return [Edge(n, leader) for n in names if n != leader]


def chain(names, two_way: bool = True) -> list[Edge]:
    """A row: each walker listens to its neighbours (only to the one before if not two_way)."""
    names = list(names)
    edges = [Edge(b, a) for a, b in zip(names, names[1:])]
    if two_way:
        edges += [Edge(a, b) for a, b in zip(names, names[1:])]
    return edges
