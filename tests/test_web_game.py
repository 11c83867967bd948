"""The game API: rounds that hide their answers, answers checked on the server, bounded inputs."""

from __future__ import annotations

import re
from collections import Counter
from itertools import pairwise

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.api.face_params import parse_face as face_from_query
from app.forms.vocabulary import ANSWER_CHOICES, EMOTIONS
from app.padding import unpadded
from app.stimuli import Tokens
from app.web.game import MAX_ROUNDS, IntensityRange, RoundsRequest, draw_rounds
from tests.conftest import TEST_SECRET

LEAKS = re.compile("|".join([*ANSWER_CHOICES, "intensity", "emotion", "seed", "happy", "angry", "sad"]), re.IGNORECASE)
# In a token (random base64url), a word of three or four letters turns up by chance (about one
# game in seven holds "sad" somewhere, case ignored): the words sought there have five or more.
TOKEN_LEAKS = re.compile("|".join(w for w in LEAKS.pattern.split("|") if len(w) >= 5), re.IGNORECASE)
KEYED = Tokens(TEST_SECRET.encode()).etag


def _rounds(client, **body) -> dict:
    r = client.post("/v1/game/rounds", json=body)
    assert r.status_code == 200, r.text
    assert r.headers["cache-control"] == "no-store"
    return r.json()


def _answer(client, token: str, choice: str):
    return client.post("/v1/game/answers", json={"answer_token": token, "choice": choice})


def _truth(client, token: str) -> dict:
    return _answer(client, token, "neutral").json()


