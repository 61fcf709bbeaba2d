"""Coupling between walkers: contact pulses and tonic u0 adjustment (paper §6-6), coupling
graphs for N walkers, the lockstep multi-walker system, and the PettingZoo environment."""

from .graph import Edge, chain, leader_follower, mutual
from .rules import PulseRule, TonicRule
from .system import CoupledSystem, Coupling

__all__ = ["CoupledSystem", "Coupling", "Edge", "PulseRule", "TonicRule", "chain", "leader_follower", "mutual"]

__all__ += ["register_env"]

ENV_ID = "entrain/two_walkers-v0"


def register_env() -> str:
    """Register the two-walker environment with PettingZoo's registry, so that
    ``pettingzoo.make("parallel", "entrain/two_walkers-v0")`` finds it; returns the id.
    Explicit (importing ``entrain.coupling`` changes nothing global) and idempotent; an error
    of the registry is raised, not hidden."""
    import pettingzoo

    if ENV_ID not in _registered:
        pettingzoo.register("parallel", ENV_ID, entry_point="entrain.coupling.env:parallel_env")
        pettingzoo.register("aec", ENV_ID, entry_point="entrain.coupling.env:env")
        _registered.add(ENV_ID)
    return ENV_ID


_registered: set = set()
