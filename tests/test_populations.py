"""A request's population text and age -> one canonical population (profiles, named, curves, mixtures)."""

from __future__ import annotations

from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.grammar.identity import build_identity, choose_profile
from app.grammar.norms import anthropometry
from app.grammar.populations import (
    MAX_MEMBERS,
    MAX_PARTS,
    MAX_WEIGHT_SUM,
    PopulationError,
    allowed_text,
    resolve_population,
)
from app.grammar.seeding import Streams

CAT = anthropometry()
PROFILES = sorted(CAT.profiles)
NAMED = sorted(CAT.populations)


def test_the_default_is_unchanged() -> None:
    pop = resolve_population(None)
    assert pop.id == "naw-18-25" and pop.profiles == ("naw-18-25-female", "naw-18-25-male") and not pop.weights
    assert pop.label == "North American White, 18-25, female or male by seed (Farkas)"


@pytest.mark.parametrize("pid", NAMED)
def test_every_named_population_resolves_to_itself(pid: str) -> None:
    assert resolve_population(pid).id == pid


@pytest.mark.parametrize(("text", "age", "expected"), [
    ("3dfn-female", 8, "3dfn-8-female"),
    ("3dfn-male", "40", "3dfn-40-male"),
    ("3dfn", 3, "3dfn-3"),
    ("3dfn", " 12 ", "3dfn-12"),
    ("3dfn-8-female", None, "3dfn-8-female"),
])
def test_an_age_curve_with_an_age_is_one_years_population(text: str, age, expected: str) -> None:
    assert resolve_population(text, age).id == expected


@pytest.mark.parametrize(("text", "expected", "weights"), [
    ("naw-18-25-female:50,hk-chinese-18-35-female:50", "hk-chinese-18-35-female,naw-18-25-female", ()),
    ("naw-18-25-female:1,hk-chinese-18-35-female:3", "hk-chinese-18-35-female:3,naw-18-25-female:1", (3, 1)),
    ("naw-18-25-female:50,naw-18-25:50,kenyan-18-30-male:50",  # a profile reached twice: its shares add up
     "kenyan-18-30-male:2,naw-18-25-female:3,naw-18-25-male:1", (2, 3, 1)),
    ("naw-18-25-male,naw-18-25-female", "naw-18-25", ()),  # exactly the named population
    ("naw-18-25-female:70", "naw-18-25-female", ()),  # one member is that member
    ("naw-18-25:50,kenyan-18-30-female:50",  # a member of two profiles shares its weight between them
     "kenyan-18-30-female:2,naw-18-25-female:1,naw-18-25-male:1", (2, 1, 1)),
    ("3dfn-female:1,3dfn-male:1", "3dfn-8", ()),  # with age 8, below
])
def test_mixtures_are_canonical(text: str, expected: str, weights: tuple[int, ...]) -> None:
    age = 8 if "3dfn" in text else None
    pop = resolve_population(text, age)
    assert pop.id == expected and pop.weights == weights
    assert resolve_population(pop.id).id == pop.id  # the canonical id resolves to itself


def test_a_mixture_says_what_it_is() -> None:
    pop = resolve_population("naw-18-25-female:1,hk-chinese-18-35-female:3")
    assert pop.label.startswith("mixture: 75% Hong Kong Chinese") and "25% North American White" in pop.label
    assert "mostly borrowed" in pop.label and pop.source and pop.caution
    assert pop.shares == (0.75, 0.25)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(PROFILES + ["naw-18-25", "kenyan-18-30", "3dfn-30"]),
                          st.integers(1, 9_999_999) | st.integers(1, 100)), min_size=1, max_size=MAX_PARTS,
                unique_by=lambda member: member[0]))
def test_canonical_ids_are_fixed_points_and_ignore_order(members: list[tuple[str, int]]) -> None:
    text = ",".join(f"{p}:{w}" for p, w in members)
    try:
        pop = resolve_population(text)
    except PopulationError as exc:  # only weights too fine to keep, or too many profiles, are refused
        assert f"at most {MAX_WEIGHT_SUM}" in str(exc) or f"at most {MAX_MEMBERS}" in str(exc)
        return
    assert resolve_population(pop.id) == pop
    assert resolve_population(",".join(f"{p}:{w}" for p, w in reversed(members))).id == pop.id
    if all(w < 5_000_000 for _, w in members):
        doubled = resolve_population(",".join(f"{p}:{2 * w}" for p, w in members))
        assert doubled.id == pop.id  # only the ratios count
    assert sum(pop.weights) <= MAX_WEIGHT_SUM
    assert set(pop.profiles) <= set(CAT.profiles)


