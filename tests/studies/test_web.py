"""The studies' JSON API as participants and researchers use it, on SQLite and on PostgreSQL."""

from __future__ import annotations

import csv
import io
import json
import random

import pytest
from sqlalchemy import create_engine, text

from app import versions
from app.forms import ANSWER_CHOICES, EMOTIONS
from app.padding import unpadded
from app.studies.database import database_url as sqlalchemy_url
from tests.studies.flows import SMALL_SPEC, answer, bearer, create, demographics, export_rows, start, state


MODEL_FIELDS = ("package", "model_key", "model", "libraries")


def run_participant(client, study, rng: random.Random, age: int, sex: str) -> list[tuple[int, str, int]]:
    """Answers every item at random; what was clicked: (position, answer, response ms)."""
    sid = study["id"]
    token, first = start(client, sid)
    assert first["stage"] == "demographics"
    current = demographics(client, sid, token, age=age, sex=sex)
    clicked = []
    while current["stage"] == "items":
        position = current["item"]["position"]
        choice, ms = rng.choice(ANSWER_CHOICES), rng.randrange(300, 9000)
        r = answer(client, sid, token, position, choice, ms)
        assert r.status_code == 200, r.text
        clicked.append((position, choice, ms))
        current = r.json()
    assert current["stage"] == "done" and current["progress"]["answered"] == len(clicked)
    return clicked


def test_export_is_what_was_clicked_and_reads_as_the_analysis_input(client) -> None:
    study = create(client, spec=SMALL_SPEC, assignment="round-robin")
    rng = random.Random(7)
    sexes = ("female", "male", "other", "unspecified")
    clicked = {f"P000{n}": run_participant(client, study, rng, 20 + n, sexes[n - 1]) for n in (1, 2, 3, 4)}
    rows = export_rows(client, study)
    assert [(r["respondent"], int(r["position"]), r["answer"], int(r["response_ms"])) for r in rows] == [
        (who, p, a, ms) for who, given in clicked.items() for p, a, ms in given]
    # Each answer as given: "prefer not to say" is not a skipped question.
    assert [r["sex"] for r in rows if r["position"] == "1"] == list(sexes)
    assert [r["version"] for r in rows if r["position"] == "1"] == ["1", "2", "3", "1"]  # round robin
    assert {r["status"] for r in rows} == {"answered"}
    assert all(r["answered_at"].endswith("Z") for r in rows)
    # The export is the input format of POST /v1/analysis, and gives the study's own analysis.
    admin = bearer(study["admin_token"])
    csv_text = client.get(f"/v1/studies/{study['id']}/answers.csv", headers=admin).text
    # Under the study's own spec (with the seed it drew, from its summary); under the spec as it was
    # sent, without that seed, the item ids name other faces, and every row is refused as another set's.
    spec = client.get(f"/v1/studies/{study['id']}/summary", headers=admin).json()["settings"]["spec"]
    offline = client.post("/v1/analysis", json={"spec": spec, "answers": csv_text})
    guessed = client.post("/v1/analysis", json={"spec": SMALL_SPEC, "answers": csv_text}).json()
    assert guessed["rejected_by_reason"] == {"other-form-set": len(rows)}
    live = client.get(f"/v1/studies/{study['id']}/analysis", headers=admin)
    assert offline.status_code == live.status_code == 200
    version = client.get("/version").json()
    assert live.json()["drawn_by"] == {name: version[name] for name in MODEL_FIELDS}
    assert offline.json() == {k: v for k, v in live.json().items() if k != "drawn_by"}
    assert {(r["facestim_version"], r["model_key"]) for r in rows} == {(version["package"], version["model_key"])}
    assert live.json()["counts"]["respondents"] == 4 and live.json()["counts"]["rejected_rows"] == 0
    assert live.json()["sexes"] == list(sexes)


