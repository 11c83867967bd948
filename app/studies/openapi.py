"""The OpenAPI description of the studies' routes and pages, merged into the service's document.

The request bodies' schemas are the pydantic models that validate them (`app.studies.model`),
so the document cannot promise what the routes refuse.
"""

from __future__ import annotations

import copy
from typing import Any

from app.studies.model import Consent, DemographicAnswers, ItemAnswer, OpenState, StudySettings
from app.studies.pages import ASSETS
from app.studies.web import ANALYSIS_QUERY

PROBLEM = "application/problem+json"
TAG = "studies"
STUDY_ID = {"name": "study_id", "in": "path", "required": True, "description": "the study's id (22 characters)",
            "schema": {"type": "string", "pattern": "^[A-Za-z0-9_-]{22}$"}}
ADMIN = [{"adminToken": []}]
PARTICIPANT = [{"participantToken": []}]
NEW_PROBLEMS = {401: "A valid token is needed (Authorization: Bearer <token>)",
                409: "Not possible at this step (closed or full study, an item not being shown, an answer changed, "
                     "or the service draws the study's faces with another model: model-changed)",
                415: "The body must be application/json", 429: "Too many new sessions for this study (or new studies); see Retry-After"}
_STR, _INT, _BOOL = {"type": "string"}, {"type": "integer"}, {"type": "boolean"}
_NULL_STR, _NULL_INT = {"type": ["string", "null"]}, {"type": ["integer", "null"]}


def _obj(properties: dict[str, Any]) -> dict[str, Any]:
    return {"type": "object", "required": list(properties), "properties": properties}


def _ref(name: str) -> dict[str, str]:
    return {"$ref": f"#/components/schemas/{name}"}


def _problems(*statuses: int) -> dict[str, Any]:
    return {str(s): {"$ref": f"#/components/responses/Problem{s}"} for s in statuses}


def _json(description: str, schema: str) -> dict[str, Any]:
    return {"description": description, "content": {"application/json": {"schema": _ref(schema)}}}


def _body(schema: str) -> dict[str, Any]:
    return {"required": True, "content": {"application/json": {"schema": _ref(schema)}}}


def _op(op_id: str, summary: str, responses: dict[str, Any], *, description: str | None = None,
        security: list | None = None, body: str | None = None, parameters: list | None = None,
        study: bool = True) -> dict[str, Any]:
    op: dict[str, Any] = {"operationId": op_id, "summary": summary, "tags": [TAG],
                          "parameters": ([STUDY_ID] if study else []) + (parameters or []), "responses": responses}
    if description:
        op["description"] = description
    if security:
        op["security"] = security
    if body:
        op["requestBody"] = _body(body)
    return op


def _page(op_id: str, summary: str, description: str, study: bool = True) -> dict[str, Any]:
    html = {"text/html": {"schema": {"type": "string"}}}
    responses: dict[str, Any] = {"200": {"description": "The page", "content": html}}
    if study:
        responses["404"] = {"description": "No such study: the page, which says so", "content": html}
    return {"get": _op(op_id, summary, responses, description=description, study=study)}


def _analysis_parameters() -> list[dict[str, Any]]:
    defaults = {"format": "json", "table": "recognition", "chart": "recognition", "include_repeats": "true"}
    notes = {"format": "json: the whole analysis; csv: one table; svg: one chart",
             "table": "with format=csv", "chart": "with format=svg",
             "include_repeats": "count the second showing of repeated faces in the tables"}
    return [{"name": name, "in": "query", "required": False, "description": notes[name],
             "schema": {"type": "string", "enum": list(allowed), "default": defaults[name]}}
            for name, allowed in ANALYSIS_QUERY.items()]


