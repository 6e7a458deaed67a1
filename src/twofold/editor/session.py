"""The document open in the editor: revisions, edit operations, undo and redo, autosave with a backup.

One `EditorSession` holds one model file. Its state is the JSON document (what the file holds), never a
second copy of the geometry: every check and every pose goes through the library (`check_document`,
`model_from_document`, `evaluator_for`).

Rules kept here, and why:

- **Revisions.** The document has an integer revision, 0 when the session opens and one more after each
  change (an edit, an undo, a redo, a reload). Every change names the revision it was made against; any
  other raises `StaleRevision`, so a tab that has not seen another tab's edit can never overwrite it.
- **Documents are immutable.** A change makes a new document that shares the untouched parts of the old
  one (copy on write along the edited path), so the undo history is a list of whole documents at little
  memory cost, and an undo is exact whatever the edit was.
- **Only valid documents are committed.** A changed document must pass `check_document` and compile
  (`evaluator_for`), else `InvalidDocument` lists the problems at their JSON pointers and nothing changes.
- **A file that fails to load is never replaced** until a valid whole document is put in its place
  (`replace`): until then no other change is taken and autosave writes nothing.
- **Autosave** writes the document within ``autosave_delay_s`` of the first edit not yet saved (not
  after a quiet spell: a long drag still gets saved), atomically (`write_bytes_atomic`: a temporary file,
  then a rename), so a crash leaves either the old file or the new one.
- **Backup.** Before the session first replaces bytes on disk that it did not write itself (the file as
  it was when the session opened it, or a version another program wrote that ``save(force=True)``
  overwrites), it copies them to ``MODEL.json.bak`` (atomically too). So the backup holds the file from
  before this editing session, and a broken file that a fixed document replaces is kept there.
- **Another program's changes are not overwritten.** If the file on disk is neither what the session
  read nor what it last wrote, autosave refuses (a ``save-failed`` event, `save_error`) until the user
  chooses: ``save(force=True)`` (the other version goes to the backup) or ``reload``.
"""

from __future__ import annotations

import enum
import hashlib
import logging
import math
import os
import re
import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath, PureWindowsPath
from typing import Any, Literal, overload

from twofold.errors import FileFormatError, ModelError, TwofoldError
from twofold.evaluate.pose import evaluator_for
from twofold.io.atomic import write_bytes_atomic
from twofold.io.files import read_input
from twofold.io.jsonfile import (
    FORMAT,
    VERSION,
    check_document,
    document_from_model,
    dumps,
    checked_model_from_document,
    model_from_document,
    parse_json,
)
from twofold.model.core import Model, Stroke

__all__ = [
    "AUTOSAVE_DELAY_S", "UNDO_LIMIT", "BadRequest", "BooleanCheck", "Change", "Conflict", "EditorSession",
    "InvalidDocument", "NotFound", "NotLoaded", "PathRefused", "SessionError", "StaleRevision", "apply_ops", "backup_path",
    "check_boolean", "inside_folder", "new_document", "parse_pointer", "shared_with",
]

log = logging.getLogger("twofold.editor")

Document = dict[str, Any]
Problem = tuple[str, str]
State = Literal["ok", "new", "invalid"]
Event = dict[str, Any]

#: seconds from the first unsaved edit to its autosave
AUTOSAVE_DELAY_S = 0.5
#: changes kept for undo (older ones are forgotten)
UNDO_LIMIT = 200
#: compiled models kept for recent documents, so that undo and redo right after an edit need no compile
MODEL_CACHE_SIZE = 4


class SessionError(TwofoldError):
    """A request the session refuses; ``status`` is the HTTP status the editor's API answers with.

    ``problems`` lists (JSON pointer, message) pairs where a place is known; ``extra`` holds more fields of
    the error's JSON (the current ``revision`` of a stale edit, …).
    """

    status = 400

    def __init__(self, message: str, problems: Sequence[Problem] = (), **extra: Any) -> None:
        super().__init__(message)
        self.message = message
        self.problems = [(str(p), str(m)) for p, m in problems]
        self.extra = extra


class BadRequest(SessionError):
    """A request that is malformed: a missing or mistyped field, an unknown operation."""

    status = 400


class PathRefused(SessionError):
    """A file path outside the model's folder (``..``, absolute, a symlink leading out), or a protected file."""

    status = 403


class NotFound(SessionError):
    """Something named that does not exist (a stroke id, a file to import)."""

    status = 404


class StaleRevision(SessionError):
    """A change made against a revision that is no longer the current one; ``extra['revision']`` is."""

    status = 409


class NotLoaded(SessionError):
    """A request that needs a valid model while the file failed to load."""

    status = 409


class Conflict(SessionError):
    """A change that would lose data: overwriting a file, a version on disk written by another program."""

    status = 409


class InvalidDocument(SessionError):
    """A document (or an operation on it) that breaks the format's rules; nothing was changed."""

    status = 422


# --- reading JSON fields -------------------------------------------------------------------------------

class _Missing(enum.Enum):
    """The default of a required field."""

    MISSING = enum.auto()


_MISSING = _Missing.MISSING


