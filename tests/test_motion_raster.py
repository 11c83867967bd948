"""APNG, WebP, GIF and the sprite sheet: frames, durations and pixels, read back with Pillow."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from app.api.animation_params import parse_animation
from app.motion.compose import compose
from app.pipeline import render
from app.render.animated_raster import encode_gif, merge_runs
from app.render.sprites import fill_grid, sprite_atlas, sprite_sheet

CASES = [
    "emotion=happiness&seed=3&fps=10&size=96",
    "emotion=fear&seed=6&fps=12&size=64&easing=linear&loop=false&duration=1.5",
    "from=anger&to=happiness&seed=5&fps=8&size=80&hold=0.5",
    "emotion=disgust&seed=1&fps=30&size=64&duration=1&easing=ease-in-out",
    "emotion=sadness&seed=2&fps=7&size=72&stroke=navy&background=transparent&duration=1.3",
]


def _read(content: bytes) -> list[tuple[np.ndarray, int]]:
    im = Image.open(io.BytesIO(content))
    out = []
    for i in range(im.n_frames):
        im.seek(i)
        im.load()
        out.append((np.asarray(im.convert("RGBA")), int(im.info["duration"])))
    return out


def _expected(query: str, clock: int = 1000) -> tuple[list[bytes], list[int]]:
    """The still PNGs of the raster frames (the schedule's samples shown) merged like the encoders do."""
    request = parse_animation(query)
    frames = request.frames()
    shown = frames[:-1] if request.timing.loop else frames
    stills = [render(f.face.with_format("png")) for f in shown]
    durations = [d * (1000 // clock) for d in request.timing.durations(clock)]
    merged, times = [], []
    for png, d in zip(stills, durations):
        if merged and png == merged[-1]:
            times[-1] += d
        else:
            merged.append(png)
            times.append(d)
    return merged, times


@pytest.mark.parametrize("query", CASES)
@pytest.mark.parametrize("fmt", ["apng", "webp", "gif"])
def test_frame_count_and_durations(query: str, fmt: str) -> None:
    request = parse_animation(f"{query}&format={fmt}")
    frames = _read(compose(request).content)
    stills, durations = _expected(query, 100 if fmt == "gif" else 1000)
    assert [d for _, d in frames] == durations
    clock = 100 if fmt == "gif" else 1000
    ticks = request.timing.durations(clock)
    last = 0 if request.timing.loop else ticks[-1] * 1000 // clock  # the end frame, shown once more
    assert len(frames) == len(stills) and sum(durations) == round(1000 * request.timing.duration) + last
    im = Image.open(io.BytesIO(compose(request).content))
    assert im.info.get("loop", 1) == (0 if request.timing.loop else 1) or fmt == "gif" and not request.timing.loop
    if fmt == "gif":
        assert ("loop" in im.info) == request.timing.loop


@pytest.mark.parametrize("query", CASES)
@pytest.mark.parametrize("fmt", ["apng", "webp"])
def test_lossless_frames_are_the_still_pngs(query: str, fmt: str) -> None:
    frames = _read(compose(parse_animation(f"{query}&format={fmt}")).content)
    stills, _ = _expected(query)
    for (pixels, _), png in zip(frames, stills):
        still = np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))
        if fmt == "webp" and "transparent" in query:  # WebP keeps no colour under alpha 0
            pixels, still = pixels[..., 3], still[..., 3]
        assert np.array_equal(pixels, still)


@pytest.mark.parametrize("query", CASES)
def test_gif_frames_are_the_stills_within_a_palette_step(query: str) -> None:
    frames = _read(compose(parse_animation(f"{query}&format=gif")).content)
    stills, _ = _expected(query, 100)
    for (pixels, _), png in zip(frames, stills):
        still = np.asarray(Image.open(io.BytesIO(png)).convert("RGBA")).astype(int)
        if "transparent" in query:  # one-bit transparency: covered at least a quarter, or clear
            assert np.array_equal(pixels[..., 3] == 255, still[..., 3] >= 64)
        else:
            assert np.abs(pixels.astype(int) - still).max() <= 2


@pytest.mark.parametrize("query", CASES)
def test_sprite_atlas_tiles_the_sheet_and_plays_the_animation(query: str) -> None:
    request = parse_animation(f"{query}&format=sheet")
    sheet = np.asarray(Image.open(io.BytesIO(compose(request).content)).convert("RGBA"))
    atlas = json.loads(compose(parse_animation(f"{query}&format=atlas")).content)
    h, w = sheet.shape[:2]
    assert atlas["meta"]["size"] == {"w": w, "h": h} and atlas["meta"]["format"] == "RGBA8888"
    covered = np.zeros((h, w), dtype=int)
    for frame in atlas["frames"].values():
        r = frame["frame"]
        assert r["w"] == r["h"] == request.base.drawing.size and not frame["rotated"] and not frame["trimmed"]
        covered[r["y"]:r["y"] + r["h"], r["x"]:r["x"] + r["w"]] += 1
    assert (covered == 1).all(), "the rectangles must tile the sheet: every pixel in exactly one"
    names = atlas["animations"]["face"]
    assert names == list(atlas["frames"])
    stills, durations = _expected(query)
    # Played in order, the cells show the stills for their durations (split cells show one still twice).
    shown = []
    for name in names:
        r, d = atlas["frames"][name]["frame"], atlas["frames"][name]["duration"]
        cell = sheet[r["y"]:r["y"] + r["h"], r["x"]:r["x"] + r["w"]]
        if shown and np.array_equal(cell, shown[-1][0]):
            shown[-1][1] += d
        else:
            shown.append([cell, d])
    assert [d for _, d in shown] == durations
    for (cell, _), png in zip(shown, stills):
        still = np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))
        assert np.array_equal(cell, still)
    assert atlas["meta"]["image"].startswith("facestim-") and "happiness" not in json.dumps(atlas)


