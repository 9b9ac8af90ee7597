"""Reward versions as data: load, validate, evaluate.

A version that changes only weights or parameters needs no code: copy a YAML file, edit it, and
point ``--reward`` at it (by name for the shipped ``v0`` ... ``v3``, or by path). Versions
approved by ``asildrive refine review`` live in a user folder (``reward_versions/`` by default)
and are found by name when that folder is searched; the shipped versions stay read-only.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from asildrive.errors import UserError
from asildrive.rl.rewards.terms import GROUPS, TERMS, StepContext
from asildrive.serialization import read_text

KEYS = ("version", "parent", "description", "groups", "terms", "provenance")


class RewardVersionError(UserError):
    """A reward version that cannot be used: one line naming the file and the choices."""


ORIGINS = ("paper", "ours")  # a term Appendix B names, or one where the paper is silent
TERM_KEYS = ("term", "weight", "params", "origin")


@dataclasses.dataclass(frozen=True)
class TermSpec:
    name: str
    group: str
    weight: float
    params: Mapping[str, float]
    origin: str = "ours"


@dataclasses.dataclass(frozen=True)
class RewardVersion:
    name: str
    parent: str | None
    description: str
    groups: Mapping[str, float]
    terms: tuple[TermSpec, ...]
    provenance: Mapping[str, Any]
    source: str

    def breakdown(self, ctx: StepContext) -> dict[str, float]:
        """Each term's weighted contribution (group weight x term weight x value)."""
        return {
            t.name: self.groups[t.group] * t.weight * TERMS[t.name][1](ctx, **t.params)
            for t in self.terms
        }

    def reward(self, ctx: StepContext) -> float:
        return sum(self.breakdown(ctx).values())

    def group_totals(self, ctx: StepContext) -> dict[str, float]:
        totals = dict.fromkeys(GROUPS, 0.0)
        for t, value in zip(self.terms, self.breakdown(ctx).values(), strict=True):
            totals[t.group] += value
        return totals


def versions_dir() -> Path:
    return Path(str(resources.files("asildrive.rl.rewards") / "versions"))


_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")


def version_names(search: Sequence[Path] = ()) -> list[str]:
    """The shipped versions' names, then those in the ``search`` folders."""
    names = sorted(p.stem for p in versions_dir().glob("*.yaml"))
    for folder in search:
        names += sorted(p.stem for p in Path(folder).glob("*.yaml") if p.stem not in names)
    return names


def version_file(name_or_path: str, search: Sequence[Path] = ()) -> Path:
    """The YAML file of a version: a ``.yaml`` path, a shipped name, or a name in ``search``."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        if not path.exists():
            raise RewardVersionError(f"no such reward version file: {path}")
        return path
    if _NAME.fullmatch(name_or_path):
        for folder in (versions_dir(), *search):
            candidate = Path(folder) / f"{name_or_path}.yaml"
            if candidate.is_file():
                return candidate
    raise RewardVersionError(
        f"unknown reward version {name_or_path!r} (choose from: "
        f"{', '.join(version_names(search))}, or a .yaml file)"
    )


def is_shipped(path: Path) -> bool:
    """Whether ``path`` is one of the package's read-only versions."""
    return Path(path).resolve().parent == versions_dir().resolve()


def load_version(name_or_path: str, search: Sequence[Path] = ()) -> RewardVersion:
    """A shipped version by name (``v0`` ... ``v3``), a name in ``search``, or a YAML file."""
    return parse_version(version_file(name_or_path, search))


def parse_version(path: Path) -> RewardVersion:
    text = read_text(path, RewardVersionError)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "?"
        raise RewardVersionError(f"{path}{line}: malformed YAML: {problem}") from None
    if data is None:
        raise RewardVersionError(f"{path}: empty file, not a reward version")
    try:
        return _version(data, str(path))
    except RewardVersionError as exc:
        raise RewardVersionError(f"{path}: {exc}") from None


def _version(d: Any, source: str) -> RewardVersion:
    if not isinstance(d, Mapping):
        raise RewardVersionError(f"a reward version is a mapping with keys: {', '.join(KEYS)}")
    unknown = [k for k in d if k not in KEYS]
    if unknown:
        raise RewardVersionError(f"unknown key {unknown[0]!r} (valid: {', '.join(KEYS)})")
    groups = _groups(d.get("groups"))
    terms = tuple(_term(t) for t in d.get("terms") or ())
    if not terms:
        raise RewardVersionError("a reward version needs at least one term")
    return RewardVersion(
        str(d.get("version", Path(source).stem)),
        d.get("parent"),
        str(d.get("description", "")),
        groups,
        terms,
        dict(d.get("provenance") or {}),
        source,
    )


def _groups(raw: Any) -> dict[str, float]:
    if not isinstance(raw, Mapping) or set(raw) != set(GROUPS):
        raise RewardVersionError(f"groups must give a weight to each of: {', '.join(GROUPS)}")
    return {g: _number(raw[g], f"groups.{g}") for g in GROUPS}


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RewardVersionError(f"{what} must be a number, got {value!r}")
    return float(value)


def _term(raw: Any) -> TermSpec:
    if not isinstance(raw, Mapping) or raw.get("term") not in TERMS:
        name = raw.get("term") if isinstance(raw, Mapping) else raw
        raise RewardVersionError(
            f"unknown reward term {name!r} (choose from: {', '.join(sorted(TERMS))})"
        )
    name = raw["term"]
    group, func = TERMS[name]
    unknown = [k for k in raw if k not in TERM_KEYS]
    if unknown:
        raise RewardVersionError(
            f"term {name!r} has an unknown key {unknown[0]!r} (valid: {', '.join(TERM_KEYS)})"
        )
    origin = raw.get("origin", "ours")
    if origin not in ORIGINS:
        raise RewardVersionError(
            f"term {name!r}: unknown origin {origin!r} (choose from: {', '.join(ORIGINS)})"
        )
    allowed = [p for p in inspect.signature(func).parameters if p != "c"]
    params = dict(raw.get("params") or {})
    for key, value in params.items():
        if key not in allowed:
            raise RewardVersionError(
                f"term {name!r} has no parameter {key!r} (takes: {', '.join(allowed) or '-'})"
            )
        params[key] = _number(value, f"{name}.{key}")
    weight = _number(raw.get("weight", 1.0), f"{name}.weight")
    return TermSpec(name, group, weight, params, origin)
