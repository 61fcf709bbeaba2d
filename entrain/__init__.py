"""entrain: neuro-musculo-skeletal walkers (Taga, Yamaguchi & Shimizu 1991), alone and in groups.

The layers, bottom to top (imports point one way, down):

- ``entrain.walkers``   one walker: body, neural rhythm generator, ground, terrain, inputs, kernel
- ``entrain.analysis``  gait, synchrony, bifurcation, perturbation and chaos measures, figures
- ``entrain.coupling``  coupling rules and graphs, the N-walker system, the PettingZoo env
- ``entrain.scenarios`` YAML scenarios and sweeps, their runner, Rerun logging, the CLI

Importing this package imports none of them (and compiles nothing).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("entrain-walkers")
except PackageNotFoundError:  # running from a checkout that was never installed
    __version__ = "0+unknown"
