"""The study pages as a browser receives them: their own scripts only, no framing, no Referer, no CDN."""

from __future__ import annotations

import re

import pytest

from app.studies.pages import ASSETS, STATIC
from tests.studies.flows import SMALL_SPEC, create


@pytest.fixture
def study(client) -> dict:
    return create(client, spec=SMALL_SPEC)


def test_pages_are_served_with_a_strict_policy(client, study: dict) -> None:
    for path in ("/studies/new", f"/studies/{study['id']}", f"/studies/{study['id']}/admin"):
        r = client.get(path)
        assert r.status_code == 200 and r.headers["content-type"] == "text/html; charset=utf-8"
        policy = r.headers["content-security-policy"]
        assert "script-src 'self'" in policy and "frame-ancestors 'none'" in policy and "unsafe" not in policy
        assert r.headers["referrer-policy"] == "no-referrer" and r.headers["x-frame-options"] == "DENY"
        assert r.headers["cache-control"] == "no-store" and "set-cookie" not in r.headers


def test_a_page_of_an_unknown_study_is_a_404_that_still_explains(client) -> None:
    for path in ("/studies/AAAAAAAAAAAAAAAAAAAAAA", "/studies/not-an-id/admin"):
        r = client.get(path)
        assert r.status_code == 404 and "<script" in r.text


@pytest.mark.parametrize("name", list(ASSETS))
def test_assets_are_served_and_refer_to_nothing_outside(client, name: str) -> None:
    r = client.get(f"/studies/assets/{name}")
    assert r.status_code == 200 and r.headers["content-type"] == ASSETS[name]
    assert not re.search(r"https?://", r.text)  # no CDN, no other origin


ICON = '<link rel="icon" href="/static/favicon.svg" type="image/svg+xml">'  # the other pages' icon


def test_pages_load_only_local_files_and_no_inline_script() -> None:
    for page in STATIC.glob("*.html"):
        html = page.read_text(encoding="utf-8").replace(ICON, "")
        sources = re.findall(r'(?:src|href)="([^"]+)"', html)
        assert sources and all(s.startswith("/studies/assets/") for s in sources), page.name
        assert all(name.removeprefix("/studies/assets/") in ASSETS for name in sources)
        assert not re.search(r"<script>|<script [^>]*>[^<]", html) and " style=" not in html, page.name


def test_unknown_assets_are_404(client) -> None:
    assert client.get("/studies/assets/secret.txt").status_code == 404
    assert client.get("/studies/assets/..%2Fmodel.py").status_code == 404


@pytest.mark.parametrize("page", sorted(p.name for p in STATIC.glob("*.html")))
def test_pages_name_their_icon_so_no_browser_asks_for_favicon_ico(client, page: str) -> None:
    assert ICON in (STATIC / page).read_text(encoding="utf-8")
    r = client.get("/static/favicon.svg")
    assert r.status_code == 200 and r.headers["content-type"].startswith("image/svg+xml")