def _strings(doc: object) -> list[str]:
    if isinstance(doc, dict):
        return [s for k, v in doc.items() for s in (k, *_strings(v))]
    if isinstance(doc, list):
        return [s for v in doc for s in _strings(v)]
    return [str(doc)]


def test_participants_see_faces_only_through_opaque_urls(client) -> None:
    study = create(client, spec={**SMALL_SPEC, "identity": "item"}, demographics={"age": False, "sex": False})
    sid = study["id"]
    token, current = start(client, sid)
    seen = []
    while current["stage"] == "items":
        seen.append(current)
        for url in filter(None, (current["item"]["stimulus"], current["next_stimulus"])):
            assert url.startswith("/v1/stimuli/") and url.endswith(".png")
            r = client.get(url)
            assert r.status_code == 200 and r.content.startswith(b"\x89PNG")
            seen.append(dict(r.headers))
        current = answer(client, sid, token, current["item"]["position"], "neutral").json()
    words = {*EMOTIONS, "neutral", "intensity", "seed", "emotion", "v01-", "v02-", "v03-", "repeat"}
    leaked = [s for s in _strings(seen) if any(w in s.lower() for w in words)]
    assert leaked == []


def test_a_resubmission_is_accepted_and_an_answer_cannot_change(client) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    sid = study["id"]
    token, _ = start(client, sid)
    first = answer(client, sid, token, 1, "fear", 900)
    again = answer(client, sid, token, 1, "fear", 950)  # a retry after a lost reply
    assert first.status_code == again.status_code == 200 and first.json() == again.json()
    changed = answer(client, sid, token, 1, "anger")
    skipped = answer(client, sid, token, 3, "anger")
    assert (changed.status_code, changed.json()["type"].rsplit("/", 1)[1]) == (409, "already-answered")
    assert (skipped.status_code, skipped.json()["type"].rsplit("/", 1)[1]) == (409, "out-of-turn")
    rows = export_rows(client, study)
    assert [(r["position"], r["answer"], r["response_ms"]) for r in rows] == [("1", "fear", "900")]


def test_faces_come_after_the_demographic_questions(client) -> None:
    study = create(client, spec=SMALL_SPEC)
    token, first = start(client, study["id"])
    assert first["stage"] == "demographics" and first["item"] is None  # no face before the questions
    r = answer(client, study["id"], token, 1, "fear")
    assert r.status_code == 409 and r.json()["type"].endswith("wrong-stage")


def test_a_participant_who_comes_back_resumes(client) -> None:
    study = create(client, spec=SMALL_SPEC)
    sid = study["id"]
    token, _ = start(client, sid)
    demographics(client, sid, token, age=30)
    for position in (1, 2):
        assert answer(client, sid, token, position, "happiness").status_code == 200
    resumed = state(client, sid, token)  # a reload: the page has only its token
    assert resumed["stage"] == "items" and resumed["item"]["position"] == 3
    assert resumed["progress"] == {"answered": 2, "total": 7}


@pytest.mark.parametrize("route", ["session", "summary"])
def test_tokens_open_only_their_own_study(client, route: str) -> None:
    a, b = create(client, spec=SMALL_SPEC), create(client, spec=SMALL_SPEC)
    token_a, _ = start(client, a["id"])
    path = f"/v1/studies/{b['id']}/{route}"
    for token in (token_a, a["admin_token"], "x" * 43, None):
        r = client.get(path, headers=bearer(token) if token else {})
        assert r.status_code == 401, (token, r.text)
        assert r.headers["www-authenticate"] == "Bearer"
    own = client.get(f"/v1/studies/{a['id']}/summary", headers=bearer(token_a))
    assert own.status_code == 401  # a participant is not the researcher


@pytest.mark.parametrize("kind", ["application/x-www-form-urlencoded", "text/plain", "multipart/form-data"])
def test_only_json_bodies_are_read(client, kind: str) -> None:
    """A form on another site can send these types without a CORS preflight; they are refused."""
    study = create(client, spec=SMALL_SPEC)
    r = client.post(f"/v1/studies/{study['id']}/sessions", content=b'{"consent": true}', headers={"Content-Type": kind})
    assert r.status_code == 415 and r.json()["type"].endswith("unsupported-media-type")


