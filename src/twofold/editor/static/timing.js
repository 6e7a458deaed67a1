// How fast the page shows what it is asked to, kept as User Timing entries that anyone can read with
// performance.getEntriesByName(NAME) (the speed test does; so can a person, in the browser's console):
//
// - "twofold:picture" (a mark): each new picture put on the canvas;
// - "twofold:view" (a measure): from a view change to the start of the frame that paints the first picture
//   showing it or a later view (while a pose is on its way the page asks for no other, so quick changes
//   share one picture);
// - "twofold:pose-fetch" and "twofold:pose-draw" (measures): of each picture, the request to the server
//   until its answer is read, then parsing the SVG and putting it on the canvas;
// - "twofold:handle" (a measure): from a pointer move while dragging a handle to the start of the next
//   frame after the handle layer was redrawn for it.

// entries kept at most, per name, so that a long session does not pile them up
const LIMIT = 5000;
const counts = {};
let pending = [];  // times of the view changes that no picture shows yet

function counted(name) {
  counts[name] = (counts[name] ?? 0) + 1;
  if (counts[name] > LIMIT) {
    performance.clearMarks(name);
    performance.clearMeasures(name);
    counts[name] = 1;
  }
}

export const timing = {
  /** The view changed (now). */
  viewChanged() {
    pending.push(performance.now());
  },

  /** A picture asked for at time ``asked`` (performance.now()), answered at ``received``, is on the canvas now. */
  pictureShown(asked, received) {
    const now = performance.now();
    counted("twofold:picture");
    performance.mark("twofold:picture");
    counted("twofold:pose-fetch");
    performance.measure("twofold:pose-fetch", {start: asked, end: received});
    counted("twofold:pose-draw");
    performance.measure("twofold:pose-draw", {start: received, end: now});
    const shown = pending.filter((t) => t <= asked);
    pending = pending.filter((t) => t > asked);
    requestAnimationFrame(() => {
      const painted = performance.now();
      for (const t of shown) {
        counted("twofold:view");
        performance.measure("twofold:view", {start: t, end: painted});
      }
    });
  },

  /** The handle layer was redrawn for the pointer event of time ``eventTime`` (event.timeStamp). */
  handleRedrawn(eventTime) {
    requestAnimationFrame(() => {
      counted("twofold:handle");
      performance.measure("twofold:handle", {start: eventTime, end: performance.now()});
    });
  },
};
