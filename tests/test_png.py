"""PNG images rasterized from the SVG: right size and mode, dark where lines are, deterministic."""

from __future__ import annotations

import hashlib
import io
import struct
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from PIL import Image

from app.render.png import encode_png, encode_png_strips, png_mode, rasterize, render_png
from app.render.svg import RenderOptions, render_svg, view_box
from tests.conftest import ROOT
from tests.render_fixtures import STRAIGHT_FROM, STRAIGHT_TO, face_scene

_SCRIPT = """
import hashlib
from app.render.png import png_mode, render_png
from app.render.svg import RenderOptions, render_svg
from tests.render_fixtures import face_scene
scene = face_scene(jitter=0.7, seed=11)
for options in (RenderOptions(), RenderOptions(background=None, stroke="#aa3300", size=300)):
    png = render_png(render_svg(scene, options), options.size, png_mode(options))
    print(hashlib.sha256(png).hexdigest())
"""


def render(options: RenderOptions) -> bytes:
    return render_png(render_svg(face_scene(jitter=0.7, seed=11), options), options.size, png_mode(options))


def decode(png: bytes) -> Image.Image:
    image = Image.open(io.BytesIO(png))
    image.load()
    return image


def chunk_types(png: bytes) -> list[bytes]:
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    types, pos = [], 8
    while pos < len(png):
        (length,) = struct.unpack(">I", png[pos: pos + 4])
        types.append(png[pos + 4: pos + 8])
        pos += 12 + length
    return types


def pixel_at(scene_xy: tuple[float, float], options: RenderOptions) -> tuple[int, int]:
    """(row, column) of the pixel whose area contains a face-space point."""
    x, y, side = view_box(face_scene(), options)
    scale = options.size / side
    return int((scene_xy[1] - y) * scale), int((scene_xy[0] - x) * scale)


@pytest.mark.parametrize("size", [32, 257, 512, 2048])
def test_decodes_at_the_requested_size(size: int) -> None:
    image = decode(render(RenderOptions(size=size)))
    assert image.format == "PNG"
    assert image.size == (size, size)


@pytest.mark.parametrize(
    ("options", "mode"),
    [
        (RenderOptions(), "L"),
        (RenderOptions(stroke="#333333", background="#eeeeee"), "L"),
        (RenderOptions(background=None), "RGBA"),
        (RenderOptions(stroke="#ff0000"), "RGBA"),
        (RenderOptions(background="#ffffee"), "RGBA"),
    ],
)
def test_mode(options: RenderOptions, mode: str) -> None:
    assert png_mode(options) == mode
    assert decode(render(options)).mode == mode


def test_greys_are_exact_in_mode_l() -> None:
    options = RenderOptions(stroke="#333333", background="#eeeeee")
    pixels = np.asarray(decode(render(options)))
    row, col = pixel_at(((STRAIGHT_FROM[0] + STRAIGHT_TO[0]) / 2, STRAIGHT_FROM[1]), options)
    assert (pixels[row, col], pixels[0, 0]) == (0x33, 0xEE)
    assert pixels.min() == 0x33 and pixels.max() == 0xEE


def test_only_essential_chunks() -> None:
    for options in (RenderOptions(), RenderOptions(background=None)):
        types = chunk_types(render(options))
        assert types[0] == b"IHDR" and types[-1] == b"IEND"
        assert set(types) <= {b"IHDR", b"IDAT", b"IEND"}


def test_dark_under_a_stroke_and_white_elsewhere() -> None:
    options = RenderOptions()
    pixels = np.asarray(decode(render(options)))
    middle = ((STRAIGHT_FROM[0] + STRAIGHT_TO[0]) / 2, (STRAIGHT_FROM[1] + STRAIGHT_TO[1]) / 2)
    row, col = pixel_at(middle, options)
    assert pixels[row, col] < 64
    assert pixels[row - 6, col] == 255  # 3 mm above the line: between the lips
    assert pixels[0, 0] == 255 and pixels[-1, -1] == 255
    assert len(np.unique(pixels)) > 16  # antialiased edges, not a two-level image


def test_transparent_and_coloured() -> None:
    options = RenderOptions(background=None, stroke="#ff0000")
    pixels = np.asarray(decode(render(options)))
    row, col = pixel_at(((STRAIGHT_FROM[0] + STRAIGHT_TO[0]) / 2, STRAIGHT_FROM[1]), options)
    assert tuple(pixels[row, col]) == (255, 0, 0, 255)
    assert pixels[0, 0, 3] == 0
    edge = pixels[(pixels[..., 3] > 0) & (pixels[..., 3] < 255)]
    assert len(edge) and (edge[:, :3] == (255, 0, 0)).all()  # straight alpha, not premultiplied


def test_png_is_the_svg_rasterized() -> None:
    svg = render_svg(face_scene(), RenderOptions(size=128))
    pixels = rasterize(svg, 128)
    assert np.array_equal(np.asarray(decode(encode_png(pixels))), pixels)
    # A larger raster of the same document is the same drawing, scaled.
    big = rasterize(svg, 512).astype(float).reshape(128, 4, 128, 4).mean(axis=(1, 3))
    assert np.abs(big - pixels).mean() < 4


@pytest.mark.slow
def test_same_bytes_in_fresh_processes() -> None:
    runs = [
        subprocess.run([sys.executable, "-c", _SCRIPT], cwd=ROOT, capture_output=True, text=True, check=True).stdout
        for _ in range(3)
    ]
    assert runs[0] == runs[1] == runs[2]
    here = [hashlib.sha256(render(o)).hexdigest() for o in
            (RenderOptions(), RenderOptions(background=None, stroke="#aa3300", size=300))]
    assert runs[0].split() == here


@pytest.mark.parametrize("size", [0, 31, 2049])
def test_size_out_of_range(size: int) -> None:
    with pytest.raises(ValueError):
        render_png(render_svg(face_scene()), size)


def test_not_an_svg() -> None:
    with pytest.raises(ValueError):
        render_png(b"<html></html>", 64)


def test_concurrent_calls_agree() -> None:
    options = RenderOptions(size=128, background=None)
    svgs = [render_svg(face_scene(jitter=0.5, seed=s), options) for s in range(4)]
    expected = [render_png(s, 128, "RGBA") for s in svgs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda s: render_png(s, 128, "RGBA"), svgs * 4))
    assert results == expected * 4


@pytest.mark.parametrize(("shape", "strip_rows"), [((97, 61), 1), ((97, 61), 10), ((300, 200, 4), 7),
                                                   ((300, 200, 4), 300)])
def test_a_png_written_in_strips_is_the_png_written_at_once(shape: tuple[int, ...], strip_rows: int) -> None:
    rng = np.random.default_rng(5)
    pixels = np.where(rng.random(shape) < 0.9, 255, rng.integers(0, 256, shape)).astype(np.uint8)
    strips = (pixels[at:at + strip_rows] for at in range(0, shape[0], strip_rows))
    assert encode_png_strips(shape[1], shape[0], len(shape) == 2, strips) == encode_png(pixels)
