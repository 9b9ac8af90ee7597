"""Matplotlib plots (Agg, no pyplot state) rendered to PNG bytes."""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from asildrive.defaults import TICK_S
from asildrive.report.series import AGENTS, ODD_STATUSES, SAFE_STATES, TTC_CLIP_S, Series, runs

WIDTH_IN = 10.5
DPI = 100
_AGENT_COLORS = {
    "safety": "#c62828",
    "situation": "#ef6c00",
    "planning": "#1565c0",
    "behavior": "#2e7d32",
}


def new_figure(height_in: float, width_in: float = WIDTH_IN) -> Any:
    """A figure on the Agg canvas (matplotlib imported here: import cost)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def png(fig: Any) -> bytes:
    """PNG bytes of a figure, without the metadata chunk (no URL in the file)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def _events(ax: Any, s: Series) -> None:
    for n, (i, _ev) in enumerate(s.events):
        ax.axvline(s.t[i], color="#b00020", ls="--", lw=1.0, label="event" if n == 0 else None)


def _legend(ax: Any, *args: Any) -> None:
    """The legend above the axes, out of the data's way."""
    ax.legend(
        *args,
        loc="lower right",
        bbox_to_anchor=(1.0, 1.0),
        ncols=5,
        fontsize=8,
        frameon=False,
        borderaxespad=0.2,
    )


def _time_axis(ax: Any, s: Series) -> None:
    ax.set_xlabel("time [s]")
    if len(s.t):
        ax.set_xlim(float(np.nanmin(s.t)), float(np.nanmax(s.t)) + TICK_S)
    ax.grid(alpha=0.3)


def speed_plot(s: Series) -> bytes:
    """(a) ego speed and target speed, stop decisions shaded."""
    fig = new_figure(3.2)
    ax = fig.add_subplot()
    for n, (a, length) in enumerate(runs(s.stop)):
        ax.axvspan(
            s.t[a],
            s.t[a] + length * TICK_S,
            color="#ffcdd2",
            alpha=0.7,
            lw=0,
            label="stop decision" if n == 0 else None,
        )
    ax.plot(s.t, s.speed_kmh, color="#222", lw=1.6, label="ego speed")
    ax.plot(s.t, s.target_kmh, color="#1565c0", lw=1.2, ls="-", alpha=0.85, label="target speed")
    _events(ax, s)
    ax.set_ylabel("speed [km/h]")
    ax.set_ylim(bottom=0)
    _time_axis(ax, s)
    _legend(ax)
    return png(fig)


def risk_plot(s: Series) -> bytes:
    """(b) TTC (clipped) on the left axis, holistic risk and R_collision on the right."""
    from asildrive.agents.safety import SafetyConfig

    cfg = SafetyConfig()
    fig = new_figure(3.2)
    ax = fig.add_subplot()
    for tier, color in (
        (cfg.ttc_emergency_s, "#b00020"),
        (cfg.ttc_warning_s, "#ef6c00"),
        (cfg.ttc_caution_s, "#f9a825"),
    ):
        ax.axhline(tier, color=color, ls=":", lw=1)
    ax.plot(s.t, s.ttc_s, color="#222", lw=1.4, label=f"TTC (clipped at {TTC_CLIP_S:g} s)")
    ax.set_ylim(0, TTC_CLIP_S * 1.05)
    ax.set_ylabel("TTC [s]")
    _time_axis(ax, s)
    right = ax.twinx()
    right.plot(s.t, s.holistic_risk, color="#6a1b9a", lw=1.3, label="holistic risk")
    right.plot(s.t, s.r_collision, color="#c62828", lw=1.1, ls="--", label="R_collision")
    right.set_ylim(0, 1.05)
    right.set_ylabel("risk [0..1]")
    lines = ax.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    _legend(ax, lines[0] + more[0], lines[1] + more[1])
    return png(fig)


def weights_plot(s: Series) -> bytes:
    """(c) each agent's share of the fusion weight, stacked."""
    fig = new_figure(3.0)
    ax = fig.add_subplot()
    ys = [np.nan_to_num(s.shares[a]) for a in AGENTS]
    ax.stackplot(
        s.t, *ys, labels=[a for a in AGENTS], colors=[_AGENT_COLORS[a] for a in AGENTS], alpha=0.8
    )
    ax.set_ylim(0, 1)
    ax.set_ylabel("weight share")
    _time_axis(ax, s)
    _legend(ax)
    return png(fig)


def _levels(values: Sequence[str], names: Sequence[str]) -> np.ndarray:
    index = {n: i for i, n in enumerate(names)}
    return np.array([index.get(v, np.nan) for v in values], dtype=float)