@overload
def json_number(obj: Mapping[str, Any], key: str, default: float | _Missing = ..., where: str = "") -> float: ...
@overload
def json_number(obj: Mapping[str, Any], key: str, default: None, where: str = "") -> float | None: ...
def json_number(obj: Mapping[str, Any], key: str, default: float | None | _Missing = _MISSING,
                where: str = "") -> float | None:
    """``obj[key]`` as a finite float (a bool is not a number); `BadRequest` naming ``where/key`` else.

    Absent (or null), it is ``default``; without a default the field is required.
    """
    ptr = f"{where}/{key}"
    if key not in obj or obj[key] is None:
        if default is _MISSING:
            raise BadRequest(f"missing field {key!r}: expected a number", [(ptr, "missing required field")])
        return default
    v = obj[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise BadRequest(f"field {key!r}: expected a finite number, found {v!r}", [(ptr, "expected a number")])
    return float(v)


@overload
def json_int(obj: Mapping[str, Any], key: str, default: int | _Missing = ..., where: str = "",
             low: int | None = None, high: int | None = None) -> int: ...
@overload
def json_int(obj: Mapping[str, Any], key: str, default: None, where: str = "",
             low: int | None = None, high: int | None = None) -> int | None: ...
def json_int(obj: Mapping[str, Any], key: str, default: int | None | _Missing = _MISSING, where: str = "",
             low: int | None = None, high: int | None = None) -> int | None:
    """``obj[key]`` as an int within ``low..high``; `BadRequest` else (absent: as `json_number`)."""
    ptr = f"{where}/{key}"
    if key not in obj or obj[key] is None:
        if default is _MISSING:
            raise BadRequest(f"missing field {key!r}: expected a whole number", [(ptr, "missing required field")])
        return default
    v = obj[key]
    if isinstance(v, float) and v.is_integer():
        v = int(v)
    if isinstance(v, bool) or not isinstance(v, int):
        raise BadRequest(f"field {key!r}: expected a whole number, found {v!r}", [(ptr, "expected a whole number")])
    if (low is not None and v < low) or (high is not None and v > high):
        raise BadRequest(f"field {key!r}: {v} is out of range {low}..{high}", [(ptr, f"expected {low}..{high}")])
    return v


@overload
def json_str(obj: Mapping[str, Any], key: str, default: str | _Missing = ..., where: str = "") -> str: ...
@overload
def json_str(obj: Mapping[str, Any], key: str, default: None, where: str = "") -> str | None: ...
def json_str(obj: Mapping[str, Any], key: str, default: str | None | _Missing = _MISSING,
             where: str = "") -> str | None:
    """``obj[key]`` as a string; `BadRequest` else (absent: as `json_number`)."""
    ptr = f"{where}/{key}"
    if key not in obj or obj[key] is None:
        if default is _MISSING:
            raise BadRequest(f"missing field {key!r}: expected a string", [(ptr, "missing required field")])
        return default
    v = obj[key]
    if not isinstance(v, str):
        raise BadRequest(f"field {key!r}: expected a string, found {type(v).__name__}", [(ptr, "expected a string")])
    return v


def json_bool(obj: Mapping[str, Any], key: str, default: bool = False, where: str = "") -> bool:
    """``obj[key]`` as a bool (``default`` when absent); `BadRequest` else."""
    v = obj.get(key, default)
    if v is None:
        return default
    if not isinstance(v, bool):
        raise BadRequest(f"field {key!r}: expected true or false, found {v!r}", [(f"{where}/{key}", "expected a boolean")])
    return v


def json_pair(obj: Mapping[str, Any], key: str, default: tuple[float, float], where: str = "") -> tuple[float, float]:
    """``obj[key]`` as two finite numbers ``[a, b]``; `BadRequest` else."""
    v = obj.get(key)
    if v is None:
        return default
    if (not isinstance(v, list) or len(v) != 2
            or any(isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) for x in v)):
        raise BadRequest(f"field {key!r}: expected two numbers [a, b], found {v!r}", [(f"{where}/{key}", "expected [a, b]")])
    return float(v[0]), float(v[1])


# --- files inside the model's folder --------------------------------------------------------------------

def backup_path(model_path: Path) -> Path:
    """Where the backup of ``model_path`` is kept: ``MODEL.json.bak`` beside it."""
    return model_path.with_name(model_path.name + ".bak")


def inside_folder(folder: Path, relative: Any, where: str = "/path") -> Path:
    """The file ``relative`` names inside ``folder``, resolved; `PathRefused` if it could lead outside.

    Refused: an absolute path (POSIX or Windows, with a drive), any ``..`` part, and a path whose symlinks
    (resolved) lead outside the folder. A backslash counts as a separator, so ``..\\x`` is ``../x``.
    """
    if not isinstance(relative, str) or not relative.strip():
        raise BadRequest("expected a file path relative to the model's folder", [(where, "expected a relative path")])
    if "\x00" in relative:
        raise PathRefused("a path cannot hold a NUL character", [(where, "NUL in path")])
    as_posix = relative.replace("\\", "/")
    win = PureWindowsPath(relative)
    pure = PurePosixPath(as_posix)
    if pure.is_absolute() or win.is_absolute() or win.drive:
        raise PathRefused(f"{relative!r}: an absolute path; give a path relative to the model's folder",
                          [(where, "absolute path")])
    if ".." in pure.parts:
        raise PathRefused(f"{relative!r}: '..' is not allowed; only files inside the model's folder",
                          [(where, "'..' in path")])
    root = folder.resolve()
    target = (root / pure).resolve()
    if not target.is_relative_to(root) or target == root:
        # only a symlink gets here: the parts above cannot climb out by themselves
        raise PathRefused(f"{relative!r}: leads outside the model's folder (through a symlink)",
                          [(where, "outside the model's folder")])
    return target


