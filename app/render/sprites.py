"""Frames as a sprite sheet: one PNG and a JSON atlas in TexturePacker's "JSON hash" format.

Game engines that play frames (Phaser, PixiJS, Cocos, Unity importers) read this atlas:

    {"frames": {"frame0000": {"frame": {"x": 0, "y": 0, "w": 256, "h": 256},
                              "rotated": false, "trimmed": false,
                              "spriteSourceSize": {"x": 0, "y": 0, "w": 256, "h": 256},
                              "sourceSize": {"w": 256, "h": 256}, "duration": 40}, ...},
     "animations": {"face": ["frame0000", ...]},
     "meta": {"app": "facestim", "version": ..., "image": "<file>.png", "format": "RGBA8888",
              "size": {"w": ..., "h": ...}, "scale": "1", "loop": true}}

`duration` (milliseconds) is the per-frame field Aseprite writes in the same format and
Phaser reads; `animations` lists the frames in playing order. The sheet is a full grid:
cols = ceil(sqrt(n)) and rows = ceil(n / cols) for the n merged frames, and the few cells
the last row would leave empty are filled by showing the longest frames in two halves
(the same picture twice, each for half the time), so the frame rectangles tile the sheet
exactly and the animation plays the same. The PNG is RGBA (the texture format engines
load) with no metadata chunks.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterator, Sequence
from typing import TypeVar

import numpy as np

from app.render.animated_raster import merge_runs
from app.render.png import encode_png_strips

FRAME_NAME = "frame{:04d}"
ANIMATION = "face"
T = TypeVar("T")


def fill_grid(frames: Sequence[T], durations: Sequence[int]) -> tuple[list[T], list[int], int, int]:
    """(frames, durations, cols, rows): the longest frames split in two until the grid is full."""
    cols = math.ceil(math.sqrt(len(frames)))
    rows = math.ceil(len(frames) / cols)
    spare = cols * rows - len(frames)
    # Split the `spare` longest frames (earliest first among equals); each appears twice in a row.
    longest = set(sorted(range(len(frames)), key=lambda k: (-durations[k], k))[:spare])
    out_frames: list[T] = []
    out_durations: list[int] = []
    for k, (frame, duration) in enumerate(zip(frames, durations)):
        if k in longest:
            first = duration // 2
            out_frames += (frame, frame)
            out_durations += (first, duration - first)
        else:
            out_frames.append(frame)
            out_durations.append(duration)
    return out_frames, out_durations, cols, rows


def _rgba(frame: np.ndarray) -> np.ndarray:
    if frame.ndim == 2:
        return np.dstack([frame, frame, frame, np.full_like(frame, 255)])
    return frame


def _atlas(times: Sequence[int], cols: int, rows: int, w: int, h: int, loop: bool, image: str,
           version: str) -> dict:
    atlas_frames = {}
    for k, duration in enumerate(times):
        y, x = divmod(k, cols)
        atlas_frames[FRAME_NAME.format(k)] = {
            "frame": {"x": x * w, "y": y * h, "w": w, "h": h},
            "rotated": False, "trimmed": False,
            "spriteSourceSize": {"x": 0, "y": 0, "w": w, "h": h},
            "sourceSize": {"w": w, "h": h},
            "duration": duration,
        }
    return {
        "frames": atlas_frames,
        "animations": {ANIMATION: list(atlas_frames)},
        "meta": {"app": "facestim", "version": version, "image": image, "format": "RGBA8888",
                 "size": {"w": cols * w, "h": rows * h}, "scale": "1", "loop": loop},
    }


def _strips(cells: list[np.ndarray], cols: int, rows: int, w: int, h: int) -> Iterator[np.ndarray]:
    """The sheet one row of cells at a time, so that it is never in memory whole."""
    for y in range(rows):
        strip = np.zeros((h, cols * w, 4), dtype=np.uint8)
        for x, cell in enumerate(cells[y * cols:(y + 1) * cols]):
            strip[:, x * w:(x + 1) * w] = _rgba(cell)
        yield strip


def sprite_sheet(frames: Sequence[np.ndarray], durations: Sequence[int], loop: bool, image: str,
                 version: str) -> tuple[bytes, dict]:
    """(PNG bytes, atlas) for frames of equal size; `image` is the sheet's file name in the atlas."""
    merged, times = merge_runs(frames, durations)
    cells, times, cols, rows = fill_grid(merged, times)
    h, w = cells[0].shape[:2]
    return (encode_png_strips(cols * w, rows * h, False, _strips(cells, cols, rows, w, h)),
            _atlas(times, cols, rows, w, h, loop, image, version))


def sprite_atlas(pictures: Sequence[Hashable], durations: Sequence[int], size: int, loop: bool, image: str,
                 version: str) -> dict:
    """The atlas sprite_sheet gives for frames of size x size px, laid out without drawing the
    sheet: `pictures` stand for the frames, equal exactly where the frames' pixels are."""
    if len(pictures) != len(durations) or not pictures:
        raise ValueError(f"got {len(pictures)} frames and {len(durations)} durations; need one duration per frame")
    times = [int(durations[0])]
    for previous, picture, duration in zip(pictures, pictures[1:], durations[1:]):
        if picture == previous:
            times[-1] += int(duration)
        else:
            times.append(int(duration))
    _, times, cols, rows = fill_grid(times, times)
    return _atlas(times, cols, rows, size, size, loop, image, version)
