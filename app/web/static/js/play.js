// The playground: every face parameter as a control, the face redrawn as they move.
//
// The page's own query string holds the settings, in the same names and form as a face URL
// (plus format), so a copied link reproduces the face. Only values that differ from the
// service's defaults are written, except emotion, intensity and seed. A value the controls cannot
// show (an unknown emotion or variant, a mixture of populations, an AU the page does not list) is
// kept as it was given and sent: the service, not the page, says what is wrong with it.
import {ProblemError, debounce, el, getJSON, problemText, randomSeed} from "./common.js";
import {renderManifest} from "./manifest.js";

const DEFAULTS = {
  mode: "emotion", emotion: "happiness", intensity: "100", variant: "", seed: "7", population: "", age: "",
  asymmetry: "0", ruleset: "", stroke: "#000000", background: "#ffffff", transparent: false,
  line_width: "1", padding: "0.04", crop: "head", size: "512", format: "svg",
};
const DEBOUNCE_MS = 150;
const $ = (id) => document.getElementById(id);

let catalogue = null;  // {emotions, letters, units, rulesets, populations}
let state = {...DEFAULTS, blend: {}, aus: {}};
let controller = null;  // aborts the previous image request when a newer one starts
let shownURL = null;    // the object URL on screen, revoked when replaced

async function loadCatalogue() {
  const [emotions, units, rulesets, populations] = await Promise.all(
    ["/v1/emotions", "/v1/action-units", "/v1/rulesets", "/v1/populations"].map((p) => getJSON(p)));
  return {
    emotions: emotions.emotions,
    letters: emotions.intensity_letters.values,
    units: units.action_units.map((u) => ({number: u.number, name: u.name})),
    rulesets, populations,
  };
}

// -- state <-> URL -----------------------------------------------------------------------------

function readURL(search) {
  const q = new URLSearchParams(search);
  const next = {...DEFAULTS, blend: {}, aus: {}};
  for (const name of ["emotion", "intensity", "variant", "seed", "population", "age", "asymmetry", "ruleset", "stroke",
                      "line_width", "padding", "crop", "size", "format"]) {
    if (q.has(name)) next[name] = q.get(name);
  }
  if (q.has("background")) {
    if (q.get("background") === "transparent") next.transparent = true;
    else next.background = q.get("background");
  }
  if (q.has("blend")) {
    next.mode = "blend";
    for (const item of q.get("blend").split(",")) {
      const [emotion, weight] = item.split(":");
      if (emotion && weight !== undefined) next.blend[emotion] = weight;
    }
  }
  if (q.has("aus")) {
    for (const item of q.get("aus").split(",")) {
      const [au, value] = item.split(":");
      if (au) next.aus[au] = value === undefined ? "100" : value;
    }
  }
  return next;
}

/** An emotion's id for any name the service accepts (a synonym such as "angry" is anger). */
function emotionId(name) {
  const wanted = name.trim().toLowerCase();
  const found = catalogue.emotions.find((e) => e.id === wanted || (e.synonyms || []).includes(wanted));
  return found ? found.id : name;
}

/** An AU's value as a percentage: a FACS letter (A-E) is its fraction; NaN for what the page cannot read. */
function auPercent(value) {
  if (Object.hasOwn(catalogue.letters, value)) return Math.round(catalogue.letters[value] * 100);
  return value === "" ? NaN : Number(value);
}

function listedUnit(au) {
  return catalogue.units.some((u) => String(u.number) === au);
}

/** The age curve the population names, or undefined. */
function ageCurve() {
  return (catalogue.populations.curves || []).find((c) => c.id === state.population);
}

function rulesetId() {
  return state.ruleset || catalogue.rulesets.default;
}

function activeUnits() {
  const rs = catalogue.rulesets.rulesets.find((r) => r.id === rulesetId());
  return new Set((rs ? rs.units : []).filter((u) => !u.includes("+")));
}

