"""The one SUMO simulation of this process (libsumo allows one): started once, then reloaded.

``libsumo.load`` resets the simulation in place for each episode (new seed, maybe a new net),
which is far cheaper than a new process and keeps every test worker on one SUMO.
"""

from __future__ import annotations

from pathlib import Path

from asildrive.defaults import TICK_S
from asildrive.world.base import WorldError

_started = False
# [s] a background vehicle that has stood this long at the head of its lane is in a gridlock and
# SUMO moves it on along its route (its jam teleport), as the Leaderboard's Background Activity
# removes the jams of its traffic; a light's red (<= 45 s of a 90 s cycle, a red hazard 20 s)
# stays shorter. The ego may be among them in SUMO's books: its pose is ours and the next
# moveToXY puts it back where it stands
JAM_TELEPORT_S = 60.0


def sumo_module():
    try:
        import libsumo
    except ImportError:
        raise WorldError(
            "SUMO is not installed: pip install eclipse-sumo libsumo "
            "(or run 'make test' / 'make demo', which install it)"
        ) from None
    return libsumo


def sumo_args(net: Path, seed: int, additional: Path | None = None) -> list[str]:
    args = [
        "-n",
        str(net),
        "--step-length",
        str(TICK_S),
        "--seed",
        str(seed),
        "--collision.action",
        "warn",
        "--time-to-teleport",
        str(JAM_TELEPORT_S),
        # SUMO's own collision checks only warn (the oracles judge collisions on the ego's true
        # pose); inside junctions they cost a quarter of its step (callgrind), so lanes only
        "--collision.check-junctions",
        "false",
        "--no-step-log",
        "true",
        "--no-warnings",
        "true",
        "--pedestrian.model",
        "striping",
        "--default.action-step-length",
        str(TICK_S),
        "--ignore-route-errors",
        "true",
    ]
    if additional is not None:
        args += ["-a", str(additional)]
    return args


def load(net: Path, seed: int, additional: Path | None = None):
    """(Re)start the simulation; returns the libsumo module."""
    global _started
    from asildrive.world.sumo.netbuild import sumo_binary

    ls = sumo_module()
    args = sumo_args(net, seed, additional)
    try:
        if _started:
            ls.load(args)
        else:
            ls.start([str(sumo_binary("sumo")), *args])
            _started = True
    except ls.TraCIException as exc:
        raise WorldError(f"SUMO could not load {net}: {exc}") from None
    return ls


def is_started() -> bool:
    return _started


def close() -> None:
    global _started
    if _started:
        sumo_module().close()
        _started = False
