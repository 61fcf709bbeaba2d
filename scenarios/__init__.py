"""Scenarios: YAML files, their runner, Rerun logging and the ``entrain`` command line."""
