"""The root of the errors a user can fix (the bottom layer: it imports nothing from asildrive).

Every input mistake (an unknown name, a missing or malformed file, a bad value) raises a subclass
of :class:`UserError`; the CLI catches it in one place and prints it as one line on stderr with
exit code 2, never a traceback. It derives from :class:`ValueError`, so ``except ValueError`` in
library code still catches it.
"""

from __future__ import annotations

__all__ = ["UserError"]


class UserError(ValueError):
    """An input mistake a user can fix: reported as one line, exit code 2."""
