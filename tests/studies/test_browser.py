"""Three people take a study in real (headless Chromium) browsers; the admin's download is what they clicked.

Each participant has a browser profile of their own. The second reloads the page half-way
and must resume at the face after the last one answered; the third presses Back and must
stay on the face being answered. Afterwards the researcher opens the
admin link, sees the three completed sessions, and downloads the answers CSV with the
page's own button; its rows must be exactly the clicks, in order, with response times. Then
the researcher closes the study from the page.
Throughout, every image a participant's browser fetched must be an opaque stimulus URL.
A study made under another model than the service runs tells its participant it is paused.
"""

from __future__ import annotations

import csv
import io
import time
from pathlib import Path

import httpx
import pytest
from selenium.webdriver.common.by import By
from sqlalchemy import create_engine, text

from app.studies.database import database_url as sqlalchemy_url

from tests.browser import artefacts  # noqa: F401 (a fixture)
from tests.studies.browser import Browser, installed
from tests.studies.conftest import missing
from tests.studies.flows import SMALL_SPEC, answer, bearer, create, demographics, start
from tests.studies.server import ServiceProcess

CODE = "FACE-2026"
CLICKS = {  # what each participant clicks, face after face (7 faces a form)
    "P0001": ["happiness", "fear", "neutral", "surprise", "fear", "happiness", "anger"],
    "P0002": ["fear", "fear", "dont_know", "happiness", "sadness", "neutral", "fear"],
    "P0003": ["neutral", "happiness", "disgust", "fear", "happiness", "dont_know", "surprise"],
}
PEOPLE = {"P0001": ("23", "female"), "P0002": ("41", "male"), "P0003": ("67", "other")}
RELOAD_AFTER = {"P0002": 3}
BACK_AFTER = {"P0003": 2}  # presses the browser's Back button


@pytest.fixture
def service(database_url: str, tmp_path: Path):
    if installed() is None:
        missing("Chromium", "apt-get install chromium chromium-driver")
    served = ServiceProcess(tmp_path / "data", None if database_url.startswith("sqlite") else database_url).start()
    yield served
    served.stop()


@pytest.fixture
def sqlite_service(tmp_path: Path):
    """The service on SQLite: enough for what a page looks like, which the database cannot change."""
    if installed() is None:
        missing("Chromium", "apt-get install chromium chromium-driver")
    served = ServiceProcess(tmp_path / "data").start()
    yield served
    served.stop()


def answered(browser: Browser) -> int:
    value = browser.attribute(".progress", "aria-valuenow")
    return -1 if value is None else int(value)


def take_part(browser: Browser, url: str, who: str) -> None:
    age, sex = PEOPLE[who]
    browser.open(url)
    browser.click("#agree")
    browser.find("input[name=age]").send_keys(age)
    browser.click(f"input[name=sex][value={sex}]")
    browser.click("#demographics button[type=submit]")
    for k, choice in enumerate(CLICKS[who]):
        if RELOAD_AFTER.get(who) == k:
            browser.wait(lambda d, k=k: answered(browser) == k)  # the last answer is saved: then reload
            browser.driver.refresh()
        if BACK_AFTER.get(who) == k:
            browser.wait(lambda d, k=k: answered(browser) == k)
            browser.driver.back()
            assert browser.driver.current_url == url
        browser.wait(lambda d, k=k: answered(browser) == k)
        browser.click(f"button.choice[data-answer={choice}]")
    browser.wait(lambda d: browser.heading() == "Thank you!")
    assert browser.text("#code") == CODE


def test_three_participants_and_the_admin_export(service: ServiceProcess) -> None:
    with httpx.Client(base_url=service.base, timeout=30) as client:
        study = create(client, spec=SMALL_SPEC, dont_know=True, completion_code=CODE, assignment="round-robin")
    fetched: list[str] = []
    for who in CLICKS:
        with Browser() as browser:
            take_part(browser, service.base + study["participant_url"], who)
            fetched += browser.resource_urls()
    images = [u for u in fetched if "/stimuli/" in u or "/faces" in u]
    assert len(set(images)) == 5  # the five faces of the form (one identity for the whole set)
    assert all(u.startswith(service.base + "/v1/stimuli/") for u in images)
    assert all(u.startswith(service.base) for u in fetched)  # nothing from anywhere else

    with Browser(height=1400) as admin:
        admin.open(service.base + study["admin_url"])
        admin.wait(lambda d: admin.text("#n-completed") == "3")
        assert "Confusion matrix" in admin.text("table.matrix caption")
        admin.wait(lambda d: len(d.find_elements(By.CSS_SELECTOR, "img.chart")) == 4)
        admin.wait(lambda d: all(img.get_attribute("naturalWidth") not in (None, "0")
                                 for img in d.find_elements(By.CSS_SELECTOR, "img.chart")))
        name = f"answers-{study['id']}.csv"
        admin.driver.find_element(By.XPATH, f"//button[text()='{name}']").click()
        target = admin.downloads / name
        deadline = time.monotonic() + 30
        while not target.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        downloaded = target.read_bytes().decode("utf-8")
        admin.click("#toggle")  # close the study from the page
        admin.wait(lambda d: admin.text("#state") == "closed")
    rows = list(csv.DictReader(io.StringIO(downloaded, newline="")))

    expected = [(who, str(p), "" if c == "dont_know" else c, "dont_know" if c == "dont_know" else "answered")
                for who, clicks in CLICKS.items() for p, c in enumerate(clicks, start=1)]
    assert [(r["respondent"], r["position"], r["answer"], r["status"]) for r in rows] == expected
    assert {r["respondent"]: (r["age"], r["sex"]) for r in rows} == PEOPLE
    assert all(0 < int(r["response_ms"]) < 60_000 for r in rows)
    assert [r["version"] for r in rows if r["position"] == "1"] == ["1", "2", "3"]
    with httpx.Client(base_url=service.base, timeout=30) as client:  # the same bytes as the API's export
        api = client.get(f"/v1/studies/{study['id']}/answers.csv", headers=bearer(study["admin_token"]))
        closed = client.get(f"/v1/studies/{study['id']}").json()["open"]
    assert api.text == downloaded and closed is False


