"""A face's identity: its seed, population profile, sampled measurements and neutral landmarks.

The seed is the identity. Everything here depends only on (seed, population): the emotion,
intensity, rule set and output format of a request never reach it, so one character keeps
its face across every expression (the tests pin this).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from app.grammar.andor import ParseGraph
from app.grammar.face_model import face_model
from app.grammar.landmarks import landmark_model
from app.grammar.norms import Population, catalogue
from app.grammar.sampling import MeasurementSampler
from app.grammar.seeding import Streams, normalize_seed


class PopulationError(ValueError):
    """Unknown population id."""


@dataclass(frozen=True)
class Identity:
    seed: int
    population: Population
    profile: str
    measurements: Mapping[str, float]
    names: tuple[str, ...]  # landmark names, subject's left = "_l"
    neutral: np.ndarray  # (P, 2) mm, origin at the vertex, y down
    # Per-identity values that later stages derive once (e.g. the drawing's frame per rule set).
    memo: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def sex(self) -> str:
        return "female" if self.profile.endswith("female") else "male"

    def point(self, name: str) -> tuple[float, float]:
        x, y = self.neutral[self.names.index(name)]
        return float(x), float(y)

    def landmarks(self) -> dict[str, tuple[float, float]]:
        return {n: (float(x), float(y)) for n, (x, y) in zip(self.names, self.neutral)}

    @property
    def parse_graph(self) -> ParseGraph:
        """The neutral face's derivation."""
        return face_model().derive("neutral", "table-2.2", frozenset(), Streams(self.seed))

    def curves(self) -> dict[str, np.ndarray]:
        """Each neutral curve's control points."""
        return {c.name: self.neutral[c.index] for c in face_model().curves_of(self.parse_graph)}


def population(pop_id: str | None) -> Population:
    cat = catalogue()
    key = cat.default_population if pop_id is None else pop_id
    if key not in cat.populations:
        raise PopulationError(f"unknown population {pop_id!r}; expected one of: {', '.join(cat.populations)}")
    return cat.populations[key]


@lru_cache(maxsize=8)
def _sampler(profile: str) -> MeasurementSampler:
    return MeasurementSampler(catalogue(), profile)


def choose_profile(pop: Population, streams: Streams) -> str:
    if len(pop.profiles) == 1:
        return pop.profiles[0]
    k = int(streams.uniform("profile") * len(pop.profiles))
    return pop.profiles[min(k, len(pop.profiles) - 1)]


@lru_cache(maxsize=2048)
def build_identity(seed: int | str, population_id: str | None = None) -> Identity:
    """The identity of a seed in a population (cached: games reuse a character across emotions)."""
    pop = population(population_id)
    streams = Streams(normalize_seed(seed))
    profile = choose_profile(pop, streams)
    sampler = _sampler(profile)
    values = sampler.sample(streams)
    return _frozen(Identity(streams.seed, pop, profile, sampler.as_dict(values), landmark_model().names,
                            landmark_model().positions(values)))


def _frozen(identity: Identity) -> Identity:
    """Cached identities are shared by every request: make their data read-only."""
    identity.neutral.setflags(write=False)
    object.__setattr__(identity, "measurements", MappingProxyType(dict(identity.measurements)))
    return identity


def central_identity(profile: str) -> Identity:
    """The mean face of a profile: every measurement at its conditional median."""
    cat = catalogue()
    pop = next(p for p in cat.populations.values() if p.profiles == (profile,))
    sampler = _sampler(profile)
    values = sampler.central()
    lm = landmark_model()
    return _frozen(Identity(0, pop, profile, sampler.as_dict(values), lm.names, lm.positions(values)))
