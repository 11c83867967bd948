"""Opaque tokens: deterministic, bound to secret and kind, blind to the sealed query's length."""

from __future__ import annotations

import base64
import os
import stat
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.secret import SecretError, load_secret
from app.stimuli import PAD_BYTES, InvalidToken, Tokens

SECRET = b"s" * 32
QUERY = "emotion=fear&intensity=75&seed=7&population=naw-18-25&ruleset=refined&size=512"


@pytest.fixture(scope="module")
def tokens() -> Tokens:
    return Tokens(SECRET)


def test_round_trip_and_determinism(tokens: Tokens) -> None:
    token = tokens.seal("stimulus.png", QUERY)
    assert token == tokens.seal("stimulus.png", QUERY) == Tokens(SECRET).seal("stimulus.png", QUERY)
    assert tokens.open("stimulus.png", token) == QUERY


@pytest.mark.parametrize("word", ["fear", "75", "seed", "emotion", "intensity"])
def test_tokens_say_nothing_readable(tokens: Tokens, word: str) -> None:
    assert word not in tokens.seal("stimulus.png", QUERY)
    assert word not in base64.urlsafe_b64decode(tokens.seal("stimulus.png", QUERY) + "==").decode("latin-1")


def test_equal_lengths_whatever_the_answer(tokens: Tokens) -> None:
    queries = [f"emotion={e}&intensity={i}&seed=7" for e in ("fear", "happiness", "neutral") for i in (0, 5, 100)]
    assert len({len(tokens.seal("stimulus.png", q)) for q in queries}) == 1


def test_another_secret_or_kind_does_not_open(tokens: Tokens) -> None:
    token = tokens.seal("stimulus.png", QUERY)
    with pytest.raises(InvalidToken):
        Tokens(b"t" * 32).open("stimulus.png", token)
    with pytest.raises(InvalidToken):
        tokens.open("answer", token)


@pytest.mark.parametrize(("sealed", "opened"), [("stimulus.png", "stimulus.svg"), ("stimulus.svg", "stimulus.png"),
                                              ("stimulus.png", "answer"), ("answer", "stimulus.png")])
def test_a_token_opens_only_as_its_own_kind_and_format(tokens: Tokens, sealed: str, opened: str) -> None:
    # An SVG's markup is readable (its paths tell emotions apart): a PNG's token must not open as SVG.
    with pytest.raises(InvalidToken):
        tokens.open(opened, tokens.seal(sealed, QUERY))


def _legacy(kind: str, query: str) -> str:
    """A token of the first scheme (its kind named no format), sealed as it was sealed."""
    from cryptography.hazmat.primitives.ciphers.aead import AESSIV

    from app.stimuli import _derive, _pad

    cipher = AESSIV(_derive(SECRET, b"facestim aes-siv", 64))
    raw = cipher.encrypt(_pad(query.encode()), [b"facestim/token/1:" + kind.encode()])
    return base64.urlsafe_b64encode(raw).rstrip(b"=").decode()


def test_tokens_of_the_first_scheme_open_as_png_only(tokens: Tokens) -> None:
    old = _legacy("stimulus", QUERY)
    assert tokens.open("stimulus.png", old) == QUERY
    with pytest.raises(InvalidToken):
        tokens.open("stimulus.svg", old)
    assert tokens.open("answer", _legacy("answer", QUERY)) == QUERY
    assert tokens.seal("stimulus.png", QUERY) != old


@given(st.integers(min_value=0, max_value=300), st.integers(min_value=0, max_value=255))
def test_any_tampered_byte_is_refused(position: int, value: int) -> None:
    tokens = Tokens(SECRET)
    raw = bytearray(base64.urlsafe_b64decode(tokens.seal("stimulus.png", QUERY) + "=="))
    position %= len(raw)
    if raw[position] == value:
        return
    raw[position] = value
    forged = base64.urlsafe_b64encode(bytes(raw)).rstrip(b"=").decode()
    with pytest.raises(InvalidToken):
        tokens.open("stimulus.png", forged)


@pytest.mark.parametrize("token", ["", "x", "!!!!", "a" * 5000, "é" * 10, "AAAA" * 68])
def test_malformed_tokens(tokens: Tokens, token: str) -> None:
    with pytest.raises(InvalidToken):
        tokens.open("stimulus.png", token)


def test_long_queries_take_the_next_bucket(tokens: Tokens) -> None:
    short, long = tokens.seal("stimulus.png", "a" * 10), tokens.seal("stimulus.png", "a" * (PAD_BYTES + 1))
    assert len(long) > len(short)


def test_short_secrets_are_refused() -> None:
    with pytest.raises(ValueError, match="at least 32"):
        Tokens(b"short")


def test_etags_are_keyed(tokens: Tokens) -> None:
    assert tokens.etag("abc") == tokens.etag("abc") != Tokens(b"t" * 32).etag("abc")
    assert len(tokens.etag("abc")) == 32 and "abc" not in tokens.etag("abc")


def test_secret_generated_once_and_kept(tmp_path: Path) -> None:
    first = load_secret(None, tmp_path / "data")
    assert load_secret(None, tmp_path / "data") == first and len(first) >= 32
    assert stat.S_IMODE(os.stat(tmp_path / "data" / "secret").st_mode) == 0o600


def test_configured_secret_wins(tmp_path: Path) -> None:
    assert load_secret("c" * 40, tmp_path) == b"c" * 40
    assert not (tmp_path / "secret").exists()
    with pytest.raises(SecretError, match="at least 32"):
        load_secret("short", tmp_path)


def test_unreadable_secret_file_names_it(tmp_path: Path) -> None:
    (tmp_path / "secret").write_bytes(b"tiny")
    with pytest.raises(SecretError, match="secret"):
        load_secret(None, tmp_path)


@given(short=st.text("abcdefgh=&", min_size=1, max_size=600), long=st.text("abcdefgh=&", min_size=1, max_size=600))
def test_queries_sealed_at_one_length_have_tokens_of_one_length(short: str, long: str) -> None:
    tokens = Tokens(SECRET)
    width = max(len(short), len(long))
    sealed = [tokens.seal("answer", q, width) for q in (short, long)]
    assert len(sealed[0]) == len(sealed[1]) and [tokens.open("answer", t) for t in sealed] == [short, long]