def states_plot(s: Series) -> bytes:
    """(d) safe state and ODD status over time, as step plots of their 4 levels."""
    fig = new_figure(3.6)
    top, bottom = fig.subplots(2, 1, sharex=True)
    for ax, values, names, color, title in (
        (top, s.safe_state, SAFE_STATES, "#c62828", "safe state"),
        (bottom, s.odd_status, ODD_STATUSES, "#1565c0", "ODD status"),
    ):
        ax.step(s.t, _levels(values, names), where="post", color=color, lw=1.6)
        ax.set_yticks(range(len(names)), names, fontsize=8)
        ax.set_ylim(-0.4, len(names) - 0.6)
        ax.set_title(title, fontsize=9, loc="left")
        _time_axis(ax, s)
    top.set_xlabel("")
    return png(fig)


def rules_plot(s: Series, ids: Sequence[int]) -> bytes:
    """(e) one row per fired rule id, a bar where it was triggered."""
    fig = new_figure(max(1.6, 0.5 + 0.2 * len(ids)))
    ax = fig.add_subplot()
    row = {rid: n for n, rid in enumerate(ids)}
    masks = np.zeros((len(ids), len(s.rules)), dtype=bool)
    for i, fired in enumerate(s.rules):
        for rid in fired:
            if rid in row:
                masks[row[rid], i] = True
    for n, mask in enumerate(masks):
        spans = [(s.t[a], length * TICK_S) for a, length in runs(mask)]
        ax.broken_barh(spans, (n - 0.35, 0.7), color="#37474f")
    _events(ax, s)
    ax.set_yticks(range(len(ids)), [str(r) for r in ids], fontsize=7)
    ax.set_ylim(len(ids) - 0.5, -0.5)
    ax.set_axisbelow(True)
    ax.set_ylabel("rule id")
    _time_axis(ax, s)
    return png(fig)


def score_histogram(scores: Sequence[float]) -> bytes:
    """Driving-score distribution of a campaign."""
    fig = new_figure(3.0, 7.0)
    ax = fig.add_subplot()
    ax.hist(scores, bins=np.linspace(0, 1, 21), color="#1565c0", edgecolor="white")
    if scores:
        mean = float(np.mean(scores))
        ax.axvline(mean, color="#b00020", ls="--", label=f"mean {mean:.3f}")
        ax.legend(fontsize=8)
    from matplotlib.ticker import MaxNLocator

    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlim(0, 1)
    ax.set_xlabel("driving score")
    ax.set_ylabel("episodes")
    ax.grid(alpha=0.3)
    return png(fig)


def weather_heatmap(table: Mapping[str, Mapping[int, float]], ids: Sequence[int]) -> bytes:
    """Rows: weather presets, columns: rule ids, cells: trigger ticks per episode."""
    weathers = list(table)
    grid = np.array([[table[w].get(r, 0.0) for r in ids] for w in weathers], dtype=float)
    fig = new_figure(1.2 + 0.45 * len(weathers))
    ax = fig.add_subplot()
    image = ax.imshow(grid, aspect="auto", cmap="Blues")
    ax.set_xticks(range(len(ids)), [str(r) for r in ids], fontsize=8)
    ax.set_yticks(range(len(weathers)), weathers, fontsize=8)
    ax.set_xlabel("rule id")
    top = grid.max() if grid.size else 0
    for (y, x), v in np.ndenumerate(grid):
        if v:
            ax.text(
                x,
                y,
                f"{v:.0f}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if v > 0.6 * top else "#222",
            )
    fig.colorbar(image, ax=ax, label="ticks / episode", fraction=0.03)
    return png(fig)


def grouped_bars(
    groups: Sequence[str],
    bars: Mapping[str, Sequence[float | None]],
    ylabel: str,
    top: float | None = None,
) -> bytes:
    """One cluster per group, one bar per series in it (a missing value: "n/a" on the axis)."""
    fig = new_figure(3.2 if len(groups) < 6 else 3.8)
    ax = fig.add_subplot()
    width = 0.8 / max(len(bars), 1)
    x = np.arange(len(groups))
    for n, (name, values) in enumerate(bars.items()):
        pos = x - 0.4 + width * (n + 0.5)
        heights = [np.nan if v is None else v for v in values]
        ax.bar(pos, heights, width, label=name, color=f"C{n}")
        for p, v in zip(pos, values, strict=True):
            text = "n/a" if v is None else f"{v:.3g}"
            ax.text(p, 0 if v is None else v, text, ha="center", va="bottom", fontsize=7)
    rotate = 25 if len(groups) > 5 else 0
    ax.set_xticks(x, list(groups), rotation=rotate, ha="right" if rotate else "center")
    ax.set_ylabel(ylabel)
    highest = max((v for vs in bars.values() for v in vs if v is not None), default=0.0)
    ax.set_ylim(0, top if top is not None else max(highest * 1.12, 1.0))
    ax.set_axisbelow(True)
    ax.grid(axis="y", alpha=0.3)
    _legend(ax)
    return png(fig)