@pytest.mark.parametrize("fmt", ["apng", "webp", "gif", "sheet", "atlas"])
def test_same_request_same_bytes(fmt: str) -> None:
    query = f"from=fear&to=surprise&seed=4&fps=6&size=64&format={fmt}"
    assert compose(parse_animation(query)).content == compose(parse_animation(query)).content


def test_no_metadata_chunks_in_the_apng() -> None:
    data = compose(parse_animation("emotion=anger&fps=5&size=48&format=apng")).content
    chunks, at = [], 8
    while at < len(data):
        length = int.from_bytes(data[at:at + 4], "big")
        chunks.append(data[at + 4:at + 8].decode())
        at += 12 + length
    assert set(chunks) <= {"IHDR", "acTL", "fcTL", "IDAT", "fdAT", "IEND"}, chunks


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(1, 500), min_size=1, max_size=80))
def test_grid_filling_keeps_time_and_tiles_exactly(durations: list[int]) -> None:
    frames = [np.full((2, 2), i, dtype=np.uint8) for i in range(len(durations))]
    cells, times, cols, rows = fill_grid(frames, durations)
    assert len(cells) == len(times) == cols * rows and sum(times) == sum(durations)
    assert cols * (rows - 1) < len(durations) <= cols * rows
    merged, merged_times = merge_runs(cells, times)
    assert [int(m[0, 0]) for m in merged] == list(range(len(durations))) and merged_times == durations


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 3), st.integers(1, 200)), min_size=1, max_size=30))
def test_the_atlas_laid_out_without_drawing_is_the_sheets(frames: list[tuple[int, int]]) -> None:
    pictures = [p for p, _ in frames]
    durations = [d for _, d in frames]
    pixels = [np.full((3, 3), 60 * p, dtype=np.uint8) for p in pictures]
    _, atlas = sprite_sheet(pixels, durations, True, "s.png", "1")
    assert sprite_atlas(pictures, durations, 3, True, "s.png", "1") == atlas


def test_gif_refuses_durations_off_its_clock() -> None:
    with pytest.raises(ValueError, match="centiseconds"):
        encode_gif([np.zeros((4, 4), np.uint8)], [33], True, (0, 0, 0), (255, 255, 255))


def _top_row(pixels: np.ndarray) -> int:
    """The first row with ink: where the top of the head is drawn."""
    grey = pixels if pixels.ndim == 2 else pixels[..., :3].min(axis=2)
    return int(np.flatnonzero((grey < 128).any(axis=1))[0])


def test_the_character_keeps_its_place_when_a_frame_reaches_farther() -> None:
    """AU27 drops the jaw below the character's frame, so its still faces are framed wider than the
    neutral one; in the animation every frame shares one crop, and the head does not jump."""
    query = "aus=27:100&seed=2&fps=5&size=128&easing=linear&loop=false&duration=1"
    request = parse_animation(f"{query}&format=apng")
    faces = [f.face for f in request.frames()]
    stills = [np.asarray(Image.open(io.BytesIO(render(face.with_format("png"))))) for face in faces]
    assert len({_top_row(s) for s in stills}) > 1  # the stills move
    frames = _read(compose(request).content)
    assert len(frames) > 2 and len({_top_row(f) for f, _ in frames}) == 1
    # The widest face frames them all, so its frame is its still.
    widest = max(range(len(faces)), key=lambda k: faces[k].expression.aus[27] if faces[k].expression.aus else 0)
    assert any(np.array_equal(f[..., 0], stills[widest]) for f, _ in frames)
