"""A request's population text (and age) -> one validated `Population`, in canonical form.

Accepted forms (docs/data.md, "Populations"):

- a population id: a profile (`naw-18-25-female`, `3dfn-8-male`) or a named population of
  several profiles, the seed choosing one (`naw-18-25`, the default; `kenyan-18-30`);
- an age curve with an age: `3dfn-female` with age 8 is `3dfn-8-female`;
- a mixture `id:weight,id:weight,...` (or `id,id,...` for equal shares) of any of the above: the
  seed's `profile` stream picks a profile with probability proportional to its weight (a member
  of several profiles shares its weight equally between them). An age applies to every member
  that is an age curve. Each member once; at most 16 profiles once expanded.

The result's `id` is canonical, so that one population has one id and one cache key: a
mixture's profiles are expanded, merged, sorted and their weights reduced to the smallest
integers (`a:50,b:50` -> `a,b`; `b:3,a:1` -> `a:1,b:3`); a mixture that is exactly a named
population is that population (`naw-18-25-male,naw-18-25-female` -> `naw-18-25`), and a
mixture of one profile is that profile. Resolving a canonical id gives it back unchanged.
"""

from __future__ import annotations

import difflib
import math
import re
from fractions import Fraction
from functools import lru_cache

from app.errors import InputError
from app.grammar.norms import anthropometry
from app.grammar.profiles import Population

MAX_MEMBERS = 16  # profiles in a mixture, once its members are expanded and merged
MAX_PARTS = 2 * MAX_MEMBERS  # members written in the text
MAX_WEIGHT_SUM = 1_000_000  # of the canonical weights, so that a canonical id always resolves again
MAX_TEXT = 1024
_MEMBER_RE = re.compile(r"^([a-z0-9]+(?:-[a-z0-9]+)*)(?::(\d{1,7}))?$")
_AGE_RE = re.compile(r"^\d{1,3}$")


class PopulationError(InputError):
    """A population text or age a request gave that names no population; says what is allowed."""

    def __init__(self, message: str, field: str = "population", value: object = None,
                 allowed: str | None = None) -> None:
        super().__init__(message, field=field, value=value, allowed=allowed or allowed_text())


def _age_error(message: str, age: int, allowed: str | None = None) -> PopulationError:
    """An age the population does not take: the age's fault, so it names the age and the ages allowed."""
    return PopulationError(message, field="age", value=str(age), allowed=allowed or ages_text())


def resolve_population(text: str | None = None, age: int | str | None = None) -> Population:
    """The population `text` names (None: the default), at `age` for age curves.

    Raises PopulationError naming the bad value and what is allowed.
    """
    if text is not None and not isinstance(text, str):
        raise PopulationError(f"population {text!r} is not text; allowed: {allowed_text()}")
    if text is not None and len(text) > MAX_TEXT:
        raise PopulationError(f"population is {len(text)} characters long; allowed: at most {MAX_TEXT}")
    return _resolve(text, _age(age))


def _age(age: int | str | None) -> int | None:
    if age is None:
        return None
    if isinstance(age, bool) or not isinstance(age, (int, str)):
        raise PopulationError(f"age {age!r} is not a whole number of years; allowed: {ages_text()}", field="age",
                              value=age, allowed=ages_text())
    text = str(age).strip()
    if not _AGE_RE.match(text):
        raise PopulationError(f"age {age!r} is not a whole number of years; allowed: {ages_text()}", field="age",
                              value=age, allowed=ages_text())
    return int(text)


@lru_cache(maxsize=1024)
def _resolve(text: str | None, age: int | None) -> Population:
    cat = anthropometry()
    if text is None:
        if age is not None:
            raise _age_error(f"age={age} needs a population with an age curve; allowed: {ages_text()}", age)
        return cat.populations[cat.default_population]
    if "," not in text and ":" not in text:
        return _named(text, age)
    return _mixture(text, age)


def _named(pid: str, age: int | None) -> Population:
    cat = anthropometry()
    if pid in cat.curves:
        curve = cat.curves[pid]
        first, last = curve.ages
        if age is None:
            raise PopulationError(f"population {pid!r} is an age curve and needs an age; allowed: age= an integer "
                                  f"{first}..{last}, or one year's population such as {curve.member_at(first)!r}")
        if not first <= age <= last:
            raise _age_error(f"age={age} is outside the ages of {pid!r}; allowed: an integer {first}..{last}", age,
                             f"an integer {first}..{last} (the ages of {pid})")
        return cat.populations[curve.member_at(age)]
    if pid in cat.populations:
        if age is not None:
            raise _age_error(f"age={age} applies to age curves only; {pid!r} has a fixed age; allowed: "
                             f"{ages_text()}, or no age", age, f"{ages_text()}; or no age with {pid}")
        return cat.populations[pid]
    close = difflib.get_close_matches(pid, [*cat.populations, *cat.curves], n=3, cutoff=0.75)
    hint = f" (did you mean {', '.join(close)}?)" if close else ""
    raise PopulationError(f"unknown population {pid!r}{hint}; allowed: {allowed_text()}")


