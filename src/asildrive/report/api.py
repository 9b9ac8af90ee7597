"""The one entry point the CLI calls: a run, campaign or benchmark folder -> report.html."""

from __future__ import annotations

from pathlib import Path

from asildrive.replay.run import ReplayError


def write_report(folder: Path, out: Path | None = None) -> Path:
    """Write the report of a run, campaign or benchmark folder; returns the HTML file's path."""
    from asildrive.report.benchmark import write_benchmark_report
    from asildrive.report.campaign import write_campaign_report
    from asildrive.report.episode import write_episode_report

    folder = Path(folder)
    if not folder.is_dir():
        raise ReplayError(f"no such run, campaign or benchmark folder: {folder}")
    if (folder / "benchmark.json").exists():
        return write_benchmark_report(folder, out)
    if (folder / "campaign.json").exists():
        return write_campaign_report(folder, out)
    if (folder / "trace.jsonl").exists():
        return write_episode_report(folder, out)
    raise ReplayError(
        f"{folder} is not a run folder (no trace.jsonl), a campaign folder (no campaign.json) "
        "nor a benchmark folder (no benchmark.json)"
    )