def folder_message(message: str, folder: Path) -> str:
    """``message`` with the folder's own path taken out of file names (the page knows the folder)."""
    for prefix in sorted({str(folder.resolve()), str(folder.absolute())}, key=len, reverse=True):
        message = message.replace(prefix + os.sep, "")
    return message


# --- JSON pointers and edit operations ------------------------------------------------------------------

_BAD_ESCAPE = re.compile(r"~(?![01])")
_INDEX = re.compile(r"0|[1-9][0-9]*")


def parse_pointer(ptr: Any, where: str = "/path") -> list[str]:
    """The tokens of a JSON pointer (RFC 6901): ``""`` is the root, ``/a/b~1c`` is ``["a", "b/c"]``."""
    if not isinstance(ptr, str):
        raise BadRequest(f"{where}: expected a JSON pointer string, found {ptr!r}", [(where, "expected a JSON pointer")])
    if ptr == "":
        return []
    if not ptr.startswith("/") or _BAD_ESCAPE.search(ptr):
        raise BadRequest(f"{where}: {ptr!r} is not a JSON pointer (it starts with '/'; '~' is '~0' or '~1')",
                         [(where, "not a JSON pointer")])
    return [t.replace("~1", "/").replace("~0", "~") for t in ptr[1:].split("/")]


def _pointer(tokens: Sequence[str]) -> str:
    return "".join("/" + t.replace("~", "~0").replace("/", "~1") for t in tokens)


def _index(container: list[Any], token: str, ptr: str, allow_end: bool) -> int:
    if allow_end and token == "-":
        return len(container)
    if not _INDEX.fullmatch(token):
        raise InvalidDocument(f"{ptr}: {token!r} is not an array index", [(ptr, "not an array index")])
    i = int(token)
    if i > len(container) or (i == len(container) and not allow_end):
        raise InvalidDocument(f"{ptr}: index {i} is past the end of an array of {len(container)}",
                              [(ptr, f"no element {i} (the array has {len(container)})")])
    return i


def _child(node: Any, token: str, ptr: str) -> Any:
    if isinstance(node, dict):
        if token not in node:
            raise InvalidDocument(f"{ptr}: no member {token!r}", [(ptr, f"no member {token!r}")])
        return node[token]
    if isinstance(node, list):
        return node[_index(node, token, ptr, allow_end=False)]
    raise InvalidDocument(f"{ptr}: not inside an object or array", [(ptr, "the parent is not an object or array")])


def _get(doc: Any, tokens: Sequence[str]) -> Any:
    node = doc
    for k, token in enumerate(tokens):
        node = _child(node, token, _pointer(tokens[:k + 1]))
    return node


def _edited(node: Any, tokens: Sequence[str], change: Callable[[Any, str, str], None], depth: int = 0) -> Any:
    """A copy of ``node`` with ``change(parent_copy, last_token, pointer)`` applied at ``tokens``.

    Only the containers along the path are copied: everything else is shared with ``node``, which is left
    as it was (documents are immutable once committed).
    """
    ptr = _pointer(tokens[:depth + 1])
    if not isinstance(node, (dict, list)):
        raise InvalidDocument(f"{ptr}: not inside an object or array", [(ptr, "the parent is not an object or array")])
    copy: Any = dict(node) if isinstance(node, dict) else list(node)
    token = tokens[depth]
    if depth == len(tokens) - 1:
        change(copy, token, ptr)
        return copy
    inner = _edited(_child(node, token, ptr), tokens, change, depth + 1)
    if isinstance(copy, dict):
        copy[token] = inner
    else:
        copy[_index(copy, token, ptr, allow_end=False)] = inner
    return copy


def _add(doc: Any, tokens: Sequence[str], value: Any) -> Any:
    if not tokens:
        return value

    def change(parent: Any, token: str, ptr: str) -> None:
        if isinstance(parent, dict):
            parent[token] = value
        else:
            parent.insert(_index(parent, token, ptr, allow_end=True), value)

    return _edited(doc, tokens, change)


def _remove(doc: Any, tokens: Sequence[str]) -> Any:
    if not tokens:
        raise InvalidDocument("the whole document cannot be removed", [("", "cannot remove the root")])

    def change(parent: Any, token: str, ptr: str) -> None:
        if isinstance(parent, dict):
            if token not in parent:
                raise InvalidDocument(f"{ptr}: no member {token!r}", [(ptr, f"no member {token!r}")])
            del parent[token]
        else:
            del parent[_index(parent, token, ptr, allow_end=False)]

    return _edited(doc, tokens, change)


