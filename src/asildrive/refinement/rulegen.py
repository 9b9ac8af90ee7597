"""``rules generate`` / ``rules accept``: candidate rules from an LLM, mapped to executable ones.

The prompt gives the rule schema, the perception fields (:mod:`asildrive.knowledge.fields`)
and the supported actions (:mod:`asildrive.knowledge.actions`). The mapper keeps a candidate
only if the rule checker accepts it against those registries: every field it reads is known
(observable), its action is supported (no horn, no flashing lights), its examples behave and it
repeats no rule of the base. Each dropped candidate is listed with the reason (paper, Section
4.2). ``accept`` merges reviewed candidates into the rule base after ``rules check`` passes on
the base plus the candidates, and checks the merged base again.
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from asildrive.knowledge.actions import ACTIONS, UNSUPPORTED_ACTIONS, parse_action
from asildrive.knowledge.expr import ConditionError, parse_condition
from asildrive.knowledge.fields import ENUM, FIELDS, valid_choices
from asildrive.knowledge.rules import (
    MAX_RULE_ID,
    REQUIRED_KEYS,
    Category,
    Rule,
    RuleProblem,
    Severity,
    check_rule_files,
)
from asildrive.refinement.ask import ATTEMPTS, ask
from asildrive.refinement.critique import load_json
from asildrive.refinement.errors import AnswerError, RefineError
from asildrive.refinement.prompt import Prompt
from asildrive.refinement.propose import now
from asildrive.refinement.providers.base import Provider, Request

CANDIDATE_KEYS = ("id", "name", "category", "condition", "action", "severity", "rationale")
CANDIDATE_KEYS += ("examples",)
MAX_CANDIDATES = 50


@dataclasses.dataclass(frozen=True)
class Dropped:
    name: str
    reason: str
    condition: str
    action: Any


@dataclasses.dataclass(frozen=True)
class Mapped:
    kept: tuple[dict[str, Any], ...]
    dropped: tuple[Dropped, ...]


class _DropError(Exception):
    """A candidate the mapper drops; the message is the reason."""


# --------------------------------------------------------------------------------- prompt


def rules_prompt(base: Sequence[Rule], category: str | None, count: int) -> Prompt:
    """The generation prompt: schema, fields, actions, and the base's rule names to avoid."""
    scope = f"the category {category}" if category else "any of: " + ", ".join(_categories())
    names = sorted(r.name for r in base if category is None or r.category.value == category)
    parts = (
        f"Generate {count} common-sense driving rules for the Safety agent of an automated "
        f"vehicle in a driving simulator, for {scope}.",
        "A condition is an expression over these perception fields only "
        "(name, type, unit: meaning):\n" + "\n".join(_field_line(f) for f in FIELDS.values()),
        "Operators: and, or, not, < <= > >= == !=, FIELD in ['a', 'b'], + - * /, abs(), min(), "
        "max(). Enum values are quoted strings.",
        "Actions (type: parameters, meaning):\n"
        + "\n".join(_action_line(k, s) for k, s in ACTIONS.items()),
        "Each rule is an object with keys: "
        + ", ".join(CANDIDATE_KEYS)
        + ". severity is one of "
        + ", ".join(s.value for s in Severity)
        + '; rationale is one line; examples is {"fires": [{field: value}], "quiet": '
        "[{field: value}]}, states on which the rule fires and stays quiet.",
        "The base already has these rules; do not repeat them: " + ", ".join(names),
        'Answer with one JSON object: {"rules": [ ... ]}.',
    )
    return Prompt(
        "You write driving rules as data. You answer with one JSON object and nothing else.",
        "\n\n".join(parts),
    )


def _categories() -> list[str]:
    return [c.value for c in Category]


def _field_line(f: Any) -> str:
    kind = f"enum {', '.join(valid_choices(f))}" if f.kind == ENUM else f.kind
    return f"- {f.name} ({kind}{', ' + f.unit if f.unit else ''}): {f.doc}"


def _action_line(kind: str, spec: Any) -> str:
    params = ", ".join(k if v is None else f"{k}={v}" for k, v in spec.params.items())
    return f"- {kind}: {params or '-'}; {spec.doc}"


# --------------------------------------------------------------------------------- generate


def parse_candidates(text: str) -> list[Any]:
    """The candidate list of an answer; the answer is rejected if it holds none."""
    data = load_json(text)
    items = data.get("rules") if isinstance(data, Mapping) else None
    if not isinstance(items, list) or not items:
        raise AnswerError('the answer must be {"rules": [ ... ]} with at least one rule')
    if len(items) > MAX_CANDIDATES:
        raise AnswerError(f"more than {MAX_CANDIDATES} candidate rules")
    return items


