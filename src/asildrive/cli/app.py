"""The ``asildrive`` Typer app, its two consoles, and the one place that reports user errors.

Commands raise :class:`asildrive.errors.UserError` (or let a library raise one) and never catch
it: the root group turns it, from whichever command, into one line on stderr and exit code 2.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from typing import Any

import typer
from rich.console import Console
from typer.core import TyperGroup

from asildrive.errors import UserError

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


class _Root(TyperGroup):
    """The root group: every command runs inside :func:`user_errors`."""

    def invoke(self, ctx: Any) -> Any:
        with user_errors():
            return super().invoke(ctx)


app = typer.Typer(
    cls=_Root,
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="asildrive: a multi-agent, ASIL-prioritised driving stack (research code).",
)


def main() -> None:
    """Console entry point."""
    try:
        app()
    except KeyboardInterrupt:
        err.print("interrupted")
        sys.exit(130)
