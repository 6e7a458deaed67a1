// Import and export from the page. Import: the Rivers designer's XML, or SVG key views (one file per view),
// picked from the model's folder or uploaded into it from this computer, added to the open model or
// replacing it: one change, so one undo. Export: the current view as SVG or PNG, or a turntable at the
// current pitch as GIF or MP4, made by the server's writers and downloaded by the browser.

import {ctx} from "./context.js";
import * as media from "./media-api.js";

const $ = (id) => document.getElementById(id);
const KNOWN_VIEWS = [
  [/front/i, 0, 0], [/back/i, 180, 0], [/left/i, -90, 0], [/right|side/i, 90, 0], [/top/i, 0, -90], [/bottom/i, 0, 90],
];

const panel = document.createElement("section");
panel.className = "panel";
panel.id = "transfer-panel";
panel.innerHTML = `
  <div class="panel-head">Import and export</div>
  <div class="tool-row">
    <label>Import, <select id="import-mode" aria-label="how the import changes the model">
      <option value="add">adding to this model</option><option value="replace">replacing this model</option>
    </select></label>
  </div>
  <div class="tool-row">
    <label class="file-button" title="copied into the model's folder, then listed below">Upload…
      <input id="import-upload" type="file" accept=".xml,.svg" multiple></label>
    <button id="import-refresh" type="button" title="list the folder's files again">Refresh</button>
  </div>
  <select id="import-files" multiple size="4" aria-label="files in the model's folder to import"></select>
  <div id="import-views"></div>
  <div class="tool-row"><button id="import-go" type="button" disabled>Import</button>
    <span class="hint" id="import-hint">one designer .xml, or .svg key views</span></div>
  <div class="tool-row">
    <span>This view as</span>
    <button id="export-svg" type="button" data-kind="svg">SVG</button>
    <button id="export-png" type="button" data-kind="png">PNG</button>
    <label>size <input id="export-size" type="number" min="16" max="8192" step="1" value="512"></label>
  </div>
  <div class="tool-row">
    <span>Turntable as</span>
    <button id="export-gif" type="button" data-kind="gif">GIF</button>
    <button id="export-mp4" type="button" data-kind="mp4">MP4</button>
    <label>frames <input id="export-frames" type="number" min="1" max="3600" step="1" value="72"></label>
    <label>fps <input id="export-fps" type="number" min="1" max="50" step="1" value="24"></label>
  </div>`;
$("file-panels").append(panel);

// -- import --

const chosenFiles = () => [...$("import-files").selectedOptions].map((o) => o.value);

async function listFiles(select = []) {
  const files = await media.files(["xml", "svg"]);
  const keep = new Set([...chosenFiles(), ...select]);
  $("import-files").replaceChildren(...files.map((f) => {
    const o = document.createElement("option");
    o.value = o.textContent = f.path;
    o.selected = keep.has(f.path);
    return o;
  }));
  describeImport();
}

/** The view an SVG's name suggests ("side.svg", "head@45,-18.svg"), else the current view. */
function guessView(path) {
  const m = /@(-?\d+(?:\.\d+)?),(-?\d+(?:\.\d+)?)/.exec(path);
  if (m) return [Number(m[1]), Number(m[2])];
  const name = path.split("/").at(-1);
  const hit = KNOWN_VIEWS.find(([re]) => re.test(name));
  return hit ? [hit[1], hit[2]] : [ctx.state.view.yaw, ctx.state.view.pitch];
}

function describeImport() {
  const files = chosenFiles();
  const svgs = files.filter((f) => f.toLowerCase().endsWith(".svg"));
  const xmls = files.filter((f) => f.toLowerCase().endsWith(".xml"));
  const box = $("import-views");
  const old = new Map([...box.querySelectorAll("[data-path]")].map((row) => [row.dataset.path, row]));
  box.replaceChildren(...svgs.map((path) => {
    if (old.has(path)) return old.get(path);
    const [yaw, pitch] = guessView(path);
    const row = document.createElement("div");
    row.className = "tool-row import-view";
    row.dataset.path = path;
    row.innerHTML = `<span class="file"></span> <label>yaw <input class="yaw" type="number" min="-180" max="180" step="any"></label>
      <label>pitch <input class="pitch" type="number" min="-90" max="90" step="any"></label>`;
    row.querySelector(".file").textContent = path;
    row.querySelector(".yaw").value = yaw;
    row.querySelector(".pitch").value = pitch;
    return row;
  }));
  const ok = (xmls.length === 1 && !svgs.length) || (svgs.length && !xmls.length);
  $("import-go").disabled = !ok;
  $("import-hint").textContent = !files.length ? "one designer .xml, or .svg key views"
    : ok ? (xmls.length ? `the designer's model ${xmls[0]}` : `${svgs.length} key view${svgs.length > 1 ? "s" : ""}: set each one's view`)
    : "pick one designer .xml, or only .svg files";
}