/** The face query, in the service's URL order; without format (the path's suffix says it). */
function faceQuery() {
  const q = new URLSearchParams();
  const blend = Object.entries(state.blend).filter(([, w]) => Number(w) > 0);
  if (state.mode === "blend" && blend.length) {
    q.set("blend", blend.map(([e, w]) => `${e}:${w}`).join(","));
  } else {
    q.set("emotion", state.mode === "blend" ? "neutral" : state.emotion);
  }
  const units = activeUnits();
  // An AU the rule set lacks is greyed out and left out; one the page does not list is the service's to judge.
  const aus = Object.entries(state.aus).filter(([au, v]) => auPercent(v) !== 0 && (units.has(au) || !listedUnit(au)))
    .sort((a, b) => Number(a[0]) - Number(b[0]));
  if (aus.length) q.set("aus", aus.map(([au, v]) => `${au}:${v}`).join(","));
  if (state.mode === "emotion" && state.variant) q.set("variant", state.variant);
  if (state.mode === "emotion") q.set("intensity", state.intensity);
  q.set("seed", state.seed.trim() || "0");
  if (state.population) q.set("population", state.population);
  if (state.age !== "") q.set("age", state.age);
  if (state.asymmetry !== "0") q.set("asymmetry", state.asymmetry);
  if (state.ruleset) q.set("ruleset", state.ruleset);
  if (state.size !== DEFAULTS.size) q.set("size", state.size);
  if (state.stroke !== DEFAULTS.stroke) q.set("stroke", state.stroke);
  if (state.transparent) q.set("background", "transparent");
  else if (state.background !== DEFAULTS.background) q.set("background", state.background);
  if (state.line_width !== DEFAULTS.line_width) q.set("line_width", state.line_width);
  if (state.padding !== DEFAULTS.padding) q.set("padding", state.padding);
  if (state.crop !== DEFAULTS.crop) q.set("crop", state.crop);
  return q;
}

function faceURL(format, query = faceQuery()) {
  return `${location.origin}/v1/faces.${format}?${query}`;
}

function describe() {
  const who = `person ${state.seed || 0}`;
  if (state.mode === "blend") {
    const parts = Object.entries(state.blend).filter(([, w]) => Number(w) > 0).map(([e, w]) => `${e} ${w}%`);
    return `Face: a blend of ${parts.join(" and ") || "nothing (neutral)"}, ${who}`;
  }
  return `Face: ${state.emotion} at ${state.intensity}%, ${who}`;
}

// -- controls ------------------------------------------------------------------------------------

function option(value, text, selected) {
  return el("option", {value, selected: selected ? "selected" : null, text});
}

function fillVariants() {
  const emotion = catalogue.emotions.find((e) => e.id === state.emotion);
  const prototype = emotion ? emotion.prototype[rulesetId()] : undefined;
  const variants = emotion ? emotion.variants.filter((v) => v.id !== prototype) : [];
  const known = state.variant === "" || state.variant === "random" || state.variant === prototype ||
    variants.some((v) => v.id === state.variant);
  $("variant").replaceChildren(
    option("", prototype ? `the rule set's prototype (${prototype})` : "the rule set's prototype", state.variant === ""),
    ...variants.map((v) => option(v.id, `${v.id}: AU ${v.aus || "none"}`, v.id === state.variant)),
    option("random", "random (chosen by the seed)", state.variant === "random"),
    ...(known ? [] : [option(state.variant, `${state.variant} (as in the link)`, true)]));
  $("variant").value = state.variant === prototype ? "" : state.variant;
}

function letterOf(value) {
  if (Object.hasOwn(catalogue.letters, value)) return value;
  const entry = Object.entries(catalogue.letters).find(([, f]) => Math.round(f * 100) === Number(value));
  return entry ? entry[0] : "";
}

/** What a slider can show of an AU's value (0 for what it cannot read; the output shows the value). */
function sliderValue(value) {
  const percent = auPercent(value);
  return Number.isFinite(percent) ? String(percent) : "0";
}

function buildUnits() {
  const letters = Object.keys(catalogue.letters);
  $("aus").replaceChildren(...catalogue.units.map((u) => {
    const id = `au-${u.number}`;
    const value = state.aus[String(u.number)] || "0";
    const slider = el("input", {type: "range", id, min: "0", max: "100", step: "1", value: sliderValue(value),
                                "data-au": u.number});
    const letter = el("select", {id: `${id}-letter`, "aria-label": `AU ${u.number} as a FACS letter`,
                                 "data-au": u.number},
      option("", "–", false), ...letters.map((l) => option(l, l, false)));
    letter.value = letterOf(value);
    return el("div", {class: "au", id: `${id}-row`},
      el("label", {for: id}, el("b", {text: `AU ${u.number}`}), ` ${u.name}`),
      slider, letter, el("output", {id: `${id}-out`, for: id, text: value}));
  }));
}

