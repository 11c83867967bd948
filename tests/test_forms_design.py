"""Form sets: the study's composition, the ordering rules, determinism and identity policies."""

from __future__ import annotations

import hashlib
import json
import re
from collections import Counter
from itertools import pairwise
from urllib.parse import parse_qsl, urlsplit

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from app.forms.design import ConstraintError, FormSet, FormSpec, build_form_set
from app.forms.spec import spec_key
from app.forms.vocabulary import EMOTIONS


def fake_face_key(params: dict) -> str:
    return hashlib.sha256(json.dumps(sorted(params.items())).encode()).hexdigest()[:24]


def build(**spec: object) -> FormSet:
    return build_form_set(FormSpec(**spec), fake_face_key)


@pytest.fixture(scope="module")
def default_set() -> FormSet:
    return build()


SPECS = [
    {},
    {"randomization_seed": 12345, "versions": 25},
    {"practice_items": 3, "practice_emotions": ["neutral", "happiness"]},
    {"neutral_items": 3, "repeat_min_distance": 6},
    {"emotions": ["anger", "fear"], "intensities": [50, 100], "repeat_intensity": 100, "neutral_items": 0},
    {"emotions": ["anger"], "intensities": [25, 50], "repeat_intensity": None, "neutral_items": 2},
    {"identity": "stratified", "populations": ["naw-18-25-female", "naw-18-25-male"]},
    {"repeat_intensity": 0, "no_same_emotion_adjacent": False, "repeat_min_distance": 1},
    {"intensities": [10, 20, 30, 40, 50, 60, 70, 80, 90, 100], "repeat_intensity": 100, "identity": "item"},
]


def test_default_set_reproduces_the_study_design(default_set: FormSet) -> None:
    assert len(default_set.versions) == 10
    for version in default_set.versions:
        items = version.items
        assert len(items) == 31
        originals = [i for i in items if i.repeat_of is None and i.emotion != "neutral"]
        repeats = [i for i in items if i.repeat_of is not None]
        neutral = [i for i in items if i.emotion == "neutral"]
        assert Counter((i.emotion, i.intensity) for i in originals) == {
            (e, level): 1 for e in EMOTIONS for level in (25, 50, 75, 100)}
        assert len(neutral) == 1 and neutral[0].intensity == 0
        assert sorted(i.emotion for i in repeats) == sorted(EMOTIONS)
        assert {i.intensity for i in repeats} == {75}
        assert not any(i.practice for i in items)


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: ",".join(s) or "defaults")
def test_every_version_is_a_valid_order_of_the_same_items(spec: dict) -> None:
    form_set = build(**spec)
    rules = form_set.spec
    multisets = {tuple(sorted(Counter((i.emotion, i.intensity, i.practice) for i in v.items).items()))
                 for v in form_set.versions}
    assert len(multisets) == 1
    for version in form_set.versions:
        items = version.items
        assert [i.position for i in items] == list(range(1, len(items) + 1))
        assert all(i.item_id == f"v{version.version:02d}-p{i.position:02d}" for i in items)
        practice = [i for i in items if i.practice]
        assert items[:len(practice)] == practice
        assert len(practice) == rules.practice_items
        test = items[len(practice):]
        if rules.no_same_emotion_adjacent:
            assert all(a.emotion != b.emotion for a, b in pairwise(test))
        by_id = {i.item_id: i for i in items}
        repeats = [i for i in test if i.repeat_of is not None]
        assert len(repeats) == (len(rules.emotions) if rules.repeats else 0)
        for item in repeats:
            original = by_id[item.repeat_of]
            assert original.repeat_of is None
            assert (original.emotion, original.intensity, original.key) == (item.emotion, item.intensity, item.key)
            assert item.position - original.position >= rules.repeat_min_distance
        assert all(i.correct_answer == i.emotion for i in items)


def test_practice_items_come_first_at_full_intensity() -> None:
    items = build(practice_items=3, practice_emotions=["neutral", "happiness"]).version(1).items
    assert [(i.emotion, i.intensity, i.practice) for i in items[:3]] == [
        ("neutral", 0, True), ("happiness", 100, True), ("neutral", 0, True)]
    assert len(items) == 34 and not any(i.practice for i in items[3:])


def _scored_and_practice_keys(form_set: FormSet) -> tuple[set[str], set[str]]:
    scored = {i.key for i in form_set.items() if not i.practice}
    return scored, {i.key for i in form_set.items() if i.practice}


