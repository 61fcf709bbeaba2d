"""Coupling between walkers: contact pulses and tonic u0 adjustment (paper §6-6), coupling
graphs for N walkers, the lockstep multi-walker system, and the PettingZoo environment."""

from .graph import Edge, chain, leader_follower, mutual
from .rules import PulseRule, TonicRule
from .system import CoupledSystem, Coupling

__all__ = ["CoupledSystem", "Coupling", "Edge", "PulseRule", "TonicRule", "chain", "leader_follower", "mutual"]
