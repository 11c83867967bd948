"""Which face identity (seed and population) draws each item.

A face's identity is its seed and population; the expression is its emotion and intensity.
Policies:

* "set": one identity for every item of every version, like the source study, whose
  caricatures were all drawn on one face (section 3.5);
* "version": one identity per version, so each version is a different person;
* "item": one identity per item, so no two items share a person;
* "stratified": one identity per population, and the items of each version spread over the
  populations as evenly as the composition allows (see `population_for`).

Seeds are derived from the randomization seed, never drawn from the shuffle's stream, so
changing an ordering rule does not change which faces are drawn. A repeated item always
takes its original's identity: the consistency check shows the same image twice.

Practice items follow the same policy with identities of their own, derived under a label
("practice") that no scored item's label starts with: a practice face is never a scored face
of the set, so no answer given while learning the task is also one of the data.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

from app.forms.spec import FormSpec


@dataclass(frozen=True)
class Slot:
    """Where an item sits in the design before shuffling, which is what its identity keys on."""

    version_index: int  # 0-based
    kind: str  # "item" (emotion or neutral) or "practice"
    index: int  # 0-based among items of that kind, in canonical order
    emotion_index: int  # row of the emotion x intensity grid (neutral: past the last emotion)
    level_index: int  # column of the grid (neutral: its ordinal among neutral items)


def derive_seed(randomization_seed: int, *parts: object) -> int:
    """A face seed in 0..2^63-1: the first 63 bits of SHA-256 over the seed and a label."""
    label = "|".join(["facestim-forms", str(randomization_seed), *map(str, parts)])
    return int.from_bytes(hashlib.sha256(label.encode("utf-8")).digest()[:8], "big") >> 1


def population_for(spec: FormSpec, slot: Slot) -> str | None:
    """The population an item is drawn from.

    Stratified sets use a Latin-square rotation over the emotion x intensity grid: item
    (e, i) of version k takes population (e + i + k) mod P. Each emotion's intensities then
    spread over the populations, so do the items at one intensity (hence the repeats), and
    over P consecutive versions every (emotion, intensity) cell is shown once per population.
    """
    if not spec.populations:
        return None
    if spec.identity != "stratified":
        return spec.populations[0]
    count = len(spec.populations)
    if slot.kind == "practice":
        return spec.populations[(slot.index + slot.version_index) % count]
    return spec.populations[(slot.emotion_index + slot.level_index + slot.version_index) % count]


def seed_for(spec: FormSpec, slot: Slot, population: str | None) -> int:
    """The face seed of an item under the spec's identity policy."""
    base = spec.randomization_seed
    if slot.kind == "practice":
        return _practice_seed(spec, slot, population)
    if spec.identity == "set":
        return derive_seed(base, "set")
    if spec.identity == "version":
        return derive_seed(base, "version", slot.version_index + 1)
    if spec.identity == "stratified":
        return derive_seed(base, "population", population)
    return derive_seed(base, "version", slot.version_index + 1, slot.kind, slot.index)


def _practice_seed(spec: FormSpec, slot: Slot, population: str | None) -> int:
    # The scored items' policy, one level apart: one practice person per set, per version,
    # per practice item or per population.
    base = spec.randomization_seed
    if spec.identity == "set":
        return derive_seed(base, "practice", "set")
    if spec.identity == "version":
        return derive_seed(base, "practice", "version", slot.version_index + 1)
    if spec.identity == "stratified":
        return derive_seed(base, "practice", "population", population)
    return derive_seed(base, "practice", "item", slot.version_index + 1, slot.index)
