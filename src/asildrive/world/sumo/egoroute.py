"""The ego's route while it roams: the edge it is on, the exit chosen at the junction ahead, and
the reference path (lane centre lines) that lane geometry and the lateral error are measured on.

At each junction the Planning agent's turn is applied (``choose``) until the ego is
``lock_distance_m`` before the stop line; then the exit is fixed (if nothing was chosen, the
straight exit, else the first) and SUMO's route is set to it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from asildrive.messages import Turn
from asildrive.world.geometry import Path
from asildrive.world.sumo.network import Exit, RoadNetwork


@dataclasses.dataclass(frozen=True)
class Piece:
    """A lane of the path and where it lies along it."""

    lane_id: str
    edge_id: str  # "" for internal (junction) lanes
    s_start: float
    s_end: float


class EgoRoute:
    def __init__(
        self,
        network: RoadNetwork,
        start_edge: str,
        lock_distance_m: float = 8.0,
        fixed_route: tuple[str, ...] = (),
    ) -> None:
        self.network = network
        self.lock_distance_m = lock_distance_m
        self.fixed = list(fixed_route[1:]) if fixed_route else []
        self.previous: str | None = None
        self.current = start_edge
        self.exit: Exit | None = None
        self.locked = False
        self.changed = True  # SUMO's route must be (re)set
        self.driven_edges = [start_edge]
        self._choose_default()
        self._rebuild()

    # --- decisions -------------------------------------------------------------------------

    def exits(self) -> tuple[Exit, ...]:
        return self.network.exits(self.current)

    def _choose_default(self) -> None:
        exits = self.exits()
        if self.fixed:
            self.exit = next((e for e in exits if e.to_edge == self.fixed[0]), None)
        if self.exit is None and exits:
            self.exit = next((e for e in exits if e.turn is Turn.STRAIGHT), exits[0])
        self.changed = True

    def choose(self, turn: Turn) -> None:
        """Apply the Planning agent's turn for the junction ahead, unless locked or fixed."""
        if self.locked or self.fixed or self.exit is None or turn is self.exit.turn:
            return
        match = next((e for e in self.exits() if e.turn is turn), None)
        if match is not None:
            self.exit = match
            self.changed = True
            self._rebuild()

    def sumo_route(self) -> list[str]:
        return [self.current] + ([self.exit.to_edge] if self.exit else [])

    # --- progress --------------------------------------------------------------------------

    def update(self, s: float) -> bool:
        """Advance with the ego's arc length ``s`` on the path; True if the path changed."""
        if not self.locked and self.distance_to_junction(s) < self.lock_distance_m:
            self.locked = True
        piece = self.piece_at(s)
        if self.exit is not None and piece.edge_id == self.exit.to_edge:
            self._enter(self.exit.to_edge)
            return True
        return False

    def _enter(self, edge: str) -> None:
        self.previous, self.current = self.current, edge
        self.driven_edges.append(edge)
        if self.fixed and self.fixed[0] == edge:
            self.fixed.pop(0)
        self.exit, self.locked = None, False
        self._choose_default()
        self._rebuild()

    # --- the path --------------------------------------------------------------------------

    def _rebuild(self) -> None:
        lanes: list[tuple[str, str]] = []
        if self.previous is not None:
            lanes.append((self.network.driving_lane(self.previous), self.previous))
            prev_exit = next(
                (e for e in self.network.exits(self.previous) if e.to_edge == self.current), None
            )
            lanes += [(v, "") for v in (prev_exit.via_lanes if prev_exit else ())]
        lanes.append((self.network.driving_lane(self.current), self.current))
        if self.exit is not None:
            lanes += [(v, "") for v in self.exit.via_lanes]
            lanes.append((self.network.driving_lane(self.exit.to_edge), self.exit.to_edge))
        points, pieces, s = [], [], 0.0
        for lane, edge in lanes:
            shape = self.network.lane_shape(lane)
            length = float(np.sum(np.hypot(*np.diff(np.asarray(shape), axis=0).T)))
            if points and np.hypot(shape[0][0] - points[-1][0], shape[0][1] - points[-1][1]) > 0:
                s += float(np.hypot(shape[0][0] - points[-1][0], shape[0][1] - points[-1][1]))
            pieces.append(Piece(lane, edge, s, s + length))
            points += shape
            s += length
        self.path = Path.from_points(points, 1.0)
        self.pieces = tuple(pieces)

    def piece_at(self, s: float) -> Piece:
        for piece in self.pieces:
            if s < piece.s_end:
                return piece
        return self.pieces[-1]

    def current_piece(self) -> Piece:
        return next(p for p in self.pieces if p.edge_id == self.current)

    def distance_to_junction(self, s: float) -> float:
        """Along the path from ``s`` to the end of the current edge (its stop line)."""
        return max(self.current_piece().s_end - s, 0.0)

    def turns_ahead(self, s: float, horizon_m: float = 400.0) -> list[tuple[Turn, float]]:
        """The turns at the junctions ahead with their distances along the route: the exit
        chosen at the next junction, then (a fixed route) the ones after it, within
        ``horizon_m``."""
        if self.exit is None:
            return []
        d = self.distance_to_junction(s)
        turns, edge, exit_ = [(self.exit.turn, d)], self.current, self.exit
        for nxt in self.fixed[1:] if self.fixed and self.fixed[0] == exit_.to_edge else ():
            d += self.network.exit_length(exit_) + self.network.edge_length(exit_.to_edge)
            edge = exit_.to_edge
            exit_ = next((e for e in self.network.exits(edge) if e.to_edge == nxt), None)
            if exit_ is None or d > horizon_m:
                break
            turns.append((exit_.turn, d))
        return turns

    def in_junction(self, s: float) -> bool:
        return self.piece_at(s).edge_id == ""

    def path_lanes(self) -> frozenset[str]:
        return frozenset(p.lane_id for p in self.pieces)
