"""One replay frame: the cached map cropped around the ego (north up), the moving parts and the
decision overlay.

Drawn per frame: traffic lights coloured by state at their stop lines, every actor as an oriented
box (vehicles dark, cyclists green, pedestrians magenta, parked grey); actors the perception
reported are outlined in yellow, so a miss is a box without outline and a false detection is a
yellow cross without a box (crosses mark where each perceived object was reported). The ego is
blue with its planned path in cyan. The panel gives speed and target, TTC and its tier, the
holistic risk, safe state, ODD status, the winning agent and its weight share, the veto, the
triggered rules (governing first, with its rationale) and the weather; a strip at the bottom
plots risk and speed over the last 10 s. Night darkens and rain or fog greys the view.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from asildrive.replay.mapimage import MapImage, map_for_meta
from asildrive.replay.run import Run

COLORS = {
    "vehicle": (40, 40, 40),
    "cyclist": (60, 160, 60),
    "pedestrian": (200, 60, 200),
    "static": (40, 110, 200),
}
PARKED = (130, 130, 130)
EGO = (210, 120, 30)
PATH = (230, 220, 60)
OUTLINE = (0, 230, 255)
LIGHT = {"r": (40, 40, 230), "y": (20, 190, 240), "g": (60, 200, 60)}  # lights[].state, BGR
LIGHT.update(red=LIGHT["r"], yellow=LIGHT["y"], green=LIGHT["g"])  # old runs: letters; new: names
TEXT = (245, 245, 245)
SAFE = {
    "normal": (90, 200, 90),
    "degraded": (40, 190, 240),
    "minimal_risk": (30, 120, 240),
    "safe_stop": (40, 40, 230),
}
FONT = cv2.FONT_HERSHEY_SIMPLEX
STRIP_S = 10.0  # seconds of history in the bottom strip
HALF_LENGTH_M = {"vehicle": 2.4, "cyclist": 0.8, "pedestrian": 0.25, "static": 0.75}


class FrameRenderer:
    """Frames of one run; the map layer is drawn once and shared by all frames."""

    def __init__(self, run: Run, size: int = 800, highlight: tuple[int, ...] = ()) -> None:
        self.run, self.size, self.highlight = run, size, tuple(highlight)
        self.map: MapImage = map_for_meta(run.meta)
        self.scale = self.map.scale * size / 800.0

    # --- geometry --------------------------------------------------------------------------

    def _crop(self, x: float, y: float) -> tuple[np.ndarray, tuple[float, float]]:
        """An 800 x 800 (then resized) window of the map centred on (x, y)."""
        m = self.map
        c = m.to_px(np.array([[x, y]]))[0]
        half = 400
        h, w = m.image.shape[:2]
        x0 = int(np.clip(round(c[0]) - half, 0, w - 2 * half))
        y0 = int(np.clip(round(c[1]) - half, 0, h - 2 * half))
        view = m.image[y0 : y0 + 2 * half, x0 : x0 + 2 * half]
        frame = view.copy() if self.size == 800 else cv2.resize(view, (self.size, self.size))
        return frame, (x0, y0)

    def _px(self, pts: np.ndarray, corner: tuple[float, float]) -> np.ndarray:
        f = self.size / 800.0
        p = self.map.to_px(pts) - corner
        return np.round(p * f * 4).astype(np.int32)  # shift=2 sub-pixel

    # --- drawing ---------------------------------------------------------------------------

    def render(self, index: int) -> np.ndarray:
        """Frame of ``run.ticks[index]`` as BGR uint8 (size, size, 3)."""
        t = self.run.ticks[index]
        ego = t["ego"]
        frame, corner = self._crop(ego["x"], ego["y"])
        self._actors(frame, corner, t)
        self._perceived(frame, corner, t)
        self._ego(frame, corner, t)
        frame = _tint(frame, t["perception"]["environment"])
        self._lights(frame, corner, t)  # after the tint: a red light stays red
        self._panel(frame, t)
        self._strip(frame, index)
        return frame

    def _box(
        self, frame: np.ndarray, corner: tuple, a: dict, color: tuple, outline: tuple | None = None
    ) -> None:
        c, s = math.cos(a["yaw"]), math.sin(a["yaw"])
        hl, hw = a["length_m"] / 2.0, a["width_m"] / 2.0
        pts = np.array(
            [
                (a["x"] + c * dx - s * dy, a["y"] + s * dx + c * dy)
                for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))
            ]
        )
        poly = self._px(pts, corner)
        cv2.fillPoly(frame, [poly], color, cv2.LINE_AA, shift=2)
        if outline is not None:
            cv2.polylines(frame, [poly], True, outline, 2, cv2.LINE_AA, shift=2)

    def _actors(self, frame: np.ndarray, corner: tuple, t: dict) -> None:
        for a in t["actors"]:
            color = PARKED if a["parked"] else COLORS.get(a["kind"], (0, 0, 0))
            self._box(frame, corner, a, color, OUTLINE if a.get("perceived") else None)

    def _perceived(self, frame: np.ndarray, corner: tuple, t: dict) -> None:
        """A cross where each perceived object was reported (ego front + range and bearing)."""
        e = t["ego"]
        fx = e["x"] + e["length_m"] / 2.0 * math.cos(e["yaw"])
        fy = e["y"] + e["length_m"] / 2.0 * math.sin(e["yaw"])
        pts = []
        for o in t["perception"]["objects"]:
            if o["distance_m"] is None or o["bearing_deg"] is None:
                continue
            r = o["distance_m"] + HALF_LENGTH_M.get(o["kind"], 0.5)  # range is to the near side
            a = e["yaw"] + math.radians(o["bearing_deg"])
            pts.append((fx + r * math.cos(a), fy + r * math.sin(a)))
        if not pts:
            return
        for x, y in self._px(np.asarray(pts), corner) // 4:
            cv2.drawMarker(frame, (int(x), int(y)), OUTLINE, cv2.MARKER_TILTED_CROSS, 8, 1)

    def _lights(self, frame: np.ndarray, corner: tuple, t: dict) -> None:
        if not t["lights"]:
            return
        pts = self._px(np.array([(li["x"], li["y"]) for li in t["lights"]]), corner) // 4
        r = max(int(0.9 * self.scale), 3)
        for (x, y), li in zip(pts, t["lights"], strict=True):
            cv2.circle(
                frame, (int(x), int(y)), r, LIGHT.get(li["state"], (0, 0, 0)), -1, cv2.LINE_AA
            )
            cv2.circle(frame, (int(x), int(y)), r, (20, 20, 20), 1, cv2.LINE_AA)

    def _ego(self, frame: np.ndarray, corner: tuple, t: dict) -> None:
        if t["path"]:
            cv2.polylines(
                frame,
                [self._px(np.asarray(t["path"], dtype=float), corner)],
                False,
                PATH,
                2,
                cv2.LINE_AA,
                shift=2,
            )
        self._box(frame, corner, t["ego"], EGO, (255, 255, 255))

    def _panel(self, frame: np.ndarray, t: dict) -> None:
        lines = panel_lines(t, self.highlight)
        f = self.size / 800.0
        width, height = int(430 * f), int((18 * len(lines) + 12) * f)
        sub = frame[0:height, 0:width]
        frame[0:height, 0:width] = (sub * 0.35).astype(np.uint8)
        for k, (text, color) in enumerate(lines):
            cv2.putText(
                frame,
                text[:64],
                (int(8 * f), int((20 + 18 * k) * f)),
                FONT,
                0.45 * f,
                color,
                1,
                cv2.LINE_AA,
            )

    def _strip(self, frame: np.ndarray, index: int) -> None:
        """Risk (orange) and speed (white, 0-50 km/h) over the last STRIP_S seconds."""
        f = self.size / 800.0
        h, top = int(70 * f), self.size - int(70 * f)
        frame[top:, :] = (frame[top:, :] * 0.35).astype(np.uint8)
        n = int(STRIP_S / self.run.dt)
        ticks = self.run.ticks[max(0, index - n + 1) : index + 1]
        xs = np.linspace(0, self.size - 1, n)[-len(ticks) :]
        risk = np.array([_safety(t).get("holistic_risk") or 0.0 for t in ticks])
        speed = np.array([t["perception"]["ego_speed_kmh"] or 0.0 for t in ticks]) / 50.0
        for values, color in ((risk, (40, 150, 250)), (speed, TEXT)):
            ys = top + h - 4 - np.clip(values, 0, 1) * (h - 10)
            pts = np.column_stack((xs, ys)).astype(np.int32)
            cv2.polylines(frame, [pts], False, color, 1, cv2.LINE_AA)
        cv2.putText(
            frame,
            "risk / speed, last 10 s",
            (int(6 * f), top + int(14 * f)),
            FONT,
            0.4 * f,
            TEXT,
            1,
            cv2.LINE_AA,
        )


def _safety(t: dict) -> dict:
    recs = t["decision"]["recommendations"]
    return recs[0]["metrics"] if recs else {}


def _decided_line(d: dict, agent: str, share: float) -> str:
    """Who decided: the cascade step and its heaviest agent, or a driver and its first reason."""
    recs = d.get("recommendations") or []
    if d["decided_by"] == "driver" and recs:
        why = (recs[0].get("reasoning") or ["-"])[0]
        return f"by driver {recs[0]['agent']}: {why}  mode {d['mode']}"
    return f"by {d['decided_by']}: {agent} weight {share:.0%}  mode {d['mode']}"


def _winner(t: dict) -> tuple[str, float]:
    weights = t["decision"]["weights"]
    if not weights:
        return "-", 0.0
    w = max(weights, key=lambda w: w["weight"])
    return w["agent"], w["share"]


def _rule_texts() -> dict[int, str]:
    from asildrive.knowledge.rules import default_engine

    return {r.id: r.rationale for r in default_engine().rules}


def panel_lines(t: dict, highlight: tuple[int, ...] = ()) -> list[tuple[str, tuple[int, int, int]]]:
    """The overlay text of one tick: the governing rule first, then ``highlight``ed ones."""
    p, d = t["perception"], t["decision"]
    s = _safety(t)
    ttc = s.get("ttc_s")
    agent, share = _winner(t)
    verdict = "STOP" if d["stop"] else f"{d['target_speed_kmh']:.1f} km/h"
    lines = [
        (f"t {t['t']:.2f} s  speed {p['ego_speed_kmh']:.1f} km/h  target {verdict}", TEXT),
        (
            f"TTC {'inf' if ttc is None else f'{ttc:.1f} s'} ({s.get('ttc_tier', '-')})  "
            f"risk {s.get('holistic_risk', 0.0):.2f}",
            TEXT,
        ),
        (f"safe state {d['safe_state']}  ODD {d['odd_status']}", SAFE.get(d["safe_state"], TEXT)),
        (_decided_line(d, agent, share), TEXT),
    ]
    if d.get("veto"):
        lines.append((f"veto {d['veto']['agent']} (ASIL-{d['veto']['asil']})", SAFE["safe_stop"]))
    for reason in d.get("emergency", [])[:2]:
        lines.append((f"emergency: {reason}", SAFE["safe_stop"]))
    texts = _rule_texts()
    rules = sorted(
        d["triggered_rules"], key=lambda r: (r != d["governing_rule"], r not in highlight)
    )
    for rid in rules[:5]:
        mark = "*" if rid == d["governing_rule"] else " "
        lines.append((f"{mark}rule {rid}: {texts.get(rid, '')}", (200, 230, 255)))
    env = p["environment"]
    lines.append(
        (
            f"{env['weather_preset']}  rain {env['precipitation']:.0f}  fog "
            f"{env['fog_density']:.0f}  {'night' if env['is_night'] else 'day'}  "
            f"trend {env['trend']}",
            TEXT,
        )
    )
    return lines


def _tint(frame: np.ndarray, env: dict) -> np.ndarray:
    """Darken at night, grey in rain and fog (the map under the weather)."""
    dark = 0.45 if env["is_night"] else 0.0
    haze = min(
        (env["precipitation"] or 0.0) / 100.0 * 0.35 + (env["fog_density"] or 0.0) / 100.0 * 0.4,
        0.6,
    )
    if dark == 0.0 and haze < 0.02:
        return frame
    out = frame.astype(np.float32)
    if haze:
        out = out * (1.0 - haze) + 150.0 * haze
    if dark:
        out = out * (1.0 - dark) + np.array((60.0, 30.0, 20.0)) * dark
    return out.astype(np.uint8)
