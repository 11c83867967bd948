"""A ZIP archive written as a stream of byte chunks, with the same bytes on every run.

zipfile writes into a write-only buffer that hands its bytes over after each member, so the
archive is never in memory at once: at most one member and its compressed form are. On a
non-seekable output zipfile puts each member's sizes in a data descriptor after its data,
which every unzip tool reads.

Determinism: fixed timestamp (1980-01-01, the earliest ZIP can store), fixed permissions and
creator system, members in the order given, fixed compression level (the deflate bytes
depend on zlib, which is part of the pinned environment).
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Iterable, Iterator

FIXED_TIME = (1980, 1, 1, 0, 0, 0)
# Already-compressed formats gain nothing from deflate, so they are deflated at level 0 (no
# compression, almost no CPU) rather than stored: a stored member written to a stream needs its
# sizes in a data descriptor, which streaming readers (Java's ZipInputStream) refuse.
UNCOMPRESSED_SUFFIXES = (".png", ".jpg", ".jpeg", ".gif", ".webp", ".zip", ".gz")


class ChunkBuffer(io.RawIOBase):
    """Write-only, non-seekable sink: collects writes until `take` hands them over."""

    def __init__(self) -> None:
        super().__init__()
        self._chunks: list[bytes] = []
        self._offset = 0

    def writable(self) -> bool:
        return True

    def write(self, data: bytes) -> int:  # type: ignore[override]
        chunk = bytes(data)
        self._chunks.append(chunk)
        self._offset += len(chunk)
        return len(chunk)

    def tell(self) -> int:
        # zipfile records member offsets from tell(); seek stays unsupported.
        return self._offset

    def take(self) -> bytes:
        data = b"".join(self._chunks)
        self._chunks.clear()
        return data


def member_info(name: str) -> zipfile.ZipInfo:
    info = zipfile.ZipInfo(name, date_time=FIXED_TIME)
    info.create_system = 3  # Unix, whatever the host, so the header bytes do not vary
    info.external_attr = 0o100644 << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    return info


def stream_members(members: Iterable[tuple[str, bytes]], compresslevel: int = 6,
                   plain: tuple[str, ...] = ()) -> Iterator[bytes]:
    """ZIP bytes for (name, data) members, pulled from `members` one at a time; members whose
    names start with one of `plain` are deflated at level 0 too (files padded to one length,
    whose compressed sizes would tell them apart again)."""
    sink = ChunkBuffer()
    with zipfile.ZipFile(sink, mode="w") as archive:
        for name, data in members:
            info = member_info(name)
            level = 0 if name.lower().endswith(UNCOMPRESSED_SUFFIXES) or name.startswith(plain) else compresslevel
            archive.writestr(info, data, compresslevel=level)
            chunk = sink.take()
            if chunk:
                yield chunk
    tail = sink.take()  # the central directory, written on close
    if tail:
        yield tail
