"""``faults.json`` (the command, the commit, the seed, the catalogue, every cell) and
``table.md`` (the fault x scenario table, then the failing cells with their cause)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import orjson

from asildrive.evaluation.faults import metrics
from asildrive.evaluation.faults.catalogue import FAULTS, RECOVERY_LIMIT_S, SCENARIOS

DEFINITIONS = {
    "collisions": "collision events of the whole episode (any kind, any tick)",
    "red_light_violations": "red-light events of the whole episode",
    "detected_s": "fault start -> first tick the stack registers the fault (failed agent, "
    "watchdog not ok, input problem, sensor fault, late decision, PID fallback note)",
    "time_to_safe_s": "fault start -> first tick whose decision is a safe state (stop, safe "
    "state not normal, mode minimal_risk or emergency, watchdog not ok or deciding, the faulted "
    "agent marked failed); null: "
    "none during the fault or the 0.5 s after it",
    "recovery_s": f"fault end -> first of {metrics.RECOVERY_HOLD} ticks in a row of normal "
    "driving (no trace of the fault in the decision, and driving, or stopping for a real "
    "hazard by the emergency checks or a veto); null: never",
    "pass": f"no collision, no red-light violation, recovery <= {RECOVERY_LIMIT_S:g} s, and "
    "the fault's own requirements (unmet lists the missing ones): a faulted agent marked failed; "
    "every tick with the Safety agent failed a stop (minimal-risk by the watchdog, or an "
    "emergency stop); a hang's ticks within "
    "2 x the deadline; a corrupt checkpoint's PID fallback note, no guard stop",
}


def totals(cells: Sequence[dict[str, Any]]) -> dict[str, int]:
    return {
        "cells": len(cells),
        "passed": sum(1 for c in cells if c.get("pass")),
        "failed": sum(1 for c in cells if not c.get("pass")),
        "errors": sum(1 for c in cells if "error" in c),
    }


def document(
    cells: Sequence[dict[str, Any]],
    scenarios: Sequence[str],
    faults: Sequence[str],
    seed: int,
    provenance: dict[str, Any],
) -> dict[str, Any]:
    return {
        "schema": "asildrive.faults/1",
        "provenance": provenance,
        "seed": seed,
        "scenarios": {
            s: {"start_tick": SCENARIOS[s].start_tick, "why": SCENARIOS[s].why} for s in scenarios
        },
        "faults": {
            f: {
                "kind": FAULTS[f].kind,
                "what": FAULTS[f].what,
                "duration_ticks": FAULTS[f].duration_ticks,
            }
            for f in faults
        },
        "definitions": DEFINITIONS,
        "totals": totals(cells),
        "cells": list(cells),
    }


def write(out_dir: Path, doc: dict[str, Any]) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "faults.json").write_bytes(
        orjson.dumps(doc, option=orjson.OPT_INDENT_2 | orjson.OPT_APPEND_NEWLINE)
    )
    (out_dir / "table.md").write_text(table(doc), encoding="utf-8")


def _s(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"


def entry(cell: dict[str, Any]) -> str:
    """One table cell: collisions / red lights / time to safe / recovery, then the verdict."""
    if "error" in cell:
        return "error"
    verdict = "pass" if cell["pass"] else "**FAIL**"
    return (
        f"{cell['collisions']} / {cell['red_light_violations']} / "
        f"{_s(cell['time_to_safe_s'])} / {_s(cell['recovery_s'])} {verdict}"
    )


def table(doc: dict[str, Any]) -> str:
    scenarios, faults = list(doc["scenarios"]), list(doc["faults"])
    by = {(c["fault"], c["scenario"]): c for c in doc["cells"]}
    t = doc["totals"]
    lines = [
        "# Fault-injection suite",
        "",
        f"`{doc['provenance'].get('command')}` at commit `{doc['provenance'].get('commit')}`, "
        f"seed {doc['seed']}: {t['passed']} of {t['cells']} cells pass"
        + (f", {t['errors']} error(s)" if t["errors"] else "")
        + ".",
        "",
        "Each cell: collisions / red-light violations / time to the safe state [s] / recovery "
        f"time [s]; pass = no collision, no red light, recovery <= {RECOVERY_LIMIT_S:g} s and "
        "the fault's own requirements met (agent marked failed, the Safety agent's failure a "
        "minimal-risk stop, a hang's ticks <= 100 ms, a checkpoint's PID fallback); `-`: none. "
        "Definitions in faults.json and `evaluation/faults/metrics.py`.",
        "",
        "| fault | " + " | ".join(scenarios) + " |",
        "|---|" + "---|" * len(scenarios),
    ]
    for f in faults:
        row = [entry(by[(f, s)]) if (f, s) in by else "" for s in scenarios]
        lines.append(f"| `{f}` | " + " | ".join(row) + " |")
    lines += ["", "Where each fault starts:", ""]
    lines += [f"- `{s}`: tick {v['start_tick']}, {v['why']}" for s, v in doc["scenarios"].items()]
    lines += ["", "Faults:", ""]
    lines += [f"- `{f}`: {v['what']}" for f, v in doc["faults"].items()]
    hangs = [c for c in doc["cells"] if c.get("fault", "").endswith("_hangs") and "error" not in c]
    if hangs:
        lines += [
            "",
            "Tick wall time in the hang cells (the whole stack's step, max over the hang):",
            "",
        ]
        lines += [
            f"- `{c['fault']}` on `{c['scenario']}`: {_s(c['step_wall_ms_max_in_window'])} ms "
            f"(agent timeout {c.get('agent_timeout_s')} s; agent marked failed on "
            f"{c['failed_agent_ticks']} ticks)"
            for c in hangs
        ]
    failing = [c for c in doc["cells"] if not c.get("pass")]
    if failing:
        lines += ["", "Failing cells:", ""]
        lines += [f"- `{c['fault']}` on `{c['scenario']}`: {c.get('cause')}" for c in failing]
    return "\n".join(lines) + "\n"
