"""The CARLA backend (``--world carla``): the paper's simulator behind the same world interface.

Optional extra ``asildrive[carla]`` (the ``carla==0.9.16`` client wheel). :mod:`.convert` holds
every conversion between CARLA's conventions and ours (frames, commands, weather, sensor
buffers); :mod:`.names` lists every CARLA name the backend uses, checked against the real wheel
by a test; :mod:`.client` connects (with a timeout, one line when no server answers) and puts
the server in synchronous mode, restoring it on exit.
"""

from __future__ import annotations

from asildrive.world.base import WorldError


class CarlaMissingError(WorldError):
    """``--world carla`` without the client wheel installed."""


def require() -> object:
    """The ``carla`` module, or a one-line error naming the extra."""
    try:
        import carla
    except ImportError:
        raise CarlaMissingError(
            "--world carla needs the CARLA 0.9.16 client: pip install 'asildrive[carla]'"
        ) from None
    return carla
