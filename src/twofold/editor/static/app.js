// The editor page. It holds no geometry: the server poses the model (POST /api/pose gives the SVG), tells
// where a stroke's handles are in the current view (/api/control_points), and takes edits as operations
// against a revision (/api/ops). The page only draws what it is given and the handle being dragged.

import * as api from "./api.js";
import {ApiError} from "./api.js";
import {ViewGrid} from "./viewgrid.js";
import {ctx} from "./context.js";
import {strokeSwitches, StrokePanel} from "./strokepanel.js";
import {PenTool} from "./pen.js";
import {LassoTool} from "./lasso.js";
import {timing} from "./timing.js";

// modules of the page that add a panel or a tool; each uses only ./context.js and ./api.js
const PANELS = ["regions", "timeline", "turntable", "exploded", "transfer"];

const SVG_NS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);

// the token came in the address bar; the server answered with a cookie, so keep it out of the history
if (new URLSearchParams(location.search).has("token")) history.replaceState(null, "", location.pathname);

const state = {
  model: null,          // the last GET /api/model answer
  revision: -1,         // the revision this tab's picture and edits are at
  savedRevision: null,  // the last revision the server said is on disk (its WebSocket "saved" event)
  view: {yaw: 0, pitch: 0, time: 0},
  selected: null,       // the selected stroke's id (the one whose handles and style are shown)
  chosen: [],           // every selected stroke's id (Shift/Ctrl+click adds one), the selected one too
  tool: null,           // the canvas tool in use (the Bézier pen, the lasso), which takes the pointer
  handles: null,        // the /api/control_points answer for the selected stroke at the current view
  dragging: null,       // a handle drag in progress (kept local until release)
  drawing: null,        // a new stroke being drawn: {points: [[x, y] in canvas pixels], sharp: [bool]}
  frame: null,          // the last pose's canvas size {width, height}: the model origin is at its centre
  // names this tab to the server, which keeps its last frame so depth order is steady while browsing
  tab: Math.random().toString(36).slice(2, 10),
};

/**
 * A task that runs at most once at a time; asked again while it runs, it runs once more afterwards, with
 * the state as it is then. So a fast drag never queues requests, and the last view always gets shown.
 */
function latest(task) {
  let running = false, again = false;
  const run = async () => {
    if (running) { again = true; return; }
    running = true;
    try { await task(); } catch (e) { report(e); } finally {
      running = false;
      if (again) { again = false; run(); }
    }
  };
  return run;
}

// -- messages --

function say(text, kind = "info") {
  const m = $("message");
  m.textContent = text;
  m.className = kind;
  m.hidden = !text;
}

function report(e, prefix = "") {
  if (!(e instanceof ApiError)) { console.error(e); say(prefix + String(e), "error"); return; }
  const problems = (e.body.problems ?? []).map(([p, m]) => `${p || "/"}: ${m}`).join("\n");
  say(prefix + e.message + (problems ? `\n${problems}` : ""), "error");
}

function renderStatus() {
  const m = state.model;
  const s = $("status");
  s.replaceChildren();
  if (!m) return;
  const part = (text, cls) => {
    const span = document.createElement("span");
    span.textContent = text;
    if (cls) span.className = cls;
    if (s.childNodes.length) s.append(" · ");
    s.append(span);
  };
  part(`revision ${m.revision}`);
  if (m.state === "invalid") part("the file failed to load; it is not changed", "bad");
  else if (m.save_error) part(`save failed: ${m.save_error}`, "bad");
  else if (m.state === "new" && m.saved_revision === null && !m.dirty) part("new model: no file yet");
  else if (m.dirty) part("unsaved", "unsaved");
  else part("saved");
  const problems = m.problems?.length ?? 0;
  part(`${problems} problem${problems === 1 ? "" : "s"}`, problems ? "bad" : "");
  const warnings = m.warnings ?? [];
  if (warnings.length) {
    part(`${warnings.length} warning${warnings.length === 1 ? "" : "s"}`, "unsaved");
    s.lastChild.title = warnings.join("\n");
  }
  $("undo").disabled = !(m.undo?.length);
  $("redo").disabled = !(m.redo?.length);
  $("undo").title = m.undo?.length ? `Undo ${m.undo[0] ?? "the last change"} (Ctrl+Z)` : "Nothing to undo";
  $("redo").title = m.redo?.length ? `Redo ${m.redo[0] ?? "the change"} (Ctrl+Shift+Z)` : "Nothing to redo";
}