def _replace(doc: Any, tokens: Sequence[str], value: Any) -> Any:
    if not tokens:
        return value

    def change(parent: Any, token: str, ptr: str) -> None:
        if isinstance(parent, dict):
            if token not in parent:
                raise InvalidDocument(f"{ptr}: no member {token!r} to replace", [(ptr, f"no member {token!r}")])
            parent[token] = value
        else:
            parent[_index(parent, token, ptr, allow_end=False)] = value

    return _edited(doc, tokens, change)


def _json_equal(a: Any, b: Any) -> bool:
    """Equality of JSON values, where ``true`` is not ``1`` (Python's ``==`` says it is)."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_json_equal(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_json_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b
    return type(a) is type(b) and a == b


def shared_with(new: Any, old: Any) -> Any:
    """``new``, with every part equal to the same part of ``old`` taken from ``old`` (the same object).

    A whole document put by a tab then costs the undo history only what changed. Array elements that are
    objects with an ``"id"`` are matched by id (a stroke inserted does not unshare the strokes after it),
    others by position.
    """
    if isinstance(new, dict) and isinstance(old, dict):
        out = {k: shared_with(v, old[k]) if k in old else v for k, v in new.items()}
        if out.keys() == old.keys() and all(out[k] is old[k] for k in out):
            return old
        return out
    if isinstance(new, list) and isinstance(old, list):
        by_id = {o["id"]: o for o in old if isinstance(o, dict) and isinstance(o.get("id"), str)}
        items = []
        for i, v in enumerate(new):
            if isinstance(v, dict) and isinstance(v.get("id"), str) and v["id"] in by_id:
                items.append(shared_with(v, by_id[v["id"]]))
            else:
                items.append(shared_with(v, old[i]) if i < len(old) else v)
        if len(items) == len(old) and all(a is b for a, b in zip(items, old)):
            return old
        return items
    return old if _json_equal(new, old) else new


#: the operations `apply_ops` takes
OPS = ("add", "remove", "replace", "move", "copy", "test", "deform")


def apply_ops(doc: Document, ops: Any, validated: Callable[[Document], Model]) -> Document:
    """``doc`` with the operations ``ops`` applied in order; ``doc`` itself is not changed.

    The operations are JSON Patch's (RFC 6902: ``add``, ``remove``, ``replace``, ``move``, ``copy``,
    ``test``) plus ``deform``, the control-point group tool of `twofold.edit.deform` (which makes or
    replaces the touched strokes' keys at the view). ``validated`` builds the model of a document (for
    ``deform``, which needs the document as it is at that point to be valid). Raises `BadRequest` for a
    malformed operation and `InvalidDocument` for one that cannot be applied (its place as the problem).
    """
    if not isinstance(ops, list):
        raise BadRequest("field 'ops': expected an array of operations", [("/ops", "expected an array")])
    for i, op in enumerate(ops):
        where = f"/ops/{i}"
        if not isinstance(op, dict):
            raise BadRequest(f"{where}: expected an operation object", [(where, "expected an object")])
        name = op.get("op")
        if name not in OPS:
            raise BadRequest(f"{where}: unknown op {name!r} (expected one of: {', '.join(OPS)})",
                             [(f"{where}/op", "unknown operation")])
        try:
            doc = _apply_one(doc, op, name, where, validated)
        except InvalidDocument as e:
            raise InvalidDocument(f"operation {i} ({name} {op.get('path', '')}): {e.message}", e.problems,
                                  op=i) from None
    return doc


def _apply_one(doc: Any, op: dict[str, Any], name: str, where: str,
               validated: Callable[[Document], Model]) -> Any:
    if name == "deform":
        return _deform(doc, op, where, validated)
    tokens = parse_pointer(op.get("path"), f"{where}/path")
    if name in ("add", "replace", "test") and "value" not in op:
        raise BadRequest(f"{where}: a {name} operation needs a 'value'", [(f"{where}/value", "missing required field")])
    if name == "add":
        return _add(doc, tokens, op["value"])
    if name == "remove":
        return _remove(doc, tokens)
    if name == "replace":
        return _replace(doc, tokens, op["value"])
    if name == "test":
        if not _json_equal(_get(doc, tokens), op["value"]):
            ptr = _pointer(tokens)
            raise InvalidDocument(f"{ptr}: test failed: the value differs", [(ptr, "test failed")])
        return doc
    source = parse_pointer(op.get("from"), f"{where}/from")
    value = _get(doc, source)
    if name == "move":
        if tokens[:len(source)] == source and len(tokens) > len(source):
            raise InvalidDocument(f"{_pointer(tokens)}: cannot move a value into itself",
                                  [(_pointer(tokens), "inside the value moved")])
        return _add(_remove(doc, source), tokens, value)
    return _add(doc, tokens, value)  # copy: shared, which is safe because documents are never mutated


def _deform(doc: Any, op: dict[str, Any], where: str, validated: Callable[[Document], Model]) -> Any:
    from twofold.edit.deform import PointGroup, Selection, deform

    yaw = json_number(op, "yaw", where=where)
    pitch = json_number(op, "pitch", where=where)
    t = json_number(op, "time", 0.0, where=where)
    points = op.get("points")
    if not isinstance(points, dict) or not points:
        raise BadRequest(f"{where}/points: expected an object {{stroke id: [point indices]}}",
                         [(f"{where}/points", "expected {stroke id: [indices]}")])
    selection: dict[str, tuple[int, ...]] = {}
    for sid, indices in points.items():
        if not isinstance(indices, list) or any(isinstance(i, bool) or not isinstance(i, int) for i in indices):
            raise BadRequest(f"{where}/points/{sid}: expected an array of point indices",
                             [(f"{where}/points/{sid}", "expected whole numbers")])
        selection[sid] = tuple(indices)
    group = PointGroup(Selection(selection), json_pair(op, "pivot", (0.0, 0.0), where),
                       json_pair(op, "translate", (0.0, 0.0), where), json_number(op, "rotate_deg", 0.0, where=where),
                       json_pair(op, "scale", (1.0, 1.0), where))
    model = validated(doc)
    try:
        moved = deform(model, group, yaw, pitch, t)
    except TwofoldError as e:
        raise InvalidDocument(str(e), [(f"{where}/points", str(e))]) from None
    # only the touched strokes' keys are taken from the library's document, so the rest of the file keeps
    # its form (fields left out, key order) exactly as it was
    fresh = document_from_model(moved)["strokes"]
    strokes = list(doc["strokes"])
    for i, s in enumerate(strokes):
        if s["id"] in selection:
            strokes[i] = {**s, "keys": fresh[i]["keys"]}
    return {**doc, "strokes": strokes}


# --- Boolean expressions, checked while they are typed ----------------------------------------------------

@dataclass(frozen=True)
class BooleanCheck:
    """What `check_boolean` finds: problems as (1-based column, message), and the strokes the names refer to."""

    problems: list[tuple[int, str]]
    refers_to: list[str]

    @property
    def ok(self) -> bool:
        return not self.problems


def check_boolean(doc: Document, stroke: str, text: str) -> BooleanCheck:
    """Check ``text`` as the Boolean expression of stroke ``stroke`` of ``doc`` (not changed).

    The library's own parser (`twofold.evaluate.boolean.parse_expression`) finds syntax errors with their
    column; each name must refer to one stroke (`resolve_name`); and the expression, with the others of
    the document, must form no cycle. Quick enough to run on every key press: nothing is compiled.
    Raises `NotFound` for an unknown stroke id.
    """
    from twofold.evaluate.boolean import BooleanSyntaxError, names, parse_expression, resolve_name
    from twofold.evaluate.graphs import find_cycle

    strokes = doc.get("strokes", [])
    ids = {s["id"]: i for i, s in enumerate(strokes)}
    if stroke not in ids:
        raise NotFound(f"no stroke has the id {stroke!r}", [("/stroke", f"no stroke has the id {stroke!r}")])
    me = ids[stroke]
    try:
        tree = parse_expression(text)
    except BooleanSyntaxError as e:
        return BooleanCheck([(e.column, e.detail)], [])
    by_name: dict[str, list[int]] = {}
    for i, s in enumerate(strokes):
        if isinstance(s.get("name"), str):
            by_name.setdefault(s["name"], []).append(i)
    problems: list[tuple[int, str]] = []
    refers: list[int] = []
    for n in names(tree):
        hit = resolve_name(n.name, ids, by_name)
        if isinstance(hit, str):
            problems.append((n.column, hit))
        elif hit not in refers:
            refers.append(hit)
    if problems:
        return BooleanCheck(problems, [strokes[i]["id"] for i in refers])
    # the uses of every other stroke's expression as the document has them (they were checked when committed)
    uses: dict[int, list[tuple[int, int]]] = {me: [(j, me) for j in refers if j != me]}
    for i, s in enumerate(strokes):
        if i == me or not isinstance(s.get("boolean"), str):
            continue
        try:
            other = parse_expression(s["boolean"])
        except BooleanSyntaxError:
            continue
        for n in names(other):
            hit = resolve_name(n.name, ids, by_name)
            if not isinstance(hit, str) and hit != i:
                uses.setdefault(i, []).append((hit, i))
    loop = find_cycle(uses)
    if loop:
        chain = " -> ".join(repr(strokes[i]["id"]) for i in [*loop, loop[0]])
        problems.append((1, f"Boolean expressions would form a cycle: {chain}"))
    return BooleanCheck(problems, [strokes[i]["id"] for i in refers])


# --- the session ----------------------------------------------------------------------------------------

def new_document(name: str | None = None) -> Document:
    """The document of a new, empty model (the library's defaults written out), named ``name``."""
    doc = document_from_model(model_from_document({"format": FORMAT, "version": VERSION, "strokes": []}))
    if name:
        doc["metadata"] = {**doc["metadata"], "name": name}
    return doc


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@dataclass(frozen=True)
class Change:
    """What a committed (or, with ``dry_run``, checked) change gives back."""

    revision: int
    label: str | None
    can_undo: bool
    can_redo: bool
    committed: bool = True


@dataclass(frozen=True)
class Snapshot:
    """The session as the page sees it (`EditorSession.snapshot`)."""

    revision: int
    state: State
    document: Document | None
    problems: list[Problem]
    #: the file's text when it failed to load (so that it can be shown and fixed), else None
    text: str | None
    saved_revision: int | None
    save_error: str | None
    undo: list[str | None]
    redo: list[str | None]
    warnings: list[str] = field(default_factory=list)


class EditorSession:
    """The model file open in the editor.

    Parameters
    ----------
    path : Path
        The model file. It need not exist: the session then holds a new empty model, and the file is
        created by the first autosave after the first edit.
    autosave_delay_s : float
        Seconds from the first unsaved edit to its autosave (an edit waits at most this long).
    undo_limit : int
        Changes kept for undo.

    Thread-safe: the HTTP handlers call it from several threads, the autosaver from its own.
    """

    def __init__(self, path: str | Path, *, autosave_delay_s: float = AUTOSAVE_DELAY_S,
                 undo_limit: int = UNDO_LIMIT) -> None:
        if not math.isfinite(autosave_delay_s) or autosave_delay_s < 0:
            raise TwofoldError(f"autosave_delay_s must be a finite number >= 0, got {autosave_delay_s!r}")
        self.path = Path(path).absolute()
        self.folder = self.path.parent
        if not self.folder.is_dir():
            raise TwofoldError(f"{self.path}: its folder {self.folder} does not exist")
        self.backup = backup_path(self.path)
        self.autosave_delay_s = float(autosave_delay_s)
        self._undo_limit = undo_limit
        self._lock = threading.RLock()
        self._cond = threading.Condition(self._lock)
        self._save_lock = threading.Lock()
        self._listeners: list[Callable[[Event], None]] = []
        self._models: OrderedDict[int, tuple[Document, Model]] = OrderedDict()
        self._strokes: dict[int, tuple[dict[str, Any], Stroke]] = {}
        self._past: list[tuple[Document, str | None]] = []
        self._future: list[tuple[Document, str | None]] = []
        self._revision = 0
        self._due: float | None = None
        self._closed = False
        self._save_error: str | None = None
        #: hashes of the bytes on disk this session may replace without asking: what it read, what it wrote
        self._read_sha: str | None = None
        self._written_sha: str | None = None
        self._load()
        self._worker = threading.Thread(target=self._autosave_loop, name=f"twofold autosave {self.path.name}",
                                        daemon=True)
        self._worker.start()

    # -- loading --

    def _load(self) -> None:
        self._text: str | None = None
        self._problems: list[Problem] = []
        self._doc: Document | None
        if not self.path.exists() and not self.path.is_symlink():
            self._state: State = "new"
            self._doc = new_document(self.path.stem)
            self._saved_revision: int | None = None
            return
        self._saved_revision = None
        doc, problems, text, sha = self._read_disk()
        self._read_sha = sha
        if problems:
            self._state, self._doc, self._problems, self._text = "invalid", doc, problems, text
            return
        assert doc is not None
        self._state, self._doc, self._saved_revision = "ok", doc, 0

    def _read_disk(self) -> tuple[Document | None, list[Problem], str | None, str | None]:
        """(document or None, problems, text, sha256 of the bytes) of the file on disk, checked."""
        name = self.path.name
        try:
            raw = read_input(self.path, "a model file")
        except FileFormatError as e:
            return None, [("", folder_message(str(e), self.folder))], None, None
        sha = _sha(raw)
        text = raw.decode("utf-8", errors="replace")
        try:
            parsed = parse_json(raw.decode("utf-8-sig"), name)
        except UnicodeDecodeError as e:
            return None, [("", f"{name}: byte {e.start}: not UTF-8 text, so not a twofold JSON file")], text, sha
        except FileFormatError as e:
            return None, [("", str(e))], text, sha
        except ModelError as e:
            return None, e.problems, text, sha
        problems = check_document(parsed)
        if not problems:
            try:
                self._model_for(parsed)
            except InvalidDocument as e:
                problems = e.problems
        return parsed, problems, text, sha

    # -- reading --

    @property
    def revision(self) -> int:
        """The current revision (0 when opened, one more after each change)."""
        with self._lock:
            return self._revision

    @property
    def state(self) -> State:
        """``ok`` (a valid document), ``new`` (no file yet) or ``invalid`` (the file failed to load)."""
        with self._lock:
            return self._state

    def snapshot(self) -> Snapshot:
        """The document, its revision, load problems, save state and undo labels, at one instant."""
        with self._lock:
            doc, state = self._doc, self._state
            fields = (self._revision, state, doc, list(self._problems), self._text, self._saved_revision,
                      self._save_error, [label for _, label in reversed(self._past)],
                      [label for _, label in reversed(self._future)])
        # the evaluator's warnings, outside the lock: a document undone to may need compiling first
        warnings = list(evaluator_for(self._model_for(doc)).warnings) if state != "invalid" and doc is not None else []
        return Snapshot(*fields, warnings=warnings)

    def current(self) -> tuple[int, Document, Model]:
        """(revision, document, model) now; `NotLoaded` while the file has not loaded."""
        with self._lock:
            self._check_loaded()
            rev, doc = self._revision, self._doc
        assert doc is not None
        return rev, doc, self._model_for(doc)

    def _check_loaded(self) -> None:
        if self._state == "invalid":
            raise NotLoaded(f"{self.path.name} failed to load: fix it first (put a whole valid document)",
                            self._problems, revision=self._revision)

    def _model_for(self, doc: Document) -> Model:
        """The model of a valid document, cached per document object; `InvalidDocument` if it is not valid."""
        key = id(doc)
        with self._lock:
            hit = self._models.get(key)
            if hit is not None and hit[0] is doc:
                self._models.move_to_end(key)
                return hit[1]
        problems = check_document(doc)
        if problems:
            raise InvalidDocument(f"the document has {len(problems)} problem{'s' if len(problems) > 1 else ''}",
                                  problems)
        try:
            # strokes the last documents share with this one are not built (nor compiled) again
            model = checked_model_from_document(doc, self._known_stroke)
            evaluator_for(model)  # compiling finds what the schema cannot: rules of posing, bones
        except ModelError as e:
            raise InvalidDocument(str(e), e.problems or [("", str(e))]) from None
        except TwofoldError as e:
            raise InvalidDocument(str(e), [("", str(e))]) from None
        with self._lock:
            self._models[key] = (doc, model)
            while len(self._models) > MODEL_CACHE_SIZE:
                self._models.popitem(last=False)
            # the strokes of the models kept, by their documents: the next version's unchanged ones
            self._strokes = {id(sd): (sd, st) for d, m in self._models.values()
                             for sd, st in zip(d.get("strokes", []), m.strokes, strict=False)}
        return model

    def _known_stroke(self, stroke_doc: dict[str, Any]) -> Stroke | None:
        """The stroke built from this very stroke document by a model kept, if any."""
        hit = self._strokes.get(id(stroke_doc))
        return hit[1] if hit is not None and hit[0] is stroke_doc else None

    # -- changing --

    def _check_base(self, base_revision: Any) -> None:
        if isinstance(base_revision, bool) or not isinstance(base_revision, int):
            raise BadRequest("field 'base_revision': expected the revision the change was made against",
                             [("/base_revision", "expected a whole number")], revision=self._revision)
        if base_revision != self._revision:
            raise StaleRevision(f"the document changed (revision {self._revision}, this change was made against "
                                f"{base_revision}): reload it and make the change again", revision=self._revision)
        if self._closed:
            raise Conflict("the editor is shutting down; the change was not made", revision=self._revision)

    def _commit(self, base_revision: Any, make: Callable[[Document | None], Document], label: str | None,
                *, dry_run: bool = False, fixing: bool = False) -> Change:
        """Check the base revision, make the new document (outside the lock), validate it, commit it."""
        with self._lock:
            self._check_base(base_revision)
            if not fixing:
                self._check_loaded()
            rev0, doc0, was = self._revision, self._doc, self._state
        doc = make(doc0)
        if not isinstance(doc, dict):
            raise InvalidDocument("the document must be a JSON object", [("", "expected an object")])
        self._model_for(doc)
        with self._lock:
            if self._revision != rev0:  # another change was committed while this one was checked
                raise StaleRevision(f"the document changed meanwhile (revision {self._revision}): reload it and "
                                    "make the change again", revision=self._revision)
            if dry_run:
                return Change(rev0, label, bool(self._past), bool(self._future), committed=False)
            if was == "invalid":
                # the broken file is not a state to undo into; its bytes stay in the backup
                self._past.clear()
                self._problems, self._text = [], None
            elif doc0 is not None:
                self._past.append((doc0, label))
                del self._past[:-self._undo_limit]
            self._future.clear()
            self._doc, self._state = doc, "ok"
            self._revision += 1
            self._schedule_save()
            change = Change(self._revision, label, bool(self._past), bool(self._future))
        self._emit({"type": "revision", "revision": change.revision, "label": label})
        return change

    def replace(self, base_revision: Any, document: Any, label: str | None = None, *, dry_run: bool = False) -> Change:
        """Put a whole document in place of the current one (also the way to fix a file that failed to load)."""
        if not isinstance(document, dict):
            raise InvalidDocument("field 'document': expected a JSON object with \"format\": \"twofold\"",
                                  [("", "expected an object")])
        return self._commit(base_revision, lambda old: document if old is None else shared_with(document, old),
                            label, dry_run=dry_run, fixing=True)

    def apply(self, base_revision: Any, ops: Any, label: str | None = None, *, dry_run: bool = False) -> Change:
        """Apply edit operations (see `apply_ops`) as one change: all of them or none."""
        def make(doc: Document | None) -> Document:
            assert doc is not None
            return apply_ops(doc, ops, self._model_for)

        return self._commit(base_revision, make, label, dry_run=dry_run)

    def undo(self, base_revision: Any) -> Change:
        """Go back one change (a new revision); `Conflict` when there is nothing to undo."""
        return self._step(base_revision, self._past, self._future, "undo")

    def redo(self, base_revision: Any) -> Change:
        """Make the last undone change again (a new revision); `Conflict` when there is nothing to redo."""
        return self._step(base_revision, self._future, self._past, "redo")

    def _step(self, base_revision: Any, source: list[tuple[Document, str | None]],
              target: list[tuple[Document, str | None]], what: str) -> Change:
        with self._lock:
            self._check_base(base_revision)
            self._check_loaded()
            if not source:
                raise Conflict(f"nothing to {what}", revision=self._revision)
            doc, label = source.pop()
            assert self._doc is not None
            target.append((self._doc, label))
            self._doc, self._state = doc, "ok"
            self._revision += 1
            self._schedule_save()
            change = Change(self._revision, label, bool(self._past), bool(self._future))
        self._emit({"type": "revision", "revision": change.revision, "label": f"{what} {label or ''}".strip()})
        return change

    def reload(self, base_revision: Any) -> Change:
        """Take the file on disk as the document (a new revision, undoable): after another program changed it."""
        with self._lock:
            self._check_base(base_revision)
        doc, problems, _, sha = self._read_disk()
        if problems or doc is None:
            raise InvalidDocument(f"{self.path.name} on disk does not load; the document was not changed",
                                  problems)
        with self._save_lock:
            change = self._commit(base_revision, lambda _: doc, "reload from disk", fixing=True)
            with self._lock:
                # what is on disk is now this revision: nothing to save, and the file is ours to replace
                self._written_sha, self._read_sha = sha, None
                self._saved_revision, self._save_error = change.revision, None
                if self._revision == change.revision:
                    self._due = None
        return change

    # -- saving --

    def _schedule_save(self) -> None:
        # a fixed deadline from the first unsaved edit, not a debounce: edits that keep coming are saved too
        if self._due is None:
            self._due = time.monotonic() + self.autosave_delay_s
            self._cond.notify_all()

    def _autosave_loop(self) -> None:
        while True:
            with self._cond:
                while not self._closed and (self._due is None or time.monotonic() < self._due):
                    self._cond.wait(None if self._due is None else max(0.0, self._due - time.monotonic()))
                if self._closed:
                    return
            self._save(force=False, explicit=False)

    def save(self, force: bool = False) -> int | None:
        """Write the document now if it has unsaved changes; returns the revision on disk.

        ``force`` overwrites a version that another program wrote (it goes to the backup). Raises
        `Conflict` for such a version without ``force``, `NotLoaded` while the file failed to load.
        """
        with self._lock:
            self._check_loaded()
        self._save(force=force, explicit=True)
        with self._lock:
            return self._saved_revision

    def _save(self, force: bool, explicit: bool) -> None:
        with self._save_lock:
            with self._lock:
                self._due = None
                if self._state != "ok" or self._saved_revision == self._revision:
                    return
                doc, rev = self._doc, self._revision
            data = dumps(doc).encode("utf-8")
            try:
                self._write(data, force)
            except (OSError, TwofoldError) as e:
                message = e.message if isinstance(e, SessionError) else folder_message(
                    f"{self.path.name} could not be saved: {e}", self.folder)
                with self._lock:
                    self._save_error = message
                log.warning("%s", message)
                self._emit({"type": "save-failed", "revision": rev, "error": message})
                if explicit:
                    if isinstance(e, SessionError):
                        raise
                    raise Conflict(message, revision=rev) from None
                return
            with self._lock:
                self._saved_revision, self._save_error = rev, None
        self._emit({"type": "saved", "revision": rev})

    def _write(self, data: bytes, force: bool) -> None:
        try:
            on_disk: bytes | None = self.path.read_bytes()
        except FileNotFoundError:
            on_disk = None
        if on_disk is not None:
            sha = _sha(on_disk)
            if sha not in (self._read_sha, self._written_sha) and not force:
                raise Conflict(f"{self.path.name} was changed on disk by another program: not overwritten. "
                               "Save with force to keep this version (the other goes to the backup), or "
                               "reload the file", revision=self._revision)
            if sha != self._written_sha:
                # bytes this session did not write are kept before they are replaced
                write_bytes_atomic(self.backup, on_disk)
        write_bytes_atomic(self.path, data)
        self._written_sha, self._read_sha = _sha(data), None

    def close(self) -> None:
        """Stop the autosaver after writing any unsaved change. Later changes are refused."""
        with self._cond:
            if self._closed:
                return
            self._closed = True
            self._cond.notify_all()
        self._worker.join()
        self._save(force=False, explicit=False)

    # -- events --

    def subscribe(self, listener: Callable[[Event], None]) -> Callable[[], None]:
        """Call ``listener(event)`` on each event (from any thread); returns the function that unsubscribes.

        Events: ``{"type": "revision", "revision", "label"}`` after a change, ``{"type": "saved",
        "revision"}`` after a write, ``{"type": "save-failed", "revision", "error"}``.
        """
        with self._lock:
            self._listeners.append(listener)

        def unsubscribe() -> None:
            with self._lock:
                if listener in self._listeners:
                    self._listeners.remove(listener)

        return unsubscribe

    def _emit(self, event: Event) -> None:
        with self._lock:
            listeners = list(self._listeners)
        for listener in listeners:
            try:
                listener(event)
            except Exception:  # a broken listener (a closed socket) must not stop an edit or a save
                log.exception("editor event listener failed")
