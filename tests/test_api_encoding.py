"""The model's documents gzip-coded for clients that accept it, and only for them."""

from __future__ import annotations

import gzip
import json

import pytest
from fastapi.testclient import TestClient

from app.api.cache import Body
from app.api.encoding import accepts_gzip, gzipped
from app.model_docs import DOCUMENTS


@pytest.mark.parametrize("header, accepted", [
    ("gzip", True),
    ("gzip, deflate, br, zstd", True),  # what browsers send
    ("x-gzip", True),
    ("GZIP;q=0.5", True),
    ("*", True),
    ("br;q=1, *;q=0.1", True),
    (None, False),
    ("", False),
    ("identity", False),
    ("br, deflate", False),
    ("gzip;q=0", False),
    ("gzip;q=0.000", False),
    ("*;q=0", False),
    ("gzip;q=0, *", False),  # named refusal wins over the wildcard
    ("gzip;q=nonsense", False),
])
def test_accept_encoding_is_read_with_its_weights(header: str | None, accepted: bool) -> None:
    assert accepts_gzip(header) is accepted


@pytest.mark.parametrize("name", sorted(DOCUMENTS))
def test_each_document_decodes_to_the_same_json_under_its_own_etag(client: TestClient, name: str) -> None:
    plain = client.get(f"/v1/{name}", headers={"Accept-Encoding": "identity"})
    coded = client.get(f"/v1/{name}", headers={"Accept-Encoding": "gzip"})
    assert plain.status_code == coded.status_code == 200
    assert "content-encoding" not in plain.headers
    assert coded.headers["content-encoding"] == "gzip"
    # httpx decodes the body; the bytes on the wire are the coded ones
    assert int(coded.headers["content-length"]) < len(plain.content)
    assert coded.json() == plain.json()
    assert coded.headers["etag"] == plain.headers["etag"][:-1] + '-gzip"'
    for response in (plain, coded):
        assert "Accept-Encoding" in response.headers["vary"]


@pytest.mark.parametrize("encoding", ["identity", "gzip"])
def test_each_coding_revalidates_with_its_own_etag_only(client: TestClient, encoding: str) -> None:
    first = client.get("/v1/emotions", headers={"Accept-Encoding": encoding})
    again = client.get("/v1/emotions", headers={"Accept-Encoding": encoding, "If-None-Match": first.headers["etag"]})
    assert again.status_code == 304
    assert again.content == b""
    assert again.headers["etag"] == first.headers["etag"]
    other = "gzip" if encoding == "identity" else "identity"
    crossed = client.get("/v1/emotions", headers={"Accept-Encoding": other, "If-None-Match": first.headers["etag"]})
    assert crossed.status_code == 200  # the other representation is not the one the client holds


def test_the_populations_document_shrinks_to_a_small_fraction() -> None:
    body = Body(json.dumps(DOCUMENTS["populations"]()).encode(), "application/json", "k")
    assert len(gzipped(body).content) < len(body.content) / 10


def test_the_coding_is_deterministic_and_names_no_file_or_time() -> None:
    content = json.dumps(DOCUMENTS["rulesets"]()).encode()
    one, two = gzipped(Body(content, "application/json", "a")), gzipped(Body(content, "application/json", "b"))
    assert one.content == two.content
    assert one.content[3] == 0  # FLG: no FNAME, no FCOMMENT
    assert one.content[4:8] == b"\0\0\0\0"  # MTIME 0
    assert gzip.decompress(one.content) == content


def test_faces_are_not_coded(client: TestClient) -> None:
    r = client.get("/v1/faces.svg?seed=3", headers={"Accept-Encoding": "gzip"})
    assert r.status_code == 200
    assert "content-encoding" not in r.headers
