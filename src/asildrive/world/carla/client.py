"""The connection to a CARLA server and its synchronous mode, restored however the run ends.

:func:`connect` asks the server for its version within ``timeout_s`` (at most 10 s): no answer is
one :class:`~asildrive.world.base.WorldError` naming host and port. :class:`SyncSession` loads the
map, puts the world and the Traffic Manager in synchronous mode at our tick (50 ms) with the
episode's seed, and :meth:`SyncSession.restore` (also on an exception and on Ctrl-C: callers use
it as a context manager, and ``atexit``) destroys every actor it spawned and gives the server its
old settings back.
"""

from __future__ import annotations

import atexit
import contextlib
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.world.base import WorldError
from asildrive.world.carla import require

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 2000
CONNECT_TIMEOUT_S = 10.0  # the ceiling: a missing server is known within 10 s
WORK_TIMEOUT_S = 60.0  # once it answered: loading a town takes longer than the connect
TM_PORT = 8000
START_HINT = "start one: ./CarlaUE4.sh -RenderOffScreen (CARLA 0.9.16), or give --host / --port"


def connect(host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, timeout_s: float = 5.0) -> Any:
    """A ``carla.Client`` whose server answered within ``timeout_s``; else a one-line error."""
    carla = require()
    timeout_s = min(timeout_s, CONNECT_TIMEOUT_S)
    if not 0 < port < 65536:
        raise WorldError(f"--port {port} is not a TCP port (1-65535)")
    try:
        client = carla.Client(host, port)  # type: ignore[attr-defined]
        client.set_timeout(timeout_s)
        client.get_server_version()
    except RuntimeError:
        raise WorldError(
            f"no CARLA server answered at {host}:{port} within {timeout_s:.0f} s; {START_HINT}"
        ) from None
    client.set_timeout(WORK_TIMEOUT_S)
    return client


class SyncSession:
    """A loaded map in synchronous mode; every actor spawned through it is destroyed on
    :meth:`restore`, and the server's settings come back."""

    def __init__(self, client: Any, map_name: str, tm_port: int = TM_PORT) -> None:
        self.client, self.map_name, self.tm_port = client, map_name, tm_port
        self.world: Any = None
        self.traffic_manager: Any = None
        self._old_settings: Any = None
        self._actors: list[Any] = []
        atexit.register(self.restore)

    def start(self, seed: int) -> Any:
        """Load the map (if another is loaded), synchronous at ``TICK_S``, the Traffic Manager
        synchronous and seeded; the world."""
        world = self.client.get_world()
        if world.get_map().name.split("/")[-1] != self.map_name:
            world = self.client.load_world(self.map_name)
        self.world = world
        world.reset_all_traffic_lights()  # the same seed, the same light phases
        if self._old_settings is None:
            self._old_settings = world.get_settings()
        settings = world.get_settings()
        settings.synchronous_mode = True
        settings.fixed_delta_seconds = TICK_S
        world.apply_settings(settings)
        tm = self.client.get_trafficmanager(self.tm_port)
        tm.set_synchronous_mode(True)
        tm.set_random_device_seed(seed)
        self.traffic_manager = tm
        world.set_pedestrians_seed(seed)
        return world

    def spawn(self, blueprint: Any, transform: Any, attach_to: Any = None) -> Any:
        """``world.try_spawn_actor`` (None where the spot is taken), remembered for cleanup."""
        if attach_to is None:
            actor = self.world.try_spawn_actor(blueprint, transform)
        else:
            actor = self.world.try_spawn_actor(blueprint, transform, attach_to=attach_to)
        if actor is not None:
            self._actors.append(actor)
        return actor

    def destroy_actors(self) -> None:
        """Every actor spawned through this session, sensors first (they stop listening)."""
        carla = require()
        for actor in self._actors:  # sensors stop listening, walkers' controllers stop
            if actor.type_id.startswith(("sensor.", "controller.")):
                with contextlib.suppress(RuntimeError):
                    actor.stop()
        commands = [carla.command.DestroyActor(a.id) for a in reversed(self._actors)]  # type: ignore[attr-defined]
        with contextlib.suppress(RuntimeError):
            self.client.apply_batch_sync(commands, True)
        self._actors.clear()

    def restore(self) -> None:
        """Actors destroyed, the Traffic Manager and the world asynchronous again (idempotent)."""
        if self.world is None:
            return
        with contextlib.suppress(RuntimeError):
            self.destroy_actors()
            if self.traffic_manager is not None:
                self.traffic_manager.set_synchronous_mode(False)
            if self._old_settings is not None:
                self.world.apply_settings(self._old_settings)
        self.world = None
        atexit.unregister(self.restore)

    def __enter__(self) -> SyncSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.restore()
