// rebo_fold designer: controls -> the HTTP API -> pattern, folded spring, numbers and stiffness.
// Vanilla JS, no build step; plotly.js is served by this app from the installed plotly package.
"use strict";

const DEBOUNCE_MS = 150;      // wait this long after the last slider move before asking the server
const BUSY_AFTER_MS = 100;    // show "working" only for what takes longer than a blink
const PART_COLOURS = { single: "#4f83c2", outer: "#4f83c2", inner: "#e08a3c" };
// what each panel's request makes, as the status line names it
const SUBJECTS = { info: "this design", pattern: "the crease pattern", mesh: "the folded spring",
                   motion: "the spring's motion" };
// several requests for one design may fail: the status shows the first of these (the cause, not its echoes)
const STATUS_ORDER = ["input", "info", "pattern", "mesh", "motion", "download", "open"];
// No button that would send the design off this machine: plotly.js 4 shows "Share chart" (a post to Chart
// Studio) unless told not to, and the page promises to work offline and keep designs local.
// "by face kind": the part's colour on its panels, darker on the fins, lighter on the glue tabs
const KIND_SHADE = { panel: 0, fin: -0.3, tab: 0.4 };
const PLAY_MS = 4000;         // Play runs from rest to the solid stroke in this long
const STROKE_STEP_MM = 0.1;   // the stroke slider's step (about: it divides the solid stroke evenly)
const MOTION_CACHE = 6;       // motions kept in the page (the server keeps its own)
const PLOT_CONFIG = { displaylogo: false, responsive: true, showSendToCloud: false, showEditInChartStudio: false,
                      modeBarButtonsToRemove: ["sendDataToCloud", "editInChartStudio"] };

const state = { fields: [], presets: {}, presetRows: [], models: [], generation: 0, pending: 0, busyTimer: null,
                kind: "single", scheduled: false, stiffness: null,
                inflight: null,        // AbortController of the requests for the design on show
                preset: "",            // the preset last chosen: shown again whenever the controls match it
                asked: {},             // panel id -> the generation of its latest request
                verdict: null,         // what the server said about the design on show (see report)
                layerOf: null,         // {generation, found: {parameter: Promise of "outer" | "inner" | null}}
                shown: null,           // {generation, design}: the design on show (design null: a box is blank)
                mesh: null,            // the last rest-state mesh drawn (/api/fold/mesh)
                motion: null,          // {generation, model, report, loading, problem}: /api/motion of the design
                motions: new Map(),    // JSON [design, model] -> report, the last few
                strokeInUse: false,    // the stroke control was touched: a new design loads its motion too
                stroke: 0,             // mm, the slider's
                playing: null,         // {t0, from} while Play runs
                colour: "kind",        // the 3D view's colour mode
                defaultModel: "paper", // the stroke control's model unless a link names another
                urlReplace: false,     // the next update rewrites the URL's entry instead of adding one
                drawn: null };         // {layers, how}: what the 3D view's traces were built from
const $ = (sel) => document.querySelector(sel);
const esc = (text) => String(text).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);

// ------------------------------------------------------------------ talking to the API

// Any answer that is not OK throws an Error carrying a `problem` the page can always show: the API's refusal
// ({kind: "refused", parameter, field, message, feasible, text}) or, for anything else (an HTTP 500, a proxy's
// page, JSON without those fields, no answer at all), {kind: "failed" | "network", text}.  Nothing after
// this may count on more than `kind` and `text`.
async function api(path, body, signal) {
  const init = body === undefined ? {} : { method: "POST", headers: { "Content-Type": "application/json" },
                                           body: JSON.stringify(body) };
  if (signal) init.signal = signal;
  let reply;
  try {
    reply = await fetch(path, init);
  } catch (err) {
    if (err && err.name === "AbortError") throw failure({ kind: "aborted", text: "asked for an older design" });
    throw failure({ kind: "network", text: `no answer from the server (${err.message || err})` });
  }
  if (!reply.ok) throw failure(await problemOf(reply));
  return reply;
}

function failure(problem) { return Object.assign(new Error(problem.text), { problem }); }

// the problem an error stands for, whatever threw it
function problemFrom(err) { return (err && err.problem) || { kind: "page", text: String(err) }; }

async function problemOf(reply) {
  const raw = await reply.text().catch(() => "");
  let data = null;
  try { data = JSON.parse(raw); } catch { /* a plain body: shown as it is, shortened */ }
  const said = (key) => (data && typeof data[key] === "string" && data[key].trim() ? data[key] : null);
  const http = `HTTP ${reply.status}` + (reply.statusText ? ` ${reply.statusText}` : "");
  if (said("message") || said("text")) {
    const kind = reply.status === 503 ? "busy" : reply.status < 500 ? "refused" : "failed";
    return { kind, status: reply.status, parameter: said("parameter"),
             field: said("field"), message: said("message"), feasible: said("feasible"),
             text: said("text") || said("message") };
  }
  const words = data ? said("detail") : raw.replace(/<[^>]*>/g, " ").replace(/\s+/g, " ").trim();
  return { kind: "failed", status: reply.status, text: words ? `${http}: ${words.slice(0, 200)}` : http };
}

async function apiJson(path, body, signal) { return (await api(path, body, signal)).json(); }

// The requests of the design on show share one AbortController: a newer design cancels them, so the server
// drops what was still queued for the old one instead of computing it.
function designSignal() { return state.inflight ? state.inflight.signal : undefined; }

function working(delta) {
  state.pending += delta;
  clearTimeout(state.busyTimer);
  if (state.pending > 0 || state.scheduled) {
    document.body.dataset.state = "busy";
    state.busyTimer = setTimeout(() => { $("#busy").hidden = false; }, BUSY_AFTER_MS);
  } else {
    document.body.dataset.state = "idle";
    $("#busy").hidden = true;
  }
}

// Runs one panel's request for design number `generation` and draws the answer.  An answer for an older
// design is dropped (the newer request draws); a refusal or a failure keeps the old picture, greyed as out
// of date, and goes to the status line (`source`: the panel's entry in STATUS_ORDER, none for stiffness).
// `draw` returns false when it kept an old picture (a stiffness curve no model answered for).
async function panel(id, generation, source, design, ask, draw) {
  const el = document.getElementById(id);
  state.asked[id] = generation;
  el.setAttribute("aria-busy", "true");
  working(+1);
  try {
    let answer, problem = null, fresh = false;
    try {
      answer = await ask();
    } catch (err) {
      problem = await located(problemFrom(err), generation, design);
    }
    if (generation !== state.generation) return;
    if (!problem) {
      try { fresh = draw(answer) !== false; } catch (err) { problem = { kind: "page", text: String(err) }; }
    }
    markStale(el, problem ? (problem.kind === "refused" ? "refused for this design" : "failed for this design")
                          : fresh ? null : "no model answered this design");
    if (source) report(generation, source, problem, answer);
  } finally {
    if (state.asked[id] === generation) el.setAttribute("aria-busy", "false");   // not while a newer one runs
    working(-1);
  }
}

// A panel whose picture is not of the design on show is greyed and says so (`why`: null when it is).
function markStale(el, why) {
  el.classList.toggle("stale", Boolean(why));
  let note = el.querySelector(".stale-note");
  if (!why) { if (note) note.remove(); return; }
  if (!note) {
    note = document.createElement("span");
    note.className = "stale-note";
    el.querySelector("h2").append(note);
  }
  note.textContent = ` out of date: ${why}`;
}

// ------------------------------------------------------------------ controls

// the kind the controls were built for (the radio may already show the next one)
function kind() { return state.kind; }