function base64Of(file) {
  return new Promise((resolve, reject) => {
    const reader = new FileReader();
    reader.onload = () => resolve(String(reader.result).replace(/^data:[^,]*,/, ""));
    reader.onerror = () => reject(reader.error);
    reader.readAsDataURL(file);
  });
}

async function uploadFiles(list) {
  const limit = ctx.state.model?.max_body_bytes ?? Infinity;
  const done = [];
  for (const file of list) {
    // base64 takes 4 bytes for 3, plus the JSON around it
    if (file.size * 4 / 3 + 1024 > limit) {
      ctx.say(`${file.name} is too large to upload (${file.size} bytes; requests are limited to ${limit} bytes). ` +
              "Copy it into the model's folder instead, and press Refresh.", "error");
      continue;
    }
    const data = await base64Of(file);
    const dot = file.name.lastIndexOf(".");
    const [stem, ext] = [file.name.slice(0, dot), file.name.slice(dot)];
    // a file of that name stays: the upload takes the next free name (asked again if another took it meanwhile)
    const taken = new Set((await media.files(["xml", "svg"])).map((f) => f.path.toLowerCase()));
    for (let n = 1; n < 1000; n++) {
      const name = n === 1 ? file.name : `${stem}-${n}${ext}`;
      if (taken.has(name.toLowerCase())) continue;
      try {
        done.push((await media.upload(name, data)).path);
        break;
      } catch (e) {
        if (e.status !== 409 || !e.body.exists) { ctx.report(e, `${file.name} was not uploaded: `); break; }
      }
    }
  }
  await listFiles(done);
  if (done.length) ctx.say(`Uploaded into the model's folder: ${done.join(", ")}. Press Import to import.`);
}

async function runImport() {
  const files = chosenFiles();
  const mode = $("import-mode").value;
  let fields;
  if (files.length === 1 && files[0].toLowerCase().endsWith(".xml")) {
    fields = {kind: "rivers", path: files[0], mode};
  } else {
    const views = [...$("import-views").querySelectorAll("[data-path]")].map((row) => ({
      path: row.dataset.path, yaw: Number(row.querySelector(".yaw").value), pitch: Number(row.querySelector(".pitch").value)}));
    fields = {kind: "svg", views, mode};
  }
  let answer = null;
  const ok = await ctx.change(async (rev) => (answer = await media.importInto(rev, fields)), "Not imported: ");
  if (!ok) return;
  const renamed = Object.entries(answer.renamed ?? {});
  const notes = [`${mode === "add" ? "Added" : "Imported"} ${answer.strokes} stroke${answer.strokes === 1 ? "" : "s"} (Ctrl+Z undoes it).`];
  if (renamed.length) notes.push(`Renamed, as the model has these ids: ${renamed.map(([a, b]) => `${a} → ${b}`).join(", ")}.`);
  if (answer.warnings.length) notes.push(`${answer.warnings.length} warning(s):\n${answer.warnings.join("\n")}`);
  ctx.say(notes.join(" "));
}

// -- export --

async function runExport(kind) {
  const v = ctx.state.view;
  const fields = {kind, yaw: v.yaw, pitch: v.pitch, time: v.time ?? 0, size: Number($("export-size").value)};
  if (kind === "svg") delete fields.size;
  if (kind === "gif" || kind === "mp4") {
    Object.assign(fields, {frames: Number($("export-frames").value), fps: Number($("export-fps").value)});
    delete fields.yaw;
    ctx.say(`Rendering the ${kind.toUpperCase()} turntable (${fields.frames} frames)…`);
  }
  const buttons = panel.querySelectorAll("button[data-kind]");
  for (const b of buttons) b.disabled = true;
  try {
    const {blob, name} = await media.download(fields);
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = name;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 60000);
    ctx.say(`Downloaded ${name} (${blob.size} bytes).`);
  } catch (e) {
    ctx.report(e, `The ${kind.toUpperCase()} was not made: `);
  } finally {
    for (const b of buttons) b.disabled = false;
  }
}

$("import-files").addEventListener("change", describeImport);
$("import-refresh").addEventListener("click", () => listFiles().catch((e) => ctx.report(e)));
$("import-upload").addEventListener("change", (e) => {
  const list = [...e.target.files];
  e.target.value = "";
  uploadFiles(list).catch((err) => ctx.report(err));
});
$("import-go").addEventListener("click", runImport);
for (const b of panel.querySelectorAll("button[data-kind]")) b.addEventListener("click", () => runExport(b.dataset.kind));
let listed = false;
ctx.on("model", () => { if (!listed) { listed = true; listFiles().catch((e) => ctx.report(e)); } });