def paths() -> dict[str, Any]:
    state = _json("The participant's next step", "ParticipantState")
    return {
        "/v1/studies": {"post": _op(
            "create_study", "Create a study", {"201": _json("The study, its links and its admin token", "CreatedStudy"),
                                               **_problems(400, 413, 414, 415, 422, 429)},
            description="The body is the study's settings with its FormSpec (`spec`, every field optional). "
                        "A spec without a randomization_seed gets a random one, kept with the study and shown "
                        "in its summary, so that no public route draws the study's faces. "
                        "The admin token is in the answer once and stored only hashed: keep admin_url. "
                        "At most 30 studies a minute are created, service-wide.",
            body="StudySettings", study=False)},
        "/v1/studies/{study_id}": {
            "get": _op("study", "What a participant's page needs to know of a study",
                       {"200": _json("The study", "PublicStudy"), **_problems(400, 404)}),
            "patch": _op("set_study_open", "Open or close a study to new participants",
                         {"200": _json("The study's summary", "StudySummary"), **_problems(400, 401, 404, 415, 422)},
                         security=ADMIN, body="OpenState"),
            "delete": _op("delete_study", "Delete a study with every session and answer",
                          {"204": {"description": "Deleted"}, **_problems(400, 401, 404)}, security=ADMIN),
        },
        "/v1/studies/{study_id}/summary": {"get": _op(
            "study_summary", "Responses so far, per version", {"200": _json("The summary", "StudySummary"),
                                                                **_problems(400, 401, 404)}, security=ADMIN)},
        "/v1/studies/{study_id}/answers.csv": {"get": _op(
            "study_answers", "Every answer, as the CSV POST /v1/analysis reads",
            {"200": {"description": "One row per answer: respondent, age, sex, version, position, item_id, answer, "
                                    "status, response_ms, answered_at, set_key, facestim_version, model_key, "
                                    "q_<question> (analyse it with the spec from the study's summary: rows of "
                                    "another set_key are refused)",
                     "content": {"text/csv": {"schema": {"type": "string"}}}}, **_problems(400, 401, 404)},
            security=ADMIN)},
        "/v1/studies/{study_id}/analysis": {"get": _op(
            "study_analysis", "The source study's analysis of the answers so far",
            {"200": {"description": "The analysis, a table or a chart", "content": {
                "application/json": {"schema": _ref("Analysis")}, "text/csv": {"schema": {"type": "string"}},
                "image/svg+xml": {"schema": {"type": "string"}}}}, **_problems(400, 401, 404)},
            security=ADMIN, parameters=_analysis_parameters())},
        "/v1/studies/{study_id}/sessions": {"post": _op(
            "start_session", "Start a participant's session (after consent)",
            {"201": _json("The participant's token and first step", "StartedSession"),
             **_problems(400, 404, 409, 413, 415, 422, 429)},
            description="Assigns the next version (round-robin or balanced random). Limited per study to "
                        "sessions_per_minute and max_participants.", body="Consent")},
        "/v1/studies/{study_id}/session": {"get": _op(
            "session_state", "The participant's next step (resumes a session)",
            {"200": state, **_problems(400, 401, 404, 409)}, security=PARTICIPANT)},
        "/v1/studies/{study_id}/session/demographics": {"post": _op(
            "give_demographics", "Answer the demographic questions (once; the same answers again are accepted)",
            {"200": state, **_problems(400, 401, 404, 409, 413, 415, 422)}, security=PARTICIPANT,
            body="DemographicAnswers")},
        "/v1/studies/{study_id}/session/answers": {"post": _op(
            "answer_item", "Answer the face being shown",
            {"200": state, **_problems(400, 401, 404, 409, 413, 415, 422)}, security=PARTICIPANT, body="ItemAnswer",
            description="Committed before the reply. Only the position being shown can be answered; the same "
                        "answer to an answered position again is accepted (a retry), another is a 409.")},
        "/studies/new": _page("create_study_page", "The page that creates a study", "Served by the service; no CDN.",
                              study=False),
        "/studies/{study_id}": _page("participant_page", "The participant's page",
                                     "Consent, demographics, one face at a time, thanks. Faces are shown through "
                                     "opaque stimulus URLs only."),
        "/studies/{study_id}/admin": _page("admin_page", "The researcher's page (admin token in the URL fragment)",
                                           "Responses so far, Tables 4.1 and 4.2 with the charts, downloads."),
        "/studies/assets/{name}": {"get": {
            "operationId": "study_asset", "summary": "A script or style sheet of the study pages", "tags": [TAG],
            "parameters": [{"name": "name", "in": "path", "required": True, "description": "the file",
                            "schema": {"type": "string", "enum": list(ASSETS)}}],
            "responses": {"200": {"description": "The file", "content": {
                "text/css": {"schema": {"type": "string"}}, "text/javascript": {"schema": {"type": "string"}}}},
                **_problems(404)}}},
    }