@pytest.mark.parametrize("spec", [
    {"identity": "version", "practice_items": 1},
    {"practice_items": 1},
    {"practice_items": 2, "practice_emotions": ["neutral", "happiness"], "repeat_intensity": 100},
    {"identity": "item", "practice_items": 3, "practice_emotions": ["anger"]},
    {"identity": "stratified", "populations": ["naw-18-25-female", "naw-18-25-male"], "practice_items": 4,
     "practice_emotions": ["neutral", "fear"]},
])
def test_no_practice_face_is_a_scored_face(spec: dict) -> None:
    form_set = build(**spec)
    scored, practice = _scored_and_practice_keys(form_set)
    assert practice and scored.isdisjoint(practice)
    scored_urls = {i.url for i in form_set.items() if not i.practice}
    assert not any(i.url in scored_urls for i in form_set.items() if i.practice)


_RANDOM_SPECS = st.fixed_dictionaries({
    "identity": st.sampled_from(["set", "version", "item", "stratified"]),
    "practice_items": st.integers(1, 6),
    "practice_emotions": st.lists(st.sampled_from(["neutral", *EMOTIONS]), min_size=1, max_size=4),
    "emotions": st.lists(st.sampled_from(EMOTIONS), min_size=2, max_size=6, unique=True),
    "intensities": st.lists(st.integers(1, 100), min_size=1, max_size=4, unique=True),
    "neutral_items": st.integers(0, 3),
    "randomization_seed": st.integers(0, 2**63 - 1),
    "versions": st.integers(1, 4),
})


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_RANDOM_SPECS)
def test_no_practice_image_key_is_a_scored_image_key_in_any_spec(spec: dict) -> None:
    spec = {**spec, "repeat_intensity": spec["intensities"][-1]}
    if spec["identity"] == "stratified":
        spec["populations"] = ["naw-18-25-female", "naw-18-25-male", "naw-26-40-female"]
    try:
        form_set = build(**spec)
    except ConstraintError:
        return  # a design that cannot be ordered has no images
    scored, practice = _scored_and_practice_keys(form_set)
    assert scored.isdisjoint(practice)


def test_same_seed_same_set_other_seed_other_orders() -> None:
    first, again, other = build(randomization_seed=7), build(randomization_seed=7), build(randomization_seed=8)
    assert first.model_dump() == again.model_dump()
    orders = [[(i.emotion, i.intensity) for i in v.items] for v in first.versions]
    other_orders = [[(i.emotion, i.intensity) for i in v.items] for v in other.versions]
    assert orders != other_orders
    assert len({tuple(o) for o in orders}) == 10  # versions differ from each other too


def test_a_version_does_not_depend_on_how_many_were_asked_for() -> None:
    few, many = build(versions=3), build(versions=40)
    assert few.versions == many.versions[:3]


def test_set_key_names_the_design() -> None:
    key = spec_key(FormSpec())
    assert re.fullmatch(r"[0-9a-f]{64}", key)
    assert build().key == key
    assert spec_key(FormSpec(emotions=list(reversed(EMOTIONS)), intensities=[100, 75, 50, 25])) == key
    assert spec_key(FormSpec(randomization_seed=1)) != key
    assert spec_key(FormSpec(size=256)) != key


def test_a_set_key_of_the_previous_design_algorithm_names_no_current_set() -> None:
    # Under facestim.forms/2 practice items shared the scored faces' identities: the same spec now
    # builds other forms, so its old key must not be the key of the new set.
    spec = FormSpec(practice_items=1)
    old = hashlib.sha256(json.dumps({"algorithm": "facestim.forms/2",
                                     "spec": spec.model_dump(mode="json", exclude={"base_url"})},
                                    sort_keys=True, separators=(",", ":")).encode()).hexdigest()
    assert build(practice_items=1).key != old


def test_items_carry_canonical_params_url_and_key(default_set: FormSet) -> None:
    for item in default_set.items():
        assert list(item.params) == ["emotion", "intensity", "seed", "size", "format"]
        assert item.params == {"emotion": item.emotion, "intensity": item.intensity, "seed": item.seed,
                               "size": 512, "format": "png"}
        url = urlsplit(item.url)
        assert url.path == "/v1/faces.png"
        assert parse_qsl(url.query) == [("emotion", item.emotion), ("intensity", str(item.intensity)),
                                        ("seed", str(item.seed)), ("size", "512")]
        assert item.key == fake_face_key(item.params)


