"""Building a set of randomized forms from a FormSpec.

Each version holds the same multiset of items (section 3.5 of the source study: every
emotion at every intensity, the neutral faces, and the repeated items), in its own
constrained random order (`app.forms.shuffle`), after the practice items if any. Version k
is shuffled with its own generator, PCG64(SeedSequence([randomization_seed, k - 1])), so it
is the same whether 3 or 200 versions are asked for.

A face's params are emotion, intensity (0 for neutral), seed, population, size, format and
ruleset, in that order, population and ruleset left out when unset. Its URL is
base_url + "." + format + "?" + the other params urlencoded in that order, and its key is
whatever the injected `face_key(params)` returns (the service's cache key / ETag).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict

from app.forms.casting import Slot, population_for, seed_for
from app.forms.shuffle import ConstraintError, constrained_order
from app.forms.spec import FormSpec, canonical_json, spec_key
from app.forms.vocabulary import ANSWER_CHOICES, NEUTRAL
from app.query_string import urlencode

__all__ = [
    "PARAM_ORDER",
    "ConstraintError",
    "FaceKey",
    "FormItem",
    "FormSet",
    "FormSpec",
    "FormVersion",
    "build_form_set",
    "face_params",
    "image_url",
]

FaceKey = Callable[[dict], str]
# The order of a face's parameters in its URL; format is carried by the URL's suffix.
PARAM_ORDER = ("emotion", "intensity", "seed", "population", "size", "format", "ruleset")


class FormItem(BaseModel):
    """One face shown at one position of one version."""

    model_config = ConfigDict(frozen=True)

    version: int
    position: int  # 1-based, practice items first
    item_id: str  # "v03-p07"
    emotion: str
    intensity: int  # 0 for neutral
    seed: int
    population: str | None
    params: dict[str, str | int]
    url: str
    key: str
    correct_answer: str
    repeat_of: str | None  # item_id of the original this item repeats
    practice: bool


class FormVersion(BaseModel):
    model_config = ConfigDict(frozen=True)

    version: int  # 1-based
    items: list[FormItem]


class FormSet(BaseModel):
    """Every version of a form, with the spec that made it and that spec's key."""

    model_config = ConfigDict(frozen=True)

    key: str
    spec: FormSpec
    choices: list[str]
    versions: list[FormVersion]

    def items(self) -> Iterator[FormItem]:
        for version in self.versions:
            yield from version.items

    def version(self, number: int) -> FormVersion:
        return self.versions[number - 1]


@dataclass(frozen=True)
class _Planned:
    emotion: str
    intensity: int
    slot: Slot
    twin: int | None = None  # for a repeat: index of its original among the planned items


def face_params(spec: FormSpec, emotion: str, intensity: int, seed: int, population: str | None) -> dict:
    """The canonical parameters of one face; absent population/ruleset are left out."""
    values = {"emotion": emotion, "intensity": intensity, "seed": seed, "population": population,
              "size": spec.size, "format": spec.image_format, "ruleset": spec.ruleset}
    return {name: values[name] for name in PARAM_ORDER if values[name] is not None}


def image_url(base_url: str, params: dict) -> str:
    query = [(name, params[name]) for name in PARAM_ORDER if name in params and name != "format"]
    return f"{base_url}.{params['format']}?{urlencode(query)}"


def _test_items(spec: FormSpec, version_index: int) -> list[_Planned]:
    planned: list[_Planned] = []
    for e, emotion in enumerate(spec.emotions):
        for i, level in enumerate(spec.intensities):
            planned.append(_Planned(emotion, level, Slot(version_index, "item", len(planned), e, i)))
    for n in range(spec.neutral_items):
        slot = Slot(version_index, "item", len(planned), len(spec.emotions), n)
        planned.append(_Planned(NEUTRAL, 0, slot))
    if spec.repeats:
        originals = [k for k, p in enumerate(planned) if p.emotion != NEUTRAL
                     and p.intensity == spec.repeat_intensity]
        planned += [_Planned(planned[k].emotion, planned[k].intensity, planned[k].slot, twin=k)
                    for k in originals]
    return planned


def _practice_items(spec: FormSpec, version_index: int) -> list[_Planned]:
    planned = []
    for j in range(spec.practice_items):
        emotion = spec.practice_emotions[j % len(spec.practice_emotions)]
        slot = Slot(version_index, "practice", j, -1, j)
        planned.append(_Planned(emotion, 0 if emotion == NEUTRAL else 100, slot))
    return planned


def version_rng(spec: FormSpec, version: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence([spec.randomization_seed, version - 1])))


def _ordered(spec: FormSpec, version: int) -> tuple[list[_Planned], list[int]]:
    """The version's planned items and, for each position, the index of its item."""
    practice = _practice_items(spec, version - 1)
    test = _test_items(spec, version - 1)
    pairs = {}
    for k, item in enumerate(test):
        if item.twin is not None:
            pairs[k], pairs[item.twin] = item.twin, k
    order = constrained_order([p.emotion for p in test], pairs, version_rng(spec, version),
                              no_adjacent=spec.no_same_emotion_adjacent,
                              min_distance=spec.repeat_min_distance,
                              after=practice[-1].emotion if practice else None)
    offset = len(practice)
    return practice + test, list(range(offset)) + [offset + k for k in order]


def _repeat_links(planned: list[_Planned], order: list[int], offset: int,
                  item_ids: dict[int, str]) -> dict[int, str]:
    # Of two twins, the one shown later is the repeat, whichever was planned as the copy.
    position = {k: pos for pos, k in enumerate(order)}
    links = {}
    for k, p in enumerate(planned):
        if p.twin is not None:
            first, second = sorted((k, offset + p.twin), key=position.__getitem__)
            links[second] = item_ids[first]
    return links


def _build_version(spec: FormSpec, version: int, face_key: Callable[[dict], str]) -> FormVersion:
    planned, order = _ordered(spec, version)
    offset = spec.practice_items
    item_ids: dict[int, str] = {k: f"v{version:02d}-p{pos:02d}" for pos, k in enumerate(order, start=1)}
    repeat_of = _repeat_links(planned, order, offset, item_ids)
    items = []
    for position, k in enumerate(order, start=1):
        p = planned[k]
        population = population_for(spec, p.slot)
        seed = seed_for(spec, p.slot, population)
        params = face_params(spec, p.emotion, p.intensity, seed, population)
        items.append(FormItem(
            version=version, position=position, item_id=item_ids[k], emotion=p.emotion,
            intensity=p.intensity, seed=seed, population=population, params=params,
            url=image_url(spec.base_url, params), key=face_key(dict(params)),
            correct_answer=p.emotion,
            repeat_of=repeat_of.get(k),
            practice=p.slot.kind == "practice",
        ))
    return FormVersion(version=version, items=items)


def _memoized(face_key: FaceKey) -> FaceKey:
    # The same face appears in many items (all of them under the "set" policy): ask once.
    cache: dict[str, str] = {}

    def key(params: dict) -> str:
        text = canonical_json(params)
        if text not in cache:
            cache[text] = face_key(params)
        return cache[text]

    return key


def build_form_set(spec: FormSpec, face_key: FaceKey) -> FormSet:
    """Every version of the spec's form; `face_key(params)` names each image (its cache key)."""
    key = _memoized(face_key)
    versions = [_build_version(spec, v, key) for v in range(1, spec.versions + 1)]
    return FormSet(key=spec_key(spec), spec=spec, choices=list(ANSWER_CHOICES), versions=versions)
