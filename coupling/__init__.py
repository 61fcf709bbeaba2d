"""Coupling between walkers: contact pulses and tonic u0 adjustment (paper §6-6), coupling
graphs for N walkers, the lockstep multi-walker system, and the PettingZoo environment."""

from .graph import Edge, chain, leader_follower, mutual
from .rules import PulseRule, TonicRule
from .system import CoupledSystem, Coupling

__all__ = ["CoupledSystem", "Coupling", "Edge", "PulseRule", "TonicRule", "chain", "leader_follower", "mutual"]

try:  # make pettingzoo.make("parallel", "entrain/two_walkers-v0") work once coupling is imported
    import pettingzoo as _pz

    _pz.register("parallel", "entrain/two_walkers-v0", entry_point="entrain.coupling.env:parallel_env")
    _pz.register("aec", "entrain/two_walkers-v0", entry_point="entrain.coupling.env:env")
except (ImportError, AttributeError):  # an older PettingZoo without a registry
    pass