function groupsOf(field) {
  if (kind() === "single") return ["shared"];
  return field.per_layer ? ["outer", "inner"] : ["shared"];
}

function controlId(group, name) { return `f-${group}-${name}`; }

function makeField(group, field) {
  const wrap = document.createElement("div");
  wrap.className = "field";
  wrap.dataset.field = field.name;
  const id = controlId(group, field.name);
  const unit = field.unit ? ` <span class="unit">(${field.unit})</span>` : "";
  // the name a screen reader says: the layer too ("Outer cone angle β (°)"), so no two controls sound alike
  const name = esc(accessibleName(group, field));
  const units = field.unit ? ` (${esc(field.unit === "deg" ? "°" : field.unit)})` : "";
  if (field.choices) {
    wrap.innerHTML = `<label for="${id}">${field.label}${unit}</label>
      <select id="${id}" aria-label="${name}${units}">${field.choices.map((c) => `<option>${c}</option>`).join("")}</select>`;
    wrap.querySelector("select").addEventListener("change", changed);
    return wrap;
  }
  wrap.innerHTML = `<label for="${id}">${field.label}${unit}</label>
    <input type="range" id="${id}-slider" min="${field.slider_min}" max="${field.slider_max}" step="${field.step}"
           aria-label="${name} slider${units}">
    <input type="number" id="${id}" step="${field.integer ? 1 : "any"}" aria-label="${name}${units}">`;
  const [slider, box] = wrap.querySelectorAll("input");
  slider.addEventListener("input", () => { delete box.dataset.linked; box.value = slider.value; changed(); });
  box.addEventListener("input", () => { delete box.dataset.linked; if (box.value !== "") slider.value = box.value; changed(); });
  return wrap;
}

function accessibleName(group, field) {
  if (group === "outer" || group === "inner") return `${group === "outer" ? "Outer" : "Inner"} ${field.label}`;
  return field.label[0].toUpperCase() + field.label.slice(1);
}

function buildControls() {
  state.kind = document.querySelector("input[name=kind]:checked").value;
  for (const group of ["shared", "outer", "inner"]) {
    const section = $(`#group-${group}`);
    section.querySelectorAll(".field").forEach((el) => el.remove());
    for (const field of state.fields) {
      if (groupsOf(field).includes(group)) section.append(makeField(group, field));
    }
  }
  const single = kind() === "single";
  $("#group-outer").hidden = single;
  $("#group-inner").hidden = single;
  $("#group-shared h2").textContent = single ? "Spring" : "Both layers";
}

function setValue(group, name, value) {
  const box = document.getElementById(controlId(group, name));
  const slider = document.getElementById(controlId(group, name) + "-slider");
  if (box) box.value = value;
  if (slider) slider.value = value;
}

function readValue(group, field) {
  const box = document.getElementById(controlId(group, field.name));
  if (field.choices) return box.value;
  const value = box.value.trim() === "" ? NaN : Number(box.value);
  return Number.isFinite(value) ? value : null;           // never sent: update() stops at blankFields()
}

// The number boxes that hold no number: empty, or half-typed ("1e", "3-", which a number box reports as "").
function blankFields() {
  const blank = [];
  for (const group of ["shared", "outer", "inner"]) {
    for (const field of state.fields) {
      const box = document.getElementById(controlId(group, field.name));
      if (!box || field.choices || !groupsOf(field).includes(group)) continue;
      if (box.value.trim() === "" || !Number.isFinite(Number(box.value))) blank.push({ group, field });
    }
  }
  return blank;
}

// A missing number is not sent: the server would take it as the default and draw a spring nobody asked for.
function refuseBlank(blank) {
  const names = blank.map(({ group, field }) => {
    const linked = document.getElementById(controlId(group, field.name)).dataset.linked;   // a link's "abc"
    return placeName(field, group === "shared" ? null : group) + (linked ? ` (the link says "${linked}")` : "");
  });
  const many = names.length > 1;
  report(state.generation, "input", { kind: "input", targets: blank,
    text: `${names.join(", ")} ${many ? "need numbers" : "needs a number"}; nothing is sent until ${many ? "they have" : "it has"} one.` });
  document.querySelectorAll(".panel").forEach((el) => markStale(el, "a field needs a number"));
  $("#command").textContent = `(no command until ${names.join(", ")} ${many ? "have numbers" : "has a number"})`;
}

// The fields of a design as the API names them: {cone_angle_deg: ...} or {outer: {...}, inner: {...}}.
function currentDesign() {
  if (kind() === "single") {
    return Object.fromEntries(state.fields.map((f) => [f.name, readValue("shared", f)]));
  }
  const layer = (group) => Object.fromEntries(state.fields.map((f) => [f.name, readValue(f.per_layer ? group : "shared", f)]));
  return { outer: layer("outer"), inner: layer("inner") };
}

function fillControls(design) {
  const isDouble = "outer" in design;
  document.querySelector(`input[name=kind][value=${isDouble ? "double" : "single"}]`).checked = true;
  buildControls();
  for (const field of state.fields) {
    if (!isDouble) setValue("shared", field.name, design[field.name]);
    else if (field.per_layer) { setValue("outer", field.name, design.outer[field.name]);
                                setValue("inner", field.name, design.inner[field.name]); }
    else setValue("shared", field.name, design.outer[field.name]);
  }
}

function sameDesign(a, b) { return JSON.stringify(a) === JSON.stringify(b); }

// What the API is sent: the preset by name while the controls show it (so files are named like
// `rebo ... --preset NAME` writes them), else the fields themselves.  The preset last chosen comes back
// when its values do (a field edited and set back).
function requestDesign() {
  const name = state.preset;
  const design = currentDesign();
  const same = Boolean(name && state.presets[name] && sameDesign(design, state.presets[name]));
  if ($("#preset").value !== (same ? name : "")) { $("#preset").value = same ? name : ""; describePreset(); }
  return same ? { preset: name } : design;
}

function describePreset() {
  const row = state.presetRows.find((r) => r.name === $("#preset").value);
  $("#preset-note").textContent = row ? row.description : "your own values; files are named rebo-*";
}

// ------------------------------------------------------------------ the equivalent command line

function specFlags(design) {
  if (design.preset) return [`--preset ${design.preset}`];
  if ("outer" in design) return ["--spec design.toml"];
  return state.fields.filter((f) => design[f.name] !== null && design[f.name] !== f.default)
    .map((f) => `${f.flag} ${design[f.name]}`);
}

function designToml(design) {
  const table = (name, layer) => `[${name}]\n` + state.fields.map((f) => {
    const v = layer[f.name];
    return `${f.spec_name} = ${typeof v === "string" ? JSON.stringify(v) : v}`;
  }).join("\n");
  return `# rebo_fold design (mm, degrees)\n${table("outer", design.outer)}\n\n${table("inner", design.inner)}\n`;
}

function showCommand(design) {
  const flags = specFlags(design).join(" ");
  const profile = $("#profile").value;
  $("#command").textContent = [
    `rebo pattern ${flags} --format svg,dxf,fold,png --profile ${profile}`,
    `rebo fold ${flags} --format glb --no-solid --no-preview`,
    `rebo fold ${flags} --format stl --no-preview`,
    `rebo build ${flags} --zip`,
  ].join("\n");
  $("#download-toml").hidden = !("outer" in design && !design.preset);
}

// ------------------------------------------------------------------ the views

// ------------------------------------------------------------------ the status line

// What the server said about the design on show (generation), from every request made for it: each
// source's problem (null: answered), whether /api/info answered, and its warnings.
function newVerdict(generation) { state.verdict = { generation, problems: {}, infoOk: false, warnings: [] }; }