def test_a_closed_study_takes_no_one_new_and_lets_the_others_finish(client) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    sid, admin = study["id"], bearer(study["admin_token"])
    token, _ = start(client, sid)
    r = client.patch(f"/v1/studies/{sid}", json={"open": False}, headers=admin)
    assert r.status_code == 200 and r.json()["open"] is False
    refused = client.post(f"/v1/studies/{sid}/sessions", json={"consent": True})
    assert refused.status_code == 409 and refused.json()["type"].endswith("study-closed")
    assert answer(client, sid, token, 1, "fear").status_code == 200
    assert client.get(f"/v1/studies/{sid}").json()["open"] is False
    client.patch(f"/v1/studies/{sid}", json={"open": True}, headers=admin)
    start(client, sid)


@pytest.mark.parametrize("body", [{"open": "no"}, {"open": "false"}, {"open": 0}])
def test_a_study_opens_and_closes_only_on_a_boolean(client, body: dict) -> None:
    study = create(client, spec=SMALL_SPEC)
    admin = bearer(study["admin_token"])
    r = client.patch(f"/v1/studies/{study['id']}", json=body, headers=admin)
    assert r.status_code == 422 and r.json()["parameter"] == "open"
    assert client.get(f"/v1/studies/{study['id']}", headers=admin).json()["open"] is True


def test_session_starts_are_limited_per_study(client) -> None:
    limited = create(client, spec=SMALL_SPEC, sessions_per_minute=3)
    other = create(client, spec=SMALL_SPEC)
    for _ in range(3):
        start(client, limited["id"])
    r = client.post(f"/v1/studies/{limited['id']}/sessions", json={"consent": True})
    assert r.status_code == 429 and int(r.headers["retry-after"]) > 0
    start(client, other["id"])  # another study's participants are not held back
    summary = client.get(f"/v1/studies/{limited['id']}/summary", headers=bearer(limited["admin_token"])).json()
    assert summary["sessions"]["started"] == 3  # the refused start left no trace


def test_study_creation_is_limited_service_wide(client) -> None:
    from app.studies.store import STUDIES_PER_MINUTE

    for _ in range(STUDIES_PER_MINUTE):
        create(client, spec=SMALL_SPEC)
    r = client.post("/v1/studies", json={"title": "One too many"})
    assert r.status_code == 429 and r.json()["type"].endswith("too-many-studies") and r.headers["retry-after"]


def test_a_new_study_has_an_empty_analysis(client) -> None:
    study = create(client)
    admin, base = bearer(study["admin_token"]), f"/v1/studies/{study['id']}/analysis"
    counts = client.get(base, headers=admin).json()["counts"]
    assert counts["respondents"] == counts["answers"] == 0
    for chart in ("recognition", "confusion", "sex", "age"):
        assert client.get(f"{base}?format=svg&chart={chart}", headers=admin).status_code == 200


def test_a_full_study_refuses_new_participants(client) -> None:
    study = create(client, spec=SMALL_SPEC, max_participants=2)
    start(client, study["id"]), start(client, study["id"])
    r = client.post(f"/v1/studies/{study['id']}/sessions", json={"consent": True})
    assert r.status_code == 409 and r.json()["type"].endswith("study-full")


@pytest.mark.parametrize("policy", ["round-robin", "balanced-random"])
def test_versions_are_balanced(client, policy: str) -> None:
    study = create(client, spec={**SMALL_SPEC, "versions": 3}, assignment=policy, demographics={"age": False, "sex": False})
    versions = []
    for _ in range(6):
        token, _ = start(client, study["id"])
        answer(client, study["id"], token, 1, "fear")
    versions = [int(r["version"]) for r in export_rows(client, study)]
    assert sorted(versions[:3]) == sorted(versions[3:]) == [1, 2, 3]
    if policy == "round-robin":
        assert versions == [1, 2, 3, 1, 2, 3]