function syncUnits() {
  const active = activeUnits();
  let count = 0;
  for (const u of catalogue.units) {
    const key = String(u.number);
    const value = state.aus[key] || "0";
    const on = active.has(key);
    const slider = $(`au-${u.number}`);
    slider.value = sliderValue(value);
    slider.disabled = !on;
    $(`au-${u.number}-letter`).value = letterOf(value);
    $(`au-${u.number}-letter`).disabled = !on;
    $(`au-${u.number}-out`).textContent = value;
    $(`au-${u.number}-row`).classList.toggle("unavailable", !on);
    $(`au-${u.number}-row`).title = on ? "" : `not in the ${rulesetId()} rule set`;
    if (on && auPercent(value) !== 0) count += 1;
  }
  $("aus-count").textContent = count ? `${count} set` : "none";
}

function buildBlend() {
  $("blend").replaceChildren(...catalogue.emotions.filter((e) => e.id !== "neutral").map((e) => {
    const id = `blend-${e.id}`;
    const value = state.blend[e.id] || "0";
    return el("div", {class: "field"}, el("label", {for: id, text: e.label}),
      el("input", {type: "range", id, min: "0", max: "100", step: "1", value, "data-emotion": e.id}),
      el("output", {id: `${id}-out`, for: id, text: value}));
  }));
}

/** The page's value for a population: "" is the service's default. */
function populationValue(id) {
  return id === catalogue.populations.default ? "" : id;
}

function fillStatic() {
  const emotions = catalogue.emotions.map((e) => option(e.id, e.label, e.id === state.emotion));
  if (!catalogue.emotions.some((e) => e.id === state.emotion)) {
    emotions.push(option(state.emotion, `${state.emotion} (as in the link)`, true));
  }
  $("emotion").replaceChildren(...emotions);
  const pops = catalogue.populations;
  const listed = [...pops.populations, ...(pops.curves || []).map((c) => ({id: c.id, label: `${c.label}, at an age`}))];
  const options = listed.map((p) => option(populationValue(p.id), p.label, (state.population || pops.default) === p.id));
  if (state.population && !listed.some((p) => p.id === state.population)) {  // a mixture, or one year's population
    options.push(option(state.population, `${state.population} (as in the link)`, true));
  }
  $("population").replaceChildren(...options);
  const rs = catalogue.rulesets;
  $("ruleset").replaceChildren(...rs.rulesets.map((r) => option(r.id === rs.default ? "" : r.id,
    `${r.id}: ${r.label}`, rulesetId() === r.id)));
  buildBlend();
  buildUnits();
}

/** Put the state into every control (after loading, reset, or a change that affects others). */
function showState() {
  for (const name of ["intensity", "seed", "asymmetry", "stroke", "background", "line_width", "padding", "crop",
                      "size", "format", "emotion"]) {
    $(name).value = state[name];
  }
  $("population").value = populationValue(state.population);
  showAge();
  $("ruleset").value = state.ruleset;
  $("transparent").checked = state.transparent;
  $("background").disabled = state.transparent;
  for (const name of ["intensity", "asymmetry", "line_width", "padding"]) $(`${name}-out`).textContent = state[name];
  document.querySelector(`input[name=mode][value=${state.mode}]`).checked = true;
  $("emotion-controls").hidden = state.mode !== "emotion";
  $("blend-controls").hidden = state.mode !== "blend";
  for (const e of catalogue.emotions) {
    if (e.id === "neutral") continue;
    $(`blend-${e.id}`).value = state.blend[e.id] || "0";
    $(`blend-${e.id}-out`).textContent = state.blend[e.id] || "0";
  }
  fillVariants();
  syncUnits();
}

/** The age field: shown for an age curve (bounded by its ages) or for an age the link gave. */
function showAge() {
  const curve = ageCurve();
  $("age-field").hidden = !curve && state.age === "";
  $("age").min = curve ? String(curve.ages.first) : "";
  $("age").max = curve ? String(curve.ages.last) : "";
  $("age").value = state.age;
}

function onInput(event) {
  const target = event.target;
  if (target.dataset.au) {
    const au = target.dataset.au;
    if (target.tagName === "SELECT") {
      state.aus[au] = target.value ? String(Math.round(catalogue.letters[target.value] * 100)) : "0";
    } else {
      state.aus[au] = target.value;
    }
    syncUnits();
  } else if (target.dataset.emotion) {
    state.blend[target.dataset.emotion] = target.value;
    $(`${target.id}-out`).textContent = target.value;
  } else if (target.name === "mode") {
    state.mode = target.value;
    showState();
  } else if (target.id === "transparent") {
    state.transparent = target.checked;
    $("background").disabled = target.checked;
  } else if (target.id === "population") {
    state.population = target.value;
    const curve = ageCurve();
    // A curve needs an age and only a curve takes one: start at its middle, drop it when leaving.
    if (curve && state.age === "") state.age = String(Math.round((curve.ages.first + curve.ages.last) / 2));
    if (!curve) state.age = "";
    showAge();
  } else if (target.id in state) {
    state[target.id] = target.value;
    const out = $(`${target.id}-out`);
    if (out) out.textContent = target.value;
    if (target.id === "emotion" || target.id === "ruleset") {
      if (target.id === "emotion") state.variant = "";
      fillVariants();
      syncUnits();
    }
  }
  showRequest();
  scheduleRender();
}