// -- the document --

const strokes = () => state.model?.document?.strokes ?? [];
const strokeIndex = (id) => strokes().findIndex((s) => s.id === id);
const editable = () => state.model?.state !== "invalid";

const loadModel = latest(async () => {
  const m = await api.getModel();
  // the save may have finished while the model was on its way: its "saved" event came first
  if (m.state !== "invalid" && state.savedRevision !== null && state.savedRevision >= m.revision) {
    m.saved_revision = state.savedRevision;
    m.dirty = false;
    m.save_error = null;
  }
  state.model = m;
  state.revision = m.revision;
  $("file").textContent = m.file ?? "?";
  document.title = `${m.file} · twofold edit`;
  const problems = $("problems");
  if (m.state === "invalid") {
    // shown with its errors, not replaced: the server will not write over it either
    problems.hidden = false;
    problems.textContent = `${m.error}\n` + m.problems.map(([p, msg]) => `${p || "/"}: ${msg}`).join("\n");
    $("canvas").replaceChildren();
  } else {
    problems.hidden = true;
  }
  if (state.selected !== null && strokeIndex(state.selected) < 0) state.selected = null;
  state.chosen = state.chosen.filter((id) => strokeIndex(id) >= 0);
  if (state.selected !== null && !state.chosen.includes(state.selected)) state.chosen.push(state.selected);
  renderStrokes();
  renderStatus();
  if (m.state !== "invalid") {
    showPose();
    refreshSelection();
  }
  ctx.emit("model", m);
});

function renderStrokes() {
  const list = $("strokes");
  list.replaceChildren();
  for (const [i, s] of strokes().entries()) {
    const li = document.createElement("li");
    li.dataset.stroke = s.id;
    const visible = s.visible !== false;
    li.classList.toggle("selected", s.id === state.selected);
    li.classList.toggle("chosen", state.chosen.includes(s.id));
    li.classList.toggle("hidden", !visible);
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = visible;
    box.title = visible ? "shown: click to hide" : "hidden: click to show";
    box.setAttribute("aria-label", `show ${s.name ?? s.id}`);
    box.addEventListener("click", (e) => e.stopPropagation());
    box.addEventListener("change", () => edit(box.checked ? "show stroke" : "hide stroke",
      [{op: "add", path: `/strokes/${i}/visible`, value: box.checked}]));
    const name = document.createElement("span");
    name.className = "name";
    name.textContent = s.name ?? s.id;
    li.append(box, name);
    if (s.mirror_of) {
      const tag = document.createElement("span");
      tag.className = "tag";
      tag.textContent = `mirror of ${s.mirror_of}`;
      li.append(tag);
    }
    li.append(strokeSwitches(s, i));
    li.addEventListener("click", (e) => select(s.id, {toggle: e.shiftKey || e.ctrlKey || e.metaKey}));
    name.title = "double-click to rename";
    name.addEventListener("dblclick", (e) => {
      e.preventDefault();
      select(s.id);
      const field = $("stroke-name");
      field.value = s.name ?? "";
      field.focus();
      field.select();
    });
    list.append(li);
  }
}

// -- the canvas --

