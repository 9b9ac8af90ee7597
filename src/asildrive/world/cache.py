"""Where imported and fetched maps are kept between runs (``$XDG_CACHE_HOME/asildrive``)."""

from __future__ import annotations

import os
from pathlib import Path


def network_cache() -> Path:
    """Where imported networks are kept (``$XDG_CACHE_HOME/asildrive/networks``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "asildrive" / "networks"
