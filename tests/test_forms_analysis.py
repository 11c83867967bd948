"""Analysis of answers: exact tables from respondents whose answers are prescribed."""

from __future__ import annotations

import csv
import hashlib
import io
import json
from collections.abc import Callable

import pytest

from app.forms.analysis import age_group, age_labels, analyse, consistency_bin
from app.forms.answers import LISTED_REJECTED_ROWS, AnswerFormatError
from app.forms.design import FormItem, FormSet, FormSpec, build_form_set
from app.forms.vocabulary import EMOTIONS

# The synonyms respondents might type for each emotion.
TYPED = {"happiness": "happy", "sadness": "Sad ", "surprise": "surprised", "anger": "ANGRY",
         "disgust": "disgusted", "fear": "afraid", "neutral": "neutral"}


def fake_face_key(params: dict) -> str:
    return hashlib.sha256(json.dumps(sorted(params.items())).encode()).hexdigest()[:24]


@pytest.fixture(scope="module")
def form_set() -> FormSet:
    return build_form_set(FormSpec(), fake_face_key)


def respondent_rows(form_set: FormSet, rid: str, version: int, sex: str, age: int,
                    answer_of: Callable[[FormItem], str]) -> list[dict[str, object]]:
    return [{"respondent": rid, "age": age, "sex": sex, "version": version, "position": item.position,
             "answer": answer_of(item)} for item in form_set.version(version).items]


def correct(item: FormItem) -> str:
    return TYPED[item.emotion]


def csv_text(rows: list[dict[str, object]], header: list[str], delimiter: str) -> str:
    out = io.StringIO()
    out.write(delimiter.join(header) + "\n")
    for row in rows:
        out.write(delimiter.join(str(v) for v in row.values()) + "\n")
    return out.getvalue()


def confusion_answers(form_set: FormSet) -> str:
    rows = (respondent_rows(form_set, "r1", 1, "F", 20, correct)
            + respondent_rows(form_set, "r2", 2, "male", 30,
                              lambda i: "disgusted" if i.emotion == "anger" else correct(i))
            + respondent_rows(form_set, "r3", 3, "female", 60, lambda i: "Neutral")
            + respondent_rows(form_set, "r4", 4, "M", 40,
                              lambda i: "scared" if i.emotion == "sadness" else correct(i)))
    # Untidy headers and semicolons, as exported by spreadsheet programs in Brazil.
    return csv_text(rows, [" Respondent ", "AGE", "Sex ", "Version", "position", "Answer"], ";")


def test_confusion_matrix_is_exact(form_set: FormSet) -> None:
    result = analyse(confusion_answers(form_set), form_set)
    c = result.confusion
    assert c.true_emotions == [*EMOTIONS, "neutral"] and c.answers == [*EMOTIONS, "neutral"]
    # Each respondent sees every emotion 5 times (4 intensities + the 75 % repeat).
    assert c.counts == [
        [15, 0, 0, 0, 0, 0, 5],   # happiness
        [0, 10, 0, 0, 0, 5, 5],   # sadness: r4 said "scared"
        [0, 0, 15, 0, 0, 0, 5],   # surprise
        [0, 0, 0, 10, 5, 0, 5],   # anger: r2 said "disgusted"
        [0, 0, 0, 0, 15, 0, 5],   # disgust
        [0, 0, 0, 0, 0, 15, 5],   # fear
        [0, 0, 0, 0, 0, 0, 4],    # neutral
    ]
    assert c.row_totals == [20] * 6 + [4]
    assert c.row_percent[0] == [75.0, 0.0, 0.0, 0.0, 0.0, 0.0, 25.0]
    assert c.row_percent[3] == [0.0, 0.0, 0.0, 50.0, 25.0, 0.0, 25.0]
    assert c.row_percent[6] == [0.0] * 6 + [100.0]
    assert result.counts.model_dump() == {"respondents": 4, "answers": 124, "missing": 0, "absent": 0,
                                          "practice_excluded": 0, "rejected_rows": 0}
    assert result.rejected_rows == []
    # Answered alike twice, right or wrong: all four are fully consistent.
    assert result.consistency.overall.counts == {"<25%": 0, "26-50%": 0, "51-75%": 0, ">75%": 4}