const showPose = latest(async () => {
  if (!editable()) return;
  const view = {...state.view};
  const asked = performance.now();
  const res = await api.pose({...view, tab: state.tab});
  const received = performance.now();
  // parsed as SVG, not set as HTML: the picture is inert markup
  const svg = new DOMParser().parseFromString(res.svg, "image/svg+xml").documentElement;
  if (svg.nodeName !== "svg") throw new Error("the server's picture is not SVG");
  // moved into the page, not copied: a drag across the grid puts up dozens of pictures a second
  const picture = document.adoptNode(svg);
  picture.id = "picture";
  picture.removeAttribute("width");
  picture.removeAttribute("height");
  picture.dataset.yaw = view.yaw;
  picture.dataset.pitch = view.pitch;
  picture.dataset.revision = res.revision;
  state.frame = {width: res.width, height: res.height};
  const old = $("picture");
  let handles = $("handles");
  if (old && handles) {
    old.replaceWith(picture);
  } else {
    handles = makeHandleLayer();
    $("canvas").replaceChildren(picture, handles);
  }
  const box = picture.getAttribute("viewBox") ?? `0 0 ${res.width} ${res.height}`;
  if (handles.getAttribute("viewBox") !== box) handles.setAttribute("viewBox", box);
  markSelected();
  timing.pictureShown(asked, received);
  ctx.emit("pose", res);
  if (res.revision !== state.revision) loadModel();
});

function makeHandleLayer() {
  const layer = document.createElementNS(SVG_NS, "svg");
  layer.id = "handles";
  // a tool in use (the pen, the lasso) takes the pointer; else handles are dragged
  const route = (name, fallback) => (e) => {
    if (state.tool) { state.tool[name]?.(e, canvasPoint(e)); return; }
    fallback(e);
  };
  layer.addEventListener("pointerdown", route("pointerdown", startDrag));
  layer.addEventListener("pointermove", route("pointermove", moveDrag));
  layer.addEventListener("pointerup", route("pointerup", endDrag));
  layer.addEventListener("pointercancel", route("pointercancel", () => { state.dragging = null; drawHandles(); }));
  layer.addEventListener("click", drawClick);
  layer.addEventListener("dblclick", (e) => {
    if (state.tool) state.tool.dblclick?.(e, canvasPoint(e));
    else if (state.drawing) { e.preventDefault(); finishDrawing(); }
  });
  return layer;
}

function markSelected() {
  for (const p of document.querySelectorAll("#picture [data-stroke]")) {
    p.classList.toggle("selected", state.chosen.includes(p.getAttribute("data-stroke")));
  }
}

// a click on a stroke of the picture selects it (Shift/Ctrl+click: adds it, or takes it out); on the
// background: selects none. One listener for every picture the canvas shows.
$("canvas").addEventListener("click", (e) => {
  if (!e.target.closest?.("#picture")) return;
  const path = e.target.closest("[data-stroke]");
  const toggle = e.shiftKey || e.ctrlKey || e.metaKey;
  if (path) select(path.getAttribute("data-stroke"), {toggle});
  else if (!toggle) select(null);
});

// -- selection: its key views on the grid, its handles on the canvas --

/**
 * Select stroke ``id`` alone (null: none), or with ``toggle`` add it to the selection or take it out
 * (Shift/Ctrl+click). The last one added is the selected stroke whose handles and style are shown.
 */
function select(id, {toggle = false} = {}) {
  let chosen;
  if (toggle && id !== null) {
    chosen = state.chosen.includes(id) ? state.chosen.filter((c) => c !== id) : [...state.chosen, id];
  } else {
    chosen = id === null ? [] : [id];
  }
  const primary = chosen.includes(id) ? id : (chosen.at(-1) ?? null);
  if (primary === state.selected && chosen.length === state.chosen.length &&
      chosen.every((c) => state.chosen.includes(c))) return;
  const moved = primary !== state.selected;
  state.chosen = chosen;
  state.selected = primary;
  if (moved) state.handles = null;
  for (const li of $("strokes").children) {
    li.classList.toggle("selected", li.dataset.stroke === primary);
    li.classList.toggle("chosen", chosen.includes(li.dataset.stroke));
  }
  markSelected();
  drawHandles();
  if (moved) {
    refreshSelection();
    ctx.emit("select", primary);
  }
  ctx.emit("chosen", chosen);
}

