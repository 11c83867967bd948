"""Spreadsheets of one version's trials for PsychoPy and Gorilla.

Both are written one file per version: a participant is shown one version, and the rows are
already in that version's constrained order, so neither tool should shuffle them again (its
own shuffle would not keep equal emotions apart nor repeats away from their originals).
Image cells hold file paths inside the bundle from `app.forms.exports.stream_zip`, the URL
is kept in its own column.
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Sequence

from app.forms.design import FormItem, FormSet

# PsychoPy turns condition columns into Python variables: a name must start with a letter
# and hold only ASCII letters, digits and underscores.
PSYCHOPY_COLUMN_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")

PSYCHOPY_COLUMNS = ("item_id", "version", "position", "image", "image_url", "image_key",
                    "correct_answer", "emotion", "intensity", "seed", "population",
                    "repeat_of", "practice")

# Gorilla Task Builder spreadsheets: `randomise_trials` (rows sharing a number are shuffled
# together; blank keeps the row in place), `display` (the display a row shows), `ANSWER`
# (the correct response, compared with the response text), then any stimulus and metadata
# columns, which Gorilla copies into the results.
GORILLA_COLUMNS = ("randomise_trials", "display", "ANSWER", "Stimulus", "item_id", "version",
                   "position", "emotion", "intensity", "seed", "population", "repeat_of",
                   "practice", "image_key", "image_url")


def image_path(item: FormItem, fmt: str) -> str:
    """Where the bundle stores an item's image in a given format."""
    return f"images/{fmt}/{item.key}.{fmt}"


def _cell(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    text = str(value)
    # Cells are read by tools that split naively on commas; none of ours should hold one.
    if "," in text or "\n" in text or '"' in text:
        raise ValueError(f"cell value {text!r} holds a comma, quote or newline")
    return text


def _write(columns: Sequence[str], rows: list[dict[str, object]]) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in columns])
    return out.getvalue()


def _common(item: FormItem) -> dict[str, object]:
    return {"item_id": item.item_id, "version": item.version, "position": item.position,
            "emotion": item.emotion, "intensity": item.intensity, "seed": item.seed,
            "population": item.population, "repeat_of": item.repeat_of, "practice": item.practice,
            "image_key": item.key, "image_url": item.url}


def psychopy_csv(form_set: FormSet, version: int, image_format: str | None = None) -> str:
    """A PsychoPy conditions file for one version; loop it with loopType 'sequential'.

    `image` is relative to the bundle's root, where the experiment file is expected.
    """
    fmt = image_format or form_set.spec.image_format
    rows = [{**_common(item), "image": image_path(item, fmt), "correct_answer": item.correct_answer}
            for item in form_set.version(version).items]
    return _write(PSYCHOPY_COLUMNS, rows)


def gorilla_csv(form_set: FormSet, version: int, image_format: str | None = None, *,
                display: str = "trial", practice_display: str = "practice",
                instructions_display: str | None = None, end_display: str | None = None) -> str:
    """A Gorilla spreadsheet for one version.

    `Stimulus` is the image's file name as uploaded to the task's stimuli (Gorilla's stimuli
    are one flat folder), `ANSWER` the emotion name, to match response buttons labelled with
    the choices. Optional first and last rows show an instructions and an end display.
    """
    fmt = image_format or form_set.spec.image_format
    rows: list[dict[str, object]] = []
    if instructions_display:
        rows.append({"display": instructions_display})
    for item in form_set.version(version).items:
        rows.append({**_common(item), "display": practice_display if item.practice else display,
                     "ANSWER": item.correct_answer, "Stimulus": image_path(item, fmt).rsplit("/", 1)[1]})
    if end_display:
        rows.append({"display": end_display})
    return _write(GORILLA_COLUMNS, rows)
