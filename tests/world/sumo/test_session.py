"""SUMO's process-wide session: a missing install says how to install it."""

from __future__ import annotations

import sys

import pytest

from asildrive.world.base import WorldError
from asildrive.world.sumo import session


def test_missing_sumo_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "libsumo", None)  # import libsumo now raises ImportError
    with pytest.raises(WorldError, match="pip install eclipse-sumo libsumo"):
        session.sumo_module()


def test_sumo_args_run_at_the_paper_tick() -> None:
    args = session.sumo_args(session.Path("town.net.xml"), seed=7)
    assert args[args.index("--step-length") + 1] == "0.05"
    assert args[args.index("--seed") + 1] == "7"
    assert args[args.index("--collision.action") + 1] == "warn"
    assert args[args.index("--time-to-teleport") + 1] == "-1"
