// The view angle control (Rivers et al. 2010, §4.1 and Fig. 3): a 2D map of the orientation space, yaw
// across and pitch down, discretized into a lattice of clickable points so that key views are easy to return
// to. The selected stroke's key views are marked on it: drawn keys in red, derived ones in blue (keys at
// other frames of the timeline faded). Regions of views (overlap constraints, visibility rules: §4.2, §4.3)
// are drawn on it too: `drawRegion` lets the user click a polygon's vertices, and the active region's
// vertices can be dragged (`onRegionEdit` is told the new polygon when a drag ends).

const SVG_NS = "http://www.w3.org/2000/svg";
// map geometry, in the control's own SVG units: one unit per degree, plus a margin for the labels
const MARGIN_LEFT = 38, MARGIN_TOP = 14, MARGIN_RIGHT = 16, MARGIN_BOTTOM = 22;
const WIDTH = 360 + MARGIN_LEFT + MARGIN_RIGHT, HEIGHT = 180 + MARGIN_TOP + MARGIN_BOTTOM;
// a press that moves less than this many screen pixels is a click on a lattice point, not a drag
const DRAG_THRESHOLD_PX = 3;
// a region's corner this close to a lattice point (screen pixels) goes on it
const SNAP_PX = 5;
let gridCount = 0;

function el(name, attrs = {}, parent = null) {
  const node = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (parent) parent.appendChild(node);
  return node;
}

const x = (yaw) => MARGIN_LEFT + yaw + 180;
// pitch −90 is the top view (docs/format.md), so it goes at the top of the map
const y = (pitch) => MARGIN_TOP + pitch + 90;

/** Yaw brought into −180..180 (yaw is periodic). */
export function wrapYaw(yaw) {
  const w = ((yaw + 180) % 360 + 360) % 360 - 180;
  return w === -180 && yaw > 0 ? 180 : w;
}

export class ViewGrid {
  /**
   * @param {Element} container where the control goes
   * @param {(view: {yaw: number, pitch: number}, how: string) => void} onView called with each view the
   *   user picks: how is "click" (a lattice point) or "drag" (continuous browsing)
   */
  constructor(container, onView) {
    this.onView = onView;
    this.yawStep = 9;
    this.pitchStep = 18;
    this.keys = [];
    this.time = 0;
    this.view = {yaw: 0, pitch: 0};
    this.regions = [];          // [{id, kind, points: [[yaw, pitch], ...], label, active}]
    this.regionDrag = null;     // a vertex drag: {region, index, points}
    this.polygon = null;        // a region being drawn: {points, resolve}
    this.onRegionEdit = null;   // (id, points) => void, when a vertex drag ends
    this.svg = el("svg", {viewBox: `0 0 ${WIDTH} ${HEIGHT}`, class: "viewgrid", role: "group",
                          "aria-label": "view angle control: yaw across, pitch down"});
    container.appendChild(this.svg);
    this.lattice = el("g", {class: "lattice"}, this.svg);
    // regions crossing the seam (yaw past ±180) are drawn again a turn away, clipped to the map
    const clip = `viewgrid-clip-${++gridCount}`;
    el("rect", {x: x(-180), y: y(-90), width: 360, height: 180}, el("clipPath", {id: clip}, el("defs", {}, this.svg)));
    this.regionLayer = el("g", {class: "regions", "clip-path": `url(#${clip})`}, this.svg);
    this.keyLayer = el("g", {class: "keys"}, this.svg);
    this.handleLayer = el("g", {class: "region-handles"}, this.svg);
    this.cursor = el("g", {class: "cursor"}, this.svg);
    el("circle", {r: 6}, this.cursor);
    this.drawFrame();
    this.drawLattice();
    this.placeCursor();
    this.listen();
  }