def test_repeats_can_be_left_out_of_recognition(form_set: FormSet) -> None:
    result = analyse(confusion_answers(form_set), form_set, include_repeats=False)
    assert result.confusion.counts[0] == [12, 0, 0, 0, 0, 0, 4]
    cell = next(c for c in result.recognition if (c.emotion, c.intensity) == ("happiness", 75))
    assert (cell.n, cell.correct) == (4, 3)


def threshold_answers(form_set: FormSet) -> list[dict[str, object]]:
    """Respondent k recognizes an emotion only from intensity threshold k on (else: neutral)."""
    rows = []
    people = [("a", "female", 20, 25), ("b", "female", 25, 50), ("c", "male", 40, 75), ("d", "male", 70, 100)]
    for version, (rid, sex, age, threshold) in enumerate(people, start=5):
        rows += respondent_rows(form_set, rid, version, sex, age,
                                lambda i, t=threshold: correct(i) if i.intensity >= t or i.emotion == "neutral"
                                else "neutral")
    return rows


def test_recognition_by_intensity_sex_and_age(form_set: FormSet) -> None:
    result = analyse(threshold_answers(form_set), form_set)
    by_cell = {(c.emotion, c.intensity): (c.n, c.correct, c.percent) for c in result.recognition}
    for emotion in EMOTIONS:
        assert by_cell[(emotion, 25)] == (4, 1, 25.0)
        assert by_cell[(emotion, 50)] == (4, 2, 50.0)
        assert by_cell[(emotion, 75)] == (8, 6, 75.0)  # the repeat doubles the 75 % answers
        assert by_cell[(emotion, 100)] == (4, 4, 100.0)
    assert by_cell[("neutral", 0)] == (4, 4, 100.0)
    assert len(result.recognition) == 25
    by_sex = {(c.group, c.emotion): (c.n, c.correct, c.percent) for c in result.by_sex}
    assert result.sexes == ["female", "male"]
    assert by_sex[("female", "fear")] == (10, 9, 90.0)  # a: 5 of 5, b: 4 of 5
    assert by_sex[("male", "fear")] == (10, 4, 40.0)  # c: 3 of 5, d: 1 of 5
    assert by_sex[("female", "all")] == (62, 56, round(100 * 56 / 62, 4))
    assert result.age_groups == ["<=25", "26-55", ">55"]
    by_age = {(c.group, c.emotion): (c.n, c.correct, c.percent) for c in result.by_age}
    assert by_age[("<=25", "anger")] == (10, 9, 90.0)
    assert by_age[("26-55", "anger")] == (5, 3, 60.0)
    assert by_age[(">55", "anger")] == (5, 1, 20.0)


# (respondent, version, sex, age, consistent pairs, pairs answered both times)
CONSISTENCY_PEOPLE = [
    ("c0", 1, "F", 20, 0, 6), ("c1", 2, "F", 22, 1, 6), ("c2", 3, "F", 30, 2, 6), ("c3", 4, "M", 31, 3, 6),
    ("e25", 5, "M", 50, 1, 4), ("c4", 6, "M", 56, 4, 6), ("e75", 7, "F", 60, 3, 4), ("c5", 8, "M", 70, 5, 6),
    ("c6", 9, "F", 25, 6, 6), ("c7", 10, "M", 26, 6, 6), ("none", 1, "F", 40, 0, 0),
]


