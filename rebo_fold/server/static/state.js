// rebo_fold designer: controls -> the HTTP API -> pattern, folded spring, numbers and stiffness.
// Vanilla JS, no build step, classic scripts loaded in order (index.html) that share one scope:
// state.js, api.js, controls.js, status.js, views.js, stroke.js, app.js (which starts the page).
// plotly.js is served by this app from the installed plotly package.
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
const fmt = (x, digits = 2) => (x === null || x === undefined ? "–" : Number(x).toFixed(digits));
