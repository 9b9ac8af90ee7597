"""The two searches over the templates' parameter spaces, each seeded and deterministic: it
proposes a generation of (template, vector) pairs, is told what became of them, proposes the
next.

- ``uniform``: every episode a template drawn uniformly and every parameter drawn uniformly in
  its range (the baseline).
- ``guided``: a corpus of every episode driven, each with a fitness = its driving-quality
  badness (:func:`.oracle.badness`: low minimum TTC, hard braking, lane error) plus, for each
  failure it showed, :data:`NOVELTY` / (how many episodes have shown that failure so far): a
  failure found once is worth a lot, one found twenty times little, so the search does not
  keep rediscovering it. The first :data:`SEED_CORPUS` episodes are uniform samples; every
  later generation is :data:`FRESH` uniform samples and children of parents picked by
  tournament (:data:`TOURNAMENT`) from the corpus. A near miss's child has 1-3 parameters
  mutated (Gaussian steps within the range, another choice for a categorical) and its seed
  redrawn with probability :data:`RESEED` (explored in place); a failing parent's child keeps
  the dangerous settings and moves: only the seed (the spawn, so the junction) redrawn with
  probability :data:`MOVE_ONLY`, else the seed redrawn with probability
  :data:`RESEED_FAILED` and one parameter mutated (a failure at another junction is a new
  one).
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
SEED_CORPUS = 40  # the guided search's first episodes: uniform samples (the templates' own
# settings are the safe ones they were tuned for: a corpus grown from them stays safe)
FRESH = 0.25  # share of each later guided generation drawn uniformly (exploration)
MOVE_ONLY = 0.5  # a failing parent's child: only the seed redrawn, with this probability
TOURNAMENT = 6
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
        if self.mode == "uniform" or len(self.corpus) < SEED_CORPUS:
            return self._distinct([self._uniform() for _ in range(count)])
        fresh = round(FRESH * count)
        out = [self._child() for _ in range(count - fresh)]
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
        if parent.failures and self.rng.random() < MOVE_ONLY:  # the same settings elsewhere
            vector = dict(parent.vector)
            vector["seed"] = space["seed"].uniform(self.rng)
            return Proposal(parent.template, vector, parent.key)
        reseed = RESEED_FAILED if parent.failures else RESEED
        genes = 1 if parent.failures else 3
        vector = space.mutate(parent.vector, self.rng, reseed, genes)
        return Proposal(parent.template, vector, parent.key)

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
