// The server's API (docs/editor-api.md), as small async functions. The token travels in an HttpOnly cookie
// the server set on the first page load, so nothing here handles it.

/** An error answer from the server: its HTTP status and its JSON body ({error, problems, revision, ...}). */
export class ApiError extends Error {
  constructor(status, body) {
    super(body?.error ?? `the server answered ${status}`);
    this.status = status;
    this.body = body ?? {};
  }
}

async function call(method, path, body) {
  const init = {method};
  if (body !== undefined) {
    init.headers = {"Content-Type": "application/json"};
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    // no answer at all: the server has stopped (a new one has a new port and token)
    throw new ApiError(0, {error: "the editor's server does not answer (was it stopped?)"});
  }
  let data = null;
  try { data = await res.json(); } catch { /* every answer is JSON; a proxy error page would not be */ }
  if (!res.ok) throw new ApiError(res.status, data);
  return data;
}

/** GET /api/model. A file that failed to load answers 422 with the same fields: that is returned, not thrown. */
export async function getModel() {
  try {
    return await call("GET", "/api/model");
  } catch (e) {
    if (e instanceof ApiError && e.status === 422 && e.body.state === "invalid") return e.body;
    throw e;
  }
}

// Poses go over the page's WebSocket when it is open (a drag across the view grid asks for dozens a
// second, and a message costs less than a request), else as POST /api/pose; the answer is the same.
let socket = null;
let nextId = 0;
const POSE_TIMEOUT_MS = 10000;
const waiting = new Map();  // id -> {resolve, reject}

/** Use ``ws`` (open, or opening) for poses; its "pose" answers must be passed to `socketAnswer`. */
export function useSocket(ws) {
  socket = ws;
  ws.addEventListener("close", () => {
    if (socket === ws) socket = null;
    for (const {reject} of waiting.values()) {
      reject(new ApiError(0, {error: "the editor's server does not answer (was it stopped?)"}));
    }
    waiting.clear();
  });
}

/** A "pose" message from the WebSocket: the answer to one of this page's poses. */
export function socketAnswer(message) {
  const w = waiting.get(message.id);
  if (!w) return;
  waiting.delete(message.id);
  if (message.status === 200) w.resolve(message.body);
  else w.reject(new ApiError(message.status, message.body));
}

export function pose(view) {
  if (socket?.readyState !== WebSocket.OPEN) return call("POST", "/api/pose", view);
  const id = ++nextId;
  return new Promise((resolve, reject) => {
    // an answer that never comes (a server too busy to keep its messages) must not hold the page up
    const timer = setTimeout(() => {
      if (waiting.delete(id)) reject(new ApiError(0, {error: "the editor's server did not answer a pose in time"}));
    }, POSE_TIMEOUT_MS);
    const done = (fn) => (value) => { clearTimeout(timer); fn(value); };
    waiting.set(id, {resolve: done(resolve), reject: done(reject)});
    socket.send(JSON.stringify({type: "pose", id, ...view}));
  });
}
export const controlPoints = (stroke, view) =>
  call("POST", "/api/control_points", {stroke, yaw: view.yaw, pitch: view.pitch, time: view.time});
export const keys = (stroke) => call("POST", "/api/keys", {stroke});
export const ops = (baseRevision, label, list) =>
  call("POST", "/api/ops", {base_revision: baseRevision, label, ops: list});
export const undo = (baseRevision) => call("POST", "/api/undo", {base_revision: baseRevision});
export const redo = (baseRevision) => call("POST", "/api/redo", {base_revision: baseRevision});
export const save = () => call("POST", "/api/save", {force: false});
export const checkBoolean = (stroke, expression) =>
  call("POST", "/api/check_boolean", {stroke, expression});
