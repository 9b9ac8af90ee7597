"""The lineage of reward versions: shipped ``v0`` ... ``v3`` plus the approved ones.

Every version names its parent; the lineage is the tree those links make. ``v1`` is one round
below ``v0``, so is ``v0.r1``; the replay provider serves the recording of a version's round.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from asildrive.refinement.errors import RefineError
from asildrive.rl.rewards.version import (
    RewardVersion,
    RewardVersionError,
    is_shipped,
    load_version,
    version_names,
)

MAX_DEPTH = 100


def ancestors(version: RewardVersion, search: Sequence[Path]) -> list[RewardVersion]:
    """``version``, its parent, ... up to a version without a parent (or one not found)."""
    chain = [version]
    while chain[-1].parent:
        if len(chain) > MAX_DEPTH or chain[-1].parent in {v.name for v in chain}:
            raise RefineError(f"reward version {version.name!r} has a cyclic lineage")
        try:
            chain.append(load_version(chain[-1].parent, search))
        except RewardVersionError:
            break  # a parent given by path, not by name: the chain ends here
    return chain


def round_of(version: RewardVersion, search: Sequence[Path]) -> int:
    """The refinement round that critiques ``version``: 1 for ``v0``, 2 for ``v1`` or ``v0.r1``."""
    return len(ancestors(version, search))


def all_versions(search: Sequence[Path]) -> list[RewardVersion]:
    return [load_version(name, search) for name in version_names(search)]


def history(search: Sequence[Path]) -> dict[str, Any]:
    """The lineage as chains (root to leaf) and one row per version."""
    versions = all_versions(search)
    children = {v.parent for v in versions if v.parent}
    chains = [
        [v.name for v in reversed(ancestors(leaf, search))]
        for leaf in versions
        if leaf.name not in children
    ]
    return {"chains": sorted(chains), "versions": [_row(v) for v in versions]}


def _row(v: RewardVersion) -> dict[str, Any]:
    p = v.provenance
    return {
        "version": v.name,
        "parent": v.parent,
        "shipped": is_shipped(Path(v.source)),
        "source": p.get("source", ""),
        "provider": p.get("provider", ""),
        "model": p.get("model", ""),
        "reviewer": p.get("reviewer", p.get("reviewed", "")),
        "reviewed_at": p.get("reviewed_at", ""),
        "groups": dict(v.groups),
        "file": v.source,
    }
