"""The jsPsych page of a form version: written safely, and run in Chromium from a file:// folder."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from app.api.endpoints import Service
from app.forms.analysis import analyse
from app.forms.design import FormSet, FormSpec, build_form_set
from app.forms.exports import to_jspsych
from app.forms.jspsych_page import RUNTIME_FILES, PageError, jspsych_index_html, runtime_files
from app.forms.vocabulary import ANSWER_CHOICES
from app.stimuli import Tokens
from tests.conftest import TEST_SECRET

SPEC = FormSpec(versions=2, intensities=[100], repeat_intensity=None, practice_items=1)
WRONG = "neutral"


@pytest.fixture(scope="module")
def service() -> Service:
    return Service(64 * 1024 * 1024, Tokens(TEST_SECRET.encode()))


@pytest.fixture(scope="module")
def form_set(service: Service) -> FormSet:
    return build_form_set(SPEC, service.face_key)


def _doc(form_set: FormSet, version: int = 1) -> dict:
    addresses = Service(0, Tokens(TEST_SECRET.encode())).addresses("http://127.0.0.1")
    return to_jspsych(form_set, addresses, version, stimulus="file")


def test_the_page_holds_no_answer(form_set: FormSet) -> None:
    page = jspsych_index_html(_doc(form_set), "jspsych/")
    config = re.search(r'<script id="facestim-config" type="application/json">(.*?)</script>', page, re.DOTALL).group(1)
    for item in form_set.version(1).items:
        assert item.item_id in config and item.key not in config.replace(f"{item.key}.png", "")
    assert not re.search(r'"(emotion|intensity|correct_response|correct_index|image_key)"', config)
    assert page == jspsych_index_html(_doc(form_set), "jspsych/")


@pytest.mark.parametrize(("practice", "said"), [(0, "You will see 7 faces,"), (1, "You will see 1 practice face, then 7 faces,"),
                                               (2, "You will see 2 practice faces, then 7 faces,")])
def test_the_start_page_counts_practice_faces_apart(service: Service, practice: int, said: str) -> None:
    spec = FormSpec(versions=1, intensities=[100], repeat_intensity=None, practice_items=practice)
    form_set = build_form_set(spec, service.face_key)
    assert len(form_set.version(1).items) == 7 + practice
    page = jspsych_index_html(_doc(form_set), "jspsych/")
    assert said in " ".join(page.split())


@pytest.mark.parametrize("prefix", ["jspsych/", "../runtime/", "", "https://faces.example.org/vendor/jspsych/",
                                    "http://127.0.0.1:8000/vendor/jspsych/"])
def test_runtime_prefixes_are_used_for_every_file(form_set: FormSet, prefix: str) -> None:
    page = jspsych_index_html(_doc(form_set), prefix)
    for name in ("jspsych.js", "jspsych.css", "plugin-preload.js", "plugin-image-button-response.js"):
        assert f'"{prefix}{name}"' in page


@pytest.mark.parametrize("prefix", ["jspsych", "/x/'onload='x/", 'a"b/', "javascript:alert(1)/", "x y/", "<b>/"])
def test_bad_prefixes_are_refused(form_set: FormSet, prefix: str) -> None:
    with pytest.raises(PageError, match="runtime_prefix"):
        jspsych_index_html(_doc(form_set), prefix)


def test_text_cannot_close_the_script(form_set: FormSet) -> None:
    doc = _doc(form_set)
    doc["timeline_variables"][0]["stimulus"] = "images/</script><script>alert(1)</script>.png"
    page = jspsych_index_html(doc, "jspsych/")
    assert page.count("</script>") == jspsych_index_html(_doc(form_set), "jspsych/").count("</script>")


@pytest.mark.parametrize(("change", "match"), [
    (lambda d: d.pop("timeline_variables"), "timeline_variables"),
    (lambda d: d["timeline_variables"][2].pop("item_id"), r"timeline_variables\[2\] lacks item_id"),
    (lambda d: d.update(choices=[]), "choices"),
])
def test_incomplete_documents_are_refused(form_set: FormSet, change, match: str) -> None:
    doc = _doc(form_set)
    change(doc)
    with pytest.raises(PageError, match=match):
        jspsych_index_html(doc, "jspsych/")


def test_the_runtime_is_complete_with_its_licence() -> None:
    files = runtime_files()
    assert set(files) == set(RUNTIME_FILES)
    assert b"initJsPsych" in files["jspsych.js"] and b"MIT" in files["LICENSE"]
    assert not any(b"sourceMappingURL=http" in data for data in files.values())


# -- in the browser, from a downloaded folder --------------------------------------------------

def _folder(tmp: Path, form_set: FormSet, service: Service, version: int) -> Path:
    (tmp / "jspsych").mkdir()
    for name, data in runtime_files().items():
        (tmp / "jspsych" / name).write_bytes(data)
    doc = _doc(form_set, version)
    for row, item in zip(doc["timeline_variables"], form_set.version(version).items):
        path = tmp / row["stimulus"]
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(service.render_form_image(item.params, "png"))
    (tmp / "index.html").write_text(jspsych_index_html(doc, "jspsych/"), encoding="utf-8")
    return tmp / "index.html"


def test_the_page_runs_from_a_folder_and_records_answers(browser, artefacts, tmp_path: Path, form_set: FormSet,
                                                         service: Service) -> None:
    version = 2
    index = _folder(tmp_path, form_set, service, version)
    # An id a spreadsheet would run as a formula: the CSV must keep it as text.
    page = browser.open(index.as_uri() + "?PROLIFIC_PID=%3Dp-17", ready="#respondent")
    assert page.find("#respondent").get_attribute("value") == "=p-17"
    page.find("#age").send_keys("34")
    page.find("#sex").send_keys("female")
    items = form_set.version(version).items
    practice = sum(1 for item in items if item.practice)
    assert f"You will see {practice} practice face, then {len(items) - practice} faces" in page.find("#start").text
    page.find("#begin").click()
    chosen = []
    for k, item in enumerate(items):
        page.wait(lambda: page.images_loaded("#jspsych-target img"), f"trial {k + 1}'s face")
        if k == 1:
            page.screenshot(artefacts, "jspsych-trial")
        answer = item.correct_answer if k % 3 else WRONG  # every third answer is wrong
        chosen.append(answer)
        badges = [b.text for b in page.find_all("#jspsych-target .badge")]
        assert badges == (["Practice"] if item.practice else []), f"trial {k + 1}"
        if item.practice and k == 0:
            page.screenshot(artefacts, "jspsych-practice-trial")
        buttons = page.find_all("#jspsych-target button")
        assert [b.text for b in buttons] == list(ANSWER_CHOICES)
        buttons[ANSWER_CHOICES.index(answer)].click()
        page.wait(lambda first=buttons[0]: page.gone(first), f"trial {k + 1} to end")
    page.wait(lambda: page.find("#results").is_displayed(), "the results")
    page.screenshot(artefacts, "jspsych-results")
    csv = page.find("#csv").get_attribute("value")
    lines = csv.splitlines()
    assert lines[0] == "respondent,age,sex,version,position,item_id,answer,rt"
    assert all(line.startswith("'=p-17,34,female,2,") for line in lines[1:]) and len(lines) == len(items) + 1
    assert page.console_errors() == []
    assert all(u.startswith(("file://", "blob:", "data:", "about:", "chrome")) for u in page.requested())
    assert page.find("#download").get_attribute("href").startswith("blob:")
    result = analyse(csv, form_set)
    test_items = [(item, answer) for item, answer in zip(items, chosen) if not item.practice]
    assert result.counts.answers == len(test_items) and result.counts.rejected_rows == 0
    assert result.counts.practice_excluded == len(items) - len(test_items)
    assert result.counts.respondents == 1
    correct = sum(1 for item, answer in test_items if answer == item.correct_answer)
    assert sum(c.correct for c in result.recognition) == correct
