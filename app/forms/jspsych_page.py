"""A ready-to-open jsPsych experiment page for one form version.

`jspsych_index_html(version_doc, runtime_prefix)` writes an ``index.html`` that runs the
version's trials with the jsPsych runtime the service ships (app/web/vendor/jspsych,
`runtime_files()`), found at `runtime_prefix`: a folder beside the page ("jspsych/") when
the page is opened from a downloaded folder (file://, no server, no network), or the
service's /vendor/jspsych/ when it is hosted. Image paths are the version document's
stimuli, used as given (relative paths resolve against the page's folder).

The page asks for a participant id (taken from ?respondent=, ?participant= or
?PROLIFIC_PID= when the URL has one), optional age and sex, then shows each face with the
seven answer buttons in the form's order (a practice face marked "Practice", and counted
apart on the start page), and ends by showing the answers as CSV with a
download button. The CSV has the columns POST /v1/analysis reads (app/forms/answers.py):
respondent, age, sex, version, position, item_id, answer, and rt (ms, ignored there).

Only what the page needs is written into it: the stimulus, item id, version, position and
whether an item is practice. The version document's answer fields (emotion, intensity,
correct response, image key) stay out, so reading the page's source tells nothing.
Classic scripts only: browsers refuse module scripts from file:// pages.
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path
from typing import Any

RUNTIME_DIR = Path(__file__).resolve().parent.parent / "web" / "vendor" / "jspsych"
RUNTIME_FILES = ("jspsych.js", "jspsych.css", "plugin-preload.js", "plugin-image-button-response.js", "LICENSE")
MAX_TRIALS = 10_000
# A relative folder ("jspsych/", "../runtime/") or an http(s) URL ending in "/"; nothing that
# could leave an HTML attribute.
_PREFIX = re.compile(r"^(?:https?://[A-Za-z0-9.:\[\]-]+)?[A-Za-z0-9._~/%-]*/$|^$")
_TRIAL_FIELDS = ("stimulus", "item_id", "version", "position")


class PageError(ValueError):
    """A version document or runtime prefix the page cannot be written from."""


def runtime_files() -> dict[str, bytes]:
    """The files a page's runtime folder must hold, by name."""
    return {name: (RUNTIME_DIR / name).read_bytes() for name in RUNTIME_FILES}


def _trials(version_doc: dict[str, Any]) -> list[dict[str, Any]]:
    rows = version_doc.get("timeline_variables")
    if not isinstance(rows, list) or not rows:
        raise PageError("the version document has no timeline_variables; "
                        "expected a jspsych export of one version")
    if len(rows) > MAX_TRIALS:
        raise PageError(f"the version has {len(rows)} trials; at most {MAX_TRIALS}")
    trials = []
    for k, row in enumerate(rows):
        missing = [f for f in _TRIAL_FIELDS if not isinstance(row, dict) or row.get(f) in (None, "")]
        if missing:
            raise PageError(f"timeline_variables[{k}] lacks {', '.join(missing)}; "
                            "allowed: rows of a jspsych export")
        trials.append({"stimulus": str(row["stimulus"]), "item_id": str(row["item_id"]),
                       "version": int(row["version"]), "position": int(row["position"]),
                       "practice": bool(row.get("practice", False))})
    return trials


def _choices(version_doc: dict[str, Any]) -> list[str]:
    choices = version_doc.get("choices")
    if not isinstance(choices, list) or not choices or not all(isinstance(c, str) and c for c in choices):
        raise PageError(f"choices is {choices!r}; allowed: a non-empty list of answer names")
    return choices


def _script_json(value: Any) -> str:
    # Inside <script>: no "</script>", no "<!--", and JavaScript's own line separators escaped.
    text = json.dumps(value, ensure_ascii=False, separators=(",", ":"))
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026") \
        .replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")


def _faces(n: int, what: str = "faces") -> str:
    return f"{n} {what[:-1] if n == 1 else what}"


def _count_text(trials: list[dict[str, Any]]) -> str:
    """What the start page says the participant will see: practice faces are counted, apart."""
    practice = sum(1 for t in trials if t["practice"])
    test = len(trials) - practice
    if not practice:
        return _faces(test)
    return f"{_faces(practice, 'practice faces')}, then {_faces(test)}"


def jspsych_index_html(version_doc: dict[str, Any], runtime_prefix: str) -> str:
    """The experiment page of one version (a dict as `to_jspsych(form_set, version)` gives)."""
    if not _PREFIX.fullmatch(runtime_prefix):
        raise PageError(f"runtime_prefix {runtime_prefix!r} is not a folder path or URL ending in '/'; "
                        "allowed: e.g. 'jspsych/' or 'https://example.org/vendor/jspsych/'")
    trials = _trials(version_doc)
    config = {"choices": _choices(version_doc), "trials": trials,
              "version": trials[0]["version"], "set_key": str(version_doc.get("set_key", ""))}
    prefix = html.escape(runtime_prefix, quote=True)
    return (_TEMPLATE.replace("{{PREFIX}}", prefix)
            .replace("{{VERSION}}", str(config["version"]))
            .replace("{{COUNT}}", _count_text(trials))
            .replace("{{CONFIG}}", _script_json(config)))


