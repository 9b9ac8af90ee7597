"""The report of one run folder: summary, plots over time, rules, key frames, animation."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from asildrive.replay.run import Run, load_run
from asildrive.report import html, plots
from asildrive.report.frames import animation, caption, key_frames, render_frames
from asildrive.report.rules import describe
from asildrive.report.series import Series, series

PLOT_ALTS = {
    "speed": "plot: ego speed and target speed over time",
    "risk": "plot: TTC, holistic risk and R_collision over time",
    "weights": "plot: fusion weight share of each agent over time",
    "states": "plot: safe state and ODD status over time",
    "rules": "plot: rule trigger timeline",
}
FRAME_SIZE = 560
GIF_EVERY = 4
GIF_SIZE = 360


def fmt(value: Any, digits: int = 3) -> str:
    """A number as the tables show it ('-' for missing)."""
    if value is None:
        return "-"
    if isinstance(value, bool) or not isinstance(value, int | float):
        return str(value)
    return str(value) if isinstance(value, int) else f"{value:.{digits}f}"


def title(run: Run) -> str:
    m, s = run.meta, run.summary
    scenario = m.get("scenario", s.get("scenario", run.folder.name))
    seed = m.get("seed", s.get("seed", "?"))
    weather = m.get("weather", s.get("weather", "?"))
    return f"{scenario} · seed {seed} · {weather} · {s.get('outcome', 'no summary')}"


def _counts(d: dict[str, Any] | None) -> str:
    return ", ".join(f"{k} {v}" for k, v in (d or {}).items()) or "-"


def _hazard(hz: dict[str, Any]) -> str:
    present = {True: "yes", False: "no"}.get(hz.get("present"), "-")
    parts = [
        hz.get("kind", "none"),
        f"present {present}",
        f"first tick {fmt(hz.get('first_tick'))}",
    ]
    return "; ".join(parts + ([hz["detail"]] if hz.get("detail") else []))


def summary_rows(run: Run) -> list[tuple[str, Any]]:
    s = run.summary
    col = s.get("collisions") or {}
    lat = s.get("tick_latency_ms") or {}
    decided = Counter((t.get("decision") or {}).get("decided_by", "?") for t in run.ticks)
    return [
        ("outcome", s.get("outcome", "-")),
        ("distance [m]", fmt(s.get("distance_m"), 1)),
        ("steps", fmt(s.get("steps", len(run.ticks)))),
        (
            "collisions",
            f"total {col.get('total', 0)} (vehicle {col.get('vehicle', 0)}, "
            f"pedestrian {col.get('pedestrian', 0)}, cyclist {col.get('cyclist', 0)}, "
            f"static {col.get('static', 0)})",
        ),
        ("red-light violations", fmt(s.get("red_light_violations"))),
        ("stop-sign violations", fmt(s.get("stop_sign_violations"))),
        ("crosswalk yield failures", fmt(s.get("crosswalk_yield_failures"))),
        ("driving score", fmt(s.get("driving_score"))),
        ("route completion", fmt(s.get("route_completion"))),
        ("infraction penalty", fmt(s.get("infraction_penalty"))),
        ("hazard", _hazard(s.get("hazard") or {})),
        ("mean lane error [m]", fmt(s.get("mean_lane_error_m"))),
        ("safe states [ticks]", _counts(s.get("safe_states"))),
        ("decided by [ticks]", _counts(dict(decided.most_common()))),
        ("deadline overruns", fmt(s.get("deadline_overruns"))),
        ("tick latency p50 / p99 [ms]", f"{fmt(lat.get('p50'))} / {fmt(lat.get('p99'))}"),
    ]


def _plot(key: str, data: bytes, text: str) -> str:
    return html.figure(data, PLOT_ALTS[key], text, cls="plot")


def _rule_section(run: Run, s: Series) -> str:
    counts = Counter(r for fired in s.rules for r in fired)
    governing = Counter((t.get("decision") or {}).get("governing_rule") for t in run.ticks)
    ids = sorted(counts)
    if not ids:
        return "<h2>Rule triggers</h2>" + html.note("no rule fired in this run")
    plot = _plot(
        "rules",
        plots.rules_plot(s, ids),
        "(e) one row per rule that fired; bars mark the ticks it was triggered, "
        "dashed red lines the events.",
    )
    rows = [(r, counts[r], governing.get(r, 0), *describe(r)) for r in ids]
    header = ("rule", "ticks fired", "ticks governing", "category", "action", "rationale")
    return "<h2>Rule triggers</h2>" + plot + html.table(header, rows)


def _plots_section(s: Series) -> str:
    return "<h2>Over time</h2>" + "".join(
        (
            _plot(
                "speed",
                plots.speed_plot(s),
                "(a) ego speed (true) and the decided target speed in km/h; red bands: the "
                "decision was a stop; dashed lines: events.",
            ),
            _plot(
                "risk",
                plots.risk_plot(s),
                "(b) Safety agent: TTC clipped at 10 s (dotted: tiers 1.5 / 3 / 5 s), holistic "
                "risk and R_collision.",
            ),
            _plot(
                "weights",
                plots.weights_plot(s),
                "(c) each agent's share of the fusion weight w = w_base·m_ASIL·c·b_conflict.",
            ),
            _plot(
                "states",
                plots.states_plot(s),
                "(d) Safety agent's safe state and Situation agent's ODD status.",
            ),
        )
    )


def _frames_section(run: Run, size: int) -> str:
    frames = key_frames(run.ticks)
    images, why = render_frames(run, frames, size)
    head = "<h2>Key frames</h2>"
    if not images:
        return head + html.note(why)
    cells = "".join(
        html.figure(data, f"frame at tick {run.ticks[f.index].get('tick')}", caption(run, f))
        for f, data in zip(frames, images, strict=True)
    )
    return head + f'<div class="frames">{cells}</div>'


def _animation_section(run: Run, every: int, size: int) -> str:
    data, why = animation(run, every, size)
    head = "<h2>Animation</h2>"
    if not data:
        return head + html.note(why)
    text = f"the whole run, every {every}th tick ({every * run.dt:.2f} s per frame)"
    return head + html.figure(data, "animation of the run", text, mime="image/gif")


def _driver(run: Run) -> str:
    """Which driver drove: its name, and the strategy for the stack (older runs: strategy)."""
    strategy = run.meta.get("strategy", run.summary.get("strategy"))
    driver = run.meta.get("driver")
    if driver is None:
        return f"strategy {strategy or '?'}"
    return f"driver {driver}" + (f" · strategy {strategy}" if strategy else "")


def episode_html(run: Run, *, frames: bool = True, animate: bool = True) -> str:
    """The report page of a loaded run."""
    s = series(run.ticks)
    ticks = run.ticks
    sub = f"{run.folder} · ticks {ticks[0].get('tick')}..{ticks[-1].get('tick')} · {_driver(run)}"
    unfinished = "".join(html.note(f"unfinished run: {n}") for n in run.notices)
    sections = [
        unfinished + "<h2>Summary</h2>" + html.kv_table(summary_rows(run)),
        _plots_section(s),
        _rule_section(run, s),
    ]
    sections.append(_frames_section(run, FRAME_SIZE) if frames else "")
    sections.append(_animation_section(run, GIF_EVERY, GIF_SIZE) if animate else "")
    return html.page(title(run), sub, sections)


def write_episode_report(
    run_dir: Path,
    out: Path | None = None,
    *,
    frames: bool = True,
    animate: bool = True,
    warn: Callable[[str], None] | None = None,
) -> Path:
    """Write one self-contained HTML report of a run folder (default ``run_dir/report.html``);
    ``warn`` gets each notice of an unfinished run (a cut trace, no summary) too."""
    run = load_run(Path(run_dir))
    for notice in run.notices if warn else ():
        warn(notice)
    out = Path(out) if out else run.folder / "report.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(episode_html(run, frames=frames, animate=animate), encoding="utf-8")
    return out