def test_delete_removes_every_trace(client, database_url: str) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    keep = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    for s in (study, keep):
        token, _ = start(client, s["id"])
        answer(client, s["id"], token, 1, "fear")
    assert client.delete(f"/v1/studies/{study['id']}", headers=bearer(keep["admin_token"])).status_code == 401
    assert client.delete(f"/v1/studies/{study['id']}", headers=bearer(study["admin_token"])).status_code == 204
    assert client.get(f"/v1/studies/{study['id']}").status_code == 404
    assert client.get(f"/studies/{study['id']}").status_code == 404
    engine = create_engine(sqlalchemy_url(database_url, "."))
    with engine.connect() as c:
        counts = [c.execute(text(f"SELECT count(*) FROM {t}")).scalar_one() for t in ("studies", "sessions", "answers")]
    engine.dispose()
    assert counts == [1, 1, 1]  # only the other study's


def test_nothing_about_the_participants_network_is_stored(client, database_url: str) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"questions": [{"id": "city", "label": "City", "kind": "text"}]})
    token, _ = start(client, study["id"])
    demographics(client, study["id"], token, answers={"city": "Lisbon"})
    answer(client, study["id"], token, 1, "fear")
    engine = create_engine(sqlalchemy_url(database_url, "."))
    with engine.connect() as c:
        dumped = json.dumps([[list(map(str, row)) for row in c.execute(text(f"SELECT * FROM {t}"))]
                             for t in ("studies", "sessions", "answers")])
    engine.dispose()
    assert "testclient" not in dumped and "127.0.0.1" not in dumped and "python-httpx" not in dumped
    assert token not in dumped and study["admin_token"] not in dumped  # stored hashed


def test_demographic_answers_are_checked_and_kept(client) -> None:
    questions = [{"id": "hand", "label": "Handedness", "options": ["left", "right"], "required": True},
                 {"id": "years", "label": "Years of schooling", "kind": "number", "min": 0, "max": 30},
                 {"id": "note", "label": "Anything else", "kind": "text"}]
    study = create(client, spec=SMALL_SPEC, demographics={"questions": questions})
    sid = study["id"]
    token, _ = start(client, sid)
    post = lambda body: client.post(f"/v1/studies/{sid}/session/demographics", json=body, headers=bearer(token))
    for bad, named, value in (({"age": 131, "answers": {"hand": "left"}}, "age", "131"),
                              ({"answers": {}}, "answers.hand", None),
                              ({"answers": {"hand": "both"}}, "answers.hand", "both"),
                              ({"answers": {"hand": "left", "years": 31}}, "answers.years", "31"),
                              ({"answers": {"hand": "left", "shoe": "42"}}, "answers.shoe", "42"),
                              ({"answers": {"hand": "left", "note": "a\x00b"}}, "answers.note", None)):
        r = post(bad)
        # Each refusal names the answer it refused, and its value (a text's is not echoed whole).
        assert r.status_code == 422 and r.json()["parameter"] == named, (bad, r.json())
        assert value is None or r.json()["value"] == value, (bad, r.json())
    given = {"age": 41, "sex": "male", "answers": {"hand": "right", "years": 12, "note": "=HYPERLINK(\"x\")"}}
    assert post(given).status_code == 200 and post(given).status_code == 200  # the same again: accepted
    assert post({**given, "age": 42}).status_code == 409
    answer(client, sid, token, 1, "fear")
    row = export_rows(client, study)[0]
    assert (row["age"], row["sex"], row["q_hand"], row["q_years"]) == ("41", "male", "right", "12")
    assert row["q_note"] == "'=HYPERLINK(\"x\")"  # a spreadsheet shows it, never runs it