  drawFrame() {
    const frame = el("g", {class: "frame"});
    this.svg.insertBefore(frame, this.lattice);
    el("rect", {x: x(-180), y: y(-90), width: 360, height: 180}, frame);
    for (const yaw of [-90, 0, 90]) el("line", {x1: x(yaw), x2: x(yaw), y1: y(-90), y2: y(90)}, frame);
    el("line", {x1: x(-180), x2: x(180), y1: y(0), y2: y(0)}, frame);
    const text = (s, tx, ty, anchor) => { el("text", {x: tx, y: ty, "text-anchor": anchor}, frame).textContent = s; };
    for (const yaw of [-180, -90, 0, 90, 180]) text(`${yaw}°`, x(yaw), y(90) + 14, "middle");
    for (const pitch of [-90, 0, 90]) text(`${pitch}°`, x(-180) - 7, y(pitch) + 4, "end");
    // the views users find their way by (§4.1): front, side, back, top
    text("front", x(0) + 3, y(0) - 4, "start");
    text("side", x(90) + 3, y(0) - 4, "start");
    text("back", x(180) - 3, y(0) - 4, "end");
    text("top", x(0) + 3, y(-90) + 10, "start");
    text("bottom", x(0) + 3, y(90) - 4, "start");
  }

  /** Lattice steps in degrees (the original used 9° of yaw by 18° of pitch). */
  setStep(yawStep, pitchStep) {
    this.yawStep = yawStep;
    this.pitchStep = pitchStep;
    this.drawLattice();
  }

  latticeYaws() {
    const out = [];
    for (let yaw = -180; yaw <= 180 + 1e-9; yaw += this.yawStep) out.push(Math.round(yaw * 1000) / 1000);
    return out;
  }

  latticePitches() {
    const out = [];
    for (let p = -90; p <= 90 + 1e-9; p += this.pitchStep) out.push(Math.round(p * 1000) / 1000);
    return out;
  }

  drawLattice() {
    this.lattice.replaceChildren();
    for (const pitch of this.latticePitches()) {
      for (const yaw of this.latticeYaws()) {
        el("circle", {cx: x(yaw), cy: y(pitch), r: 2.2, "data-yaw": yaw, "data-pitch": pitch}, this.lattice);
      }
    }
  }

  /** The selected stroke's key views ([{yaw, pitch, source, time}]), or [] for none. */
  setKeys(keys) {
    this.keys = keys;
    this.keyLayer.replaceChildren();
    for (const key of keys) {
      const yaw = wrapYaw(key.yaw);
      // −180 and 180 are one view: show a key there at both ends of the map
      const yaws = Math.abs(yaw) === 180 ? [-180, 180] : [yaw];
      const t = key.time ?? 0;
      const cls = (key.source === "drawn" ? "drawn" : "derived") + (t !== this.time ? " other-time" : "");
      for (const ky of yaws) {
        const mark = el("circle", {cx: x(ky), cy: y(key.pitch), r: 4.5, class: cls, "data-time": t}, this.keyLayer);
        el("title", {}, mark).textContent = `${key.source} key at yaw ${key.yaw}°, pitch ${key.pitch}°, frame ${t}`;
      }
    }
  }

  /** The timeline's current time: keys drawn at other times are shown faded. */
  setTime(time) {
    this.time = time;
    this.setKeys(this.keys);
  }

  // -- regions of views --

  /** The regions to show: [{id, kind: "overlap" | "visible" | "invisible", points, label, active}]. */
  setRegions(regions) {
    this.regions = regions;
    this.drawRegions();
  }