function refreshSelection() {
  refreshKeys();
  refreshHandles();
}

const refreshKeys = latest(async () => {
  const id = state.selected;
  if (id === null || !editable()) { grid.setKeys([]); return; }
  const res = await api.keys(id);
  if (state.selected === id) grid.setKeys(res.keys);
});

const refreshHandles = latest(async () => {
  const id = state.selected;
  if (id === null || !editable()) { state.handles = null; drawHandles(); return; }
  const view = {...state.view};
  const res = await api.controlPoints(id, view);
  // a drag in progress keeps its own points until it is sent
  if (state.selected !== id || state.dragging) return;
  state.handles = {...res, view};
  drawHandles();
});

function describeSelection() {
  const info = $("selection-info");
  const h = state.handles;
  const s = strokes()[strokeIndex(state.selected)];
  const field = $("stroke-name");
  $("selection-edit").hidden = !s;
  $("delete-stroke").disabled = !s;
  if (s && document.activeElement !== field) field.value = s.name ?? "";
  if (s) field.placeholder = s.id;
  if (state.tool?.describe) { info.textContent = state.tool.describe(); return; }
  if (state.drawing) {
    const n = state.drawing.points.length;
    info.textContent = `Drawing a new ${$("draw-open").checked ? "open" : "closed"} stroke: ${n} handle` +
      `${n === 1 ? "" : "s"}. Click to add a handle, Alt+click for a sharp corner; Enter or double-click ` +
      "finishes, Esc cancels.";
    return;
  }
  if (!s) { info.textContent = "None. Click a stroke in the list or on the canvas."; return; }
  const name = s.name ?? s.id;
  if (!h) { info.textContent = `${name}`; return; }
  let where;
  if (h.mirror_of) where = `a mirror of “${h.mirror_of}”: select that stroke to edit it.`;
  else if (h.key_index !== null) where = `drawn key ${h.key_index} is at this view: dragging a handle changes it.`;
  else where = "no key at this view: dragging a handle adds one here, starting from the shape shown.";
  info.textContent = `${name} (${h.curve}, ${h.points.length} points): ${where}`;
}

function drawHandles() {
  describeSelection();
  const layer = $("handles");
  if (!layer) return;
  layer.replaceChildren();
  if (state.drawing) { drawDrawing(layer); return; }
  if (state.tool) { state.tool.draw(layer); return; }
  const h = state.handles;
  // handles belong to the view they were fetched for; a mirror partner is edited through its source
  if (!h || h.stroke !== state.selected || h.mirror_of) return;
  const [ox, oy] = h.canvas_offset;
  const points = (state.dragging?.points ?? h.points).map(([x, y]) => [x + ox, y + oy]);
  // the control polygon: what the drag changes, drawn here because the curve itself is the server's to draw
  const poly = document.createElementNS(SVG_NS, h.closed ? "polygon" : "polyline");
  poly.setAttribute("class", "polygon");
  poly.setAttribute("points", points.map((p) => p.join(",")).join(" "));
  layer.append(poly);
  for (const [i, [x, y]] of points.entries()) {
    const c = document.createElementNS(SVG_NS, "circle");
    c.setAttribute("class", "handle" + (state.dragging?.index === i ? " active" : ""));
    c.setAttribute("cx", x);
    c.setAttribute("cy", y);
    c.setAttribute("r", 5);
    c.dataset.index = i;
    layer.append(c);
  }
}

// -- dragging handles: local while the pointer moves, one deform when it is released --

function canvasPoint(e) {
  const layer = $("handles");
  return new DOMPoint(e.clientX, e.clientY).matrixTransform(layer.getScreenCTM().inverse());
}