def test_dont_know_and_timeouts_are_missing_answers(client) -> None:
    study = create(client, spec=SMALL_SPEC, dont_know=True, item_seconds=5, demographics={"age": False, "sex": False})
    plain = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    sid = study["id"]
    token, _ = start(client, sid)
    assert answer(client, sid, token, 1, "dont_know").status_code == 200
    assert answer(client, sid, token, 2, "timeout", 5000).status_code == 200
    other, _ = start(client, plain["id"])
    for choice in ("dont_know", "timeout"):
        assert answer(client, plain["id"], other, 1, choice).status_code == 422
    rows = export_rows(client, study)
    assert [(r["answer"], r["status"]) for r in rows] == [("", "dont_know"), ("", "timeout")]
    counts = client.get(f"/v1/studies/{sid}/analysis", headers=bearer(study["admin_token"])).json()["counts"]
    assert (counts["answers"], counts["missing"]) == (0, 2)


def test_the_time_for_a_session_runs_out(client, monkeypatch) -> None:
    from app.studies import web

    study = create(client, spec=SMALL_SPEC, session_minutes=1, demographics={"age": False, "sex": False})
    token, current = start(client, study["id"])
    assert current["expires_at"] is not None
    answer(client, study["id"], token, 1, "fear")
    later = current["expires_at"] + 1
    monkeypatch.setattr(web, "now_ms", lambda: later)
    assert state(client, study["id"], token)["stage"] == "expired"
    r = answer(client, study["id"], token, 2, "fear")
    assert r.status_code == 409 and r.json()["type"].endswith("session-expired")
    assert len(export_rows(client, study)) == 1  # what was given before stays


def test_the_analysis_downloads(client) -> None:
    study = create(client, spec=SMALL_SPEC)
    run_participant(client, study, random.Random(1), 30, "female")
    admin, base = bearer(study["admin_token"]), f"/v1/studies/{study['id']}/analysis"
    table = client.get(base + "?format=csv&table=confusion", headers=admin)
    assert table.status_code == 200 and table.text.startswith("true_emotion,answer,count,row_percent")
    assert len(list(csv.reader(io.StringIO(table.text)))) == 1 + 3 * 7  # happiness, fear, neutral x 7 answers
    for chart in ("recognition", "confusion", "sex", "age"):
        r = client.get(f"{base}?format=svg&chart={chart}", headers=admin)
        assert r.status_code == 200 and r.headers["content-type"] == "image/svg+xml" and "<svg" in r.text[:100]
    bad = client.get(base + "?format=xls&colour=red", headers=admin)
    assert bad.status_code == 400 and {e["parameter"] for e in bad.json()["errors"]} == {"format", "colour"}


@pytest.mark.parametrize(("settings", "field"), [
    ({"title": ""}, "title"),
    ({"title": "a\u0007b"}, "title"),
    ({"title": "x" * 201}, "title"),
    ({"completion_code": "no spaces"}, "completion_code"),
    ({"age_bins": [55, 25]}, "age_bins"),
    ({"item_seconds": 0}, "item_seconds"),
    ({"assignment": "alphabetical"}, "assignment"),
    ({"spec": {"versions": 0}}, "spec.versions"),
    ({"spec": {"ruleset": "nope"}}, "spec.ruleset"),
    ({"spec": {"populations": ["naw-18-25", "martians"], "identity": "stratified"}}, "spec.populations.1"),
    ({"spec": {"intensities": [10, 20]}}, "spec.repeat_intensity"),
    ({"demographics": {"questions": [{"id": "age", "label": "Age again", "kind": "number"}]}}, "demographics.questions.0.id"),
    ({"demographics": {"questions": [{"id": "q", "label": "Pick", "options": ["one"]}]}},
     "demographics.questions.0.options"),
    ({"demographics": {"questions": [{"id": "q", "label": "Say", "kind": "text", "min": 3}]}},
     "demographics.questions.0.min"),
    ({"colour": "blue"}, "colour"),
])
def test_settings_are_validated(client, settings: dict, field: str) -> None:
    r = client.post("/v1/studies", json={"title": "Recognition", **settings})
    assert r.status_code == 422, r.text
    assert field in {e["parameter"] for e in r.json()["errors"]}


