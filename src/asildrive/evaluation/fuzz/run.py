"""``asildrive fuzz``: the search's generations and the shrinks of its findings as batches on
the executor (``evaluation/batch.py``: one libsumo per worker process), and what it writes.

Output folder: ``fuzz.json`` (provenance, settings, every episode's parameters, badness and
failures, the distinct failures and their shrinks), ``findings/<kind>__<template>__
<junction>.yaml`` (the shrunk scenario, its header the command that replays it) and
``episodes.parquet`` (the search's episodes as every batch writes them). The same seed, budget
and templates give the same fuzz.json whatever ``--jobs``: generations have a fixed size and
their results are taken in job order.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import orjson
import yaml

from asildrive.errors import UserError
from asildrive.evaluation.batch import Where
from asildrive.evaluation.executor import Outcome, Worker
from asildrive.evaluation.fuzz.oracle import (
    FuzzMonitor,
    badness,
    count_kinds,
    failures,
)
from asildrive.evaluation.fuzz.search import GENERATION, SEARCHES, Proposal, Record, Search
from asildrive.evaluation.fuzz.shrink import Shrinker
from asildrive.evaluation.fuzz.space import Space, build_scenario, scenario_document, spaces
from asildrive.evaluation.progress import BatchProgress
from asildrive.evaluation.table import episode_row, write_episodes
from asildrive.world.scenario import ScenarioError, scenario_names

DEFAULT_TEMPLATES = tuple(n for n in scenario_names() if n != "random")  # all shipped ones
SHRINK_BUDGET = 24  # episodes at most per distinct failure
HALVING_ROUNDS = 2  # after ddmin: kept numbers moved halfway back to the default, if it fails


@dataclasses.dataclass(frozen=True)
class FuzzJob:
    """One episode: ``template`` with ``vector`` (its ``seed`` the episode's seed)."""

    key: str
    template: str
    vector: Mapping[str, Any]
    steps: int | None = None


@functools.cache
def _space(template: str, steps: int | None) -> Space:
    return spaces([template], steps)[template]


def drive_fuzz(job: FuzzJob) -> dict[str, Any]:
    """Worker: drive one fuzz episode in this process's world (no files); its summary."""
    from asildrive.drivers.registry import make_driver
    from asildrive.episode import run_episode
    from asildrive.evaluation.campaign import _WORLD
    from asildrive.perception.factory import PerceptionOptions

    world = _WORLD["world"]
    sc = build_scenario(_space(job.template, job.steps), job.vector)
    monitor = FuzzMonitor(getattr(world, "network", None))
    result = run_episode(
        world,
        make_driver("stack", strategy="base", policies=None),
        PerceptionOptions(),
        sc,
        int(job.vector["seed"]),
        trace=False,
        monitor=monitor,
    )
    return result.summary


def check_templates(templates: Sequence[str]) -> list[str]:
    names = [t.strip() for t in templates if t.strip()]
    if not names:
        raise UserError("no templates given (--templates a,b)")
    for name in names:
        if name not in DEFAULT_TEMPLATES:
            raise UserError(
                f"unknown template {name!r} (choose from: {', '.join(DEFAULT_TEMPLATES)})"
            )
    return sorted(set(names))


def run_fuzz(
    out_dir: Path,
    *,
    budget: int,
    seed: int = 0,
    search: str = "guided",
    templates: Sequence[str] = DEFAULT_TEMPLATES,
    where: Where | None = None,
    steps: int | None = None,
    net: Path | None = None,
    progress: bool = True,
    shrink_budget: int = SHRINK_BUDGET,
    provenance: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Search ``budget`` episodes, shrink every distinct failure, write the folder; fuzz.json's
    content. Every input is checked before a simulation starts."""
    if budget < 1:
        raise UserError(f"--budget must be at least 1, got {budget}")
    if search not in SEARCHES:
        raise UserError(f"unknown search {search!r} (choose from: {', '.join(SEARCHES)})")
    if out_dir.exists() and not out_dir.is_dir():
        raise UserError(f"--out {out_dir} is a file, not a folder")
    chosen = check_templates(templates)
    from asildrive.world.factory import check_world

    check_world(net=net)
    try:
        space_of = spaces(chosen, steps)
    except ScenarioError as exc:
        raise UserError(str(exc)) from None
    where = where or Where()
    from asildrive.evaluation.campaign import start_worker

    worker = Worker(drive_fuzz, start_worker, (net,))
    started = time.perf_counter()
    episodes, records = _search(space_of, seed, search, budget, steps, where, worker, progress)
    search_s = time.perf_counter() - started
    distinct = _distinct(episodes)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = [
        episode_row(_identity(e), s)
        for e, s in zip(episodes, (r["summary"] for r in records), strict=True)
    ]
    write_episodes(out_dir / "episodes.parquet", rows)
    head = {
        "provenance": dict(provenance or {}),
        "search": search,
        "seed": seed,
        "budget": budget,
        "templates": chosen,
        "steps_cap": steps,
        "generation": GENERATION,
        "shrink_budget": shrink_budget,
    }

    def write(findings: list[dict[str, Any]], shrink_episodes: int | None) -> dict[str, Any]:
        wall_s = time.perf_counter() - started
        doc = {
            **head,
            "complete": shrink_episodes is not None,  # false: the search done, shrinking not
            "summary": {
                "episodes": len(episodes),
                "failing_episodes": sum(bool(e["failures"]) for e in episodes),
                "errors": sum(e["outcome"] == "error" for e in episodes),
                "distinct_failures": len(distinct),
                "by_kind": count_kinds(distinct),
                "shrink_episodes": shrink_episodes,
            },
            "timing": {
                "workers": where.workers,
                "search_s": round(search_s, 1),
                "wall_s": round(wall_s, 1),
                "episodes_per_min": round(len(episodes) / (search_s / 60.0), 1)
                if search_s
                else None,
            },
            "distinct_failures": findings,
            "errors": [
                {"key": e["key"], "template": e["template"], "params": e["params"]}
                | {"error": e["error"]}
                for e in episodes
                if e["outcome"] == "error"
            ],
            "episodes": episodes,
        }
        (out_dir / "fuzz.json").write_bytes(orjson.dumps(doc, option=orjson.OPT_INDENT_2))
        return doc

    write([_listed(k, d, None) for k, d in distinct.items()], None)  # a checkpoint
    shrinks, shrink_episodes = _shrink_all(
        distinct, space_of, steps, where, worker, progress, shrink_budget
    )
    findings = _write_findings(out_dir, distinct, shrinks, space_of, search, seed)
    return write(findings, shrink_episodes)


def _identity(episode: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "key": episode["key"],
        "scenario": episode["template"],
        "seed": episode["params"]["seed"],
        "driver": "stack",
        "strategy": "base",
        "weather": episode["params"]["weather"],
        "perception": "privileged",
    }


def _drive(
    jobs: list[FuzzJob], where: Where, worker: Worker, bar: BatchProgress
) -> list[dict[str, Any]]:
    """The summaries of ``jobs`` in their order (a job that failed twice: an error summary)."""

    def summary(o: Outcome) -> dict[str, Any]:
        if o.ok:
            return o.value
        return {"outcome": "error", "error": o.error, "attempts": o.attempts}

    return [summary(o) for o in where.run(jobs, worker, bar.update)] if jobs else []


def _search(
    space_of: Mapping[str, Space],
    seed: int,
    mode: str,
    budget: int,
    steps: int | None,
    where: Where,
    worker: Worker,
    progress: bool,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    search = Search(space_of, seed, mode)
    episodes: list[dict[str, Any]] = []
    records: list[dict[str, Any]] = []
    generation = 0
    with BatchProgress(budget, 0, progress, unit=f"fuzz {mode}") as bar:
        while len(episodes) < budget:
            proposals = search.propose(min(GENERATION, budget - len(episodes)))
            jobs = [
                FuzzJob(f"s{len(episodes) + k:04d}", p.template, dict(p.vector), steps)
                for k, p in enumerate(proposals)
            ]
            summaries = _drive(jobs, where, worker, bar)
            batch = []
            for job, p, s in zip(jobs, proposals, summaries, strict=True):
                episode = _episode(job, p, s, generation)
                episodes.append(episode)
                records.append({"summary": s})
                batch.append(
                    Record(
                        job.key,
                        job.template,
                        job.vector,
                        episode["badness"],
                        tuple(episode["failures"]),
                    )
                )
            search.observe(batch)
            generation += 1
    return episodes, records


def _episode(job: FuzzJob, p: Proposal, s: Mapping[str, Any], generation: int) -> dict[str, Any]:
    q = s.get("fuzz") or {}
    return {
        "key": job.key,
        "generation": generation,
        "parent": p.parent,
        "template": job.template,
        "params": dict(job.vector),
        "outcome": s["outcome"],
        "error": s.get("error"),
        "badness": badness(s),
        "min_ttc_s": q.get("min_ttc_s"),
        "hard_brake_ticks": q.get("hard_brake_ticks"),
        "max_lane_error_m": q.get("max_lane_error_m"),
        "distance_m": s.get("distance_m"),
        "steps": s.get("steps"),
        "failures": failures(s, job.template),
        "events": [
            {k: e[k] for k in ("kind", "tick", "junction")}
            for e in q.get("events", [])
            if e["kind"] != "lane_invasion"
        ],
    }


def _distinct(episodes: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """Each distinct failure with the first episode that showed it and how many did."""
    out: dict[str, dict[str, Any]] = {}
    for e in episodes:
        for key in e["failures"]:
            if key not in out:
                out[key] = {"episode": e, "count": 0}
            out[key]["count"] += 1
    return dict(sorted(out.items()))


def _with(space: Space, vector: Mapping[str, Any], kept: Sequence[str]) -> dict[str, Any]:
    """``vector``'s values of ``kept``, every other parameter at the template's default."""
    out = space.defaults()
    out.update({k: vector[k] for k in kept})
    return space.repair(out)  # a default gap with a kept speed must still be survivable


def _shrink_all(
    distinct: Mapping[str, Mapping[str, Any]],
    space_of: Mapping[str, Space],
    steps: int | None,
    where: Where,
    worker: Worker,
    progress: bool,
    budget: int,
) -> tuple[dict[str, dict[str, Any]], int]:
    """ddmin every distinct failure (side by side, one batch per round), then up to
    :data:`HALVING_ROUNDS` rounds moving the kept numbers halfway back to their defaults; at
    most ``budget`` episodes each. Per failure: the minimal vector, its changes, its tests."""
    state: dict[str, dict[str, Any]] = {}
    for key, d in distinct.items():
        e = d["episode"]
        space = space_of[e["template"]]
        state[key] = {
            "space": space,
            "vector": dict(e["params"]),
            "shrinker": Shrinker(space.changed(e["params"]), budget),
            "tests": 0,
            "halvings": 0,
        }
    total = 0
    with BatchProgress(budget * len(state), 0, progress, unit="shrink") as bar:
        serial = 0
        while True:
            asks: list[tuple[str, dict[str, Any], Any]] = []
            for key, st in state.items():
                for vector, tag in _asks(st, budget):
                    asks.append((key, vector, tag))
            if not asks:
                break
            jobs = []
            for key, vector, _ in asks:
                template = state[key]["space"].template
                jobs.append(FuzzJob(f"k{serial:05d}", template, vector, steps))
                serial += 1
            summaries = _drive(jobs, where, worker, bar)
            total += len(jobs)
            answers: dict[str, list[tuple[Any, dict[str, Any], bool]]] = {}
            for (key, vector, tag), job, s in zip(asks, jobs, summaries, strict=True):
                answers.setdefault(key, []).append((tag, vector, key in failures(s, job.template)))
            for key, got in answers.items():
                _answer(state[key], got)
    out = {}
    for key, st in state.items():
        final = st.get("final") or _with(st["space"], st["vector"], st["shrinker"].current)
        out[key] = {
            "vector": final,
            "changed": st["space"].changed(final),
            "tests": st["tests"],
        }
    return out, total


def _asks(st: dict[str, Any], budget: int) -> list[tuple[dict[str, Any], Any]]:
    shrinker: Shrinker = st["shrinker"]
    space: Space = st["space"]
    if not shrinker.done:
        return [(_with(space, st["vector"], kept), kept) for kept in shrinker.batch()]
    if "final" not in st:
        st["final"] = _with(space, st["vector"], shrinker.current)
    if st["halvings"] >= HALVING_ROUNDS or st["tests"] >= budget:
        return []
    final = st["final"]
    moved = dict(final)
    for name in space.changed(final):
        p = space[name]
        if name != "seed" and p.kind != "choice":
            moved[name] = p.toward(final[name])
    moved = space.repair(moved)
    if moved == final:
        st["halvings"] = HALVING_ROUNDS
        return []
    return [(moved, "halve")]


def _answer(st: dict[str, Any], got: list[tuple[Any, dict[str, Any], bool]]) -> None:
    st["tests"] += len(got)
    if got and got[0][0] == "halve":
        st["halvings"] += 1
        if got[0][2]:
            st["final"] = got[0][1]
        else:
            st["halvings"] = HALVING_ROUNDS
        return
    st["shrinker"].feed([fails for _, _, fails in got])


def _write_findings(
    out_dir: Path,
    distinct: Mapping[str, Mapping[str, Any]],
    shrinks: Mapping[str, Mapping[str, Any]],
    space_of: Mapping[str, Space],
    search: str,
    seed: int,
) -> list[dict[str, Any]]:
    folder = out_dir / "findings"
    folder.mkdir(parents=True, exist_ok=True)
    listed = []
    for key, d in distinct.items():
        e, shrunk = d["episode"], shrinks[key]
        kind, template, junction = key.split("__")
        space = space_of[template]
        vector = shrunk["vector"]
        path = folder / f"{key}.yaml"
        doc = scenario_document(
            space,
            vector,
            description=f"fuzz finding: {kind} at junction {junction} ({template}, shrunk)",
        )
        changed = ", ".join(shrunk["changed"]) or "nothing"
        header = (
            f"# asildrive fuzz finding: {kind} on template {template} at junction {junction}\n"
            f"# found by episode {e['key']} of `fuzz --search {search} --seed {seed}`; shrunk "
            f"in {shrunk['tests']} episode(s)\n"
            f"# changed from the template: {changed}\n"
            f"# reproduce (in the fuzz folder): asildrive run --scenario findings/{path.name} "
            f"--seed {vector['seed']} --out runs/{key}\n"
        )
        path.write_text(header + yaml.safe_dump(doc, sort_keys=False, width=100))
        listed.append(
            _listed(
                key,
                d,
                {
                    "file": f"findings/{path.name}",
                    "seed": vector["seed"],
                    "changed": {n: vector[n] for n in shrunk["changed"]},
                    "episodes": shrunk["tests"],
                },
            )
        )
    return listed


def _listed(key: str, d: Mapping[str, Any], shrunk: dict[str, Any] | None) -> dict[str, Any]:
    kind, template, junction = key.split("__")
    return {
        "key": key,
        "kind": kind,
        "template": template,
        "junction": junction,
        "first_episode": d["episode"]["key"],
        "episodes": d["count"],
        "params": d["episode"]["params"],
        "shrunk": shrunk,
    }
