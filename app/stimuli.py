"""Opaque stimulus tokens: a face's parameters sealed so that whoever sees the URL learns nothing.

A participant in a recognition study, or the player of a training game, sees the image's URL
in the browser's developer tools. A readable URL (`?emotion=fear&intensity=75`) would give the
answer away, and so would a key that anyone could recompute from the documented canonical
form. So the participant-facing side addresses a face by a token:

    token = base64url(AES-SIV(key, padded canonical query, associated data = kind))

* Deterministic: AES-SIV (RFC 5297) is a deterministic authenticated cipher, so the same face
  always has the same token and URL, and caches and CDNs work. Encrypting equal plaintexts
  to equal ciphertexts is exactly what is wanted here, and SIV is built to be safe that way.
* Stateless: any worker or replica holding the secret opens any token; nothing is stored.
* Not forgeable: a changed byte fails authentication, so no token names parameters the
  service did not seal.
* Not invertible without the secret, and blind to lengths: the plaintext is padded to a
  multiple of PAD_BYTES, so every face whose canonical query is shorter than that (every
  face of a form set, whatever its emotion or intensity) has a token of the same length.
* Bound to a kind: a token sealed for one purpose ("stimulus.png" and "stimulus.svg", the
  image route in that format; "answer", a game's answer check) does not open as another, so a
  study's stimulus tokens cannot be fed to an answer-checking route, and a PNG stimulus does
  not open as SVG, whose markup is readable (its paths alone tell most emotions apart).
  Stimulus tokens sealed before the format was bound (associated data "facestim/token/1:
  stimulus") still open, as PNG only: the format participants are shown by default.

Keys are derived from the server secret with HKDF-SHA256, one per use (the cipher, and the
ETags of opaque responses, which must not be the public canonical key either). The library
is `cryptography`; nothing here implements a primitive.
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import hmac

from cryptography.exceptions import InvalidTag
from cryptography.hazmat.primitives import hashes
from cryptography.hazmat.primitives.ciphers.aead import AESSIV
from cryptography.hazmat.primitives.kdf.hkdf import HKDF

from app.errors import InputError

PAD_BYTES = 256
STIMULUS_KINDS = {"png": "stimulus.png", "svg": "stimulus.svg"}
KINDS = (*STIMULUS_KINDS.values(), "answer")
MAX_TOKEN_CHARS = 4096  # a query of at most 2 kB sealed and encoded, with room to spare
MIN_SECRET_BYTES = 32
_AD_PREFIX = b"facestim/token/2:"
# Tokens of the first scheme, where the kind did not name a format: what each still opens as.
_LEGACY = {"stimulus.png": b"facestim/token/1:stimulus", "answer": b"facestim/token/1:answer"}


class InvalidToken(InputError):
    """A token that does not open: malformed, tampered with, sealed with another secret or for
    another kind. Deliberately says no more than that."""

    def __init__(self, detail: str = "the token is not valid for this service") -> None:
        super().__init__(detail, field="token", allowed="a token from this service's exports")


def _derive(secret: bytes, info: bytes, length: int) -> bytes:
    return HKDF(algorithm=hashes.SHA256(), length=length, salt=None, info=info).derive(secret)


def _b64encode(data: bytes) -> str:
    return base64.urlsafe_b64encode(data).rstrip(b"=").decode("ascii")


def _b64decode(text: str) -> bytes:
    if not text or len(text) > MAX_TOKEN_CHARS or not text.isascii():
        raise InvalidToken()
    try:
        return base64.urlsafe_b64decode(text + "=" * (-len(text) % 4))
    except (binascii.Error, ValueError):
        raise InvalidToken() from None


def _pad(data: bytes, length: int = 0) -> bytes:
    # Queries are percent-encoded ASCII and never hold NUL, so NUL padding is unambiguous.
    if b"\x00" in data:
        raise ValueError("a sealed query must not contain NUL bytes")
    data += b"\x00" * max(0, length - len(data))
    return data + b"\x00" * (-len(data) % PAD_BYTES or (PAD_BYTES if not data else 0))


class Tokens:
    """Seals and opens tokens with one server secret (at least MIN_SECRET_BYTES bytes)."""

    def __init__(self, secret: bytes) -> None:
        if len(secret) < MIN_SECRET_BYTES:
            raise ValueError(f"the secret is {len(secret)} bytes long; allowed: at least {MIN_SECRET_BYTES}")
        self._cipher = AESSIV(_derive(secret, b"facestim aes-siv", 64))
        self._etag_key = _derive(secret, b"facestim etag", 32)

    def seal(self, kind: str, query: str, length: int = 0) -> str:
        """The token of a canonical query for one kind of use, its query padded to at least `length`
        bytes: faces shown together are sealed at their longest query's length, so that no token is
        longer for the longer name of an emotion (a query that crosses a PAD_BYTES boundary would)."""
        return _b64encode(self._cipher.encrypt(_pad(query.encode("ascii"), length), [_ad(kind)]))

    def open(self, kind: str, token: str) -> str:
        """The canonical query a token was sealed from; InvalidToken for anything else."""
        data = _b64decode(token)
        if len(data) < 16 + PAD_BYTES or (len(data) - 16) % PAD_BYTES:
            raise InvalidToken()
        for ad in (_ad(kind), *((_LEGACY[kind],) if kind in _LEGACY else ())):
            try:
                plain = self._cipher.decrypt(data, [ad])
            except InvalidTag:
                continue
            return plain.rstrip(b"\x00").decode("ascii")
        raise InvalidToken()

    def etag(self, key: str) -> str:
        """An ETag for an opaque response: keyed with the secret, so it cannot be inverted
        into parameters the way a public canonical key can by guessing."""
        return hmac.new(self._etag_key, key.encode("ascii"), hashlib.sha256).hexdigest()[:32]


def _ad(kind: str) -> bytes:
    if kind not in KINDS:
        raise ValueError(f"unknown token kind {kind!r}; allowed: {', '.join(KINDS)}")
    return _AD_PREFIX + kind.encode("ascii")