function startDrag(e) {
  if (state.drawing) return;
  const index = e.target.dataset?.index;
  if (index === undefined || !state.handles || e.button !== 0) return;
  e.preventDefault();
  $("handles").setPointerCapture(e.pointerId);
  const p = canvasPoint(e);
  state.dragging = {index: +index, whole: e.shiftKey, start: [p.x, p.y], delta: [0, 0],
                    points: state.handles.points.map((q) => [...q])};
  drawHandles();
}

function moveDrag(e) {
  const d = state.dragging;
  if (!d) return;
  const p = canvasPoint(e);
  d.delta = [p.x - d.start[0], p.y - d.start[1]];
  d.points = state.handles.points.map(([x, y], i) =>
    (d.whole || i === d.index ? [x + d.delta[0], y + d.delta[1]] : [x, y]));
  drawHandles();
  timing.handleRedrawn(e.timeStamp);
}

async function endDrag() {
  const d = state.dragging;
  const h = state.handles;
  if (!d || !h) return;
  state.dragging = null;
  if (Math.hypot(...d.delta) < 0.5) { drawHandles(); return; }
  const indices = d.whole ? h.points.map((_, i) => i) : [d.index];
  // the deform tool of the server: in a view with no key it adds one from the shape shown (redraw in a view)
  const ok = await edit(d.whole ? "move stroke" : "move point", [{
    op: "deform", yaw: h.view.yaw, pitch: h.view.pitch, time: h.view.time,
    points: {[h.stroke]: indices}, translate: d.delta.map((v) => Math.round(v * 100) / 100),
  }]);
  if (!ok) drawHandles();
}

// -- drawing a new stroke: clicks place the handles of a spline, kept in canvas pixels until it is added --

function startDrawing() {
  if (!editable()) { say("The file failed to load: fix it first (see the problems above).", "error"); return; }
  if (state.drawing) return;
  setTool(null);
  state.drawing = {points: [], sharp: []};
  state.dragging = null;
  $("canvas").classList.add("drawing");
  $("new-stroke").classList.add("active");
  $("new-stroke").setAttribute("aria-pressed", "true");
  say("");
  drawHandles();
}

function stopDrawing() {
  state.drawing = null;
  $("canvas").classList.remove("drawing");
  $("new-stroke").classList.remove("active");
  $("new-stroke").setAttribute("aria-pressed", "false");
  drawHandles();
}

function drawClick(e) {
  if (!state.drawing || e.button !== 0) return;
  e.preventDefault();
  e.stopPropagation();
  // the second click of a double-click finishes (on dblclick) instead of adding the same point again
  if (e.detail >= 2) return;
  const p = canvasPoint(e);
  state.drawing.points.push([p.x, p.y]);
  state.drawing.sharp.push(e.altKey);
  drawHandles();
}

function drawDrawing(layer) {
  const d = state.drawing;
  const open = $("draw-open").checked;
  if (d.points.length > 1) {
    const poly = document.createElementNS(SVG_NS, open ? "polyline" : "polygon");
    poly.setAttribute("class", "polygon drawing");
    poly.setAttribute("points", d.points.map((p) => p.join(",")).join(" "));
    layer.append(poly);
  }
  for (const [i, [x, y]] of d.points.entries()) {
    let mark;
    if (d.sharp[i]) {
      mark = document.createElementNS(SVG_NS, "rect");
      mark.setAttribute("x", x - 4.5);
      mark.setAttribute("y", y - 4.5);
      mark.setAttribute("width", 9);
      mark.setAttribute("height", 9);
    } else {
      mark = document.createElementNS(SVG_NS, "circle");
      mark.setAttribute("cx", x);
      mark.setAttribute("cy", y);
      mark.setAttribute("r", 5);
    }
    mark.setAttribute("class", "new-handle" + (d.sharp[i] ? " sharp" : ""));
    layer.append(mark);
  }
}

