// The stroke switches and the selected stroke's settings (Rivers et al. 2010, §4 and Fig. 3): per stroke in
// the list, its anchor mode, derived symmetric keys, mirror partner and group; for the selected stroke its
// style and Boolean expression, checked by the server while it is typed; grouping and ungrouping the
// selected strokes. Every change is a JSON-Patch edit through ctx.edit, so undo, redo and the revision
// check work as for every other edit.

import {ctx} from "./context.js";
import * as api from "./api.js";

const $ = (id) => document.getElementById(id);
// the format's defaults (docs/format.md, Stroke: style)
const STYLE_DEFAULTS = {fill: null, stroke: "#000000", width: 2, opacity: 1};
// how long typing pauses before the Boolean expression is checked
const CHECK_DELAY_MS = 120;

const strokes = () => ctx.strokes();
const indexOf = (id) => strokes().findIndex((s) => s.id === id);
const groups = () => ctx.document()?.groups ?? [];
const groupOf = (id) => groups().findIndex((g) => (g.strokes ?? []).includes(id));
const label = (s) => s.name ?? s.id;

function button(text, title, pressed, onClick, cls) {
  const b = document.createElement("button");
  b.type = "button";
  b.className = `switch ${cls}`;
  b.textContent = text;
  b.title = title;
  b.setAttribute("aria-pressed", String(pressed));
  b.addEventListener("click", (e) => { e.stopPropagation(); onClick(); });
  return b;
}

function freshId(base, taken) {
  if (!taken.has(base)) return base;
  let n = 2;
  while (taken.has(`${base}-${n}`)) n += 1;
  return `${base}-${n}`;
}

/** The operations that take stroke ``id`` out of its group (and drop the group if it is left empty). */
function leaveGroupOps(ids) {
  const out = [];
  // highest index first, so that removing a group does not move the ones still to be changed
  const touched = [...new Set(ids.map(groupOf).filter((g) => g >= 0))].sort((a, b) => b - a);
  for (const gi of touched) {
    const g = groups()[gi];
    const left = g.strokes.filter((m) => !ids.includes(m));
    out.push(left.length ? {op: "replace", path: `/groups/${gi}/strokes`, value: left}
                         : {op: "remove", path: `/groups/${gi}`});
  }
  return out;
}

/** The group a list of operations (from leaveGroupOps) leaves at old index ``gi``: its new index or -1. */
function indexAfter(ops, gi) {
  let shift = 0;
  for (const op of ops) {
    if (op.op !== "remove") continue;
    const removed = +op.path.split("/")[2];
    if (removed === gi) return -1;
    if (removed < gi) shift += 1;
  }
  return gi - shift;
}

function setGroup(id, target) {
  const leave = leaveGroupOps([id]);
  const ops = [...leave];
  if (target === "") {
    if (!leave.length) return;
    ctx.edit("ungroup stroke", ops);
    return;
  }
  if (target === "\u0000new") { groupStrokes([id]); return; }
  const gi = groups().findIndex((g) => g.id === target);
  const at = indexAfter(leave, gi);
  const members = groups()[gi].strokes.filter((m) => m !== id);
  if (at < 0) return;  // it was its only member: it stays as it is
  ops.push({op: "replace", path: `/groups/${at}/strokes`, value: [...members, id]});
  ctx.edit("move stroke to group", ops);
}

function groupStrokes(ids, name = "") {
  if (!ids.length) { ctx.say("Select the strokes to group first (Shift+click adds one).", "error"); return; }
  const taken = new Set(groups().map((g) => g.id));
  const base = name.trim().toLowerCase().replace(/[^\w-]+/g, "-").replace(/^-+|-+$/g, "") || "group";
  const group = {id: freshId(base, taken), strokes: [...ids]};
  if (name.trim()) group.name = name.trim();
  const ops = leaveGroupOps(ids);
  ops.push(ctx.document()?.groups ? {op: "add", path: "/groups/-", value: group}
                                  : {op: "add", path: "/groups", value: [group]});
  return ctx.edit(`group ${ids.length} stroke${ids.length === 1 ? "" : "s"}`, ops, "Not grouped: ");
}

function mirrorPartnerOf(id) {
  return strokes().find((s) => s.mirror_of === id) ?? null;
}

function toggleMirror(s) {
  if (s.mirror_of) { removeStroke(s, "remove mirror partner"); return; }
  const partner = mirrorPartnerOf(s.id);
  if (partner) { removeStroke(partner, "remove mirror partner"); return; }
  const taken = new Set(strokes().map((t) => t.id));
  const value = {id: freshId(`${s.id}-mirror`, taken), name: `${label(s)} (mirror)`, mirror_of: s.id};
  if (s.style) value.style = {...s.style};
  ctx.edit("make mirror partner", [{op: "add", path: "/strokes/-", value}], "No mirror partner made: ");
}

function removeStroke(s, what) {
  // out of its group first; the server refuses (with its problems) if anything else refers to it
  ctx.edit(what, [...leaveGroupOps([s.id]), {op: "remove", path: `/strokes/${indexOf(s.id)}`}],
           `“${label(s)}” is not removed: `);
}

