"""Delta debugging (Zeller and Hildebrandt's ddmin) of a failing parameter vector back towards
its template's defaults: the smallest set of changed parameters that still fails the same way.

:class:`Shrinker` is ddmin as a state machine that asks for a batch of candidates at a time
(each candidate: the changed parameters it keeps, every other one back at its default) and is
told which of them still fail, so the shrinks of several failures run side by side on the
process pool. Every batch is bounded by the shrinker's test budget; when it runs out the
smallest failing set found so far is the result. :func:`ddmin` drives one with a predicate.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence


class Shrinker:
    """ddmin over ``changes`` (the failing vector's changed parameters), at most ``budget``
    tests. ``batch()`` -> candidates (tuples of kept names); ``feed(fails)`` per candidate."""

    def __init__(self, changes: Sequence[str], budget: int) -> None:
        self.current = tuple(changes)
        self.budget = budget
        self.tests = 0
        self.n = 2
        self.done = budget <= 0 or not self.current
        self._stage = "empty"  # first: does the template itself (nothing changed) fail?
        self._pending: list[tuple[str, ...]] = []
        self._chunks = 0

    def batch(self) -> list[tuple[str, ...]]:
        if self.done:
            return []
        if self._stage == "empty":
            wanted = [()]
        else:
            chunks = _split(self.current, self.n)
            complements = [] if self.n == 2 else [_without(self.current, c) for c in chunks]
            wanted = chunks + complements
            self._chunks = len(chunks)
        self._pending = wanted[: self.budget - self.tests]
        return list(self._pending)

    def feed(self, fails: Sequence[bool]) -> None:
        tried, self._pending = self._pending, []
        self.tests += len(tried)
        truncated = self._stage == "ddmin" and len(tried) < self._chunks * (1 if self.n == 2 else 2)
        if self._stage == "empty":
            self._stage = "ddmin"
            if fails and fails[0]:
                self.current, self.done = (), True
            elif len(self.current) < 2:
                self.done = True
        else:
            self._step(tried, fails, truncated)
        if self.tests >= self.budget:
            self.done = True

    def _step(self, tried: list[tuple[str, ...]], fails: Sequence[bool], truncated: bool) -> None:
        for k, (candidate, failed) in enumerate(zip(tried, fails, strict=True)):
            if failed:
                self.current = candidate
                self.n = 2 if k < self._chunks else max(self.n - 1, 2)
                self.done = len(self.current) < 2
                return
        if truncated or self.n >= len(self.current):
            self.done = True
        else:
            self.n = min(2 * self.n, len(self.current))


def _split(items: tuple[str, ...], n: int) -> list[tuple[str, ...]]:
    size, extra = divmod(len(items), n)
    out, start = [], 0
    for k in range(n):
        end = start + size + (k < extra)
        out.append(items[start:end])
        start = end
    return [c for c in out if c]


def _without(items: tuple[str, ...], part: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(i for i in items if i not in part)


def ddmin(
    changes: Sequence[str], fails: Callable[[tuple[str, ...]], bool], budget: int = 24
) -> tuple[tuple[str, ...], int]:
    """The minimal failing subset of ``changes`` under ``fails`` and the tests it took."""
    shrinker = Shrinker(changes, budget)
    while not shrinker.done:
        candidates = shrinker.batch()
        shrinker.feed([fails(c) for c in candidates])
    return shrinker.current, shrinker.tests