def consistency_answers(form_set: FormSet) -> list[dict[str, object]]:
    rows = []
    for rid, version, sex, age, agree, complete in CONSISTENCY_PEOPLE:
        # Pairs in the order of EMOTIONS: the first `agree` alike, then unlike, then repeats unanswered.
        plan = {e: ("alike" if k < agree else "unlike" if k < complete else "blank")
                for k, e in enumerate(EMOTIONS)}

        def answer(item: FormItem, plan: dict[str, str] = plan) -> str:
            if item.repeat_of is None:
                return correct(item)
            return {"alike": correct(item), "unlike": "neutral", "blank": ""}[plan[item.emotion]]

        rows += respondent_rows(form_set, rid, version, sex, age, answer)
    return rows


def test_consistency_distribution_is_exact(form_set: FormSet) -> None:
    result = analyse(consistency_answers(form_set), form_set)
    c = result.consistency
    assert c.bins == ["<25%", "26-50%", "51-75%", ">75%"] and c.pairs_per_version == 6
    assert c.overall.respondents == 10 and c.without_pairs == 1
    assert c.overall.counts == {"<25%": 2, "26-50%": 3, "51-75%": 2, ">75%": 3}
    assert c.overall.percent == {"<25%": 20.0, "26-50%": 30.0, "51-75%": 20.0, ">75%": 30.0}
    assert c.by_sex["female"].counts == {"<25%": 2, "26-50%": 1, "51-75%": 1, ">75%": 1}
    assert c.by_sex["male"].percent == {"<25%": 0.0, "26-50%": 40.0, "51-75%": 20.0, ">75%": 40.0}
    assert c.by_age["<=25"].counts == {"<25%": 2, "26-50%": 0, "51-75%": 0, ">75%": 1}
    assert c.by_age["26-55"].counts == {"<25%": 0, "26-50%": 3, "51-75%": 0, ">75%": 1}
    assert c.by_age[">55"].counts == {"<25%": 0, "26-50%": 0, "51-75%": 2, ">75%": 1}
    assert result.counts.missing == 2 + 2 + 6  # e25 and e75 left 2 repeats empty, "none" all 6
    assert result.counts.respondents == 11


@pytest.mark.parametrize(("agree", "pairs", "label"), [
    (0, 6, "<25%"), (1, 6, "<25%"), (1, 4, "26-50%"), (2, 6, "26-50%"), (1, 2, "26-50%"), (3, 6, "26-50%"),
    (4, 6, "51-75%"), (3, 4, "51-75%"), (5, 6, ">75%"), (6, 6, ">75%"), (1, 1, ">75%"), (0, 1, "<25%"),
])
def test_consistency_bin_edges(agree: int, pairs: int, label: str) -> None:
    assert consistency_bin(agree, pairs) == label


@pytest.mark.parametrize(("age", "bins", "label"), [
    (25, (25, 55), "<=25"), (26, (25, 55), "26-55"), (55, (25, 55), "26-55"), (56, (25, 55), ">55"),
    (None, (25, 55), "unspecified"), (17, (17, 30, 60), "<=17"), (45, (17, 30, 60), "31-60"),
])
def test_age_groups(age: int | None, bins: tuple[int, ...], label: str) -> None:
    assert age_group(age, bins) == label
    assert label in [*age_labels(bins), "unspecified"]


def test_custom_age_bins_and_bad_bins(form_set: FormSet) -> None:
    result = analyse(threshold_answers(form_set), form_set, age_bins=(17, 30, 60))
    assert result.age_groups == ["<=17", "18-30", "31-60", ">60"]
    with pytest.raises(ValueError, match="strictly increasing"):
        analyse([], form_set, age_bins=(55, 25))


