// The animation timeline (Rivers et al. 2010, §4: "enter the desired number of frames, select any frame,
// and redraw some or all of the strokes"). The number of frames and the playback rate are the document's
// `timeline` (docs/format.md, *Time*: frame i is time i). Selecting a frame sets the view's time, so the
// canvas shows the model then, and a stroke drawn or dragged there gets its key at that time (the server's
// `deform` keys the view and time it is given). Play steps through the frames at the timeline's rate.

import {ctx} from "./context.js";

const $ = (id) => document.getElementById(id);
const SVG_NS = "http://www.w3.org/2000/svg";
const DEFAULT_FPS = 12;
const MAX_FRAMES = 100000;

const panel = document.createElement("section");
panel.className = "panel";
panel.id = "timeline-panel";
panel.innerHTML = `
  <div class="panel-head">Timeline <output id="timeline-out">frame 0</output></div>
  <div class="tool-row">
    <label>frames <input id="timeline-frames" type="number" min="1" max="${MAX_FRAMES}" step="1" value="1"></label>
    <label>at <input id="timeline-fps" type="number" min="1" max="60" step="1" value="${DEFAULT_FPS}"> fps</label>
    <button id="timeline-prev" type="button" title="previous frame (,)">◀</button>
    <button id="timeline-play" type="button" aria-pressed="false" title="play the frames (K)">Play</button>
    <button id="timeline-next" type="button" title="next frame (.)">▶</button>
    <label>frame <input id="timeline-frame" type="number" min="0" step="1" value="0"></label>
  </div>
  <svg id="timeline-strip" class="timeline-strip" role="slider" aria-label="frames: click or drag to pick one"
       preserveAspectRatio="none"></svg>
  <p class="legend"><span class="cell key"></span> a key of some stroke <span class="cell stroke-key"></span> a key
    of the selected stroke</p>`;
$("view-panels").append(panel);

let playing = null;   // the play loop's state: {timer}
let strokeTimes = new Set();

const timeline = () => ctx.document()?.timeline ?? null;
const keyTimes = () => new Set(ctx.strokes().flatMap((s) => (s.keys ?? []).map((k) => k.time ?? 0)));
/** The number of frames: the document's, or (none set) up to the latest key. */
function frameCount() {
  const t = timeline();
  if (t) return t.frames;
  return Math.max(1, Math.floor(Math.max(0, ...keyTimes())) + 1);
}
const fps = () => timeline()?.fps ?? DEFAULT_FPS;
const now = () => ctx.state?.view?.time ?? 0;

function render() {
  const n = frameCount();
  if (document.activeElement !== $("timeline-frames")) $("timeline-frames").value = n;
  if (document.activeElement !== $("timeline-fps")) $("timeline-fps").value = fps();
  $("timeline-frames").title = timeline() ? "the number of frames" : "no timeline set: as long as the keys";
  $("timeline-frame").max = n - 1;
  if (document.activeElement !== $("timeline-frame")) $("timeline-frame").value = now();
  $("timeline-out").textContent = `frame ${now()} of 0..${n - 1}`;
  const strip = $("timeline-strip");
  const keys = keyTimes();
  // the cells are made again only when the frames or the keys change, not at each view of a drag
  const made = `${n}|${[...keys].join()}|${[...strokeTimes].join()}`;
  if (strip.dataset.made !== made) {
    strip.dataset.made = made;
    strip.setAttribute("viewBox", `0 0 ${n} 10`);
    strip.replaceChildren();
    for (let i = 0; i < n; i++) {
      const cls = ["cell", keys.has(i) ? "key" : "", strokeTimes.has(i) ? "stroke-key" : ""].filter(Boolean).join(" ");
      const r = document.createElementNS(SVG_NS, "rect");
      for (const [k, v] of Object.entries({x: i + 0.06, y: 0, width: 0.88, height: 10, class: cls, "data-frame": i})) {
        r.setAttribute(k, v);
      }
      strip.append(r);
    }
  }
  strip.querySelector(".current")?.classList.remove("current");
  strip.querySelector(`[data-frame="${now()}"]`)?.classList.add("current");
  if (ctx.grid.time !== now()) ctx.grid.setTime(now());
}

