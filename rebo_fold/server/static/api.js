// Talking to the API: requests, their failures in one shape, and each panel's busy and stale state.
"use strict";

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
