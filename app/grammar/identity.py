"""A face's identity: its seed, population profile, sampled measurements and neutral landmarks.

The seed is the identity. Everything here depends only on (seed, population, asymmetry), the
population in its canonical form (`populations.resolve_population`):
the emotion, intensity, rule set and output format of a request never reach it, so one
character keeps its face across every expression (the tests pin this).

Faces are symmetric unless asymmetry is asked for: then each side of each part (brow, eye,
nostril, mouth corner, outline; `data/asymmetry.csv`) moves on its own by a seeded offset,
`asymmetry` times the part's SD, truncated at 2 SD.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np
from scipy.special import ndtr, ndtri

from app.errors import DataError
from app.grammar.andor import ParseGraph
from app.grammar.datafile import read_rows
from app.grammar.face_model import face_model
from app.grammar.landmarks import landmark_model, point_index
from app.grammar.norms import DATA_DIR, anthropometry
from app.grammar.populations import PopulationError, resolve_population
from app.grammar.profiles import Population, Profile
from app.grammar.sampling import MeasurementSampler
from app.grammar.seeding import SEED_MAX, SeedError, Streams, normalize_seed
from app.memo import memo
from app.quantities import bounded

ASYMMETRY_DECIMALS = 3

__all__ = ["Identity", "IdentitySpec", "PopulationError", "build_identity", "central_identity", "choose_profile",
           "identity_of", "population"]


@dataclass(frozen=True)
class IdentitySpec:
    """Who the face is: a seed, a population, how asymmetric. Validated and normalized here.

    The seed is normalized once, here: an integer 0..2^63-1 is the seed itself, any other
    text is hashed into one. The population id must exist (None: the default population);
    asymmetry is 0-1, rounded to 3 decimals.
    """

    seed: int | str = 0
    population: str | None = None  # any text resolve_population takes; canonical after construction
    asymmetry: float = 0.0
    age: int | str | None = None  # a year along an age curve; folded into the population's id

    def __post_init__(self) -> None:
        object.__setattr__(self, "seed", _seed(self.seed))
        object.__setattr__(self, "population", population(self.population, self.age).id)
        object.__setattr__(self, "age", None)  # "3dfn-female" at age 8 is "3dfn-8-female": one spec, one key
        object.__setattr__(self, "asymmetry", bounded(self.asymmetry, 0, 1, ASYMMETRY_DECIMALS, "asymmetry"))


def _seed(seed: int | str) -> int:
    try:
        return normalize_seed(seed)
    except SeedError as exc:
        raise SeedError(str(exc), field="seed", value=seed, allowed=f"an integer 0..{SEED_MAX}, or any other "
                        "text (hashed into a seed)") from None


@dataclass(frozen=True)
class Identity:
    seed: int
    population: Population
    profile: str
    measurements: Mapping[str, float]
    names: tuple[str, ...]  # landmark names, subject's left = "_l"
    neutral: np.ndarray  # (P, 2) mm, origin at the vertex, y down
    asymmetry: float = 0.0
    spec: IdentitySpec | None = None  # what named it (None for a profile's mean face)

    @property
    def profile_info(self) -> Profile:
        return anthropometry().profile_info[self.profile]

    @property
    def sex(self) -> str:
        return self.profile_info.sex

    def point(self, name: str) -> tuple[float, float]:
        x, y = self.neutral[point_index()[name]]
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


def population(text: str | None, age: int | str | None = None) -> Population:
    """The population a request names (see `populations.resolve_population`)."""
    return resolve_population(text, age)


@lru_cache(maxsize=256)  # every profile's sampler stays compiled (about a hundred profiles)
def _sampler(profile: str) -> MeasurementSampler:
    return MeasurementSampler(anthropometry(), profile)


def choose_profile(pop: Population, streams: Streams) -> str:
    """The seed's profile: stream 'profile' picks one, with probability by weight."""
    if len(pop.profiles) == 1:
        return pop.profiles[0]
    u = streams.uniform("profile")
    if not pop.weights:  # equal shares, as the default population has always chosen its sex
        k = int(u * len(pop.profiles))
        return pop.profiles[min(k, len(pop.profiles) - 1)]
    target, cumulative = u * sum(pop.weights), 0
    for profile, weight in zip(pop.profiles, pop.weights):
        cumulative += weight
        if target < cumulative:
            return profile
    return pop.profiles[-1]


def build_identity(seed: int | str = 0, population_id: str | None = None, asymmetry: float = 0.0) -> Identity:
    """The identity of a seed in a population: `identity_of` for values not yet in a spec."""
    return identity_of(IdentitySpec(seed, population_id, asymmetry))


@memo(maxsize=2048)  # resized to the memory budget when the service starts (app.api.app)
def identity_of(spec: IdentitySpec) -> Identity:
    """The identity a spec names (cached: games reuse a character across emotions)."""
    pop = population(spec.population)
    streams = Streams(spec.seed)
    profile = choose_profile(pop, streams)
    sampler = _sampler(profile)
    values = sampler.sample_values(streams)
    lm = landmark_model()
    points = lm.positions(np.array(values))
    if spec.asymmetry > 0.0:
        points = points + spec.asymmetry * _asymmetry_offsets(streams)
    return _frozen(Identity(spec.seed, pop, profile, dict(zip(sampler.names, values)), lm.names,
                            points, spec.asymmetry, spec))


@lru_cache(maxsize=1)
def _asymmetry_model() -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(group of each point or -1, SD per group side and axis as rows, stream names per row)."""
    names = landmark_model().names
    group = np.full(len(names), -1, dtype=np.intp)
    sds, streams = [], []
    index = point_index()
    for line, row in read_rows(DATA_DIR / "asymmetry.csv", ("group", "points", "sd_x_mm", "sd_y_mm")):
        for side in ("l", "r"):
            k = len(sds)
            for base in row["points"].split():
                name = f"{base}_{side}"
                if name not in index:
                    raise DataError(f"asymmetry.csv row {line}: unknown bilateral point {base!r}")
                group[index[name]] = k
            try:
                sds.append((float(row["sd_x_mm"]), float(row["sd_y_mm"])))
            except ValueError:
                raise DataError(f"asymmetry.csv row {line}: sd_x_mm and sd_y_mm must be numbers") from None
            streams.append(f"asymmetry:{row['group']}_{side}")
    return group, np.array(sds), streams


def _asymmetry_offsets(streams: Streams) -> np.ndarray:
    group, sds, names = _asymmetry_model()
    u = np.array([streams.uniforms(n, 2) for n in names])  # (groups, 2)
    # Truncated at 2 SD: the inverse CDF of a uniform squeezed into [Phi(-2), Phi(2)].
    z = ndtri(ndtr(-2.0) + u * (ndtr(2.0) - ndtr(-2.0)))
    per_group = np.vstack([z * sds, np.zeros((1, 2))])
    return per_group[group]


def _frozen(identity: Identity) -> Identity:
    """Cached identities are shared by every request: make their data read-only (the measurements
    are a dict made for this identity alone, so a read-only view of it is enough)."""
    identity.neutral.setflags(write=False)
    object.__setattr__(identity, "measurements", MappingProxyType(identity.measurements))
    return identity


def central_identity(profile: str) -> Identity:
    """The mean face of a profile: every measurement at its conditional median."""
    pop = resolve_population(profile)
    sampler = _sampler(profile)
    values = sampler.central()
    lm = landmark_model()
    return _frozen(Identity(0, pop, profile, sampler.as_dict(values), lm.names, lm.positions(values)))
