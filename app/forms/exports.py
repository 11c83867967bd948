"""A form set as files for survey and experiment software, and the researcher's answer key.

Every export takes an `Addresses` (app.forms.addresses): opaque by default, so that what a
participant's browser or bundle holds (image URLs, file names, timeline rows, spreadsheet
cells) says nothing of the answer; the answer key is a separate document for the researcher.

* `to_json`: the whole design for the researcher: every item with its parameters, its
  answer, its readable URL and key, and how participants see it.
* `to_jspsych`: jsPsych timeline variables. The unit is one version (one participant's
  trial list) as one document; without a version, one document holding every version's. A
  version document is meant for::

      timeline.push({type: jsPsychPreload, images: doc.preload});
      timeline.push({timeline: [{type: jsPsychImageButtonResponse,
                                 stimulus: jsPsych.timelineVariable('stimulus'),
                                 choices: doc.choices,
                                 data: {item_id: jsPsych.timelineVariable('item_id')}}],
                     timeline_variables: doc.timeline_variables});

  without `randomize_order`: the rows are already in the version's constrained order. The
  recorded `response` is the index of the choice; `item_id` joins it to the answer key. A
  readable export adds `correct_response` and `correct_index` (the index the button plugins
  report as `response`), the emotion and the intensity, for feedback in games.
* `answer_key`: item_id, version, position, the answer and every parameter, with the URL and
  file each participant saw; POST /v1/analysis accepts it in place of the spec.
* `psychopy_csv` / `gorilla_csv` (from `app.forms.tables`): one spreadsheet per version.
* `stream_zip`: all of these with the images, as a deterministic streamed ZIP.
"""

from __future__ import annotations

import hashlib
import json
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from itertools import islice
from typing import Any, Literal

from app.forms.addresses import Addresses
from app.forms.design import FormItem, FormSet
from app.forms.jspsych_page import jspsych_index_html, runtime_files
from app.forms.tables import answer_key_csv, answer_key_rows, gorilla_csv, psychopy_csv
from app.forms.vocabulary import choice_index
from app.forms.zipstream import stream_members
from app.versions import model_document

__all__ = ["Render", "answer_key", "gorilla_csv", "psychopy_csv", "stream_zip", "to_json", "to_jspsych"]

Render = Callable[[dict, str], bytes]
JSPSYCH_FORMAT = "facestim.jspsych/2"  # 2: opaque stimuli, no answer columns unless readable
ANSWER_KEY_FORMAT = "facestim.answer-key/1"
BUNDLE_FORMAT = "facestim.form-bundle/2"  # 2: experiment/ for participants, researcher/ for the answers
EXPERIMENT, RESEARCHER = "experiment/", "researcher/"


def _json_text(value: Any) -> str:
    return json.dumps(value, indent=2, ensure_ascii=False) + "\n"


def to_json(form_set: FormSet, addresses: Addresses) -> str:
    doc = form_set.model_dump(mode="json")
    fmt = form_set.spec.image_format
    for version, items in zip(doc["versions"], (v.items for v in form_set.versions), strict=True):
        for row, item in zip(version["items"], items, strict=True):
            row["stimulus_url"], row["stimulus_file"] = addresses.url(item, fmt), addresses.file(item, fmt)
    return _json_text(doc)


def _row(item: FormItem, stimulus: str, readable: bool) -> dict[str, Any]:
    row: dict[str, Any] = {"stimulus": stimulus, "item_id": item.item_id, "version": item.version,
                           "position": item.position, "practice": item.practice}
    if readable:
        row |= {"correct_response": item.correct_answer, "correct_index": choice_index(item.correct_answer),
                "emotion": item.emotion, "intensity": item.intensity, "repeat_of": item.repeat_of,
                "image_key": item.key}
    return row


def _jspsych_version(form_set: FormSet, version: int, addresses: Addresses, stimulus: str,
                     fmt: str) -> dict[str, Any]:
    where = addresses.url if stimulus == "url" else addresses.file
    rows = [_row(item, where(item, fmt), addresses.readable) for item in form_set.version(version).items]
    preload = list(dict.fromkeys(row["stimulus"] for row in rows))
    return {"format": JSPSYCH_FORMAT, "set_key": form_set.key, "version": version,
            "choices": list(form_set.choices), "preload": preload, "timeline_variables": rows}


