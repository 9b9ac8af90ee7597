"""``asildrive decide``: the decision stack on perception states, with the explanation."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from asildrive.cli.app import out
from asildrive.errors import UserError


def register(app: typer.Typer) -> None:
    app.command("decide")(decide)


def _load_states(path: Path) -> list[Any]:
    import yaml

    from asildrive.messages import PerceptionState
    from asildrive.serialization import from_data

    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UserError(f"cannot read {path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise UserError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        raise UserError(f"{path}{line}: malformed YAML") from None
    items = data if isinstance(data, list) else [data]
    if not items or data is None:
        raise UserError(f"{path}: no perception state in the file (a mapping or a list of them)")
    return [from_data(PerceptionState, item, f"{path.name}[{i}]") for i, item in enumerate(items)]


def decide(
    state_file: Annotated[
        Path | None, typer.Argument(help="YAML/JSON perception state(s).")
    ] = None,
    example: Annotated[str | None, typer.Option(help="A shipped example state by name.")] = None,
    strategy: Annotated[str, typer.Option(help="Control strategy.")] = "base",
    as_json: Annotated[bool, typer.Option("--json", help="Print the last tick as JSON.")] = False,
) -> None:
    """Run the decision stack on perception state(s) and explain the last decision."""
    from asildrive.examples import example_path
    from asildrive.explain import explain
    from asildrive.messages import to_jsonable
    from asildrive.stack import DecisionStack

    if (state_file is None) == (example is None):
        raise UserError("give a STATE_FILE or --example NAME (not both)")
    path = state_file if state_file is not None else example_path(example or "")
    if not path.exists():
        raise UserError(f"no such state file: {path}")
    states = _load_states(path)
    stack = DecisionStack(strategy=strategy)
    for state in states:
        decision, command = stack.step(state)
    if as_json:
        out.print_json(
            json.dumps({"decision": to_jsonable(decision), "command": to_jsonable(command)})
        )
        return
    explain(decision, command, out)