BAD_ROWS = [
    ("r1,20,F,1,1,{c1}", None),
    ("r1,20,F,11,1,happy", "unknown version 11; the set has versions 1..10"),
    ("r1,20,F,1,32,happy", "position 32 is out of range; version 1 has positions 1..31"),
    ("r1,20,F,1,2,bored", "unknown answer 'bored'"),
    ("r2,abc,M,1,1,happy", "age 'abc' is not a number"),
    ("r1,20,F,1,1,sad", "duplicate answer for respondent r1 and item v01-p01 (first given at row 1)"),
    ("r1,20,F,1,3,", None),
    (",20,F,1,4,happy", "respondent is empty"),
    ("r1,20,F,2,1,happy", "version 2 differs from 1 given earlier for respondent r1 (first row 1)"),
    ("r1,20,F,1,5,happy,extra", "row has 1 more field(s) than the header"),
    ("r1,20,F,1,x,happy", "position 'x' is not a number"),
    ("r1,200,F,1,6,happy", "age 200 is out of range 0..130"),
    ("r1,21,F,1,7,happy", "age 21 differs from 20 given earlier for respondent r1 (first row 1)"),
    ("r1,,,1,8,happy", None),  # blank demographics on a later row are the respondent's own
    ("r1,20,M,1,9,happy", "sex male differs from female given earlier for respondent r1 (first row 1)"),
]


def test_malformed_rows_are_reported_with_reasons(form_set: FormSet) -> None:
    first = form_set.version(1).items[0]
    lines = ["respondent,age,sex,version,position,answer"]
    lines += [row.format(c1=first.emotion) for row, _ in BAD_ROWS]
    result = analyse("\n".join(lines) + "\n", form_set)
    # Data row n is on line n + 1, below the header.
    expected = [(n, n + 1, reason) for n, (_, reason) in enumerate(BAD_ROWS, start=1) if reason]
    assert [(r.row, r.line) for r in result.rejected_rows] == [(row, line) for row, line, _ in expected]
    for rejected, (_, _, reason) in zip(result.rejected_rows, expected):
        assert reason in rejected.reason
    assert result.rejected_rows[0].values["version"] == "11"
    assert result.counts.model_dump() == {"respondents": 1, "answers": 2, "missing": 1, "absent": 28,
                                          "practice_excluded": 0, "rejected_rows": len(expected)}


def test_item_id_rows_and_their_errors(form_set: FormSet) -> None:
    item = form_set.version(2).items[2]
    rows = [
        {"Participant": "p", "item_id": item.item_id, "response": item.emotion},
        {"Participant": "q", "item_id": item.item_id, "version": 1, "response": "joy"},
        {"Participant": "q", "item_id": "v99-p01", "response": "joy"},
        {"Participant": "q", "item_id": item.item_id, "position": 9, "response": "joy"},
    ]
    result = analyse(rows, form_set)
    assert [r.reason for r in result.rejected_rows] == [
        f"item_id {item.item_id} is in version 2, not version 1",
        "unknown item_id 'v99-p01'",
        f"item_id {item.item_id} is at position 3, not 9",
    ]
    assert [r.line for r in result.rejected_rows] == [None] * 3
    assert result.counts.answers == 1 and result.sexes == ["female", "male", "unspecified"]


@pytest.mark.parametrize("answers", ["respondent,version,position\nr1,1,1\n", [{"respondent": "r", "answer": "x"}]])
def test_missing_columns_are_a_format_error(form_set: FormSet, answers: object) -> None:
    with pytest.raises(AnswerFormatError, match="lack column"):
        analyse(answers, form_set)


@pytest.mark.parametrize(("answers", "fragments"), [
    ("respondent,respondent,version,position,answer\nr1,r2,1,1,happy\n", ["'respondent' 2 times"]),
    ("respondent,version,position,answer,answer\nr1,1,1,happy,sad\n", ["'answer' 2 times"]),
    ("respondent,version,position,answer,Response\nr1,1,1,happy,sad\n", ["'answer'", "'Response'"]),
    ("participant;subject;version;position;answer\nr1;r2;1;1;happy\n", ["'respondent'", "'participant'"]),
    ([{"respondent": "r", "version": 1, "position": 1, "answer": "happy", "response": "sad"}],
     ["row 1", "'answer'", "'response'"]),
    ([{"respondent": "r", "version": 1, "position": 1, "answer": "happy"},
      {"respondent": "r", "version": 1, "position": 2, "answer": "happy", "Answer ": "sad"}], ["row 2", "'answer'"]),
])
def test_a_column_given_twice_is_a_format_error(form_set: FormSet, answers: object, fragments: list[str]) -> None:
    with pytest.raises(AnswerFormatError) as caught:
        analyse(answers, form_set)
    assert all(f in str(caught.value) for f in fragments), str(caught.value)


