// rebo_fold designer: controls -> the HTTP API -> pattern, folded spring, numbers and stiffness.
// Vanilla JS, no build step; plotly.js is served by this app from the installed plotly package.
"use strict";

const DEBOUNCE_MS = 150;      // wait this long after the last slider move before asking the server
const BUSY_AFTER_MS = 100;    // show "working" only for what takes longer than a blink
const PART_COLOURS = { single: "#4f83c2", outer: "#4f83c2", inner: "#e08a3c" };

const state = { fields: [], presets: {}, presetRows: [], models: [], generation: 0, pending: 0, busyTimer: null,
                kind: "single", scheduled: false, stiffness: null };
const $ = (sel) => document.querySelector(sel);

// ------------------------------------------------------------------ talking to the API

async function api(path, body) {
  const init = body === undefined ? {} : { method: "POST", headers: { "Content-Type": "application/json" },
                                           body: JSON.stringify(body) };
  const reply = await fetch(path, init);
  const isJson = (reply.headers.get("content-type") || "").startsWith("application/json");
  if (!reply.ok) {
    const problem = isJson ? await reply.json() : { text: `HTTP ${reply.status}` };
    throw Object.assign(new Error(problem.text), { problem });
  }
  return reply;
}

async function apiJson(path, body) { return (await api(path, body)).json(); }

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

