"""A participant's way through a study: consent -> demographics -> one face at a time -> thanks.

The state a participant's page is given names the step they are at and, on the items step,
the one face to show now, by its opaque stimulus URL only: no item id, emotion, intensity,
seed or repeat link, so nothing but the drawing tells the answer. The next face's URL is
given too, so the page can load it while the participant looks at this one.

The study's form set is built from its FormSpec with `app.forms.build_form_set`, the same
function the exports and `/v1/analysis` use, so positions and item ids agree with them.
"""

from __future__ import annotations

import secrets
import threading
from collections.abc import Callable
from typing import Any

from app.forms import ANSWER_CHOICES, ConstraintError, FormItem, FormSet, FormSpec, build_form_set, spec_key
from app.forms.spec import SEED_MAX
from app.studies.errors import InvalidAnswer, ModelChanged, SessionExpired, WrongStage
from app.studies.model import DONT_KNOW, TIMEOUT, ItemAnswer, StudySettings
from app.studies.store import Answer, Session

StimulusUrl = Callable[[dict], str]
FaceKey = Callable[[dict], str]
FORM_SET_CACHE = 32


class Forms:
    """Form sets of the studies in use, and the opaque URL of each item's face."""

    def __init__(self, stimulus_url: StimulusUrl, face_key: FaceKey) -> None:
        self._stimulus_url, self._face_key = stimulus_url, face_key
        self._sets: dict[str, FormSet] = {}
        self._lock = threading.Lock()

    def form_set(self, spec: FormSpec) -> FormSet:
        key = spec_key(spec)
        with self._lock:
            found = self._sets.get(key)
        if found is not None:
            return found
        try:
            built = build_form_set(spec, self._face_key)
        except ConstraintError as exc:
            raise InvalidAnswer(f"the form design cannot be ordered: {exc}",
                                allowed="fewer constraints or more emotions") from exc
        with self._lock:
            while len(self._sets) >= FORM_SET_CACHE:
                self._sets.pop(next(iter(self._sets)))
            self._sets[key] = built
        return built

    def items(self, settings: StudySettings, session: Session) -> list[FormItem]:
        return self.form_set(settings.spec).version(session.version).items

    def stimulus_url(self, item: FormItem) -> str:
        return self._stimulus_url(dict(item.params))


def with_private_seed(settings: StudySettings) -> StudySettings:
    """The study's settings, with a random `randomization_seed` where its spec gives none.

    The public form routes compute any spec's faces and answer key: a study on a guessable spec
    (the default seed, 0) would let a participant draw its very faces and match them to the
    images shown. A seed drawn here, kept with the study's settings (its admin sees it, so the
    form set can be rebuilt from them), is known to no one else. A seed the researcher gives
    is used as it is: it is then theirs to keep private.
    """
    if "randomization_seed" in settings.spec.model_fields_set:
        return settings
    spec = settings.spec.model_copy(update={"randomization_seed": secrets.randbelow(SEED_MAX + 1)})
    return settings.model_copy(update={"spec": spec})


def same_model(drawn_by: dict[str, Any] | None, service: dict[str, Any]) -> None:
    """Refuses, when the study's faces would be drawn by another model than it was created under.

    Faces are drawn from their parameters on every request, so after an upgrade the same item
    would show later participants another drawing. The model key covers the model and the
    libraries that shape the bytes (`app.versions`). A study created before studies kept their
    model (None) has nothing to compare with.
    """
    if drawn_by is not None and drawn_by["model_key"] != service["model_key"]:
        raise ModelChanged(drawn_by, service)


def offered_answers(settings: StudySettings) -> tuple[str, ...]:
    """The answers an item of this study takes: the seven emotions, and "don't know" or a timeout
    where the study offers them."""
    return (*ANSWER_CHOICES, *((DONT_KNOW,) if settings.dont_know else ()),
            *((TIMEOUT,) if settings.item_seconds is not None else ()))


def asks_demographics(settings: StudySettings) -> bool:
    d = settings.demographics
    return d.age or d.sex or bool(d.questions)


def expires_at(settings: StudySettings, session: Session) -> int | None:
    if settings.session_minutes is None:
        return None
    return session.created_at + settings.session_minutes * 60_000


def stage(settings: StudySettings, session: Session, now: int) -> str:
    if session.completed_at is not None:
        return "done"
    limit = expires_at(settings, session)
    if limit is not None and now >= limit:
        return "expired"
    return "demographics" if session.demographics is None else "items"


def participant_state(forms: Forms, settings: StudySettings, session: Session, now: int) -> dict[str, Any]:
    """What the participant's page shows next (nothing in it gives an item's answer away)."""
    items = forms.items(settings, session)
    answered = session.answered
    step = stage(settings, session, now)
    state: dict[str, Any] = {
        "stage": step,
        "progress": {"answered": answered, "total": len(items)},
        "item": None,
        "next_stimulus": None,
        "expires_at": expires_at(settings, session),
        "completion_code": settings.completion_code if step == "done" else None,
    }
    if step == "items" and answered < len(items):
        item = items[answered]
        state["item"] = {"position": item.position, "stimulus": forms.stimulus_url(item), "practice": item.practice,
                         "time_limit_ms": None if settings.item_seconds is None else settings.item_seconds * 1000}
        if answered + 1 < len(items):
            state["next_stimulus"] = forms.stimulus_url(items[answered + 1])
    return state


def checked_answer(settings: StudySettings, session: Session, body: ItemAnswer, items: list[FormItem],
                   now: int) -> Answer:
    """The answer to store, once the session is at the items step and the answer is one it offers."""
    step = stage(settings, session, now)
    if step == "expired":
        raise SessionExpired(f"the study allows {settings.session_minutes} minutes and they have run out")
    if step == "demographics":
        raise WrongStage("the demographic questions come before the faces", allowed="POST .../session/demographics")
    if body.position > len(items):
        raise InvalidAnswer(f"position {body.position} is out of range; the form has positions 1..{len(items)}",
                            allowed=f"1..{len(items)}", parameter="position", value=body.position)
    if body.answer == DONT_KNOW and not settings.dont_know:
        raise InvalidAnswer("this study offers no \"don't know\" answer", allowed="one of the seven emotions",
                            parameter="answer", value=body.answer)
    if body.answer == TIMEOUT and settings.item_seconds is None:
        raise InvalidAnswer("this study has no time limit per item", allowed="one of the seven emotions",
                            parameter="answer", value=body.answer)
    item = items[body.position - 1]
    return Answer(body.position, item.item_id, body.answer, body.response_ms, now)
