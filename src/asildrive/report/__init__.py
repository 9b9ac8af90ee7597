"""HTML reports of recorded runs, campaigns and benchmarks: one self-contained file each.

``write_report(folder)`` picks the kind: a benchmark folder (``benchmark.json``, from
``asildrive benchmark``: drivers side by side, paired differences, score by weather and light,
infractions per km, each driver's worst episode), a campaign folder (``campaign.json``) or a run
folder (``trace.jsonl``). Plots are matplotlib PNGs, frames and the animation come from
``asildrive.replay.render`` / ``asildrive.replay.animate``; everything is embedded as data URIs.
"""

from __future__ import annotations

from asildrive.report.api import write_report
from asildrive.report.benchmark import write_benchmark_report
from asildrive.report.campaign import write_campaign_report
from asildrive.report.episode import write_episode_report

__all__ = [
    "write_benchmark_report",
    "write_campaign_report",
    "write_episode_report",
    "write_report",
]
