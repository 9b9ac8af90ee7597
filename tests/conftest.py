"""Fixtures shared by the test packages: one embedded world (and its camera) per test module.

libsumo runs one simulation per process; every episode reloads it, so a module's tests share a
world object and each test's ``reset`` starts clean.
"""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def world():
    from asildrive.world.factory import make_world

    return make_world()


@pytest.fixture(scope="module")
def camera(world):
    from asildrive.world.sensors.camera import CameraRenderer
    from asildrive.world.sensors.scene import StaticScene

    return CameraRenderer(StaticScene.from_map(world.map_view))
