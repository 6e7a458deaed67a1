// The overlap and visibility tools (Rivers et al. 2010, §4.2 and §4.3). Overlap: two strokes, "above" or
// "below", and a polygon drawn on the view grid give an overlap constraint {above, below, region}: in every
// view inside the region the first stroke is painted above (or below) the second. Visibility: a stroke, a
// polygon, and "visible" or "invisible" give a rule in the stroke's `visibility`. The regions of the strokes
// concerned are drawn on the grid; the active one's vertices can be dragged, and any can be flipped or
// deleted. Every change is one `ctx.edit` of JSON-Patch operations (docs/editor-api.md).

import {ctx} from "./context.js";

const $ = (id) => document.getElementById(id);

function node(tag, attrs = {}, text = null) {
  const n = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) n.setAttribute(k, v);
  if (text !== null) n.textContent = text;
  return n;
}

const panel = node("section", {class: "panel", id: "regions-panel"});
panel.innerHTML = `
  <div class="panel-head">Overlap and visibility regions</div>
  <div class="tool-row" id="overlap-row">
    <span>Overlap</span>
    <select id="overlap-first" aria-label="the first stroke"></select>
    <select id="overlap-how" aria-label="above or below">
      <option value="above">above</option><option value="below">below</option>
    </select>
    <select id="overlap-second" aria-label="the second stroke"></select>
    <button id="overlap-draw" type="button" title="Then click the region's corners on the view grid">Draw overlap region</button>
  </div>
  <div class="tool-row" id="visibility-row">
    <span>Visibility of <b id="visibility-stroke">no stroke</b></span>
    <select id="visibility-how" aria-label="visible or invisible inside the region">
      <option value="invisible">invisible</option><option value="visible">visible</option>
    </select>
    <button id="visibility-draw" type="button" title="Then click the region's corners on the view grid">Draw visibility region</button>
  </div>
  <p class="hint" id="region-hint">Select two strokes (Shift+click the second) for an overlap region, one for a
    visibility region; then draw its polygon on the view grid.</p>
  <ul id="region-list" aria-label="regions of the selected strokes"></ul>`;
$("view-panels").append(panel);

// the region whose vertices show on the grid: {id, since}, where `since` is the revision that made it (the
// model shown may still be an older one for a moment)
let active = null;
let busy = false;         // a polygon is being drawn

const doc = () => ctx.document() ?? {};
const strokes = () => ctx.strokes();
const strokeIndex = (id) => strokes().findIndex((s) => s.id === id);
const nameOf = (id) => { const s = strokes()[strokeIndex(id)]; return s ? (s.name ?? s.id) : id; };

/** Every region in the document: {id (its JSON pointer), kind, points, strokes, label}. */
function allRegions() {
  const out = [];
  for (const [i, c] of (doc().constraints ?? []).entries()) {
    out.push({id: `/constraints/${i}`, kind: "overlap", points: c.region, strokes: [c.above, c.below],
              label: `“${nameOf(c.above)}” above “${nameOf(c.below)}”`});
  }
  for (const [i, s] of strokes().entries()) {
    for (const [j, r] of (s.visibility ?? []).entries()) {
      out.push({id: `/strokes/${i}/visibility/${j}`, kind: r.visible ? "visible" : "invisible", points: r.region,
                strokes: [s.id], label: `“${s.name ?? s.id}” ${r.visible ? "visible" : "invisible"}`});
    }
  }
  return out;
}

function activate(id) {
  active = id === null ? null : {id, since: ctx.state.revision};
}

/** The strokes whose regions are shown: the selected ones and the overlap tool's pair. */
function concerned() {
  const ids = new Set(ctx.state?.chosen ?? []);
  if (ctx.state?.selected) ids.add(ctx.state.selected);
  return ids;
}

function shownRegions() {
  const ids = concerned();
  return allRegions().filter((r) => r.strokes.some((s) => ids.has(s)));
}

function fillStrokeSelect(select, want) {
  const list = strokes();
  select.replaceChildren(...list.map((s) => node("option", {value: s.id}, s.name ?? s.id)));
  if (list.some((s) => s.id === want)) select.value = want;
}

/** The overlap pair and the visibility stroke follow the selection (Shift+click picks the second). */
function syncTools() {
  const chosen = ctx.state?.chosen?.length ? ctx.state.chosen : (ctx.state?.selected ? [ctx.state.selected] : []);
  const first = chosen[0] ?? $("overlap-first").value;
  let second = chosen.length >= 2 ? chosen[1] : $("overlap-second").value;
  if (second === first) second = strokes().find((s) => s.id !== first)?.id ?? second;
  fillStrokeSelect($("overlap-first"), first);
  fillStrokeSelect($("overlap-second"), second);
  const sel = ctx.state?.selected;
  $("visibility-stroke").textContent = sel ? `“${nameOf(sel)}”` : "no stroke";
  $("visibility-draw").disabled = !sel || busy;
  $("overlap-draw").disabled = strokes().length < 2 || busy;
}

