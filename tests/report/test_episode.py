"""The episode report: summary figures, one image per plot, rule table, frames, self-contained."""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import sys
from pathlib import Path

import pytest

from asildrive.report import write_episode_report
from asildrive.report.episode import PLOT_ALTS, fmt
from asildrive.report.frames import MAX_FRAMES
from asildrive.report.rules import rule_texts

HAS_RENDERER = importlib.util.find_spec("asildrive.replay.render") is not None


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def _img_count(page: str, alt: str, mime: str = "image/png") -> int:
    return len(re.findall(f'<img[^>]*alt="{re.escape(alt)}"[^>]*src="data:{mime};base64,', page))


@pytest.fixture(scope="module")
def red_page(recorded, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    folder = tmp_path_factory.mktemp("page") / "red"
    shutil.copytree(recorded["red"], folder)
    return folder, write_episode_report(folder).read_text()


def test_writes_report_html_into_the_run_folder(run_copy) -> None:
    folder = run_copy("red")
    out = write_episode_report(folder)
    assert out == folder / "report.html"
    assert out.stat().st_size > 10_000


def test_title_and_summary_figures(red_page) -> None:
    folder, page = red_page
    s = _summary(folder)
    title = f"red_light_heavy_rain · seed 3 · {s['weather']} · {s['outcome']}"
    assert f"<title>{title}</title>" in page
    assert f"<td>{s['outcome']}</td>" in page
    assert f"<td>{fmt(s['driving_score'])}</td>" in page
    assert f"<td>{fmt(s['route_completion'])}</td>" in page
    for label in (
        "red-light violations",
        "crosswalk yield failures",
        "hazard",
        "deadline overruns",
        "tick latency p50 / p99 [ms]",
        "safe states [ticks]",
        "mean lane error [m]",
    ):
        assert f"<th>{label}</th>" in page


def test_one_png_per_plot(red_page) -> None:
    _, page = red_page
    for alt in PLOT_ALTS.values():
        assert _img_count(page, alt) == 1, alt
    assert page.count("<figcaption>(") == len(PLOT_ALTS)


def test_self_contained(red_page) -> None:
    _, page = red_page
    assert "http://" not in page and "https://" not in page
    assert "<link" not in page and "<script" not in page
    assert all(src.startswith("data:") for src in re.findall(r'src="([^"]*)"', page))


def test_rule_table_lists_every_fired_rule_with_its_rationale(red_page) -> None:
    folder, page = red_page
    fired = _summary(folder)["rule_triggers"]
    assert fired
    for rid, count in fired.items():
        rule = rule_texts()[int(rid)]
        assert f'<td class="num">{rid}</td><td class="num">{count}</td>' in page
        assert rule.rationale.replace("'", "&#x27;") in page


@pytest.mark.skipif(not HAS_RENDERER, reason="asildrive.replay.render not written yet")
def test_key_frames_and_animation(red_page) -> None:
    _, page = red_page
    frames = re.findall(r'<img alt="frame at tick \d+" src="data:image/png;base64,', page)
    assert 1 <= len(frames) <= MAX_FRAMES
    assert re.search(r"safe state normal -&gt; (degraded|minimal_risk|safe_stop)", page)
    assert _img_count(page, "animation of the run", "image/gif") == 1


@pytest.mark.skipif(not HAS_RENDERER, reason="asildrive.replay.render not written yet")
def test_an_event_gets_a_captioned_frame(run_copy) -> None:
    folder = run_copy("veto")
    lines = (folder / "trace.jsonl").read_text().splitlines()
    tick = json.loads(lines[40])
    tick["events"] = [{"kind": "red_light", "detail": "ran the red light", "other": "tl1"}]
    lines[40] = json.dumps(tick)
    (folder / "trace.jsonl").write_text("\n".join(lines) + "\n")
    page = write_episode_report(folder).read_text()
    assert f"tick {tick['tick']}, t = {tick['t']:.2f} s: red_light: ran the red light (tl1)" in page
    assert re.search(r"veto by \w+ \(ASIL [CD], conf [0-9.]+\): ", page)


def test_without_the_renderer_the_page_says_so(run_copy, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "asildrive.replay.render", None)
    monkeypatch.setitem(sys.modules, "asildrive.replay.animate", None)
    page = write_episode_report(run_copy("red")).read_text()
    assert "key frames skipped: the frame renderer is not available" in page
    assert "animation skipped: the animator is not available" in page
    assert _img_count(page, PLOT_ALTS["speed"]) == 1


def test_custom_out_path(run_copy, tmp_path: Path) -> None:
    out = write_episode_report(run_copy("red"), tmp_path / "sub" / "r.html", animate=False)
    assert out == tmp_path / "sub" / "r.html" and out.exists()
    assert "<h2>Animation</h2>" not in out.read_text()
