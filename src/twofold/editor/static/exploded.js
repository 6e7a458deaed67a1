// The exploded 3D view (Rivers et al. 2010, Fig. 2, left): the model as the billboards it is made of. Each
// painted stroke's picture at the current view lies on a billboard in the image plane at its anchor's depth;
// its anchor is the green cross. Seen straight on (orbit 0°, 0°) it is the canvas; drag to orbit round it.
// The server gives the pictures and anchors (POST /api/billboards); this module only projects them.

import {ctx} from "./context.js";
import * as media from "./media-api.js";

const $ = (id) => document.getElementById(id);
const SVG_NS = "http://www.w3.org/2000/svg";
const SIZE = 360;                 // the view's own SVG units
const DEFAULT_ORBIT = {yaw: -40, pitch: -20};
const DEG = Math.PI / 180;

const panel = document.createElement("section");
panel.className = "panel";
panel.id = "exploded-panel";
panel.innerHTML = `
  <details id="exploded-details">
    <summary class="panel-head">Exploded 3D view <output id="exploded-out"></output></summary>
    <svg id="exploded" class="exploded" viewBox="${-SIZE / 2} ${-SIZE / 2} ${SIZE} ${SIZE}"
         aria-label="billboards and anchors in 3D: drag to orbit"></svg>
    <div class="tool-row">
      <button id="exploded-reset" type="button">Reset orbit</button>
      <label><input id="exploded-boards" type="checkbox" checked> billboards</label>
      <span class="hint">drag to orbit · green crosses: anchors</span>
    </div>
  </details>`;
$("view-panels").append(panel);

let orbit = {...DEFAULT_ORBIT};
let data = null;        // the last /api/billboards answer
let fetching = false, again = false;

function el(name, attrs, parent) {
  const n = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) n.setAttribute(k, String(v));
  parent.append(n);
  return n;
}

async function fetchBillboards() {
  if (!$("exploded-details").open || ctx.state?.model?.state === "invalid") return;
  if (fetching) { again = true; return; }
  fetching = true;
  try {
    data = await media.billboards(ctx.state.view);
    draw();
  } catch (e) {
    ctx.report(e, "The exploded view: ");
  } finally {
    fetching = false;
    if (again) { again = false; fetchBillboards(); }
  }
}

/** A projector from the current view's camera space (canvas pixels about the centre, depth toward the
 * viewer) to the exploded view's SVG units: the orbit's rotation (R = Rx·Ry, as views), then perspective. */
function projector() {
  // fitted to the model's extent in 3D, which no orbit changes, so that orbiting never zooms
  const mx = data.width / 2, my = data.height / 2;
  let radius = 1;
  for (const b of data.billboards) {
    for (const [x, y] of b.points) radius = Math.max(radius, Math.hypot(x - mx, y - my, b.depth));
  }
  const distance = 4 * radius;
  const fit = SIZE * 0.42 / radius * (distance - radius) / distance;
  const cy = Math.cos(orbit.yaw * DEG), sy = Math.sin(orbit.yaw * DEG);
  const cp = Math.cos(orbit.pitch * DEG), sp = Math.sin(orbit.pitch * DEG);
  return ([x, y, z]) => {
    const x1 = cy * x + sy * z, z1 = -sy * x + cy * z;
    const y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;
    const s = distance / (distance - z2);
    return [x1 * s * fit, y2 * s * fit, z2];
  };
}

function pathData(points, closed, subpaths, place) {
  const starts = [0, ...subpaths, points.length];
  let d = "";
  const f = (p) => `${p[0].toFixed(2)},${p[1].toFixed(2)}`;
  for (let r = 0; r + 1 < starts.length; r++) {
    const ring = points.slice(starts[r], starts[r + 1]).map(place);
    if (!ring.length) continue;
    d += `M${f(ring[0])}`;
    for (let i = 1; i + 2 < ring.length + (closed ? 1 : 0); i += 3) {
      const end = ring[(i + 2) % ring.length];
      d += `C${f(ring[i])} ${f(ring[i + 1])} ${f(end)}`;
    }
    if (closed) d += "Z";
  }
  return d;
}

