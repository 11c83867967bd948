"""The pages in a real browser: they load, stay on this machine, work, and pass axe-core.

Screenshots of every page (desktop and phone) are written to the artefacts folder.
"""

from __future__ import annotations

import re
from urllib.parse import parse_qs, urlsplit

import pytest

from app.api.openapi import document
from app.forms.vocabulary import ANSWER_CHOICES
from app.web.pages import PAGES, STATIC

READY = {"/": ".gallery img", "/play": "#au-27", "/game": "#start", "/docs": ".opblock"}
IMAGES = {"/": ".gallery img", "/play": "#face"}
PHONE = (390, 844)


@pytest.fixture
def desktop(browser):
    browser.viewport(1280, 900)
    return browser


def _overflow(page) -> int:
    """How far the page is wider than the phone's screen. Not window.innerWidth: a phone zooms out to
    show a page wider than its screen, so innerWidth grows with the page."""
    return page.js("return document.documentElement.scrollWidth") - PHONE[0]


def _open(browser, server: str, path: str):
    bare = path.split("?")[0]
    page = browser.open(server + path, ready=READY[bare])
    if bare in IMAGES:
        page.wait(lambda: page.images_loaded(IMAGES[bare]), f"the images of {path}")
    return page


# -- over HTTP ---------------------------------------------------------------------------------

@pytest.mark.parametrize("path", list(PAGES))
def test_pages_are_served_with_a_same_origin_policy(client, path: str) -> None:
    r = client.get(path + "?anything=kept-for-the-script")
    assert r.status_code == 200 and r.headers["content-type"] == "text/html; charset=utf-8"
    assert "default-src 'self'" in r.headers["content-security-policy"]
    assert r.headers["cache-control"] == "no-cache"


@pytest.mark.parametrize("path", ["/static/site.css", "/static/js/play.js", "/vendor/swagger-ui/swagger-ui-bundle.js",
                                  "/vendor/jspsych/jspsych.js"])
def test_assets_are_served_and_revalidated(client, path: str) -> None:
    r = client.get(path)
    assert r.status_code == 200 and r.headers["cache-control"] == "no-cache"
    assert client.get(path, headers={"If-None-Match": r.headers["etag"]}).status_code == 304


