"""Gridlocks cleared around the ego: the vehicle at the head of its lane that has stood for
JAM_S, never the ego, a hazard's actor, one queued behind another, or one waiting at a red."""

from __future__ import annotations

from types import SimpleNamespace

import libsumo

from asildrive.world.sumo.jams import JAM_S, jammed
from asildrive.world.sumo.observe import HAZARD_PREFIX
from asildrive.world.sumo.spawn import EGO_ID

TC = libsumo.constants
LS = SimpleNamespace(constants=TC)


def _v(lane: str, pos: float, waiting: float) -> dict:
    return {TC.VAR_LANE_ID: lane, TC.VAR_LANEPOSITION: pos, TC.VAR_WAITING_TIME: waiting}


def test_only_the_head_of_a_lane_standing_past_jam_s_is_in_a_gridlock() -> None:
    sensed = {
        "v_head": _v("a_0", 40.0, JAM_S + 1),  # stood a minute at the head of its lane
        "v_queued": _v("a_0", 30.0, JAM_S + 5),  # behind it: waits for it, not jammed
        "v_red": _v("b_0", 50.0, 45.0),  # a red light's wait
        "v_behind_ego": _v("c_0", 10.0, JAM_S + 9),  # the ego is further along its lane
        EGO_ID: _v("c_0", 20.0, JAM_S + 9),
        f"{HAZARD_PREFIX}lead": _v("d_0", 5.0, JAM_S + 9),  # a scenario's own actor
        "b_cyclist": _v(":n_c1_3_0", 2.0, JAM_S),  # inside a junction, waiting for the ego
    }
    assert jammed(LS, sensed) == ["b_cyclist", "v_head"]