def generate(
    provider: Provider,
    base_files: Sequence[Path],
    *,
    category: str | None = None,
    count: int = 10,
    attempts: int = ATTEMPTS,
) -> tuple[Mapped, dict[str, Any]]:
    """Ask for candidates and map them; the mapping and the generation's provenance."""
    if category is not None and category not in _categories():
        raise RefineError(
            f"unknown category {category!r} (choose from: {', '.join(_categories())})"
        )
    base, problems = check_rule_files(base_files)
    if problems:
        raise RefineError(
            f"the rule base has problems (run 'asildrive rules check'): {problems[0]}"
        )
    prompt = rules_prompt(base, category, count)
    request = Request("rules", prompt.system, prompt.user, {"category": category})
    outcome = ask(provider, request, parse_candidates, attempts)
    if not outcome.ok:
        raise AnswerError(f"no valid answer from {provider.name}: {outcome.reasons()}")
    assert outcome.answer is not None
    model = outcome.answer.model
    info = {
        "provider": provider.name,
        "model": model,
        "prompt_sha256": prompt.sha256,
        "time": now(),
        "category": category,
        "recording": outcome.answer.meta.get("recording", ""),
        "rejected_attempts": [a["rejected"] for a in outcome.attempts if "rejected" in a],
    }
    return map_candidates(outcome.parsed, base, model), info


# --------------------------------------------------------------------------------- mapper


def map_candidates(items: Sequence[Any], base: Sequence[Rule], model: str) -> Mapped:
    """Keep the executable candidates (with free ids), drop the rest with the reason."""
    used = {r.id for r in base}
    meanings = {_meaning(r.tree, r.action): r.id for r in base}
    kept: list[dict[str, Any]] = []
    dropped: list[Dropped] = []
    for item in items:
        try:
            rule = _map_one(item, used, meanings, model)
        except _DropError as exc:
            raw = item if isinstance(item, Mapping) else {}
            name = str(raw.get("name") or raw.get("id") or "?")
            dropped.append(
                Dropped(name, str(exc), str(raw.get("condition", "")), raw.get("action"))
            )
            continue
        kept.append(rule)
    return Mapped(tuple(kept), tuple(dropped))


def _map_one(item: Any, used: set[int], meanings: dict[str, int], model: str) -> dict[str, Any]:
    if not isinstance(item, Mapping):
        raise _DropError("not a rule object")
    missing = [k for k in CANDIDATE_KEYS if k not in item and k != "id"]
    if missing:
        raise _DropError(f"missing key {missing[0]!r}")
    unknown = [k for k in item if k not in (*CANDIDATE_KEYS, "provenance")]
    if unknown:
        raise _DropError(f"unknown key {unknown[0]!r}")
    action = _action(item["action"])
    tree = _condition(item["condition"])
    meaning = _meaning(tree, action)
    if meaning in meanings:
        raise _DropError(f"same condition and action as rule {meanings[meaning]}")
    rule = {k: item[k] for k in CANDIDATE_KEYS if k != "id"}
    rule = {"id": _free_id(item.get("id"), used), **rule}
    rule["provenance"] = {"source": "llm", "model": model, "reviewed": "pending"}
    rule = {k: rule[k] for k in (*REQUIRED_KEYS[:1], "name", *REQUIRED_KEYS[1:])}
    problem = _check(rule)
    if problem:
        raise _DropError(problem)
    used.add(rule["id"])
    meanings[meaning] = rule["id"]
    return rule


def _action(raw: Any) -> Any:
    kind = raw.get("type") if isinstance(raw, Mapping) else raw
    if isinstance(kind, str) and kind in UNSUPPORTED_ACTIONS:
        raise _DropError(f"unsupported action {kind!r}: not executable in the simulator")
    action, problems = parse_action(raw)
    if problems:
        raise _DropError(f"action not executable: {problems[0]}")
    return action


def _condition(text: Any) -> Any:
    if not isinstance(text, str):
        raise _DropError("the condition must be a string")
    try:
        return parse_condition(text)
    except ConditionError as exc:
        if "unknown field" in str(exc):
            raise _DropError(f"unobservable condition: {exc} (not a perception field)") from None
        raise _DropError(f"malformed condition: {exc}") from None


def _meaning(tree: Any, action: Any) -> str:
    return tree.canonical() + "|" + action.canonical()


