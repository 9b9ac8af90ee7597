"""The one entry point the CLI calls: a run, campaign or benchmark folder -> report.html."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from asildrive.replay.run import ReplayError


def write_report(
    folder: Path, out: Path | None = None, *, warn: Callable[[str], None] | None = None
) -> Path:
    """Write the report of a run, campaign or benchmark folder; returns the HTML file's path.
    ``warn`` gets one line for each unfinished run the report shows (a cut trace, no summary)."""
    from asildrive.report.benchmark import write_benchmark_report
    from asildrive.report.campaign import write_campaign_report
    from asildrive.report.episode import write_episode_report

    folder = Path(folder)
    if not folder.is_dir():
        raise ReplayError(f"no such run, campaign or benchmark folder: {folder}")
    if (folder / "benchmark.json").exists():
        return write_benchmark_report(folder, out, warn=warn)
    if (folder / "campaign.json").exists():
        return write_campaign_report(folder, out, warn=warn)
    if (folder / "trace.jsonl").exists():
        return write_episode_report(folder, out, warn=warn)
    if (folder / "jobs.json").exists():  # a batch that was stopped before its aggregate
        raise ReplayError(
            f"{folder} is a campaign or benchmark that did not finish (jobs.json, but no "
            "campaign.json nor benchmark.json): rerun the same command to resume it, or give "
            "one of its episode folders"
        )
    raise ReplayError(
        f"{folder} is not a run folder (no trace.jsonl), a campaign folder (no campaign.json) "
        "nor a benchmark folder (no benchmark.json)"
    )
