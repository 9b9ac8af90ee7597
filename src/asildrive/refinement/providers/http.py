"""JSON over HTTP with the standard library only (no SDK): POST, timeout, one-line errors.

Error messages name the URL and the status, never a header, so an API key cannot leak into a
log or a proposal file.
"""

from __future__ import annotations

import json
import urllib.error
import urllib.request
from collections.abc import Mapping
from typing import Any

from asildrive.refinement.errors import ProviderError
from asildrive.refinement.providers.base import redact

RETRYABLE_STATUS = frozenset({408, 409, 429, 500, 502, 503, 504})


def post_json(
    url: str,
    body: Mapping[str, Any],
    headers: Mapping[str, str],
    timeout: float,
    secret: str | None = None,
) -> dict[str, Any]:
    """POST ``body`` as JSON; the decoded JSON object answered, or :class:`ProviderError`."""
    data = json.dumps(body).encode()
    request = urllib.request.Request(
        url, data=data, method="POST", headers={"content-type": "application/json", **headers}
    )
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            raw = response.read()
    except urllib.error.HTTPError as exc:
        detail = redact(exc.read(300).decode("utf-8", "replace"), secret).replace("\n", " ")
        raise ProviderError(
            f"{url} answered HTTP {exc.code}: {detail.strip()[:200]}",
            retryable=exc.code in RETRYABLE_STATUS,
            status=exc.code,
        ) from None
    except TimeoutError:
        raise ProviderError(f"{url} timed out after {timeout:g} s") from None
    except (urllib.error.URLError, OSError) as exc:
        reason = getattr(exc, "reason", exc)
        if isinstance(reason, TimeoutError):
            raise ProviderError(f"{url} timed out after {timeout:g} s") from None
        raise ProviderError(f"cannot reach {url}: {reason}") from None
    try:
        decoded = json.loads(raw)
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise ProviderError(f"{url} answered something that is not JSON") from None
    if not isinstance(decoded, dict):
        raise ProviderError(f"{url} answered JSON that is not an object")
    return decoded
