"""Settings from environment variables, and start-up refusing values it cannot use."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.config import ConfigError, Settings, documented_variables, load_settings

DOCS = Path(__file__).resolve().parent.parent / "docs" / "api.md"


def test_defaults() -> None:
    assert load_settings({}) == Settings()
    assert Settings().cors_origins == ("*",) and Settings().max_query_bytes == 2048


def test_every_variable() -> None:
    s = load_settings({
        "FACESTIM_HOST": "0.0.0.0", "FACESTIM_PORT": "9000", "FACESTIM_WORKERS": "4",
        "FACESTIM_CACHE_BYTES": "64m", "FACESTIM_CORS_ORIGINS": "https://a.example, https://b.example",
        "FACESTIM_MAX_QUERY_BYTES": "4096", "FACESTIM_MAX_BODY_BYTES": "1k", "FACESTIM_MAX_ZIP_IMAGES": "10",
        "FACESTIM_UNVERSIONED_MAX_AGE": "60", "FACESTIM_LOG_LEVEL": "DEBUG",
    })
    assert (s.host, s.port, s.workers, s.cache_bytes) == ("0.0.0.0", 9000, 4, 64 * 1024**2)
    assert s.cors_origins == ("https://a.example", "https://b.example")
    assert (s.max_query_bytes, s.max_body_bytes, s.max_zip_images, s.unversioned_max_age) == (4096, 1024, 10, 60)
    assert s.log_level == "debug"
    assert load_settings({"FACESTIM_CORS_ORIGINS": ""}).cors_origins == ()


@pytest.mark.parametrize(("name", "value"), [
    ("FACESTIM_PORT", "http"), ("FACESTIM_PORT", "70000"), ("FACESTIM_WORKERS", "0"),
    ("FACESTIM_CACHE_BYTES", "lots"), ("FACESTIM_CACHE_BYTES", "-1"), ("FACESTIM_MAX_QUERY_BYTES", "10"),
    ("FACESTIM_CORS_ORIGINS", "evil.example"), ("FACESTIM_LOG_LEVEL", "loud"), ("FACESTIM_WORKERS", "2k"),
])
def test_bad_values_name_the_variable(name: str, value: str) -> None:
    with pytest.raises(ConfigError, match=name):
        load_settings({name: value})


def test_docs_list_every_variable() -> None:
    text = DOCS.read_text(encoding="utf-8")
    for name, default in documented_variables():
        assert f"`{name}`" in text, name
