"""Analysis: gait events and figures, synchronization, bifurcation, chaos, plots."""
