"""The report of a campaign folder (``campaign.json`` + ``epKKK_seedS/`` run folders)."""

from __future__ import annotations

import os
import statistics
from collections import Counter
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from asildrive.replay.run import ReplayError
from asildrive.report import html, plots
from asildrive.report.episode import fmt, write_episode_report
from asildrive.report.rules import describe

PLOT_ALTS = {
    "scores": "plot: driving-score distribution",
    "weather": "plot: rule triggers by weather",
}
TOP_RULES = 25
_INFRACTIONS = (
    ("red-light violations", "red_light_violations"),
    ("stop-sign violations", "stop_sign_violations"),
    ("crosswalk yield failures", "crosswalk_yield_failures"),
    ("off road", "off_road"),
    ("lane invasions", "lane_invasions"),
)


def load_document(path: Path, key: str, kind: type, what: str) -> dict[str, Any]:
    """A JSON object with ``key`` of type ``kind`` whose items are objects; one line naming the
    file (and the line) otherwise."""
    from asildrive.serialization import read_json

    data = read_json(path, f"a {what} file", error=ReplayError)
    shape = "list" if kind is list else "mapping"
    if not isinstance(data.get(key), kind):
        raise ReplayError(f"{path}: not a {what} file (no {key!r} {shape})")
    items = data[key] if kind is list else list(data[key].values())
    bad = next((i for i, item in enumerate(items) if not isinstance(item, dict)), None)
    if bad is not None:
        name = bad if kind is list else repr(list(data[key])[bad])
        raise ReplayError(f"{path}: not a {what} file ({key} {name} is not an object)")
    return data


def load_campaign(folder: Path) -> dict[str, Any]:
    return load_document(folder / "campaign.json", "episodes", list, "campaign")


def episode_folder(
    folder: Path, k: int, summary: dict[str, Any], others: Iterable[str] = ()
) -> Path | None:
    """The run folder of the k-th episode (``epKKK_seedS``), None when it is missing; another
    ``ep*_seedS`` folder stands in unless it is one of ``others`` (the other episodes' own
    folders: two episodes of one seed, different scenarios)."""
    seed = summary.get("seed")
    exact = folder / f"ep{k:03d}_seed{seed}"
    if (exact / "trace.jsonl").exists():
        return exact
    taken = set(others)
    found = [
        p.parent
        for p in sorted(folder.glob(f"ep*_seed{seed}/trace.jsonl"))
        if p.parent.name not in taken
    ]
    return found[0] if found else None


def _outcomes(episodes: list[dict[str, Any]]) -> str:
    counts = Counter(e.get("outcome", "?") for e in episodes)
    n = max(len(episodes), 1)
    rows = [(k, v, f"{100 * v / n:.0f} %") for k, v in counts.most_common()]
    return "<h2>Outcomes</h2>" + html.table(("outcome", "episodes", "share"), rows)


def _infractions(episodes: list[dict[str, Any]]) -> str:
    rows: list[tuple[str, Any]] = []
    for kind in ("vehicle", "pedestrian", "cyclist", "static", "total"):
        rows.append(
            (f"collisions: {kind}", sum((e.get("collisions") or {}).get(kind, 0) for e in episodes))
        )
    rows += [(label, sum(e.get(key, 0) for e in episodes)) for label, key in _INFRACTIONS]
    scores = [e.get("driving_score", 0.0) for e in episodes]
    rows += [
        ("mean driving score", fmt(statistics.fmean(scores)) if scores else "-"),
        (
            "mean route completion",
            fmt(statistics.fmean(e.get("route_completion", 0.0) for e in episodes))
            if episodes
            else "-",
        ),
        ("distance [m]", fmt(sum(e.get("distance_m", 0.0) for e in episodes), 1)),
    ]
    return "<h2>Infractions (totals)</h2>" + html.kv_table(rows)


