"""``asildrive``: the one command, thin over the packages.

Every user mistake (a missing file, malformed YAML, an unknown name) ends in one line on stderr
naming the problem (and the valid choices) and exit code 2; a rule base with problems lists each
as ``file:line: message`` and exits 1. No traceback reaches the user for an input mistake.

One module per command group; each has ``register(app)``. The order below is the order of
``asildrive --help`` (commands first, then the groups). Commands import their heavy modules
(torch, stable-baselines3, SUMO, OpenCV) inside their bodies, so ``asildrive --help`` stays fast.
"""

from __future__ import annotations

from asildrive.cli import (
    bench,
    benchmark,
    decide,
    experiment,
    export,
    faults,
    fuzz,
    perception,
    refine,
    replay,
    routes,
    rules,
    run,
    scenario,
    train,
    world,
)
from asildrive.cli.app import app, main

__all__ = ["app", "main"]

for _module in (
    decide,
    train,
    replay,
    export,
    run,
    routes,
    benchmark,
    faults,
    fuzz,
    rules,
    bench,
    world,
    scenario,
    experiment,
    refine,
    perception,
):
    _module.register(app)
