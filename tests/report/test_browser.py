"""The pages load in headless Chromium: title in the DOM, no console messages from the page."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from asildrive.report import write_benchmark_report, write_campaign_report, write_episode_report

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="chromium not installed: no headless-browser check of the report"
)


def _load(page: Path, profile: Path) -> tuple[str, list[str]]:
    """(dumped DOM, console lines from the page) of one headless load."""
    cmd = [
        str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
        "--no-first-run", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0",
        "--dump-dom", page.resolve().as_uri(),
    ]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    console = [
        line for line in done.stderr.splitlines()
        if "CONSOLE" in line and ("file://" in line or "Uncaught" in line)
    ]  # fmt: skip
    return done.stdout, console


def test_the_console_check_catches_a_page_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.html"
    bad.write_text("<title>bad</title><script>throw new Error('boom')</script>")
    _, console = _load(bad, tmp_path / "profile")
    assert any("Uncaught Error: boom" in line for line in console)


def test_episode_report_loads_cleanly(run_copy, tmp_path: Path) -> None:
    page = write_episode_report(run_copy("red"))
    dom, console = _load(page, tmp_path / "profile")
    title = re.search(r"<title>(.*?)</title>", page.read_text()).group(1)
    assert f"<title>{title}</title>" in dom and f"<h1>{title}</h1>" in dom
    assert console == []


def test_campaign_report_loads_cleanly(campaign_copy: Path, tmp_path: Path) -> None:
    page = write_campaign_report(campaign_copy, frames=False, animate=False)
    dom, console = _load(page, tmp_path / "profile")
    assert "<title>campaign " in dom and "<h2>Episodes</h2>" in dom
    assert console == []


def test_benchmark_report_loads_cleanly(benchmark_copy: Path, tmp_path: Path) -> None:
    page = write_benchmark_report(benchmark_copy, frames=False, animate=False)
    dom, console = _load(page, tmp_path / "profile")
    assert "<title>benchmark " in dom and "<h2>Drivers</h2>" in dom
    assert "<h2>Worst episodes</h2>" in dom
    assert console == []
