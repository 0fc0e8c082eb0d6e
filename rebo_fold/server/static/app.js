// One update per settled design, downloads, start-up, the design in the URL, files, and a phone.
"use strict";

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
  // The pattern is asked for and drawn first, the rest once it is: the server's jobs share one interpreter,
  // and the plots would hold up the pattern's drawing in this one.
  // a refusal reaches the status line (the first by STATUS_ORDER); its panel keeps its last picture, greyed
  const patternDrawn = panel("pattern-panel", generation, "pattern", design,
    () => apiJson("/api/pattern", { ...design, formats: ["svg"], profile: "laser", inline: true }, designSignal()),
    (reply) => showPatterns(reply.files));
  if (state.strokeInUse) loadMotion(generation, design, strokeModel(), patternDrawn);   // in use: its motion too
  else renderStroke();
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