function report(generation, source, problem, answer) {
  const v = state.verdict;
  if (generation !== v.generation) return;       // a late answer for an older design says nothing of this one
  v.problems[source] = problem;
  if (source === "info" && !problem) { v.infoOk = true; v.warnings = (answer && answer.warnings) || []; }
  renderStatus();
}

function renderStatus() {
  const v = state.verdict, status = $("#status");
  const source = STATUS_ORDER.find((s) => v.problems[s]);
  const problem = source ? v.problems[source] : null;
  markFields(problem);
  status.replaceChildren();
  if (problem) {
    status.className = "status bad";
    status.append(headline(source, problem));
    if (problem.kind === "refused" && problem.feasible) status.append(suggestions(problem));
  } else if (v.infoOk) {
    status.className = "status ok";
    status.textContent = "Feasible: this spring folds." + (v.warnings.length ? " Warning: " + v.warnings.join("; ") : "");
  } else {
    status.className = "status";
    status.textContent = "Checking this design…";
  }
}

function headline(source, problem) {
  const what = problem.what || SUBJECTS[source] || "this design";
  if (problem.kind === "input") return problem.text;
  if (problem.kind === "refused") return (source === "info" ? "Cannot fold: " : `Cannot make ${what}: `) + inWords(problem);
  if (problem.kind === "network") return `Cannot make ${what}: ${problem.text}.`;
  if (problem.kind === "busy") return `The server is busy and did not make ${what}: ${problem.text}.`;
  if (problem.kind === "page") return `The page could not show ${what}: ${problem.text}`;
  return `The server failed on ${what} (${problem.text}); the design may be fine, try again.`;
}

// The fields a problem points at get a red box and aria-invalid; every other field loses them.
function markFields(problem) {
  document.querySelectorAll(".field.invalid").forEach((el) => el.classList.remove("invalid"));
  document.querySelectorAll(".field [aria-invalid]").forEach((el) => el.removeAttribute("aria-invalid"));
  let targets = [];
  if (problem && problem.kind === "input") targets = problem.targets;
  else if (problem && problem.kind === "refused") {
    const found = locate(problem.field);
    if (found) {
      const group = groupOf(found.field, problem.layer);
      targets = (group ? [group] : ["outer", "inner"]).map((g) => ({ group: g, field: found.field }));
    }
  }
  for (const { group, field } of targets) {
    const box = document.getElementById(controlId(group, field.name));
    if (!box) continue;
    box.closest(".field").classList.add("invalid");
    box.setAttribute("aria-invalid", "true");
  }
}

// ------------------------------------------------------------------ refusals in the page's words

// A field by any of its names: the API's (cone_angle_deg), the toolkit's (cone_angle) or the CLI's flag.
function byName(name) { return state.fields.find((f) => [f.name, f.spec_name, f.flag].includes(name)) || null; }

// "outer.cone_angle_deg" -> {field, layer: "outer"}; a name that is no spec field -> null
function locate(path) {
  const m = /^(?:(outer|inner)\.)?(.+)$/.exec(path || "");
  const field = m && byName(m[2]);
  return field ? { field, layer: m[1] || null } : null;
}

// the control group of a field in a layer; null for a double design's per-layer field of no known layer
function groupOf(field, layer) {
  if (kind() === "single" || !field.per_layer) return "shared";
  return layer === "outer" || layer === "inner" ? layer : null;
}

// a field as its label names it: "Outer cone angle β", "Layer height dz (inner layer)", "Cone angle β"
function placeName(field, layer) {
  let name = field.label;
  if (kind() === "double" && layer) name = field.per_layer ? `${layer} ${name}` : `${name} (${layer} layer)`;
  return name[0].toUpperCase() + name.slice(1);
}

// The toolkit's names in a message (base_side, outer.tuck, n_layers) as the page's labels; deg as °.
// Only names with an underscore: "tuck" and "thickness" are words a message also uses as words.
function pageWords(text) {
  let out = String(text);
  const names = state.fields.flatMap((f) => [[f.name, f], [f.spec_name, f]]).filter(([n]) => n.includes("_"))
    .sort((a, b) => b[0].length - a[0].length);
  for (const [name, f] of names) {
    out = out.replace(new RegExp(`\\b(?:(outer|inner)[ .])?${name}\\b`, "g"),
                      (_, layer) => (layer ? `${layer} ${f.label}` : f.label));
  }
  return out.replace(/(\d) deg\b/g, "$1°").replace(/>=/g, "≥").replace(/<=/g, "≤");
}

// "cone_angle: = 5 deg leaves ..." -> "Outer cone angle β = 5° leaves ..."
function inWords(problem) {
  if (!problem.message) return pageWords(String(problem.text).split("; try ")[0]);
  const message = pageWords(problem.message);
  const found = locate(problem.field);
  if (found) return placeName(found.field, problem.layer) + (message.startsWith("=") ? " " : ": ") + message;
  if (problem.field === "outer" || problem.field === "inner") return `${problem.field === "outer" ? "Outer" : "Inner"} layer ${message}`;
  return `${problem.field || problem.parameter || "design"}: ${message}`;
}

// A refusal's `feasible` ("cone_angle >= 16.5, or base_side >= 66.4", "inner base_side <= 14.34 or outer
// base_side >= 19.66", "n_sides = 6, or a calibration", "--cone-angle 30"): every option that names a field
// and a number gets a button that sets the field to it.
const OPTION = /^(?:(outer|inner)[ .])?(--[a-z-]+|[a-z][a-z_]*)\s*(?:>=|<=|=|>|<)?\s*(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?)$/i;

function suggestions(problem) {
  const box = document.createElement("span");
  box.className = "feasible";
  box.append("Nearest feasible: ");
  problem.feasible.split(/,?\s+or\s+|,\s+/).forEach((option, i) => {
    if (i) box.append(" or ");
    const m = OPTION.exec(option.trim());
    const field = m && byName(m[2]);
    const layer = m && (m[1] || problem.layer);
    const group = field && !field.choices ? groupOf(field, layer) : null;
    // the toolkit names the layer of a double design's option only when the refusal is about both
    box.append((group && !m[1] && group === layer ? `${layer} ` : "") + pageWords(option));
    if (!group || !document.getElementById(controlId(group, field.name))) return;
    const value = Number(m[3]);
    const button = document.createElement("button");
    button.type = "button";
    button.className = "try";
    button.dataset.field = field.name;
    button.dataset.group = group;
    button.dataset.value = String(value);
    button.textContent = `use ${value}`;
    button.setAttribute("aria-label", `Set ${placeName(field, group === "shared" ? null : group)} to ${value}`);
    button.addEventListener("click", () => { setValue(group, field.name, value); changed(); });
    box.append(" ", button);
  });
  return box;
}

// The toolkit checks each layer of a double design on its own and names a field without its layer
// (cone_angle, not outer.cone_angle): ask /api/info for each layer alone to learn which (once per design).
async function located(problem, generation, design) {
  const found = locate(problem.field);
  if (!found || problem.kind !== "refused") return problem;
  if (found.layer) return { ...problem, layer: found.layer };
  const layers = design.preset ? state.presets[design.preset] : design;
  if (!layers || !("outer" in layers)) return problem;
  if (!state.layerOf || state.layerOf.generation !== generation) state.layerOf = { generation, found: {} };
  const memo = state.layerOf.found;
  memo[problem.parameter] = memo[problem.parameter] || whichLayer(layers, problem.parameter);
  return { ...problem, layer: await memo[problem.parameter] };
}

async function whichLayer(layers, parameter) {
  for (const part of ["outer", "inner"]) {
    try {
      await api("/api/info", layers[part]);
    } catch (err) {
      if (problemFrom(err).parameter === parameter) return part;
    }
  }
  return null;
}