// Runs one panel's request; drops the answer if a newer design was asked for meanwhile.
async function panel(id, generation, task) {
  const el = document.getElementById(id);
  el.setAttribute("aria-busy", "true");
  working(+1);
  try {
    await task(() => generation === state.generation);
  } finally {
    el.setAttribute("aria-busy", "false");
    working(-1);
  }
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
  if (field.choices) {
    wrap.innerHTML = `<label for="${id}">${field.label}${unit}</label>
      <select id="${id}">${field.choices.map((c) => `<option>${c}</option>`).join("")}</select>`;
    wrap.querySelector("select").addEventListener("change", changed);
    return wrap;
  }
  wrap.innerHTML = `<label for="${id}">${field.label}${unit}</label>
    <input type="range" id="${id}-slider" min="${field.slider_min}" max="${field.slider_max}" step="${field.step}"
           aria-label="${field.label} slider">
    <input type="number" id="${id}" step="${field.integer ? 1 : "any"}">`;
  const [slider, box] = wrap.querySelectorAll("input");
  slider.addEventListener("input", () => { box.value = slider.value; changed(); });
  box.addEventListener("input", () => { slider.value = box.value; changed(); });
  return wrap;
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
  if (box.value.trim() === "") return null;
  const value = Number(box.value);
  return Number.isFinite(value) ? value : box.value;     // let the server word a bad entry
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

// What the API is sent: the preset by name while the controls still show it (so files are named like
// `rebo ... --preset NAME` writes them), else the fields themselves.
function requestDesign() {
  const name = $("#preset").value;
  const design = currentDesign();
  if (name && state.presets[name] && sameDesign(design, state.presets[name])) return { preset: name };
  if (name) { $("#preset").value = ""; describePreset(); }
  return design;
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

function showStatus(problem, warnings) {
  const status = $("#status");
  if (problem) {
    status.className = "status bad";
    status.innerHTML = "";
    status.append(`Cannot fold: ${problem.text.split("; try ")[0]}`);
    if (problem.feasible) {
      const hint = document.createElement("span");
      hint.className = "feasible";
      hint.textContent = `Nearest feasible: ${problem.feasible}`;
      status.append(hint);
    }
  } else {
    status.className = "status ok";
    status.textContent = "Feasible: this spring folds." + (warnings.length ? " Warning: " + warnings.join("; ") : "");
  }
  document.querySelectorAll(".field.invalid").forEach((el) => el.classList.remove("invalid"));
  if (problem) {
    const name = problem.field.split(".").pop();
    document.querySelectorAll(`.field[data-field="${name}"]`).forEach((el) => el.classList.add("invalid"));
  }
  document.querySelectorAll(".panel").forEach((el) => el.classList.toggle("stale", Boolean(problem)));
}

const fmt = (x, digits = 2) => (x === null || x === undefined ? "–" : Number(x).toFixed(digits));

function showDerived(report) {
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

function showLegend(svgText) {
  const doc = new DOMParser().parseFromString(svgText, "image/svg+xml");
  const items = [];
  for (const group of doc.querySelectorAll("g[id]")) {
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
  const room = $("#patterns").clientWidth - 16 * figures.length;
  const pxPerMm = actual ? 96 / 25.4 : Math.min(6, room / sizes.reduce((sum, [w]) => sum + w, 0));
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
  if (files.length) showLegend(files[0].text);
  layoutPatterns();
}

function showMesh(mesh) {
  const traces = mesh.layers.map((layer) => ({
    type: "mesh3d", name: layer.part, showlegend: true,
    x: layer.vertices_mm.map((v) => v[0]), y: layer.vertices_mm.map((v) => v[1]), z: layer.vertices_mm.map((v) => v[2]),
    i: layer.triangles.map((t) => t[0]), j: layer.triangles.map((t) => t[1]), k: layer.triangles.map((t) => t[2]),
    color: PART_COLOURS[layer.part] || "#888", opacity: layer.part === "outer" ? 0.55 : 1, flatshading: true,
    lighting: { ambient: 0.55, diffuse: 0.8, specular: 0.1 }, hoverinfo: "name",
  }));
  const axis = (title) => ({ title: { text: title }, showbackground: false });
  Plotly.react("fold3d", traces, {
    margin: { l: 0, r: 0, t: 0, b: 0 }, uirevision: "keep",      // keep the user's rotation across updates
    scene: { aspectmode: "data", xaxis: axis("x (mm)"), yaxis: axis("y (mm)"), zaxis: axis("z, tube axis (mm)"),
             camera: { eye: { x: 1.6, y: 1.6, z: 0.9 } } },
    legend: { x: 0, y: 1 },
  }, { displaylogo: false, responsive: true });
}

function showStiffness(answers) {
  const blocks = answers.map(({ model, reply, problem }) => {
    if (!reply && !problem) {               // a model of seconds: solved when asked for, not on every change
      return `<div class="model" data-model="${model.key}"><b>${model.name}</b>
        <div><button type="button" data-solve="${model.key}">Solve with this model</button>
        <span class="note">takes seconds: ${model.summary}</span></div></div>`;
    }
    if (problem) return `<div class="model" data-model="${model.key}"><b>${model.name}</b><div class="refused">${problem.text}</div></div>`;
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
  if (!good.length) return;                        // keep the last curve rather than an empty plot
  const traces = good.map(({ model, reply }) => ({
    type: "scatter", mode: "lines", name: model.name,
    x: reply.curve_samples.stroke_mm, y: reply.curve_samples.force_N,
  }));
  // the stack goes solid at the end of the stroke (tens of kN): scale to the Hookean part instead
  const usable = good.map((a) => a.reply.report.curve);
  const top = 2.5 * Math.max(...usable.map((c) => c.force_at_usable_stroke_N));
  const shapes = usable.map((c) => ({ type: "line", x0: c.usable_stroke_mm, x1: c.usable_stroke_mm, y0: 0, y1: top,
                                      line: { dash: "dot", width: 1, color: "#5b6570" } }));
  Plotly.react("curve", traces, {
    margin: { l: 55, r: 10, t: 10, b: 45 }, xaxis: { title: { text: "stroke (mm)" } },
    yaxis: { title: { text: "force (N)" }, range: [0, top] }, legend: { x: 0, y: 1 }, shapes,
    annotations: [{ x: usable[0].usable_stroke_mm, y: top, text: "usable stroke", showarrow: false,
                    xanchor: "right", yanchor: "top" }],
  }, { displaylogo: false, responsive: true });
}

// ------------------------------------------------------------------ stiffness models

function stiffnessOf(design, model) {
  return apiJson("/api/stiffness", { ...design, model: model.key })
    .then((reply) => ({ model, reply }), (err) => ({ model, problem: err.problem || { text: String(err) } }));
}

// the button of a slow model: solve it for the design on show, busy until it answers
async function solve(button) {
  const generation = state.generation, shown = state.stiffness;
  button.disabled = true;
  await panel("stiffness-panel", generation, async (current) => {
    const model = state.models.find((m) => m.key === button.dataset.solve);
    const answer = await stiffnessOf(shown.design, model);
    if (!current()) return;
    shown.answers = shown.answers.map((a) => (a.model.key === model.key ? answer : a));
    showStiffness(shown.answers);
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

async function update() {
  state.scheduled = false;
  const generation = ++state.generation;
  const design = requestDesign();
  showCommand(design);
  const tasks = [
    panel("derived-panel", generation, async (current) => {
      try {
        const reply = await apiJson("/api/info", design);
        if (!current()) return;
        showStatus(null, reply.warnings);
        showDerived(reply.report);
      } catch (err) {
        if (current()) showStatus(err.problem || { text: String(err), field: "" }, []);
      }
    }),
    panel("pattern-panel", generation, async (current) => {
      const reply = await apiJson("/api/pattern", { ...design, formats: ["svg"], profile: "laser", inline: true });
      if (current()) showPatterns(reply.files);
    }),
    panel("fold-panel", generation, async (current) => {
      const mesh = await apiJson("/api/fold/mesh", design);
      if (current()) showMesh(mesh);
    }),
    panel("stiffness-panel", generation, async (current) => {
      const answers = await Promise.all(state.models.map((model) =>
        model.live ? stiffnessOf(design, model) : Promise.resolve({ model })));
      if (!current()) return;
      state.stiffness = { design, answers };
      showStiffness(answers);
    }),
  ];
  // a refused design is reported once, by the status line; the other panels keep their last picture
  await Promise.allSettled(tasks);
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

const DOWNLOADS = {
  pattern: (fmt) => ({ formats: [fmt], profile: $("#profile").value }),
  fold: (fmt) => ({ formats: [fmt], solid: fmt === "stl", preview: false }),
  build: () => ({ zip: true }),
};

async function download(button) {
  const [job, fmt] = button.dataset.download.split(":");
  const body = { ...requestDesign(), ...DOWNLOADS[job](fmt) };
  button.disabled = true;
  working(+1);
  try {
    const listing = await apiJson(`/api/${job}`, body);
    const wanted = listing.files.filter((f) => f.path.endsWith(`.${fmt}`));
    for (const f of wanted) {
      const reply = await api(`/api/${job}/files/${encodeURI(f.path)}`, body);
      save(await reply.blob(), f.path.split("/").pop());
    }
  } catch (err) {
    showStatus(err.problem || { text: String(err), field: "" }, []);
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
  const select = $("#preset");
  for (const row of presets.presets) {
    const option = new Option(row.status === "ok" ? row.name : `${row.name} (cannot fold)`, row.name);
    option.disabled = row.status !== "ok";
    select.append(option);
  }
  select.value = "juggler";
  select.addEventListener("change", () => {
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
  $("#profile").addEventListener("change", () => showCommand(requestDesign()));
  $("#actual-size").addEventListener("change", layoutPatterns);
  window.addEventListener("resize", layoutPatterns);
  document.querySelectorAll("[data-download]").forEach((b) => b.addEventListener("click", () => download(b)));
  $("#download-toml").addEventListener("click", () =>
    save(new Blob([designToml(currentDesign())], { type: "application/toml" }), "design.toml"));
  fillControls(state.presets.juggler);
  describePreset();
  await update();
}

// Switching single <-> double keeps the values: a single layer becomes the outer one (the inner starts as a
// copy, to be edited), a double keeps its outer layer.
function fillFrom(design) {
  const single = "outer" in design ? design.outer : design;
  if (state.kind === "single") fillControls(single);
  else fillControls({ outer: single, inner: "outer" in design ? design.inner : { ...single } });
}

window.addEventListener("DOMContentLoaded", () => {
  start().catch((err) => { $("#status").className = "status bad"; $("#status").textContent = String(err); });
});
