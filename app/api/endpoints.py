"""What each endpoint answers, as a body with its key; the routes add the headers.

Faces are drawn by the one pipeline (`app.pipeline.render`) and kept in a byte-bounded LRU
by key. Opaque stimuli answer the bytes of the face their token was sealed from, under an
ETag keyed with the secret. The model's documents are built once. Form sets name their
images by the keys the image URLs answer with, and the ZIP export renders through the same
cache. Domain errors are not caught here: `app.api.problems` maps them to problems.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cache

from app import pipeline
from app.addresses import OpaqueAddresses, ReadableAddresses
from app.api.cache import Body, ByteLRU, Held
from app.api.face_params import parse_face
from app.api.form_params import AnalysisQuery, AnalysisRequest, FormsQuery
from app.api.problems import Issue, Problem
from app.api.responses import CSV, JSON, MEDIA_TYPES, SVG, ZIP
from app.forms import (
    Addresses,
    FormSet,
    FormSpec,
    analyse,
    answer_key,
    build_form_set,
    confusion_heatmap,
    gorilla_csv,
    group_chart,
    psychopy_csv,
    recognition_chart,
    spec_key,
    stream_zip,
    to_json,
    to_jspsych,
)
from app.manifest import deterministic_json
from app.padding import PADDING_SCHEME, padded
from app.model_docs import DOCUMENTS
from app.motion.schedule import transition_list_time
from app.request import FaceRequest, TransitionRequest
from app.stimuli import STIMULUS_KINDS, InvalidToken, Tokens
from app.versions import content_key, versions

TRANSITION_FORMAT = "facestim.transition/1"
STIMULUS_FORMATS = tuple(STIMULUS_KINDS)  # png, svg
MAX_SHOWN_SUFFIX = 8  # a longer "suffix" is more likely part of a token than a format
FORM_ITEM_BYTES = 2048  # what one item of a cached form set holds in memory (measured: 1.7-1.8 kB)
RETRY_AFTER_S = 5


@dataclass(frozen=True)
class Stream:
    """A body too large to hold: its chunks, media type and download name."""

    chunks: Iterator[bytes]
    media_type: str
    filename: str


def _json_body(doc: object, key: str | None = None) -> Body:
    content = deterministic_json(doc)
    return Body(content, JSON, key or content_key(content))


@cache
def document(name: str) -> Body:
    """One of the model's documents (/v1/emotions, ...), built once."""
    return _json_body(DOCUMENTS[name]())


@cache
def health() -> Body:
    return Body(b'{"status":"ok"}', JSON, "health")


def form_request(params: dict) -> FaceRequest:
    """The face a form item's parameters name (see app.forms.design.face_params)."""
    return FaceRequest.of(**params)


class ExportStream:
    """A ZIP's chunks that give their export slot back when done, abandoned or collected."""

    def __init__(self, chunks: Iterator[bytes], slot: threading.BoundedSemaphore) -> None:
        self._chunks, self._slot, self._held = chunks, slot, True

    def __iter__(self) -> Iterator[bytes]:
        try:
            yield from self._chunks
        finally:
            self.close()

    def close(self) -> None:
        if self._held:
            self._held = False
            close = getattr(self._chunks, "close", None)
            if close is not None:
                close()  # stops the rendering threads of an export the client left
            self._slot.release()

    def __del__(self) -> None:
        self.close()


