// The controls built from the spec fields, the design they hold, and the equivalent command line.
"use strict";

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
