"""The OpenAPI 3.1 document of the service, built from the same parameter tables that read requests.

Each parameter's schema (bounds, defaults, allowed values) and length bound come from its
`Param` in `app.api.face_params` and `app.api.form_params`, which take them from the domain's
constructors, so the schema cannot promise what the service refuses. openapi.yaml at the
repository root is `yaml_text()` written to a file (`python -m app openapi`); a test fails
when the two differ or when a route is missing from the document.
"""

from __future__ import annotations

from functools import cache
from typing import Any

from app import __version__
from app.api.animation_params import get_params, post_params
from app.api.face_params import face_params, transition_params
from app.api.form_params import ANALYSIS_QUERY, FORM_QUERY, AnalysisRequest
from app.api.operations import VERSION_SCHEMA, operation_paths
from app.api.query import Param
from app.api.response_schemas import RESPONSE_SCHEMAS
from app.api.responses import MEDIA_TYPES
from app.api.yamlout import dump
from app.forms import FormSpec
from app.motion.limits import MAX_SERIES_ROWS
from app.motion.request import FORMATS as ANIMATION_FORMATS
from app.motion.request import MEDIA_TYPES as ANIMATION_MEDIA_TYPES
from app.request import FORMATS
from app.studies import openapi as studies
from app.web.game_schema import game_paths, game_schemas

PROBLEM = "application/problem+json"
DESCRIPTION = (
    "Line-drawing faces of neutral, happiness, sadness, anger, disgust, fear and surprise at any intensity, "
    "from facial anthropometry, FACS action units and an AND-OR graph grammar. Every image is named by a key "
    "(its strong ETag): the same parameters give the same bytes in every process. Unknown or repeated query "
    "parameters are refused, and every error is an RFC 9457 problem document. Every response carries an "
    "X-Request-ID: the caller's own (1-128 letters, digits and -._:) or a new random one."
)


def _schema(param: Param) -> dict[str, Any]:
    schema = dict(param.schema)
    if schema.get("type") == "string" and "enum" not in schema:
        schema = {"type": "string", "minLength": 1, "maxLength": param.max_length,
                  **{k: v for k, v in schema.items() if k != "type"}}
    return schema


def _parameter(name: str, description: str, schema: dict[str, Any], required: bool = False) -> dict[str, Any]:
    return {"name": name, "in": "query", "required": required, "description": description, "schema": schema}


def _components_parameters() -> dict[str, Any]:
    out = {}
    for table in (face_params(), transition_params()):
        for name, p in table.items():
            ref = f"transition_{name}" if name == "format" and table is transition_params() else name
            out[ref] = _parameter(name, p.allowed, _schema(p), required=name in ("from", "to"))
    return out


def _ref(name: str) -> dict[str, str]:
    return {"$ref": f"#/components/parameters/{name}"}


def _problem_responses(*statuses: int) -> dict[str, Any]:
    return {str(s): {"$ref": f"#/components/responses/Problem{s}"} for s in statuses}


def _image_content(fmt: str) -> dict[str, Any]:
    if fmt == "json":
        return {"schema": {"$ref": "#/components/schemas/FaceManifest"}}
    return {"schema": {"type": "string", "format": "binary"} if fmt == "png" else {"type": "string"}}


def _cached_headers() -> dict[str, Any]:
    return {"ETag": {"$ref": "#/components/headers/ETag"}, "Cache-Control": {"$ref": "#/components/headers/CacheControl"}}


def _face_operation(path_format: str | None, versioned: bool) -> dict[str, Any]:
    formats = [path_format] if path_format else list(FORMATS)
    summary = "A face" + (f" as {path_format.upper()}" if path_format else "")
    note = ("Cached for a year (immutable)." if versioned
            else "Un-versioned alias of /v1/faces with a shorter cache lifetime.")
    suffix_note = f" The path fixes format={path_format}; a format parameter must agree." if path_format else ""
    return {"get": {
        "operationId": f"{'v1_' if versioned else ''}faces{'_' + path_format if path_format else ''}",
        "summary": summary, "tags": ["faces"],
        "description": f"{note} format=json is the manifest: parameters, versions, action units, landmarks, "
                       f"Bezier curves and the parse graph.{suffix_note}",
        "parameters": [_ref(n) for n in face_params()],
        "responses": {
            "200": {"description": "The face", "headers": _cached_headers(),
                    "content": {MEDIA_TYPES[f]: _image_content(f) for f in formats}},
            "304": {"description": "Not modified (If-None-Match matched the ETag)", "headers": _cached_headers()},
            **_problem_responses(400, 414),
        },
    }}