_TEMPLATE = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Face study, form {{VERSION}}</title>
<link rel="stylesheet" href="{{PREFIX}}jspsych.css">
<script src="{{PREFIX}}jspsych.js"></script>
<script src="{{PREFIX}}plugin-preload.js"></script>
<script src="{{PREFIX}}plugin-image-button-response.js"></script>
<style>
  body { font-family: system-ui, sans-serif; color: #1b1f24; margin: 0; }
  #start, #results { max-width: 40rem; margin: 2rem auto; padding: 0 1rem; line-height: 1.5; }
  label { display: block; font-weight: 600; margin-top: 1rem; }
  input, select, button { font: inherit; padding: 0.4rem 0.6rem; min-height: 44px; }
  button, .button { background: #0b5cad; color: #fff; border: 0; border-radius: 6px; padding: 0.5rem 1.2rem;
                    margin-top: 1rem; display: inline-block; text-decoration: none; }
  textarea { width: 100%; min-height: 12rem; font-family: ui-monospace, monospace; }
  .jspsych-btn { margin: 0.3rem; min-height: 44px; }
  #jspsych-target img { max-width: min(90vw, 420px); height: auto; }
  /* As the study pages mark a practice face. */
  .badge { display: table; padding: 2px 10px; border-radius: 10px; background: #f3f5f8; font-size: 0.85rem;
           border: 1px solid #d8dde5; margin: 0.5rem auto; }  /* a line of its own, above the inline image */
</style>
</head>
<body>
<main>
<form id="start">
  <h1>Face study</h1>
  <p>You will see {{COUNT}}, one at a time. For each face, choose the emotion it shows. There are no
    right or wrong reactions: answer with your first impression.</p>
  <label for="respondent">Participant ID</label>
  <input id="respondent" name="respondent" required maxlength="64" autocomplete="off">
  <label for="age">Age (optional)</label>
  <input id="age" name="age" type="number" min="0" max="130" step="1">
  <label for="sex">Sex (optional)</label>
  <select id="sex" name="sex"><option value=""></option><option value="female">female</option>
    <option value="male">male</option><option value="other">other</option></select>
  <button type="submit" id="begin">Begin</button>
</form>
<div id="jspsych-target"></div>
<section id="results" hidden>
  <h1>Thank you</h1>
  <p>These are your answers. Download them and send the file to the researcher.</p>
  <p><a id="download" class="button" download="answers.csv" href="#">Download the answers (CSV)</a></p>
  <label for="csv">Answers (CSV)</label>
  <textarea id="csv" readonly></textarea>
</section>
</main>
<script id="facestim-config" type="application/json">{{CONFIG}}</script>
<script>
"use strict";
(function () {
  var config = JSON.parse(document.getElementById("facestim-config").textContent);
  var COLUMNS = ["respondent", "age", "sex", "version", "position", "item_id", "answer", "rt"];
  var params = new URLSearchParams(location.search);
  var given = params.get("respondent") || params.get("participant") || params.get("PROLIFIC_PID");
  if (given) document.getElementById("respondent").value = given.slice(0, 64);

  // CSV cells a spreadsheet could run (=, +, -, @, tab, CR first) get a leading apostrophe.
  function cell(value) {
    var text = value === null || value === undefined ? "" : String(value);
    text = text.replace(/[\\u0000-\\u0008\\u000b\\u000c\\u000e-\\u001f]/g, "");  // control characters
    if (/^[=+\\-@\\t\\r]/.test(text)) text = "'" + text;
    return /[",\\r\\n]/.test(text) ? '"' + text.replace(/"/g, '""') + '"' : text;
  }

  function finish(jsPsych, person) {
    var rows = jsPsych.data.get().filter({facestim: "answer"}).values();
    var lines = [COLUMNS.join(",")].concat(rows.map(function (r) {
      return [person.respondent, person.age, person.sex, r.version, r.position, r.item_id, r.answer,
              r.rt === null ? "" : Math.round(r.rt)].map(cell).join(",");
    }));
    var csv = lines.join("\\r\\n") + "\\r\\n";
    document.getElementById("jspsych-target").hidden = true;
    document.getElementById("csv").value = csv;
    var link = document.getElementById("download");
    link.href = URL.createObjectURL(new Blob([csv], {type: "text/csv"}));
    var safe = person.respondent.replace(/[^A-Za-z0-9_-]/g, "_");
    link.download = "answers-form" + config.version + "-" + safe + ".csv";
    document.getElementById("results").hidden = false;
  }

  document.getElementById("start").addEventListener("submit", function (event) {
    event.preventDefault();
    var person = {respondent: document.getElementById("respondent").value.trim(),
                  age: document.getElementById("age").value, sex: document.getElementById("sex").value};
    if (!person.respondent) return;
    document.getElementById("start").hidden = true;
    var jsPsych = initJsPsych({display_element: "jspsych-target",
                               on_finish: function () { finish(jsPsych, person); }});
    var images = config.trials.map(function (t) { return t.stimulus; })
      .filter(function (s, k, all) { return all.indexOf(s) === k; });
    var face = {
      type: jsPsychImageButtonResponse,
      stimulus: jsPsych.timelineVariable("stimulus"),
      choices: config.choices,
      button_layout: "flex",
      prompt: "<p>Which emotion does this face show?</p>",
      // A practice face carries a badge above it, as on the study pages, so nobody takes it for a counted one.
      on_load: function () {
        if (!jsPsych.evaluateTimelineVariable("practice")) return;
        var badge = document.createElement("p");
        badge.className = "badge";
        badge.textContent = "Practice";
        var root = jsPsych.getDisplayElement();
        root.insertBefore(badge, root.firstChild);
      },
      stimulus_height: 400,
      maintain_aspect_ratio: true,
      render_on_canvas: false,
      data: {facestim: "answer", item_id: jsPsych.timelineVariable("item_id"),
             version: jsPsych.timelineVariable("version"), position: jsPsych.timelineVariable("position")},
      on_finish: function (data) { data.answer = data.response === null ? "" : config.choices[data.response]; }
    };
    jsPsych.run([
      {type: jsPsychPreload, images: images, message: "<p>Loading the faces…</p>", show_detailed_errors: true},
      {timeline: [face], timeline_variables: config.trials}
    ]);
  });
})();
</script>
</body>
</html>
"""
