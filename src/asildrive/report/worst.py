"""The benchmark report's worst episodes: each driver's lowest-scored episode, driven again
with its trace into ``worst/<driver>/<route>_seed<k>/`` (``benchmark.json``'s ``worst``): its
figures, one key frame (its first infraction, else its last tick) and links to the folder and
its own report."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from asildrive.replay.run import ReplayError, Run, load_run
from asildrive.report import html
from asildrive.report.episode import FRAME_SIZE, write_episode_report
from asildrive.report.frames import KeyFrame, caption, render_frames

MAX_COLLISIONS = 6  # listed of a worst episode, the rest counted
# trace events that are Leaderboard infractions of a route
INFRACTION_EVENTS = (
    "collision_vehicle",
    "collision_pedestrian",
    "collision_cyclist",
    "collision_static",
    "red_light",
    "stop_sign",
)


def key_frame(run: Run) -> KeyFrame:
    """The tick of the run's first infraction event, else its last tick."""
    for i, t in enumerate(run.ticks):
        for ev in t.get("events") or ():
            if ev.get("kind") in INFRACTION_EVENTS:
                other = f" ({ev['other']})" if ev.get("other") else ""
                text = f"first infraction, {ev.get('kind')}: {ev.get('detail', '')}{other}"
                return KeyFrame(i, [text], 0)
    status = (run.summary.get("route") or {}).get("status", run.summary.get("outcome", "?"))
    return KeyFrame(len(run.ticks) - 1, [f"last tick (no infraction; ended {status})"], 3)


def href(target: Path, out: Path, folder: bool = False) -> str:
    """``target`` relative to the page ``out`` (a folder ends in /)."""
    rel = Path(os.path.relpath(target, out.parent)).as_posix()
    return rel + "/" if folder else rel


def _link(target: Path, out: Path, text: str, folder: bool = False) -> str:
    return f'<a href="{html.esc(href(target, out, folder))}">{html.esc(text)}</a>'


def _rows(s: dict[str, Any]) -> list[tuple[str, Any]]:
    r = s.get("route") or {}
    infractions = ", ".join(f"{k} {v}" for k, v in (r.get("infractions") or {}).items() if v)
    listed = r.get("collisions") or []
    collisions = "; ".join(
        f"tick {c.get('tick')} {c.get('kind')}"
        + (" (at fault)" if c.get("at_fault") else " (not at fault)")
        for c in listed[:MAX_COLLISIONS]
    )
    if len(listed) > MAX_COLLISIONS:
        collisions += f"; {len(listed) - MAX_COLLISIONS} more"

    def fig(key: str, digits: int) -> str:
        v = r.get(key)
        return "-" if not isinstance(v, int | float) else f"{v:.{digits}f}"

    return [
        ("route", s.get("scenario", "-")),
        ("seed", str(s.get("route_seed", "-"))),
        ("weather", s.get("weather", "-")),
        ("driving score 2.0", fig("driving_score_20", 2)),
        ("driving score 2.1", fig("driving_score_21", 2)),
        ("route completion %", fig("completion_pct", 1)),
        ("status", r.get("status", s.get("outcome", "-"))),
        ("infractions", infractions or "none"),
        ("collisions", collisions or "none"),
    ]


def _frame(run: Run) -> str:
    frame = key_frame(run)
    images, why = render_frames(run, [frame], FRAME_SIZE)
    if not images:
        return html.note(why)
    alt = f"frame at tick {run.ticks[frame.index].get('tick')}"
    return html.figure(images[0], alt, caption(run, frame))


def _one(name: str, rel: Any, folder: Path, out: Path, **kw: Any) -> str:
    head = f"<h3>{html.esc(name)}</h3>"
    if not isinstance(rel, str) or not rel:
        return head + html.note(f"no worst episode of {name} in benchmark.json")
    run_dir = folder / rel
    if not run_dir.is_dir():
        return head + html.note(f"worst episode of {name}: folder {rel} is missing")
    try:
        run = load_run(run_dir)
    except ReplayError as exc:
        if kw.get("warn"):
            kw["warn"](f"{exc} (the worst episode of {name} is left out of the report)")
        return head + html.note(f"worst episode of {name}: {exc}")
    page = write_episode_report(run_dir, **kw)
    links = (
        f"<p>folder {_link(run_dir, out, rel, folder=True)} · "
        f"{_link(page, out, 'episode report')}</p>"
    )
    return head + html.kv_table(_rows(run.summary)) + links + (_frame(run) if kw["frames"] else "")


def worst_section(
    folder: Path, out: Path, doc: dict[str, Any], *, frames: bool, animate: bool, warn: Any = None
) -> str:
    """Each driver's worst episode, a note where it is missing or damaged."""
    worst = doc.get("worst") if isinstance(doc.get("worst"), dict) else {}
    parts = [
        _one(name, worst.get(name), folder, out, frames=frames, animate=animate, warn=warn)
        for name in doc["drivers"]
    ]
    return "<h2>Worst episodes</h2>" + "".join(parts)
