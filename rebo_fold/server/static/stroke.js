// The spring moving: the stroke slider, Play, the force at the stroke, and the stiffness panel.
"use strict";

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
// (`first`: a promise to wait for before asking, such as the new design's pattern being drawn)
function loadMotion(generation, design, model, first = null) {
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
        if (first) await first;
        if (generation !== state.generation) return null;        // a newer design: never sent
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
  const blocks = answers.map(({ model, reply, problem, testProblem }) => {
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
    const caveat = reply.report.physics && reply.report.physics.caveat;  // ... and what it is not yet
    return `<div class="model" data-model="${model.key}"><b>${model.name}</b>
      <div><span class="k" data-stiffness="${p.stiffness_N_per_m}">${fmt(p.stiffness_N_per_m, 1)} N/m</span>
      ${p.in_domain ? "in domain" : `flagged (${p.flags.length})`}</div>${iv ? intervalLine(iv) : ""}${per}
      ${caveat ? `<div class="caveat note">${esc(caveat.text)}</div>` : ""}
      <div>usable stroke ${fmt(c.usable_stroke_mm, 1)} mm · ${fmt(c.force_at_usable_stroke_N, 1)} N · stored
      ${fmt(c.stored_energy_J, 3)} J · buckling margin ${fmt(p.buckling_margin_deg, 1)}°</div>${flags}
      ${model.kind === "physics" ? virtualTest(model, reply.report.protocol, testProblem) : ""}</div>`;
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
  const tests = good.filter((a) => a.reply.report.protocol);          // the virtual test's record, as recorded
  for (const { reply } of tests) {
    const t = reply.report.protocol;
    traces.push({ type: "scatter", mode: "lines", name: "the paper's test: its record", line: { dash: "dash" },
                  x: t.curve.stroke_mm, y: t.curve.force_N });
  }
  // the stack goes solid at the end of the stroke (tens of kN): scale to the Hookean part instead
  const usable = good.map((a) => a.reply.report.curve);
  const top = 2.5 * Math.max(...usable.map((c) => c.force_at_usable_stroke_N));
  const shapes = usable.map((c) => ({ type: "line", x0: c.usable_stroke_mm, x1: c.usable_stroke_mm, y0: 0, y1: top,
                                      line: { dash: "dot", width: 1, color: "#5b6570" } }));
  $("#curve-summary").textContent = "Force–stroke curve: " + good.map(({ model, reply }) => {
    const p = reply.report.prediction, c = reply.report.curve;
    return `${model.name}, stiffness ${fmt(p.stiffness_N_per_m, 1)} N/m, usable stroke ${fmt(c.usable_stroke_mm, 1)} mm ` +
      `at ${fmt(c.force_at_usable_stroke_N, 1)} N, solid at ${fmt(c.solid_stroke_mm, 1)} mm`;
  }).join("; ") + "." + tests.map(({ model, reply }) => {
    const t = reply.report.protocol;
    return ` The paper's test on ${model.name}: ${fmt(t.stiffness_N_per_m, 1)} N/m, linear over ` +
      `${fmt(100 * t.hookean_fraction_of_travel, 0)} % of the travel; its record ends at ${fmt(t.reached_stroke_mm, 1)} mm.`;
  }).join("");
  // what the lines are: each model's K on one assumed shape, not each model's own path (that is the record)
  const share = fmt(100 * usable[0].hookean_fraction, 0);
  $("#curve-note").textContent = `Each model's K drawn on one assumed shape: linear over ${share} % of the ` +
    "travel (the paper reports well over two thirds), then stiffening to solid; not each model's own path." +
    tests.map(({ reply }) => {
      const t = reply.report.protocol;
      return ` The physics model's own record (the paper's test, dashed) leaves its line after ` +
        `${fmt(100 * t.hookean_fraction_of_travel, 0)} % of the travel.`;
    }).join("");
  Plotly.react("curve", traces, {
    margin: { l: 55, r: 10, t: 10, b: 45 }, xaxis: { title: { text: "stroke (mm)" }, automargin: true },
    // the legend above the plotted area: long names (the paper's test) would cover the curves and the label
    yaxis: { title: { text: "force (N)" }, range: [0, top], automargin: true }, shapes,
    legend: { orientation: "h", x: 0, xanchor: "left", y: 1.02, yanchor: "bottom" },
    annotations: [{ x: usable[0].usable_stroke_mm, y: top, text: "usable stroke", showarrow: false,
                    xanchor: "right", yanchor: "top" }],
  }, PLOT_CONFIG);
  return true;
}

// ------------------------------------------------------------------ stiffness models

// a K's interval: its band and each term, or that a term was not estimated (a record's note says what is not in it)
function intervalLine(iv) {
  const terms = ["discretisation", "calibration", "model"].map((t) => {
    const share = iv[`relative_${t}`];
    return share === null || share === undefined ? `${t} not estimated` : `${t} ${fmt(100 * share, 1)} %`;
  }).join(", ");
  return `<div class="interval" data-low="${iv.low_N_per_m}" data-high="${iv.high_N_per_m}">
    interval ${fmt(iv.low_N_per_m, 0)}–${fmt(iv.high_N_per_m, 0)} N/m (±${fmt(100 * iv.relative_total, 0)} %,
    1 sigma: ${terms})${iv.note ? `<div class="note">${esc(iv.note)}</div>` : ""}</div>`;
}

// The physics model's virtual test (the paper's compression, as `rebo stiffness --protocol paper`): a button
// until it is run, then its fitted K, the Hookean region and where the record ends
function virtualTest(model, t, problem) {
  if (!t) {
    const why = problem ? `<div class="refused">${esc(problem.kind === "refused" ? inWords(problem)
                                                    : headline(null, { ...problem, what: "the paper's test" }))}</div>` : "";
    return `${why}<div><button type="button" data-solve="${model.key}" data-protocol="paper">Run the paper's test</button>
      <span class="note">its compression to solid or 40 N, done virtually; K is the slope of the linear part (tens of
      seconds)</span></div>`;
  }
  return `<div class="virtual-test" data-stiffness="${t.stiffness_N_per_m}" data-hookean="${t.hookean_fraction_of_travel}">
    <div>the paper's test: <span class="k">${fmt(t.stiffness_N_per_m, 1)} N/m</span>, the slope of its linear part:
      ${fmt(t.hookean_end_stroke_mm, 2)} mm, ${fmt(100 * t.hookean_fraction_of_travel, 0)} % of the
      ${fmt(t.travel_mm, 1)} mm travel (R² ${fmt(t.r_squared, 4)})</div>${t.interval ? intervalLine(t.interval) : ""}
    <div class="note">record ends at ${fmt(t.reached_stroke_mm, 1)} mm: ${esc(t.stopped)}</div></div>`;
}

function stiffnessOf(design, model, extra = {}) {
  return apiJson("/api/stiffness", { ...design, model: model.key, ...extra }, designSignal())
    .then((reply) => ({ model, reply }), (err) => ({ model, problem: problemFrom(err) }));
}

// the button of a slow model: solve it for the design on show, busy until it answers
async function solve(button) {
  const generation = state.generation, shown = state.stiffness;
  if (!shown || shown.generation !== generation) return;      // the stiffness on show is an older design's
  const model = state.models.find((m) => m.key === button.dataset.solve);
  button.disabled = true;
  const extra = button.dataset.protocol ? { protocol: button.dataset.protocol } : {};
  await panel("stiffness-panel", generation, null, shown.design, () => stiffnessOf(shown.design, model, extra), (answer) => {
    // a test that fails keeps the model's K on show and says why beside its button
    const keep = (a) => (answer.problem && extra.protocol && a.reply ? { ...a, testProblem: answer.problem } : answer);
    shown.answers = shown.answers.map((a) => (a.model.key === model.key ? keep(a) : a));
    return showStiffness(shown.answers);
  });
}
