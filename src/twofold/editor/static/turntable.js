// The turntable: the model turned once round (yaw) at the current pitch and time, in the canvas. Each step
// is a view change like any other (the server poses it, the canvas shows it, the grid's cursor follows),
// timed by the clock, not by the answers: a slow pose skips steps instead of slowing the turn.

import {ctx} from "./context.js";

const $ = (id) => document.getElementById(id);

const panel = document.createElement("section");
panel.className = "panel";
panel.id = "turntable-panel";
panel.innerHTML = `
  <div class="panel-head">Turntable</div>
  <div class="tool-row">
    <label>steps <input id="turntable-steps" type="number" min="4" max="720" step="1" value="72"></label>
    <label>seconds a turn <input id="turntable-seconds" type="number" min="0.5" max="120" step="0.5" value="4"></label>
    <label title="keep turning until stopped"><input id="turntable-loop" type="checkbox"> loop</label>
    <button id="turntable-play" type="button" aria-pressed="false" title="turn the model once round at this pitch (T)">Play turn</button>
  </div>`;
$("view-panels").append(panel);

let turning = null;  // {start, yaw0, pitch, steps, seconds, last, frame}

const wrap = (yaw) => ((yaw + 180) % 360 + 360) % 360 - 180;

function play() {
  if (turning) { stop(); return; }
  const steps = Math.max(4, Math.round(Number($("turntable-steps").value) || 72));
  const seconds = Math.max(0.5, Number($("turntable-seconds").value) || 4);
  const view = ctx.state.view;
  turning = {start: performance.now(), yaw0: view.yaw, pitch: view.pitch, steps, seconds, last: null, frame: 0};
  $("turntable-play").textContent = "Stop";
  $("turntable-play").classList.add("active");
  $("turntable-play").setAttribute("aria-pressed", "true");
  turning.frame = requestAnimationFrame(tick);
}

function tick(now) {
  const t = turning;
  if (!t) return;
  const step = Math.floor((now - t.start) / 1000 / t.seconds * t.steps);
  const loop = $("turntable-loop").checked;
  if (step >= t.steps && !loop) {
    setYaw(t.yaw0);
    stop();
    return;
  }
  if (step !== t.last) {
    t.last = step;
    setYaw(wrap(t.yaw0 + (step % t.steps) * 360 / t.steps));
  }
  t.frame = requestAnimationFrame(tick);
}

function setYaw(yaw) {
  const y = Math.round(yaw * 1000) / 1000;
  turning.yaw = y;
  ctx.setView({yaw: y, pitch: turning.pitch});
}

function stop() {
  if (!turning) return;
  cancelAnimationFrame(turning.frame);
  turning = null;
  $("turntable-play").textContent = "Play turn";
  $("turntable-play").classList.remove("active");
  $("turntable-play").setAttribute("aria-pressed", "false");
}

$("turntable-play").addEventListener("click", play);
// a view the user picks (the grid, the arrow keys) stops the turn
ctx.on("view", (view) => {
  if (turning && (view.yaw !== turning.yaw || view.pitch !== turning.pitch)) stop();
});
document.addEventListener("keydown", (e) => {
  const tag = e.target?.tagName;
  if (tag === "INPUT" || tag === "SELECT" || tag === "TEXTAREA" || e.ctrlKey || e.metaKey || e.altKey) return;
  if (e.key === "t" || e.key === "T") play();
});
ctx.shortcut("T", "play or stop a turntable at this pitch");
