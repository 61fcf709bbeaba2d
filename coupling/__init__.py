"""Coupling between walkers: contact pulses, tonic u0 adjustment, lockstep systems, PettingZoo env."""