const fmt = (x, digits = 2) => (x === null || x === undefined ? "–" : Number(x).toFixed(digits));

function showDerived(report) {
  state.restLength = (report.kind === "double" ? report.outer : report.single).derived.rest_length_mm;
  const parts = report.kind === "double" ? ["outer", "inner"] : ["single"];
  const rows = [
    ["θ, trapezoid angle", "deg", (d) => fmt(d.theta_deg, 3)],
    ["α, base angle", "deg", (d) => fmt(d.alpha_deg, 3)],
    ["h, trapezoid height", "mm", (d) => fmt(d.h_mm, 3)],
    ["l1, slant length", "mm", (d) => fmt(d.l1_mm, 3)],
    ["smaller side", "mm", (d) => fmt(d.small_side_mm, 3)],
    ["rest length", "mm", (d) => fmt(d.rest_length_mm, 1)],
    ["outer radius", "mm", (d) => fmt(d.outer_radius_mm, 2)],
    ["pattern size", "mm", (d) => `${fmt(d.sheet_width_mm, 1)} × ${fmt(d.sheet_height_mm, 1)}`],
  ];
  const head = `<tr><th></th><th>unit</th>${parts.map((p) => `<th>${p}</th>`).join("")}</tr>`;
  const body = rows.map(([label, unit, get]) => `<tr><td>${label}</td><td>${unit}</td>` +
    parts.map((p) => `<td class="num" data-part="${p}" data-quantity="${label.split(",")[0]}">${get(report[p].derived)}</td>`).join("") + "</tr>");
  if (report.nesting) {
    body.push(`<tr><td>nesting clearance</td><td>mm</td><td class="num" colspan="2">${fmt(report.nesting.clearance_mm, 3)}
      (needs ≥ ${fmt(report.nesting.required_mm, 3)})</td></tr>`);
  }
  $("#derived").innerHTML = head + body.join("");
}

function showLegend(svg) {
  const items = [];
  for (const group of svg.querySelectorAll("g[id]")) {
    const drawn = group.querySelector("[stroke]");
    if (drawn) items.push(`<span data-operation="${group.id}"><span class="swatch" style="border-color:${drawn.getAttribute("stroke")}"></span>${group.id}</span>`);
  }
  $("#legend").innerHTML = items.join("");
}

function layoutPatterns() {
  const figures = [...document.querySelectorAll("#patterns svg")];
  if (!figures.length) return;
  const actual = $("#actual-size").checked;
  const sizes = figures.map((svg) => [parseFloat(svg.getAttribute("width")), parseFloat(svg.getAttribute("height"))]);
  // one scale for every part, so an outer and an inner layer show their true relative size
  // on a phone the parts stand one under the other (style.css), each as wide as the screen allows
  const narrow = window.matchMedia("(max-width: 600px)").matches;
  const room = $("#patterns").clientWidth - (narrow ? 4 : 16 * figures.length);
  const across = narrow ? Math.max(...sizes.map(([w]) => w)) : sizes.reduce((sum, [w]) => sum + w, 0);
  const pxPerMm = actual ? 96 / 25.4 : Math.min(6, room / across);
  figures.forEach((svg, i) => {
    svg.style.width = `${sizes[i][0] * pxPerMm}px`;
    svg.style.height = `${sizes[i][1] * pxPerMm}px`;
  });
  $("#scale .bar").style.width = `${10 * pxPerMm}px`;
}

function showPatterns(files) {
  const box = $("#patterns");
  box.innerHTML = "";
  for (const f of files) {
    const figure = document.createElement("figure");
    figure.dataset.part = f.part;
    figure.innerHTML = f.text;
    const caption = document.createElement("figcaption");
    const svg = figure.querySelector("svg");
    const mm = (attr) => parseFloat(svg.getAttribute(attr)).toFixed(1);
    caption.textContent = `${f.part}: ${mm("width")} × ${mm("height")} mm with its margin`;
    figure.append(caption);
    box.append(figure);
  }
  if (files.length) showLegend(box.querySelector("svg"));
  layoutPatterns();
}

function showMesh(mesh) {
  state.mesh = mesh;
  drawFold();
}

// a colour lighter (amount > 0) or darker (< 0) than `hex`
function shade(hex, amount) {
  const n = parseInt(hex.slice(1), 16);
  const rgb = [n >> 16, (n >> 8) & 255, n & 255]
    .map((c) => Math.round(amount < 0 ? c * (1 + amount) : c + (255 - c) * amount));
  return `rgb(${rgb.join(",")})`;
}

// vertices + s * per_mm (the linear field is exact in s); the rest mesh has no per_mm
function layerCoords(layer, s) {
  const v = layer.vertices_mm, d = layer.per_mm, n = v.length;
  const x = new Array(n), y = new Array(n), z = new Array(n);
  for (let i = 0; i < n; i++) {
    const dv = d && s ? d[i] : [0, 0, 0];
    x[i] = v[i][0] + s * dv[0]; y[i] = v[i][1] + s * dv[1]; z[i] = v[i][2] + s * dv[2];
  }
  return { x, y, z };
}

// each triangle's strain-energy density at stroke s (mJ/mm^2): the unit-stroke density times s^2
function energyPaint(layers, s) {
  const intensity = layers.map((l) => l.energy_density.map((e) => e * s * s));
  const top = Math.max(...intensity.map((xs) => xs.reduce((a, b) => Math.max(a, b), 0)));
  return { intensity, cmax: top > 0 ? top : 1 };
}

// The 3D view: the motion's shape at the slider's stroke (held at the end of the linear field's range) when
// the motion of the design on show is known, else the rest mesh.  While only the stroke changes, only x, y, z
// (and the energy colours) are restyled.
function drawFold() {
  const rep = shownMotion();
  const layers = rep ? rep.layers : state.mesh && state.mesh.layers;
  if (!layers) return;
  const s = shapeStroke(rep);
  const energy = Boolean(rep) && state.colour === "energy" && s > 0;
  const how = energy ? "energy" : "kind";
  const coords = layers.map((layer) => layerCoords(layer, s));
  describeFold(layers, coords, s);
  const paint = energy ? energyPaint(layers, s) : null;
  $("#fold3d").classList.toggle("past-max", pastMax(rep));
  const all = layers.map((_, i) => i);
  if (state.drawn && state.drawn.layers === layers && state.drawn.how === how) {
    const change = { x: coords.map((c) => c.x), y: coords.map((c) => c.y), z: coords.map((c) => c.z) };
    if (paint) Object.assign(change, { intensity: paint.intensity, cmax: all.map(() => paint.cmax) });
    Plotly.restyle("fold3d", change, all);
    return;
  }
  const traces = layers.map((layer, i) => {
    const base = PART_COLOURS[layer.part] || "#888888";
    const trace = {
      // a new uid for a new colour mode: plotly's WebGL mesh keeps the old mode's colours otherwise
      type: "mesh3d", name: layer.part, uid: `${layer.part}-${how}`, showlegend: true, ...coords[i],
      i: layer.triangles.map((t) => t[0]), j: layer.triangles.map((t) => t[1]), k: layer.triangles.map((t) => t[2]),
      opacity: layer.part === "outer" ? 0.55 : 1, flatshading: true,
      lighting: { ambient: 0.55, diffuse: 0.8, specular: 0.1 }, hoverinfo: "name",
    };
    if (paint) {
      return { ...trace, intensity: paint.intensity[i], intensitymode: "cell", colorscale: "Viridis", cmin: 0,
               cmax: paint.cmax, showscale: i === 0,
               colorbar: { title: { text: "mJ/mm²" }, len: 0.75, thickness: 14, x: 1.02 } };
    }
    const kinds = layer.triangle_kind;
    return kinds ? { ...trace, facecolor: kinds.map((kind) => shade(base, KIND_SHADE[kind] || 0)) }
                 : { ...trace, color: base };
  });
  state.drawn = { layers, how };
  const axis = (title) => ({ title: { text: title }, showbackground: false });
  // A 3D scene clips its axis titles and ticks at its own box (automargin is for 2D axes only): a small margin
  // and a camera further out keep "x (mm)", "y (mm)" and the tube axis title inside the panel.
  Plotly.react("fold3d", traces, {
    margin: { l: 20, r: 20, t: 20, b: 20 }, uirevision: "keep",      // keep the user's rotation across updates
    scene: { aspectmode: "data", xaxis: axis("x (mm)"), yaxis: axis("y (mm)"), zaxis: axis("z, tube axis (mm)"),
             camera: { eye: { x: 2.2, y: 2.2, z: 1.1 } } },
    legend: { x: 0, y: 1 },
  }, PLOT_CONFIG);
}

