"""PNG images rasterized from the SVG documents, so that the two formats always agree.

The SVG is drawn by a real SVG renderer (Skia's SVG module, antialiased), not by a second
drawing of the scene. A monochrome drawing (grey stroke on a grey or white background) goes
through an 8-bit grey surface and is saved as greyscale; a coloured or transparent one as
RGBA with straight (not premultiplied) alpha.

Encoding: every scanline with PNG filter 0 (none), then zlib at level 4, in one IDAT chunk
after IHDR, then IEND: no metadata, so the bytes are deterministic. Line drawings are mostly
flat runs of one value, which deflate finds without help; the adaptive filtering of a
general-purpose encoder (Pillow's) spends time making them less regular. Measured on the
512 px test face in one run (scripts/bench_render.py --levels), against Pillow's adaptive
filtering at the same level: grey 18.9 kB in 1.16 ms against 19.8 kB in 2.52 ms (2.2 times as
fast, 5% smaller); RGBA 28.6 kB in 4.75 ms against 26.7 kB in 8.02 ms (1.7 times as fast, 7%
larger). Level 4 is where zlib switches to lazy matching, and cuts 8-14% of the bytes of
level 3 for a few tenths of a millisecond.

Skia objects are created per call and never shared, so concurrent calls are safe; zlib
releases the GIL while it compresses.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Iterable
from typing import Literal

import numpy as np
import skia

from app.render.options import SIZE_MAX, SIZE_MIN, RenderOptions

PngMode = Literal["L", "RGBA"]
COMPRESS_LEVEL = 4


def _is_grey(colour: str) -> bool:
    return colour[1:3] == colour[3:5] == colour[5:7]


def png_mode(options: RenderOptions) -> PngMode:
    """The PNG mode for these options: grey stroke on a grey or white background is "L",
    a colour or a transparent background "RGBA"."""
    if options.background is None:
        return "RGBA"
    return "L" if _is_grey(options.stroke) and _is_grey(options.background) else "RGBA"


def _check_size(size: int) -> None:
    if isinstance(size, bool) or not isinstance(size, int):
        raise TypeError(f"size must be an integer, got {size!r}")
    if not SIZE_MIN <= size <= SIZE_MAX:
        raise ValueError(f"size must be {SIZE_MIN}..{SIZE_MAX} px, got {size}")


def rasterize(svg: bytes, size: int, mode: PngMode = "L") -> np.ndarray:
    """The SVG drawn into size x size pixels: (size, size) grey or (size, size, 4) RGBA uint8.

    "L" composites onto white; "RGBA" starts transparent. The document is scaled to fill
    the square whatever its own width and height.
    """
    _check_size(size)
    if mode not in ("L", "RGBA"):
        raise ValueError(f"mode must be 'L' or 'RGBA', got {mode!r}")
    dom = skia.SVGDOM.MakeFromStream(skia.MemoryStream(svg))
    if dom is None:
        raise ValueError("not an SVG document")
    if mode == "L":
        colour_type, alpha_type = skia.ColorType.kGray_8_ColorType, skia.AlphaType.kOpaque_AlphaType
    else:
        colour_type, alpha_type = skia.ColorType.kRGBA_8888_ColorType, skia.AlphaType.kPremul_AlphaType
    surface = skia.Surface.MakeRaster(skia.ImageInfo.Make(size, size, colour_type, alpha_type))
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE if mode == "L" else skia.ColorTRANSPARENT)
    intrinsic = dom.containerSize()
    if intrinsic.width() > 0 and intrinsic.height() > 0:
        canvas.scale(size / intrinsic.width(), size / intrinsic.height())
    else:
        dom.setContainerSize(skia.Size(size, size))
    dom.render(canvas)
    image = surface.makeImageSnapshot()
    if mode == "L":
        return image.toarray(colorType=colour_type)
    # PNG alpha is straight; Skia draws premultiplied.
    return image.toarray(colorType=colour_type, alphaType=skia.AlphaType.kUnpremul_AlphaType)


_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOUR_TYPES = {2: 0, 3: 6}  # pixel array dimensions -> PNG colour type (0 grey, 6 RGBA)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(pixels: np.ndarray, level: int = COMPRESS_LEVEL) -> bytes:
    """A PNG of (h, w) grey or (h, w, 4) RGBA uint8 pixels: filter 0, zlib level 4, no metadata."""
    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    if pixels.ndim not in _COLOUR_TYPES or (pixels.ndim == 3 and pixels.shape[2] != 4):
        raise ValueError(f"pixels must be (h, w) grey or (h, w, 4) RGBA, got shape {pixels.shape}")
    height, width = pixels.shape[:2]
    rows = np.zeros((height, 1 + pixels[0].size), dtype=np.uint8)  # column 0: each row's filter byte, 0
    rows[:, 1:] = pixels.reshape(height, -1)
    header = struct.pack(">IIBBBBB", width, height, 8, _COLOUR_TYPES[pixels.ndim], 0, 0, 0)
    return (_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(rows.tobytes(), level))
            + _chunk(b"IEND", b""))


def encode_png_strips(width: int, height: int, grey: bool, strips: Iterable[np.ndarray],
                      level: int = COMPRESS_LEVEL) -> bytes:
    """The bytes encode_png gives for the image the strips stack into (each (rows, width) grey
    or (rows, width, 4) RGBA, top to bottom), holding one strip at a time: a large image is
    never in memory whole, nor its filtered copy. Deflate fed in pieces without flushing
    writes what it writes fed at once."""
    compressor = zlib.compressobj(level)
    idat, done = [], 0
    for strip in strips:
        strip = np.ascontiguousarray(strip, dtype=np.uint8)
        rows = np.zeros((strip.shape[0], 1 + width * (1 if grey else 4)), dtype=np.uint8)
        rows[:, 1:] = strip.reshape(strip.shape[0], -1)
        idat.append(compressor.compress(rows.tobytes()))
        done += strip.shape[0]
    if done != height:
        raise ValueError(f"the strips have {done} rows; the image has {height}")
    idat.append(compressor.flush())
    header = struct.pack(">IIBBBBB", width, height, 8, 0 if grey else 6, 0, 0, 0)
    return _SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", b"".join(idat)) + _chunk(b"IEND", b"")


def render_png(svg: bytes, size: int, mode: PngMode = "L") -> bytes:
    """The SVG rasterized at size x size px and encoded; choose mode with png_mode(options)."""
    return encode_png(rasterize(svg, size, mode))