function freshId() {
  const ids = new Set(strokes().map((s) => s.id));
  let n = strokes().length + 1;
  while (ids.has(`stroke${n}`)) n += 1;
  return `stroke${n}`;
}

async function finishDrawing() {
  const d = state.drawing;
  if (!d) return;
  const closed = !$("draw-open").checked;
  const need = closed ? 3 : 2;
  if (d.points.length < need) {
    say(`A ${closed ? "closed" : "open"} spline needs at least ${need} handles (it has ${d.points.length}): ` +
        "click more, or press Esc to cancel.", "error");
    return;
  }
  if (!state.frame) { say("The canvas is not shown yet: try again.", "error"); return; }
  const sharp = d.sharp.some(Boolean) ? [...d.sharp] : null;
  const points = d.points;
  stopDrawing();
  await newStroke("spline", closed, points, sharp);
}

/**
 * Add a stroke drawn in the current view: ``points`` in canvas pixels (the handle layer's units), ``sharp``
 * the spline's corner flags or null. Selects it when it is added; false if the server refused it.
 */
async function newStroke(curve, closed, points, sharp = null) {
  if (!state.frame) { say("The canvas is not shown yet: try again.", "error"); return false; }
  // canvas pixels to the view's screen space: the model origin is at the canvas centre (the canvas_offset
  // of /api/control_points), and the handle layer's viewBox is the canvas
  const [ox, oy] = [state.frame.width / 2, state.frame.height / 2];
  const round = (v) => Math.round(v * 100) / 100;
  const key = {yaw: state.view.yaw, pitch: state.view.pitch, time: state.view.time ?? 0,
               points: points.map(([x, y]) => [round(x - ox), round(y - oy)])};
  if (sharp) key.sharp = sharp;
  const id = freshId();
  const stroke = {id, name: id, closed, curve, style: {fill: null, stroke: "#000000", width: 2}, keys: [key]};
  const ok = await edit("add stroke", [{op: "add", path: "/strokes/-", value: stroke}],
                        "The new stroke was not added: ");
  if (ok) select(id);
  return ok;
}

// -- canvas tools (the Bézier pen, the lasso): one at a time; while one is in use it takes the pointer --

function setTool(tool) {
  if (state.tool === tool) return;
  const old = state.tool;
  state.tool = null;
  old?.stop?.();
  if (tool && state.drawing) stopDrawing();
  state.tool = tool;
  $("canvas").classList.toggle("tool", !!tool);
  for (const b of document.querySelectorAll("[data-tool]")) {
    const on = !!tool && b.dataset.tool === tool.name;
    b.classList.toggle("active", on);
    b.setAttribute("aria-pressed", String(on));
  }
  tool?.start?.();
  drawHandles();
}

// -- deleting and renaming the selected stroke --

function referrers(id) {
  // the format's references to a stroke (the server checks them too, and refuses with its problems)
  const doc = state.model?.document ?? {};
  const out = [];
  for (const s of strokes()) {
    if (s.id === id) continue;
    const name = `“${s.name ?? s.id}”`;
    if (s.mirror_of === id) out.push(`${name} is its mirror`);
    if (s.same_depth_as === id) out.push(`${name} keeps its depth (same_depth_as)`);
    if (typeof s.boolean === "string" && s.boolean.split(/[^\w.:-]+/).includes(id))
      out.push(`${name}'s Boolean expression uses it`);
  }
  for (const c of doc.constraints ?? []) {
    if (c.above === id || c.below === id) out.push(`an overlap constraint (${c.above} above ${c.below})`);
  }
  for (const g of doc.groups ?? []) {
    if ((g.strokes ?? []).includes(id)) out.push(`group “${g.id ?? "?"}”`);
  }
  return out;
}