/** The switches of stroke ``s`` (at index ``i``) in the stroke list. */
export function strokeSwitches(s, i) {
  const box = document.createElement("span");
  box.className = "switches";
  const auto = (s.anchor ?? "auto") !== "none";
  box.append(button("A", auto ? "anchor: auto, placed at its 3D anchor (click: none, its position is interpolated in 2D)"
                               : "anchor: none, its position is interpolated in 2D (click: auto, placed at its 3D anchor)",
                    auto, () => ctx.edit(auto ? "anchor none" : "anchor auto",
                                         [{op: "add", path: `/strokes/${i}/anchor`, value: auto ? "none" : "auto"}]),
                    "anchor"));
  const symmetric = s.derive?.symmetric === true;
  const sym = button("S", symmetric ? "symmetric: a key at yaw y also gives one at −y, mirrored (click: off)"
                                    : "symmetric off (click: a key at yaw y also gives one at −y, mirrored)",
                     symmetric, () => ctx.edit(symmetric ? "not symmetric" : "symmetric",
                                               [{op: "add", path: `/strokes/${i}/derive`,
                                                 value: {...(s.derive ?? {}), symmetric: !symmetric}}]),
                     "symmetric");
  if (s.mirror_of) {
    sym.disabled = true;
    sym.title = "a mirror partner takes its source's derived views";
  }
  const partner = s.mirror_of ? null : mirrorPartnerOf(s.id);
  const mirrored = !!(s.mirror_of || partner);
  const mirror = button("M", s.mirror_of ? `the mirror partner of ${s.mirror_of} (click: remove it)`
                             : partner ? `has a mirror partner, “${label(partner)}” (click: remove it)`
                             : "no mirror partner (click: make one, mirrored in the model's vertical plane)",
                        mirrored, () => toggleMirror(s), "mirror");
  const select = document.createElement("select");
  select.className = "group";
  select.title = "the group it belongs to: a group's strokes share one 3D anchor";
  select.setAttribute("aria-label", `group of ${label(s)}`);
  const gi = groupOf(s.id);
  const option = (value, text) => {
    const o = document.createElement("option");
    o.value = value;
    o.textContent = text;
    select.append(o);
  };
  option("", "no group");
  for (const g of groups()) option(g.id, g.name ?? g.id);
  option("\u0000new", "new group");
  select.value = gi >= 0 ? groups()[gi].id : "";
  select.addEventListener("click", (e) => e.stopPropagation());
  select.addEventListener("change", () => setGroup(s.id, select.value));
  box.append(sym, mirror, select);
  return box;
}

/** A CSS colour as #rrggbb for a colour field (the browser's own parsing), or null. */
function hexColour(value) {
  if (typeof value !== "string") return null;
  const probe = document.createElement("canvas").getContext("2d");
  probe.fillStyle = "#000000";
  probe.fillStyle = value;
  const v = probe.fillStyle;
  return /^#[0-9a-f]{6}$/i.test(v) ? v : null;
}

/** The selected stroke's style and Boolean expression, and the group buttons. */
export class StrokePanel {
  constructor() {
    this.checkTimer = null;
    this.checked = null;  // {stroke, text, answer}
    for (const name of ["fill", "stroke"]) {
      $(`style-${name}-on`).addEventListener("change", () => this.setStyle(name));
      $(`style-${name}`).addEventListener("change", () => this.setStyle(name, true));
    }
    $("style-width").addEventListener("change", () => this.setStyle("width"));
    $("style-opacity").addEventListener("input", () => { $("style-opacity-out").value = $("style-opacity").value; });
    $("style-opacity").addEventListener("change", () => this.setStyle("opacity"));
    const field = $("stroke-boolean");
    field.addEventListener("input", () => this.scheduleCheck());
    field.addEventListener("change", () => this.setBoolean());
    field.addEventListener("keydown", (e) => {
      if (e.key === "Enter") { e.preventDefault(); field.blur(); }
      else if (e.key === "Escape") { this.show(); field.blur(); }
    });
    $("group").addEventListener("click", () => this.group());
    $("ungroup").addEventListener("click", () => this.ungroup());
    ctx.on("model", () => this.show());
    ctx.on("select", () => this.show());
    ctx.on("chosen", () => this.showChosen());
  }

  stroke() {
    const i = indexOf(ctx.state.selected);
    return i < 0 ? null : [i, strokes()[i]];
  }

  show() {
    this.showChosen();
    const hit = this.stroke();
    $("stroke-style").hidden = !hit;
    $("boolean-edit").hidden = !hit;
    if (!hit) return;
    const [, s] = hit;
    const style = {...STYLE_DEFAULTS, ...(s.style ?? {})};
    for (const name of ["fill", "stroke"]) {
      const hex = hexColour(style[name]);
      $(`style-${name}-on`).checked = style[name] !== null;
      $(`style-${name}`).value = hex ?? "#000000";
      $(`style-${name}`).disabled = style[name] === null;
    }
    $("style-width").value = style.width;
    $("style-opacity").value = style.opacity;
    $("style-opacity-out").value = style.opacity;
    const field = $("stroke-boolean");
    if (document.activeElement !== field) {
      field.value = s.boolean ?? "";
      this.showCheck(null);
    }
  }

