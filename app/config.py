"""Service settings, read once from environment variables.

Every variable is optional; docs/api.md lists them with their defaults. A value that cannot
be used stops the service at start-up with a message naming the variable, rather than
running with a setting nobody asked for.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from functools import lru_cache

LOG_LEVELS = ("critical", "error", "warning", "info", "debug", "trace")


class ConfigError(ValueError):
    """An environment variable holds a value the service cannot use."""


@dataclass(frozen=True)
class Settings:
    host: str = "127.0.0.1"
    port: int = 8000
    workers: int = 1
    cache_bytes: int = 256 * 1024 * 1024  # per worker process
    cors_origins: tuple[str, ...] = ("*",)
    max_query_bytes: int = 2048
    max_body_bytes: int = 8 * 1024 * 1024
    max_zip_images: int = 5000
    render_threads: int = 2  # cold renders at once per worker
    unversioned_max_age: int = 3600
    log_level: str = "info"
    data_dir: str = "data"  # the generated secret (and the studies database) live here
    secret: str | None = field(default=None, repr=False)  # FACESTIM_SECRET; None: generated into data_dir
    public_url: str | None = None  # the service as participants reach it; None: each request's own address
    trust_proxy: bool = False  # read Forwarded / X-Forwarded-* (only behind a proxy that sets them)
    access_log: bool = False  # one JSON line per request on stderr (app/api/access_log.py)
    keep_alive_s: int = 5  # an idle keep-alive connection is closed after this
    header_timeout_s: int = 10  # a request's headers must arrive within this (408 beyond)
    body_timeout_s: int = 30  # its body within this of the headers (408 beyond)
    max_header_bytes: int = 16 * 1024  # request line and headers (431 beyond)
    max_export_pixels: int = 2**30  # images x pixels of one ZIP export (422 beyond): 4,096 faces at 512 px
    exports_per_worker: int = 1  # ZIP exports rendered at once per worker (503 with Retry-After beyond)
    max_analysis_cells: int = 5_000_000  # answer rows x (age groups + 1) of one analysis (422 beyond)
    max_answer_rows: int = 40_000  # answer rows of one analysis, about a second of CPU (422 beyond)
    max_form_items: int = 4_000  # items over all versions of one form set, about a second (422 beyond)
    # FACESTIM_DATABASE_URL (may hold a password, hence repr=False); None: SQLite in data_dir
    database_url: str | None = field(default=None, repr=False)


# variable -> (field, lowest and highest allowed value)
_INT_VARS: dict[str, tuple[str, int, int]] = {
    "FACESTIM_PORT": ("port", 1, 65535),
    "FACESTIM_WORKERS": ("workers", 1, 64),
    "FACESTIM_CACHE_BYTES": ("cache_bytes", 0, 2**40),
    "FACESTIM_MAX_QUERY_BYTES": ("max_query_bytes", 256, 65536),
    "FACESTIM_MAX_BODY_BYTES": ("max_body_bytes", 1024, 2**31),
    "FACESTIM_MAX_ZIP_IMAGES": ("max_zip_images", 1, 10**6),
    "FACESTIM_RENDER_THREADS": ("render_threads", 1, 64),
    "FACESTIM_UNVERSIONED_MAX_AGE": ("unversioned_max_age", 0, 31536000),
    "FACESTIM_KEEP_ALIVE_S": ("keep_alive_s", 1, 3600),
    "FACESTIM_HEADER_TIMEOUT_S": ("header_timeout_s", 1, 3600),
    "FACESTIM_BODY_TIMEOUT_S": ("body_timeout_s", 1, 3600),
    "FACESTIM_MAX_HEADER_BYTES": ("max_header_bytes", 1024, 1024 * 1024),
    "FACESTIM_MAX_EXPORT_PIXELS": ("max_export_pixels", 1024, 2**40),
    "FACESTIM_EXPORTS_PER_WORKER": ("exports_per_worker", 1, 64),
    "FACESTIM_MAX_ANALYSIS_CELLS": ("max_analysis_cells", 1000, 10**10),
    "FACESTIM_MAX_ANSWER_ROWS": ("max_answer_rows", 100, 10**8),
    "FACESTIM_MAX_FORM_ITEMS": ("max_form_items", 100, 10**7),
}
_UNITS = {"k": 1024, "m": 1024**2, "g": 1024**3}


def _integer(name: str, text: str, low: int, high: int) -> int:
    raw = text.strip().lower().replace("_", "")
    scale = 1
    if raw[-1:] in _UNITS and name.endswith("_BYTES"):
        raw, scale = raw[:-1], _UNITS[raw[-1]]
    if not raw.isdigit():
        raise ConfigError(f"{name}={text!r} is not an integer; allowed: {low}..{high}"
                          + (" (suffix k, m or g for KiB, MiB, GiB)" if name.endswith("_BYTES") else ""))
    value = int(raw) * scale
    if not low <= value <= high:
        raise ConfigError(f"{name}={text!r} is out of range; allowed: {low}..{high}")
    return value


def _origins(text: str) -> tuple[str, ...]:
    items = tuple(o.strip() for o in text.split(",") if o.strip())
    for origin in items:
        if origin != "*" and not origin.startswith(("http://", "https://")):
            raise ConfigError(f"FACESTIM_CORS_ORIGINS has {origin!r}; allowed: '*', or origins such as "
                              "https://games.example.org, comma-separated (empty: no CORS headers)")
    return items


_PUBLIC_URL = re.compile(r"https?://[A-Za-z0-9.-]+(:[0-9]{1,5})?(/[A-Za-z0-9._~%!$&'()*+,;=:@/-]*)?")
_BOOLEANS = {"1": True, "true": True, "yes": True, "on": True, "0": False, "false": False, "no": False, "off": False}


def _public_url(text: str) -> str:
    url = text.strip().rstrip("/")
    if len(url) > 512 or not _PUBLIC_URL.fullmatch(url):
        raise ConfigError(f"FACESTIM_PUBLIC_URL={text!r}; allowed: an http(s) URL of at most 512 characters with "
                          "no query or fragment, e.g. https://faces.example.org or https://lab.example.org/facestim")
    return url


def _boolean(name: str, text: str) -> bool:
    key = text.strip().lower()
    if key not in _BOOLEANS:
        raise ConfigError(f"{name}={text!r}; allowed: 1, true, yes, on, 0, false, no, off")
    return _BOOLEANS[key]
DATABASE_SCHEMES = ("sqlite", "postgresql", "postgres", "postgresql+psycopg")


def _database_url(text: str) -> str:
    scheme = text.partition("://")[0].lower()
    if "://" not in text or scheme not in DATABASE_SCHEMES:
        raise ConfigError("FACESTIM_DATABASE_URL must name a SQLite or PostgreSQL database; allowed: "
                          "sqlite:///path/studies.db or postgresql://user:password@host:5432/name")
    return text


def load_settings(env: Mapping[str, str] | None = None) -> Settings:
    """Settings from `env` (default: the process environment)."""
    env = dict(os.environ if env is None else env)
    values: dict[str, object] = {}
    for name, (attr, low, high) in _INT_VARS.items():
        if env.get(name, "").strip():
            values[attr] = _integer(name, env[name], low, high)
    if env.get("FACESTIM_HOST", "").strip():
        values["host"] = env["FACESTIM_HOST"].strip()
    if "FACESTIM_CORS_ORIGINS" in env:
        values["cors_origins"] = _origins(env["FACESTIM_CORS_ORIGINS"])
    if env.get("FACESTIM_LOG_LEVEL", "").strip():
        level = env["FACESTIM_LOG_LEVEL"].strip().lower()
        if level not in LOG_LEVELS:
            raise ConfigError(f"FACESTIM_LOG_LEVEL={env['FACESTIM_LOG_LEVEL']!r}; allowed: {', '.join(LOG_LEVELS)}")
        values["log_level"] = level
    if env.get("FACESTIM_DATA_DIR", "").strip():
        values["data_dir"] = env["FACESTIM_DATA_DIR"].strip()
    if env.get("FACESTIM_SECRET", "").strip():
        values["secret"] = env["FACESTIM_SECRET"].strip()
    if env.get("FACESTIM_PUBLIC_URL", "").strip():
        values["public_url"] = _public_url(env["FACESTIM_PUBLIC_URL"])
    for name, attr in (("FACESTIM_TRUST_PROXY", "trust_proxy"), ("FACESTIM_ACCESS_LOG", "access_log")):
        if env.get(name, "").strip():
            values[attr] = _boolean(name, env[name])
    if env.get("FACESTIM_DATABASE_URL", "").strip():
        values["database_url"] = _database_url(env["FACESTIM_DATABASE_URL"].strip())
    return Settings(**values)  # type: ignore[arg-type]


def documented_variables() -> list[tuple[str, str]]:
    """(variable, default) pairs, in the order docs/api.md lists them."""
    defaults = {f.name: f.default for f in fields(Settings)}
    names = {"host": "FACESTIM_HOST", "cors_origins": "FACESTIM_CORS_ORIGINS", "log_level": "FACESTIM_LOG_LEVEL",
             "data_dir": "FACESTIM_DATA_DIR", "secret": "FACESTIM_SECRET", "public_url": "FACESTIM_PUBLIC_URL",
             "trust_proxy": "FACESTIM_TRUST_PROXY", "access_log": "FACESTIM_ACCESS_LOG",
             "database_url": "FACESTIM_DATABASE_URL", **{attr: var for var, (attr, _, _) in _INT_VARS.items()}}
    unset = {"secret": "generated", "database_url": "SQLite in FACESTIM_DATA_DIR", "public_url": "unset"}
    out = []
    for attr, default in defaults.items():
        shown = ",".join(default) if isinstance(default, tuple) else unset[attr] if default is None else str(default)
        out.append((names[attr], shown))
    return out


@lru_cache(maxsize=1)
def settings() -> Settings:
    return load_settings()