class Service:
    def __init__(self, cache_bytes: int, tokens: Tokens, max_zip_images: int = 5000, *,
                 max_export_pixels: int = 2**30, exports_per_worker: int = 1, render_workers: int = 2,
                 max_form_items: int = 4_000, max_analysis_cells: int = 5_000_000,
                 max_answer_rows: int = 40_000) -> None:
        self.max_form_items, self.max_analysis_cells = max_form_items, max_analysis_cells
        self.max_answer_rows = max_answer_rows
        self.cache = ByteLRU(cache_bytes)
        self.tokens = tokens
        self.max_zip_images = max_zip_images
        self.max_export_pixels = max_export_pixels
        self.render_workers = render_workers
        self._exports = threading.BoundedSemaphore(exports_per_worker)
        self.on_render: Callable[[str], object] = lambda fmt: None  # told each face's format as it is drawn

    # -- faces -----------------------------------------------------------------------------

    def cached(self, alias: bytes) -> Body | None:
        return self.cache.get_alias(alias)

    def face(self, request: FaceRequest, alias: bytes | None = None) -> Body:
        key = request.key
        body = self.cache.get(key)
        if body is None:
            body = Body(pipeline.render(request), MEDIA_TYPES[request.format], key)
            self.on_render(request.format)
        self.cache.put(body, alias)
        return body

    # -- opaque stimuli --------------------------------------------------------------------

    def stimulus_path(self, request: FaceRequest, length: int = 0) -> str:
        """The opaque URL path of a face: /v1/stimuli/<token>.<png|svg> (its query sealed at
        `length` bytes or more: see Tokens.seal)."""
        token = self.tokens.seal(STIMULUS_KINDS[request.format], request.query_string(), length)
        return f"/v1/stimuli/{token}.{request.format}"

    def stimulus(self, token: str, suffix: str) -> Body:
        """The face a stimulus token names, with an ETag keyed by the secret."""
        if suffix not in STIMULUS_FORMATS:
            shown = f", not .{suffix}" if suffix.isalnum() and len(suffix) <= MAX_SHOWN_SUFFIX else ""
            raise InvalidToken(f"stimuli are .png or .svg{shown}")
        # The token names its format: a PNG's token does not open as the (readable) SVG.
        request = parse_face(self.tokens.open(STIMULUS_KINDS[suffix], token), suffix)
        body = self.face(request)
        # Padded to a length the face does not choose (app.padding); the scheme is in the ETag, so
        # a new scheme's bytes are never confirmed by an old ETag.
        return Body(padded(body.content, suffix, request.drawing), body.media_type,
                    self.tokens.etag(f"{body.key}|{PADDING_SCHEME}"))

    # -- transitions -----------------------------------------------------------------------

    def transition(self, request: TransitionRequest) -> Body:
        key = request.key
        body = self.cache.get(key)
        if body is not None:
            return body
        frames = [{"index": i, "time": transition_list_time(i, request.steps), "emotion": face.expression.emotion,
                   "intensity": face.canonical["intensity"], "phase": phase, "params": face.canonical,
                   "url": face.url(), "key": face.key}
                  for i, (face, phase) in enumerate(request.frames())]
        doc = {"format": TRANSITION_FORMAT, "key": key, "params": request.canonical, "versions": versions(),
               "frames": frames}
        body = _json_body(doc, key)
        self.cache.put(body)
        return body

    # -- forms -----------------------------------------------------------------------------

    def face_key(self, params: dict) -> str:
        """The key the service answers the image URL of these form parameters with."""
        return form_request(params).key

    def render_form_image(self, params: dict, fmt: str) -> bytes:
        return self.face(form_request({**params, "format": fmt})).content

    def render_form_stimulus(self, params: dict, fmt: str) -> bytes:
        """A form image as its opaque URL answers it: padded (app.padding), for the participant's folder."""
        request = form_request({**params, "format": fmt})
        return padded(self.face(request).content, fmt, request.drawing)

    def addresses(self, root: str, stimuli: str = "opaque") -> Addresses:
        """How an export names its images for participants, from the service's public root."""
        return OpaqueAddresses(root, self.tokens) if stimuli == "opaque" else ReadableAddresses(root)

    def form_set(self, spec: FormSpec) -> FormSet:
        """The spec's form set, kept in the cache's byte budget (analyses follow exports)."""
        set_key = f"formset:{spec_key(spec)}|{spec.base_url}"
        held = self.cache.get(set_key)
        if isinstance(held, Held):
            return held.value  # type: ignore[return-value]
        if spec.item_count > self.max_form_items:
            raise Problem(422, "design-too-large", "Form design too large",
                          (Issue("spec", f"the design has {spec.item_count} items over its versions; at most "
                                 f"{self.max_form_items} (FACESTIM_MAX_FORM_ITEMS)", value=str(spec.item_count),
                                 allowed=f"at most {self.max_form_items} items (versions x items per version): "
                                 "fewer versions, intensities or neutral and practice items"),))
        form_set = build_form_set(spec, self.face_key)
        self.cache.put(Held(form_set, set_key, FORM_ITEM_BYTES * sum(len(v.items) for v in form_set.versions)))
        return form_set

    def forms(self, spec: FormSpec, query: FormsQuery, root: str) -> Body | Stream:
        """An export of the spec's forms; `root` is the service's address as participants reach it."""
        query.check(spec)
        form_set = self.form_set(spec)
        addresses = self.addresses(root, query.stimuli)
        if query.format == "json":
            return Body(to_json(form_set, addresses).encode("utf-8"), JSON, form_set.key[:32])
        if query.format in ("jspsych", "answer-key"):
            doc = (to_jspsych(form_set, addresses, query.version) if query.format == "jspsych"
                   else answer_key(form_set, addresses))
            return Body(json.dumps(doc, indent=2, ensure_ascii=False).encode("utf-8") + b"\n", JSON, form_set.key[:32])
        if query.format in ("psychopy", "gorilla"):
            table = psychopy_csv if query.format == "psychopy" else gorilla_csv
            return Body(table(form_set, query.version, addresses, spec.image_format).encode("utf-8"), CSV,
                        form_set.key[:32])
        formats = query.images or (spec.image_format,)
        images = len({item.key for item in form_set.items()}) * len(formats)
        if images > self.max_zip_images:
            raise Problem(422, "too-many-images", "Too many images for one ZIP",
                          (Issue("spec", f"the ZIP would hold {images} images; at most {self.max_zip_images} "
                                 "(FACESTIM_MAX_ZIP_IMAGES)", allowed="fewer versions or a shared identity"),))
        pixels = images * spec.size * spec.size
        if pixels > self.max_export_pixels:
            raise Problem(422, "export-too-large", "Export too large",
                          (Issue("spec", f"the ZIP would draw {images} images of {spec.size} px, {pixels} pixels; "
                                 f"at most {self.max_export_pixels} (FACESTIM_MAX_EXPORT_PIXELS)",
                                 allowed="smaller images, fewer versions or a shared identity"),))
        if not self._exports.acquire(blocking=False):
            raise Problem(503, "exports-busy", "Exports busy", detail="this worker is already rendering as many "
                          "exports as it may (FACESTIM_EXPORTS_PER_WORKER); try again shortly",
                          headers={"Retry-After": str(RETRY_AFTER_S)})
        render = self.render_form_image if addresses.readable else self.render_form_stimulus
        chunks = stream_zip(form_set, render, addresses, formats, workers=self.render_workers)
        return Stream(iter(ExportStream(chunks, self._exports)), ZIP, f"facestim-forms-{form_set.key[:12]}.zip")

    def analysis(self, request: AnalysisRequest, query: AnalysisQuery) -> Body:
        rows = len(request.answers) if isinstance(request.answers, list) else request.answers.count("\n") + 1
        if rows > self.max_answer_rows:
            raise Problem(422, "analysis-too-large", "Analysis too large",
                          (Issue("answers", f"the answers have {rows} rows; at most {self.max_answer_rows} "
                                 "(FACESTIM_MAX_ANSWER_ROWS)", value=str(rows),
                                 allowed=f"at most {self.max_answer_rows} rows per request"),))
        cells = rows * (len(request.age_bins) + 1)
        if cells > self.max_analysis_cells:
            raise Problem(422, "analysis-too-large", "Analysis too large",
                          (Issue("answers", f"{rows} answer rows x {len(request.age_bins) + 1} age groups is {cells} "
                                 f"cells; at most {self.max_analysis_cells} (FACESTIM_MAX_ANALYSIS_CELLS)",
                                 allowed="fewer rows per request, or fewer age groups"),))
        form_set = self.form_set(request.form_spec)
        result = analyse(request.answers, form_set, request.age_bins, include_repeats=request.include_repeats)
        if query.format == "csv":
            text = result.to_csv()[f"{query.table}.csv"]
            return Body(text.encode("utf-8"), CSV, content_key(text.encode("utf-8")))
        if query.format == "svg":
            charts = {"recognition": recognition_chart, "confusion": confusion_heatmap,
                      "sex": lambda a: group_chart(a, "sex"), "age": lambda a: group_chart(a, "age")}
            content = charts[query.chart](result).encode("utf-8")
            return Body(content, SVG, content_key(content))
        return _json_body(result.to_dict())