function goTo(frame) {
  const n = frameCount();
  const f = Math.min(n - 1, Math.max(0, Math.round(frame)));
  if (f !== now()) ctx.setTime(f);
  else render();
}

async function refreshStrokeTimes() {
  const s = ctx.strokes().find((q) => q.id === ctx.state?.selected);
  strokeTimes = new Set((s?.keys ?? []).map((k) => k.time ?? 0));
  render();
}

// -- the document's timeline: one edit per change of a field --

function setTimeline(frames, rate) {
  if (!Number.isInteger(frames) || frames < 1 || frames > MAX_FRAMES) {
    ctx.say(`The number of frames is a whole number from 1 to ${MAX_FRAMES}.`, "error");
    render();
    return;
  }
  if (!(rate > 0 && rate <= 60)) { ctx.say("The frame rate is a number of frames per second, 1 to 60.", "error"); render(); return; }
  const t = timeline();
  if (t && t.frames === frames && (t.fps ?? DEFAULT_FPS) === rate) return;
  ctx.edit("set the timeline", [{op: "add", path: "/timeline", value: {frames, fps: rate}}], "The timeline was not set: ")
    .then((ok) => { if (ok && now() > frames - 1) goTo(frames - 1); });
}

// -- playing --

function play() {
  if (playing) { stop(); return; }
  const step = () => {
    const n = frameCount();
    ctx.setTime((now() + 1) % n);
    playing.timer = setTimeout(step, 1000 / fps());
  };
  playing = {timer: setTimeout(step, 1000 / fps())};
  $("timeline-play").textContent = "Stop";
  $("timeline-play").setAttribute("aria-pressed", "true");
  $("timeline-play").classList.add("active");
}

function stop() {
  if (!playing) return;
  clearTimeout(playing.timer);
  playing = null;
  $("timeline-play").textContent = "Play";
  $("timeline-play").setAttribute("aria-pressed", "false");
  $("timeline-play").classList.remove("active");
}

// -- events --

$("timeline-frames").addEventListener("change", (e) => setTimeline(Number(e.target.value), fps()));
$("timeline-fps").addEventListener("change", (e) => setTimeline(frameCount(), Number(e.target.value)));
$("timeline-frame").addEventListener("change", (e) => { stop(); goTo(Number(e.target.value)); });
$("timeline-prev").addEventListener("click", () => { stop(); goTo(now() - 1); });
$("timeline-next").addEventListener("click", () => { stop(); goTo(now() + 1); });
$("timeline-play").addEventListener("click", play);
for (const field of ["timeline-frames", "timeline-fps", "timeline-frame"]) {
  $(field).addEventListener("keydown", (e) => { if (e.key === "Enter") e.target.blur(); });
}
const strip = $("timeline-strip");
const frameAt = (e) => {
  const box = strip.getBoundingClientRect();
  return Math.floor((e.clientX - box.left) / box.width * frameCount());
};
strip.addEventListener("pointerdown", (e) => {
  if (e.button !== 0) return;
  stop();
  strip.setPointerCapture(e.pointerId);
  goTo(frameAt(e));
  const move = (ev) => goTo(frameAt(ev));
  strip.addEventListener("pointermove", move);
  strip.addEventListener("pointerup", () => strip.removeEventListener("pointermove", move), {once: true});
});
document.addEventListener("keydown", (e) => {
  const tag = e.target?.tagName;
  if (tag === "INPUT" || tag === "SELECT" || tag === "TEXTAREA" || e.ctrlKey || e.metaKey || e.altKey) return;
  if (e.key === ",") { stop(); goTo(now() - 1); }
  else if (e.key === ".") { stop(); goTo(now() + 1); }
  else if (e.key === "k" || e.key === "K") play();
});
ctx.shortcut(", .", "previous, next frame of the timeline");
ctx.shortcut("K", "play or stop the timeline");

ctx.on("model", refreshStrokeTimes);
ctx.on("select", refreshStrokeTimes);
ctx.on("view", render);