def _mixture(text: str, age: int | None) -> Population:
    parts = text.split(",")
    if len(parts) > MAX_PARTS:
        raise PopulationError(f"population mixture has {len(parts)} members; allowed: at most {MAX_PARTS}")
    members: list[tuple[str, int | None]] = []
    for part in parts:
        m = _MEMBER_RE.match(part.strip())
        if not m:
            raise PopulationError(f"population mixture member {part.strip()!r} is malformed; allowed: "
                                  "id or id:weight with a whole weight of up to 7 digits, e.g. "
                                  "naw-18-25-female:50,hk-chinese-18-35-female:50")
        weight = None if m.group(2) is None else int(m.group(2))
        if weight == 0:
            raise PopulationError(f"population mixture weight 0 of {m.group(1)!r} is out of range; allowed: a "
                                  "whole number from 1 (leave the member out to give it no share)")
        if any(pid == m.group(1) for pid, _ in members):
            raise PopulationError(f"population mixture member {m.group(1)!r} appears twice; give each member once "
                                  "(with the sum of its weights)", value=m.group(1), allowed="each member once")
        members.append((m.group(1), weight))
    if len({w is None for _, w in members}) > 1:
        raise PopulationError(f"population mixture {text!r} gives weights to some members only; allowed: "
                              "a weight for every member, or for none (equal shares)")
    shares: dict[str, Fraction] = {}
    for pid, weight in members:
        pop = _named(pid, age)  # its weight is shared between its profiles by their own weights
        for profile, share in zip(pop.profiles, pop.weights or (1,) * len(pop.profiles)):
            part = Fraction(weight or 1) * share / sum(pop.weights or (1,) * len(pop.profiles))
            shares[profile] = shares.get(profile, Fraction(0)) + part
    return _canonical(shares)


def _canonical(shares: dict[str, Fraction]) -> Population:
    cat = anthropometry()
    profiles = tuple(sorted(shares))
    if len(profiles) > MAX_MEMBERS:
        raise PopulationError(f"population mixture holds {len(profiles)} profiles once its members are expanded; "
                              f"allowed: at most {MAX_MEMBERS}")
    scale = math.lcm(*(shares[p].denominator for p in profiles))
    ints = [int(shares[p] * scale) for p in profiles]
    g = math.gcd(*ints)
    weights = tuple(w // g for w in ints)
    if sum(weights) > MAX_WEIGHT_SUM:
        raise PopulationError(f"population mixture weights reduce to {':'.join(map(str, weights))} (sum "
                              f"{sum(weights)}); allowed: weights whose smallest equivalent integers sum to at most "
                              f"{MAX_WEIGHT_SUM}")
    if len(profiles) == 1:
        return cat.populations[profiles[0]]
    equal = len(set(weights)) == 1
    if equal:
        named = _named_by_profiles().get(profiles)
        if named is not None:
            return cat.populations[named]
    pid = ",".join(profiles) if equal else ",".join(f"{p}:{w}" for p, w in zip(profiles, weights))
    info = cat.profile_info
    total = sum(weights)
    label = "mixture: " + "; ".join(f"{100 * w / total:.4g}% {info[p].label}" for p, w in zip(profiles, weights))
    source = "the seed's 'profile' stream picks a member by weight; members: " + "; ".join(
        f"{p}: {info[p].source}" for p in profiles)
    caution = " ".join(dict.fromkeys(info[p].caution for p in profiles))
    return Population(pid, label, profiles, source, caution, () if equal else weights)


@lru_cache(maxsize=1)
def _named_by_profiles() -> dict[tuple[str, ...], str]:
    """Named populations of several equally weighted profiles, by their profiles in canonical order."""
    return {p.profiles: p.id for p in anthropometry().populations.values()
            if len(p.profiles) > 1 and not p.weights and list(p.profiles) == sorted(p.profiles)}


@lru_cache(maxsize=1)
def _curve_members() -> frozenset[str]:
    cat = anthropometry()
    return frozenset(c.member_at(a) for c in cat.curves.values() for a in range(c.ages[0], c.ages[1] + 1))


def ages_text() -> str:
    curves = anthropometry().curves.values()
    return "; ".join(f"{c.id} with age {c.ages[0]}..{c.ages[1]}" for c in curves) or "no population has an age curve"


@lru_cache(maxsize=1)
def allowed_text() -> str:
    """What a population may be, in one sentence (for error messages and API documentation)."""
    cat = anthropometry()
    fixed = [p for p in cat.populations if p not in _curve_members()]
    curves = ", ".join(f"{c.member.replace('{age}', '<age>')} ({c.ages[0]}..{c.ages[1]})"
                       for c in cat.curves.values())
    return (f"a population id ({', '.join(fixed)}; by year of age: {curves}), an age curve with age= "
            f"({ages_text()}), or a mixture of them as id:weight,id:weight (e.g. "
            "naw-18-25-female:50,hk-chinese-18-35-female:50); see /v1/populations")
