"""The report of a benchmark folder (``asildrive benchmark``: ``benchmark.json``,
``episodes.parquet``, ``episodes/`` and ``worst/``): the drivers side by side, the paired
differences, where each driver's time goes (ticks by what decided them), driving score by
weather and light, infractions per km, and each driver's worst episode (see
``report/worst.py``)."""

from __future__ import annotations

import statistics
from collections.abc import Callable
from pathlib import Path
from typing import Any

from asildrive.replay.run import ReplayError
from asildrive.report import html, plots
from asildrive.report.campaign import load_document
from asildrive.report.worst import worst_section

PLOT_ALTS = {
    "weather": "plot: driving score per driver by weather family",
    "light": "plot: driving score per driver by light",
    "infractions": "plot: infractions per km per driver by kind",
}
FAMILIES = ("clear", "rain", "night")
LIGHTS = ("day", "night")
# (row label, benchmark.json key, digits) of the figures with a bootstrap interval
INTERVALS = (
    ("driving score 2.0 [95 % CI]", "driving_score", 2),
    ("driving score 2.1 [95 % CI]", "driving_score_lb21", 2),
    ("route completion % [95 % CI]", "route_completion", 1),
    ("success rate [95 % CI]", "success_rate", 2),
    ("minimum-speed ratio [95 % CI]", "min_speed_ratio", 3),
    ("mean speed km/h [95 % CI]", "mean_speed_kmh", 1),
    ("comfort [95 % CI]", "comfort", 3),
)
KIND_LABELS = {
    "pedestrian": "pedestrian collisions",
    "vehicle": "vehicle collisions",
    "static": "static collisions",
    "red_light": "red lights run",
    "stop_sign": "stop signs run",
    "scenario_timeout": "scenario timeouts",
    "yield_emergency": "no yield to emergency",
    "route_deviation": "route deviations",
    "blocked": "blocked",
    "route_timeout": "route timeouts",
}


def load_benchmark(folder: Path) -> dict[str, Any]:
    return load_document(folder / "benchmark.json", "drivers", dict, "benchmark")


def num(value: Any, digits: int) -> str:
    """A figure as the tables show it ('-' when missing)."""
    return "-" if not isinstance(value, int | float) else f"{value:.{digits}f}"


def interval(entry: Any, digits: int) -> str:
    """``mean [lo, hi]`` of a ``{mean, ci95}`` entry."""
    entry = entry if isinstance(entry, dict) else {}
    ci = entry.get("ci95")
    mean = num(entry.get("mean"), digits)
    if not isinstance(ci, list) or len(ci) != 2:
        return mean
    return f"{mean} [{num(ci[0], digits)}, {num(ci[1], digits)}]"


def _per_km(d: dict[str, Any], kind: str) -> str:
    rate = (d.get("infractions_per_km") or {}).get(kind)
    return f"{num(rate, 3)} ({(d.get('infractions') or {}).get(kind, '-')})"


def _drivers_table(drivers: dict[str, dict[str, Any]]) -> str:
    ds = list(drivers.values())
    kinds = list(KIND_LABELS)
    kinds += [k for d in ds for k in (d.get("infractions_per_km") or {}) if k not in kinds]
    rows: list[tuple[str, ...]] = [
        ("episodes (errors)", *(f"{d.get('episodes', '-')} ({d.get('errors', '-')})" for d in ds))
    ]
    rows += [(label, *(interval(d.get(key), n) for d in ds)) for label, key, n in INTERVALS]
    rows += [
        ("speed ratio to background", *(num(d.get("speed_ratio_to_background"), 3) for d in ds)),
        ("km driven", *(num(d.get("km"), 3) for d in ds)),
        ("collisions at fault", *(str(d.get("collisions_at_fault", "-")) for d in ds)),
        ("TTC < 1.5 s [s / km]", *(num(d.get("ttc_below_1_5_s_per_km"), 2) for d in ds)),
    ]
    rows += [(f"{KIND_LABELS.get(k, k)} / km (count)", *(_per_km(d, k) for d in ds)) for k in kinds]
    outcomes = [
        ", ".join(f"{k} {v}" for k, v in (d.get("outcomes") or {}).items()) or "-" for d in ds
    ]
    rows.append(("outcomes", *outcomes))
    return "<h2>Drivers</h2>" + html.table(("", *drivers), rows)


