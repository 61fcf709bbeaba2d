"""Scenarios: YAML files and their validation, the system built from one, runs and their output
files, sweeps, continuations, the reproduction of the paper and the ``entrain`` command line
(Rerun recordings are written through ``recording``)."""
