"""The studies' JSON API: parse once, call the store in a worker thread, answer JSON or a problem.

Every response is `Cache-Control: no-store` (answers and tokens are nobody's cache's
business). Domain errors (`app.studies.errors`) become RFC 9457 problems here and only here.
The service's HTTP layer is reached in two places only: the problem type every error is
answered with (`app.problems`), and the two callables `studies_router` is given, which name
a face by its opaque stimulus URL and by its key.

What draws the faces (`app.versions.model_document`) is read at each request: a study is
created under it, and its items are served only while the service still runs that model.
"""

from __future__ import annotations

import dataclasses
import json
import threading
import time
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from typing import Any, TypeVar

from anyio import to_thread
from fastapi import APIRouter, FastAPI, Request
from pydantic import BaseModel
from starlette.responses import Response, StreamingResponse

from app import versions
from app.api.json_body import read_model
from app.api.problems import Issue, Problem, bad_request
from app.config import Settings
from app.errors import InputError
from app.forms import ANSWER_CHOICES, confusion_heatmap, group_chart, recognition_chart
from app.studies import export, flow
from app.studies.database import connect, database_url, migrate
from app.studies.errors import InvalidAnswer, StudyError
from app.studies.flow import Forms
from app.studies.model import Consent, DemographicAnswers, ItemAnswer, OpenState, StudySettings
from app.studies.pages import page_routes
from app.studies.security import bearer
from app.studies.store import Answer, Fixed, Session, Store, Study

JSON = "application/json"
GET = ["GET", "HEAD"]
NO_STORE = {"Cache-Control": "no-store"}
ANALYSIS_FORMATS = ("json", "csv", "svg")
TABLES = ("counts", "confusion", "recognition", "recognition_by_group", "consistency", "rejected_rows")
CHARTS: dict[str, Callable[[Any], str]] = {
    "recognition": recognition_chart, "confusion": confusion_heatmap,
    "sex": lambda a: group_chart(a, "sex"), "age": lambda a: group_chart(a, "age")}
ANALYSIS_QUERY = {"format": ANALYSIS_FORMATS, "table": TABLES, "chart": tuple(CHARTS),
                  "include_repeats": ("true", "false")}
Model = TypeVar("Model", bound=BaseModel)


def now_ms() -> int:
    return int(time.time() * 1000)


class Backend:
    """The store, its database opened and migrated once: at start, or at the first request."""

    def __init__(self, url: str) -> None:
        self.url = url
        self._store: Store | None = None
        self._lock = threading.Lock()

    def store(self) -> Store:
        with self._lock:
            if self._store is None:
                engine = connect(self.url)
                migrate(engine)
                self._store = Store(engine)
            return self._store

    def close(self) -> None:
        with self._lock:
            if self._store is not None:
                self._store.engine.dispose()
                self._store = None


def _problem(exc: StudyError) -> Problem:
    headers = {}
    if exc.status == 401:
        headers["WWW-Authenticate"] = "Bearer"
    if exc.status == 429:
        headers["Retry-After"] = str(getattr(exc, "retry_after", 10))
    issue = Issue(exc.parameter, str(exc), exc.value, exc.allowed, exc.code)
    return Problem(exc.status, exc.code, exc.title, (issue,), headers=headers)


async def _call(fn: Callable[..., Any], *args: Any) -> Any:
    try:
        return await to_thread.run_sync(fn, *args)
    except StudyError as exc:
        raise _problem(exc) from None


def _json(doc: object, status: int = 200) -> Response:
    body = json.dumps(doc, ensure_ascii=False, separators=(",", ":")).encode("utf-8")
    return Response(body, status_code=status, media_type=JSON, headers=NO_STORE)


async def _body(request: Request, model: type[Model]) -> Model:
    raw = await request.body()
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if raw.strip() and kind != JSON:  # see app.studies.security: no cross-site form can send JSON without a preflight
        raise Problem(415, "unsupported-media-type", "The body must be JSON",
                      (Issue("Content-Type", f"the body's type is {kind or 'not given'}", kind[:80] or None, JSON,
                             code="unsupported-media-type"),))
    return read_model(model, raw)


def _no_query(request: Request) -> None:
    if request.url.query:
        raise bad_request([Issue("query", f"{request.url.path} takes no query parameters", request.url.query[:80],
                                 "no parameters", code="unknown-parameter")])


def _analysis_query(request: Request) -> dict[str, str]:
    values: dict[str, str] = {}
    issues = []
    for name, value in request.query_params.multi_items():
        allowed = ANALYSIS_QUERY.get(name)
        if allowed is None:
            issues.append(Issue(name, f"unknown parameter {name!r}", None, ", ".join(ANALYSIS_QUERY),
                                code="unknown-parameter"))
        elif name in values:
            issues.append(Issue(name, f"{name} is given twice", value[:80], "once", code="repeated-parameter"))
        elif value not in allowed:
            issues.append(Issue(name, f"{name}={value[:80]!r} is not allowed", value[:80], ", ".join(allowed)))
        else:
            values[name] = value
    if issues:
        raise bad_request(issues)
    return values


