"""The source study's analysis of a form set's answers (chapter 4).

* confusion matrix, true emotion x answered emotion, counts and row percentages (Table 4.1);
* recognition (share of correct answers) per emotion and intensity (Figure 4.2);
* recognition per emotion by sex (Figure 4.3) and by age group (Figure 4.4);
* consistency of the repeated items (Table 4.2): for each respondent, the share f of their
  repeated pairs answered with the same emotion both times, right or wrong, binned as
  f < 25 %, 25 % <= f <= 50 %, 50 % < f <= 75 %, f > 75 % (exact rational comparisons, so
  3 of 4 pairs is 51-75 % and 1 of 2 is 26-50 %). A pair with either answer missing is not
  counted; a respondent with no complete pair is counted in `without_pairs` only.

Practice items are never analysed. Repeated items count as answers in the confusion matrix
and recognition tables unless `include_repeats=False`.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from itertools import pairwise

from app.errors import InputError
from app.forms.answers import Answer, ParsedAnswers, parse_answers
from app.forms.design import FormSet
from app.forms.results import (
    CONSISTENCY_BINS,
    CONSISTENCY_EDGES,
    Analysis,
    Confusion,
    Consistency,
    Counts,
    Distribution,
    GroupCell,
    RecognitionCell,
    percent,
)
from app.forms.vocabulary import ANSWER_CHOICES, choice_index

SEX_ORDER = ("female", "male", "other", "unspecified")
UNSPECIFIED = "unspecified"


def age_labels(bins: Sequence[int]) -> list[str]:
    """Group labels for upper edges (25, 55): "<=25", "26-55", ">55" as in Figure 4.4."""
    labels = [f"<={bins[0]}"]
    labels += [f"{low + 1}-{high}" for low, high in pairwise(bins)]
    return [*labels, f">{bins[-1]}"]


def age_group(age: float | None, bins: Sequence[int]) -> str:
    if age is None:
        return UNSPECIFIED
    labels = age_labels(bins)
    for label, edge in zip(labels, bins):
        if age <= edge:
            return label
    return labels[-1]


def check_bins(age_bins: Sequence[int]) -> list[int]:
    edges = list(age_bins)
    if not edges or any(isinstance(e, bool) or not isinstance(e, int) for e in edges):
        raise InputError(f"age_bins={age_bins!r} is not a list of age group edges", field="age_bins", value=age_bins,
                         allowed="a non-empty list of integer upper edges, e.g. [25, 55]")
    if any(a >= b for a, b in pairwise(edges)):
        raise InputError(f"age_bins={age_bins!r} must be strictly increasing", field="age_bins", value=age_bins,
                         allowed="strictly increasing integer upper edges, e.g. [25, 55]")
    return edges


def consistency_bin(consistent: int, pairs: int) -> str:
    """Table 4.2's bin of consistent/pairs, compared in integers to avoid rounding at the edges."""
    if 4 * consistent < pairs:
        return CONSISTENCY_BINS[0]
    if 2 * consistent <= pairs:
        return CONSISTENCY_BINS[1]
    if 4 * consistent <= 3 * pairs:
        return CONSISTENCY_BINS[2]
    return CONSISTENCY_BINS[3]


def _confusion(scored: list[Answer], truths: list[str]) -> Confusion:
    counts = [[0] * len(ANSWER_CHOICES) for _ in truths]
    row = {t: i for i, t in enumerate(truths)}
    for a in scored:
        counts[row[a.item.emotion]][choice_index(a.answer)] += 1  # type: ignore[arg-type]
    totals = [sum(r) for r in counts]
    return Confusion(true_emotions=truths, answers=list(ANSWER_CHOICES), counts=counts, row_totals=totals,
                     row_percent=[[percent(c, t) for c in r] for r, t in zip(counts, totals)])


def _recognition(scored: list[Answer], cells: list[tuple[str, int]]) -> list[RecognitionCell]:
    n, correct = Counter(), Counter()
    for a in scored:
        cell = (a.item.emotion, a.item.intensity)
        n[cell] += 1
        correct[cell] += a.answer == a.item.correct_answer
    return [RecognitionCell(emotion=e, intensity=i, n=n[(e, i)], correct=correct[(e, i)],
                            percent=percent(correct[(e, i)], n[(e, i)])) for e, i in cells]


def _by_group(scored: list[Answer], group_of: Mapping[str, str], groups: list[str],
              emotions: list[str]) -> list[GroupCell]:
    n, correct = Counter(), Counter()
    for a in scored:
        group = group_of[a.respondent]
        hit = a.answer == a.item.correct_answer
        for key in ((group, a.item.emotion), (group, "all")):
            n[key] += 1
            correct[key] += hit
    return [GroupCell(group=g, emotion=e, n=n[(g, e)], correct=correct[(g, e)],
                      percent=percent(correct[(g, e)], n[(g, e)]))
            for g in groups for e in [*emotions, "all"]]