  drawRegions() {
    this.regionLayer.replaceChildren();
    this.handleLayer.replaceChildren();
    const polyPoints = (pts, shift) => pts.map(([yw, p]) => `${x(yw + shift)},${y(p)}`).join(" ");
    for (const r of this.regions) {
      const pts = this.regionDrag?.region === r.id ? this.regionDrag.points : r.points;
      const yaws = pts.map(([yw]) => yw);
      // copies a turn away, where the polygon runs past the seam
      const shifts = [0];
      if (Math.max(...yaws) > 180) shifts.push(-360);
      if (Math.min(...yaws) < -180) shifts.push(360);
      for (const shift of shifts) {
        const poly = el("polygon", {points: polyPoints(pts, shift), class: `region ${r.kind}${r.active ? " active" : ""}`,
                                    "data-region": r.id}, this.regionLayer);
        if (r.label) el("title", {}, poly).textContent = r.label;
      }
      if (!r.active) continue;
      for (const [i, [yw, p]] of pts.entries()) {
        const handle = el("circle", {cx: x(wrapYaw(yw)), cy: y(p), r: 3.6, class: "region-handle",
                                     "data-region": r.id, "data-index": i}, this.handleLayer);
        handle.addEventListener("pointerdown", (e) => this.startVertexDrag(e, r, i));
      }
    }
    if (this.polygon) {
      const pts = [...this.polygon.points, ...(this.polygon.hover ? [this.polygon.hover] : [])];
      el("polyline", {points: polyPoints(pts, 0), class: "region drawing"}, this.handleLayer);
      for (const [yw, p] of this.polygon.points) el("circle", {cx: x(yw), cy: y(p), r: 2.8, class: "region-vertex"}, this.handleLayer);
    }
  }

  startVertexDrag(e, region, index) {
    if (e.button !== 0 || this.polygon) return;
    // the vertex, not the view under it
    e.stopPropagation();
    e.preventDefault();
    // captured by the map, which stays: the handle itself is drawn anew at each move
    this.svg.setPointerCapture(e.pointerId);
    this.regionDrag = {region: region.id, index, points: region.points.map((p) => [...p]), moved: false,
                       shift: region.points[index][0] - wrapYaw(region.points[index][0])};
    const move = (ev) => {
      const [yw, p] = this.cornerAt(ev);
      this.regionDrag.points[index] = [yw + this.regionDrag.shift, p];
      this.regionDrag.moved = true;
      this.drawRegions();
    };
    const end = () => {
      this.svg.removeEventListener("pointermove", move);
      this.svg.removeEventListener("pointerup", end);
      this.svg.removeEventListener("pointercancel", end);
      const drag = this.regionDrag;
      this.regionDrag = null;
      if (drag?.moved && this.onRegionEdit) this.onRegionEdit(drag.region, drag.points);
      else this.drawRegions();
    };
    this.svg.addEventListener("pointermove", move);
    this.svg.addEventListener("pointerup", end);
    this.svg.addEventListener("pointercancel", end);
  }

  /**
   * Let the user draw a polygon on the map: each click adds a vertex; a double-click or Enter closes it
   * (three vertices at least), Backspace takes back the last vertex, Esc cancels. While drawing, clicks
   * do not change the view. Resolves to the vertices [[yaw, pitch], ...], or null when cancelled.
   */
  drawRegion() {
    this.cancelRegion();
    this.svg.classList.add("drawing-region");
    // keys go to the polygon while it is drawn: captured before the page's own shortcuts (Backspace
    // there deletes the selected stroke)
    const keys = (e) => {
      const act = {Enter: () => this.finishRegion(), Escape: () => this.cancelRegion(),
                   Backspace: () => this.undoVertex(), Delete: () => this.undoVertex()}[e.key];
      if (!act || e.ctrlKey || e.metaKey) return;
      e.preventDefault();
      e.stopImmediatePropagation();
      act();
    };
    window.addEventListener("keydown", keys, true);
    return new Promise((resolve) => {
      this.polygon = {points: [], hover: null, keys, resolve};
      this.drawRegions();
    });
  }

  get drawingRegion() { return this.polygon !== null; }

  finishRegion() {
    const poly = this.polygon;
    if (!poly || poly.points.length < 3) return false;
    this.endRegion(poly.points);
    return true;
  }

  cancelRegion() {
    if (this.polygon) this.endRegion(null);
  }

  undoVertex() {
    if (this.polygon) { this.polygon.points.pop(); this.drawRegions(); }
  }

