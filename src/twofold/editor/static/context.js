// What the page's modules share: app.js fills in the state and the actions, and tells every module that
// listens when the model, the view or the selection changes. A panel (regions, timeline, ...) imports this
// module, registers listeners with `on`, and changes the document only through `ctx.edit` (operations
// against the tab's revision, so undo, redo and the conflict check work for it as for everything else).

const listeners = {model: [], view: [], select: [], pose: []};

export const ctx = {
  state: null,          // app.js's state: model, revision, view {yaw, pitch, time}, selected, ...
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

  /** Listen for "model" (a new revision was loaded), "view", "select" or "pose" (the canvas was redrawn). */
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