def _distribution(bins_of: Iterable[str]) -> Distribution:
    counts = Counter(bins_of)
    total = sum(counts.values())
    return Distribution(respondents=total, counts={b: counts[b] for b in CONSISTENCY_BINS},
                        percent={b: percent(counts[b], total) for b in CONSISTENCY_BINS})


def _consistency(form_set: FormSet, parsed: ParsedAnswers, sex_groups: list[str], age_groups: list[str],
                 age_of: Mapping[str, str]) -> Consistency:
    given: dict[str, dict[str, str | None]] = defaultdict(dict)
    for a in parsed.answers:
        given[a.respondent][a.item.item_id] = a.answer
    bin_of: dict[str, str] = {}
    for rid, respondent in parsed.respondents.items():
        answers = given[rid]
        pairs = [(item.repeat_of, item.item_id) for item in form_set.version(respondent.version).items
                 if item.repeat_of is not None]
        complete = [(answers[a], answers[b]) for a, b in pairs
                    if answers.get(a) is not None and answers.get(b) is not None]
        if complete:
            bin_of[rid] = consistency_bin(sum(x == y for x, y in complete), len(complete))
    respondents = parsed.respondents
    by_sex = {g: _distribution(b for r, b in bin_of.items() if respondents[r].sex == g) for g in sex_groups}
    by_age = {g: _distribution(b for r, b in bin_of.items() if age_of[r] == g) for g in age_groups}
    pairs_per_version = sum(item.repeat_of is not None for item in form_set.versions[0].items)
    return Consistency(bins=list(CONSISTENCY_BINS), edges=CONSISTENCY_EDGES, pairs_per_version=pairs_per_version,
                       overall=_distribution(bin_of.values()), by_sex=by_sex, by_age=by_age,
                       without_pairs=len(respondents) - len(bin_of))


def _counts(form_set: FormSet, parsed: ParsedAnswers, test: list[Answer]) -> Counts:
    rows_per_respondent = Counter(a.respondent for a in test)
    expected = {v.version: sum(not i.practice for i in v.items) for v in form_set.versions}
    absent = sum(expected[r.version] - rows_per_respondent[rid] for rid, r in parsed.respondents.items())
    missing = sum(a.answer is None for a in test)
    return Counts(respondents=len(parsed.respondents), answers=len(test) - missing, missing=missing,
                  absent=absent, practice_excluded=len(parsed.answers) - len(test),
                  rejected_rows=parsed.rejected_count)


def _groups(always: Sequence[str], optional: Sequence[str], present: set[str]) -> list[str]:
    # The study's own groups are always listed (empty ones too), so tables keep their shape.
    return [*always, *(g for g in optional if g in present)]


def analyse(answers: str | bytes | Iterable[Mapping], form_set: FormSet, age_bins: Sequence[int] = (25, 55), *,
            include_repeats: bool = True) -> Analysis:
    """The study's tables for answers to a form set; unusable rows are listed, not dropped."""
    edges = check_bins(age_bins)
    parsed = parse_answers(answers, form_set)
    test = [a for a in parsed.answers if not a.item.practice]
    scored = [a for a in test if a.answer is not None and (include_repeats or a.item.repeat_of is None)]
    design = sorted({(i.emotion, i.intensity) for i in form_set.versions[0].items if not i.practice},
                    key=lambda cell: (choice_index(cell[0]), cell[1]))
    emotions = list(dict.fromkeys(e for e, _ in design))
    respondents = list(parsed.respondents.values())
    age_of = {r.id: age_group(r.age, edges) for r in respondents}
    sexes = _groups(SEX_ORDER[:2], SEX_ORDER[2:], {r.sex for r in respondents})
    ages = _groups(age_labels(edges), (UNSPECIFIED,), set(age_of.values()))
    return Analysis(
        set_key=form_set.key,
        choices=list(ANSWER_CHOICES),
        include_repeats=include_repeats,
        sexes=sexes,
        age_groups=ages,
        counts=_counts(form_set, parsed, test),
        confusion=_confusion(scored, emotions),
        recognition=_recognition(scored, design),
        by_sex=_by_group(scored, {r.id: r.sex for r in respondents}, sexes, emotions),
        by_age=_by_group(scored, age_of, ages, emotions),
        consistency=_consistency(form_set, parsed, sexes, ages, age_of),
        rejected_by_reason=dict(sorted(parsed.rejected_by_reason.items())),
        rejected_rows=parsed.rejected,
    )