def test_population_and_ruleset_go_into_params_and_url() -> None:
    item = build(populations=["naw-18-25-female"], ruleset="paper-2010", image_format="svg",
                 base_url="https://faces.example.org/v1/faces").version(1).items[0]
    assert list(item.params) == ["emotion", "intensity", "seed", "population", "size", "format", "ruleset"]
    assert item.url.startswith("https://faces.example.org/v1/faces.svg?")
    assert dict(parse_qsl(urlsplit(item.url).query))["population"] == "naw-18-25-female"
    assert dict(parse_qsl(urlsplit(item.url).query))["ruleset"] == "paper-2010"


def _seeds(version) -> list[int]:
    return [i.seed for i in version.items]


@pytest.mark.parametrize("policy", ["set", "version", "item"])
def test_identity_policies(policy: str) -> None:
    form_set = build(identity=policy, randomization_seed=3)
    all_seeds = {i.seed for i in form_set.items()}
    if policy == "set":
        assert len(all_seeds) == 1
    elif policy == "version":
        assert [len(set(_seeds(v))) for v in form_set.versions] == [1] * 10
        assert len(all_seeds) == 10
    else:
        for version in form_set.versions:
            originals = [i.seed for i in version.items if i.repeat_of is None]
            assert len(set(originals)) == len(originals) == 25
    for version in form_set.versions:  # a repeat is the same image as its original
        by_id = {i.item_id: i for i in version.items}
        assert all(i.seed == by_id[i.repeat_of].seed for i in version.items if i.repeat_of)
    assert all(0 <= s < 2**63 for s in all_seeds)
    assert {i.seed for i in build(identity=policy, randomization_seed=4).items()}.isdisjoint(all_seeds)


def test_item_seeds_follow_the_item_not_its_position() -> None:
    a, b = build(identity="item", randomization_seed=5), build(identity="item", randomization_seed=5,
                                                                repeat_min_distance=3)
    seeds = {(i.emotion, i.intensity, i.seed) for i in a.version(2).items}
    assert seeds == {(i.emotion, i.intensity, i.seed) for i in b.version(2).items}


def test_stratified_identity_balances_populations() -> None:
    pops = ["naw-18-25-female", "naw-18-25-male"]
    form_set = build(identity="stratified", populations=pops)
    seed_of = {}
    for version in form_set.versions:
        counts = Counter(i.population for i in version.items)
        assert set(counts) == set(pops) and abs(counts[pops[0]] - counts[pops[1]]) <= 1
        for emotion in EMOTIONS:
            per = Counter(i.population for i in version.items if i.emotion == emotion and not i.repeat_of)
            assert per[pops[0]] == per[pops[1]] == 2
        for item in version.items:
            assert seed_of.setdefault(item.population, item.seed) == item.seed  # one face per population
    assert len(set(seed_of.values())) == 2
    pair = [{(i.emotion, i.intensity): i.population for i in form_set.version(v).items} for v in (1, 2)]
    assert all(pair[0][cell] != pair[1][cell] for cell in pair[0])  # rotated between versions


def test_forms_stratify_by_any_population_id() -> None:
    """Profiles by age, groups of both sexes and other ancestries; each item's URL names its population."""
    from app.grammar.identity import population

    pops = ["3dfn-8-female", "kenyan-18-30", "naw-18-25-male"]
    form_set = build(identity="stratified", populations=pops)
    for pid in pops:
        assert population(pid).id == pid  # the domain check the HTTP layer makes
    for version in form_set.versions:
        counts = Counter(i.population for i in version.items)
        assert set(counts) == set(pops) and max(counts.values()) - min(counts.values()) <= 1
        for item in version.items:
            assert dict(parse_qsl(urlsplit(item.url).query))["population"] == item.population


def test_a_mixture_is_refused_with_the_reason() -> None:
    with pytest.raises(ValidationError) as caught:
        FormSpec(populations=["naw-18-25-female:50,kenyan-18-30-female:50"])
    message = str(caught.value)
    assert "a mixture" in message and "CSV" in message and "stratified" in message