  showChosen() {
    const n = ctx.state.chosen.length;
    $("chosen-count").textContent = n > 1 ? `${n} selected` : "";
    $("group").disabled = n === 0;
    $("ungroup").disabled = !ctx.state.chosen.some((id) => groupOf(id) >= 0);
  }

  setStyle(name, fromColour = false) {
    const hit = this.stroke();
    if (!hit) return;
    const [i, s] = hit;
    const style = {...STYLE_DEFAULTS, ...(s.style ?? {})};
    if (name === "fill" || name === "stroke") {
      const on = fromColour || $(`style-${name}-on`).checked;
      style[name] = on ? $(`style-${name}`).value : null;
    } else {
      const v = Number($(`style-${name}`).value);
      const ok = Number.isFinite(v) && v >= 0 && (name !== "opacity" || v <= 1);
      if (!ok) { ctx.say(`The ${name} must be a number${name === "opacity" ? " from 0 to 1" : " ≥ 0"}.`, "error"); this.show(); return; }
      style[name] = v;
    }
    const old = {...STYLE_DEFAULTS, ...(s.style ?? {})};
    if (style[name] === old[name]) { this.show(); return; }
    ctx.edit(`${name === "stroke" ? "line colour" : name} of ${label(s)}`,
             [{op: "add", path: `/strokes/${i}/style`, value: {...(s.style ?? {}), [name]: style[name]}}],
             "The style was not changed: ");
  }

  scheduleCheck() {
    clearTimeout(this.checkTimer);
    this.checkTimer = setTimeout(() => this.check(), CHECK_DELAY_MS);
  }

  async check() {
    const hit = this.stroke();
    const text = $("stroke-boolean").value;
    if (!hit) return;
    const id = hit[1].id;
    if (!text.trim()) { this.showCheck(null); return; }
    try {
      const answer = await api.checkBoolean(id, text);
      // an answer for what is no longer typed is not shown
      if ($("stroke-boolean").value === text && ctx.state.selected === id) this.showCheck(answer, text);
    } catch (e) {
      ctx.report(e, "The expression could not be checked: ");
    }
  }

  showCheck(answer, text = "") {
    const out = $("boolean-check");
    const field = $("stroke-boolean");
    if (!answer) { out.hidden = true; field.removeAttribute("aria-invalid"); return; }
    out.hidden = false;
    out.classList.toggle("bad", !answer.ok);
    field.setAttribute("aria-invalid", String(!answer.ok));
    if (answer.ok) {
      out.textContent = `uses ${answer.refers_to.join(", ")}`;
      return;
    }
    // the expression with a caret under the first problem's column, then every problem
    const first = answer.problems[0];
    const caret = " ".repeat(Math.max(0, Math.min(first.column - 1, text.length))) + "^";
    out.textContent = `${text}\n${caret}\n` +
      answer.problems.map((p) => `column ${p.column}: ${p.message}`).join("\n");
  }

  async setBoolean() {
    const hit = this.stroke();
    if (!hit) return;
    const [i, s] = hit;
    const text = $("stroke-boolean").value.trim();
    clearTimeout(this.checkTimer);
    if (text === (s.boolean ?? "")) return;
    if (text) {
      // what the live check finds is not sent: said at once, with its column
      let answer;
      try { answer = await api.checkBoolean(s.id, text); } catch (e) { ctx.report(e); return; }
      if (!answer.ok) {
        ctx.say(`The Boolean expression of “${label(s)}” was not set: ` +
                answer.problems.map((p) => `column ${p.column}: ${p.message}`).join("; "), "error");
        return;
      }
    }
    const ops = text ? [{op: "add", path: `/strokes/${i}/boolean`, value: text}]
                     : [{op: "remove", path: `/strokes/${i}/boolean`}];
    const ok = await ctx.edit(text ? "Boolean expression" : "no Boolean expression", ops,
                              "The Boolean expression was not set: ");
    if (!ok && text) await this.check();
  }

  group() {
    const name = $("group-name").value;
    const done = groupStrokes([...ctx.state.chosen], name);
    if (done) done.then((ok) => { if (ok) $("group-name").value = ""; });
  }

  ungroup() {
    const gis = [...new Set(ctx.state.chosen.map(groupOf).filter((g) => g >= 0))].sort((a, b) => b - a);
    if (!gis.length) { ctx.say("None of the selected strokes is in a group.", "error"); return; }
    ctx.edit(`ungroup ${gis.length} group${gis.length === 1 ? "" : "s"}`,
             gis.map((gi) => ({op: "remove", path: `/groups/${gi}`})), "Not ungrouped: ");
  }
}