// -- request, image, manifest -----------------------------------------------------------------------

function pageQuery() {
  const q = faceQuery();
  if (state.format !== "svg") q.set("format", state.format);
  return q;
}

function showRequest() {
  const url = faceURL(state.format);
  $("request-url").href = url;
  $("request-code").textContent = url;
  const file = `face.${state.format}`;
  $("curl").textContent = `curl -o ${file} '${url}'`;
  $("download").href = url;
  $("download").setAttribute("download", `facestim-${state.mode === "blend" ? "blend" : state.emotion}-seed-${
    (state.seed || "0").replace(/[^A-Za-z0-9_-]/g, "_").slice(0, 40)}.${state.format}`);
}

async function render() {
  // Here, debounced, not on every input event: browsers ignore history calls made too often.
  history.replaceState(null, "", `/play?${pageQuery()}`);
  const format = state.format === "json" ? "svg" : state.format;  // a manifest is shown as its drawing
  const url = faceURL(format);
  if (controller) controller.abort();
  controller = new AbortController();
  const stage = $("stage");
  stage.setAttribute("aria-busy", "true");
  try {
    const response = await fetch(url, {signal: controller.signal});
    if (!response.ok) throw new ProblemError(await problemText(response));
    const blob = await response.blob();
    const objectURL = URL.createObjectURL(blob);
    const img = $("face");
    img.onload = () => stage.setAttribute("aria-busy", "false");
    img.src = objectURL;
    img.alt = describe();
    img.dataset.request = url;
    if (shownURL) URL.revokeObjectURL(shownURL);
    shownURL = objectURL;
    stage.classList.remove("stale");
    $("problem").textContent = "";
    if ($("manifest").open) await showManifest();
  } catch (error) {
    if (error.name === "AbortError") return;
    stage.setAttribute("aria-busy", "false");
    // The face still on screen answers an earlier request: dim it and say so, beside the reason.
    stage.classList.toggle("stale", shownURL !== null);
    $("problem").textContent = shownURL === null ? error.message
      : `This request failed, so the face shown is the previous one. ${error.message}`;
  }
}

const scheduleRender = debounce(render, DEBOUNCE_MS);

let manifestTicket = 0;  // only the newest request may fill the panel

async function showManifest() {
  const url = faceURL("json");
  const ticket = ++manifestTicket;
  let content;
  try {
    const doc = await getJSON(url);
    content = renderManifest(doc, url);
  } catch (error) {
    content = [el("p", {class: "problem", text: error.message})];
  }
  if (ticket === manifestTicket) $("manifest-body").replaceChildren(...content);
}

async function copy(text) {
  try {
    await navigator.clipboard.writeText(text);
    $("copied").textContent = "Copied.";
  } catch {
    $("copied").textContent = "Copying is not allowed here; select the text instead.";
  }
  setTimeout(() => { $("copied").textContent = ""; }, 2500);
}

async function main() {
  try {
    catalogue = await loadCatalogue();
  } catch (error) {
    $("problem").textContent = `The catalogues could not be loaded: ${error.message}`;
    return;
  }
  state = readURL(location.search);
  state.emotion = emotionId(state.emotion);
  fillStatic();
  showState();
  const form = $("controls");
  form.addEventListener("input", onInput);
  form.addEventListener("change", onInput);  // some browsers fire only change for a <select>
  form.addEventListener("submit", (event) => event.preventDefault());
  $("new-face").addEventListener("click", () => {
    state.seed = randomSeed();
    $("seed").value = state.seed;
    showRequest();
    render();
  });
  $("aus-clear").addEventListener("click", () => {
    state.aus = {};
    syncUnits();
    showRequest();
    render();
  });
  $("reset").addEventListener("click", () => {
    state = {...DEFAULTS, blend: {}, aus: {}};
    showState();
    showRequest();
    render();
  });
  $("manifest").addEventListener("toggle", () => { if ($("manifest").open) showManifest(); });
  $("copy-url").addEventListener("click", () => copy($("request-code").textContent));
  $("copy-curl").addEventListener("click", () => copy($("curl").textContent));
  showRequest();
  await render();
}

main();