function render() {
  const shown = shownRegions();
  if (active && !shown.some((r) => r.id === active.id) && (ctx.state.model?.revision ?? 0) >= active.since) active = null;
  const isActive = (r) => r.id === active?.id;
  ctx.grid.setRegions(shown.map((r) => ({...r, active: isActive(r)})));
  const list = $("region-list");
  list.replaceChildren();
  for (const r of shown) {
    const li = node("li", {"data-region": r.id, class: r.kind + (isActive(r) ? " active" : "")});
    const label = node("span", {class: "label"}, `${r.label} in ${r.points.length} corners`);
    label.title = "click to edit its corners on the grid";
    label.addEventListener("click", () => { activate(isActive(r) ? null : r.id); render(); });
    const flip = node("button", {type: "button", class: "flip",
      title: r.kind === "overlap" ? "swap above and below" : "swap visible and invisible"}, "flip");
    flip.addEventListener("click", () => flipRegion(r));
    const del = node("button", {type: "button", class: "delete", title: "delete this region"}, "delete");
    del.addEventListener("click", () => deleteRegion(r));
    li.append(label, flip, del);
    list.append(li);
  }
  syncTools();
}

// -- drawing a new region --

async function drawPolygon(what) {
  busy = true;
  syncTools();
  $("region-hint").textContent = `Drawing the ${what} region: click its corners on the view grid; ` +
    "double-click or Enter closes it, Backspace takes back a corner, Esc cancels.";
  try {
    const points = await ctx.grid.drawRegion();
    return points;
  } finally {
    busy = false;
    $("region-hint").textContent = "";
    syncTools();
  }
}

async function addOverlap() {
  const first = $("overlap-first").value, second = $("overlap-second").value;
  if (!first || !second || first === second) {
    ctx.say("An overlap region needs two different strokes: Shift+click a second stroke, or pick it here.", "error");
    return;
  }
  const above = $("overlap-how").value === "above";
  const region = await drawPolygon("overlap");
  if (!region) return;
  const value = {above: above ? first : second, below: above ? second : first, region};
  const has = Array.isArray(doc().constraints);
  const n = has ? doc().constraints.length : 0;
  const ok = await ctx.edit(`overlap region: ${nameOf(value.above)} above ${nameOf(value.below)}`,
    [has ? {op: "add", path: "/constraints/-", value} : {op: "add", path: "/constraints", value: [value]}],
    "The overlap region was not added: ");
  if (ok) { activate(`/constraints/${n}`); render(); }
}

async function addVisibility() {
  const id = ctx.state?.selected;
  if (!id) { ctx.say("Select a stroke first: a visibility region belongs to one stroke.", "error"); return; }
  const visible = $("visibility-how").value === "visible";
  const region = await drawPolygon("visibility");
  const i = strokeIndex(id);
  if (!region || i < 0) return;
  const rules = strokes()[i].visibility;
  const value = {visible, region};
  const ok = await ctx.edit(`visibility region: ${nameOf(id)} ${visible ? "visible" : "invisible"}`,
    [Array.isArray(rules) ? {op: "add", path: `/strokes/${i}/visibility/-`, value}
                          : {op: "add", path: `/strokes/${i}/visibility`, value: [value]}],
    "The visibility region was not added: ");
  if (ok) { activate(`/strokes/${i}/visibility/${rules?.length ?? 0}`); render(); }
}

// -- editing, flipping and deleting --

function editRegion(id, points) {
  const r = allRegions().find((q) => q.id === id);
  if (!r) return;
  ctx.edit("move region corner", [{op: "replace", path: `${id}/region`, value: points}],
           "The region was not changed: ").then((ok) => { if (!ok) render(); });
}

function flipRegion(r) {
  if (r.kind === "overlap") {
    const [above, below] = r.strokes;
    ctx.edit("flip overlap region", [{op: "replace", path: `${r.id}/above`, value: below},
                                     {op: "replace", path: `${r.id}/below`, value: above}]);
  } else {
    ctx.edit("flip visibility region", [{op: "replace", path: `${r.id}/visible`, value: r.kind !== "visible"}]);
  }
}

function deleteRegion(r) {
  if (active?.id === r.id) active = null;
  ctx.edit(`delete ${r.kind === "overlap" ? "overlap" : "visibility"} region`, [{op: "remove", path: r.id}]);
}

ctx.grid.onRegionEdit = editRegion;
ctx.shortcut("click, double-click", "drawing a region: a corner on the view grid, the last corner");
ctx.shortcut("drag a region's corner", "move it (click the region in its list first)");
$("overlap-draw").addEventListener("click", addOverlap);
$("visibility-draw").addEventListener("click", addVisibility);
ctx.on("model", render);
ctx.on("select", render);
ctx.on("chosen", render);
