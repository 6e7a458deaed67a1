"""The editor's session on disk: autosave timing, the backup, crashes at any moment, other programs' changes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from twofold.editor.session import Conflict, EditorSession, NotLoaded, backup_path
from twofold.io.jsonfile import load, loads, save
from twofold.model.core import Model

#: the autosave delay these tests run with: short, so that they are fast
DELAY_S = 0.15
#: what the issue promises: an edit is on disk within this long
PROMISE_S = 1.0


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    """The head model saved as ``head.json`` in a fresh folder."""
    path = tmp_path / "head.json"
    save(head_model, path)
    return path


@pytest.fixture
def session(model_file: Path):  # noqa: ANN201
    s = EditorSession(model_file, autosave_delay_s=DELAY_S)
    yield s
    s.close()


def rename(s: EditorSession, name: str) -> int:
    """Rename the first stroke (one edit); returns the new revision."""
    return s.apply(s.revision, [{"op": "add", "path": "/strokes/0/name", "value": name}], "rename").revision


def wait_for(predicate, timeout: float = 5.0) -> float:  # noqa: ANN001
    """Seconds until ``predicate()`` holds (fails the test after ``timeout``)."""
    start = time.monotonic()
    while not predicate():
        if time.monotonic() - start > timeout:
            pytest.fail(f"not true after {timeout} s")
        time.sleep(0.005)
    return time.monotonic() - start


def first_name(path: Path) -> str | None:
    return load(path).strokes[0].name


def test_an_edit_is_saved_within_the_delay_and_the_file_before_the_session_is_backed_up(
        session: EditorSession, model_file: Path) -> None:
    original = model_file.read_bytes()
    events: list[dict] = []
    session.subscribe(events.append)
    start = time.monotonic()
    rev = rename(session, "Left ear")
    # not yet written: the delay gathers the edits that follow into one write
    assert model_file.read_bytes() == original
    waited = time.monotonic() - start + wait_for(lambda: first_name(model_file) == "Left ear")
    assert DELAY_S * 0.9 <= waited < PROMISE_S
    assert backup_path(model_file).read_bytes() == original
    assert {"type": "saved", "revision": rev} in events
    assert session.snapshot().saved_revision == rev


def test_the_backup_keeps_the_version_from_before_the_session_not_the_last_autosave(
        session: EditorSession, model_file: Path) -> None:
    original = model_file.read_bytes()
    rename(session, "one")
    session.save()
    rename(session, "two")
    session.save()
    assert first_name(model_file) == "two"
    assert backup_path(model_file).read_bytes() == original


def test_edits_that_keep_coming_are_saved_without_waiting_for_a_pause(session: EditorSession, model_file: Path) -> None:
    # a debounce would wait for the drag to end; the deadline runs from the first unsaved edit instead
    lags = []
    start = time.monotonic()
    made: list[tuple[float, str]] = []
    while time.monotonic() - start < 0.8:
        name = f"drag {len(made)}"
        rename(session, name)
        made.append((time.monotonic(), name))
        on_disk = first_name(model_file)
        saved_at = next((t for t, n in made if n == on_disk), None)
        # the newest edit not yet on disk waits at most the delay (and a write)
        unsaved = [t for t, n in made if saved_at is None or t > saved_at]
        if unsaved:
            lags.append(time.monotonic() - unsaved[0])
        time.sleep(0.02)
    assert max(lags) < PROMISE_S
    assert any(first_name(model_file) == n for _, n in made)


def test_closing_writes_the_last_edits_at_once(model_file: Path) -> None:
    s = EditorSession(model_file, autosave_delay_s=60.0)
    rename(s, "closing")
    s.close()
    assert first_name(model_file) == "closing"
    with pytest.raises(Conflict):
        rename(s, "after close")


def test_the_file_on_disk_always_loads_whatever_moment_a_crash_comes(session: EditorSession, model_file: Path,
                                                                     rng: np.random.Generator) -> None:
    # what a crash leaves is whatever the disk holds at that instant: read it over and over while edits
    # and autosaves go on, and every read must be a whole model
    stop = threading.Event()
    seen: set[bytes] = set()
    reads = 0

    def crash_reader() -> None:
        nonlocal reads
        while not stop.is_set():
            seen.add(model_file.read_bytes())
            reads += 1
            time.sleep(0.0002)  # let the editing thread run: the GIL is shared

    reader = threading.Thread(target=crash_reader)
    reader.start()
    try:
        for k in range(12):
            x = float(rng.uniform(-5, 5))
            session.apply(session.revision, [{"op": "replace", "path": "/strokes/1/keys/0/points/0/0", "value": x},
                                             {"op": "add", "path": "/metadata/description", "value": f"edit {k}"}])
            time.sleep(float(rng.uniform(0.0, 0.08)))
        session.save()
    finally:
        stop.set()
        reader.join()
    assert reads > 100 and len(seen) > 2  # read often, and several saved versions were seen
    for data in seen:
        loads(data.decode("utf-8"))
    assert load(model_file).metadata.description == "edit 11"


def test_a_save_that_fails_midway_leaves_the_old_file_and_tells_the_tabs(session: EditorSession, model_file: Path,
                                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    original = model_file.read_bytes()
    events: list[dict] = []
    session.subscribe(events.append)

    def power_cut(fd: int) -> None:  # the temporary file was written but never made durable
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "fsync", power_cut)
    rev = rename(session, "lost?")
    wait_for(lambda: any(e["type"] == "save-failed" for e in events))
    assert model_file.read_bytes() == original
    assert not [p for p in model_file.parent.iterdir() if p.name.startswith(".head.json.")]  # no leftovers
    snap = session.snapshot()
    assert snap.saved_revision == 0 and "could not be saved" in (snap.save_error or "")
    monkeypatch.undo()
    session.save()
    assert first_name(model_file) == "lost?"
    assert session.snapshot().save_error is None and session.snapshot().saved_revision == rev


def test_another_programs_version_is_not_overwritten_until_the_user_says_so(session: EditorSession,
                                                                            model_file: Path) -> None:
    theirs = model_file.read_text("utf-8").replace('"format"', '"format"', 1)
    doc = json.loads(theirs)
    doc["metadata"]["description"] = "written by another program"
    model_file.write_text(json.dumps(doc), "utf-8")
    events: list[dict] = []
    session.subscribe(events.append)
    rename(session, "mine")
    wait_for(lambda: any(e["type"] == "save-failed" for e in events))
    assert load(model_file).metadata.description == "written by another program"
    assert "another program" in (session.snapshot().save_error or "")
    with pytest.raises(Conflict):
        session.save()
    session.save(force=True)
    assert first_name(model_file) == "mine"
    assert json.loads(backup_path(model_file).read_text("utf-8"))["metadata"]["description"] == \
        "written by another program"


def test_reload_takes_the_version_on_disk_as_a_new_revision_that_undo_reverts(session: EditorSession,
                                                                              model_file: Path) -> None:
    doc = json.loads(model_file.read_text("utf-8"))
    doc["strokes"][0]["name"] = "from disk"
    model_file.write_text(json.dumps(doc), "utf-8")
    change = session.reload(session.revision)
    assert change.revision == 1 and session.current()[1]["strokes"][0]["name"] == "from disk"
    assert session.snapshot().saved_revision == 1  # what is on disk is this revision already
    session.undo(1)
    session.save()  # the file is the session's to replace now: no conflict
    assert first_name(model_file) != "from disk"


def test_a_new_file_is_written_by_the_first_edit_only(tmp_path: Path) -> None:
    path = tmp_path / "new.json"
    s = EditorSession(path, autosave_delay_s=DELAY_S)
    try:
        assert s.state == "new" and s.current()[1]["strokes"] == []
        time.sleep(DELAY_S * 2)
        assert not path.exists()
        s.apply(0, [{"op": "add", "path": "/metadata/description", "value": "first edit"}])
        wait_for(path.exists)
        assert load(path).metadata.description == "first edit"
        assert load(path).metadata.name == "new"
        assert not backup_path(path).exists()
    finally:
        s.close()


def test_a_file_that_fails_to_load_is_never_replaced_until_a_valid_document_is_put(tmp_path: Path,
                                                                                   head_model: Model) -> None:
    path = tmp_path / "broken.json"
    broken = b'{"format": "twofold", "version": 1, "strokes": [ {"id": "a", }]}'
    path.write_bytes(broken)
    s = EditorSession(path, autosave_delay_s=DELAY_S)
    try:
        snap = s.snapshot()
        assert snap.state == "invalid" and snap.document is None and snap.text is not None
        assert "line 1" in snap.problems[0][1]
        with pytest.raises(NotLoaded):
            s.apply(0, [{"op": "add", "path": "/metadata", "value": {}}])
        with pytest.raises(NotLoaded):
            s.save()
        time.sleep(DELAY_S * 2)
        assert path.read_bytes() == broken
        from twofold.io.jsonfile import document_from_model

        s.replace(0, json.loads(json.dumps(document_from_model(head_model))), "fixed")
        s.save()
        assert load(path).strokes[0].id == head_model.strokes[0].id
        assert backup_path(path).read_bytes() == broken  # the broken file is kept, not lost
        assert s.snapshot().undo == []  # nothing to undo into: the broken file was never a document
    finally:
        s.close()
    assert path.read_bytes() != broken


CHILD = textwrap.dedent("""
    import sys, time
    from twofold.editor.session import EditorSession
    path, log = sys.argv[1], sys.argv[2]
    s = EditorSession(path, autosave_delay_s=0.5)
    with open(log, "w") as out:
        for n in range(100000):
            s.apply(s.revision, [{"op": "add", "path": "/metadata/description", "value": f"edit {n}"}])
            out.write(f"{n} {time.time()}\\n")
            out.flush()
            time.sleep(0.02)
""")


@pytest.mark.parametrize("wait_s", [0.15, 1.2], ids=["before-the-first-autosave", "after-several"])
def test_a_killed_server_loses_at_most_the_last_second_and_leaves_a_whole_file(model_file: Path, tmp_path: Path,
                                                                              wait_s: float) -> None:
    log = tmp_path / "edits.log"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(model_file), str(log)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        wait_for(lambda: log.exists() and len(log.read_text().splitlines()) > 5, timeout=30.0)
        time.sleep(wait_s)
        killed_at = time.time()
        child.send_signal(signal.SIGKILL)  # no clean-up, no last save: a crash
        child.wait(timeout=10)
    finally:
        if child.poll() is None:
            child.kill()
    model = load(model_file)  # a whole, valid model whatever moment the kill came
    description = model.metadata.description
    on_disk = int(description.split()[1]) if description else -1
    edits = [(int(n), float(t)) for n, t in (line.split() for line in log.read_text().splitlines() if " " in line)]
    older = [n for n, t in edits if t <= killed_at - PROMISE_S]
    assert not older or on_disk >= max(older), f"edit {max(older)} was made over a second before the kill, " \
                                                 f"but the file holds edit {on_disk}"
