// The researcher's page: responses so far, the source study's tables and figures, downloads.
// The admin token is in the URL fragment (never sent to the server by the browser) and goes
// to the API in the Authorization header only.
"use strict";

(function () {
  const { api, blobUrl, el, show, problemText, LABELS } = Study;
  const root = document.getElementById("app");
  const studyId = decodeURIComponent(location.pathname.split("/")[2] || "");
  const base = "/v1/studies/" + encodeURIComponent(studyId);
  const token = location.hash.slice(1);
  const REFRESH_MS = 15000;
  let chartUrls = [];
  let timer = null;
  let shown = null;  // what the page shows: redrawn only when an answer or a session came in

  const notice = (title, text) => show(root, el("section", {}, el("h1", {}, title), el("p", {}, text)));
  const pct = (p) => (p === null || p === undefined ? "–" : Math.round(p) + "%");
  const label = (name) => LABELS[name] || name;

  // A table wider than a phone scrolls inside its own box, not the page; focusable so keys scroll it too.
  function table(head, rows, options = {}) {
    return el("div", { class: "scroll-x", role: "region", tabindex: "0", "aria-label": options.caption || head[0] },
      el("table", { class: options.class },
      options.caption ? el("caption", {}, options.caption) : null,
      el("thead", {}, el("tr", {}, head.map((h) => el("th", { scope: "col" }, h)))),
      el("tbody", {}, rows.map((cells) => el("tr", {}, cells.map((c, i) =>
        i === 0 ? el("th", { scope: "row" }, c) : (c instanceof Node ? el("td", {}, c) : el("td", {}, c))))))));
  }

  function confusion(analysis) {
    const c = analysis.confusion;
    const rows = c.true_emotions.map((truth, i) => [label(truth),
      ...c.row_percent[i].map((p, j) => {
        const cell = el("span", { title: `${c.counts[i][j]} of ${c.row_totals[i]}` }, pct(p));
        if (c.answers[j] === truth) cell.className = "hit";
        return cell;
      }), String(c.row_totals[i])]);
    return table(["Shown \\ answered", ...c.answers.map(label), "answers"], rows,
      { class: "matrix", caption: "Confusion matrix, row % (the source study's Table 4.1)" });
  }

  function recognition(analysis) {
    const levels = [...new Set(analysis.recognition.filter((r) => r.emotion !== "neutral").map((r) => r.intensity))];
    const emotions = [...new Set(analysis.recognition.map((r) => r.emotion))];
    const cell = (e, i) => analysis.recognition.find((r) => r.emotion === e && r.intensity === i);
    const rows = emotions.map((e) => [label(e), ...(e === "neutral"
      ? [pct(cell(e, 0) && cell(e, 0).percent), ...levels.slice(1).map(() => "")]
      : levels.map((i) => { const r = cell(e, i); return r ? `${pct(r.percent)} (${r.n})` : "–"; }))]);
    return table(["Emotion", ...levels.map((i) => i + " %")], rows,
      { caption: "Recognized, by emotion and intensity (Figure 4.2); neutral in the first column" });
  }

  function consistency(analysis) {
    const c = analysis.consistency;
    const row = (name, d) => [name, ...c.bins.map((b) => pct(d.percent[b])), String(d.respondents)];
    const rows = [row("All", c.overall), ...Object.entries(c.by_sex).map(([g, d]) => row(label(g), d)),
      ...Object.entries(c.by_age).map(([g, d]) => row(g === "unspecified" ? "age not given" : g + " years", d))];
    return table(["Group", ...c.bins, "respondents"], rows,
      { caption: `Same answer to both showings of a repeated face (Table 4.2; ${c.pairs_per_version} pairs per form)` });
  }

  function download(name, path) {
    return el("button", {
      class: "link", onclick: async () => {
        const url = await blobUrl(path, token);
        const a = el("a", { href: url, download: name });
        document.body.append(a);
        a.click();
        a.remove();
        setTimeout(() => URL.revokeObjectURL(url), 10000);
      },
    }, name);
  }

  async function charts(container) {
    chartUrls.forEach((u) => URL.revokeObjectURL(u));
    chartUrls = [];
    const names = [["confusion", "Confusion matrix"], ["recognition", "Recognition by intensity"],
                   ["sex", "Recognition by sex"], ["age", "Recognition by age group"]];
    const figures = [];
    for (const [chart, title] of names) {
      const url = await blobUrl(`${base}/analysis?format=svg&chart=${chart}`, token);
      chartUrls.push(url);
      figures.push(el("figure", {}, el("img", { src: url, alt: title, class: "chart" }), el("figcaption", {}, title)));
    }
    container.replaceChildren(...figures);
  }

  // What draws the study's faces: a study answers its participants only while the service runs
  // the model it was created under (GET /version names it).
  function model(m) {
    const named = (d) => "facestim " + d.package + " (model key " + d.model_key + ")";
    if (!m.study) return el("p", { class: "muted", id: "model" }, "Faces drawn by " + named(m.service) +
      "; this study was created before studies kept their model.");
    if (m.same) return el("p", { class: "muted", id: "model" }, "Faces drawn by " + named(m.study) + ".");
    return el("p", { class: "error", id: "model", role: "alert" }, "This study was created under " + named(m.study) +
      ", and this service runs " + named(m.service) + ": participants are told the study is paused until " +
      "the study's version runs again.");
  }

  async function toggle(summary) {
    await api("PATCH", base, { open: !summary.open }, token);
    refresh();
  }

  async function remove(summary) {
    const typed = prompt(`Delete the study and every answer in it? This cannot be undone.\nType DELETE to confirm.`);
    if (typed !== "DELETE") return;
    await api("DELETE", base, null, token);
    clearInterval(timer);
    notice("Study deleted", "The study, its sessions and its answers are gone.");
  }

  async function refresh() {
    let summary, analysis;
    const updated = document.getElementById("updated");
    try {
      summary = await api("GET", base + "/summary", null, token);
      const key = JSON.stringify([summary.open, summary.sessions, summary.by_version]);
      if (key === shown && updated) {  // nothing new: the analysis is not asked for again
        updated.textContent = "Updated " + new Date().toLocaleTimeString();
        return;
      }
      analysis = await api("GET", base + "/analysis", null, token);
      shown = key;
    } catch (err) {
      if (err.status === 401) {
        clearInterval(timer);
        return notice("This page needs the admin link",
          "Open the admin link you were given when the study was created (it ends with #…).");
      }
      if (err.status === 404) {
        clearInterval(timer);
        return notice("No such study", "It may have been deleted.");
      }
      if (updated) updated.textContent = "Could not refresh: " + problemText(err);
      return;
    }
    const s = summary.sessions;
    const link = location.origin + summary.participant_url;
    const chartBox = el("div", { class: "charts" }, el("p", { class: "muted" }, "Loading charts…"));
    document.title = summary.settings.title + " — results";
    show(root,
      el("header", {}, el("h1", {}, summary.settings.title),
        el("p", {}, el("span", { class: summary.open ? "badge open" : "badge closed", id: "state" },
          summary.open ? "open" : "closed"), " Participant link: ", el("a", { href: link, id: "participant-link" }, link)),
        el("div", { class: "actions" },
          el("button", { onclick: () => toggle(summary), id: "toggle" }, summary.open ? "Close the study" : "Open the study"),
          el("label", { class: "check" }, el("input", { type: "checkbox", id: "live", checked: timer !== null,
            onchange: (e) => setLive(e.target.checked) }), "Update every 15 s"),
          el("span", { id: "updated", class: "muted" }, "Updated " + new Date().toLocaleTimeString())),
        model(summary.model)),
      el("section", {}, el("h2", {}, "Responses"),
        el("div", { class: "stats" },
          [["started", s.started], ["completed", s.completed], ["in progress", s.in_progress], ["answers", s.answers]]
            .map(([name, n]) => el("div", { class: "stat" }, el("span", { class: "big", id: "n-" + name.replace(" ", "-") },
              String(n)), el("span", {}, name)))),
        table(["Version", "started", "completed"], summary.by_version.map((v) =>
          [String(v.version), String(v.started), String(v.completed)]), { class: "compact" })),
      el("section", {}, el("h2", {}, "Recognition"), confusion(analysis), recognition(analysis), chartBox),
      el("section", {}, el("h2", {}, "Consistency of repeated faces"), consistency(analysis)),
      el("section", {}, el("h2", {}, "Downloads"),
        el("p", {}, download(`answers-${studyId}.csv`, base + "/answers.csv"),
          " — one row per answer, in the format POST /v1/analysis reads, with response times"),
        el("p", {}, download(`analysis-${studyId}.json`, base + "/analysis"),
          ...["confusion", "recognition", "recognition_by_group", "consistency", "counts"].map((t) =>
            [" ", download(`${t}.csv`, `${base}/analysis?format=csv&table=${t}`)]))),
      el("section", { class: "danger" }, el("h2", {}, "Delete"),
        el("p", {}, "Deleting removes the study, its sessions and every answer from the database."),
        el("button", { class: "danger", onclick: () => remove(summary) }, "Delete the study")));
    charts(chartBox).catch(() => { chartBox.textContent = "The charts could not be loaded."; });
  }

  function setLive(on) {
    clearInterval(timer);
    timer = on ? setInterval(refresh, REFRESH_MS) : null;
  }

  if (!token) {
    notice("This page needs the admin link",
      "Open the admin link you were given when the study was created (it ends with #…).");
  } else {
    setLive(true);
    refresh();
  }
})();