// The 3D view in words (for a screen reader: the view's aria-describedby): its height, radius and stroke range.
function describeFold(layers, coords, s) {
  const zs = coords.flatMap((c) => c.z), rs = coords.flatMap((c) => c.x.map((x, i) => Math.hypot(x, c.y[i])));
  const top = (xs) => xs.reduce((a, b) => Math.max(a, b), -Infinity), low = (xs) => xs.reduce((a, b) => Math.min(a, b), Infinity);
  const solid = Number($("#stroke").max);
  $("#fold3d-summary").textContent = `Folded spring, ${layers.map((l) => l.part).join(" and ")} ` +
    `layer${layers.length > 1 ? "s" : ""}: length ${fmt(top(zs) - low(zs), 1)} mm at stroke ${s.toFixed(1)} mm ` +
    `(rest length ${fmt(state.restLength, 1)} mm), outer radius ${fmt(top(rs), 1)} mm; stroke range 0 to ` +
    `${fmt(solid, 1)} mm. Arrow keys rotate the view, + and − zoom.`;
}

// Arrow keys turn the 3D view's camera round the tube axis (left, right) and up or down; + and - zoom.
function turnView(event) {
  const gd = $("#fold3d");
  if (event.target !== gd || event.altKey || event.ctrlKey || event.metaKey) return;
  const scene = gd._fullLayout && gd._fullLayout.scene;
  if (!scene || !scene.camera) return;
  const { x, y, z } = scene.camera.eye;
  let r = Math.hypot(x, y, z), azimuth = Math.atan2(y, x), elevation = Math.asin(z / (r || 1));
  const step = Math.PI / 12;
  switch (event.key) {
    case "ArrowLeft": azimuth -= step; break;
    case "ArrowRight": azimuth += step; break;
    case "ArrowUp": elevation = Math.min(1.45, elevation + step); break;
    case "ArrowDown": elevation = Math.max(-1.45, elevation - step); break;
    case "+": case "=": r *= 0.85; break;
    case "-": case "_": r /= 0.85; break;
    default: return;
  }
  event.preventDefault();
  Plotly.relayout(gd, { "scene.camera.eye": { x: r * Math.cos(elevation) * Math.cos(azimuth),
                                              y: r * Math.cos(elevation) * Math.sin(azimuth),
                                              z: r * Math.sin(elevation) } });
}

// ------------------------------------------------------------------ the stroke

// the motion of the design on show, when it has come
function shownMotion() {
  const m = state.motion;
  return m && m.report && m.generation === state.generation ? m.report : null;
}

// the stroke the shape is drawn at: the slider's, held at the end of the linear field's range
function shapeStroke(rep) { return rep ? Math.min(state.stroke, rep.shape.max_stroke_mm) : 0; }

function pastMax(rep) { return Boolean(rep) && state.stroke > rep.shape.max_stroke_mm + 1e-9; }

function strokeModel() { return $("#stroke-model").value || "paper"; }

// the force at stroke s, read off a curve by linear interpolation (held at its ends)
function forceAt(curve, s) {
  const xs = curve.stroke_mm, ys = curve.force_N;
  if (s <= xs[0]) return ys[0];
  for (let i = 1; i < xs.length; i++) {
    if (s <= xs[i]) return ys[i - 1] + (ys[i] - ys[i - 1]) * (s - xs[i - 1]) / (xs[i] - xs[i - 1]);
  }
  return ys[ys.length - 1];
}

const fmtForce = (f) => (Math.abs(f) >= 1000 ? f.toFixed(0) : Math.abs(f) >= 100 ? f.toFixed(1) : f.toFixed(2));

// The slider runs from rest to the solid stroke in steps of about 0.1 mm that end exactly on it.
function setStrokeRange(solid) {
  if (!(solid > 0)) return;
  const slider = $("#stroke");
  const step = Number((solid / Math.max(1, Math.round(solid / STROKE_STEP_MM))).toPrecision(12));
  slider.step = String(step);
  slider.max = String(solid);
  state.stroke = Math.min(state.stroke, solid);
  slider.value = String(state.stroke);
}

// the slider's stroke; a value within half a step of the end is the solid stroke itself
function sliderStroke() {
  const slider = $("#stroke");
  const value = Number(slider.value), max = Number(slider.max), step = Number(slider.step) || STROKE_STEP_MM;
  return max - value < step / 2 ? max : value;
}

// The words under the 3D view: the stroke and its force, what the shape is and how far it holds.
function renderStroke() {
  const rep = shownMotion(), m = state.motion, mine = m && state.shown && m.generation === state.shown.generation;
  const text = $("#stroke-text"), note = $("#shape-note"), energy = $("#energy-note");
  $("#stroke-value").textContent = `${state.stroke.toFixed(1)} mm`;
  text.removeAttribute("data-force");
  text.dataset.stroke = String(state.stroke);
  if (rep) {
    const force = forceAt(rep.curve, state.stroke);
    text.dataset.force = String(force);
    text.textContent = `Stroke ${state.stroke.toFixed(1)} mm: force ${fmtForce(force)} N, read off the ` +
      `${rep.curve.model}'s force–stroke curve (solid at ${fmt(rep.solid_stroke_mm, 1)} mm).`;
  } else if (mine && m.loading) {
    text.textContent = `Stroke ${state.stroke.toFixed(1)} mm: computing the motion of this design (a physics ` +
      "solve of seconds)…";
  } else if (mine && m.problem) {
    text.textContent = `No motion for this design: ${headline("motion", m.problem)}`;
  } else if (state.shown && !state.shown.design) {
    text.textContent = "No motion until every field has a number.";
  } else {
    text.textContent = "Move the stroke or press Play to see the spring compress (a physics solve of seconds, " +
      "made when first asked for).";
  }
  const max = rep ? rep.shape.max_stroke_mm : null;
  note.hidden = !pastMax(rep);
  if (!note.hidden) {
    const why = rep.shape.why_max.split(":")[0];
    note.textContent = `Shape past ${fmt(max, 1)} mm not computed (linear field of the shell model: ${why}); ` +
      `the view holds the shape at ${fmt(max, 1)} mm, and the force is the ${rep.curve.model}'s curve.`;
  }
  $("#shape-caption").textContent = rep
    ? `Shapes: ${rep.shape.source}, valid to ${fmt(max, 1)} mm of stroke. Validation: ${rep.shape.validation}.`
    : "Shapes under load come from the linear (small-strain) displacement field of the physics shell model; " +
      "verified, not validated.";
  energy.hidden = state.colour !== "energy";
  if (energy.hidden) return;
  const s = shapeStroke(rep);
  if (!rep) energy.textContent = "Strain-energy density: comes with the motion of this design.";
  else if (s === 0) {
    energy.textContent = "No strain at rest: at stroke 0 the strain-energy density is zero everywhere, so the " +
      "faces keep their kind colours; move the stroke to paint them.";
  } else {
    energy.textContent = `Strain-energy density of the linear field at ${s.toFixed(1)} mm of stroke` +
      (pastMax(rep) ? " (held where the shape is)" : "") + ", mJ/mm² of sheet: each face's density per mm² " +
      `of stroke times the stroke squared, so the scale grows with it. Validation: ` +
      `${rep.shape.validation.split(":")[0]}.`;
  }
}