CASCADE = ("emergency", "watchdog", "veto", "fusion", "driver")  # the cascade's order
TIME_REASONS = 5  # reasons shown per driver, by ticks and by speed lost


def pct(share: Any) -> str:
    """A share in [0, 1] as a percentage ('-' when missing)."""
    return num(share * 100.0 if isinstance(share, int | float) else None, 1)


def _time_table(drivers: dict[str, dict[str, Any]]) -> str:
    """Where the time goes: each driver's ticks by cascade step, standing, and its top reasons
    (``decisions`` of benchmark.json; a benchmark from before it has a note instead)."""
    head = "<h2>Where the time goes</h2>"
    have = {
        n: d["decisions"]
        for n, d in drivers.items()
        if isinstance(d.get("decisions"), dict) and d["decisions"].get("episodes")
    }
    if not have:
        return head + html.note("no decision breakdown in benchmark.json: no table of the time")
    ds = list(have.values())
    steps = [s for s in CASCADE if any(s in (d.get("by_cascade") or {}) for d in ds)]
    steps += sorted({s for d in ds for s in d.get("by_cascade") or {}} - set(steps))
    rows: list[tuple[str, ...]] = [
        ("episodes with the breakdown", *(str(d.get("episodes", "-")) for d in ds)),
        ("ticks", *(str(d.get("ticks", "-")) for d in ds)),
    ]
    rows += [
        (f"{step} % of ticks", *(pct((d.get("by_cascade") or {}).get(step, 0.0)) for d in ds))
        for step in steps
    ]
    rows.append(("standing % of ticks", *(pct(d.get("standing_share")) for d in ds)))
    rows.append(("speed lost [km/h·s]", *(num(d.get("speed_lost_kmh_s"), 0) for d in ds)))
    rows.append(
        (
            "short of the background, % of its speed",
            *(pct(d.get("short_of_background_share")) for d in ds),
        )
    )
    text = (
        '<p class="sub">Every tick counts once, for the cascade step that decided it and its '
        "reason: the first emergency check that fired, the vetoing agent, the rule governing "
        "fusion or else the agent with the lowest target (the planning agent with the cap that "
        "set it). Standing: the ego below 0.1 m/s. Speed lost: the speed limit minus the ego's "
        "speed (when below it) times the tick, summed. Short of the background: the mean speed "
        "of the background vehicles within 50 m (what the minimum-speed ratio compares with) "
        "minus the ego's, signed, summed, as a share of the background's summed speed: over "
        "all reasons it is one minus the pooled speed ratio.</p>"
    )
    out = [head, html.table(("", *have), rows), text]
    missing = [n for n in drivers if n not in have]
    if missing:
        out.append(html.note(f"no decision breakdown for {', '.join(missing)}"))
    for name, d in have.items():
        by_ticks = (d.get("top_by_ticks") or [])[:TIME_REASONS]
        shown = [r.get("reason") for r in by_ticks]
        reasons = list(by_ticks)
        for extra in ("top_by_speed_lost", "top_by_short_of_background"):
            for r in (d.get(extra) or [])[:TIME_REASONS]:
                if r.get("reason") not in shown:
                    shown.append(r.get("reason"))
                    reasons.append(r)
        body = [
            (
                str(r.get("reason", "-")),
                pct(r.get("tick_share")),
                pct(r.get("standing_share")),
                pct(r.get("speed_lost_share")),
                pct(r.get("short_of_background_share")),
            )
            for r in reasons
        ]
        header = (
            "reason",
            "% of ticks",
            "standing % of ticks",
            "% of speed lost",
            "short of the background, % of its speed",
        )
        out.append(f"<h3>{html.esc(name)}: top reasons</h3>" + html.table(header, body))
    out.append(
        f'<p class="sub">Per driver the {TIME_REASONS} reasons with the most ticks, then any '
        f"of the {TIME_REASONS} that cost the most speed, then of the {TIME_REASONS} furthest "
        "short of the background, not among them.</p>"
    )
    return "".join(out)


