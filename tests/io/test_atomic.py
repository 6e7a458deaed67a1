"""Atomic writes: the target is either the old file or the complete new one, never half-written."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from twofold.errors import OutputError, TwofoldError
from twofold.io.atomic import atomic_path, check_output_folder, write_bytes_atomic, write_text_atomic


def test_write_text_atomic_writes_utf8(tmp_path: Path) -> None:
    path = tmp_path / "a.txt"
    write_text_atomic(path, "grüß 猫\n")
    assert path.read_bytes() == "grüß 猫\n".encode()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_write_bytes_atomic_replaces(tmp_path: Path) -> None:
    path = tmp_path / "b.bin"
    write_bytes_atomic(path, b"old")
    write_bytes_atomic(path, b"new")
    assert path.read_bytes() == b"new"


def test_an_error_inside_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    path = tmp_path / "c.mp4"
    path.write_bytes(b"old")
    with pytest.raises(RuntimeError, match="encoder died"):
        with atomic_path(path) as tmp:
            assert tmp.parent == tmp_path and tmp != path
            assert tmp.suffix == ".mp4"  # encoders pick their format from the name
            tmp.write_bytes(b"half")
            raise RuntimeError("encoder died")
    assert path.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.mp4"]


def test_a_failing_rename_leaves_no_temporary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "d.json"
    path.write_text("old")

    def refuse(src: object, dst: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(PermissionError):
        write_text_atomic(path, "new")
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.json"]


def test_a_missing_folder_is_a_clear_error(tmp_path: Path) -> None:
    target = tmp_path / "no" / "such" / "e.json"
    with pytest.raises(OutputError) as info:
        write_text_atomic(target, "x")
    assert isinstance(info.value, TwofoldError)
    assert str(tmp_path / "no" / "such") in str(info.value)
    assert not (tmp_path / "no").exists()


def test_check_output_folder_accepts_a_bare_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert check_output_folder("f.json") == Path("f.json")
    write_text_atomic("f.json", "ok")
    assert (tmp_path / "f.json").read_text() == "ok"
