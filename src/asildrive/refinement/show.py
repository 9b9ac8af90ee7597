"""What the refinement commands print (rich): a review, the lineage, a loop round, rule mapping."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from rich.console import Console
from rich.table import Table

if TYPE_CHECKING:
    from asildrive.refinement.loop import Round
    from asildrive.refinement.review import Review
    from asildrive.refinement.rulegen import Mapped


def review(r: Review, out: Console) -> None:
    """The proposed change against the parent version, and the notes."""
    p, c = r.proposal, r.critique
    parent = p.get("parent") or {}
    sha = str((p.get("prompt") or {}).get("sha256", ""))[:12]
    out.print(
        f"proposal {r.path}: critique of {r.parent.name} (round {parent.get('round')}) by "
        f"{p.get('provider')}, {p.get('model')}; prompt sha256 {sha}",
        markup=False,
        soft_wrap=True,
    )
    if c.worst_problem:
        out.print(f"worst problem: {c.worst_problem}", markup=False, soft_wrap=True)
    if c.root_cause:
        out.print(f"root cause: {c.root_cause}", markup=False, soft_wrap=True)
    table = Table("group", r.parent.name, "proposed", "change", title="group weights")
    for group, old, new in r.weight_rows():
        table.add_row(group, f"{old:.2f}", f"{new:.2f}", _delta(new - old))
    out.print(table)
    params = r.param_rows()
    if params:
        ptable = Table("term", "parameter", r.parent.name, "proposed", title="parameters")
        for term, key, old, new in params:
            ptable.add_row(term, key, f"{old:g}", f"{new:g}")
        out.print(ptable)
    else:
        out.print("parameters: no change proposed")
    _notes(r, out)


def _notes(r: Review, out: Console) -> None:
    c = r.critique
    if c.priority_fixes:
        out.print(
            "priority fixes (notes for the engineer: structural changes need code and are "
            "not applied):"
        )
        for n, fix in enumerate(c.priority_fixes, 1):
            out.print(f"  {n}. {fix}", markup=False, soft_wrap=True)
    if c.summary:
        out.print(f"summary: {c.summary}", markup=False, soft_wrap=True)
    rejected = [a for a in r.proposal.get("attempts", []) if "rejected" in a]
    for a in rejected:
        out.print(f"rejected attempt {a['attempt']}: {a['rejected']}", markup=False, soft_wrap=True)


def _delta(d: float) -> str:
    return "=" if abs(d) < 5e-9 else f"{d:+.2f}"


def history(data: Mapping[str, Any], out: Console) -> None:
    """The chains ``v0 -> v1 -> ...`` and one row per version."""
    for chain in data["chains"]:
        out.print(" -> ".join(chain), markup=False, soft_wrap=True)
    table = Table("version", "parent", "source", "by", "reviewer", "when", "weights")
    for row in data["versions"]:
        by = row["model"] if not row["provider"] else f"{row['provider']}: {row['model']}"
        weights = " ".join(f"{w:.2f}" for w in row["groups"].values())
        table.add_row(
            row["version"],
            row["parent"] or "-",
            "shipped" if row["shipped"] else row["source"],
            by or "-",
            str(row["reviewer"] or "-"),
            str(row["reviewed_at"] or "-"),
            weights,
        )
    out.print(table)
    out.print("weights: lane_keeping smoothness curve_tracking safety progress")


def loop_round(r: Round, out: Console) -> None:
    if r.version is None:
        out.print(
            f"round {r.number}: rejected ({r.proposal}); the loop stops",
            markup=False,
            soft_wrap=True,
        )
        return
    table = Table("figure", "before", "after", title=f"round {r.number}: {r.version}")
    for name, before, after in r.figures:
        table.add_row(name, f"{before:.3f}", f"{after:.3f}")
    out.print(table)
    out.print(f"trained {r.version} into {r.train_dir}", markup=False, soft_wrap=True)


def mapped(m: Mapped, out: Console) -> None:
    table = Table("id", "name", "category", "action", title=f"kept {len(m.kept)} executable")
    for rule in m.kept:
        action = rule["action"]
        kind = action.get("type") if isinstance(action, Mapping) else action
        table.add_row(str(rule["id"]), str(rule["name"]), str(rule["category"]), str(kind))
    out.print(table)
    dropped = Table("name", "reason", title=f"dropped {len(m.dropped)}")
    for d in m.dropped:
        dropped.add_row(d.name, d.reason)
    out.print(dropped)