def _verdict(p: dict[str, Any] | None) -> tuple[str, str, str]:
    """(difference, interval, coloured verdict) of one paired comparison."""
    if not p:
        return "-", "-", "-"
    verdict = str(p.get("verdict", "-"))
    cls = {"better": "good", "worse": "bad"}.get(verdict)
    shown = f'<span class="{cls}">{html.esc(verdict)}</span>' if cls else html.esc(verdict)
    ci = p.get("ci95") or [None, None]
    return num(p.get("driving_score_difference"), 2), f"[{num(ci[0], 2)}, {num(ci[1], 2)}]", shown


def _pairs_table(pairs: dict[str, Any]) -> str:
    head = "<h2>Pairwise driving-score differences</h2>"
    if not pairs:
        return head + html.note("no pair of drivers with routes in common")
    rows = [
        (name, *_verdict(p), *_verdict(p.get("lb21")), str(p.get("routes", "-")))
        for name, p in pairs.items()
    ]
    text = (
        "<p class=\"sub\">A - B: the mean over routes of A's driving score minus B's, under "
        "the 2.0 and the 2.1 formula (paired bootstrap 95 % interval over the routes both "
        "drove); better / worse when the interval excludes 0, else tied.</p>"
    )
    header = (
        "pair",
        "2.0 difference",
        "95 % CI",
        "verdict",
        "2.1 difference",
        "95 % CI",
        "verdict",
        "routes",
    )
    return head + html.table(header, rows, raw_cols=(3, 6)) + text


def _weather_pairs_table(by_weather: dict[str, Any], first: str) -> str:
    """The first driver against each other driver on the routes of each weather family."""
    head = "<h2>By weather: the first driver against the others</h2>"
    rows = [
        (family, name, *_verdict(p), str(p.get("routes", "-")))
        for family, pairs in by_weather.items()
        for name, p in pairs.items()
        if name.startswith(f"{first} - ")
    ]
    if not rows:
        return head + html.note("no weather family with routes in common")
    header = ("weather", "pair", "2.0 difference", "95 % CI", "verdict", "routes")
    text = '<p class="sub">The same paired test on the routes of one weather family only.</p>'
    return head + html.table(header, rows, raw_cols=(4,)) + text


def episode_rows(folder: Path) -> tuple[list[dict[str, Any]], str]:
    """The scored rows of ``episodes.parquet`` with their weather, or ([], why)."""
    from asildrive.evaluation.table import read_episodes

    path = folder / "episodes.parquet"
    if not path.exists():
        return [], f"{path.name} is missing: no driving score by weather or light"
    try:
        rows = read_episodes(path)
    except (OSError, ValueError) as exc:
        return [], f"{path.name} cannot be read ({type(exc).__name__}): no plot by weather"
    ok = [
        r
        for r in rows
        if r.get("outcome") != "error" and r.get("driving_score") is not None and r.get("weather")
    ]
    return ok, "" if ok else f"{path.name} has no scored episode: no plot by weather"


def score_groups(rows: list[dict[str, Any]], drivers: list[str], by: str) -> dict[str, Any]:
    """``{driver: {group: (mean driving score 2.0, episodes)}}``, group = the weather family
    (``by="family"``) or the light (``"light"``); unknown presets are left out."""
    from asildrive.world.weather import UnknownPresetError, preset, weather_family

    scores: dict[str, dict[str, list[float]]] = {d: {} for d in drivers}
    for r in rows:
        try:
            if by == "family":
                group = weather_family(r["weather"])
            else:
                group = "night" if preset(r["weather"]).is_night else "day"
        except UnknownPresetError:
            continue
        per = scores.setdefault(r["driver"], {})
        per.setdefault(group, []).append(100.0 * r["driving_score"])
    return {
        d: {g: (statistics.fmean(v), len(v)) for g, v in per.items()} for d, per in scores.items()
    }


