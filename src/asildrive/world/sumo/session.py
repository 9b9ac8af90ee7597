"""The one SUMO simulation of this process (libsumo allows one): started once, then reloaded.

``libsumo.load`` resets the simulation in place for each episode (new seed, maybe a new net),
which is far cheaper than a new process and keeps every test worker on one SUMO.
"""

from __future__ import annotations

from pathlib import Path

from asildrive.defaults import TICK_S
from asildrive.world.base import WorldError

_started = False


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
        "--time-to-teleport",  # off: it would take the ego's twin too (gridlocks: .jams)
        "-1",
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
