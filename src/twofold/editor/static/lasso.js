// The control-point group tool of Di Fiore et al. 2001, §3.2.5: draw a lasso (a free-hand polygon) around
// control points of the selected strokes in the current view, place a pivot, then move, rotate and scale
// the lassoed points together. Control points move, not pixels, so curves that meet stay joined. While the
// pointer is down the page moves the handles it was given (/api/control_points); on release one `deform`
// operation (twofold.edit.deform) gives every touched stroke a key drawing at this view.
//
// Pointer: drag on empty canvas to lasso (Shift adds to the points lassoed before); drag inside the lasso or
// on a lassoed point to move; drag the round handle above the box to rotate about the pivot, a corner of the
// box to scale about it (Shift: the same in x and y, or 15° steps); drag the pivot, or Alt+click, to place it.

import {ctx} from "./context.js";
import {el} from "./svg.js";
import * as api from "./api.js";

const $ = (id) => document.getElementById(id);
// a lasso shorter than this many points is a click: it clears the selection
const MIN_LASSO = 3;
// how far above the box the rotate handle is, and how near a point counts as on it (canvas pixels)
const ROTATE_ARM = 22;
const NEAR = 6;

/** Whether point p is inside polygon poly (even–odd rule). */
export function insidePolygon(p, poly) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if ((yi > p[1]) !== (yj > p[1]) && p[0] < ((xj - xi) * (p[1] - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

const IDENTITY = {translate: [0, 0], rotate: 0, scale: [1, 1]};
const round = (v) => Math.round(v * 1000) / 1000;

export class LassoTool {
  constructor() {
    this.name = "lasso";
    this.active = false;
    this.sets = new Map();  // stroke id -> {points: canvas pixels, closed, picked: Set of indices}
    this.skipped = [];      // strokes selected that cannot be lassoed here (mirror partners), by name
    this.path = null;       // the lasso polygon, canvas pixels
    this.drawing = false;
    this.pivot = null;      // canvas pixels
    this.pivotPlaced = false;
    this.xf = IDENTITY;     // the transform being dragged
    this.drag = null;
    this.offset = [0, 0];
    this.generation = 0;
    ctx.on("chosen", () => { if (this.active) this.fetch(false); });
    ctx.on("view", () => { if (this.active) { this.path = null; this.fetch(true); } });
    ctx.on("model", () => { if (this.active && !this.drag) this.fetch(true); });
  }

  start() {
    this.active = true;
    this.sets = new Map();
    this.path = null;
    this.pivot = null;
    this.pivotPlaced = false;
    this.xf = IDENTITY;
    this.fetch(false);
  }

  stop() {
    this.active = false;
    this.sets = new Map();
    this.path = null;
    this.drag = null;
  }

  /** Fetch the selected strokes' handles at the current view; ``keep``: keep the points lassoed. */
  async fetch(keep) {
    const gen = ++this.generation;
    const view = {...ctx.state.view};
    const ids = [...ctx.state.chosen];
    let answers;
    try {
      answers = await Promise.all(ids.map((id) => api.controlPoints(id, view)));
    } catch (e) {
      ctx.report(e, "The lasso could not get the strokes' points: ");
      return;
    }
    if (gen !== this.generation || !this.active) return;
    const old = this.sets;
    this.sets = new Map();
    this.skipped = [];
    for (const res of answers) {
      if (res.mirror_of) { this.skipped.push(res.stroke); continue; }
      const [ox, oy] = res.canvas_offset;
      this.offset = res.canvas_offset;
      const picked = keep || old.has(res.stroke) ? new Set(old.get(res.stroke)?.picked ?? []) : new Set();
      this.sets.set(res.stroke, {points: res.points.map(([x, y]) => [x + ox, y + oy]), closed: res.closed,
                                 picked: new Set([...picked].filter((i) => i < res.points.length))});
    }
    this.view = view;
    if (!this.pivotPlaced || !this.count()) this.pivot = this.centre();
    ctx.drawHandles();
  }

  count() {
    let n = 0;
    for (const s of this.sets.values()) n += s.picked.size;
    return n;
  }

  pickedPoints(transform = true) {
    const out = [];
    for (const s of this.sets.values()) {
      for (const i of s.picked) out.push(transform ? this.apply(s.points[i]) : s.points[i]);
    }
    return out;
  }

  centre() {
    const pts = this.pickedPoints(false);
    if (!pts.length) return null;
    return [pts.reduce((a, p) => a + p[0], 0) / pts.length, pts.reduce((a, p) => a + p[1], 0) / pts.length];
  }

  /** The dragged transform of point p: pivot + R·S·(p − pivot) + translate (twofold.edit.PointGroup). */
  apply(p, xf = this.xf) {
    if (xf === IDENTITY || !this.pivot) return p;
    const [px, py] = this.pivot;
    const a = (xf.rotate * Math.PI) / 180;
    const [c, s] = [Math.cos(a), Math.sin(a)];
    const x = (p[0] - px) * xf.scale[0], y = (p[1] - py) * xf.scale[1];
    return [px + c * x - s * y + xf.translate[0], py + s * x + c * y + xf.translate[1]];
  }

  box() {
    const pts = this.pickedPoints();
    if (!pts.length) return null;
    const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
    return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
  }

  pointerdown(e, q) {
    if (e.button !== 0) return;
    e.preventDefault();
    $("handles").setPointerCapture(e.pointerId);
    const p = [q.x, q.y];
    const role = e.target?.dataset?.role;
    if (e.altKey) {
      this.pivot = p;
      this.pivotPlaced = true;
      ctx.drawHandles();
      return;
    }
    if (role === "pivot") { this.drag = {kind: "pivot", start: p}; return; }
    if (this.count() && (role === "rotate" || role === "scale")) {
      this.drag = {kind: role, start: p};
      return;
    }
    if (this.count() && this.onSelection(p)) { this.drag = {kind: "move", start: p}; return; }
    this.drawing = true;
    this.adding = e.shiftKey;
    this.path = [p];
    ctx.drawHandles();
  }

  onSelection(p) {
    if (this.path && this.path.length >= MIN_LASSO && insidePolygon(p, this.path)) return true;
    return this.pickedPoints().some((q) => Math.hypot(q[0] - p[0], q[1] - p[1]) <= NEAR);
  }

  pointermove(e, q) {
    const p = [q.x, q.y];
    if (this.drawing) {
      const last = this.path.at(-1);
      if (Math.hypot(p[0] - last[0], p[1] - last[1]) >= 1.5) this.path.push(p);
      ctx.drawHandles();
      return;
    }
    const d = this.drag;
    if (!d) return;
    const [px, py] = this.pivot ?? d.start;
    if (d.kind === "pivot") {
      this.pivot = p;
      this.pivotPlaced = true;
    } else if (d.kind === "move") {
      this.xf = {...IDENTITY, translate: [p[0] - d.start[0], p[1] - d.start[1]]};
    } else if (d.kind === "rotate") {
      let deg = ((Math.atan2(p[1] - py, p[0] - px) - Math.atan2(d.start[1] - py, d.start[0] - px)) * 180) / Math.PI;
      deg = ((deg + 540) % 360) - 180;
      if (e.shiftKey) deg = Math.round(deg / 15) * 15;
      this.xf = {...IDENTITY, rotate: deg};
    } else if (d.kind === "scale") {
      const v0 = [d.start[0] - px, d.start[1] - py], v = [p[0] - px, p[1] - py];
      let scale;
      if (e.shiftKey) {
        const s = Math.hypot(...v) / Math.max(1e-6, Math.hypot(...v0));
        scale = [s, s];
      } else {
        scale = [Math.abs(v0[0]) > 2 ? v[0] / v0[0] : 1, Math.abs(v0[1]) > 2 ? v[1] / v0[1] : 1];
      }
      this.xf = {...IDENTITY, scale};
    }
    ctx.drawHandles();
  }

  pointercancel() {
    this.drawing = false;
    this.drag = null;
    this.xf = IDENTITY;
    ctx.drawHandles();
  }

  async pointerup() {
    if (this.drawing) {
      this.drawing = false;
      this.lassoed();
      return;
    }
    const d = this.drag;
    this.drag = null;
    if (!d || d.kind === "pivot") return;
    const xf = this.xf;
    const moved = Math.hypot(...xf.translate) >= 0.5 || Math.abs(xf.rotate) >= 0.05 ||
      Math.abs(xf.scale[0] - 1) >= 1e-3 || Math.abs(xf.scale[1] - 1) >= 1e-3;
    if (!moved) { this.xf = IDENTITY; ctx.drawHandles(); return; }
    await this.commit(d.kind, xf);
  }

  lassoed() {
    const poly = this.path;
    if (poly.length < MIN_LASSO) {
      this.path = null;
      if (!this.adding) for (const s of this.sets.values()) s.picked.clear();
      ctx.drawHandles();
      return;
    }
    for (const s of this.sets.values()) {
      if (!this.adding) s.picked.clear();
      s.points.forEach((p, i) => { if (insidePolygon(p, poly)) s.picked.add(i); });
    }
    if (!this.pivotPlaced) this.pivot = this.centre();
    if (!this.count()) ctx.say("The lasso holds no control point of the selected strokes.", "error");
    else ctx.say("");
    ctx.drawHandles();
  }

  async commit(kind, xf) {
    const view = this.view ?? ctx.state.view;
    const points = {};
    for (const [id, s] of this.sets) if (s.picked.size) points[id] = [...s.picked].sort((a, b) => a - b);
    const [ox, oy] = this.offset;
    const op = {op: "deform", yaw: view.yaw, pitch: view.pitch, time: view.time ?? 0, points,
                pivot: [round(this.pivot[0] - ox), round(this.pivot[1] - oy)],
                translate: xf.translate.map(round), rotate_deg: round(xf.rotate), scale: xf.scale.map(round)};
    const n = this.count();
    const label = `${kind === "move" ? "move" : kind === "rotate" ? "rotate" : "scale"} ${n} point${n === 1 ? "" : "s"}`;
    // shown where they were dropped until the server's answer comes (then fetched again)
    for (const s of this.sets.values()) for (const i of s.picked) s.points[i] = this.apply(s.points[i], xf);
    if (this.path) this.path = this.path.map((p) => this.apply(p, xf));
    this.pivot = [this.pivot[0] + xf.translate[0], this.pivot[1] + xf.translate[1]];
    this.xf = IDENTITY;
    ctx.drawHandles();
    const ok = await ctx.edit(label, [op], "The points were not moved: ");
    if (!ok) this.fetch(true);
  }

  key(e) {
    if (e.ctrlKey || e.metaKey) return false;
    if (e.key === "Escape") {
      if (this.count()) {
        for (const s of this.sets.values()) s.picked.clear();
        this.path = null;
        this.pivotPlaced = false;
        ctx.drawHandles();
      } else {
        ctx.setTool(null);
      }
      return true;
    }
    return false;
  }

  describe() {
    const n = this.count();
    const strokes = this.sets.size;
    let text = "Lasso: ";
    if (!ctx.state.chosen.length) text += "select the strokes whose points to lasso (Shift/Ctrl+click adds one). ";
    else if (!n) text += `draw around control points of the ${strokes} selected stroke${strokes === 1 ? "" : "s"}. `;
    else text += `${n} point${n === 1 ? "" : "s"} lassoed: drag inside to move, the round handle to rotate, ` +
      "a corner to scale (Shift: evenly), the pivot or Alt+click to place it. Esc lets go. ";
    if (this.skipped.length) text += `(${this.skipped.join(", ")}: a mirror partner, edited through its source.)`;
    return text;
  }

  draw(layer) {
    for (const s of this.sets.values()) {
      const pts = s.points.map((p, i) => (s.picked.has(i) ? this.apply(p) : p));
      el(s.closed ? "polygon" : "polyline", {points: pts.map((p) => p.join(",")).join(" "), class: "polygon"}, layer);
      for (const [i, [x, y]] of pts.entries()) {
        el("circle", {cx: x, cy: y, r: s.picked.has(i) ? 4 : 3, class: s.picked.has(i) ? "lasso-point picked" : "lasso-point"}, layer);
      }
    }
    if (this.path && this.path.length > 1) {
      const path = this.drag ? this.path.map((p) => this.apply(p)) : this.path;
      el("polygon", {points: path.map((p) => p.join(",")).join(" "), class: "lasso-path"}, layer);
    }
    if (this.drawing || !this.count()) return;
    const [x0, y0, x1, y1] = this.box();
    el("rect", {x: x0 - 4, y: y0 - 4, width: x1 - x0 + 8, height: y1 - y0 + 8, class: "lasso-box"}, layer);
    const cx = (x0 + x1) / 2;
    el("line", {x1: cx, y1: y0 - 4, x2: cx, y2: y0 - ROTATE_ARM, class: "lasso-arm"}, layer);
    el("circle", {cx, cy: y0 - ROTATE_ARM, r: 5, class: "lasso-rotate", "data-role": "rotate"}, layer);
    for (const [x, y] of [[x0 - 4, y0 - 4], [x1 + 4, y0 - 4], [x0 - 4, y1 + 4], [x1 + 4, y1 + 4]]) {
      el("rect", {x: x - 4, y: y - 4, width: 8, height: 8, class: "lasso-scale", "data-role": "scale"}, layer);
    }
    if (this.pivot) {
      const [px, py] = this.drag?.kind === "move" ? [this.pivot[0] + this.xf.translate[0], this.pivot[1] + this.xf.translate[1]] : this.pivot;
      const g = el("g", {class: "lasso-pivot", "data-role": "pivot"}, layer);
      el("circle", {cx: px, cy: py, r: 6, "data-role": "pivot"}, g);
      el("line", {x1: px - 9, y1: py, x2: px + 9, y2: py, "data-role": "pivot"}, g);
      el("line", {x1: px, y1: py - 9, x2: px, y2: py + 9, "data-role": "pivot"}, g);
    }
  }
}