def _with_answers(base: str) -> dict:
    """A study with two completed sessions, so the admin page shows its matrix and charts."""
    with httpx.Client(base_url=base, timeout=30) as client:
        study = create(client, spec=SMALL_SPEC, dont_know=True)
        for clicks in CLICKS.values():
            token, _ = start(client, study["id"])
            demographics(client, study["id"], token, age=30, sex="female")
            for position, choice in enumerate(clicks, start=1):
                assert answer(client, study["id"], token, position, choice).status_code == 200
    return study


def _overflow(browser: Browser, screen: int = 390) -> int:
    # Not innerWidth: a phone zooms out to show a page wider than its screen, so innerWidth grows with it.
    return browser.js("return document.documentElement.scrollWidth") - screen


def test_the_admin_page_fits_a_phone(sqlite_service: ServiceProcess, artefacts: Path) -> None:
    study = _with_answers(sqlite_service.base)
    with Browser() as admin:
        admin.phone()
        admin.open(sqlite_service.base + study["admin_url"])
        admin.wait(lambda d: admin.text("#n-completed") == "3")
        admin.wait(lambda d: all(img.get_attribute("naturalWidth") not in (None, "0")
                                 for img in d.find_elements(By.CSS_SELECTOR, "img.chart")))
        assert _overflow(admin) <= 1, f"the admin page is {_overflow(admin)}px wider than a phone"
        charts = admin.js("return [...document.querySelectorAll('img.chart')].map(i => i.getBoundingClientRect().right)")
        assert len(charts) == 4 and max(charts) <= 390  # the charts scale down to the screen
        admin.driver.save_screenshot(str(artefacts / "phone-study-admin.png"))
        admin.js("document.querySelector('table.matrix').scrollIntoView()")
        admin.driver.save_screenshot(str(artefacts / "phone-study-admin-matrix.png"))
        assert admin.axe() == []


@pytest.mark.parametrize("phone", [False, True])
def test_every_control_of_the_new_study_page_has_a_name(sqlite_service: ServiceProcess, artefacts: Path,
                                                        phone: bool) -> None:
    with Browser() as author:
        if phone:
            author.phone()
        author.open(sqlite_service.base + "/studies/new")
        author.find("#study-form")
        author.js("document.querySelectorAll('details').forEach(d => d.open = true)")  # the JSON fields too
        assert author.axe() == []
        unnamed = author.js("return [...document.querySelectorAll('input, select, textarea')]"
                            ".filter(c => c.labels.length === 0 && !c.getAttribute('aria-label')).map(c => c.name)")
        assert unnamed == []
        assert _overflow(author, 390 if phone else 1000) <= 1
        author.screenshot(artefacts / f"{'phone-' if phone else ''}study-new.png", full_height=not phone)


def test_a_study_of_another_model_tells_its_participant_it_is_paused(service: ServiceProcess) -> None:
    with httpx.Client(base_url=service.base, timeout=30) as client:
        study = create(client, spec=SMALL_SPEC, demographics={"age": False, "sex": False})
    # As if created by another version of the service: no participant request has read it yet.
    engine = create_engine(sqlalchemy_url(service.database_url, service.data_dir))
    with engine.begin() as connection:
        connection.execute(text("UPDATE studies SET drawn_by = :d WHERE id = :id"), {"id": study["id"], "d": (
            '{"libraries": {}, "model": {}, "model_key": "' + "0" * 64 + '", "package": "0.1.0"}')})
    engine.dispose()
    with Browser() as browser:
        browser.open(service.base + study["participant_url"])
        browser.click("#agree")
        browser.wait(lambda d: browser.heading() == "This study is paused")
        assert "0.1.0" not in browser.text("#app") and "model" not in browser.text("#app")
        assert not any("/stimuli/" in u for u in browser.resource_urls())