@pytest.mark.parametrize(("spec", "field", "fragment"), [
    ({"intensities": [0, 50]}, "intensities", "intensities=0 is out of range; allowed: an integer 1..100"),
    ({"intensities": [25, 25]}, "intensities", "lists 25 twice"),
    ({"intensities": []}, "intensities", "non-empty"),
    ({"emotions": ["joy"]}, "emotions", "emotions has 'joy'; allowed: happiness, sadness"),
    ({"emotions": ["neutral"]}, "emotions", "neutral_items"),
    ({"versions": 201}, "versions", "versions=201 is out of range; allowed: an integer 1..200"),
    ({"versions": True}, "versions", "versions=True is not an integer"),
    ({"neutral_items": -1}, "neutral_items", "neutral_items=-1 is out of range"),
    ({"size": 8}, "size", "size=8 is out of range; allowed: an integer 32..2048"),
    ({"randomization_seed": -1}, "randomization_seed", "randomization_seed=-1 is out of range"),
    ({"repeat_intensity": 60}, "", "repeat_intensity=60 is not among intensities [25, 50, 75, 100]"),
    ({"identity": "stratified"}, "", "identity='stratified' needs populations"),
    ({"populations": ["a", "b"]}, "", "identity='set' draws every face from one population"),
    ({"populations": ["bad id"]}, "populations", "populations has 'bad id'"),
    ({"practice_emotions": ["bored"]}, "practice_emotions", "practice_emotions has 'bored'"),
    ({"base_url": "/v1/faces/"}, "base_url", "trailing '/'"),
    ({"ruleset": "a b"}, "ruleset", "ruleset='a b'"),
    ({"image_format": "jpg"}, "image_format", "'png' or 'svg'"),
    ({"identity": "person"}, "identity", "'set', 'version', 'item' or 'stratified'"),
    ({"version": 3}, "version", "Extra inputs are not permitted"),
])
def test_invalid_specs_name_field_value_and_allowed(spec: dict, field: str, fragment: str) -> None:
    with pytest.raises(ValidationError) as caught:
        FormSpec(**spec)
    errors = caught.value.errors()
    assert len(errors) == 1
    assert ".".join(str(p) for p in errors[0]["loc"]) == field
    assert fragment in errors[0]["msg"]


@pytest.mark.parametrize("value", [None, 0])
def test_repeats_can_be_disabled(value: object) -> None:
    form_set = build(repeat_intensity=value)
    assert form_set.spec.repeat_intensity is None
    assert all(len(v.items) == 25 and not any(i.repeat_of for i in v.items) for v in form_set.versions)


@pytest.mark.parametrize(("spec", "fragment"), [
    ({"emotions": ["anger"], "neutral_items": 0}, "5 items are 'anger', at most 3 allowed"),
    ({"emotions": ["anger"], "neutral_items": 1}, "5 items are 'anger', at most 3 allowed"),
    ({"emotions": ["anger"], "intensities": [75], "neutral_items": 1, "no_same_emotion_adjacent": False,
      "repeat_min_distance": 3}, "repeat_min_distance=3 cannot be met in a form of 3 items"),
])
def test_unsatisfiable_orders_raise_a_clear_error(spec: dict, fragment: str) -> None:
    with pytest.raises(ConstraintError, match=re.escape(fragment)):
        build(**spec)


@pytest.mark.parametrize("practice_emotions", [["neutral"], ["neutral", "anger"]])
def test_the_first_test_item_differs_from_the_last_practice_item(practice_emotions: list[str]) -> None:
    spec = FormSpec(practice_items=len(practice_emotions), practice_emotions=practice_emotions, versions=200)
    fs = build_form_set(spec, fake_face_key)
    for version in fs.versions:
        last_practice = [i for i in version.items if i.practice][-1]
        first_test = next(i for i in version.items if not i.practice)
        assert first_test.emotion != last_practice.emotion, version.version


@pytest.mark.parametrize("base_url", ["/v1/a,b", '/v1/a"b', "//evil.example", "//evil.example/v1/faces",
                                      "https://faces.example.org:99999/v1/faces", "https://faces.example.org:0/x"])
def test_base_url_may_not_hold_what_a_csv_cell_cannot_or_another_host(base_url: str) -> None:
    with pytest.raises(ValidationError, match="base_url"):
        FormSpec(base_url=base_url)


def test_the_answer_choices_are_the_catalogues_emotions() -> None:
    from app.forms.vocabulary import ANSWER_CHOICES, normalize_answer
    from app.grammar.emotions import emotion_catalogue

    cat = emotion_catalogue()
    assert set(ANSWER_CHOICES) == set(cat.emotions)
    for emotion in cat.emotions.values():
        for word in (emotion.id, emotion.label, *emotion.synonyms):
            assert normalize_answer(f"  {word.upper()} ") == emotion.id, word
    assert normalize_answer("boredom") is None


@pytest.mark.parametrize("base_url", ["/v1/faces", "/lab/faces", "https://faces.example.org:8443/v1/faces",
                                      "http://127.0.0.1:65535/v1/faces"])
def test_base_url_takes_paths_and_http_urls(base_url: str) -> None:
    assert FormSpec(base_url=base_url).base_url == base_url
