"""The refinement loop's errors: each one line for the user (exit code 2)."""

from __future__ import annotations

from asildrive.errors import UserError


class RefineError(UserError):
    """A refinement request that cannot go on: one line, exit code 2."""


class AnswerError(RefineError):
    """An answer that is rejected (malformed, truncated, out of range); never applied."""

    def __init__(self, message: str, raw: str = "") -> None:
        super().__init__(message)
        self.raw = raw  # the rejected text, when a provider had one


class ProviderError(RefineError):
    """A provider that gave no answer (unreachable, refused, timed out)."""

    def __init__(self, message: str, retryable: bool = True, status: int | None = None) -> None:
        super().__init__(message)
        self.retryable, self.status = retryable, status
