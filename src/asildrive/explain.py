"""Human-readable explanation of one Decision: what each agent said, how it was weighed, why."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table

from asildrive.knowledge.rules import default_engine
from asildrive.messages import ControlCommand, Decision


def explain(decision: Decision, command: ControlCommand, console: Console) -> None:
    """Print the decision's trace: agents, weights, cascade, rules, command."""
    weights = {w.agent: w for w in decision.weights}
    table = Table(
        "agent",
        "ASIL",
        "target km/h",
        "stop",
        "conf",
        "weight",
        "share",
        "mode",
        "reasoning",
        title=f"tick {decision.tick} at t={decision.timestamp_s:.2f} s",
    )
    for r in decision.recommendations:
        w = weights.get(r.agent)
        table.add_row(
            str(r.agent),
            r.asil.value,
            f"{r.target_speed_kmh:.1f}",
            "yes" if r.stop else "",
            f"{r.confidence:.2f}",
            "" if w is None else f"{w.weight:.2f}",
            "" if w is None else f"{w.share:.0%}",
            r.mode.value,
            "\n".join(r.reasoning),
        )
    console.print(table)
    verdict = "STOP" if decision.stop else f"target {decision.target_speed_kmh:.1f} km/h"
    console.print(
        f"decision: [bold]{verdict}[/bold] by {decision.decided_by.value}; "
        f"mode {decision.mode.value}; safe state {decision.safe_state.value}; "
        f"ODD {decision.odd_status.value}; turn {decision.turn.value}; "
        f"watchdog {decision.watchdog.value}"
    )
    for reason in decision.emergency:
        console.print(f"  emergency: {reason}", markup=False)
    if decision.stop and decision.stop_distance_m is not None:
        console.print(f"  stop within {decision.stop_distance_m:.1f} m", markup=False)
    for agent in decision.failed_agents:
        console.print(f"  failed agent: {agent} (left out of fusion)", markup=False)
    for problem in decision.input_problems:
        console.print(f"  input problem: {problem}", markup=False)
    if decision.veto is not None:
        v = decision.veto
        console.print(
            f"  veto: {v.agent} (ASIL-{v.asil.value}, confidence {v.confidence:.2f}): {v.reason}",
            markup=False,
        )
    for conflict in decision.conflicts:
        console.print(f"  conflict: {conflict}", markup=False)
    _rules(decision, console)
    console.print(
        f"command: throttle {command.throttle:.2f} brake {command.brake:.2f} "
        f"steer {command.steer:+.2f} ({command.source})",
        markup=False,
    )


def _rules(decision: Decision, console: Console) -> None:
    by_id = {r.id: r for r in default_engine().rules}
    for rule_id in decision.triggered_rules:
        rule = by_id.get(rule_id)
        mark = "*" if rule_id == decision.governing_rule else " "
        text = rule.rationale if rule else ""
        console.print(f" {mark}rule {rule_id}: {text}", markup=False)
