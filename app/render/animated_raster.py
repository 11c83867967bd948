"""Frames of pixels as animated PNG (APNG), animated WebP and GIF, encoded by Pillow.

Input: the frames as the still PNGs hold them - (h, w) grey or (h, w, 4) RGBA with
straight alpha, which `scene_pixels` draws the way the still PNG is drawn (the scene's SVG,
rasterized) - each with its duration in milliseconds. Consecutive identical frames are
merged first (their durations added), as every one of these formats would do anyway, so
all formats have the same frames: a held apex is one frame, not twenty.

    APNG   lossless, the stills' zlib level; num_plays 0 (loop) or 1
    WebP   lossless (a line drawing loses its edges to lossy coding); loop 0 or 1
    GIF    a palette of 256 blends between background and stroke colour - every pixel of a
           one-colour line drawing is such a blend, so the palette is exact up to rounding;
           over a transparent background GIF has one-bit transparency: a pixel is the
           stroke colour where it is at least a quarter covered, transparent elsewhere. Delays
           are whole centiseconds (the durations must be multiples of 10 ms); no loop
           extension means play once.

The bytes are deterministic: no timestamps or metadata are written, and the encoder
settings are fixed here.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
from PIL import Image

from app.render.options import RenderOptions
from app.render.png import COMPRESS_LEVEL as PNG_COMPRESS_LEVEL
from app.render.png import png_mode, rasterize
from app.render.scene import Scene
from app.render.svg import render_svg

WEBP_METHOD, WEBP_QUALITY = 4, 80  # lossless effort: libwebp's defaults, named so they cannot drift
# Over a transparent background a GIF pixel is drawn or clear. At half coverage, strokes
# thinner than a pixel (1 mm lines below ~300 px) fall apart into dashes; at a quarter they
# stay whole, a little bolder.
GIF_ALPHA_THRESHOLD = 64


def scene_pixels(scene: Scene, options: RenderOptions) -> np.ndarray:
    """(size, size) grey or (size, size, 4) RGBA: the pixels of the scene's still PNG."""
    return rasterize(render_svg(scene, options), options.size, png_mode(options))


def bytes_per_pixel(options: RenderOptions) -> int:
    """What a frame of `scene_pixels` holds a pixel in: one byte grey, four RGBA."""
    return 1 if png_mode(options) == "L" else 4


def merge_runs(frames: Sequence[np.ndarray], durations: Sequence[int]) -> tuple[list[np.ndarray], list[int]]:
    """Consecutive identical frames as one, lasting as long as they did together."""
    if len(frames) != len(durations) or not frames:
        raise ValueError(f"got {len(frames)} frames and {len(durations)} durations; need one duration per frame")
    out, times = [frames[0]], [int(durations[0])]
    for frame, duration in zip(frames[1:], durations[1:]):
        if frame is out[-1] or np.array_equal(frame, out[-1]):
            times[-1] += int(duration)
        else:
            out.append(frame)
            times.append(int(duration))
    return out, times


def _images(frames: Sequence[np.ndarray]) -> list[Image.Image]:
    return [Image.fromarray(np.ascontiguousarray(f, dtype=np.uint8)) for f in frames]


def encode_apng(frames: Sequence[np.ndarray], durations: Sequence[int], loop: bool) -> bytes:
    frames, durations = merge_runs(frames, durations)
    images = _images(frames)
    out = io.BytesIO()
    images[0].save(out, format="PNG", save_all=True, append_images=images[1:], duration=durations,
                   loop=0 if loop else 1, compress_level=PNG_COMPRESS_LEVEL, optimize=False)
    return out.getvalue()


def encode_webp(frames: Sequence[np.ndarray], durations: Sequence[int], loop: bool) -> bytes:
    frames, durations = merge_runs(frames, durations)
    images = [im.convert("RGB") if im.mode == "L" else im for im in _images(frames)]
    out = io.BytesIO()
    images[0].save(out, format="WEBP", save_all=True, append_images=images[1:], duration=durations,
                   loop=0 if loop else 1, lossless=True, quality=WEBP_QUALITY, method=WEBP_METHOD,
                   minimize_size=False, allow_mixed=False)
    return out.getvalue()


def gif_palette(frames: Sequence[np.ndarray], stroke: tuple[int, int, int],
                background: tuple[int, int, int] | None) -> tuple[list[Image.Image], bytes, int | None]:
    """Palette images for GIF: (images, palette bytes, transparent index or None)."""
    if background is None:  # one-bit transparency: index 0 clear, 1 the stroke
        palette = bytes(3) + bytes(stroke) + bytes(3 * 254)
        drawn = [(np.asarray(f)[..., 3] >= GIF_ALPHA_THRESHOLD).astype(np.uint8) for f in frames]
        images = [Image.fromarray(d, "P") for d in drawn]
        return images, palette, 0
    bg, fg = np.array(background, dtype=np.float64), np.array(stroke, dtype=np.float64)
    span = fg - bg
    levels = np.arange(256)[:, None] / 255.0
    palette = np.rint(bg + levels * span).astype(np.uint8).tobytes()
    images = []
    for f in frames:
        f = np.asarray(f)
        if f.ndim == 2:  # grey: the value is the blend itself
            rgb = np.repeat(f[..., None].astype(np.float64), 3, axis=2)
        else:
            rgb = f[..., :3].astype(np.float64)
        norm = float(span @ span)
        cover = ((rgb - bg) @ span) / norm if norm > 0 else np.zeros(rgb.shape[:2])
        images.append(Image.fromarray(np.rint(np.clip(cover, 0.0, 1.0) * 255).astype(np.uint8), "P"))
    return images, palette, None


def encode_gif(frames: Sequence[np.ndarray], durations: Sequence[int], loop: bool,
               stroke: tuple[int, int, int], background: tuple[int, int, int] | None) -> bytes:
    if any(d % 10 for d in durations):
        raise ValueError(f"GIF delays are whole centiseconds; got durations {list(durations)[:5]} ms")
    frames, durations = merge_runs(frames, durations)
    images, palette, transparent = gif_palette(frames, stroke, background)
    for im in images:
        im.putpalette(palette)
    options: dict = {"duration": durations, "optimize": False, "disposal": 2 if transparent is not None else 1}
    if transparent is not None:
        options["transparency"] = transparent
    if loop:
        options["loop"] = 0
    out = io.BytesIO()
    images[0].save(out, format="GIF", save_all=True, append_images=images[1:], **options)
    return out.getvalue()