function strokeMoved() {
  renderStroke();
  drawFold();
}

// The motion of the design on show for the chosen model: the report, once loaded (null: not to be had now).
// The first touch of the stroke control puts it in use: from then on every new design loads its motion too.
function ensureMotion() {
  state.strokeInUse = true;
  const shown = state.shown, m = state.motion, model = strokeModel();
  if (state.scheduled || !shown || !shown.design) return Promise.resolve(null);   // update() asks when it runs
  if (m && m.generation === shown.generation && m.model === model) {
    if (m.report) return Promise.resolve(m.report);
    if (m.loading) return m.loading;
    if (m.problem && m.problem.kind === "refused") return Promise.resolve(null);    // asking again says the same
  }
  return loadMotion(shown.generation, shown.design, model);
}

// Asks /api/motion for design number `generation`; an answer for an older design or another model is dropped
// (kept for when that design comes back), a refusal goes to the status line.
function loadMotion(generation, design, model) {
  const key = JSON.stringify([design, model]);
  const m = { generation, model, report: state.motions.get(key) || null, problem: null, loading: null };
  const control = $("#stroke-control");
  state.motion = m;
  if (m.report) {
    control.setAttribute("aria-busy", "false");
    motionShown(m);
    return Promise.resolve(m.report);
  }
  control.setAttribute("aria-busy", "true");
  working(+1);
  m.loading = (async () => {
    try {
      let reply = null, problem = null;
      try {
        reply = await apiJson("/api/motion", { ...design, model }, designSignal());
      } catch (err) {
        problem = await located(problemFrom(err), generation, design);
      }
      if (reply) {
        state.motions.set(key, reply.report);
        if (state.motions.size > MOTION_CACHE) state.motions.delete(state.motions.keys().next().value);
      }
      if (state.motion !== m || generation !== state.generation) return null;
      m.loading = null;
      if (problem) {
        m.problem = problem;
        report(generation, "motion", problem);
        renderStroke();
        return null;
      }
      m.report = reply.report;
      motionShown(m);
      return m.report;
    } finally {
      m.loading = null;
      if (state.motion === m) control.setAttribute("aria-busy", "false");
      working(-1);
    }
  })();
  renderStroke();
  return m.loading;
}

function motionShown(m) {
  try {
    setStrokeRange(m.report.solid_stroke_mm);
    strokeMoved();
    report(m.generation, "motion", null);
  } catch (err) {
    report(m.generation, "motion", { kind: "page", text: String(err) });
  }
}

function stopPlay() {
  state.playing = null;
  $("#stroke-play").textContent = "Play";
  $("#stroke-play").setAttribute("aria-pressed", "false");
}

function togglePlay() {
  if (state.playing) { stopPlay(); return; }
  ensureMotion();
  state.playing = { t0: null, from: 0 };
  $("#stroke-play").textContent = "Pause";
  $("#stroke-play").setAttribute("aria-pressed", "true");
  requestAnimationFrame(tick);
}

// one frame of Play: rest (or where the slider was) to the solid stroke in PLAY_MS, once the motion is in
function tick(now) {
  const play = state.playing;
  if (!play) return;
  const rep = shownMotion(), m = state.motion;
  if (!rep) {
    const coming = state.scheduled || (m && m.loading && state.shown && m.generation === state.shown.generation);
    if (coming) requestAnimationFrame(tick);
    else stopPlay();                                   // refused or failed: the status line says why
    return;
  }
  const solid = rep.solid_stroke_mm;
  if (play.t0 === null) {
    play.t0 = now;
    play.from = state.stroke >= solid - 1e-9 ? 0 : state.stroke;
  }
  state.stroke = Math.min(solid, play.from + solid * (now - play.t0) / PLAY_MS);
  $("#stroke").value = String(state.stroke);
  strokeMoved();
  if (state.stroke >= solid) stopPlay();
  else requestAnimationFrame(tick);
}

function showStiffness(answers) {
  const blocks = answers.map(({ model, reply, problem }) => {
    if (!reply && !problem) {               // a model of seconds: solved when asked for, not on every change
      return `<div class="model" data-model="${model.key}"><b>${model.name}</b>
        <div><button type="button" data-solve="${model.key}">Solve with this model</button>
        <span class="note">takes seconds: ${model.summary}</span></div></div>`;
    }
    if (problem) {
      const why = problem.kind === "refused" ? inWords(problem) : headline(null, { ...problem, what: "this model" });
      return `<div class="model" data-model="${model.key}"><b>${model.name}</b><div class="refused">${esc(why)}</div></div>`;
    }
    const p = reply.report.prediction, c = reply.report.curve;
    const layers = Object.entries(p.layers);
    const per = layers.length > 1 ? `<div>${layers.map(([n, k]) => `${n} ${fmt(k, 1)} N/m`).join(" + ")}</div>` : "";
    const flags = p.flags.map((f) => `<div class="flag">flag: ${f}</div>`).join("");
    const iv = reply.report.physics && reply.report.physics.interval;     // the physics model's K carries one
    const interval = iv ? `<div class="interval" data-low="${iv.low_N_per_m}" data-high="${iv.high_N_per_m}">
      interval ${fmt(iv.low_N_per_m, 0)}–${fmt(iv.high_N_per_m, 0)} N/m (±${fmt(100 * iv.relative_total, 0)} %,
      1 sigma: discretisation, calibration and model error)</div>` : "";
    return `<div class="model" data-model="${model.key}"><b>${model.name}</b>
      <div><span class="k" data-stiffness="${p.stiffness_N_per_m}">${fmt(p.stiffness_N_per_m, 1)} N/m</span>
      ${p.in_domain ? "in domain" : `flagged (${p.flags.length})`}</div>${interval}${per}
      <div>usable stroke ${fmt(c.usable_stroke_mm, 1)} mm · ${fmt(c.force_at_usable_stroke_N, 1)} N · stored
      ${fmt(c.stored_energy_J, 3)} J · buckling margin ${fmt(p.buckling_margin_deg, 1)}°</div>${flags}</div>`;
  });
  $("#stiffness").innerHTML = blocks.join("");
  document.querySelectorAll("#stiffness [data-solve]").forEach((b) => b.addEventListener("click", () => solve(b)));
  const good = answers.filter((a) => a.reply);
  if (!good.length) return false;                  // keep the last curve rather than an empty plot (greyed)
  if (!shownMotion()) {                            // the stroke's range until the motion says it
    setStrokeRange(good[0].reply.report.curve.solid_stroke_mm);
    renderStroke();
  }
  const traces = good.map(({ model, reply }) => ({
    type: "scatter", mode: "lines", name: model.name,
    x: reply.curve_samples.stroke_mm, y: reply.curve_samples.force_N,
  }));
  // the stack goes solid at the end of the stroke (tens of kN): scale to the Hookean part instead
  const usable = good.map((a) => a.reply.report.curve);
  const top = 2.5 * Math.max(...usable.map((c) => c.force_at_usable_stroke_N));
  const shapes = usable.map((c) => ({ type: "line", x0: c.usable_stroke_mm, x1: c.usable_stroke_mm, y0: 0, y1: top,
                                      line: { dash: "dot", width: 1, color: "#5b6570" } }));
  $("#curve-summary").textContent = "Force–stroke curve: " + good.map(({ model, reply }) => {
    const p = reply.report.prediction, c = reply.report.curve;
    return `${model.name}, stiffness ${fmt(p.stiffness_N_per_m, 1)} N/m, usable stroke ${fmt(c.usable_stroke_mm, 1)} mm ` +
      `at ${fmt(c.force_at_usable_stroke_N, 1)} N, solid at ${fmt(c.solid_stroke_mm, 1)} mm`;
  }).join("; ") + ".";
  Plotly.react("curve", traces, {
    margin: { l: 55, r: 10, t: 10, b: 45 }, xaxis: { title: { text: "stroke (mm)" }, automargin: true },
    yaxis: { title: { text: "force (N)" }, range: [0, top], automargin: true }, legend: { x: 0, y: 1 }, shapes,
    annotations: [{ x: usable[0].usable_stroke_mm, y: top, text: "usable stroke", showarrow: false,
                    xanchor: "right", yanchor: "top" }],
  }, PLOT_CONFIG);
  return true;
}

