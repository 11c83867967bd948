"""Query parsing and canonical form: what a request means, whichever way it is spelled."""

from __future__ import annotations

import hashlib
import json
from urllib.parse import urlencode

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.api.face_params import face_params, parse_face, parse_transition, transition_params
from app.api.problems import Problem
from app.errors import InputError
from app.grammar.seeding import SEED_MAX, normalize_seed
from app.request import FaceRequest
from app.versions import model_key

face_from_query = parse_face


def canon(query: str, suffix: str | None = None) -> dict:
    return face_from_query(query, suffix).canonical


def problem(query: str, suffix: str | None = None) -> Problem:
    with pytest.raises(Problem) as info:
        face_from_query(query, suffix)
    return info.value


def test_defaults_are_filled_in() -> None:
    assert canon("") == {
        "emotion": "neutral", "intensity": 100, "seed": 0, "format": "svg", "size": 512, "aus": None,
        "blend": None, "variant": "table-2.2", "ruleset": "refined", "population": "naw-18-25", "asymmetry": 0,
        "stroke": "#000000", "background": "#ffffff", "line_width": 1, "padding": 0.04, "crop": "head",
    }


@pytest.mark.parametrize(("word", "emotion"), [
    ("happy", "happiness"), ("satisfaction", "happiness"), ("Happy", "happiness"), ("angry", "anger"),
    ("afraid", "fear"), ("sad", "sadness"), ("disgusted", "disgust"), ("surprised", "surprise"),
    ("neutral", "neutral"), ("fear", "fear"), ("satisfação", "happiness"),
])
def test_synonyms_resolve_to_emotion_ids(word: str, emotion: str) -> None:
    assert canon(f"emotion={word}")["emotion"] == emotion
    assert face_from_query(f"emotion={word}").key == face_from_query(f"emotion={emotion}").key


@pytest.mark.parametrize(("text", "value"), [
    ("50", 50), ("50.0", 50), ("050", 50), ("33.333", 33.33), ("66.666", 66.67), ("0", 0), ("100", 100),
    ("1e1", 10), ("0.005", 0.01), (".5", 0.5), ("100.00", 100),
])
def test_intensity_is_normalized(text: str, value: float) -> None:
    assert canon(f"intensity={text}")["intensity"] == value


def test_equal_intensities_share_a_key() -> None:
    keys = {face_from_query(f"emotion=anger&intensity={t}").key for t in ("50", "50.0", "50.001", "5e1")}
    assert len(keys) == 1


@pytest.mark.parametrize(("text", "seed"), [
    ("0", 0), ("42", 42), ("007", 7), (str(SEED_MAX), SEED_MAX), ("participant-7", normalize_seed("participant-7")),
    ("josé", normalize_seed("josé")), ("3.5", normalize_seed("3.5")),
])
def test_seed_canonical_form_is_the_integer(text: str, seed: int) -> None:
    from urllib.parse import quote

    assert canon(f"seed={quote(text)}")["seed"] == seed


@pytest.mark.parametrize(("text", "colour"), [
    ("%23000", "#000000"), ("%23FFF", "#ffffff"), ("%23a1B2c3", "#a1b2c3"), ("navy", "#000080"),
    ("Black", "#000000"), ("333", "#333333"), ("grey", "#808080"),
])
def test_colours_become_rrggbb(text: str, colour: str) -> None:
    assert canon(f"stroke={text}")["stroke"] == colour


def test_transparent_background() -> None:
    q = face_from_query("background=transparent")
    assert q.canonical["background"] == "transparent" and q.drawing.background is None
    assert face_from_query("background=none").key == q.key


def test_action_unit_vector_is_canonical() -> None:
    assert canon("aus=15:E,1:60,4:80")["aus"] == "1:60,4:80,15:100"
    assert canon("aus=AU12")["aus"] == "12:100"
    assert canon("aus=5B")["aus"] == "5:40"
    assert face_from_query("aus=1:60.0,4:80").key == face_from_query("aus=4:80,1:60").key


def test_blend_is_ordered_by_weight_and_ties_keep_their_order() -> None:
    assert canon("blend=disgusted:30,angry:70")["blend"] == "anger:70,disgust:30"
    assert canon("blend=fear:50,surprise:50")["blend"] == "fear:50,surprise:50"
    assert canon("blend=surprise:50,fear:50")["blend"] == "surprise:50,fear:50"
    assert canon("blend=anger:70")["emotion"] is None


def test_blend_with_neutral_emotion_is_allowed() -> None:
    assert canon("emotion=neutral&blend=anger:70,disgust:30")["blend"] == "anger:70,disgust:30"


def test_variants() -> None:
    assert canon("emotion=anger&variant=10%2B23%2B25")["variant"] == "10+23+25"
    assert canon("emotion=anger&variant=10+23+25")["variant"] == "10+23+25"  # an unencoded "+"
    assert canon("emotion=anger&variant=random")["variant"] == "random"
    assert "variant" in problem("emotion=happiness&variant=10+23+25").body("/")["parameter"]