README = (STATIC.parent.parent.parent / "README.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("path", re.findall(r"^- `(/[^`]*)`", README, re.MULTILINE))
def test_every_address_the_readme_lists_is_served(client, path: str) -> None:
    assert client.get(path).status_code == 200


@pytest.mark.parametrize("name", sorted(p.name for p in STATIC.rglob("*") if p.suffix in (".html", ".js", ".css")))
def test_our_pages_name_no_other_host(name: str) -> None:
    text = next(STATIC.rglob(name)).read_text(encoding="utf-8")
    assert not re.search(r"""(src|href|url)\s*[=(]\s*["']?(https?:)?//""", text), name


# -- in the browser ------------------------------------------------------------------------------

@pytest.mark.parametrize("path", list(PAGES))
def test_pages_load_without_errors_or_foreign_requests(desktop, server: str, artefacts, path: str) -> None:
    page = _open(desktop, server, path)
    assert page.console_errors() == []
    assert page.foreign_requests() == []
    assert any(u.startswith(server) for u in page.requested())
    name = path.strip("/") or "home"
    page.screenshot(artefacts, name)


@pytest.mark.parametrize("path", list(PAGES))
def test_axe_finds_no_serious_violations(desktop, server: str, path: str) -> None:
    page = _open(desktop, server, path)
    if path == "/play":
        page.js("document.getElementById('aus-panel').open = true; document.getElementById('manifest').open = true;")
        page.wait(lambda: page.find_all("#manifest-body table"), "the manifest")
    assert page.axe() == []


@pytest.mark.parametrize("path", list(PAGES))
def test_pages_fit_a_phone(browser, server: str, artefacts, path: str) -> None:
    browser.viewport(*PHONE, mobile=True)
    try:
        page = _open(browser, server, path)
        overflow = _overflow(page)
        assert overflow <= 1, f"{path} is {overflow}px wider than a phone's screen"
        page.screenshot(artefacts, f"phone-{path.strip('/') or 'home'}")
    finally:
        browser.viewport(1280, 900)


def test_home_shows_seven_emotions_of_one_person(desktop, server: str) -> None:
    page = _open(desktop, server, "/")
    sources = [img.get_attribute("src") for img in page.find_all(".gallery img")]
    seeds = {parse_qs(urlsplit(s).query)["seed"][0] for s in sources}
    assert len(sources) == 7 and len(seeds) == 1
    assert {parse_qs(urlsplit(s).query)["emotion"][0] for s in sources} == set(ANSWER_CHOICES)
    page.find("#another").click()
    page.wait(lambda: page.find("#seed").text not in seeds, "another person")
    page.wait(lambda: page.images_loaded(".gallery img"), "the new faces")


def _query(page) -> dict[str, list[str]]:
    return parse_qs(urlsplit(page.driver.current_url).query)


def test_moving_a_slider_changes_the_url_and_the_face(desktop, server: str) -> None:
    from selenium.webdriver.common.keys import Keys

    page = _open(desktop, server, "/play")
    before_src, before_request = page.find("#face").get_attribute("src"), page.find("#face").get_attribute("data-request")
    assert _query(page)["intensity"] == ["100"]
    page.find("#intensity").send_keys(*[Keys.ARROW_LEFT] * 40)
    page.wait(lambda: _query(page).get("intensity") == ["60"], "intensity=60 in the page URL")
    page.wait(lambda: "intensity=60&" in page.find("#face").get_attribute("data-request")
              and page.images_loaded("#face"), "the face at intensity 60")
    request = page.find("#face").get_attribute("data-request")
    assert request != before_request and page.find("#face").get_attribute("src") != before_src
    assert page.find("#request-code").text == f"{server}/v1/faces.svg?{request.split('?', 1)[1]}"
    assert page.find("#curl").text == f"curl -o face.svg '{page.find('#request-code').text}'"
    assert page.find("#download").get_attribute("href") == page.find("#request-code").text
    assert page.console_errors() == [] and page.foreign_requests() == []


def test_action_units_carry_their_facs_names_and_reach_the_request(desktop, server: str) -> None:
    from selenium.webdriver.support.ui import Select

    page = _open(desktop, server, "/play?emotion=neutral&seed=3")
    labels = {label.get_attribute("for"): " ".join(label.get_attribute("textContent").split())
              for label in page.find_all(".au label")}
    assert labels["au-1"] == "AU 1 Inner Brow Raiser" and len(labels) == 17
    page.find("#aus-panel summary").click()
    Select(page.find("#au-12-letter")).select_by_value("C")
    page.wait(lambda: _query(page).get("aus") == ["12:60"], "aus=12:60 in the page URL")
    assert page.find("#au-12").get_attribute("value") == "60"
    page.wait(lambda: "aus=12%3A60" in (page.find("#face").get_attribute("data-request") or ""), "the face with AU 12")
    summary = page.find("#manifest summary")
    page.js("arguments[0].scrollIntoView({block: 'center'})", summary)
    summary.click()
    # Read the cells in one script: the panel is rebuilt whenever a newer face arrives.
    cells = lambda: page.js("return [...document.querySelectorAll('#manifest-body td')].map(t => t.textContent)")
    page.wait(lambda: cells()[:3] == ["12", "Lip Corner Puller", "60%"], "AU 12 at 60% in the manifest")


def test_a_link_reproduces_the_controls(desktop, server: str) -> None:
    link = "/play?emotion=fear&aus=1:60&variant=random&intensity=40&seed=9&ruleset=paper&background=transparent&format=png"
    page = desktop.open(server + link, ready="#au-27")
    page.wait(lambda: page.images_loaded("#face"), "the face")
    values = {name: page.find(f"#{name}").get_attribute("value") for name in ("emotion", "intensity", "seed", "format")}
    assert values == {"emotion": "fear", "intensity": "40", "seed": "9", "format": "png"}
    assert page.find("#variant").get_attribute("value") == "random" and page.find("#transparent").is_selected()
    request = page.find("#request-code").text
    assert request == (f"{server}/v1/faces.png?emotion=fear&aus=1%3A60&variant=random&intensity=40&seed=9"
                       "&ruleset=paper&background=transparent")
    assert urlsplit(page.driver.current_url).query == urlsplit(link).query.replace("1:60", "1%3A60")


def test_a_bad_value_shows_the_problem(desktop, server: str) -> None:
    page = desktop.open(server + "/play?emotion=happiness&seed=1&size=9999", ready="#au-27")
    page.wait(lambda: page.find("#problem").text, "the problem message")
    assert "size" in page.find("#problem").text and "2048" in page.find("#problem").text


def _play_round(page, answer) -> tuple[str, str]:
    """Answer the current round with `answer()`; the feedback and the pressed button's choice."""
    page.wait(lambda: page.find("#face").get_attribute("data-ready") not in (None, ""), "the round's face")
    src = page.find("#face").get_attribute("src")
    assert re.fullmatch(r".*/v1/stimuli/[A-Za-z0-9_-]+\.png", src), src
    answer()
    page.wait(lambda: page.find("#feedback").text, "the feedback")
    pressed = page.find("#choices [aria-pressed=true]").get_attribute("data-choice")
    return page.find("#feedback").text, pressed


def _start(page, rounds: str = "7") -> None:
    page.find(f"input[name=rounds][value='{rounds}']").click()
    page.find("#start").click()
    page.wait(lambda: page.find("#play").is_displayed(), "the game to start")  # after POST /v1/game/rounds


def _no_answer_in_requests(page) -> None:
    words = re.compile("|".join([*ANSWER_CHOICES, "emotion=", "intensity="]))
    for url in page.requested():
        if "/v1/" in url:
            assert not words.search(url), url


def test_the_game_scores_rounds_played_by_clicking(desktop, server: str, artefacts) -> None:
    page = _open(desktop, server, "/game")
    _start(page)
    right = 0
    for k in range(7):
        assert page.find("#round-label").text == f"Round {k + 1} of 7"
        button = page.find_all("#choices button")[k % 7]
        feedback, pressed = _play_round(page, button.click)
        assert pressed == ANSWER_CHOICES[k % 7]
        right += feedback.startswith("Right")
        assert page.find("#score-label").text == f"Score {right}"
        if k == 0:
            page.screenshot(artefacts, "game-feedback", full=True)
        page.find("#next").click()
    page.wait(lambda: page.find("#summary").is_displayed(), "the summary")
    assert page.find("#summary-score").text.startswith(f"You recognized {right} of 7 faces")
    rows = page.find_all("#confusion tbody tr")
    assert 1 <= len(rows) <= 7  # a row per emotion shown (each round's is drawn on its own)
    counts = [int(td.text) for td in page.find_all("#confusion tbody td") if td.text != "·"]
    assert sum(counts) == 7 and len(page.find_all("#confusion td.hit")) == right
    page.screenshot(artefacts, "game-summary")
    _no_answer_in_requests(page)
    assert page.console_errors() == [] and page.foreign_requests() == []
    assert page.axe() == []


def test_the_game_plays_with_keys_1_to_7(desktop, server: str) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    page = _open(desktop, server, "/game")
    _start(page)
    for k in range(7):
        key = str(k + 1)
        _, pressed = _play_round(page, lambda key=key: ActionChains(page.driver).send_keys(key).perform())
        assert pressed == ANSWER_CHOICES[k]
        assert page.driver.switch_to.active_element.get_attribute("id") == "next"
        ActionChains(page.driver).send_keys(Keys.ENTER).perform()  # Enter on the focused "Next" button
    page.wait(lambda: page.find("#summary").is_displayed(), "the summary")
    assert page.axe() == []


def test_the_docs_list_every_endpoint(desktop, server: str) -> None:
    page = _open(desktop, server, "/docs")
    page.wait(lambda: len(page.find_all(".opblock")) >= len(document()["paths"]), "every operation")
    shown = {(el.get_attribute("data-path")) for el in page.find_all(".opblock-summary-path")}
    assert shown == set(document()["paths"])
    methods = [el.text.lower() for el in page.find_all(".opblock-summary-method")]
    assert len(methods) == sum(len(ops) for ops in document()["paths"].values())


def test_a_blend_replaces_the_emotion_and_drawing_options_reach_the_request(desktop, server: str) -> None:
    from selenium.webdriver.common.keys import Keys

    page = _open(desktop, server, "/play?emotion=anger&seed=4")
    page.find("input[name=mode][value=blend]").click()
    page.find("#blend-anger").send_keys(*[Keys.ARROW_RIGHT] * 70)
    page.find("#blend-disgust").send_keys(*[Keys.ARROW_RIGHT] * 30)
    page.find("#transparent").click()
    page.find("#crop").send_keys("face")
    anger, disgust = (page.find(f"#blend-{e}").get_attribute("value") for e in ("anger", "disgust"))
    assert int(anger) > int(disgust) > 0
    page.wait(lambda: _query(page).get("blend") == [f"anger:{anger},disgust:{disgust}"], "the blend in the page URL")
    query = _query(page)
    assert "emotion" not in query and "intensity" not in query and "variant" not in query
    assert query["background"] == ["transparent"] and query["crop"] == ["face"]
    page.wait(lambda: "crop=face" in page.find("#face").get_attribute("data-request") and page.images_loaded("#face"),
              "the blended face")
    assert page.find("#problem").text == "" and page.console_errors() == []


def test_a_round_fits_a_phone(browser, server: str, artefacts) -> None:
    browser.viewport(*PHONE, mobile=True)
    try:
        page = _open(browser, server, "/game")
        _start(page)
        _play_round(page, lambda: page.find_all("#choices button")[3].click())
        overflow = _overflow(page)
        assert overflow <= 1, f"a round is {overflow}px wider than a phone's screen"
        sizes = [b.size for b in page.find_all("#choices button")]
        assert all(s["height"] >= 44 and s["width"] >= 44 for s in sizes)  # touch targets
        page.screenshot(artefacts, "phone-game-round", full=True)
        assert page.axe() == []
    finally:
        browser.viewport(1280, 900)


def test_the_summary_fits_a_phone(browser, server: str, artefacts) -> None:
    browser.viewport(*PHONE, mobile=True)
    try:
        page = _open(browser, server, "/game")
        _start(page)
        for k in range(7):
            _play_round(page, lambda k=k: page.find_all("#choices button")[k].click())
            page.find("#next").click()
        page.wait(lambda: page.find("#summary").is_displayed(), "the summary")
        overflow = _overflow(page)
        assert overflow <= 1, f"the summary is {overflow}px wider than a phone's screen"
        box = page.find("#confusion")
        assert page.js("return arguments[0].scrollWidth > arguments[0].clientWidth", box)  # it scrolls in its box
        page.screenshot(artefacts, "phone-game-summary", full=True)
        assert page.axe() == []
    finally:
        browser.viewport(1280, 900)


@pytest.mark.parametrize(("link", "request_query", "controls"), [
    ("/play?aus=1:60,4:80,15:E&crop=face", "emotion=happiness&aus=1%3A60%2C4%3A80%2C15%3AE&intensity=100&seed=7&crop=face",
     {"au-15": "100", "au-15-letter": "E", "au-4": "80", "aus-count": "3 set"}),
    ("/play?emotion=angry&seed=2", "emotion=anger&intensity=100&seed=2", {"emotion": "anger"}),
    ("/play?population=3dfn-female&age=30", "emotion=happiness&intensity=100&seed=7&population=3dfn-female&age=30",
     {"population": "3dfn-female", "age": "30"}),
    ("/play?population=naw-18-25-female:50,hk-chinese-18-35-female:50",
     "emotion=happiness&intensity=100&seed=7&population=naw-18-25-female%3A50%2Chk-chinese-18-35-female%3A50",
     {"population": "naw-18-25-female:50,hk-chinese-18-35-female:50"}),
])
def test_a_link_keeps_what_the_controls_show_differently(desktop, server: str, link: str, request_query: str,
                                                         controls: dict[str, str]) -> None:
    page = desktop.open(server + link, ready="#au-27")
    page.wait(lambda: page.images_loaded("#face") and page.find("#face").get_attribute("data-request"), "the face")
    assert page.find("#request-code").text == f"{server}/v1/faces.svg?{request_query}"
    assert page.find("#problem").text == ""
    assert urlsplit(page.driver.current_url).query == request_query
    shown = {name: page.js("const e = document.getElementById(arguments[0]);"
                           "return e.tagName === 'OUTPUT' || e.tagName === 'SPAN' ? e.textContent : e.value", name)
             for name in controls}
    assert shown == controls
    if "age" in controls:
        assert page.find("#age").is_displayed()


def test_an_age_control_appears_for_an_age_curve(desktop, server: str) -> None:
    from selenium.webdriver.support.ui import Select

    page = _open(desktop, server, "/play?seed=5")
    assert not page.find("#age").is_displayed()
    Select(page.find("#population")).select_by_value("3dfn-male")
    page.wait(lambda: page.find("#age").is_displayed(), "the age field")
    assert (page.find("#age").get_attribute("min"), page.find("#age").get_attribute("max")) == ("3", "40")
    page.wait(lambda: _query(page).get("population") == ["3dfn-male"] and _query(page).get("age") == ["22"],
              "the curve and its age in the page URL")
    page.wait(lambda: page.images_loaded("#face") and "age=22" in page.find("#face").get_attribute("data-request"),
              "the face at 22")
    Select(page.find("#population")).select_by_value("naw-18-25-female")
    page.wait(lambda: "age" not in _query(page), "no age once the population has none")
    assert not page.find("#age").is_displayed() and page.find("#problem").text == ""


def test_a_failed_request_marks_the_face_still_shown(desktop, server: str, artefacts) -> None:
    page = _open(desktop, server, "/play?seed=1")
    size = page.find("#size")
    size.clear()
    size.send_keys("9999")
    page.wait(lambda: page.find("#problem").text, "the problem message")
    problem = page.find("#problem").text
    assert "previous" in problem and "size" in problem and "2048" in problem
    assert "stale" in page.find("#stage").get_attribute("class")
    assert float(page.js("return getComputedStyle(document.getElementById('face')).opacity")) < 0.5
    page.screenshot(artefacts, "play-failed-request")
    size.clear()
    size.send_keys("256")
    page.wait(lambda: page.find("#problem").text == "", "the problem to clear")
    page.wait(lambda: "stale" not in page.find("#stage").get_attribute("class"), "the new face")


@pytest.mark.parametrize(("link", "parameter"), [("/play?emotion=glee", "emotion"), ("/play?variant=no-such", "variant"),
                                                 ("/play?aus=15:Z", "aus")])
def test_a_value_the_page_cannot_show_is_sent_for_the_service_to_judge(desktop, server: str, link: str,
                                                                       parameter: str) -> None:
    page = desktop.open(server + link, ready="#au-27")
    page.wait(lambda: page.find("#problem").text, "the service's problem")
    given = parse_qs(urlsplit(link).query)[parameter]
    assert _query(page)[parameter] == given
    assert parse_qs(urlsplit(page.find("#request-code").text).query)[parameter] == given
    assert parameter in page.find("#problem").text