def _scores(episodes: list[dict[str, Any]]) -> str:
    scores = [float(e.get("driving_score", 0.0)) for e in episodes]
    return "<h2>Driving score</h2>" + html.figure(
        plots.score_histogram(scores),
        PLOT_ALTS["scores"],
        f"driving score of {len(scores)} episode(s) in bins of 0.05; dashed: the mean.",
        cls="plot",
    )


def _by_weather(episodes: list[dict[str, Any]]) -> tuple[dict[str, dict[int, float]], Counter]:
    per: dict[str, Counter] = {}
    n: Counter = Counter()
    total: Counter = Counter()
    for e in episodes:
        w = str(e.get("weather", "?"))
        n[w] += 1
        fired = {int(k): v for k, v in (e.get("rule_triggers") or {}).items()}
        per.setdefault(w, Counter()).update(fired)
        total.update(fired)
    table = {w: {r: c / n[w] for r, c in per[w].items()} for w in sorted(per)}
    return table, total


def _rules(episodes: list[dict[str, Any]]) -> str:
    table, total = _by_weather(episodes)
    head = "<h2>Rule triggers by weather</h2>"
    if not total:
        return head + html.note("no rule fired in any episode")
    ids = [r for r, _ in total.most_common(TOP_RULES)]
    plot = html.figure(
        plots.weather_heatmap(table, ids),
        PLOT_ALTS["weather"],
        f"the {len(ids)} most triggered rules: mean ticks fired per episode of each weather "
        "preset (episodes per preset differ).",
        cls="plot",
    )
    rows = [(r, total[r], *describe(r)) for r in ids]
    header = ("rule", "ticks fired", "category", "action", "rationale")
    return head + plot + html.table(header, rows)


def _episode_rows(folder: Path, out: Path, episodes: list[dict[str, Any]], **kw: Any) -> str:
    rows = []
    own = [f"ep{k:03d}_seed{e.get('seed')}" for k, e in enumerate(episodes)]
    for k, e in enumerate(episodes):
        run_dir = episode_folder(folder, k, e, own[:k] + own[k + 1 :])
        if run_dir is None:
            link = "run folder missing"
        else:
            page = write_episode_report(run_dir, **kw)
            href = Path(os.path.relpath(page, out.parent)).as_posix()
            link = f'<a href="{html.esc(href)}">{html.esc(run_dir.name)}</a>'
        col = e.get("collisions") or {}
        rows.append(
            (
                k,
                e.get("seed", "?"),
                e.get("scenario", "?"),
                e.get("weather", "?"),
                e.get("outcome", "?"),
                fmt(e.get("distance_m"), 1),
                col.get("total", 0),
                e.get("red_light_violations", 0),
                e.get("crosswalk_yield_failures", 0),
                fmt(e.get("driving_score")),
                link,
            )
        )
    header = (
        "#",
        "seed",
        "scenario",
        "weather",
        "outcome",
        "m",
        "collisions",
        "red light",
        "crosswalk",
        "score",
        "report",
    )
    return "<h2>Episodes</h2>" + html.table(header, rows, raw_cols=(10,))


def write_campaign_report(
    campaign_dir: Path,
    out: Path | None = None,
    *,
    frames: bool = True,
    animate: bool = True,
    warn: Callable[[str], None] | None = None,
) -> Path:
    """Write the campaign page (default ``campaign_dir/report.html``) and every episode's report;
    ``warn`` gets the notice of each unfinished episode."""
    folder = Path(campaign_dir)
    if not folder.is_dir():
        raise ReplayError(f"no such campaign folder: {folder}")
    episodes = load_campaign(folder)["episodes"]
    out = Path(out) if out else folder / "report.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    scenarios = sorted({str(e.get("scenario", "?")) for e in episodes})
    title = f"campaign {', '.join(scenarios)} · {len(episodes)} episodes"
    sections = [
        _outcomes(episodes),
        _infractions(episodes),
        _scores(episodes),
        _rules(episodes),
        _episode_rows(folder, out, episodes, frames=frames, animate=animate, warn=warn),
    ]
    out.write_text(html.page(title, str(folder), sections), encoding="utf-8")
    return out
