// The views: derived numbers, the crease patterns and the folded spring in 3D.
"use strict";

// ------------------------------------------------------------------ the views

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