def test_suffix_and_format() -> None:
    assert canon("", "png")["format"] == "png"
    assert canon("format=png", "png")["format"] == "png"
    p = problem("format=svg", "png")
    assert p.status == 400 and p.kind == "conflicting-parameters" and p.body("/")["parameter"] == "format"


def test_blend_and_emotion_conflict() -> None:
    p = problem("emotion=angry&blend=anger:70,disgust:30")
    assert p.kind == "conflicting-parameters" and "either emotion" in str(p)


def test_unknown_parameter_suggests_the_known_one() -> None:
    p = problem("intensty=50")
    assert p.kind == "unknown-parameter" and "did you mean 'intensity'" in str(p)


@pytest.mark.parametrize(("query", "named"), [
    ("emotion=joyous&size=9&crop=torso", {"emotion", "size", "crop"}),
    ("intensity=150&ruleset=mine&seed=-1&asymmetry=2&line_width=9&stroke=x",
     {"intensity", "ruleset", "seed", "asymmetry", "line_width", "stroke"}),
    ("emotion=anger&variant=nope&padding=1", {"variant", "padding"}),
    ("size=big&intensity=x&format=gif", {"size", "intensity", "format"}),
])
def test_every_problem_is_reported(query: str, named: set[str]) -> None:
    assert {i.parameter for i in problem(query).issues} == named


def test_repeated_parameter() -> None:
    p = problem("emotion=anger&emotion=fear")
    assert p.kind == "repeated-parameter" and p.issues[0].parameter == "emotion"


def test_url_round_trips_to_the_same_key() -> None:
    q = face_from_query("emotion=angry&intensity=62.5&seed=abc&stroke=navy&line_width=1.5&format=png")
    path, _, query = q.url().partition("?")
    assert path == "/v1/faces.png"
    assert face_from_query(query, "png") == q
    assert "stroke=%23000080" in query and "padding" not in query  # drawing options only when not default


def test_params_from_python_values() -> None:
    q = FaceRequest.of(emotion="fear", intensity=25, seed=3, size=256, format="png")
    assert q == face_from_query("emotion=fear&intensity=25&seed=3&size=256", "png")
    assert q.key == face_from_query("emotion=fear&intensity=25&seed=3&size=256", "png").key


def test_format_is_part_of_the_key_but_not_of_the_face() -> None:
    svg, png = face_from_query("emotion=fear", "svg"), face_from_query("emotion=fear", "png")
    assert svg.key != png.key and svg.expression == png.expression


def test_transition_query() -> None:
    t = parse_transition("from=angry&to=happy&steps=5&seed=9&intensity=80")
    assert (t.start, t.end, t.steps, t.base.identity.seed, t.base.expression.intensity) == (
        "anger", "happiness", 5, 9, 80)
    with pytest.raises(InputError) as unknown:
        parse_transition("from=rage2&to=fear")
    assert unknown.value.field == "from"
    with pytest.raises(Problem) as info:
        parse_transition("to=happy")
    assert info.value.issues[0].parameter == "from"
    with pytest.raises(Problem):
        parse_transition("from=anger&to=fear&emotion=anger")


@pytest.mark.parametrize(("text", "value"), [("0", 0), ("0.5", 0.5), ("1", 1), ("0.1234", 0.123)])
def test_asymmetry_is_an_identity_parameter(text: str, value: float) -> None:
    q = face_from_query(f"seed=4&asymmetry={text}")
    assert q.identity.asymmetry == value
    assert ("asymmetry=" in q.query_string()) == (value != 0)  # a symmetric face keeps its short URL


@pytest.mark.parametrize("text", ["-0.1", "1.5", "x", "nan"])
def test_asymmetry_out_of_range_is_a_problem(text: str) -> None:
    assert problem(f"asymmetry={text}").issues[0].parameter == "asymmetry"


@pytest.mark.parametrize(("query", "variant"), [
    ("emotion=fear", "refined"), ("emotion=fear&ruleset=paper", "table-2.2"), ("emotion=surprise", "table-2.2")])
def test_the_default_variant_is_the_rule_sets_prototype(query: str, variant: str) -> None:
    """Defaults filled in: naming the prototype is the same face, the same key and the same URL."""
    default, named = face_from_query(query), face_from_query(f"{query}&variant={variant}")
    assert default.expression.variant == variant
    assert default.key == named.key and default.url() == named.url()
    assert "variant=" not in default.url()


def test_one_table_names_the_parameters() -> None:
    assert tuple(face_params()) == (
        "emotion", "format", "aus", "blend", "variant", "intensity", "seed", "ruleset", "population", "age",
        "asymmetry", "size", "stroke", "background", "line_width", "padding", "crop")
    # age is folded into the population's canonical id ("3dfn-female" at 8 is "3dfn-8-female")
    assert set(face_params()) - {"age"} == set(FaceRequest().canonical)
    assert {"from", "to", "steps"} <= set(transition_params())