async function deleteSelected() {
  const i = strokeIndex(state.selected);
  if (i < 0) { say("Select a stroke to delete first.", "error"); return; }
  const s = strokes()[i];
  const name = s.name ?? s.id;
  const refs = referrers(s.id);
  if (refs.length) {
    say(`“${name}” is not deleted: other parts of the model refer to it: ${refs.join("; ")}. ` +
        "Remove those references first.", "error");
    return;
  }
  const ok = await edit("delete stroke", [{op: "remove", path: `/strokes/${i}`}],
                        `“${name}” is not deleted: `);
  if (ok) { select(null); say(`Deleted “${name}” (Ctrl+Z brings it back).`); }
}

async function renameSelected() {
  const field = $("stroke-name");
  const i = strokeIndex(state.selected);
  if (i < 0) return;
  const s = strokes()[i];
  const name = field.value.trim();
  if (name === (s.name ?? "")) return;
  const list = name ? [{op: "add", path: `/strokes/${i}/name`, value: name}]
                    : (s.name !== undefined ? [{op: "remove", path: `/strokes/${i}/name`}] : []);
  if (list.length) await edit("rename stroke", list, "Not renamed: ");
}

// -- changes: operations, undo and redo, always against this tab's revision --

async function change(request, failure = "") {
  if (!editable()) { say("The file failed to load: fix it first (see the problems above).", "error"); return false; }
  try {
    const res = await request(state.revision);
    state.revision = res.revision;
    say("");
    await loadModel();
    return true;
  } catch (e) {
    if (e instanceof ApiError && e.status === 409 && e.body.revision !== undefined &&
        e.body.revision !== state.revision) {
      // another tab changed the document first: the server never merges, so show what is there now
      say(`Another tab changed this document (now revision ${e.body.revision}), so this edit was not ` +
          "applied. The current version is shown: make the edit again if you still want it.", "error");
      await loadModel();
    } else if (e instanceof ApiError && e.status === 409) {
      // refused for the document's state (a stale revision seen late, nothing to undo): say why, and show
      // the document as it is now
      say(`Not applied: ${e.message}. The current version is shown.`, "error");
      await loadModel();
    } else {
      report(e, failure);
    }
    return false;
  }
}

const edit = (label, list, failure = "") => change((rev) => api.ops(rev, label, list), failure);
const undo = () => change((rev) => api.undo(rev));
const redo = () => change((rev) => api.redo(rev));

// -- the view --

function setView(view) {
  timing.viewChanged();
  state.view = {...state.view, yaw: view.yaw, pitch: view.pitch};
  grid.setView(state.view);
  $("view-out").textContent = `yaw ${state.view.yaw}°, pitch ${state.view.pitch}°`;
  showPose();
  refreshHandles();
  ctx.emit("view", state.view);
}

const grid = new ViewGrid($("viewgrid"), (view) => setView(view));
$("viewgrid").insertBefore(grid.svg, $("viewgrid").querySelector(".legend"));

$("step").addEventListener("change", () => {
  const [yawStep, pitchStep] = $("step").value.split("x").map(Number);
  grid.setStep(yawStep, pitchStep);
});

// -- buttons and keys --

$("undo").addEventListener("click", undo);
$("new-stroke").addEventListener("click", () => (state.drawing ? stopDrawing() : startDrawing()));
$("delete-stroke").addEventListener("click", deleteSelected);
$("draw-open").addEventListener("change", drawHandles);
$("stroke-name").addEventListener("change", renameSelected);
$("stroke-name").addEventListener("keydown", (e) => {
  if (e.key === "Enter") { e.preventDefault(); e.target.blur(); }
  else if (e.key === "Escape") {
    const s = strokes()[strokeIndex(state.selected)];
    e.target.value = s?.name ?? "";
    e.target.blur();
  }
});
$("redo").addEventListener("click", redo);