def test_practice_answers_are_excluded() -> None:
    form_set = build_form_set(FormSpec(versions=1, practice_items=2), fake_face_key)
    result = analyse(respondent_rows(form_set, "r", 1, "F", 30, correct), form_set)
    assert result.counts.practice_excluded == 2
    assert result.counts.answers == 31 and result.counts.absent == 0
    assert result.confusion.row_totals[-1] == 1  # only the test block's neutral face


def test_serializations(form_set: FormSet) -> None:
    result = analyse(consistency_answers(form_set), form_set)
    assert json.loads(json.dumps(result.to_dict()))["consistency"]["overall"]["counts"][">75%"] == 3
    tables = result.to_csv()
    assert set(tables) == {"counts.csv", "confusion.csv", "recognition.csv", "recognition_by_group.csv",
                           "consistency.csv", "rejected_rows.csv"}
    parsed = {name: list(csv.DictReader(io.StringIO(text))) for name, text in tables.items()}
    assert len(parsed["confusion.csv"]) == 7 * 7
    assert len(parsed["recognition.csv"]) == 25
    overall = {r["bin"]: r["respondents"] for r in parsed["consistency.csv"] if r["dimension"] == "overall"}
    assert overall == {"<25%": "2", "26-50%": "3", "51-75%": "2", ">75%": "3"}
    assert {r["measure"]: r["value"] for r in parsed["counts.csv"]}["respondents"] == "11"


def test_no_answers_gives_empty_tables(form_set: FormSet) -> None:
    result = analyse("respondent,item_id,answer\n", form_set)
    assert result.counts.respondents == 0
    assert all(p is None for row in result.confusion.row_percent for p in row)
    assert result.consistency.overall.percent == {"<25%": None, "26-50%": None, "51-75%": None, ">75%": None}


def test_bare_cr_line_endings_are_read() -> None:
    """Excel's "CSV (Macintosh)" ends lines with a bare CR."""
    form_set = build_form_set(FormSpec(versions=1), fake_face_key)
    text = "respondent,version,position,answer\r" + "".join(f"r1,1,{p},anger\r" for p in range(1, 32))
    assert analyse(text, form_set).counts.answers == 31


def test_an_oversized_field_is_an_answer_format_error() -> None:
    form_set = build_form_set(FormSpec(versions=1), fake_face_key)
    with pytest.raises(AnswerFormatError, match="cannot be read"):
        analyse("respondent,version,position,answer\nr1,1,1," + "x" * 140_000 + "\n", form_set)


@pytest.mark.parametrize(("bad", "kind"), [("xyz", "unknown-answer"), ("", "no-respondent")])
def test_rejected_rows_are_all_counted_and_the_first_hundred_listed(bad: str, kind: str) -> None:
    form_set = build_form_set(FormSpec(), lambda params: "k")
    rows = [{"respondent": f"r{i}" if bad else "", "version": 1, "position": 1, "answer": bad or "fear"}
            for i in range(250)]
    rows.append({"respondent": "ok", "version": 99, "position": 1, "answer": "fear"})
    result = analyse(rows, form_set)
    assert result.counts.rejected_rows == 251
    assert result.rejected_by_reason == {kind: 250, "unknown-version": 1}
    assert [r.row for r in result.rejected_rows] == list(range(1, LISTED_REJECTED_ROWS + 1))
    assert len(result.to_csv()["rejected_rows.csv"].splitlines()) == LISTED_REJECTED_ROWS + 1