def test_a_cold_request_normalizes_its_seed_and_computes_its_key_once(monkeypatch: pytest.MonkeyPatch,
                                                                     app, client) -> None:
    """Parse once, key once: the seed goes through normalize_seed once, the key through make_key once."""
    import app.grammar.identity as identity_module
    import app.request as request_module

    calls = {"seed": 0, "key": 0}
    real_seed, real_key = identity_module.normalize_seed, request_module.make_key

    def counted_seed(seed):
        calls["seed"] += 1
        return real_seed(seed)

    def counted_key(kind, canonical):
        calls["key"] += 1
        return real_key(kind, canonical)

    monkeypatch.setattr(identity_module, "normalize_seed", counted_seed)
    monkeypatch.setattr(request_module, "make_key", counted_key)
    r = client.get("/v1/faces.svg?emotion=anger&intensity=50&seed=participant-31337-once")
    assert r.status_code == 200 and r.headers["etag"]
    assert calls == {"seed": 1, "key": 1}
    calls.update(seed=0, key=0)
    assert client.get("/v1/faces.svg?emotion=anger&intensity=50&seed=participant-31337-once").status_code == 200
    assert calls == {"seed": 0, "key": 0}  # a repeat is answered from the cache, parsing nothing


def test_age_is_folded_into_the_population() -> None:
    aged = face_from_query("population=3dfn-female&age=8&seed=3")
    assert aged.canonical["population"] == "3dfn-8-female"
    assert aged.key == face_from_query("population=3dfn-8-female&seed=3").key
    assert face_from_query("population=naw-18-25-male:50,naw-18-25-female:50").canonical["population"] == "naw-18-25"


@pytest.mark.parametrize(("query", "parameter"), [
    ("population=3dfn-female", "population"), ("population=3dfn-female&age=90", "age"),
    ("age=8", "age"), ("population=naw-18-25&age=8", "age"), ("population=3dfn-female&age=x", "age"),
    ("population=martians:50,naw-18-25:50", "population"), ("population=martians&age=8", "population")])
def test_population_and_age_problems_name_their_parameter(query: str, parameter: str) -> None:
    assert [i.parameter for i in problem(query).issues] == [parameter]


@pytest.mark.parametrize(("query", "value", "allowed"), [
    ("age=30", "30", ["3dfn-female with age 3..40", "3dfn-male with age 3..40", "3dfn with age 3..40"]),
    ("age=99&population=3dfn", "99", ["3..40", "3dfn"]),
    ("age=20&population=naw-18-25", "20", ["3dfn-female with age 3..40", "no age"]),
])
def test_an_age_problem_is_one_naming_the_age_and_the_ages_allowed(query: str, value: str,
                                                                    allowed: list[str]) -> None:
    [issue] = problem(query).issues
    assert (issue.parameter, issue.value) == ("age", value)
    assert all(fragment in issue.allowed for fragment in allowed), issue.allowed
    assert "needs a population" not in issue.detail or "population=" not in query


@pytest.mark.parametrize("query", ["emotion=fear&intensity=40", "stroke=navy&padding=0.1", "",
                                   "aus=4:60,5:E&background=transparent"])
def test_requests_naming_the_same_expression_and_drawing_share_those_parts(query: str) -> None:
    first, second = face_from_query(f"{query}&seed=1"), face_from_query(f"{query}&seed=2")
    assert first.expression is second.expression and first.drawing is second.drawing
    assert first.identity != second.identity


@pytest.mark.parametrize(("good", "bad", "named"), [
    ("emotion=fear&intensity=40", "emotion=fear&intensity=400", {"intensity"}),
    ("stroke=navy&padding=0.1", "stroke=nope&padding=0.9", {"stroke", "padding"}),
    ("line_width=2", "line_width=2&size=1", {"size"}),
])
def test_a_shared_part_still_reports_every_bad_value(good: str, bad: str, named: set[str]) -> None:
    face_from_query(good)  # its parts are now shared
    assert {i.parameter for i in problem(bad).issues} == named


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(st.sampled_from(["emotion", "intensity", "seed", "stroke", "population", "asymmetry"]),
                       st.sampled_from(["fear", "50", "33.33", "7", "é", "x\"y", "navy", "kenyan-18-30", "0.5"])))
def test_the_key_is_sha256_of_the_canonical_json(values: dict[str, str]) -> None:
    try:
        request = face_from_query(urlencode(values))
    except Problem:
        return
    payload = json.dumps({"kind": "face", "params": request.canonical, "versions": model_key()},
                         sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    assert request.key == hashlib.sha256(payload.encode()).hexdigest()[:32]