def test_get_routes_answer_head(client) -> None:
    study = create(client, spec=SMALL_SPEC)
    for path in (f"/v1/studies/{study['id']}", f"/studies/{study['id']}", "/studies/new"):
        get, head = client.get(path), client.head(path)
        assert head.status_code == get.status_code == 200 and head.content == b""


def _upgraded(monkeypatch: pytest.MonkeyPatch) -> dict:
    """The service as if upgraded in place: another package version and model key."""
    before = versions.model_document()
    after = {**before, "package": "99.0.0", "model_key": "f" * 64}
    monkeypatch.setattr(versions, "model_document", lambda: after)
    return before


def test_a_study_keeps_the_model_it_was_created_under(client) -> None:
    study = create(client, spec=SMALL_SPEC)
    version = client.get("/version").json()
    summary = client.get(f"/v1/studies/{study['id']}/summary", headers=bearer(study["admin_token"])).json()
    assert summary["model"]["study"] == {name: version[name] for name in MODEL_FIELDS}
    assert summary["model"]["service"] == summary["model"]["study"] and summary["model"]["same"] is True


def _refused(r, before: dict) -> None:
    assert r.status_code == 409 and r.headers["content-type"].startswith("application/problem+json"), r.text
    problem = r.json()
    assert problem["type"].endswith("/model-changed")
    assert before["package"] in problem["detail"] and before["model_key"] in problem["detail"]
    assert "99.0.0" in problem["detail"] and "f" * 64 in problem["detail"] and problem["value"] == "f" * 64
    assert before["model_key"] in problem["allowed"]


@pytest.mark.parametrize("step", ["start", "demographics", "state", "answer"])
def test_a_study_refuses_its_items_when_the_model_changed(client, monkeypatch, step: str) -> None:
    study = create(client, spec=SMALL_SPEC)
    sid = study["id"]
    token, current = start(client, sid)
    if step in ("state", "answer"):
        current = demographics(client, sid, token, age=30, sex="female")
        assert answer(client, sid, token, 1, "happiness").status_code == 200
    before = _upgraded(monkeypatch)
    if step == "start":
        r = client.post(f"/v1/studies/{sid}/sessions", json={"consent": True})
    elif step == "demographics":
        r = client.post(f"/v1/studies/{sid}/session/demographics", json={"age": 30, "sex": "female"},
                        headers=bearer(token))
    elif step == "state":
        r = client.get(f"/v1/studies/{sid}/session", headers=bearer(token))
    else:
        r = answer(client, sid, token, 2, "fear")
    _refused(r, before)
    admin = bearer(study["admin_token"])
    summary = client.get(f"/v1/studies/{sid}/summary", headers=admin).json()
    assert summary["model"]["same"] is False and summary["model"]["service"]["package"] == "99.0.0"
    given = 1 if step in ("state", "answer") else 0  # the answer before the upgrade; nothing after it
    assert summary["sessions"]["started"] == 1 and summary["sessions"]["answers"] == given
    assert [r["model_key"] for r in export_rows(client, study)] == [before["model_key"]] * given


def test_a_finished_participant_is_still_told_they_are_done(client, monkeypatch) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    sid = study["id"]
    token, current = start(client, sid)
    while current["stage"] == "items":
        current = answer(client, sid, token, current["item"]["position"], "fear").json()
    _upgraded(monkeypatch)
    assert state(client, sid, token)["stage"] == "done"