def public_study(study: Study, items: int) -> dict[str, Any]:
    """What a participant's page may know of a study (nothing of the answers)."""
    s = study.settings
    return {"id": study.id, "title": s.title, "consent": s.consent, "open": study.is_open,
            "demographics": s.demographics.model_dump(mode="json"), "choices": list(ANSWER_CHOICES),
            "dont_know": s.dont_know, "items": items, "item_seconds": s.item_seconds,
            "session_minutes": s.session_minutes}


def studies_router(config: Settings, stimulus_url: Callable[[dict], str],
                   face_key: Callable[[dict], str]) -> APIRouter:
    """The studies' routes; `stimulus_url(params)` is the opaque URL of a face, `face_key(params)` its key."""
    backend = Backend(database_url(config.database_url, config.data_dir))
    forms = Forms(stimulus_url, face_key)

    @asynccontextmanager
    async def lifespan(_app: FastAPI) -> AsyncIterator[None]:
        await to_thread.run_sync(backend.store)  # a database that cannot be set up stops the start
        yield
        backend.close()

    router = APIRouter(lifespan=lifespan)
    store = backend.store

    def drawing(fixed: Fixed) -> None:
        # Read at each request, not at start: the study is checked against what draws its faces now.
        flow.same_model(fixed.drawn_by, versions.model_document())

    def state(fixed: Fixed, session: Session) -> dict[str, Any]:
        now = now_ms()
        if flow.stage(fixed.settings, session, now) == "items":
            drawing(fixed)
        return flow.participant_state(forms, fixed.settings, session, now)

    def admin(request: Request, study_id: str) -> Study:
        return store().admin_study(study_id, bearer(request.headers.get("authorization")))

    def participant(request: Request, study_id: str) -> tuple[Fixed, Session]:
        fixed = store().fixed(study_id)  # an unknown study is a 404 before any token is looked at
        return fixed, store().session(study_id, bearer(request.headers.get("authorization")))

    @router.post("/v1/studies", include_in_schema=False)
    async def create(request: Request) -> Response:
        _no_query(request)
        settings = flow.with_private_seed(await _body(request, StudySettings))

        def run() -> dict[str, Any]:
            form_set = forms.form_set(settings.spec)  # an unsatisfiable design is refused before storing
            study, token = store().create_study(settings, form_set.key, now_ms(),
                                                drawn_by=versions.model_document())
            return {"id": study.id, "admin_token": token, "participant_url": f"/studies/{study.id}",
                    "admin_url": f"/studies/{study.id}/admin#{token}",
                    "study": public_study(study, len(form_set.versions[0].items))}

        return _json(await _call(run), 201)

    # One route for the study's methods, so that a 405 lists all of them in Allow.
    @router.api_route("/v1/studies/{study_id}", methods=[*GET, "PATCH", "DELETE"], include_in_schema=False)
    async def study_resource(request: Request, study_id: str) -> Response:
        _no_query(request)
        if request.method == "PATCH":
            return await set_open(request, study_id)
        if request.method == "DELETE":
            await _call(lambda: store().delete_study(admin(request, study_id).id))
            return Response(status_code=204, headers=NO_STORE)

        def run() -> dict[str, Any]:
            study = store().study(study_id)
            return public_study(study, len(forms.form_set(study.settings.spec).versions[0].items))

        return _json(await _call(run))

    async def set_open(request: Request, study_id: str) -> Response:
        body = await _body(request, OpenState)

        def run() -> dict[str, Any]:
            study = admin(request, study_id)
            store().set_open(study.id, body.open)
            return summary_of(store().study(study.id))

        return _json(await _call(run))

    def summary_of(study: Study) -> dict[str, Any]:
        summary = store().summary(study.id)
        count = study.settings.spec.versions
        service = versions.model_document()
        same = None if study.drawn_by is None else study.drawn_by["model_key"] == service["model_key"]
        return {"id": study.id, "open": study.is_open, "created_at": study.created_at, "set_key": study.spec_key,
                "model": {"study": study.drawn_by, "service": service, "same": same},
                "participant_url": f"/studies/{study.id}", "settings": study.settings.model_dump(mode="json"),
                "sessions": {"started": summary.started, "completed": summary.completed,
                             "in_progress": summary.started - summary.completed, "answers": summary.answers},
                "by_version": [{"version": v, "started": summary.by_version.get(v, (0, 0))[0],
                                "completed": summary.by_version.get(v, (0, 0))[1]} for v in range(1, count + 1)]}

    @router.api_route("/v1/studies/{study_id}/summary", methods=GET, include_in_schema=False)
    async def summary(request: Request, study_id: str) -> Response:
        _no_query(request)
        return _json(await _call(lambda: summary_of(admin(request, study_id))))

    @router.api_route("/v1/studies/{study_id}/answers.csv", methods=GET, include_in_schema=False)
    async def answers_csv(request: Request, study_id: str) -> Response:
        _no_query(request)
        study = await _call(admin, request, study_id)
        # A plain iterator: Starlette pulls each chunk in a worker thread, so the database is read
        # in batches as the download goes, never in the event loop.
        chunks = export.csv_chunks(study.settings, study.drawn_by, store().export(study.id), study.spec_key)
        return StreamingResponse(chunks, media_type="text/csv; charset=utf-8", headers={
            **NO_STORE, "Content-Disposition": f'attachment; filename="study-{study.id}-answers.csv"'})

    @router.api_route("/v1/studies/{study_id}/analysis", methods=GET, include_in_schema=False)
    async def analysis(request: Request, study_id: str) -> Response:
        query = _analysis_query(request)

        def run() -> tuple[bytes, str]:
            study = admin(request, study_id)
            result = export.analysis(study.settings, forms.form_set(study.settings.spec), store().export(study.id),
                                     include_repeats=query.get("include_repeats", "true") == "true")
            fmt = query.get("format", "json")
            if fmt == "csv":
                return result.to_csv()[f"{query.get('table', 'recognition')}.csv"].encode("utf-8"), "text/csv; charset=utf-8"
            if fmt == "svg":
                return CHARTS[query.get("chart", "recognition")](result).encode("utf-8"), "image/svg+xml"
            doc = {**result.to_dict(), "drawn_by": study.drawn_by}
            return json.dumps(doc, ensure_ascii=False).encode("utf-8"), JSON

        content, media_type = await _call(run)
        return Response(content, media_type=media_type, headers=NO_STORE)

    @router.post("/v1/studies/{study_id}/sessions", include_in_schema=False)
    async def start(request: Request, study_id: str) -> Response:
        _no_query(request)
        await _body(request, Consent)

        def run() -> dict[str, Any]:
            study = store().study(study_id)
            fixed = Fixed(study.settings, study.drawn_by)
            drawing(fixed)  # before a participant is counted or asked anything
            none_asked = None if flow.asks_demographics(study.settings) else {}
            session, token = store().start_session(study, now_ms(), none_asked)
            return {"token": token, "state": state(fixed, session)}

        return _json(await _call(run), 201)

    @router.api_route("/v1/studies/{study_id}/session", methods=GET, include_in_schema=False)
    async def session_state(request: Request, study_id: str) -> Response:
        _no_query(request)
        return _json(await _call(lambda: state(*participant(request, study_id))))

    @router.post("/v1/studies/{study_id}/session/demographics", include_in_schema=False)
    async def demographics(request: Request, study_id: str) -> Response:
        _no_query(request)
        body = await _body(request, DemographicAnswers)

        def run() -> dict[str, Any]:
            fixed, session = participant(request, study_id)
            drawing(fixed)  # the faces come next: refuse before storing anything
            try:
                values = body.checked(fixed.settings.demographics)
            except ValueError as exc:  # an InputError names the answer and its value
                field = exc if isinstance(exc, InputError) else None
                raise InvalidAnswer(str(exc), allowed=(field and field.allowed) or "the questions the study asks",
                                    parameter=field and field.field, value=field and field.value) from None
            return state(fixed, store().set_demographics(session, values))

        return _json(await _call(run))

    @router.post("/v1/studies/{study_id}/session/answers", include_in_schema=False)
    async def answer(request: Request, study_id: str) -> Response:
        _no_query(request)
        body = await _item_answer(request, study_id)

        def run() -> dict[str, Any]:
            fixed = store().fixed(study_id)
            settings = fixed.settings

            def make(session: Session) -> tuple[Answer, int]:
                drawing(fixed)  # an answer to another drawing than the study's is not one of its data
                items = forms.items(settings, session)
                return flow.checked_answer(settings, session, body, items, now_ms()), len(items)

            token = bearer(request.headers.get("authorization"))
            return state(fixed, store().add_answer(study_id, token, make))

        return _json(await _call(run))

    async def _item_answer(request: Request, study_id: str) -> ItemAnswer:
        """The body of an answer; a refused answer is told what this study takes (the body's model
        knows every answer any study may take, "don't know" and timeouts included)."""
        try:
            return await _body(request, ItemAnswer)
        except Problem as exc:
            if not any(i.parameter == "answer" for i in exc.issues):
                raise
            try:
                settings = (await _call(store().fixed, study_id)).settings
            except Problem:
                raise exc from None  # an unknown study: the body's own problem
            allowed = "one of: " + ", ".join(flow.offered_answers(settings))
            issues = tuple(dataclasses.replace(i, allowed=allowed) if i.parameter == "answer" else i
                           for i in exc.issues)
            raise dataclasses.replace(exc, issues=issues) from None

    page_routes(router, lambda study_id: store().study(study_id))
    return router
