"""The ``asildrive`` Typer app, its two consoles, and the one place that reports user errors."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator

import typer
from rich.console import Console

from asildrive.errors import UserError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="asildrive: a multi-agent, ASIL-prioritised driving stack (research code).",
)

out = Console(highlight=False)
err = Console(stderr=True, highlight=False)


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Turn input mistakes into one line on stderr and exit code 2."""
    try:
        yield
    except (UserError, FileNotFoundError) as exc:
        err.print(f"error: {exc}", markup=False, soft_wrap=True)
        raise typer.Exit(2) from None
    except UnicodeDecodeError as exc:  # a user's file that is not text, not named by its reader
        err.print(f"error: not a text file (byte {exc.start} is not UTF-8)", soft_wrap=True)
        raise typer.Exit(2) from None


def main() -> None:
    """Console entry point."""
    try:
        app()
    except KeyboardInterrupt:
        err.print("interrupted")
        sys.exit(130)