def to_jspsych(form_set: FormSet, addresses: Addresses, version: int | None = None, *,
               stimulus: Literal["url", "file"] = "url", image_format: str | None = None) -> dict[str, Any]:
    """jsPsych document for one version, or {"versions": [...]} for all of them.

    `stimulus="file"` gives bundle paths (images/<format>/<name>.<format>) instead of URLs.
    """
    fmt = image_format or form_set.spec.image_format
    if version is not None:
        return _jspsych_version(form_set, version, addresses, stimulus, fmt)
    versions = [_jspsych_version(form_set, v.version, addresses, stimulus, fmt) for v in form_set.versions]
    preload = list(dict.fromkeys(src for doc in versions for src in doc["preload"]))
    return {"format": JSPSYCH_FORMAT, "set_key": form_set.key, "choices": list(form_set.choices),
            "preload": preload, "versions": versions}


def answer_key(form_set: FormSet, addresses: Addresses, image_format: str | None = None) -> dict[str, Any]:
    """The researcher's answer key: the spec (so the analysis can rebuild the set), the versions that
    drew its faces (the set key names the design, not the drawings) and every item."""
    return {"format": ANSWER_KEY_FORMAT, "set_key": form_set.key, "drawn_by": model_document(),
            "spec": form_set.spec.model_dump(mode="json"),
            "choices": list(form_set.choices), "items": answer_key_rows(form_set, addresses, image_format)}


def _distinct_images(form_set: FormSet) -> dict[str, FormItem]:
    """The first item using each image, in order of first use."""
    first: dict[str, FormItem] = {}
    for item in form_set.items():
        first.setdefault(item.key, item)
    return first


def rendered_in_order(render: Render, jobs: Sequence[tuple[dict, str]], workers: int) -> Iterator[bytes]:
    """Each job's image, in the jobs' order, rendered by `workers` threads a few jobs ahead.

    Rasterizing and PNG-encoding release the GIL for much of their time, so two threads keep
    two cores busy; the look-ahead is bounded, so a large export never holds more than a few
    images it has not yet written. A consumer that stops early (the client left) stops it.
    """
    if workers <= 1:
        yield from (render(params, fmt) for params, fmt in jobs)
        return
    lookahead = 2 * workers
    with ThreadPoolExecutor(workers, thread_name_prefix="export") as pool:
        pending: deque[Future[bytes]] = deque()
        queued = iter(jobs)
        try:
            for params, fmt in islice(queued, lookahead):
                pending.append(pool.submit(render, params, fmt))
            while pending:
                data = pending.popleft().result()
                for params, fmt in islice(queued, 1):
                    pending.append(pool.submit(render, params, fmt))
                yield data
        finally:
            for future in pending:
                future.cancel()


def bundle_members(form_set: FormSet, render: Render, formats: Sequence[str], addresses: Addresses,
                   files: list[dict[str, Any]], workers: int = 1) -> Iterator[tuple[str, bytes]]:
    def member(path: str, data: bytes, kind: str) -> tuple[str, bytes]:
        files.append({"path": path, "kind": kind, "bytes": len(data),
                      "sha256": hashlib.sha256(data).hexdigest()})
        return path, data

    yield member("README.txt", _readme(form_set, addresses).encode("utf-8"), "readme")
    images = _distinct_images(form_set)
    jobs = [(item, fmt) for fmt in formats for item in images.values()]
    done = rendered_in_order(render, [({**item.params, "format": fmt}, fmt) for item, fmt in jobs], workers)
    for (item, fmt), data in zip(jobs, done, strict=True):
        if not isinstance(data, (bytes, bytearray)):
            raise TypeError(f"render returned {type(data).__name__} for {item.key}; expected bytes")
        yield member(EXPERIMENT + addresses.file(item, fmt), bytes(data), "image")
    primary = formats[0]
    for name, data in runtime_files().items():
        yield member(f"{EXPERIMENT}runtime/{name}", data, "runtime")
    for v in form_set.versions:
        name = f"version_{v.version:02d}"
        doc = to_jspsych(form_set, addresses, v.version, stimulus="file", image_format=primary)
        yield member(f"{EXPERIMENT}{name}.html", jspsych_index_html(doc, "runtime/").encode("utf-8"), "page")
        yield member(f"{EXPERIMENT}jspsych/{name}.json", _json_text(doc).encode("utf-8"), "jspsych")
        yield member(f"{EXPERIMENT}psychopy/{name}.csv",
                     psychopy_csv(form_set, v.version, addresses, primary).encode("utf-8"), "psychopy")
        yield member(f"{EXPERIMENT}gorilla/{name}.csv",
                     gorilla_csv(form_set, v.version, addresses, primary).encode("utf-8"), "gorilla")
    key = answer_key(form_set, addresses, primary)
    yield member(f"{RESEARCHER}answer_key.json", _json_text(key).encode("utf-8"), "answer-key")
    yield member(f"{RESEARCHER}answer_key.csv", answer_key_csv(form_set, addresses, primary).encode("utf-8"),
                 "answer-key")
    yield member(f"{RESEARCHER}formset.json", to_json(form_set, addresses).encode("utf-8"), "formset")
    yield (f"{RESEARCHER}manifest.json",
           _json_text(_manifest(form_set, formats, images, addresses, files)).encode("utf-8"))


