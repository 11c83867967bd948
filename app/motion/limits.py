"""What one animation may cost, and the domain errors every bad motion value raises.

An animation is bounded like every export (frames x pixels): the numbers below are the
limits the motion values are validated against where they are constructed, and the
error names the limit it met, so a client knows what to change.

    frames   duration x fps at most MAX_FRAMES (600: 24 s at 25 fps, 10 s at 60 fps; an
             animation that does not loop shows one frame more, its still ending)
    pixels   frames x size x size at most MAX_PIXELS for the raster formats (2^25: 512
             frames of 256 px, 128 of 512 px, 32 of 1024 px); a sprite sheet of that
             many pixels is at most 7,900 px on a side, within the 16,384 px texture
             limit of desktop GPUs
    sheet    a sprite sheet at most MAX_SHEET_PIXELS (2^24: 16 frames of 1024 px, 64 of
             512 px, 256 of 256 px), so that a sheet stays within about 100 MB and a
             second of CPU while drawn: its frames are held until it is encoded
    webp     a WebP at most MAX_WEBP_PIXELS (2^24): its encoder spends twice the CPU of
             APNG on a pixel
    held     the distinct frames of an APNG or GIF at most MAX_HELD_BYTES (2^26, 64 MiB) as
             rasters: the encoder keeps a copy of every frame beside them until the file is
             written (measured at the bound, 4 transparent 2048 px frames: +176 MB; 8 of them,
             under the pixel bound alone, took +240 MB). Known once the faces are drawn (equal
             faces, a held apex, are one frame): 64 transparent 512 px frames, 256 grey ones
    series   at most MAX_SERIES_ROWS rows and MAX_SERIES_COLUMNS columns (an OpenFace
             file with every output has 714 columns; py-feat's about 700)

The errors are `InputError`s (a caller's bad value: field, value, allowed), in three kinds
the HTTP layer answers differently: a `MotionError` is a bad parameter (400), a
`SeriesError` a body that is not a usable action-unit series (422 invalid-series), and
`TooMuchWork` a valid request over one of the limits above (422 animation-too-large).
"""

from __future__ import annotations

from app.errors import InputError
from app.quantities import bounded

MAX_FRAMES = 600
MAX_PIXELS = 2**25
MAX_SHEET_PIXELS = 2**24  # the atlas describes the sheet, so it has the sheet's bound
MAX_WEBP_PIXELS = 2**24
MAX_HELD_BYTES = 2**26
MAX_SERIES_ROWS = 100_000
MAX_SERIES_COLUMNS = 2_000
DURATION_RANGE = (0.1, 30.0)  # seconds
FPS_RANGE = (1, 60)
GIF_MIN_DELAY_MS = 20  # browsers play shorter GIF delays at 100 ms
SECONDS_DECIMALS = 3  # durations and holds in whole milliseconds, the clock of APNG and WebP


class MotionError(InputError):
    """A motion value the service cannot use; the message names the value and what is allowed."""


class SeriesError(MotionError):
    """An action-unit series (the body) that cannot be read or used; the message says where."""

    def __init__(self, message: str, allowed: str | None = None) -> None:
        super().__init__(message, field="body", allowed=allowed)


class TooMuchWork(MotionError):
    """A valid request over one of the cost limits above."""


def number(value: object, low: float, high: float, decimals: int, field: str, unit: str = "") -> float:
    """`value` rounded to `decimals` within low..high, or a MotionError naming `field`."""
    try:
        return bounded(value, low, high, decimals, field, unit)
    except InputError as exc:
        raise MotionError(str(exc), field=field, value=value, allowed=exc.allowed) from None
