"""Key frames (safe-state changes, veto onsets, events) and the animation, via the renderer."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from asildrive.replay.run import Run
from asildrive.world.base import WorldError

MAX_FRAMES = 12
CLUSTER_TICKS = 20  # a veto or safe-state change after 1 s without one: a new frame


@dataclasses.dataclass
class KeyFrame:
    index: int  # into run.ticks
    captions: list[str]
    priority: int  # 0: event, 1: veto, 2: safe-state change, 3: filler


def _safe_state_changes(ticks: list[dict[str, Any]]) -> list[KeyFrame]:
    """A frame per change, but changes under 1 s apart merge unless they reach a new state."""
    out: list[KeyFrame] = []
    last, last_i, more, seen = None, -(10**9), 0, set()
    for i, t in enumerate(ticks):
        state = (t.get("decision") or {}).get("safe_state")
        if last is not None and state != last:
            if i - last_i > CLUSTER_TICKS:
                seen = {last}
            if state not in seen:
                out.append(KeyFrame(i, [f"safe state {last} -> {state}"], 2))
                seen.add(state)
                more = 0
            else:
                more += 1
                head = out[-1].captions[0].split(" (")[0]
                tail = f"{more} more change(s) until tick {t.get('tick')}, ending {state}"
                out[-1].captions[0] = f"{head} ({tail})"
            last_i = i
        last = state
    return out


def _veto_onsets(ticks: list[dict[str, Any]]) -> list[KeyFrame]:
    out, last = [], -(10**9)
    for i, t in enumerate(ticks):
        veto = (t.get("decision") or {}).get("veto")
        if not veto:
            continue
        if i - last > CLUSTER_TICKS:
            who = f"{veto.get('agent')} (ASIL {veto.get('asil')}, conf {veto.get('confidence')})"
            out.append(KeyFrame(i, [f"veto by {who}: {veto.get('reason', '')}"], 1))
        last = i
    return out


def _events(ticks: list[dict[str, Any]]) -> list[KeyFrame]:
    out = []
    for i, t in enumerate(ticks):
        for ev in t.get("events") or ():
            other = f" ({ev['other']})" if ev.get("other") else ""
            out.append(KeyFrame(i, [f"{ev.get('kind')}: {ev.get('detail', '')}{other}"], 0))
    return out


def _merge(frames: list[KeyFrame]) -> list[KeyFrame]:
    by_index: dict[int, KeyFrame] = {}
    for f in frames:
        if f.index in by_index:
            kept = by_index[f.index]
            kept.captions += f.captions
            kept.priority = min(kept.priority, f.priority)
        else:
            by_index[f.index] = KeyFrame(f.index, list(f.captions), f.priority)
    return sorted(by_index.values(), key=lambda f: f.index)


def _even(frames: list[KeyFrame], n: int) -> list[KeyFrame]:
    if len(frames) <= n:
        return frames
    picks = np.unique(np.linspace(0, len(frames) - 1, n).round().astype(int))
    return [frames[i] for i in picks]


def key_frames(ticks: list[dict[str, Any]], limit: int = MAX_FRAMES) -> list[KeyFrame]:
    """Frames worth a look, events first, at most ``limit`` (evenly picked within a class)."""
    found = _merge(_events(ticks) + _veto_onsets(ticks) + _safe_state_changes(ticks))
    if not found:
        last = len(ticks) - 1
        found = [KeyFrame(0, ["first tick"], 3)] + (
            [KeyFrame(last, ["last tick"], 3)] if last else []
        )
    chosen: list[KeyFrame] = []
    for priority in range(4):
        group = [f for f in found if f.priority == priority]
        chosen += _even(group, limit - len(chosen))
    return sorted(chosen, key=lambda f: f.index)


def caption(run: Run, frame: KeyFrame) -> str:
    t = run.ticks[frame.index]
    return f"tick {t.get('tick')}, t = {t.get('t', 0.0):.2f} s: " + "; ".join(frame.captions)


def render_frames(run: Run, frames: list[KeyFrame], size: int) -> tuple[list[bytes], str]:
    """PNG bytes of each frame, or ([], why) when the renderer is unavailable."""
    try:
        import cv2

        from asildrive.replay.render import FrameRenderer
    except ImportError as exc:
        return [], f"key frames skipped: the frame renderer is not available ({exc})"
    try:
        renderer = FrameRenderer(run, size=size)
        images = [renderer.render(f.index) for f in frames]
    except WorldError as exc:
        return [], f"key frames skipped: {exc}"
    out = []
    for image in images:
        ok, buf = cv2.imencode(".png", image)
        if not ok:
            return [], "key frames skipped: PNG encoding failed"
        out.append(buf.tobytes())
    return out, ""


def animation(run: Run, every: int, size: int) -> tuple[bytes, str]:
    """GIF bytes of the run, or (b"", why) when the animator is unavailable."""
    try:
        from asildrive.replay.animate import animation_bytes
    except ImportError as exc:
        return b"", f"animation skipped: the animator is not available ({exc})"
    try:
        return animation_bytes(run, fmt="gif", every=every, size=size), ""
    except WorldError as exc:
        return b"", f"animation skipped: {exc}"
