"""Opaque stimuli of one length, whatever face they show.

A face's encoded size follows what it shows: at 512 px a surprised face's PNG is about a third
larger than a neutral one (more and longer lines), and an SVG's length tells neutral from
happiness outright (wrinkles and teeth are paths of their own). A participant who reads
`Content-Length` in the browser's network panel, or the file sizes of an experiment folder,
would score the test without looking. So every opaque stimulus is padded to a length that
depends only on what the participant sees anyway, the format and the drawing options
(size, colours, line width, padding, crop), never on the person or the expression:

    floor(format, drawing) = 1.3 x the longest of the reference faces (surprise at 100% and every
                             action unit at once, on two fixed seeds), rounded up to 512 bytes

and a face longer than that (never seen in the property test over populations, rule sets,
emotions and intensities) goes up a ladder of doublings of the floor, so that even then its
length says only "among the largest", never which face.

The padding changes no pixel: a PNG gets a private ancillary chunk (`paDd`, zero bytes) before
IEND, which decoders skip (PNG spec, section 5.4: ancillary chunks are ignored by decoders
that do not know them); an SVG gets spaces before its final newline, outside the root element
(XML 1.0 production [27], Misc). Compression would undo the padding: opaque stimuli are
therefore never content-coded, and say `no-transform` to proxies (RFC 9111 section 5.2.2.6).
"""

from __future__ import annotations

import math
import struct
import zlib
from functools import lru_cache

from app import pipeline
from app.grammar.emotions import emotion_catalogue
from app.grammar.expression import ExpressionSpec
from app.grammar.identity import IdentitySpec
from app.render.options import RenderOptions
from app.request import FaceRequest

PADDING_SCHEME = "facestim.padding/1"  # in the opaque ETags: a change here changes them
REFERENCE_SEEDS = (1, 2)
MARGIN = 1.3
ROUND_TO = 512
_CHUNK = b"paDd"  # ancillary (p), private (a), reserved bit clear (D), safe to copy (d)
_IEND = b"\x00\x00\x00\x00IEND\xaeB`\x82"
_OVERHEAD = {"png": 12, "svg": 0}  # a chunk's length, type and CRC; spaces need no frame


class PaddingError(ValueError):
    """Bytes that cannot be padded as their format says (not a whole PNG or SVG)."""


@lru_cache(maxsize=64)
def floor_length(fmt: str, drawing: RenderOptions) -> int:
    """The length every opaque stimulus of this format and drawing is padded to (at least)."""
    if fmt not in _OVERHEAD:
        raise PaddingError(f"stimuli are padded as png or svg, not {fmt!r}")
    longest = max(len(pipeline.render(FaceRequest(IdentitySpec(seed), expression, drawing, fmt)))
                  for seed in REFERENCE_SEEDS for expression in _references())
    return math.ceil(MARGIN * longest / ROUND_TO) * ROUND_TO


@lru_cache(maxsize=1)
def _references() -> tuple[ExpressionSpec, ...]:
    # Of every emotion at 100% and every unit at once, these two drew the longest file in each
    # drawing style measured (surprise's open mouth in most PNGs; the most paths in every SVG and in
    # thick-lined colour PNGs): measuring only them keeps a new style's first stimulus under a
    # second at 2048 px.
    return ExpressionSpec("surprise", 100.0), ExpressionSpec(aus={u: 1.0 for u in emotion_catalogue().known_aus})


def padded_length(natural: int, floor: int, overhead: int) -> int:
    """The floor, or the least doubling of it that holds `natural` bytes and the padding's frame."""
    length = floor
    while length < natural + overhead:
        length *= 2
    return length


def padded(content: bytes, fmt: str, drawing: RenderOptions) -> bytes:
    """`content` (a face's PNG or SVG in these drawing options) padded to its stimulus length."""
    overhead = _OVERHEAD.get(fmt)
    if overhead is None:
        raise PaddingError(f"stimuli are padded as png or svg, not {fmt!r}")
    length = padded_length(len(content), floor_length(fmt, drawing), overhead)
    return _png(content, length) if fmt == "png" else _svg(content, length)


def _png(content: bytes, length: int) -> bytes:
    if not content.endswith(_IEND):
        raise PaddingError("the PNG does not end with its IEND chunk")
    data = bytes(length - len(content) - _OVERHEAD["png"])
    chunk = struct.pack(">I", len(data)) + _CHUNK + data + struct.pack(">I", zlib.crc32(_CHUNK + data))
    return content[:-len(_IEND)] + chunk + _IEND


def _svg(content: bytes, length: int) -> bytes:
    body, newline = (content[:-1], b"\n") if content.endswith(b"\n") else (content, b"")
    if not body.rstrip().endswith(b"</svg>"):
        raise PaddingError("the SVG does not end with its root element's end tag")
    return body + b" " * (length - len(content)) + newline


def unpadded(content: bytes, fmt: str) -> bytes:
    """A stimulus's bytes less its padding: the face's own bytes, as its readable URL answers them."""
    if fmt == "png":
        if not content.endswith(_IEND):
            raise PaddingError("the PNG does not end with its IEND chunk")
        end = len(content) - len(_IEND)
        start = content.rfind(_CHUNK, 0, end) - 4
        if start < 0 or start + 12 + struct.unpack(">I", content[start:start + 4])[0] != end:
            return content  # not padded
        return content[:start] + _IEND
    if fmt == "svg":
        body, newline = (content[:-1], b"\n") if content.endswith(b"\n") else (content, b"")
        return body.rstrip(b" ") + newline
    raise PaddingError(f"stimuli are padded as png or svg, not {fmt!r}")