def _score_plot(key: str, groups_of: dict[str, Any], groups: tuple[str, ...], what: str) -> str:
    bars = {d: [per[g][0] if g in per else None for g in groups] for d, per in groups_of.items()}
    plot = html.figure(
        plots.grouped_bars(groups, bars, "driving score 2.0", top=105.0),
        PLOT_ALTS[key],
        f"mean driving score 2.0 (0-100) of each driver's episodes by {what}; n/a: no episode.",
        cls="plot",
    )
    rows = [
        (d, *(f"{num(per[g][0], 2)} ({per[g][1]})" if g in per else "-" for g in groups))
        for d, per in groups_of.items()
    ]
    return plot + html.table(("driver", *(f"{g}: score (episodes)" for g in groups)), rows)


def _plots(folder: Path, drivers: dict[str, dict[str, Any]]) -> str:
    out = ["<h2>Driving score by weather and light</h2>"]
    rows, why = episode_rows(folder)
    if why:
        out.append(html.note(why))
    else:
        names = list(drivers)
        out.append(_score_plot("weather", score_groups(rows, names, "family"), FAMILIES, "weather"))
        out.append(_score_plot("light", score_groups(rows, names, "light"), LIGHTS, "light"))
    out.append("<h2>Infractions per km</h2>")
    per_km = {d: v.get("infractions_per_km") for d, v in drivers.items()}
    if not per_km or not all(isinstance(v, dict) for v in per_km.values()):
        return "".join(out) + html.note("infractions per km missing in benchmark.json: no plot")
    kinds = [k for k in KIND_LABELS if any(k in v for v in per_km.values())]
    kinds += [k for v in per_km.values() for k in v if k not in kinds]
    bars = {d: [v.get(k) for k in kinds] for d, v in per_km.items()}
    out.append(
        html.figure(
            plots.grouped_bars([KIND_LABELS.get(k, k) for k in kinds], bars, "per km"),
            PLOT_ALTS["infractions"],
            "infractions per km driven, by kind (counts in the table above).",
            cls="plot",
        )
    )
    return "".join(out)


def write_benchmark_report(
    benchmark_dir: Path,
    out: Path | None = None,
    *,
    frames: bool = True,
    animate: bool = False,
    warn: Callable[[str], None] | None = None,
) -> Path:
    """Write the benchmark page (default ``benchmark_dir/report.html``) and the report of each
    driver's worst episode; ``frames``: the worst episodes' key frames (here and in their
    reports), ``animate``: their reports' animations (off: a GIF of a long route is tens of MB)."""
    folder = Path(benchmark_dir)
    if not folder.is_dir():
        raise ReplayError(f"no such benchmark folder: {folder}")
    doc = load_benchmark(folder)
    out = Path(out) if out else folder / "report.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    drivers = doc["drivers"]
    routes, seeds = doc.get("routes") or [], doc.get("seeds") or []
    title = f"benchmark {', '.join(drivers)} · {len(routes)} routes x {len(seeds)} seeds"
    sub = f"{folder} · {doc.get('schema', 'no schema')}"
    sections = [
        _drivers_table(drivers),
        _pairs_table(doc.get("pairs") or {}),
        _weather_pairs_table(doc.get("pairs_by_weather") or {}, next(iter(drivers), "")),
        _time_table(drivers),
        _plots(folder, drivers),
        worst_section(folder, out, doc, frames=frames, animate=animate, warn=warn),
    ]
    out.write_text(html.page(title, sub, sections), encoding="utf-8")
    return out