def _readme(form_set: FormSet, addresses: Addresses) -> str:
    names = "named by the parameters they show" if addresses.readable else \
        "named by opaque tokens that say nothing of the face"
    return f"""Stimulus forms {form_set.key[:12]}: {len(form_set.versions)} version(s) of {len(form_set.versions[0].items)} items.

experiment/   what participants' software needs, and nothing that gives the answers away
  version_NN.html  a ready-to-open jsPsych experiment for one version: open it in a browser
                (no server, no network needed); it shows the answers as CSV at the end, in the
                columns POST /v1/analysis reads
  runtime/      the jsPsych runtime those pages use
  images/       every distinct face once per format, {names}
  jspsych/      one timeline document per version (image paths relative to experiment/)
  psychopy/     one conditions file per version; loop it with loopType 'sequential' (image
                paths are relative to the conditions file)
  gorilla/      one spreadsheet per version; upload experiment/images/<format>/ as the task's stimuli
researcher/   keep this folder away from participants
  answer_key.csv / .json   every item's emotion, intensity, seed and parameters, and the
                           image each participant saw (join answers to it by item_id);
                           POST /v1/analysis accepts answer_key.json in place of the spec
  formset.json             the whole design
  manifest.json            every file with its size and SHA-256, and what drew the images
                           (drawn_by: the package, model key, rule sets, data SHA-256
                           and libraries, as GET /version reports them)

Each version's rows are already in its constrained random order: do not shuffle them again.
"""


def _manifest(form_set: FormSet, formats: Sequence[str], images: dict[str, FormItem], addresses: Addresses,
              files: list[dict[str, Any]]) -> dict[str, Any]:
    used_by: dict[str, list[str]] = {}
    for item in form_set.items():
        used_by.setdefault(item.key, []).append(item.item_id)
    return {
        "format": BUNDLE_FORMAT,
        "set_key": form_set.key,
        # What drew the images (GET /version less the serving libraries): another model version
        # draws other images for the same parameters, under the same set key.
        "drawn_by": model_document(),
        "spec": form_set.spec.model_dump(mode="json"),
        "choices": list(form_set.choices),
        "versions": len(form_set.versions),
        "image_formats": list(formats),
        "stimuli": "readable" if addresses.readable else "opaque",
        "images": [{"key": key, "params": item.params,
                    "paths": {fmt: EXPERIMENT + addresses.file(item, fmt) for fmt in formats},
                    "used_by": used_by[key]} for key, item in images.items()],
        "files": files,
    }


def stream_zip(form_set: FormSet, render: Render, addresses: Addresses, formats: Sequence[str] = ("png",), *,
               compresslevel: int = 6, workers: int = 1) -> Iterator[bytes]:
    """The set as a ZIP, yielded in chunks as each file is added.

    Layout: README.txt; experiment/ is what participants' software needs: a ready-to-open
    jsPsych page per version (version_NN.html, with its runtime in runtime/),
    images/<format>/<name>.<format> (each distinct image rendered once per format by
    `render(params, format)`, however many items show it), jspsych/, psychopy/ and gorilla/
    with one file per version (their image paths point into the first of `formats`). researcher/ holds what participants must not
    see: the answer key (JSON and CSV), the whole design (formset.json) and, last,
    manifest.json, listing every other file with its size and SHA-256.
    """
    if not formats:
        raise ValueError("formats is empty; allowed: one or more of 'png', 'svg'")
    for fmt in formats:
        if fmt not in ("png", "svg"):
            raise ValueError(f"formats has {fmt!r}; allowed: 'png', 'svg'")
    if len(set(formats)) != len(formats):
        raise ValueError(f"formats={list(formats)!r} lists a format twice")
    files: list[dict[str, Any]] = []
    # The participant's images are padded to one length per format (app.padding): deflated, an
    # SVG's padding would vanish and its compressed size name the emotion, as its length did.
    yield from stream_members(bundle_members(form_set, render, formats, addresses, files, workers), compresslevel,
                              plain=(f"{EXPERIMENT}images/",))
