// The Bézier pen: draws a `curve: "bezier"` stroke as common vector programs do. A click places a corner
// point; a press and drag places a smooth point and pulls its handles out (the one dragged, and its
// opposite); clicking the first point again closes the outline; Enter or a double-click finishes (closed
// unless "open" is ticked), Backspace takes back the last point, Esc cancels. The points become the SVG
// cubic layout of docs/format.md: P0, then (C1, C2, P) per segment.

import {ctx} from "./context.js";
import {el} from "./svg.js";

const $ = (id) => document.getElementById(id);
// a press that moves less than this (canvas pixels) places a corner; one within this of the first point closes
const NEAR = 4;
// a second press this soon, and this near, is the end of a double-click: it finishes, adding nothing
const DOUBLE_MS = 450;

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);

/** Anchors {p, in, out} to the format's Bézier control points (open: 3k + 1, closed: 3k). */
export function bezierPoints(anchors, closed) {
  const out = [];
  anchors.forEach((a, i) => {
    if (i > 0) out.push(a.in);
    out.push(a.p, a.out);
  });
  if (closed) out.push(anchors[0].in);
  else out.pop();
  return out;
}

export class PenTool {
  constructor() {
    this.name = "pen";
    this.anchors = [];
    this.pressed = null;   // the anchor being placed while the button is down: {index, at}
    this.lastPress = null; // {time, p} of the last press, to tell a double-click
  }

  start() {
    if (!ctx.editable()) { ctx.say("The file failed to load: fix it first (see the problems above).", "error"); return; }
    this.anchors = [];
    this.pressed = null;
    ctx.say("");
  }

  stop() {
    this.anchors = [];
    this.pressed = null;
  }

  open() { return $("draw-open").checked; }

  pointerdown(e, q) {
    if (e.button !== 0) return;
    e.preventDefault();
    $("handles").setPointerCapture(e.pointerId);
    const p = [q.x, q.y];
    const now = performance.now();
    const last = this.lastPress;
    this.lastPress = {time: now, p};
    if (last && now - last.time < DOUBLE_MS && dist(p, last.p) < NEAR && this.anchors.length) {
      this.finish(!this.open());
      return;
    }
    if (this.anchors.length >= 2 && dist(p, this.anchors[0].p) < NEAR) {
      this.finish(true);
      return;
    }
    this.anchors.push({p, in: [...p], out: [...p]});
    this.pressed = {index: this.anchors.length - 1};
    ctx.drawHandles();
  }

  pointermove(e, q) {
    if (!this.pressed) return;
    const a = this.anchors[this.pressed.index];
    const d = [q.x - a.p[0], q.y - a.p[1]];
    if (Math.hypot(...d) < NEAR) { a.out = [...a.p]; a.in = [...a.p]; }
    else {
      // the handle dragged out is the outgoing one; the incoming one mirrors it, so the point is smooth
      a.out = [a.p[0] + d[0], a.p[1] + d[1]];
      a.in = [a.p[0] - d[0], a.p[1] - d[1]];
    }
    ctx.drawHandles();
  }

  pointerup() {
    this.pressed = null;
  }

  pointercancel() {
    this.pressed = null;
  }

  dblclick(e) {
    e.preventDefault();  // the presses of a double-click have finished the stroke already
  }

  key(e) {
    const ctrl = e.ctrlKey || e.metaKey;
    if (ctrl) return false;
    if (e.key === "Enter") { this.finish(!this.open()); return true; }
    if (e.key === "Escape") { ctx.setTool(null); ctx.say("Drawing cancelled."); return true; }
    if (e.key === "Backspace" || e.key === "Delete") { this.anchors.pop(); ctx.drawHandles(); return true; }
    return false;
  }

  async finish(closed) {
    const anchors = this.anchors;
    if (anchors.length < 2) {
      ctx.say(`A Bézier stroke needs at least 2 points (it has ${anchors.length}): click more, or press Esc.`, "error");
      return;
    }
    this.pressed = null;
    const points = bezierPoints(anchors, closed);
    ctx.setTool(null);
    await ctx.newStroke("bezier", closed, points);
  }

  describe() {
    const n = this.anchors.length;
    return `Bézier pen: ${n} point${n === 1 ? "" : "s"}. Click for a corner, press and drag for a smooth point ` +
      "and its handles; click the first point to close; Enter or double-click finishes " +
      `(${this.open() ? "open" : "closed"}), Backspace takes back a point, Esc cancels.`;
  }

  draw(layer) {
    const a = this.anchors;
    if (!a.length) return;
    // the curve so far: the browser draws the cubic segments themselves, exactly as the SVG renderer will
    const pts = bezierPoints(a, false);
    let d = `M${pts[0].join(",")}`;
    for (let i = 1; i + 2 < pts.length; i += 3) {
      d += ` C${pts[i].join(",")} ${pts[i + 1].join(",")} ${pts[i + 2].join(",")}`;
    }
    el("path", {d, class: "pen-curve"}, layer);
    for (const [i, an] of a.entries()) {
      for (const h of [an.in, an.out]) {
        if (dist(h, an.p) < 0.01) continue;
        el("line", {x1: an.p[0], y1: an.p[1], x2: h[0], y2: h[1], class: "pen-arm"}, layer);
        el("circle", {cx: h[0], cy: h[1], r: 3, class: "pen-handle"}, layer);
      }
      const smooth = dist(an.out, an.p) >= 0.01;
      el(smooth ? "circle" : "rect", smooth ? {cx: an.p[0], cy: an.p[1], r: 4.5, class: "pen-point", "data-index": i}
                                            : {x: an.p[0] - 4, y: an.p[1] - 4, width: 8, height: 8,
                                               class: "pen-point corner", "data-index": i}, layer);
    }
  }
}
