"""The one function that turns an animation request into bytes.

    request --schedule--> frames (time, phase, FaceRequest)
            --app.pipeline.compose--> one scene per distinct face (an apex held 20 frames
                                      is composed once), as every still face is composed
            --one crop for all scenes--> animated SVG, or pixels per distinct face ->
                                         APNG, WebP, GIF, sprite sheet + atlas
    or the frame list (format=json): each frame's time, phase, action units and face URL.

Work is checked against `stop` between faces, so a render whose client has left ends early.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from app import __version__, pipeline
from app.motion.limits import MAX_HELD_BYTES, TooMuchWork
from app.motion.request import AnimationRequest, SeriesMotion
from app.motion.schedule import Frame
from app.quantities import plain
from app.render.animated_raster import bytes_per_pixel, encode_apng, encode_gif, encode_webp, scene_pixels
from app.render.animated_svg import render_animated_svg, union_frame
from app.render.scene import Scene
from app.render.options import RenderOptions
from app.render.sprites import sprite_atlas, sprite_sheet
from app.versions import versions

FRAME_LIST_FORMAT = "facestim.animation/1"
TIME_DECIMALS = 6


class Cancelled(Exception):
    """The client went away; the render was abandoned."""


@dataclass(frozen=True)
class Animation:
    content: bytes
    media_type: str
    key: str


def _never() -> bool:
    return False


def compose(request: AnimationRequest, stop: Callable[[], bool] = _never) -> Animation:
    frames = request.frames()
    if request.format == "json":
        content = _dumps(frame_list(request, frames, stop))
    elif request.format == "svg":
        content = render_animated_svg(_scenes(frames, stop), request.timing.key_times().tolist(),
                                      request.timing.duration, request.timing.loop, request.base.drawing)
    else:
        content = _raster(request, frames, stop)
    return Animation(content, request.media_type, request.key)


def _composed(frames: list[Frame], stop: Callable[[], bool]) -> list[pipeline.Composed]:
    """Each frame's face through the pipeline; equal faces are composed once and shared."""
    done: dict[str, pipeline.Composed] = {}
    out = []
    for frame in frames:
        key = frame.face.key
        if key not in done:
            if stop():
                raise Cancelled
            done[key] = pipeline.compose(frame.face)
        out.append(done[key])
    return out


def _scenes(frames: list[Frame], stop: Callable[[], bool]) -> list[Scene]:
    return [c.scene for c in _composed(frames, stop)]


def _raster(request: AnimationRequest, frames: list[Frame], stop: Callable[[], bool]) -> bytes:
    timing, options = request.timing, request.base.drawing
    shown = frames if not timing.loop else frames[:-1]
    scenes = union_frame(_scenes(shown, stop))  # equal faces stay one scene: one raster each
    if request.format == "atlas":
        return _dumps(sprite_atlas(_pictures(scenes, options, stop), timing.durations(1000), options.size,
                                   timing.loop, sheet_name(request), __version__))
    _check_held(len({id(scene) for scene in scenes}), options)
    pixels: dict[int, np.ndarray] = {}
    images = []
    for scene in scenes:
        if id(scene) not in pixels:
            if stop():
                raise Cancelled
            pixels[id(scene)] = scene_pixels(scene, options)
        images.append(pixels[id(scene)])
    if request.format == "apng":
        return encode_apng(images, timing.durations(1000), timing.loop)
    if request.format == "webp":
        return encode_webp(images, timing.durations(1000), timing.loop)
    if request.format == "gif":
        background = None if options.background is None else _rgb(options.background)
        return encode_gif(images, [10 * d for d in timing.durations(100)], timing.loop, _rgb(options.stroke),
                          background)
    return sprite_sheet(images, timing.durations(1000), timing.loop, sheet_name(request), __version__)[0]


def _check_held(distinct: int, options: RenderOptions) -> None:
    """TooMuchWork when the distinct frames' rasters would pass MAX_HELD_BYTES (limits.py): a few
    frames of 2048 px RGBA held 240 MB, with the encoder's copies, under the pixel bound alone."""
    channels = bytes_per_pixel(options)
    held = distinct * options.size**2 * channels
    if held > MAX_HELD_BYTES:
        mode = "grey" if channels == 1 else "RGBA"
        raise TooMuchWork(f"{distinct} distinct frames of {options.size} x {options.size} px {mode} are {held:,} bytes "
                          f"of rasters; at most {MAX_HELD_BYTES:,} (MAX_HELD_BYTES)", field="size", value=options.size,
                          allowed=f"distinct frames x size^2 x {channels} at most {MAX_HELD_BYTES:,} (a smaller size, "
                          "fewer fps, a grey drawing on an opaque background; or format=svg)")


def _pictures(scenes: list[Scene], options: RenderOptions, stop: Callable[[], bool]) -> list[bytes]:
    """Each scene's pixels by their digest, one raster held at a time: the atlas needs to know
    which frames look the same, not the pixels."""
    digests: dict[int, bytes] = {}
    for scene in scenes:
        if id(scene) not in digests:
            if stop():
                raise Cancelled
            digests[id(scene)] = hashlib.sha256(scene_pixels(scene, options).tobytes()).digest()
    return [digests[id(scene)] for scene in scenes]


def sheet_name(request: AnimationRequest) -> str:
    """The sprite sheet's file name in its atlas: opaque, from the sheet's own key."""
    return f"facestim-{request.with_format('sheet').key[:16]}.png"


def _rgb(colour: str) -> tuple[int, int, int]:
    return int(colour[1:3], 16), int(colour[3:5], 16), int(colour[5:7], 16)


def _dumps(doc: object) -> bytes:
    return json.dumps(doc, ensure_ascii=False, separators=(",", ":"), allow_nan=False).encode("utf-8")


def frame_list(request: AnimationRequest, frames: list[Frame], stop: Callable[[], bool] = _never) -> dict:
    """The frames as data: time, phase, the duration shown in the raster formats, and the face
    (its final action-unit intensities in percent, as its manifest gives them, and its URL)."""
    timing = request.timing
    durations = timing.durations(1000)
    composed = _composed(frames, stop)
    doc = {
        "format": FRAME_LIST_FORMAT, "key": request.key, "params": request.canonical, "versions": versions(),
        "duration": plain(timing.duration), "fps": timing.fps, "loop": timing.loop, "raster_frames": timing.frame_count,
        "frames": [{
            "index": f.index, "time": round(f.time, TIME_DECIMALS), "phase": f.phase,
            "shown_ms": durations[f.index] if f.index < len(durations) else 0,
            "emotion": f.face.canonical["emotion"], "intensity": f.face.canonical["intensity"],
            "action_units": {str(au): round(v * 100, 2) + 0.0 for au, v in sorted(c.face.vector.items())},
            "params": f.face.canonical, "url": f.face.url(), "key": f.face.key,
        } for f, c in zip(frames, composed)],
    }
    if isinstance(request.motion, SeriesMotion):
        doc["series"] = request.motion.series.report
    return doc
