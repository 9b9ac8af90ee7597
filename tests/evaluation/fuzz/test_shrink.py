"""Delta debugging of a failing parameter set (no simulation: a synthetic predicate)."""

from __future__ import annotations

from asildrive.evaluation.fuzz.shrink import Shrinker, ddmin

CHANGES = tuple(f"p{k}" for k in range(10))


def test_ddmin_finds_the_minimal_failing_pair() -> None:
    calls = []

    def fails(kept: tuple[str, ...]) -> bool:
        calls.append(kept)
        return {"p2", "p7"} <= set(kept)

    minimal, tests = ddmin(CHANGES, fails, budget=100)
    assert minimal == ("p2", "p7") and tests == len(calls) and tests <= 40


def test_ddmin_one_cause_and_the_template_itself() -> None:
    assert ddmin(CHANGES, lambda kept: "p9" in kept)[0] == ("p9",)
    assert ddmin(CHANGES, lambda kept: True) == ((), 1)  # the defaults already fail
    assert ddmin((), lambda kept: True) == ((), 0)


def test_the_budget_bounds_the_tests_and_keeps_a_failing_set() -> None:
    def fails(kept: tuple[str, ...]) -> bool:
        return {"p1", "p4", "p8"} <= set(kept)

    minimal, tests = ddmin(CHANGES, fails, budget=5)
    assert tests <= 5 and fails(minimal)
    shrinker = Shrinker(CHANGES, 24)
    first = shrinker.batch()
    assert first == [()]  # first: does the template itself fail?