def test_a_study_made_before_studies_kept_their_model_is_served_as_before(client, database_url: str,
                                                                         monkeypatch) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    engine = create_engine(sqlalchemy_url(database_url, "."))
    with engine.begin() as connection:
        connection.execute(text("UPDATE studies SET drawn_by = NULL WHERE id = :id"), {"id": study["id"]})
    engine.dispose()
    _upgraded(monkeypatch)
    token, current = start(client, study["id"])
    assert current["stage"] == "items"
    assert answer(client, study["id"], token, 1, "fear").status_code == 200
    summary = client.get(f"/v1/studies/{study['id']}/summary", headers=bearer(study["admin_token"])).json()
    assert summary["model"]["study"] is None and summary["model"]["same"] is None
    assert [(r["facestim_version"], r["model_key"]) for r in export_rows(client, study)] == [("", "")]


def _shown(client, study: dict) -> list[str]:
    """The stimulus URL of every item one participant is shown, in order."""
    sid = study["id"]
    token, current = start(client, sid)
    urls = []
    while current["stage"] == "items":
        urls.append(current["item"]["stimulus"])
        current = answer(client, sid, token, current["item"]["position"], "neutral").json()
    return urls


def _public_key(client, spec: dict) -> list[dict]:
    r = client.post("/v1/forms?format=answer-key", json=spec)
    assert r.status_code == 200, r.text
    return r.json()["items"]


def _tokens(urls: list[str]) -> set[str]:
    return {u.rsplit("/", 1)[1] for u in urls}


def test_a_study_on_a_guessable_spec_shows_faces_no_public_route_recomputes(client) -> None:
    """The public form routes compute any spec's faces and answer key. A participant who guesses a
    study's spec (here, with no randomization_seed) must not find the study's images there: not
    their tokens, nor the faces themselves (same bytes). The researcher's summary holds the seed
    the study drew, from which the same public routes rebuild its form set exactly."""
    spec = {**SMALL_SPEC, "identity": "item", "versions": 1}
    study = create(client, spec=spec, demographics={"age": False, "sex": False})
    shown = _shown(client, study)
    guessed = _public_key(client, spec)
    assert not _tokens(shown) & _tokens([row["stimulus_url"] for row in guessed])
    faces = {client.get(row["readable_url"]).content for row in guessed}
    assert not {unpadded(client.get(u).content, "png") for u in shown} & faces

    summary = client.get(f"/v1/studies/{study['id']}/summary", headers=bearer(study["admin_token"])).json()
    seed = summary["settings"]["spec"]["randomization_seed"]
    rebuilt = _public_key(client, {**spec, "randomization_seed": seed})
    assert _tokens(shown) <= _tokens([row["stimulus_url"] for row in rebuilt])
    # Each study draws its own.
    other = create(client, spec=spec, demographics={"age": False, "sex": False})
    assert not _tokens(_shown(client, other)) & _tokens(shown)


def test_a_study_given_a_seed_keeps_it(client) -> None:
    spec = {**SMALL_SPEC, "versions": 1, "randomization_seed": 41}
    study = create(client, spec=spec, demographics={"age": False, "sex": False})
    summary = client.get(f"/v1/studies/{study['id']}/summary", headers=bearer(study["admin_token"])).json()
    assert summary["settings"]["spec"]["randomization_seed"] == 41
    assert _tokens(_shown(client, study)) <= _tokens([row["stimulus_url"] for row in _public_key(client, spec)])


@pytest.mark.parametrize(("extra", "offered"), [({}, ()), ({"dont_know": True}, ("dont_know",)),
                                                ({"dont_know": True, "item_seconds": 5}, ("dont_know", "timeout"))])
def test_a_refused_answer_is_told_what_this_study_takes(client, extra: dict, offered: tuple[str, ...]) -> None:
    study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False}, **extra)
    token, _ = start(client, study["id"])
    r = answer(client, study["id"], token, 1, "joy")
    assert r.status_code == 422 and r.json()["parameter"] == "answer"
    assert r.json()["allowed"] == "one of: " + ", ".join((*ANSWER_CHOICES, *offered))