function draw() {
  const svg = $("exploded");
  svg.replaceChildren();
  if (!data) return;
  $("exploded-out").textContent = `orbit ${Math.round(orbit.yaw)}°, ${Math.round(orbit.pitch)}°`;
  const project = projector();
  const cx = data.width / 2, cy = data.height / 2;
  // the view's camera: the axis through the origin toward the viewer of the canvas
  const axis = el("g", {class: "exploded-axis"}, svg);
  const reach = Math.max(...data.billboards.map((b) => Math.abs(b.depth)), 40) * 1.5;
  const o = project([0, 0, 0]), toward = project([0, 0, reach]);
  el("line", {x1: o[0], y1: o[1], x2: toward[0], y2: toward[1]}, axis);
  el("text", {x: toward[0] + 3, y: toward[1] - 3}, axis).textContent = "to the viewer";
  const boards = data.billboards.map((b) => {
    const z = b.anchor_view[2];
    const at = project([b.anchor_view[0] - cx, b.anchor_view[1] - cy, z]);
    return {b, z, at};
  });
  // painted far to near as the orbiting camera sees them
  boards.sort((p, q) => p.at[2] - q.at[2]);
  const showBoards = $("exploded-boards").checked;
  for (const {b, z, at} of boards) {
    const g = el("g", {class: "billboard", "data-stroke": b.stroke}, svg);
    const place = ([x, y]) => project([x - cx, y - cy, z]);
    if (showBoards && b.points.length) {
      const xs = b.points.map((p) => p[0]), ys = b.points.map((p) => p[1]);
      const m = 6;
      const [x0, x1, y0, y1] = [Math.min(...xs) - m, Math.max(...xs) + m, Math.min(...ys) - m, Math.max(...ys) + m];
      const quad = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]].map(place);
      el("polygon", {class: "board", points: quad.map((p) => `${p[0]},${p[1]}`).join(" ")}, g);
    }
    const st = b.style;
    el("path", {class: "picture", d: pathData(b.points, b.closed, b.subpaths, place),
                fill: st.fill ?? "none", stroke: st.stroke ?? "none", "stroke-width": Math.max(0.5, st.width * 0.7),
                opacity: st.opacity ?? 1, "fill-rule": b.subpaths.length ? "evenodd" : "nonzero"}, g);
    const k = 4;
    const cross = el("g", {class: "anchor" + (b.anchored ? "" : " unanchored")}, g);
    el("line", {x1: at[0] - k, y1: at[1], x2: at[0] + k, y2: at[1]}, cross);
    el("line", {x1: at[0], y1: at[1] - k, x2: at[0], y2: at[1] + k}, cross);
    el("title", {}, g).textContent = `${b.name ?? b.stroke}: anchor (${b.anchor.map((v) => v.toFixed(1)).join(", ")}), depth ${b.depth.toFixed(1)}`;
  }
}

// -- orbiting --

const svg = $("exploded");
svg.addEventListener("pointerdown", (e) => {
  if (e.button !== 0) return;
  svg.setPointerCapture(e.pointerId);
  const start = {x: e.clientX, y: e.clientY, orbit: {...orbit}};
  const box = svg.getBoundingClientRect();
  const move = (ev) => {
    // a drag across the whole view turns half a turn
    orbit = {yaw: start.orbit.yaw + (ev.clientX - start.x) / box.width * 180,
             pitch: Math.max(-90, Math.min(90, start.orbit.pitch - (ev.clientY - start.y) / box.height * 180))};
    draw();
  };
  svg.addEventListener("pointermove", move);
  svg.addEventListener("pointerup", () => svg.removeEventListener("pointermove", move), {once: true});
});
$("exploded-reset").addEventListener("click", () => { orbit = {...DEFAULT_ORBIT}; draw(); });
$("exploded-boards").addEventListener("change", draw);
$("exploded-details").addEventListener("toggle", () => { if ($("exploded-details").open) fetchBillboards(); });
ctx.on("pose", fetchBillboards);
