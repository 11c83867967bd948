"""A form set as files for survey and experiment software.

* `to_json`: the whole set, every item with its parameters, URL and key.
* `to_jspsych`: jsPsych timeline variables. The unit is one version (one participant's
  trial list) as one document; without a version, one document holding every version's. A
  version document is meant for::

      timeline.push({type: jsPsychPreload, images: doc.preload});
      timeline.push({timeline: [{type: jsPsychImageButtonResponse,
                                 stimulus: jsPsych.timelineVariable('stimulus'),
                                 choices: doc.choices}],
                     timeline_variables: doc.timeline_variables});

  without `randomize_order`: the rows are already in the version's constrained order.
  `correct_index` is the index in `choices` that the button plugins report as `response`.
* `psychopy_csv` / `gorilla_csv` (from `app.forms.tables`): one spreadsheet per version.
* `stream_zip`: all of these with the images, as a deterministic streamed ZIP.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Literal

from app.forms.design import FormItem, FormSet
from app.forms.tables import gorilla_csv, image_path, psychopy_csv
from app.forms.vocabulary import choice_index
from app.forms.zipstream import stream_members

__all__ = ["Render", "gorilla_csv", "image_path", "psychopy_csv", "stream_zip", "to_json", "to_jspsych"]

Render = Callable[[dict, str], bytes]
JSPSYCH_FORMAT = "facestim.jspsych/1"
BUNDLE_FORMAT = "facestim.form-bundle/1"


def _json_text(value: Any) -> str:
    return json.dumps(value, indent=2, ensure_ascii=False) + "\n"


def to_json(form_set: FormSet) -> str:
    return _json_text(form_set.model_dump(mode="json"))


def _stimulus(item: FormItem, stimulus: str, fmt: str) -> str:
    return item.url if stimulus == "url" else image_path(item, fmt)


def _jspsych_version(form_set: FormSet, version: int, stimulus: str, fmt: str) -> dict[str, Any]:
    rows = [{
        "stimulus": _stimulus(item, stimulus, fmt),
        "correct_response": item.correct_answer,
        "correct_index": choice_index(item.correct_answer),
        "emotion": item.emotion,
        "intensity": item.intensity,
        "item_id": item.item_id,
        "version": item.version,
        "position": item.position,
        "repeat_of": item.repeat_of,
        "practice": item.practice,
        "image_key": item.key,
    } for item in form_set.version(version).items]
    preload = list(dict.fromkeys(row["stimulus"] for row in rows))
    return {"format": JSPSYCH_FORMAT, "set_key": form_set.key, "version": version,
            "choices": list(form_set.choices), "preload": preload, "timeline_variables": rows}


def to_jspsych(form_set: FormSet, version: int | None = None, *,
               stimulus: Literal["url", "file"] = "url", image_format: str | None = None) -> dict[str, Any]:
    """jsPsych document for one version, or {"versions": [...]} for all of them.

    `stimulus="file"` gives bundle paths (images/<format>/<key>.<format>) instead of URLs.
    """
    fmt = image_format or form_set.spec.image_format
    if version is not None:
        return _jspsych_version(form_set, version, stimulus, fmt)
    versions = [_jspsych_version(form_set, v.version, stimulus, fmt) for v in form_set.versions]
    preload = list(dict.fromkeys(src for doc in versions for src in doc["preload"]))
    return {"format": JSPSYCH_FORMAT, "set_key": form_set.key, "choices": list(form_set.choices),
            "preload": preload, "versions": versions}


def _distinct_images(form_set: FormSet) -> dict[str, FormItem]:
    """The first item using each image, in order of first use."""
    first: dict[str, FormItem] = {}
    for item in form_set.items():
        first.setdefault(item.key, item)
    return first


def bundle_members(form_set: FormSet, render: Render, formats: Sequence[str],
                    files: list[dict[str, Any]]) -> Iterator[tuple[str, bytes]]:
    def member(path: str, data: bytes, kind: str) -> tuple[str, bytes]:
        files.append({"path": path, "kind": kind, "bytes": len(data),
                      "sha256": hashlib.sha256(data).hexdigest()})
        return path, data

    images = _distinct_images(form_set)
    for fmt in formats:
        for item in images.values():
            data = render({**item.params, "format": fmt}, fmt)
            if not isinstance(data, (bytes, bytearray)):
                raise TypeError(f"render returned {type(data).__name__} for {item.key}; expected bytes")
            yield member(image_path(item, fmt), bytes(data), "image")
    primary = formats[0]
    yield member("formset.json", to_json(form_set).encode("utf-8"), "formset")
    for v in form_set.versions:
        name = f"version_{v.version:02d}"
        doc = to_jspsych(form_set, v.version, stimulus="file", image_format=primary)
        yield member(f"jspsych/{name}.json", _json_text(doc).encode("utf-8"), "jspsych")
        yield member(f"psychopy/{name}.csv", psychopy_csv(form_set, v.version, primary).encode("utf-8"),
                     "psychopy")
        yield member(f"gorilla/{name}.csv", gorilla_csv(form_set, v.version, primary).encode("utf-8"),
                     "gorilla")
    yield "manifest.json", _json_text(_manifest(form_set, formats, images, files)).encode("utf-8")


def _manifest(form_set: FormSet, formats: Sequence[str], images: dict[str, FormItem],
              files: list[dict[str, Any]]) -> dict[str, Any]:
    used_by: dict[str, list[str]] = {}
    for item in form_set.items():
        used_by.setdefault(item.key, []).append(item.item_id)
    return {
        "format": BUNDLE_FORMAT,
        "set_key": form_set.key,
        "spec": form_set.spec.model_dump(mode="json"),
        "choices": list(form_set.choices),
        "versions": len(form_set.versions),
        "image_formats": list(formats),
        "images": [{"key": key, "params": item.params,
                    "paths": {fmt: image_path(item, fmt) for fmt in formats},
                    "used_by": used_by[key]} for key, item in images.items()],
        "files": files,
    }


def stream_zip(form_set: FormSet, render: Render, formats: Sequence[str] = ("png",), *,
               compresslevel: int = 6) -> Iterator[bytes]:
    """The set as a ZIP, yielded in chunks as each file is added.

    Layout: images/<format>/<key>.<format> (each distinct image rendered once per format by
    `render(params, format)`, however many items show it; named by the key of the set's own
    image, the folder telling the format), formset.json, jspsych/, psychopy/ and gorilla/
    with one file per version (their image paths point into the first of `formats`), and
    manifest.json last, listing every other file with its size and SHA-256.
    """
    if not formats:
        raise ValueError("formats is empty; allowed: one or more of 'png', 'svg'")
    for fmt in formats:
        if fmt not in ("png", "svg"):
            raise ValueError(f"formats has {fmt!r}; allowed: 'png', 'svg'")
    if len(set(formats)) != len(formats):
        raise ValueError(f"formats={list(formats)!r} lists a format twice")
    files: list[dict[str, Any]] = []
    yield from stream_members(bundle_members(form_set, render, formats, files), compresslevel)
