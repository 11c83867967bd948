"""What a face's bytes depend on besides its parameters, and the cache keys built from it.

A key names the bytes: SHA-256 over the canonical parameters together with the model
version (package version, rule set versions, a hash of every data file the model loads)
and the versions of the libraries that turn numbers into bytes. Editing a norm or a rule,
or upgrading NumPy, SciPy, Skia, Pillow or zlib, changes every key, so a cache or CDN never
serves old bytes under a new meaning. Everything here is computed once per process.
"""

from __future__ import annotations

import hashlib
import json
import platform
import zlib
from functools import lru_cache
from importlib import metadata
from typing import Any

from app import __version__
from app.grammar.actions import rulesets
from app.grammar.norms import DATA_DIR

KEY_LENGTH = 32  # hex characters: 128 bits
# The libraries whose output ends up in the bytes: coordinates (NumPy, SciPy's sparse
# product), rasterization (Skia), PNG encoding (Pillow, zlib).
BYTE_SHAPING = ("numpy", "scipy", "skia-python", "pillow")


_CANONICAL = json.JSONEncoder(sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def canonical_json(value: Any) -> str:
    """One text per value: sorted keys, no whitespace, UTF-8 kept."""
    return _CANONICAL.encode(value)


def _data_hash() -> str:
    digest = hashlib.sha256()
    for path in sorted(p for p in DATA_DIR.iterdir() if p.is_file()):
        digest.update(path.name.encode("utf-8") + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


@lru_cache(maxsize=1)
def model_version() -> dict[str, Any]:
    rs = rulesets()
    return {
        "package": __version__,
        "rulesets": {r.id: r.version for r in rs.rulesets.values()},
        "default_ruleset": rs.default,
        "data_sha256": _data_hash(),
    }


@lru_cache(maxsize=1)
def library_versions() -> dict[str, str]:
    out = {name: metadata.version(name) for name in BYTE_SHAPING}
    out["zlib"] = zlib.ZLIB_RUNTIME_VERSION
    out["python"] = ".".join(platform.python_version_tuple()[:2])
    return out


@lru_cache(maxsize=1)
def versions() -> dict[str, Any]:
    return {"model": model_version(), "libraries": library_versions()}


@lru_cache(maxsize=1)
def _version_token() -> str:
    return hashlib.sha256(canonical_json(versions()).encode("utf-8")).hexdigest()


def model_key() -> str:
    """The hash of `versions()` that every key includes (answered at /version)."""
    return _version_token()


@lru_cache(maxsize=1)
def model_document() -> dict[str, Any]:
    """What drew the faces, as GET /version reports it: the package, the model key, the model and
    the libraries that shape the bytes. A researcher cites it with a stimulus set, and a study
    keeps it to tell whether the service still draws what its participants were shown."""
    return {"package": __version__, "model_key": model_key(), "model": model_version(),
            "libraries": library_versions()}


def make_key(kind: str, canonical: dict[str, Any]) -> str:
    """The key (and strong ETag value) of a canonical request of one kind ("face", ...)."""
    # canonical_json({"kind": kind, "params": canonical, "versions": token}), the keys in their
    # sorted order, without encoding the two fixed strings again for every request.
    payload = f'{{"kind":{canonical_json(kind)},"params":{canonical_json(canonical)},"versions":"{_version_token()}"}}'
    return hashlib.sha256(payload.encode("utf-8")).hexdigest()[:KEY_LENGTH]


def content_key(body: bytes) -> str:
    """The key of a response that depends on nothing but its own bytes (catalogues)."""
    return hashlib.sha256(body).hexdigest()[:KEY_LENGTH]