def _free_id(wanted: Any, used: set[int]) -> int:
    ok = isinstance(wanted, int) and not isinstance(wanted, bool)
    if ok and 1 <= wanted <= MAX_RULE_ID and wanted not in used:
        return wanted
    for n in range(max(used, default=0) + 1, MAX_RULE_ID + 1):
        if n not in used:
            return n
    for n in range(1, MAX_RULE_ID + 1):
        if n not in used:
            return n
    raise _DropError(f"no free rule id in 1..{MAX_RULE_ID}")


def _check(rule: Mapping[str, Any]) -> str | None:
    """The rule checker's first problem with ``rule`` alone (category, examples ...)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "candidate.yaml"
        path.write_text("rules:\n" + _dump([rule]), encoding="utf-8")
        _, problems = check_rule_files([path])
    return problems[0].message if problems else None


# --------------------------------------------------------------------------------- files


def write_candidates(mapped: Mapped, info: Mapping[str, Any], out: Path) -> Path:
    """The candidates file: a rule file (``rules check`` reads it) plus the dropped list."""
    header = (
        f"# Candidate rules from {info['provider']} ({info['model']}), {info['time']}.\n"
        f"# The mapper kept {len(mapped.kept)} of {len(mapped.kept) + len(mapped.dropped)}; "
        "the dropped ones are listed under 'dropped' with the reason.\n"
        "# Review: edit or delete rules, then 'asildrive rules check FILE' and "
        "'asildrive rules accept FILE'.\n"
    )
    dropped = [dataclasses.asdict(d) for d in mapped.dropped]
    body = yaml.safe_dump({"generated": dict(info)}, sort_keys=False, allow_unicode=True)
    body += ("rules:\n" + _dump(mapped.kept)) if mapped.kept else "rules: []\n"
    body += yaml.safe_dump({"dropped": dropped}, sort_keys=False, allow_unicode=True, width=100)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(header + body, encoding="utf-8")
    return out


def _dump(rules: Sequence[Mapping[str, Any]]) -> str:
    """Rules as items of a ``rules:`` list, two spaces in, like the shipped files."""
    text = yaml.safe_dump(
        [dict(r) for r in rules],
        sort_keys=False,
        default_flow_style=None,
        allow_unicode=True,
        width=200,
    )
    return "".join("  " + line if line.strip() else line for line in text.splitlines(True))


@dataclasses.dataclass(frozen=True)
class Accepted:
    ids: tuple[int, ...]
    files: tuple[Path, ...]
    problems: tuple[RuleProblem, ...] = ()


def accept(candidates: Path, into: Path, reviewer: str) -> Accepted:
    """Merge the reviewed candidates into the rule folder ``into`` (``problems``: nothing done)."""
    candidates, into = Path(candidates), Path(into)
    if not candidates.is_file():
        raise RefineError(f"no such candidates file: {candidates}")
    if not into.is_dir():
        raise RefineError(f"no such rules folder: {into}")
    base = sorted(into.glob("*.yaml"))
    if candidates.resolve() in {p.resolve() for p in base}:
        raise RefineError(f"{candidates} is already in {into}")
    _, problems = check_rule_files([*base, candidates])
    if problems:
        return Accepted((), (), tuple(problems))
    items = (yaml.safe_load(candidates.read_text(encoding="utf-8")) or {}).get("rules") or []
    if not items:
        raise RefineError(f"no candidate rules in {candidates}")
    backups = _merge(items, into, reviewer)
    _, problems = check_rule_files(sorted(into.glob("*.yaml")))
    if problems:
        _restore(backups)
        raise RefineError(f"the merged base fails 'rules check', nothing merged: {problems[0]}")
    return Accepted(tuple(int(i["id"]) for i in items), tuple(sorted(backups)))


def _merge(items: Sequence[Mapping[str, Any]], into: Path, reviewer: str) -> dict[Path, Any]:
    backups: dict[Path, str | None] = {}
    for item in items:
        rule = dict(item)
        rule["provenance"] = {**dict(rule.get("provenance") or {}), "reviewed": reviewer}
        target = into / f"{rule['category']}.yaml"
        if target not in backups:
            backups[target] = target.read_text(encoding="utf-8") if target.exists() else None
        text = target.read_text(encoding="utf-8") if target.exists() else "rules:\n"
        if not text.endswith("\n"):
            text += "\n"
        target.write_text(text + "\n" + _dump([rule]), encoding="utf-8")
    return backups


def _restore(backups: Mapping[Path, str | None]) -> None:
    for path, text in backups.items():
        if text is None:
            path.unlink(missing_ok=True)
        else:
            path.write_text(text, encoding="utf-8")
