"""Study settings and participants' inputs: validated once, errors naming the value and what is allowed."""

from __future__ import annotations

import unicodedata

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import ValidationError

from app.studies.model import (
    Consent,
    DemographicAnswers,
    Demographics,
    ItemAnswer,
    OpenState,
    Question,
    StudySettings,
    clean_text,
)


def test_defaults_are_the_source_study() -> None:
    s = StudySettings(title="Recognition")
    assert s.spec.versions == 10 and s.demographics.age and s.demographics.sex
    assert s.age_bins == [25, 55] and s.assignment == "balanced-random" and s.open


@given(st.text(max_size=300))
def test_clean_text_keeps_printable_text_or_says_why_not(text: str) -> None:
    try:
        cleaned = clean_text("title", text, 200)
    except ValueError as exc:
        assert "title" in str(exc) and "allowed" in str(exc)
    else:
        assert cleaned == cleaned.strip() and 1 <= len(cleaned) <= 200 and cleaned in text.replace("\r\n", "\n")
        assert not any(unicodedata.category(c) in ("Cc", "Cf", "Cs", "Co") for c in cleaned)


@pytest.mark.parametrize("text", ["a\x00b", "a\u202eb", "a\tb", "a\nb"])
def test_titles_hold_no_control_or_direction_characters(text: str) -> None:
    with pytest.raises(ValueError, match="control character"):
        clean_text("title", text, 200)


def test_consent_may_have_paragraphs() -> None:
    assert clean_text("consent", "One.\r\n\r\nTwo.", 100, multiline=True) == "One.\n\nTwo."


@pytest.mark.parametrize(("question", "message"), [
    ({"id": "Age2", "label": "x"}, "question id"),
    ({"id": "sex", "label": "x", "options": ["a", "b"]}, "other than 'age' and 'sex'"),
    ({"id": "q", "label": "x", "options": ["a"]}, "at least 2 options"),
    ({"id": "q", "label": "x", "options": ["a", "a"]}, "differ"),
    ({"id": "q", "label": "x", "kind": "text", "options": ["a", "b"]}, "takes no options"),
    ({"id": "q", "label": "x", "kind": "number", "min": 5, "max": 1}, "above max"),
    ({"id": "q", "label": "x", "kind": "text", "min": 1}, "only number questions"),
])
def test_questions_are_checked(question: dict, message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        Question(**question)


@pytest.mark.parametrize(("kind", "value", "ok"), [
    ("choice", "left", True), ("choice", "up", False), ("number", 7, True), ("number", 99, False),
    ("number", True, False), ("number", "7", False), ("text", "Lisbon", True), ("text", "a\x07", False),
])
def test_answers_to_questions(kind: str, value: object, ok: bool) -> None:
    extra = {"options": ["left", "right"]} if kind == "choice" else {"min": 0, "max": 10} if kind == "number" else {}
    q = Question(id="q", label="Q", kind=kind, **extra)
    if ok:
        assert q.check(value) == value
    else:
        with pytest.raises(ValueError, match="q"):
            q.check(value)


def test_demographic_answers_only_what_is_asked() -> None:
    asked = Demographics(age=True, sex=False, required=True)
    assert DemographicAnswers(age=30).checked(asked) == {"age": 30}
    for bad, message in ((DemographicAnswers(age=30, sex="male"), "does not ask for sex"),
                         (DemographicAnswers(), "age is required"),
                         (DemographicAnswers(age=30, answers={"x": 1}), "asks no question 'x'")):
        with pytest.raises(ValueError, match=message):
            bad.checked(asked)


@pytest.mark.parametrize("body", [{"position": 0, "answer": "fear", "response_ms": 1},
                                  {"position": 1, "answer": "joy", "response_ms": 1},
                                  {"position": 1, "answer": "fear", "response_ms": -1},
                                  {"position": 1, "answer": "fear", "response_ms": 1, "extra": 1}])
def test_item_answers_are_bounded(body: dict) -> None:
    with pytest.raises(ValidationError):
        ItemAnswer(**body)


@pytest.mark.parametrize(("model", "body", "field"), [
    (OpenState, '{"open": "no"}', "open"),
    (OpenState, '{"open": "false"}', "open"),
    (OpenState, '{"open": 0}', "open"),
    (StudySettings, '{"title": "T", "open": "yes"}', "open"),
    (StudySettings, '{"title": "T", "dont_know": 1}', "dont_know"),
    (StudySettings, '{"title": "T", "max_participants": "100"}', "max_participants"),
    (StudySettings, '{"title": "T", "item_seconds": true}', "item_seconds"),
    (StudySettings, '{"title": "T", "demographics": {"age": "yes"}}', "demographics.age"),
    (DemographicAnswers, '{"age": "34"}', "age"),
    (DemographicAnswers, '{"age": true}', "age"),
    (DemographicAnswers, '{"answers": {"q": true}}', "answers.q"),
    (ItemAnswer, '{"position": 1, "answer": "happiness", "response_ms": "100"}', "response_ms"),
    (ItemAnswer, '{"position": true, "answer": "happiness", "response_ms": 100}', "position"),
    (ItemAnswer, '{"position": 1.0, "answer": "happiness", "response_ms": 100}', "position"),
    (Consent, '{"consent": "true"}', "consent"),
])
def test_a_string_is_no_bool_or_number_and_a_bool_no_number(model, body: str, field: str) -> None:
    with pytest.raises(ValidationError) as caught:
        model.model_validate_json(body)
    places = {".".join(map(str, e["loc"])) for e in caught.value.errors()}
    assert any(place == field or place.startswith(f"{field}.") for place in places), places


@pytest.mark.parametrize(("model", "body"), [
    (OpenState, '{"open": false}'),
    (StudySettings, '{"title": "T", "open": true, "item_seconds": 10, "demographics": {"age": false}}'),
    (DemographicAnswers, '{"age": 34, "sex": "female", "answers": {"q": 3, "r": "text", "s": null}}'),
    (ItemAnswer, '{"position": 1, "answer": "happiness", "response_ms": 100}'),
    (Consent, '{"consent": true}'),
])
def test_what_the_pages_send_is_read(model, body: str) -> None:
    model.model_validate_json(body)
