"""The benchmark page: every driver and pair with the figures of benchmark.json, the plots as
embedded images, each driver's worst episode with a key frame and working links, notes for
what is missing, and one line for a broken benchmark.json."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.replay.run import ReplayError
from asildrive.report import write_benchmark_report, write_report
from asildrive.report.benchmark import (
    CASCADE,
    INTERVALS,
    KIND_LABELS,
    PLOT_ALTS,
    episode_rows,
    pct,
    score_groups,
)


def _doc(folder: Path) -> dict:
    return json.loads((folder / "benchmark.json").read_text())


def _links(page: str) -> list[str]:
    return re.findall(r'<a href="([^"]+)">', page)


def _page(folder: Path, out: Path | None = None, frames: bool = False) -> str:
    return write_benchmark_report(folder, out, frames=frames, animate=False).read_text()


def test_every_driver_and_pair_with_the_figures_of_benchmark_json(benchmark_copy: Path) -> None:
    page = _page(benchmark_copy)
    doc = _doc(benchmark_copy)
    drivers = doc["drivers"]
    assert len(drivers) == 2 and len(doc["pairs"]) == 1
    assert f"<title>benchmark {', '.join(drivers)} · 1 routes x 1 seeds</title>" in page
    for name, d in drivers.items():
        assert f"<th>{name}</th>" in page
        ds = d["driving_score"]
        lo, hi = ds["ci95"]
        assert f"<td>{ds['mean']:.2f} [{lo:.2f}, {hi:.2f}]</td>" in page
        for _label, key, digits in INTERVALS:
            entry = d[key]
            lo, hi = entry["ci95"]
            assert f"<td>{entry['mean']:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]</td>" in page
        for kind in KIND_LABELS:
            rate, count = d["infractions_per_km"][kind], d["infractions"][kind]
            assert f"<td>{rate:.3f} ({count})</td>" in page
        assert f"<td>{d['collisions_at_fault']}</td>" in page
        assert f"<td>{d['speed_ratio_to_background']:.3f}</td>" in page
        outcomes = ", ".join(f"{k} {v}" for k, v in d["outcomes"].items())
        assert f"<td>{outcomes}</td>" in page

    def verdict(v: str) -> str:
        cls = {"better": "good", "worse": "bad"}.get(v)
        return f'<td><span class="{cls}">{v}</span></td>' if cls else f"<td>{v}</td>"

    for name, p in doc["pairs"].items():
        (lo, hi), q = p["ci95"], p["lb21"]
        row = (
            f"<td>{name}</td><td>{p['driving_score_difference']:.2f}</td>"
            f"<td>[{lo:.2f}, {hi:.2f}]</td>{verdict(p['verdict'])}"
            f"<td>{q['driving_score_difference']:.2f}</td>"
            f"<td>[{q['ci95'][0]:.2f}, {q['ci95'][1]:.2f}]</td>{verdict(q['verdict'])}"
            f"<td>{p['routes']}</td>"
        )
        assert row in page
    assert "By weather: the first driver against the others" in page
    assert "http://" not in page and "https://" not in page


def _without_worst(folder: Path) -> dict:
    """benchmark.json without its worst episodes (their reports are slow to draw)."""
    doc = _doc(folder)
    del doc["worst"]
    (folder / "benchmark.json").write_text(json.dumps(doc))
    return doc


def test_where_the_time_goes_has_each_drivers_shares(benchmark_copy: Path) -> None:
    drivers = _without_worst(benchmark_copy)["drivers"]
    page = _page(benchmark_copy)
    assert page.count("<h2>Where the time goes</h2>") == 1
    cells = "".join("<td>100.0</td>" for _ in drivers)
    assert f"<tr><td>driver % of ticks</td>{cells}</tr>" in page  # the baselines decide alone
    for name, d in drivers.items():
        t = d["decisions"]
        assert t["episodes"] == 1 and t["by_cascade"] == {"driver": 1.0}
        standing = f"{100.0 * t['standing_share']:.1f}"
        assert f"<h3>{name}: top reasons</h3>" in page
        short = pct(t["top_by_ticks"][0].get("short_of_background_share"))
        row = (
            f"<tr><td>driver</td><td>100.0</td><td>{standing}</td><td>100.0</td>"
            f"<td>{short}</td></tr>"
        )
        assert row in page


def _reasons(prefix: str, ticks: list[int], lost: list[float]) -> list[dict]:
    return [
        {
            "reason": f"{prefix}{k}",
            "ticks": n,
            "tick_share": n / 100,
            "standing_share": n / 200,
            "speed_lost_kmh_s": v,
            "speed_lost_share": v / 100,
        }
        for k, (n, v) in enumerate(zip(ticks, lost, strict=True))
    ]


def test_where_the_time_goes_lists_the_top_reasons_by_ticks_then_by_speed_lost(
    benchmark_copy: Path,
) -> None:
    doc = _without_worst(benchmark_copy)
    shown, bare = list(doc["drivers"])
    by_ticks = _reasons("fusion:rule ", [30, 20, 15, 10, 8, 7, 5], [1, 2, 3, 4, 5, 6, 7])
    by_lost = _reasons("emergency:k", [1, 1], [40.0, 30.0]) + by_ticks[:4]
    doc["drivers"][shown]["decisions"] = {
        "episodes": 3,
        "ticks": 100,
        "by_cascade": {"fusion": 0.95, "emergency": 0.02, "veto": 0.03},
        "standing_share": 0.25,
        "speed_lost_kmh_s": 100.0,
        "top_by_ticks": by_ticks,
        "top_by_speed_lost": by_lost,
        "top_by_short_of_background": [
            {**by_ticks[0], "short_of_background_share": 0.2},
            {**by_lost[0], "reason": "emergency:s0", "short_of_background_share": 0.1},
        ],
    }
    del doc["drivers"][bare]["decisions"]
    (benchmark_copy / "benchmark.json").write_text(json.dumps(doc))
    page = _page(benchmark_copy)
    assert f"no decision breakdown for {bare}" in page
    assert f"<h3>{bare}: top reasons</h3>" not in page
    start = page.index(f"<h3>{shown}: top reasons</h3>")
    table = page[start : page.index("</table>", start)]
    rows = re.findall(r"<tr><td>([^<]+)</td>", table)
    # the five with the most ticks, then the two of the top-five by speed lost not among them,
    # then the one furthest short of the background not among those
    top = [f"fusion:rule {k}" for k in range(5)] + ["emergency:k0", "emergency:k1"]
    assert rows == [*top, "emergency:s0"]
    assert (
        "<tr><td>fusion:rule 0</td><td>30.0</td><td>15.0</td><td>1.0</td><td>-</td></tr>" in table
    )
    assert "<tr><td>emergency:k0</td><td>1.0</td><td>0.5</td><td>40.0</td><td>-</td></tr>" in table
    assert "<tr><td>emergency:s0</td><td>1.0</td><td>0.5</td><td>40.0</td><td>10.0</td>" in table
    # the cascade in its order, the steps no driver has left out; then standing
    steps = re.findall(r"<tr><td>(\w+) % of ticks</td>", page)
    assert steps == [s for s in CASCADE if s in ("emergency", "veto", "fusion")] + ["standing"]
    assert "<tr><td>standing % of ticks</td><td>25.0</td></tr>" in page
    for d in doc["drivers"].values():
        d.pop("decisions", None)
    (benchmark_copy / "benchmark.json").write_text(json.dumps(doc))  # from before the breakdown
    page = _page(benchmark_copy)
    assert "no decision breakdown in benchmark.json: no table of the time" in page
    assert "top reasons</h3>" not in page


def test_the_plots_are_embedded_images(benchmark_copy: Path) -> None:
    page = _page(benchmark_copy)
    for alt in PLOT_ALTS.values():
        assert len(re.findall(f'alt="{alt}" src="data:image/png;base64,', page)) == 1
    doc = _doc(benchmark_copy)
    rows, why = episode_rows(benchmark_copy)
    assert why == "" and len(rows) == 2
    groups = score_groups(rows, list(doc["drivers"]), "family")
    for name, d in doc["drivers"].items():  # the episodes' scores, as benchmark.json has them
        for family, mean in d["by_weather"].items():
            assert (mean is None) == (family not in groups[name])
            if mean is not None:
                assert groups[name][family][0] == pytest.approx(mean, abs=0.01)
                assert f"<td>{groups[name][family][0]:.2f} (1)</td>" in page


def test_weather_families_and_light() -> None:
    rows = [
        {"driver": "a", "weather": "ClearNoon", "driving_score": 0.5},
        {"driver": "a", "weather": "HardRainNoon", "driving_score": 0.2},
        {"driver": "a", "weather": "ClearNight", "driving_score": 0.9},
        {"driver": "a", "weather": "ClearSunset", "driving_score": 0.7},
        {"driver": "b", "weather": "NoSuchPreset", "driving_score": 0.1},
    ]
    families = score_groups(rows, ["a", "b"], "family")
    assert families["a"] == {"clear": (60.0, 2), "rain": (20.0, 1), "night": (90.0, 1)}
    assert families["b"] == {}
    light = score_groups(rows, ["a", "b"], "light")
    assert light["a"] == {"day": pytest.approx((140.0 / 3, 3)), "night": (90.0, 1)}


def test_worst_episodes_with_a_key_frame_and_links_that_resolve(
    benchmark_copy: Path, tmp_path: Path
) -> None:
    doc = _doc(benchmark_copy)
    page = _page(benchmark_copy, frames=True)
    links = _links(page)
    assert len(links) == 2 * len(doc["drivers"])
    for name, rel in doc["worst"].items():
        folder = benchmark_copy / rel
        assert f"{rel}/" in links and f"{rel}/report.html" in links
        summary = json.loads((folder / "summary.json").read_text())
        assert f"<h3>{name}</h3>" in page
        assert f"<td>{summary['route']['driving_score_20']:.2f}</td>" in page
        assert f"<td>{summary['route']['status']}</td>" in page
    for href in links:
        assert (benchmark_copy / href).exists()
    frames = re.findall(r'alt="frame at tick \d+" src="data:image/png;base64,', page)
    assert len(frames) == len(doc["worst"])
    collided = any(
        json.loads((benchmark_copy / rel / "summary.json").read_text())["route"]["collisions"]
        for rel in doc["worst"].values()
    )
    assert ("first infraction, collision_" in page) == collided
    elsewhere = _page(benchmark_copy, tmp_path / "pages" / "b.html")
    for href in _links(elsewhere):
        assert not href.startswith("/") and (tmp_path / "pages" / href).resolve().exists()


def test_missing_worst_folder_and_plot_input_are_notes(benchmark_copy: Path) -> None:
    doc = _doc(benchmark_copy)
    gone, kept = list(doc["worst"])
    shutil.rmtree(benchmark_copy / doc["worst"][gone])
    (benchmark_copy / "episodes.parquet").unlink()
    page = _page(benchmark_copy)
    assert f"worst episode of {gone}: folder {doc['worst'][gone]} is missing" in page
    assert "episodes.parquet is missing: no driving score by weather or light" in page
    assert len(_links(page)) == 2 and f"{doc['worst'][kept]}/" in _links(page)
    assert f'alt="{PLOT_ALTS["infractions"]}"' in page
    del doc["worst"]
    (benchmark_copy / "benchmark.json").write_text(json.dumps(doc))
    page = write_report(benchmark_copy)  # benchmark.json wins over the other kinds
    assert f"no worst episode of {kept} in benchmark.json" in page.read_text()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{not json", "benchmark.json:1: not a benchmark file: not valid JSON"),
        ("[]", "benchmark.json: not a benchmark file (a list, expected an object)"),
        ('{"drivers": {"stack": 1}}', "not a benchmark file (drivers 'stack' is not an object)"),
    ],
)
def test_a_broken_benchmark_json_is_one_line(tmp_path: Path, text: str, message: str) -> None:
    (tmp_path / "benchmark.json").write_text(text)
    (tmp_path / "campaign.json").write_text("{}")  # not looked at
    with pytest.raises(ReplayError) as exc:
        write_report(tmp_path)
    assert message in str(exc.value) and "\n" not in str(exc.value)
    assert str(tmp_path / "benchmark.json") in str(exc.value)
    result = CliRunner().invoke(app, ["report", str(tmp_path)])
    assert result.exit_code == 2 and message in result.output
    assert "Traceback" not in result.output
