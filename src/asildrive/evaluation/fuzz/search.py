"""The two searches over the templates' parameter spaces, each seeded and deterministic: it
proposes a generation of (template, vector) pairs, is told what became of them, proposes the
next.

- ``uniform``: every episode a template drawn uniformly and every parameter drawn uniformly in
  its range (the baseline).
- ``guided``: a corpus of every episode driven, each with a fitness = its driving-quality
  badness (:func:`.oracle.badness`: low minimum TTC, hard braking, lane error) plus, for each
  failure it showed, :data:`NOVELTY` / (how many episodes have shown that failure so far): a
  failure found once is worth a lot, one found twenty times little, so the search does not
  keep rediscovering it. The first generation is each template's own vector (on a drawn seed)
  and uniform samples; every later one is :data:`FRESH` uniform samples and children of
  parents picked by tournament (:data:`TOURNAMENT`) from the corpus: 1-3 parameters mutated
  (Gaussian steps within the range, another choice for a categorical), and the seed (the spawn,
  so the junction) redrawn with probability :data:`RESEED_FAILED` for a failing parent (the
  same dangerous settings tried elsewhere: a failure at another junction is a new one) and
  :data:`RESEED` otherwise (a near miss explored in place).
"""

from __future__ import annotations

import dataclasses
import random
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

from asildrive.evaluation.fuzz.space import Space

SEARCHES = ("guided", "uniform")
GENERATION = 20  # episodes per generation (fixed: the search must not depend on --jobs)
FRESH = 0.2  # share of each guided generation drawn uniformly (exploration)
TOURNAMENT = 4
NOVELTY = 3.0
RESEED_FAILED = 0.7
RESEED = 0.3


@dataclasses.dataclass(frozen=True)
class Proposal:
    template: str
    vector: Mapping[str, Any]
    parent: str | None = None  # the key of the episode it was mutated from


@dataclasses.dataclass(frozen=True)
class Record:
    key: str
    template: str
    vector: Mapping[str, Any]
    badness: float
    failures: tuple[str, ...]


class Search:
    """``propose(n)`` a generation, then ``observe(records)`` its results, in job order."""

    def __init__(self, spaces: Mapping[str, Space], seed: int, mode: str = "guided") -> None:
        self.spaces = dict(sorted(spaces.items()))
        self.templates = list(self.spaces)
        self.mode = mode
        self.rng = random.Random(f"fuzz-{mode}-{seed}")
        self.corpus: list[Record] = []
        self.found: Counter = Counter()
        self._seen: set[tuple] = set()

    def propose(self, count: int) -> list[Proposal]:
        if self.mode == "uniform":
            return [self._uniform() for _ in range(count)]
        out: list[Proposal] = []
        if not self.corpus:  # the templates as they are, each on a drawn seed
            for template in self.templates[:count]:
                vector = self.spaces[template].defaults()
                vector["seed"] = self.spaces[template]["seed"].uniform(self.rng)
                out.append(Proposal(template, vector))
            while len(out) < count:
                out.append(self._uniform())
            return self._distinct(out)
        fresh = round(FRESH * count)
        for _ in range(count - fresh):
            out.append(self._child())
        out += [self._uniform() for _ in range(fresh)]
        return self._distinct(out)

    def observe(self, records: Sequence[Record]) -> None:
        for r in records:
            self.found.update(r.failures)
            self.corpus.append(r)

    def fitness(self, r: Record) -> float:
        return r.badness + sum(NOVELTY / self.found[k] for k in r.failures if self.found[k])

    def _uniform(self) -> Proposal:
        template = self.rng.choice(self.templates)
        return Proposal(template, self.spaces[template].uniform(self.rng))

    def _child(self) -> Proposal:
        picks = [self.rng.choice(self.corpus) for _ in range(TOURNAMENT)]
        parent = max(picks, key=self.fitness)  # ties: the first picked
        space = self.spaces[parent.template]
        reseed = RESEED_FAILED if parent.failures else RESEED
        return Proposal(parent.template, space.mutate(parent.vector, self.rng, reseed), parent.key)

    def _distinct(self, proposals: list[Proposal]) -> list[Proposal]:
        """No vector driven twice: a repeat is mutated again (a few tries)."""
        out = []
        for p in proposals:
            for _ in range(5):
                ident = (p.template, tuple(sorted(p.vector.items())))
                if ident not in self._seen:
                    break
                p = dataclasses.replace(
                    p, vector=self.spaces[p.template].mutate(p.vector, self.rng, 1.0)
                )
            self._seen.add((p.template, tuple(sorted(p.vector.items()))))
            out.append(p)
        return out
