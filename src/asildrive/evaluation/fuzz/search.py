"""The two searches over the templates' parameter spaces, each seeded and deterministic: it
proposes a generation of (template, vector) pairs, is told what became of them, proposes the
next.

- ``uniform``: every episode a template drawn uniformly and every parameter drawn uniformly in
  its range (the baseline).
- ``guided``: a corpus of every episode driven, each with a fitness = its driving-quality
  badness (:func:`.oracle.badness`: low minimum TTC, hard braking, lane error) above its
  template's mean badness, plus, for each failure it showed, :data:`NOVELTY` / (how many
  episodes have shown that failure so far): a failure found once is worth a lot, one found
  twenty times little, so the search does not keep rediscovering it. The first
  :data:`SEED_CORPUS` episodes are uniform samples; every later generation is :data:`FRESH`
  uniform samples and children: a template drawn by its smoothed failure rate so far (a
  bandit: the budget goes where failures are), a parent picked from that template's episodes
  by tournament (:data:`TOURNAMENT`). A near miss's child has 1-3 parameters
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
TOURNAMENT = 4
PRIOR_FAILURES = 0.5  # the template bandit's prior: 0.5 failing episodes in 10
PRIOR_EPISODES = 10.0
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
        self._by_template: dict[str, list[Record]] = {}
        self._badness: dict[str, tuple[int, float]] = {}  # template: (episodes, badness sum)
        self._failing: dict[str, int] = {}  # template: failing episodes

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
            self._by_template.setdefault(r.template, []).append(r)
            n, total = self._badness.get(r.template, (0, 0.0))
            self._badness[r.template] = (n + 1, total + r.badness)
            self._failing[r.template] = self._failing.get(r.template, 0) + bool(r.failures)

    def fitness(self, r: Record) -> float:
        """Badness above the template's mean (what the template does anyway, such as braking
        hard for its red light, is no sign of a failure) plus the novelty of its failures."""
        n, total = self._badness.get(r.template, (0, 0.0))
        surprise = r.badness - (total / n if n else 0.0)
        return surprise + sum(NOVELTY / self.found[k] for k in r.failures if self.found[k])

    def template_weights(self) -> list[float]:
        """Each template's share of the children: its failure rate so far, smoothed
        (:data:`PRIOR_FAILURES` failures in :data:`PRIOR_EPISODES` episodes before any)."""
        return [
            (self._failing.get(t, 0) + PRIOR_FAILURES)
            / (self._badness.get(t, (0, 0.0))[0] + PRIOR_EPISODES)
            for t in self.templates
        ]

    def _uniform(self) -> Proposal:
        template = self.rng.choice(self.templates)
        return Proposal(template, self.spaces[template].uniform(self.rng))

    def _child(self) -> Proposal:
        weighted = [
            (t, w)
            for t, w in zip(self.templates, self.template_weights(), strict=True)
            if t in self._by_template
        ]
        template = self.rng.choices([t for t, _ in weighted], [w for _, w in weighted])[0]
        pool = self._by_template[template]
        picks = [self.rng.choice(pool) for _ in range(TOURNAMENT)]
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