def _json_get(op_id: str, summary: str, schema: str, tag: str, parameters: list | None = None,
              cached: bool = True) -> dict[str, Any]:
    responses: dict[str, Any] = {"200": {"description": summary, "content": {"application/json": {
        "schema": {"$ref": f"#/components/schemas/{schema}"}}}}}
    if cached:
        responses["200"]["headers"] = _cached_headers()
        responses["304"] = {"description": "Not modified", "headers": _cached_headers()}
    responses |= _problem_responses(400, 414)
    return {"get": {"operationId": op_id, "summary": summary, "tags": [tag], "parameters": parameters or [],
                    "responses": responses}}


def _query_params(table: dict[str, Param]) -> list[dict[str, Any]]:
    return [_parameter(name, p.allowed, {"maxLength": p.max_length, **p.schema} if p.schema.get("type") == "string"
                       else dict(p.schema)) for name, p in table.items()]


def _stimulus_operation() -> dict[str, Any]:
    return {"get": {
        "operationId": "stimulus", "summary": "A face by its opaque token", "tags": ["faces"],
        "description": "The face of the readable /v1/faces URL the token was sealed from, under a URL, an "
                       "ETag and a length that reveal nothing of the face's parameters (for recognition tests): "
                       "padded to one length per format and drawing style, pixels and markup unchanged "
                       "(docs/stimuli.md). Tokens come from the exports of POST /v1/forms, the game and the "
                       "studies; a token opens only in the format it was sealed for, and a tampered, foreign "
                       "or swapped token is a 404.",
        "parameters": [{"name": "name", "in": "path", "required": True,
                        "description": "<token>.png or <token>.svg",
                        "schema": {"type": "string", "pattern": "^[A-Za-z0-9_-]+[.](png|svg)$"}}],
        "responses": {
            "200": {"description": "The face", "headers": _cached_headers(),
                    "content": {MEDIA_TYPES["png"]: _image_content("png"), MEDIA_TYPES["svg"]: _image_content("svg")}},
            "304": {"description": "Not modified (If-None-Match matched the ETag)", "headers": _cached_headers()},
            **_problem_responses(400, 404),
        },
    }}


def _forms_operation() -> dict[str, Any]:
    return {"post": {
        "operationId": "forms", "summary": "A set of randomized forms, exported", "tags": ["forms"],
        "description": "The body is a FormSpec (every field optional: {} is the source study's design). "
                       "Item image URLs are /v1/faces URLs answered with the item's key as ETag. "
                       "psychopy and gorilla are one file per version (give version); zip streams everything "
                       "with the images.",
        "parameters": _query_params(FORM_QUERY),
        "requestBody": {"required": True, "content": {"application/json": {
            "schema": {"$ref": "#/components/schemas/FormSpec"}}}},
        "responses": {
            "200": {"description": "The export", "content": {
                "application/json": {"schema": {"type": "object"}},
                "text/csv": {"schema": {"type": "string"}},
                "application/zip": {"schema": {"type": "string", "format": "binary"}}}},
            **_problem_responses(400, 413, 414, 415, 422),
        },
    }}


def _analysis_operation() -> dict[str, Any]:
    return {"post": {
        "operationId": "analysis", "summary": "The source study's analysis of answers to a form set",
        "tags": ["forms"],
        "description": "Confusion matrix, recognition by emotion and intensity, by sex and by age group, and "
                       "the consistency of repeated items. Rows that cannot be used are counted in "
                       "rejected_by_reason and the first 100 listed in rejected_rows, not treated as errors.",
        "parameters": _query_params(ANALYSIS_QUERY),
        "requestBody": {"required": True, "content": {"application/json": {
            "schema": {"$ref": "#/components/schemas/AnalysisRequest"}}}},
        "responses": {
            "200": {"description": "The analysis", "content": {
                "application/json": {"schema": {"$ref": "#/components/schemas/Analysis"}},
                "text/csv": {"schema": {"type": "string"}},
                "image/svg+xml": {"schema": {"type": "string"}}}},
            **_problem_responses(400, 413, 414, 415, 422),
        },
    }}