def _model_schemas() -> dict[str, Any]:
    out: dict[str, Any] = {}
    for model in (StudySettings, Consent, DemographicAnswers, ItemAnswer, OpenState):
        schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
        out |= schema.pop("$defs", {})
        out[model.__name__] = schema
    return out


def _response_schemas() -> dict[str, Any]:
    item = {"type": ["object", "null"], "required": ["position", "stimulus", "practice", "time_limit_ms"],
            "properties": {"position": _INT, "stimulus": {"type": "string", "description": "an opaque stimulus URL"},
                           "practice": _BOOL, "time_limit_ms": _NULL_INT}}
    state = _obj({"stage": {"enum": ["demographics", "items", "done", "expired"]},
                  "progress": _obj({"answered": _INT, "total": _INT}), "item": item, "next_stimulus": _NULL_STR,
                  "expires_at": _NULL_INT, "completion_code": _NULL_STR})
    public = _obj({"id": _STR, "title": _STR, "consent": _STR, "open": _BOOL, "demographics": {"type": "object"},
                   "choices": {"type": "array", "items": _STR}, "dont_know": _BOOL, "items": _INT,
                   "item_seconds": _NULL_INT, "session_minutes": _NULL_INT})
    counts = _obj({"started": _INT, "completed": _INT, "in_progress": _INT, "answers": _INT})
    return {
        "ParticipantState": state,
        "PublicStudy": public,
        "StartedSession": _obj({"token": {"type": "string", "description": "the participant's bearer token"},
                                "state": _ref("ParticipantState")}),
        "CreatedStudy": _obj({"id": _STR, "admin_token": _STR, "participant_url": _STR, "admin_url": _STR,
                              "study": _ref("PublicStudy")}),
        "StudySummary": _obj({"id": _STR, "open": _BOOL, "created_at": _INT, "set_key": _STR,
                              "model": _obj({
                                  "study": {"type": ["object", "null"], "description": "what drew the study's faces "
                                            "when it was created (GET /version's package, model_key, model and "
                                            "libraries); null for a study created before studies kept it"},
                                  "service": {"type": "object", "description": "the same of this service now"},
                                  "same": {"type": ["boolean", "null"], "description": "whether the model keys "
                                           "agree; when false, participants are refused (409 model-changed)"}}),
                              "participant_url": _STR, "settings": {"type": "object"}, "sessions": counts,
                              "by_version": {"type": "array", "items": _obj({"version": _INT, "started": _INT,
                                                                             "completed": _INT})}}),
    }


def components(base: dict[str, Any]) -> dict[str, Any]:
    """The service's components with the studies' schemas, problem responses and token schemes added."""
    out = copy.deepcopy(base)
    problem = {PROBLEM: {"schema": _ref("Problem")}}
    out["responses"] |= {f"Problem{s}": {"description": d, "content": problem} for s, d in NEW_PROBLEMS.items()}
    out["schemas"] |= {**_model_schemas(), **_response_schemas()}
    out["securitySchemes"] = {
        "adminToken": {"type": "http", "scheme": "bearer", "description": "a study's admin token"},
        "participantToken": {"type": "http", "scheme": "bearer", "description": "a participant's session token"}}
    return out
