"""JSON schemas of the service's response documents, for the OpenAPI document.

They require what clients rely on and allow more, so that adding a field to a document is
not a breaking change.
"""

from __future__ import annotations

from typing import Any


def _obj(required: dict[str, Any], **extra: Any) -> dict[str, Any]:
    return {"type": "object", "required": list(required), "properties": required, **extra}


_STR = {"type": "string"}
_INT = {"type": "integer"}
_NUM = {"type": "number"}
_BOOL = {"type": "boolean"}
_OBJ = {"type": "object"}
_NULLABLE_STR = {"type": ["string", "null"]}


def _array(items: dict[str, Any]) -> dict[str, Any]:
    return {"type": "array", "items": items}


def _with_optional(schema: dict[str, Any], **optional: Any) -> dict[str, Any]:
    """The schema with properties a document may leave out."""
    return {**schema, "properties": {**schema["properties"], **optional}}


_ISSUE = _obj({"parameter": _NULLABLE_STR, "detail": _STR, "value": _NULLABLE_STR, "allowed": _NULLABLE_STR,
               "code": _STR})
_POINT = {"type": "array", "items": _NUM, "minItems": 2, "maxItems": 2}
_IMAGE_LINK = _obj({"url": _STR, "key": _STR})

RESPONSE_SCHEMAS: dict[str, Any] = {
    "Problem": _obj({
        "type": {"type": "string", "description": "URI naming the kind of problem (RFC 9457)"},
        "title": _STR, "status": _INT, "detail": _STR, "instance": _STR,
        "parameter": {**_NULLABLE_STR, "description": "the first parameter at fault"},
        "value": _NULLABLE_STR, "allowed": _NULLABLE_STR,
        "errors": _array(_ISSUE),
    }),
    "FaceManifest": _obj({
        "format": {"const": "facestim.face/1"}, "key": _STR, "params": _OBJ,
        "images": _obj({"svg": _IMAGE_LINK, "png": _IMAGE_LINK}),
        "versions": _obj({"model": _OBJ, "libraries": _OBJ}),
        "ruleset": _obj({"id": _STR, "version": _STR, "label": _STR}),
        "face_type": _STR, "variants": _OBJ,
        "action_units": _array(_obj({"au": _INT, "name": _STR, "intensity_percent": _NUM})),
        "applied_units": _array(_STR),
        "identity": _obj({"seed": _INT, "population": _obj({"id": _STR, "label": _STR}), "profile": _STR,
                          "sex": _STR}),
        "measurements_mm": _OBJ,
        "landmarks": _obj({"neutral": {"type": "object", "additionalProperties": _POINT},
                           "expressed": {"type": "object", "additionalProperties": _POINT}}),
        "curves": _array(_obj({"name": _STR, "kind": _STR, "closed": _BOOL, "width_mm": _NUM,
                               "stroke_width_mm": _NUM, "bezier": _array(_array(_POINT))})),
        "pupils": _array(_obj({"name": _STR, "center": _POINT, "radius_mm": _NUM})),
        "parse_graph": _OBJ,
        "view_box": _obj({"x": _NUM, "y": _NUM, "width": _NUM, "height": _NUM}),
        "image": _obj({"size_px": _INT, "stroke": _STR, "background": _STR}),
    }),
    "Transition": _obj({
        "format": {"const": "facestim.transition/1"}, "key": _STR, "params": _OBJ, "versions": _OBJ,
        "frames": _array(_obj({"index": _INT, "time": _NUM, "emotion": _STR, "intensity": _NUM,
                               "phase": {"enum": ["from", "to"]}, "params": _OBJ, "url": _STR, "key": _STR})),
    }),
    "Animation": _with_optional(_obj({
        "format": {"const": "facestim.animation/1"}, "key": _STR, "params": _OBJ, "versions": _OBJ,
        "duration": _NUM, "fps": _INT, "loop": _BOOL, "raster_frames": _INT,
        "frames": _array(_obj({
            "index": _INT, "time": _NUM,
            "phase": {"enum": ["onset", "apex", "offset", "from", "neutral", "to", "series"]},
            "shown_ms": _INT, "emotion": _NULLABLE_STR, "intensity": _NUM, "action_units": _OBJ, "params": _OBJ,
            "url": _STR, "key": _STR})),
    }), series=_OBJ),
    "SpriteAtlas": _obj({
        "frames": {"type": "object", "additionalProperties": _obj({
            "frame": _obj({"x": _INT, "y": _INT, "w": _INT, "h": _INT}), "duration": _INT})},
        "animations": {"type": "object", "additionalProperties": _array(_STR)},
        "meta": _obj({"image": _STR, "size": _obj({"w": _INT, "h": _INT})}),
    }),
    "Emotions": _obj({"emotions": _array(_obj({
        "id": _STR, "label": _STR, "synonyms": _array(_STR),
        "variants": _array(_obj({"id": _STR, "aus": _STR, "vector_percent": _OBJ, "source": _STR})),
        "prototype": _OBJ}))}),
    "ActionUnits": _obj({"action_units": _array(_obj({
        "number": _INT, "name": _STR, "description": _STR, "source": _STR, "rules": _OBJ}))}),
    "Rulesets": _obj({"default": _STR, "rulesets": _array(_obj({
        "id": _STR, "version": _STR, "label": _STR, "default": _BOOL, "prototypes": _OBJ}))}),
    "Populations": _obj({"default": _STR, "populations": _array(_obj({
        "id": _STR, "label": _STR, "source": _STR, "caution": _STR, "profiles": _array(_obj({
            "id": _STR, "sex": _STR, "provenance": _OBJ}))})),
        "curves": _array(_obj({"id": _STR, "label": _STR, "ages": _OBJ, "member": _STR})),
        "profiles": _array(_obj({"id": _STR, "label": _STR, "sex": _STR, "age": _STR, "provenance": _OBJ,
                                 "sources": _array(_STR), "norms": _array(_OBJ)}))}),
    "Grammar": _obj({"name": _STR, "root": _STR, "nodes": _OBJ, "relations": _array(_OBJ)}),
    "Health": _obj({"status": {"const": "ok"}}),
    "Ready": _obj({"status": {"const": "ready"}}),
    "Analysis": _obj({"set_key": _STR, "counts": _OBJ, "confusion": _OBJ, "recognition": _array(_OBJ),
                      "by_sex": _array(_OBJ), "by_age": _array(_OBJ), "consistency": _OBJ,
                      "rejected_by_reason": _OBJ, "rejected_rows": _array(_OBJ)}),
}
# A study's analysis also names what drew its faces (null for a study created before studies kept it).
RESPONSE_SCHEMAS["Analysis"]["properties"]["drawn_by"] = {
    "type": ["object", "null"], "description": "studies only: the model the study's faces are drawn with "
    "(GET /version's package, model_key, model and libraries)"}