def _animation_parameters(table: dict[str, Param]) -> list[dict[str, Any]]:
    """The face's parameters by reference, the others in place (from and to too: a transition
    requires them, an animation does not)."""
    shared = set(face_params()) - {"format"}
    return [_ref(name) if name in shared else _parameter(name, p.allowed, _schema(p)) for name, p in table.items()]


def _animation_content() -> dict[str, Any]:
    json_documents = {"anyOf": [{"$ref": "#/components/schemas/Animation"},
                                {"$ref": "#/components/schemas/SpriteAtlas"}]}
    out: dict[str, Any] = {}
    for fmt in ANIMATION_FORMATS:
        media = ANIMATION_MEDIA_TYPES[fmt]
        if media == "application/json":
            out[media] = {"schema": json_documents}
        elif media not in out:
            out[media] = {"schema": {"type": "string"} if fmt == "svg" else {"type": "string", "format": "binary"}}
    return out


ANIMATION_FORMAT_NOTE = (
    "format: svg (animated SVG, SMIL), apng, webp, gif, sheet (a sprite-sheet PNG), atlas (its TexturePacker "
    "JSON-hash atlas) or json (the frame list: time, phase, action units and face URL of every frame).")
_LONG_FORM = {"type": "array", "maxItems": MAX_SERIES_ROWS, "items": {
    "type": "object", "additionalProperties": False, "required": ["time", "au", "intensity"],
    "properties": {"time": {"type": "number"}, "au": {"type": ["integer", "string"]},
                   "intensity": {"type": "number", "minimum": 0, "maximum": 1}}}}


def _animation_operations() -> dict[str, Any]:
    not_modified = {"description": "Not modified (If-None-Match matched the ETag)", "headers": _cached_headers()}
    return {
        "get": {
            "operationId": "animations", "summary": "An expression's onset, apex and offset, or a transition",
            "tags": ["faces"],
            "description": "An expression (emotion, blend or aus) rises, holds at its apex and falls back; with "
                           "from and to, a transition goes from one emotion through neutral to the other and holds "
                           "it. Every frame is the face at its /v1/faces URL. " + ANIMATION_FORMAT_NOTE
                           + " Cached for a year (immutable).",
            "parameters": _animation_parameters(get_params()),
            "responses": {"200": {"description": "The animation", "headers": _cached_headers(),
                                  "content": _animation_content()},
                          "304": not_modified, **_problem_responses(400, 414, 422)},
        },
        "post": {
            "operationId": "animations_from_series", "summary": "A face driven by an action-unit time series",
            "tags": ["faces"],
            "description": "The body is OpenFace 2 output (CSV), py-feat Fex output (CSV; give source_fps), or the "
                           "long form: a CSV of time,au,intensity or a JSON array of {time, au, intensity} "
                           "(seconds, unit, 0-1). It is resampled at fps; units the model does not draw are listed "
                           "in the Facestim-Ignored-Units header and in the frame list. " + ANIMATION_FORMAT_NOTE,
            "parameters": _animation_parameters(post_params()),
            "requestBody": {"required": True, "content": {"text/csv": {"schema": {"type": "string"}},
                                                          "application/json": {"schema": _LONG_FORM}}},
            "responses": {"200": {"description": "The animation", "headers": {
                              **_cached_headers(), "Facestim-Ignored-Units": {
                                  "description": "Units in the series the model does not draw (binary formats)",
                                  "schema": {"type": "string"}}}, "content": _animation_content()},
                          **_problem_responses(400, 412, 413, 414, 415, 422)},
        },
    }


def _schema_document() -> dict[str, Any]:
    return {"get": {
        "operationId": "openapi_json", "summary": "This document (JSON)", "tags": ["meta"],
        "responses": {"200": {"description": "OpenAPI document", "content": {"application/json": {
            "schema": {"type": "object"}}}}},
    }}


