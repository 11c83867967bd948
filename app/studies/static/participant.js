// The participant's page: consent -> demographics -> one face at a time -> thank you.
// The server keeps the state; this page only shows it, so a reload resumes where it was.
"use strict";

(function () {
  const { api, el, show, problemText, sleep, LABELS } = Study;
  const root = document.getElementById("app");
  const studyId = decodeURIComponent(location.pathname.split("/")[2] || "");
  const base = "/v1/studies/" + encodeURIComponent(studyId);
  const storageKey = "facestim-study-" + studyId;
  let info = null;
  let token = null;

  function remember(value) {
    token = value;
    try { localStorage.setItem(storageKey, value); } catch (err) { /* private mode: no resume */ }
  }

  function forget() {
    token = null;
    try { localStorage.removeItem(storageKey); } catch (err) { /* nothing kept */ }
  }

  function message(title, text, ...extra) {
    show(root, el("h1", {}, title), text ? el("p", {}, text) : null, ...extra);
  }

  // Writes are idempotent on the server, so a lost connection is retried with the same body.
  async function send(method, path, body) {
    for (let attempt = 0; ; attempt++) {
      try {
        return await api(method, path, body, token);
      } catch (err) {
        if (err.status !== 0 && err.status < 500) throw err;
        setStatus("Connection lost. Retrying…");
        await sleep(Math.min(8000, 500 * 2 ** attempt));
      }
    }
  }

  function setStatus(text) {
    const node = document.getElementById("status");
    if (node) node.textContent = text;
  }

  // The service now draws this study's faces with another model than the study was made with:
  // only the researcher can put that right (by running the study's version), so say so plainly.
  function modelChanged(err) {
    return err && err.status === 409 && err.problem && /\/model-changed$/.test(err.problem.type || "");
  }

  function paused() {
    message("This study is paused",
      "It cannot show its faces right now. Anything you have answered is saved. " +
      "Please try again later, or let the researcher know.");
  }

  function paragraphs(text) {
    return text.split(/\n\s*\n/).map((p) => el("p", { class: "prewrap" }, p));
  }

  function consent() {
    const agree = el("button", { class: "primary", id: "agree", onclick: start }, "I agree, start");
    const decline = el("button", {
      id: "decline",
      onclick: () => message("Thank you", "You chose not to take part. You can close this page."),
    }, "I do not agree");
    show(root, el("h1", {}, info.title), el("div", { class: "consent" }, paragraphs(info.consent)),
      el("p", { class: "muted" }, `${info.items} faces, one at a time.`),
      el("div", { class: "actions" }, agree, decline), el("p", { id: "status", class: "error", role: "alert" }));
  }

  async function start() {
    document.getElementById("agree").disabled = true;
    try {
      const created = await api("POST", base + "/sessions", { consent: true });
      remember(created.token);
      render(created.state);
    } catch (err) {
      document.getElementById("agree").disabled = false;
      if (err.status === 429) setStatus("Many people are starting right now. Please try again in a minute.");
      else if (modelChanged(err)) paused();
      else if (err.status === 409) message("This study is not taking participants", problemText(err));
      else setStatus(problemText(err));
    }
  }

  function demographics(state) {
    const asked = info.demographics;
    const fields = [];
    if (asked.age) {
      fields.push(el("label", {}, "Age (years)",
        el("input", { name: "age", type: "number", min: 0, max: 130, inputmode: "numeric", required: asked.required })));
    }
    if (asked.sex) {
      const options = [["female", "Female"], ["male", "Male"], ["other", "Other"], ["unspecified", "Prefer not to say"]];
      fields.push(el("fieldset", {}, el("legend", {}, "Sex"),
        options.map(([value, label]) => el("label", { class: "check" },
          el("input", { type: "radio", name: "sex", value }), label))));
    }
    for (const q of asked.questions) {
      if (q.kind === "choice") {
        fields.push(el("label", {}, q.label, el("select", { name: "q_" + q.id },
          el("option", { value: "" }, "—"), q.options.map((o) => el("option", { value: o }, o)))));
      } else {
        fields.push(el("label", {}, q.label, el("input", {
          name: "q_" + q.id, type: q.kind === "number" ? "number" : "text", min: q.min, max: q.max, maxlength: 200,
        })));
      }
    }
    const form = el("form", { id: "demographics", novalidate: true }, fields,
      el("p", { id: "status", class: "error", role: "alert" }),
      el("button", { type: "submit", class: "primary" }, "Continue"));
    form.addEventListener("submit", async (event) => {
      event.preventDefault();
      const data = new FormData(form);
      const body = { answers: {} };
      if (asked.age && data.get("age") !== "") body.age = Number(data.get("age"));
      if (asked.sex && data.get("sex")) body.sex = data.get("sex");
      for (const q of asked.questions) {
        const value = data.get("q_" + q.id);
        if (value !== null && value !== "") body.answers[q.id] = q.kind === "number" ? Number(value) : value;
      }
      form.querySelector("button").disabled = true;
      try {
        render(await send("POST", base + "/session/demographics", body));
      } catch (err) {
        form.querySelector("button").disabled = false;
        if (modelChanged(err)) return paused();
        setStatus(problemText(err));
      }
    });
    show(root, el("h1", {}, "About you"), el("p", { class: "muted" }, "Used only to compare groups of participants."),
      form);
  }

  function progress(state) {
    const { answered, total } = state.progress;
    return el("div", { class: "progress", role: "progressbar", "aria-valuemin": 0, "aria-valuemax": total,
                       "aria-valuenow": answered, "aria-label": "Progress" },
      el("div", { class: "bar", style: null }), el("span", {}, `${answered} of ${total} answered`));
  }

  // Back cannot go back to an answered face (the server refuses it anyway): the browser's Back
  // button keeps the face being answered on the screen instead of leaving the study.
  let guarded = false;
  function guardBack() {
    if (guarded) return;
    guarded = true;
    history.pushState({ study: studyId }, "", location.href);
    window.addEventListener("popstate", () => history.pushState({ study: studyId }, "", location.href));
  }

  function item(state) {
    guardBack();
    const current = state.item;
    const choices = [...info.choices, ...(info.dont_know ? ["dont_know"] : [])];
    const buttons = choices.map((choice) => el("button", {
      class: choice === "dont_know" ? "choice secondary" : "choice", "data-answer": choice, disabled: true,
    }, LABELS[choice] || choice));
    const image = el("img", { class: "face", alt: "A drawn face", width: 420, height: 420 });
    const bar = progress(state);
    bar.querySelector(".bar").style.width = (100 * state.progress.answered / state.progress.total) + "%";
    show(root, bar, current.practice ? el("p", { class: "badge" }, "Practice") : null,
      el("h1", { class: "question" }, "Which emotion does this face show?"),
      el("div", { class: "stage" }, image), el("div", { class: "choices" }, buttons),
      el("p", { id: "status", class: "muted", role: "status" },
        current.time_limit_ms ? `Answer within ${Math.round(current.time_limit_ms / 1000)} seconds.` : null));
    let shownAt = null;
    let timer = null;
    let sent = false;
    async function answer(choice, elapsed) {
      if (sent) return;
      sent = true;
      clearTimeout(timer);
      buttons.forEach((b) => { b.disabled = true; });
      const body = { position: current.position, answer: choice, response_ms: Math.max(0, Math.round(elapsed)) };
      try {
        render(await send("POST", base + "/session/answers", body));
      } catch (err) {
        // Out of turn or answered already (another tab, or a lost reply): show what the server has.
        if (err.status === 409 || err.status === 422) return resume();
        setStatus(problemText(err));
      }
    }
    buttons.forEach((b) => b.addEventListener("click", () => answer(b.dataset.answer, performance.now() - shownAt)));
    image.addEventListener("load", () => {
      // The face is drawn on the next frame: time from then, not from when the request went out.
      requestAnimationFrame(() => requestAnimationFrame(() => {
        shownAt = performance.now();
        buttons.forEach((b) => { b.disabled = false; });
        if (current.time_limit_ms) timer = setTimeout(() => answer("timeout", current.time_limit_ms), current.time_limit_ms);
      }));
    });
    image.addEventListener("error", () => setStatus("The face could not be loaded. Reload the page to try again."));
    image.src = current.stimulus;
    if (state.next_stimulus) new Image().src = state.next_stimulus;
  }

  function done(state) {
    const code = state.completion_code;
    show(root, el("h1", {}, "Thank you!"), el("p", {}, "Your answers have been saved. You can close this page."),
      code ? el("div", { class: "code" }, el("p", {}, "Your completion code:"), el("p", { class: "big", id: "code" }, code))
           : null);
  }

  function render(state) {
    if (state.stage === "demographics") return demographics(state);
    if (state.stage === "items") return item(state);
    if (state.stage === "done") return done(state);
    if (state.stage === "expired") {
      return message("Time is up", "The time for this study has run out. The answers you gave are saved. Thank you!");
    }
    message("Something went wrong", "Reload the page to continue.");
  }

  async function resume() {
    try {
      render(await send("GET", base + "/session"));
    } catch (err) {
      if (err.status === 401) { forget(); return consent(); }
      if (modelChanged(err)) return paused();
      message("Something went wrong", problemText(err));
    }
  }

  async function main() {
    try {
      info = await send("GET", base);
    } catch (err) {
      return message("This link does not lead to a study", "Check the link you were given.");
    }
    document.title = info.title;
    try { token = localStorage.getItem(storageKey); } catch (err) { token = null; }
    if (token) return resume();
    if (!info.open) return message("This study is closed", "It is not taking new participants. Thank you for your interest.");
    consent();
  }

  main();
})();