// ------------------------------------------------------------------ stiffness models

function stiffnessOf(design, model) {
  return apiJson("/api/stiffness", { ...design, model: model.key }, designSignal())
    .then((reply) => ({ model, reply }), (err) => ({ model, problem: problemFrom(err) }));
}

// the button of a slow model: solve it for the design on show, busy until it answers
async function solve(button) {
  const generation = state.generation, shown = state.stiffness;
  if (!shown || shown.generation !== generation) return;      // the stiffness on show is an older design's
  const model = state.models.find((m) => m.key === button.dataset.solve);
  button.disabled = true;
  await panel("stiffness-panel", generation, null, shown.design, () => stiffnessOf(shown.design, model), (answer) => {
    shown.answers = shown.answers.map((a) => (a.model.key === model.key ? answer : a));
    return showStiffness(shown.answers);
  });
}

// ------------------------------------------------------------------ one update

let timer = null;
function changed() {
  clearTimeout(timer);
  state.scheduled = true;                 // busy from the first move, so nobody reads a stale picture
  document.body.dataset.state = "busy";
  timer = setTimeout(update, DEBOUNCE_MS);
}

// Each update is one generation: its requests' answers draw and report only while it is the newest.
async function update() {
  state.scheduled = false;
  const generation = ++state.generation;
  if (state.inflight) state.inflight.abort();     // see designSignal
  state.inflight = new AbortController();
  newVerdict(generation);
  if (state.playing) stopPlay();
  const replace = state.urlReplace;       // a design restored from the URL keeps its entry
  state.urlReplace = false;
  const blank = blankFields();
  if (blank.length) {                     // nothing to send: say which box needs a number
    state.shown = { generation, design: null };
    refuseBlank(blank);
    renderStroke();
    working(0);
    return;
  }
  const design = requestDesign();
  state.shown = { generation, design };
  showCommand(design);
  writeUrl(replace);
  if (state.strokeInUse) loadMotion(generation, design, strokeModel());    // a control in use: its motion too
  else renderStroke();
  // The pattern is asked for and drawn first, the rest once it is: the server's jobs share one interpreter,
  // and the plots would hold up the pattern's drawing in this one.
  // a refusal reaches the status line (the first by STATUS_ORDER); its panel keeps its last picture, greyed
  const patternDrawn = panel("pattern-panel", generation, "pattern", design,
    () => apiJson("/api/pattern", { ...design, formats: ["svg"], profile: "laser", inline: true }, designSignal()),
    (reply) => showPatterns(reply.files));
  const after = (ask) => () => patternDrawn.then(() => {
    if (generation !== state.generation) throw new Error("a newer design is on show");  // never sent
    return ask();
  });
  await Promise.all([
    patternDrawn,
    panel("derived-panel", generation, "info", design, after(() => apiJson("/api/info", design, designSignal())),
          (reply) => showDerived(reply.report)),
    panel("fold-panel", generation, "mesh", design, after(() => apiJson("/api/fold/mesh", design, designSignal())),
          showMesh),
    panel("stiffness-panel", generation, null, design,
          after(() => Promise.all(state.models.map((model) => (model.live ? stiffnessOf(design, model) : { model })))),
          (answers) => { state.stiffness = { generation, design, answers }; return showStiffness(answers); }),
  ]);
}

// ------------------------------------------------------------------ downloads