def test_a_game_names_no_answer(client) -> None:
    game = _rounds(client, rounds=14, seed="week-3")
    assert game["choices"] == list(ANSWER_CHOICES) and game["seed"] == "week-3"
    assert [r["round"] for r in game["rounds"]] == list(range(1, 15))
    for r in game["rounds"]:
        assert re.fullmatch(r"/v1/stimuli/[A-Za-z0-9_-]+\.png", r["stimulus"])
        assert not TOKEN_LEAKS.search(r["stimulus"]) and not TOKEN_LEAKS.search(r["answer_token"])
        image = client.get(r["stimulus"])
        assert image.status_code == 200 and image.headers["content-type"] == "image/png"
        assert image.content[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_round_scores_and_tells_what_it_showed(client) -> None:
    game = _rounds(client, rounds=7, intensity={"min": 30, "max": 60}, seed=5)
    shown = []
    for r in game["rounds"]:
        truth = _truth(client, r["answer_token"])
        shown.append(truth["emotion"])
        right = _answer(client, r["answer_token"], truth["emotion"]).json()
        assert right == {"correct": True, "choice": truth["emotion"], "emotion": truth["emotion"],
                         "intensity": truth["intensity"]}
        if truth["emotion"] == "neutral":
            assert truth["intensity"] is None
        else:
            assert 30 <= truth["intensity"] <= 60 and truth["correct"] is False
    assert set(shown) <= set(ANSWER_CHOICES)


def test_the_answer_token_opens_to_the_face_behind_the_stimulus(client) -> None:
    r = _rounds(client, rounds=3, seed="same-face")["rounds"][0]
    truth = _truth(client, r["answer_token"])
    readable = f"/v1/faces.png?{face_from_query(Tokens(TEST_SECRET.encode()).open('answer', r['answer_token'])).query_string()}"
    assert truth["emotion"] in readable
    assert client.get(readable).content == unpadded(client.get(r["stimulus"]).content, "png")


@pytest.mark.parametrize(("body", "population"), [
    ({"population": "naw-18-25-female:50,hk-chinese-18-35:50"},
     "hk-chinese-18-35-female:1,hk-chinese-18-35-male:1,naw-18-25-female:2"),  # canonical: profiles, least shares
    ({"population": "3dfn-female", "age": 9}, "3dfn-9-female"),
    ({"population": "kenyan-18-30"}, "kenyan-18-30"),
])
def test_a_game_draws_any_population_the_faces_do(client, body: dict, population: str) -> None:
    """Mixtures and age curves, as /v1/faces takes them: the faces of the game are of that population."""
    for r in _rounds(client, rounds=3, seed="pop", **body)["rounds"]:
        query = Tokens(TEST_SECRET.encode()).open("answer", r["answer_token"])
        assert face_from_query(query).identity.population == population, query


@pytest.mark.parametrize("population", ["hk-chinese-18-35:1,kenyan-18-30:2,african-american-18-30:3",
                                        "hk-chinese-18-35:1,iranian-adult:2,african-american-18-30:3"])
def test_a_long_population_gives_every_round_one_token_length(client, population: str) -> None:
    """These mixtures put a round's query just past a token's padding for the longer emotion names
    only: each round is sealed at the game's longest query, so no length tells the emotions apart."""
    rounds = _rounds(client, rounds=40, seed="x", population=population)["rounds"]
    assert len({len(r["stimulus"]) for r in rounds}) == 1 and len({len(r["answer_token"]) for r in rounds}) == 1
    assert len({_truth(client, r["answer_token"])["emotion"] for r in rounds}) == 7


def test_synonyms_are_accepted_as_choices(client) -> None:
    game = _rounds(client, rounds=7, seed=11)
    token = next(r["answer_token"] for r in game["rounds"] if _truth(client, r["answer_token"])["emotion"] == "anger")
    assert _answer(client, token, "Angry").json()["correct"] is True


def test_a_seed_replays_a_game_and_no_seed_starts_a_new_one(client) -> None:
    assert _rounds(client, seed="again", rounds=5) == _rounds(client, seed="again", rounds=5)
    first, second = _rounds(client), _rounds(client)
    assert first["seed"] != second["seed"] and first["rounds"] != second["rounds"]
    assert _rounds(client, seed=first["seed"]) == first


def test_the_draw_needs_the_secret() -> None:
    request = RoundsRequest(rounds=20, seed="known")
    other = Tokens(b"another-secret-of-at-least-32-bytes!").etag
    assert draw_rounds(request, KEYED, "known") != draw_rounds(request, other, "known")


@settings(max_examples=60, deadline=None)
@given(rounds=st.integers(1, MAX_ROUNDS), low=st.integers(1, 100), span=st.integers(0, 100), seed=st.text(
    st.characters(min_codepoint=32, max_codepoint=126), min_size=1, max_size=64))
def test_draws_are_repeatable_and_bounded(rounds: int, low: int, span: int, seed: str) -> None:
    high = min(100, low + span)
    request = RoundsRequest(rounds=rounds, intensity=IntensityRange(min=low, max=high), seed=seed)
    drawn = draw_rounds(request, KEYED, seed)
    assert drawn == draw_rounds(request, KEYED, seed) and len(drawn) == rounds
    for r in drawn:
        assert r.intensity == 100 if r.emotion == "neutral" else low <= r.intensity <= high
        assert r.emotion in ANSWER_CHOICES and 0 <= r.seed < 2**32


def test_the_rounds_so_far_do_not_tell_the_next_one() -> None:
    """The player learns each round's answer when it ends: no schedule may let them score the next
    round without looking (the last of a block of seven, or 'not the emotion just shown')."""
    seven = len(ANSWER_CHOICES)
    after: dict[str, Counter] = {e: Counter() for e in ANSWER_CHOICES}
    last_of_seven, whole = Counter(), Counter()
    for game in range(600):
        request = RoundsRequest(rounds=seven, seed=f"game-{game}")
        emotions = [r.emotion for r in draw_rounds(request, KEYED, request.seed)]
        whole.update(emotions)
        for a, b in pairwise(emotions):
            after[a][b] += 1
        if len(set(emotions[:-1])) == seven - 1:  # six different emotions so far
            last_of_seven[emotions[-1] in emotions[:-1]] += 1
    expected = 600 * seven / seven
    assert all(0.8 * expected < whole[e] < 1.2 * expected for e in ANSWER_CHOICES), whole
    # After any emotion, the same one comes next about as often as any other (1 in 7).
    assert all(counts[e] > 0.08 * sum(counts.values()) for e, counts in after.items()), after
    # After six different emotions the seventh is mostly one of them again (6 in 7): not the one left.
    assert last_of_seven[True] >= 10 and last_of_seven[True] > 3 * last_of_seven[False], last_of_seven


def test_intensities_reach_both_ends_of_the_range() -> None:
    request = RoundsRequest(rounds=MAX_ROUNDS, intensity=IntensityRange(min=40, max=42), seed="ends")
    seen = {r.intensity for r in draw_rounds(request, KEYED, "ends") if r.emotion in EMOTIONS}
    assert seen == {40, 41, 42}


def test_study_stimulus_tokens_do_not_open_as_answers(client) -> None:
    stimulus_token = _rounds(client, rounds=1, seed=1)["rounds"][0]["stimulus"].rsplit("/", 1)[1].split(".")[0]
    r = _answer(client, stimulus_token, "anger")
    assert r.status_code == 422 and r.headers["content-type"] == "application/problem+json"
    assert r.json()["type"].endswith("invalid-answer-token") and r.json()["parameter"] == "answer_token"


@pytest.mark.parametrize(("path", "body", "status", "parameter"), [
    ("/v1/game/rounds", {"rounds": 0}, 422, "rounds"),
    ("/v1/game/rounds", {"rounds": MAX_ROUNDS + 1}, 422, "rounds"),
    ("/v1/game/rounds", {"rounds": "10"}, 422, "rounds"),
    ("/v1/game/rounds", {"rounds": True}, 422, "rounds"),
    ("/v1/game/rounds", {"intensity": {"min": -1}}, 422, "intensity.min"),
    ("/v1/game/rounds", {"intensity": {"min": 0}}, 422, "intensity.min"),
    ("/v1/game/rounds", {"intensity": {"min": 80, "max": 20}}, 422, "intensity.min"),
    ("/v1/game/rounds", {"seed": ""}, 422, "seed"),
    ("/v1/game/rounds", {"intensity": {"min": 0, "max": 0}}, 422, "intensity.min"),
    ("/v1/game/rounds", {"intensity": {"max": 100.5}}, 422, "intensity.max"),
    ("/v1/game/rounds", {"seed": -1}, 422, "seed"),
    ("/v1/game/rounds", {"seed": "x" * 65}, 422, "seed"),
    ("/v1/game/rounds", {"seed": "tab\there"}, 422, "seed"),
    ("/v1/game/rounds", {"ruleset": "nope"}, 422, "ruleset"),
    ("/v1/game/rounds", {"population": "martians"}, 422, "population"),
    ("/v1/game/rounds", {"population": "naw-18-25-female:50,naw-18-25-female:50"}, 422, "population"),
    ("/v1/game/rounds", {"population": "naw-18-25;drop"}, 422, "population"),
    ("/v1/game/rounds", {"age": 30}, 422, "age"),
    ("/v1/game/rounds", {"population": "3dfn-female", "age": 99}, 422, "age"),
    ("/v1/game/rounds", {"population": "3dfn-female", "age": "9"}, 422, "age"),
    ("/v1/game/rounds", {"size": 4096}, 422, "size"),
    ("/v1/game/rounds", {"colour": "red"}, 422, "colour"),
    ("/v1/game/rounds", "not json", 400, "body"),
    ("/v1/game/answers", {}, 422, "answer_token"),
    ("/v1/game/answers", {"answer_token": "AAAA", "choice": "anger"}, 422, "answer_token"),
    ("/v1/game/answers", {"answer_token": "a" * 5000, "choice": "anger"}, 422, "answer_token"),
    ("/v1/game/answers", {"answer_token": "AAAA", "choice": "boredom"}, 422, "choice"),
    ("/v1/game/answers", "", 400, "body"),
])
def test_bad_bodies_are_problems_naming_the_field(client, path: str, body, status: int, parameter: str) -> None:
    kwargs = ({"content": body, "headers": {"Content-Type": "application/json"}} if isinstance(body, str)
              else {"json": body})
    r = client.post(path, **kwargs)
    assert r.status_code == status, r.text
    assert r.headers["content-type"] == "application/problem+json"
    assert r.json()["parameter"] == parameter
    assert "{" not in str(r.json()["value"])  # the value judged, never a repr of the whole body


def test_an_empty_body_is_a_default_game(client) -> None:
    r = client.post("/v1/game/rounds", content=b"")
    assert r.status_code == 200 and len(r.json()["rounds"]) == 10


def test_rule_set_population_and_size_reach_the_faces(client) -> None:
    game = _rounds(client, rounds=2, seed=3, ruleset="paper", population="naw-18-25-male", size=128)
    query = face_from_query(Tokens(TEST_SECRET.encode()).open("answer", game["rounds"][0]["answer_token"]))
    assert (query.expression.ruleset, query.identity.population, query.drawing.size) == (
        "paper", "naw-18-25-male", 128)
