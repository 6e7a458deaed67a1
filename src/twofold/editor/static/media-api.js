// The routes of the view and file panels (docs/editor-api.md, "View and file panels"), as small async
// functions. Errors are api.js's ApiError, so that ctx.change and ctx.report treat them as every other.

import {ApiError} from "./api.js";

async function request(path, body) {
  let res;
  try {
    res = await fetch(path, {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)});
  } catch {
    throw new ApiError(0, {error: "the editor's server does not answer (was it stopped?)"});
  }
  if (res.ok) return res;
  let data = null;
  try { data = await res.json(); } catch { /* every error is JSON; a proxy's page would not be */ }
  throw new ApiError(res.status, data);
}

const json = async (path, body) => (await request(path, body)).json();

export const billboards = (view) => json("/api/billboards", {yaw: view.yaw, pitch: view.pitch, time: view.time ?? 0});
export const upload = (path, data, overwrite = false) => json("/api/upload", {path, data, overwrite});
export const importInto = (baseRevision, fields) => json("/api/import_into", {...fields, base_revision: baseRevision});
export async function files(exts) {
  const res = await fetch(`/api/files?ext=${encodeURIComponent(exts.join(","))}`);
  const body = await res.json();
  if (!res.ok) throw new ApiError(res.status, body);
  return body.files;
}

/** POST /api/download: the file's bytes as a Blob and the name the server gave it. */
export async function download(fields) {
  const res = await request("/api/download", fields);
  const name = /filename="([^"]+)"/.exec(res.headers.get("content-disposition") ?? "")?.[1] ?? `twofold.${fields.kind}`;
  return {blob: await res.blob(), name};
}