document.addEventListener("keydown", (e) => {
  const tag = e.target?.tagName;
  if ((tag === "INPUT" && e.target.type !== "checkbox") || tag === "SELECT" || tag === "TEXTAREA") return;
  const ctrl = e.ctrlKey || e.metaKey;
  const key = e.key.toLowerCase();
  if (state.tool?.key?.(e)) { e.preventDefault(); return; }
  if (state.drawing && !ctrl && e.key === "Enter") { e.preventDefault(); finishDrawing(); }
  else if (state.drawing && !ctrl && e.key === "Escape") { e.preventDefault(); stopDrawing(); say("Drawing cancelled."); }
  else if (state.drawing && !ctrl && (e.key === "Backspace" || e.key === "Delete")) {
    // while drawing: take back the last handle
    e.preventDefault();
    state.drawing.points.pop();
    state.drawing.sharp.pop();
    drawHandles();
  }
  else if (!ctrl && !e.altKey && key === "n") { e.preventDefault(); startDrawing(); }
  else if (!ctrl && (e.key === "Delete" || e.key === "Backspace")) {
    if (state.selected !== null) { e.preventDefault(); deleteSelected(); }
  } else if (ctrl && key === "z") { e.preventDefault(); (e.shiftKey ? redo : undo)(); }
  else if (ctrl && key === "y") { e.preventDefault(); redo(); }
  else if (ctrl && key === "s") {
    e.preventDefault();
    api.save().then(() => loadModel(), report);
  } else if (!ctrl && e.key === "Escape") select(null);
  else if (!ctrl && e.key.startsWith("Arrow")) {
    e.preventDefault();
    const [dx, dy] = {ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1]}[e.key];
    setView(grid.step(dx, dy));
  }
});

// -- the WebSocket: every tab is told of every new revision --

function connect() {
  const ws = new WebSocket(`ws://${location.host}/ws`);
  api.useSocket(ws);
  ws.addEventListener("message", (e) => {
    let event;
    try { event = JSON.parse(e.data); } catch { return; }
    if (event.type === "pose") api.socketAnswer(event);
    else if (event.type === "revision" && event.revision !== state.revision) loadModel();
    else if (event.type === "saved") {
      state.savedRevision = event.revision;
      if (!state.model) return;
      state.model.saved_revision = event.revision;
      state.model.dirty = event.revision !== state.model.revision;
      state.model.save_error = null;
      renderStatus();
    } else if (event.type === "save-failed" && state.model) {
      state.model.save_error = event.error;
      renderStatus();
    }
  });
  ws.addEventListener("close", () => {
    // a new server has a new port and token, so reconnecting here could not work
    say("The connection to the editor's server is lost (was it stopped?). Edits made since the last " +
        "“saved” are on disk if the server shut down normally; start `twofold edit` again and open its new URL.",
        "error");
  });
}

Object.assign(ctx, {state, edit, change, setView, select, say, report, reload: loadModel, grid,
                    newStroke, setTool, drawHandles, editable});

const pen = new PenTool();
const lasso = new LassoTool();
const panel = new StrokePanel();
$("pen").addEventListener("click", () => setTool(state.tool === pen ? null : pen));
$("lasso").addEventListener("click", () => setTool(state.tool === lasso ? null : lasso));
document.addEventListener("keydown", (e) => {
  // the tools' and the stroke panel's keys; typing in a field is left alone
  const tag = e.target?.tagName;
  if ((tag === "INPUT" && e.target.type !== "checkbox") || tag === "SELECT" || tag === "TEXTAREA") return;
  if (e.defaultPrevented || e.altKey) return;
  const ctrl = e.ctrlKey || e.metaKey;
  const key = e.key.toLowerCase();
  if (!ctrl && key === "p") { e.preventDefault(); setTool(state.tool === pen ? null : pen); }
  else if (!ctrl && key === "l") { e.preventDefault(); setTool(state.tool === lasso ? null : lasso); }
  else if (ctrl && key === "g") { e.preventDefault(); (e.shiftKey ? panel.ungroup() : panel.group()); }
});

// the panels: each registers its listeners with ctx when imported (after ctx is filled in)
// one after another, so that their panels always come in this order
for (const name of PANELS) await import(`./${name}.js`);

connect();
loadModel();