function save(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// the API path of a job when it is not the button's job ("simulator:svg" is a pattern in a fixed profile)
const JOB_PATH = { simulator: "pattern" };
const DOWNLOADS = {
  pattern: (fmt) => ({ formats: [fmt], profile: $("#profile").value }),
  simulator: (fmt) => ({ formats: [fmt], profile: "simulator" }),
  fold: (fmt) => ({ formats: [fmt], solid: fmt === "stl", preview: false }),
  build: () => ({ zip: true }),
  // the spring at the slider's stroke, or at the end of the shapes' range past it
  motion: async () => {
    let stroke = Math.round(state.stroke * 1000) / 1000;              // the file is named by it: 1.5, not 1.50000001
    if (stroke > 0) {
      const rep = await ensureMotion();
      if (!rep) {
        throw failure({ kind: "input", targets: [],
                        text: "The GLB of this stroke needs the motion of the design on show: try again once it is in." });
      }
      const max = rep.shape.max_stroke_mm;
      if (stroke > max) stroke = Math.floor(max * 1000) / 1000;
    }
    return { model: strokeModel(), stroke_mm: stroke };
  },
};

async function download(button) {
  const [job, fmt] = button.dataset.download.split(":");
  const blank = blankFields();
  if (blank.length) { refuseBlank(blank); return; }
  const generation = state.generation, design = requestDesign();
  const what = job === "motion" ? "the GLB of this stroke"
    : job === "simulator" ? "the SVG for Origami Simulator" : `the ${fmt.toUpperCase()} file`;
  const path = JOB_PATH[job] || job;
  button.disabled = true;
  working(+1);
  try {
    const body = { ...design, ...(await DOWNLOADS[job](fmt)) };
    const listing = await apiJson(`/api/${path}`, body);
    const wanted = listing.files.filter((f) => f.path.endsWith(`.${fmt}`));
    for (const f of wanted) {
      const reply = await api(`/api/${path}/files/${encodeURI(f.path)}`, body);
      save(await reply.blob(), f.path.split("/").pop());
    }
    if (state.verdict.problems.download) report(generation, "download", null);
  } catch (err) {
    report(generation, "download", { ...(await located(problemFrom(err), generation, design)), what });
  } finally {
    button.disabled = false;
    working(-1);
  }
}

// ------------------------------------------------------------------ start

async function start() {
  const [fields, presets, models] = await Promise.all([apiJson("/api/fields"), apiJson("/api/presets"),
                                                       apiJson("/api/models")]);
  state.fields = fields.fields;
  state.presets = presets.designs;
  state.presetRows = presets.presets;
  state.models = models.models;
  const modelSelect = $("#stroke-model");
  for (const model of state.models) modelSelect.append(new Option(model.name, model.key));
  modelSelect.value = state.defaultModel = models.default || "paper";
  modelSelect.addEventListener("change", () => {
    if (state.strokeInUse) { ensureMotion(); renderStroke(); }
    if (!state.scheduled) writeUrl(false);
  });
  const slider = $("#stroke");
  slider.addEventListener("input", () => {
    if (state.playing) stopPlay();                  // a hand on the slider takes over from Play
    state.stroke = sliderStroke();
    ensureMotion();
    strokeMoved();
  });
  $("#stroke-play").addEventListener("click", togglePlay);
  $("#fold-colour").addEventListener("change", () => {
    state.colour = $("#fold-colour").value;
    if (state.colour === "energy") ensureMotion();
    strokeMoved();
  });
  const select = $("#preset");
  for (const row of presets.presets) {
    const option = new Option(row.status === "ok" ? row.name : `${row.name} (cannot fold)`, row.name);
    option.disabled = row.status !== "ok";
    select.append(option);
  }
  select.addEventListener("change", () => {
    state.preset = select.value;
    if (select.value) fillControls(state.presets[select.value]);
    describePreset();
    changed();
  });
  for (const radio of document.querySelectorAll("input[name=kind]")) {
    radio.addEventListener("change", () => {
      const before = currentDesign();      // read with the controls of the kind being left
      buildControls();
      fillFrom(before);
      $("#preset").value = "";
      describePreset();
      changed();
    });
  }
  $("#profile").addEventListener("change", () => {
    if (blankFields().length) return;
    showCommand(requestDesign());
    if (!state.scheduled) writeUrl(false);
  });
  $("#open-button").addEventListener("click", () => $("#open-file").click());
  $("#open-file").addEventListener("change", () => { const file = $("#open-file").files[0]; if (file) openFile(file); });
  $("#fold3d").addEventListener("keydown", turnView);
  window.addEventListener("popstate", () => { restoreFromUrl(); changed(); });
  const controls = $("#controls");
  controls.addEventListener("focusin", () => editingChanged());
  controls.addEventListener("focusout", () => setTimeout(editingChanged, 0));
  $("#actual-size").addEventListener("change", layoutPatterns);
  window.addEventListener("resize", layoutPatterns);
  document.querySelectorAll("[data-download]").forEach((b) => b.addEventListener("click", () => download(b)));
  $("#download-toml").addEventListener("click", () =>
    save(new Blob([designToml(currentDesign())], { type: "application/toml" }), "design.toml"));
  restoreFromUrl();
  await update();
}

// ------------------------------------------------------------------ the design in the URL

// A link holds the design: the preset it started from (or kind=single|double and the fields' defaults) and
// every field that differs from it (outer.cone_angle_deg=40 for a layer of a double), plus the view options
// that differ from the page's own (profile, the stroke control's model).
function defaultLayer() { return Object.fromEntries(state.fields.map((f) => [f.name, f.default])); }

function designQuery() {
  const q = new URLSearchParams();
  const double = kind() === "double";
  const preset = state.presets[state.preset];
  const fromPreset = Boolean(preset) && ("outer" in preset) === double;
  const base = fromPreset ? preset : double ? { outer: defaultLayer(), inner: defaultLayer() } : defaultLayer();
  if (fromPreset) q.set("preset", state.preset);
  else q.set("kind", kind());
  for (const field of state.fields) {
    for (const group of groupsOf(field)) {
      const raw = document.getElementById(controlId(group, field.name)).value.trim();
      const was = (double ? base[group === "shared" ? "outer" : group] : base)[field.name];
      if ((field.choices ? raw : Number(raw)) !== was) q.set(group === "shared" ? field.name : `${group}.${field.name}`, raw);
    }
  }
  if ($("#profile").value !== "laser") q.set("profile", $("#profile").value);
  if (strokeModel() !== state.defaultModel) q.set("model", strokeModel());
  return q;
}

// After each settled design (past the debounce) its link becomes a new history entry (`replace`: this one).
function writeUrl(replace) {
  if (blankFields().length) return;              // the link keeps the last design that had every number
  const search = `?${designQuery()}`;
  if (search === location.search) return;
  history[replace ? "replaceState" : "pushState"](null, "", location.pathname + search + location.hash);
}

// The controls from the URL (on load, back and forward): a value a box cannot hold ("abc") leaves it blank
// and marked, and the status line says what the link said; it is not replaced by the preset's value.
function restoreFromUrl() {
  const q = new URLSearchParams(location.search);
  const name = q.has("preset") ? q.get("preset") : q.has("kind") ? "" : "juggler";
  const preset = state.presets[name] ? name : "";
  const double = preset ? "outer" in state.presets[preset] : q.get("kind") === "double";
  state.preset = preset;
  fillControls(preset ? state.presets[preset] : double ? { outer: defaultLayer(), inner: defaultLayer() } : defaultLayer());
  for (const field of state.fields) {
    for (const group of groupsOf(field)) {
      const key = group === "shared" ? field.name : `${group}.${field.name}`;
      if (!q.has(key)) continue;
      const raw = q.get(key), box = document.getElementById(controlId(group, field.name));
      const was = box.value;
      setValue(group, field.name, raw);
      if (field.choices && box.value !== raw) box.value = was;          // no such choice: the preset's stays
      else if (box.value !== raw.trim()) { box.value = ""; box.dataset.linked = raw; }
    }
  }
  $("#preset").value = preset;
  describePreset();
  const pick = (select, value) => { if ([...select.options].some((o) => o.value === value)) select.value = value; };
  pick($("#profile"), q.get("profile") || "laser");
  pick($("#stroke-model"), q.get("model") || state.defaultModel);
  state.urlReplace = true;
}

// ------------------------------------------------------------------ opening a file

// The fields of a design in the order of /api/fields (to compare with a preset's)
function canonical(design) {
  const layer = (d) => Object.fromEntries(state.fields.map((f) => [f.name, d[f.name]]));
  return "outer" in design ? { outer: layer(design.outer), inner: layer(design.inner) } : layer(design);
}

// A spec TOML or a FOLD file that rebo_fold wrote: the server reads it (/api/open) and the controls show
// its design (a preset's name when it is one); a refusal goes to the status line.
async function openFile(file) {
  working(+1);
  try {
    const text = await file.text();
    const reply = await apiJson("/api/open", { name: file.name, text });
    const design = canonical(reply.design);
    state.preset = Object.keys(state.presets).find((n) => sameDesign(canonical(state.presets[n]), design)) || "";
    fillControls(design);
    $("#preset").value = state.preset;
    describePreset();
    changed();
  } catch (err) {
    const problem = problemFrom(err);
    report(state.generation, "open", { kind: "input", targets: [],
      text: `Cannot open ${file.name}: ${problem.message || problem.text}` + (problem.feasible ? `; try ${problem.feasible}.` : "") });
  } finally {
    $("#open-file").value = "";
    working(-1);
  }
}

// ------------------------------------------------------------------ a phone

// While a field has the focus, a phone shows the status line and the pattern in a strip at the bottom.
function editingChanged() {
  const el = document.activeElement;
  const on = Boolean(el && el.matches("#controls input, #controls select"));
  if (document.body.classList.contains("editing") === on) return;
  document.body.classList.toggle("editing", on);
  document.documentElement.classList.toggle("editing", on);
  layoutPatterns();
  if (on && window.matchMedia("(max-width: 600px)").matches) el.scrollIntoView({ block: "nearest" });
}

// Switching single <-> double keeps the values: a single layer becomes the outer one (the inner starts as a
// copy, to be edited), a double keeps its outer layer.
function fillFrom(design) {
  const single = "outer" in design ? design.outer : design;
  if (state.kind === "single") fillControls(single);
  else fillControls({ outer: single, inner: "outer" in design ? design.inner : { ...single } });
}

window.addEventListener("DOMContentLoaded", () => {
  start().catch((err) => {
    $("#status").className = "status bad";
    $("#status").textContent = `The page could not start: ${problemFrom(err).text}`;
  });
});