def _components() -> dict[str, Any]:
    problem_ref = {"schema": {"$ref": "#/components/schemas/Problem"}}
    descriptions = {400: "The request's parameters are invalid; the problem names each one",
                    415: "The body's Content-Type is not one the operation takes",
                    404: "No such resource (for a stimulus: the token is not valid)",
                    405: "Method not allowed", 413: "The body is larger than the limit",
                    412: "If-None-Match matched the ETag of the answer (a POST is not answered 304)",
                    414: "The query string is longer than the limit",
                    422: "The body is well-formed but not a valid request (or an animation over the limits)"}
    spec_schema = FormSpec.model_json_schema(ref_template="#/components/schemas/{model}")
    analysis_schema = AnalysisRequest.model_json_schema(ref_template="#/components/schemas/{model}")
    defs = {**spec_schema.pop("$defs", {}), **analysis_schema.pop("$defs", {})}
    return {
        "parameters": _components_parameters(),
        "headers": {
            "ETag": {"description": "Strong ETag: the body's key", "schema": {"type": "string"}},
            "CacheControl": {"description": "Cache lifetime", "schema": {"type": "string"}},
        },
        "responses": {f"Problem{s}": {"description": d, "content": {PROBLEM: problem_ref}}
                      for s, d in descriptions.items()},
        "schemas": {**RESPONSE_SCHEMAS, **defs, "FormSpec": spec_schema, "AnalysisRequest": analysis_schema,
                    **game_schemas(), "Version": VERSION_SCHEMA},
    }


@cache
def document() -> dict[str, Any]:
    paths: dict[str, Any] = {}
    for versioned in (True, False):
        for fmt in (None, *FORMATS):
            path = f"{'/v1' if versioned else ''}/faces{'.' + fmt if fmt else ''}"
            paths[path] = _face_operation(fmt, versioned)
    transition = [f"transition_{n}" if n == "format" else n for n in transition_params()]
    paths["/v1/transitions"] = _json_get("transitions", "The frames of a transition through neutral",
                                         "Transition", "faces", [_ref(n) for n in transition])
    paths["/v1/animations"] = _animation_operations()
    for name, schema, summary in (
            ("emotions", "Emotions", "Emotions, synonyms, EMFACS variants and prototypes per rule set"),
            ("action-units", "ActionUnits", "Action units with their FACS descriptions and rules"),
            ("rulesets", "Rulesets", "The rule sets"),
            ("populations", "Populations", "Populations, their profiles and norms with sources"),
            ("grammar", "Grammar", "The face grammar as an AND-OR graph")):
        paths[f"/v1/{name}"] = _json_get(name.replace("-", "_"), summary, schema, "model")
    paths["/v1/stimuli/{name}"] = _stimulus_operation()
    paths["/v1/forms"] = _forms_operation()
    paths["/v1/analysis"] = _analysis_operation()
    paths |= studies.paths()
    paths.update(game_paths())
    paths["/healthz"] = _json_get("healthz", "Liveness: the process answers", "Health", "meta", cached=False)
    paths["/readyz"] = _json_get("readyz", "Readiness: every data file loaded and a face drawn (503 problem if not)",
                                 "Ready", "meta", cached=False)
    paths["/readyz"]["get"]["responses"]["503"] = {"description": "The model cannot draw",
                                                   "content": {PROBLEM: {"schema": {"$ref": "#/components/schemas/Problem"}}}}
    paths.update(operation_paths())
    paths["/openapi.json"] = _schema_document()
    paths["/openapi.yaml"] = {"get": {"operationId": "openapi_yaml", "summary": "This document (YAML)",
                                      "tags": ["meta"], "responses": {"200": {"description": "OpenAPI document",
                                      "content": {"application/yaml": {"schema": {"type": "object"}}}}}}}
    return {
        "openapi": "3.1.0",
        "info": {"title": "facestim", "version": __version__, "description": DESCRIPTION},
        "paths": paths,
        "components": studies.components(_components()),
    }


@cache
def yaml_text() -> str:
    return dump(document())
