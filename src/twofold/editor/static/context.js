// What the page's modules share: app.js fills in the state and the actions, and tells every module that
// listens when the model, the view or the selection changes. A panel (regions, timeline, ...) imports this
// module, registers listeners with `on`, and changes the document only through `ctx.edit` (operations
// against the tab's revision, so undo, redo and the conflict check work for it as for everything else).

const listeners = {model: [], view: [], select: [], chosen: [], pose: []};

export const ctx = {
  state: null,          // app.js's state: model, revision, view {yaw, pitch, time}, selected, chosen, tool, ...
  edit: null,           // (label, ops, failure?) => Promise<bool>: JSON-Patch ops (and deform) as one edit
  change: null,         // (request(revision) => Promise) => Promise<bool>: any revisioned request
  setView: null,        // ({yaw, pitch, time?}) => void
  select: null,         // (strokeId | null) => void
  say: null,            // (text, kind = "info" | "error") => void
  report: null,         // (error, prefix?) => void: an ApiError or any error, shown to the user
  reload: null,         // () => void: fetch the model again
  grid: null,           // the ViewGrid
  strokes: () => ctx.state?.model?.document?.strokes ?? [],
  document: () => ctx.state?.model?.document ?? null,

  newStroke: null,      // (curve, closed, points in canvas pixels, sharp?) => Promise<bool>: add a stroke drawn here
  setTool: null,        // (tool | null) => void: the canvas tool that takes the pointer (see pen.js, lasso.js)
  drawHandles: null,    // () => void: redraw the handle layer (a tool's drawing too)
  editable: null,       // () => bool: a valid document is loaded

  /** Add a line to the page's list of keyboard shortcuts. */
  shortcut(keys, what) {
    const list = document.querySelector(".shortcuts");
    if (!list) return;
    const dt = document.createElement("dt"), dd = document.createElement("dd");
    dt.textContent = keys;
    dd.textContent = what;
    list.append(dt, dd);
  },

  /** Show the model at ``time`` (a frame of the timeline) in the current view; the view's time is kept. */
  setTime(time) {
    ctx.state.view.time = time;
    ctx.setView(ctx.state.view);
  },

  /**
   * Listen for "model" (a new revision was loaded), "view", "select" (the stroke whose handles are shown),
   * "chosen" (every selected stroke's id: Shift/Ctrl+click selects several) or "pose" (the canvas was redrawn).
   */
  on(event, fn) {
    if (!(event in listeners)) throw new Error(`no event ${event}`);
    listeners[event].push(fn);
  },

  emit(event, ...args) {
    for (const fn of listeners[event]) {
      try { fn(...args); } catch (e) { console.error(e); ctx.report?.(e); }
    }
  },
};
