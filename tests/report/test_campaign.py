"""The campaign page: outcomes, infractions, plots, and a working link to every episode."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from asildrive.report import write_campaign_report
from asildrive.report.campaign import PLOT_ALTS, episode_folder


def _links(page: str) -> list[str]:
    return re.findall(r'<a href="([^"]+)">', page)


def _episodes(folder: Path) -> list[dict]:
    return json.loads((folder / "campaign.json").read_text())["episodes"]


def test_links_every_episode_and_each_target_exists(campaign_copy: Path) -> None:
    out = write_campaign_report(campaign_copy, animate=False)
    assert out == campaign_copy / "report.html"
    links = _links(out.read_text())
    episodes = _episodes(campaign_copy)
    assert len(links) == len(episodes)
    for k, e in enumerate(episodes):
        assert links[k] == f"ep{k:03d}_seed{e['seed']}/report.html"
        assert (out.parent / links[k]).is_file()


def test_links_resolve_from_another_out_folder(campaign_copy: Path, tmp_path: Path) -> None:
    out = write_campaign_report(campaign_copy, tmp_path / "pages" / "c.html", frames=False)
    for href in _links(out.read_text()):
        assert not href.startswith("/")
        assert (out.parent / href).resolve().is_file()


def test_aggregate_figures_and_plots(campaign_copy: Path) -> None:
    page = write_campaign_report(campaign_copy, frames=False, animate=False).read_text()
    episodes = _episodes(campaign_copy)
    assert f"<title>campaign heavy_rain, random · {len(episodes)} episodes</title>" in page
    for outcome in {e["outcome"] for e in episodes}:
        assert f"<td>{outcome}</td>" in page
    for e in episodes:
        assert f"<td>{e['driving_score']:.3f}</td>" in page
    total = sum(e["collisions"]["total"] for e in episodes)
    assert f'<th>collisions: total</th><td class="num">{total}</td>' in page
    for alt in PLOT_ALTS.values():
        assert len(re.findall(f'alt="{alt}" src="data:image/png;base64,', page)) == 1
    assert "http://" not in page and "https://" not in page


def test_a_missing_episode_folder_is_shown_not_fatal(campaign_copy: Path) -> None:
    first = _episodes(campaign_copy)[0]
    shutil.rmtree(episode_folder(campaign_copy, 0, first))
    page = write_campaign_report(campaign_copy, frames=False, animate=False).read_text()
    assert "<td>run folder missing</td>" in page
    assert len(_links(page)) == len(_episodes(campaign_copy)) - 1
