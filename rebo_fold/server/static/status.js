// The status line: what the server last said about the design on show, in the page's own words.
"use strict";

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