  endRegion(result) {
    const poly = this.polygon;
    this.polygon = null;
    window.removeEventListener("keydown", poly.keys, true);
    this.svg.classList.remove("drawing-region");
    this.drawRegions();
    poly.resolve(result);
  }

  setView(view) {
    this.view = {yaw: view.yaw, pitch: view.pitch};
    this.placeCursor();
  }

  placeCursor() {
    this.cursor.setAttribute("transform", `translate(${x(wrapYaw(this.view.yaw))} ${y(this.view.pitch)})`);
  }

  /** The view under a pointer event, unsnapped (clamped to the map). */
  viewAt(event) {
    const pt = new DOMPoint(event.clientX, event.clientY).matrixTransform(this.svg.getScreenCTM().inverse());
    const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
    // half-degree steps: finer than any eye can tell on the canvas, and the numbers stay readable
    const round = (v) => Math.round(v * 2) / 2;
    return {yaw: round(clamp(pt.x - MARGIN_LEFT - 180, -180, 180)), pitch: round(clamp(pt.y - MARGIN_TOP - 90, -90, 90))};
  }

  /** A region's corner under a pointer event: the lattice point when the pointer is on one, else whole degrees. */
  cornerAt(event) {
    const v = this.viewAt(event);
    const s = this.snap(v);
    const pxPerDegree = this.svg.getScreenCTM()?.a ?? 1;
    if (Math.hypot(s.yaw - v.yaw, s.pitch - v.pitch) * pxPerDegree <= SNAP_PX) return [s.yaw, s.pitch];
    return [Math.round(v.yaw), Math.round(v.pitch)];
  }

  /** The lattice point nearest a view. */
  snap(view) {
    const near = (v, list) => list.reduce((a, b) => (Math.abs(b - v) < Math.abs(a - v) ? b : a));
    return {yaw: near(view.yaw, this.latticeYaws()), pitch: near(view.pitch, this.latticePitches())};
  }

  /** The lattice neighbour of the current view, dx columns and dy rows away (the arrow keys). */
  step(dx, dy) {
    const here = this.snap(this.view);
    let yaw = here.yaw + dx * this.yawStep;
    if (yaw > 180) yaw -= 360;
    if (yaw < -180) yaw += 360;
    const pitch = Math.min(90, Math.max(-90, here.pitch + dy * this.pitchStep));
    return this.snap({yaw, pitch});
  }

  listen() {
    let press = null;
    this.svg.addEventListener("click", (e) => {
      // the second click of a double-click closes the polygon (on dblclick) instead of adding a vertex
      if (!this.polygon || e.button !== 0 || e.detail >= 2) return;
      this.polygon.points.push(this.cornerAt(e));
      this.drawRegions();
    });
    this.svg.addEventListener("dblclick", (e) => { if (this.polygon) { e.preventDefault(); this.finishRegion(); } });
    this.svg.addEventListener("pointerleave", () => { if (this.polygon) { this.polygon.hover = null; this.drawRegions(); } });
    this.svg.addEventListener("pointerdown", (e) => {
      if (e.button !== 0 || this.polygon) return;
      this.svg.setPointerCapture(e.pointerId);
      press = {x: e.clientX, y: e.clientY, dragging: false};
      // a press picks the nearest lattice point at once; moving on from there browses continuously
      const view = this.snap(this.viewAt(e));
      this.setView(view);
      this.onView(view, "click");
    });
    this.svg.addEventListener("pointermove", (e) => {
      if (this.polygon) {
        this.polygon.hover = this.cornerAt(e);
        this.drawRegions();
        return;
      }
      if (!press) return;
      if (!press.dragging && Math.hypot(e.clientX - press.x, e.clientY - press.y) < DRAG_THRESHOLD_PX) return;
      press.dragging = true;
      const view = this.viewAt(e);
      this.setView(view);
      this.onView(view, "drag");
    });
    const end = () => { press = null; };
    this.svg.addEventListener("pointerup", end);
    this.svg.addEventListener("pointercancel", end);
  }
}