@pytest.mark.parametrize(("text", "age", "fragments"), [
    ("martians", None, ["'martians'", "allowed:", "naw-18-25", "3dfn-<age>-female"]),
    ("naw-18-25-males", None, ["did you mean naw-18-25-male"]),
    ("NAW-18-25", None, ["'NAW-18-25'"]),
    ("", None, ["''"]),
    ("3dfn-female", None, ["age curve", "age= an integer 3..40", "'3dfn-3-female'"]),
    ("3dfn-female", 2, ["age=2", "3..40"]),
    ("3dfn-female", 41, ["age=41"]),
    ("3dfn-female", "eight", ["'eight'", "whole number of years"]),
    ("3dfn-female", 8.5, ["8.5"]),
    ("3dfn-female", True, ["True"]),
    ("naw-18-25", 20, ["age=20", "fixed age", "3dfn-female with age 3..40"]),
    (None, 8, ["age=8", "age curve"]),
    ("naw-18-25-female:50,martians:50", None, ["'martians'"]),
    ("naw-18-25-female:50,naw-18-25-female:50", None, ["'naw-18-25-female' appears twice", "once"]),
    ("naw-18-25-female,hk-chinese-18-35-male,naw-18-25-female", None, ["'naw-18-25-female' appears twice"]),
    ("3dfn-female,3dfn-female", 8, ["'3dfn-female' appears twice"]),
    ("naw-18-25-female:50,naw-18-25-male", None, ["weights to some members only"]),
    ("naw-18-25-female:0,naw-18-25-male:1", None, ["weight 0", "from 1"]),
    ("naw-18-25-female:999999,naw-18-25-male:2", None, ["sum 1000001", "at most 1000000"]),
    ("naw-18-25-female:12345678,naw-18-25-male:1", None, ["malformed", "7 digits"]),
    ("naw-18-25-female:-1,naw-18-25-male:1", None, ["'naw-18-25-female:-1'", "malformed"]),
    ("naw-18-25-female:1.5,naw-18-25-male:1", None, ["malformed", "whole weight"]),
    ("naw-18-25-female,,naw-18-25-male", None, ["''", "malformed"]),
    (",".join(["naw-18-25-female"] * (MAX_PARTS + 1)), None, [f"{MAX_PARTS + 1} members", "at most"]),
    (",".join(f"3dfn-{a}" for a in range(3, 12)), None, ["18 profiles", f"at most {MAX_MEMBERS}"]),
    ("x" * 2000, None, ["2000 characters"]),
    (42, None, ["42", "not text"]),
])
def test_bad_populations_name_the_value_and_what_is_allowed(text, age, fragments: list[str]) -> None:
    with pytest.raises(PopulationError) as info:
        resolve_population(text, age)
    assert isinstance(info.value, ValueError)
    for fragment in fragments:
        assert fragment in str(info.value), str(info.value)


def test_the_allowed_text_names_every_population_or_its_pattern() -> None:
    text = allowed_text()
    for pid in CAT.populations:
        if not pid.startswith("3dfn"):
            assert pid in text, pid
    for curve in CAT.curves.values():
        assert curve.id in text and curve.member.replace("{age}", "<age>") in text


@pytest.mark.parametrize(("text", "weights"), [
    ("naw-18-25-female:1,hk-chinese-18-35-female:3", {"hk-chinese-18-35-female": 0.75, "naw-18-25-female": 0.25}),
    ("kenyan-18-30-male:2,saudi-20-24-female:1,3dfn-10-male:1",
     {"kenyan-18-30-male": 0.5, "saudi-20-24-female": 0.25, "3dfn-10-male": 0.25}),
    ("naw-18-25", {"naw-18-25-female": 0.5, "naw-18-25-male": 0.5}),
])
def test_the_seed_picks_members_by_weight(text: str, weights: dict[str, float]) -> None:
    pop = resolve_population(text)
    n = 10_000
    counts = Counter(choose_profile(pop, Streams(seed)) for seed in range(n))
    for profile, p in weights.items():
        se = (p * (1 - p) / n) ** 0.5
        assert abs(counts[profile] / n - p) < 4 * se, (profile, counts[profile])


def test_equal_mixtures_choose_as_the_default_population_does() -> None:
    """The default's faces keep their sex: an equal-share choice is int(u * members), as it always was."""
    pop = resolve_population("naw-18-25")
    for seed in range(200):
        u = Streams(seed).uniform("profile")
        assert choose_profile(pop, Streams(seed)) == pop.profiles[int(u * 2)]
        assert build_identity(seed).profile == build_identity(seed, "naw-18-25-male,naw-18-25-female").profile


def test_one_identity_per_seed_and_canonical_population() -> None:
    a = build_identity(5, resolve_population("naw-18-25-female:1,kenyan-18-30-female:1").id)
    b = build_identity(5, "kenyan-18-30-female,naw-18-25-female")
    assert a is b  # cached under the canonical id
    assert a.profile in ("naw-18-25-female", "kenyan-18-30-female")
    assert a.profile_info.sex == a.sex == "female"
