"""Batch jobs: outputs equal to the one-by-one commands, in any number of processes or on a Dask cluster;
failures reported while the rest completes; re-runs skip what is up to date; bad jobs named at their place."""

from __future__ import annotations

import json
import socket
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from twofold.batch import BatchError, load_job, run_batch
from twofold.cli import main
from twofold.io.jsonfile import load
from twofold.render.video import write_animation
from twofold.samples import sample_path
from twofold.turntable import turntable


def write_job(folder: Path, outputs: list[dict[str, Any]], **extra: Any) -> Path:
    path = folder / "job.json"
    path.write_text(json.dumps({"format": "twofold-batch", "version": 1, "outputs": outputs, **extra}), "utf-8")
    return path


def folder_pixels(folder: Path) -> list[np.ndarray]:
    out = []
    for p in sorted(folder.glob("frame_*.png")):
        with Image.open(p) as im:
            out.append(np.asarray(im))
    return out


def apng_pixels(path: Path) -> list[np.ndarray]:
    out = []
    with Image.open(path) as im:
        for i in range(im.n_frames):
            im.seek(i)
            out.append(np.asarray(im.convert("RGBA")))
    return out


#: one output of each kind, small enough to render in seconds
OUTPUTS: list[dict[str, Any]] = [
    {"kind": "turntable", "model": "head", "output": "head/", "frames": 24, "size": 64},
    {"kind": "turntable", "model": "rocket", "output": "rocket.apng", "frames": 10, "size": 48, "transparent": True},
    {"kind": "sprites", "model": "house", "output": "house.png", "yaws": 8, "pitches": [0, 30], "size": 48},
    {"kind": "scene", "scene": "house-flyby", "output": "flyby/", "size": 48, "fps": 3},
    {"kind": "sheet", "sheet": "orange", "output": "orange.apng", "size": 48, "fps": 4},
]


def outputs_of(folder: Path) -> dict[str, Any]:
    """Everything the job wrote, decoded: PNG folders and APNGs as pixels, the atlas and its JSON as is."""
    with Image.open(folder / "house.png") as im:
        atlas = np.asarray(im)
    return {"head": folder_pixels(folder / "head"), "rocket": apng_pixels(folder / "rocket.apng"),
            "atlas": atlas, "atlas_json": json.loads((folder / "house.json").read_text("utf-8")),
            "flyby": folder_pixels(folder / "flyby"), "orange": apng_pixels(folder / "orange.apng")}


def assert_same(a: dict[str, Any], b: dict[str, Any]) -> None:
    assert a.keys() == b.keys()
    for key in a:
        if isinstance(a[key], list):
            assert len(a[key]) == len(b[key]) > 0, key
            for x, y in zip(a[key], b[key], strict=True):
                np.testing.assert_array_equal(x, y, err_msg=key)
        elif isinstance(a[key], np.ndarray):
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)
        else:
            assert a[key] == b[key], key


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("serial")
    result = run_batch(load_job(write_job(folder, OUTPUTS)), workers=1)
    assert not result.failed and len(result.done) == len(OUTPUTS)
    return outputs_of(folder)


def test_turntable_equals_the_turntable_command(tmp_path: Path, serial_run: dict[str, Any]) -> None:
    # frames rendered in chunks keep the depth order the previous frame gives, as one long run does
    write_animation(turntable(load(sample_path("head")), frames=24, pitch=10.0), f"{tmp_path}/", size=64)
    direct = folder_pixels(tmp_path)
    assert len(direct) == 24
    for x, y in zip(direct, serial_run["head"], strict=True):
        np.testing.assert_array_equal(x, y)


def test_two_processes_give_the_same_outputs(tmp_path: Path, serial_run: dict[str, Any]) -> None:
    result = run_batch(load_job(write_job(tmp_path, OUTPUTS)), workers=2)
    assert not result.failed
    assert_same(outputs_of(tmp_path), serial_run)


def test_dask_local_cluster_gives_the_same_outputs(tmp_path: Path, serial_run: dict[str, Any]) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                                  dashboard_address=None) as cluster:
        # through the command line, as a user would: --scheduler ADDRESS
        assert main(["batch", str(write_job(tmp_path, OUTPUTS)), "--scheduler", cluster.scheduler_address,
                     "--workers", "2", "--no-progress"]) == 0
    assert_same(outputs_of(tmp_path), serial_run)


def test_rerun_skips_what_is_up_to_date(tmp_path: Path) -> None:
    model = tmp_path / "head.json"
    model.write_bytes(sample_path("head").read_bytes())
    outputs = [{"kind": "turntable", "model": "head.json", "output": "a.apng", "frames": 4, "size": 32},
               {"kind": "sprites", "model": "head.json", "output": "s.png", "yaws": 4, "size": 32}]
    job = write_job(tmp_path, outputs)
    assert len(run_batch(load_job(job)).done) == 2
    stamp = (tmp_path / "a.apng").stat().st_mtime_ns
    again = run_batch(load_job(job))
    assert len(again.skipped) == 2 and not again.done
    assert (tmp_path / "a.apng").stat().st_mtime_ns == stamp
    # a changed setting renders that output again; the other stays
    outputs[0]["frames"] = 5
    changed = run_batch(load_job(write_job(tmp_path, outputs)))
    assert [i.output for i, _ in changed.done] == [str(tmp_path / "a.apng")] and len(changed.skipped) == 1
    # a changed input renders both; a missing output renders it again
    model.write_text(model.read_text("utf-8").replace('"head"', '"head2"', 1), "utf-8")
    assert len(run_batch(load_job(job)).done) == 2
    (tmp_path / "s.json").unlink()
    assert [Path(i.output).name for i, _ in run_batch(load_job(job)).done] == ["s.png"]


def test_a_failed_item_is_reported_and_the_rest_completes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "empty.json").write_text('{"format": "twofold", "version": 1, "strokes": []}', "utf-8")
    (tmp_path / "broken.json").write_text('{"format": "twofold", "version": 1, "strokes": [{"id": 3}]}', "utf-8")
    job = write_job(tmp_path, [
        {"kind": "turntable", "model": "empty.json", "output": "empty.apng", "frames": 4},
        {"kind": "turntable", "model": "broken.json", "output": "broken.apng", "frames": 4},
        {"kind": "turntable", "model": "head", "output": "ok.apng", "frames": 4, "size": 32},
        {"kind": "sprites", "model": "empty.json", "output": "empty.png"},
    ])
    assert main(["batch", str(job), "--workers", "2", "--no-progress"]) == 1
    out, err = capsys.readouterr()
    assert "FAILED /outputs/0 (empty.apng): " in out and "no strokes" in out
    assert "FAILED /outputs/1 (broken.apng): " in out and "/strokes/0/id" in out
    assert "FAILED /outputs/3 (empty.png): " in out
    assert "wrote " in out and "1 written, 0 up to date, 3 failed" in err and "Traceback" not in out + err
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [".ok.apng.twofold-batch.json", "broken.json", "empty.json", "job.json", "ok.apng"]


def test_command_line_inputs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["batch", "head", "rocket", "--kind", "turntable", "-o", str(tmp_path), "--frames", "6",
                 "--size", "40", "--suffix", ".apng", "--transparent", "--no-progress"]) == 0
    for name in ("head", "rocket"):
        frames = apng_pixels(tmp_path / f"{name}.apng")
        assert len(frames) == 6 and frames[0].shape == (40, 40, 4) and frames[0][0, 0, 3] == 0
    assert "2 written" in capsys.readouterr().err


@pytest.mark.parametrize(("doc", "where"), [
    ({"format": "twofold-batch", "version": 1, "outputs": [{"kind": "turntable", "model": "head", "output": "a.avi"}]},
     "/outputs/0/output: |a.avi: unknown animation kind '.avi'"),
    ({"format": "twofold-batch", "version": 1, "outputs": [{"kind": "turntable", "model": "head", "output": "a.gif",
                                                            "size": 0}]},
     "/outputs/0/size: 0 is out of range (minimum 1)"),
    ({"format": "twofold-batch", "version": 1, "outputs": [{"kind": "video", "model": "head", "output": "a.gif"}]},
     "/outputs/0/kind: expected one of 'turntable', 'sprites', 'scene', 'sheet'"),
    ({"format": "twofold-batch", "version": 1, "outputs": [{"kind": "sprites", "model": "nosuch", "output": "a.png"}]},
     "/outputs/0/model: 'nosuch': no such file, nor a bundled model"),
    ({"format": "twofold-batch", "version": 1, "outputs": [{"kind": "scene", "model": "head", "output": "a.gif"}]},
     "/outputs/0/model: a scene output reads a 'scene', not a 'model'"),
    ({"format": "twofold-batch", "version": 1, "outputs": [
        {"kind": "turntable", "model": "head", "output": "a.gif"}, {"kind": "sheet", "sheet": "orange", "output": "a.gif"}]},
     "/outputs/1/output: "),
    ({"format": "twofold-batch", "version": 2, "outputs": []}, "/version: version 2 is newer"),
])
def test_bad_job_names_the_place(tmp_path: Path, capsys: pytest.CaptureFixture[str], doc: dict[str, Any],
                                 where: str) -> None:
    job = tmp_path / "job.json"
    job.write_text(json.dumps(doc), "utf-8")
    with pytest.raises(BatchError, match="job.json: "):
        load_job(job)
    assert main(["batch", str(job), "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert all(part in err for part in where.split("|")) and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["job.json"]


def test_job_that_is_not_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    job = tmp_path / "job.json"
    job.write_text('{"format": "twofold-batch",\n "outputs": [}', "utf-8")
    assert main(["batch", str(job)]) == 1
    err = capsys.readouterr().err
    assert "line 2, column" in err and "not valid JSON" in err and "Traceback" not in err


def test_unreachable_scheduler_fails_in_seconds(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("distributed")
    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    job = write_job(tmp_path, [{"kind": "turntable", "model": "head", "output": "a.gif", "frames": 2}])
    t0 = time.monotonic()
    assert main(["batch", str(job), "--scheduler", f"tcp://127.0.0.1:{port}", "--no-progress"]) == 1
    assert time.monotonic() - t0 < 20
    err = capsys.readouterr().err
    assert f"scheduler tcp://127.0.0.1:{port}: no answer within 5 s" in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["job.json"]


def test_scheduler_without_dask_says_how_to_install(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if it were not installed
    job = write_job(tmp_path, [{"kind": "turntable", "model": "head", "output": "a.gif", "frames": 2}])
    assert main(["batch", str(job), "--scheduler", "tcp://127.0.0.1:8786"]) == 1
    assert "pip install 'twofold[dask]'" in capsys.readouterr().err


def test_a_wrong_start_order_is_mended(tmp_path: Path, serial_run: dict[str, Any],
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    import twofold.batch as batch

    # no warm-up: every chunk but the first starts from a plain depth sort, not the order the frames
    # before it leave; those chunks are rendered again from the right order
    monkeypatch.setattr(batch, "WARMUP", 0)
    mended: list[int] = []
    real = batch.render_chunk

    def counting(chunk: batch.Chunk) -> batch.ChunkResult:
        if not chunk.guess and chunk.start > 0:
            mended.append(chunk.start)
        return real(chunk)

    monkeypatch.setattr(batch, "render_chunk", counting)
    with ThreadPoolExecutor(max_workers=2) as pool:
        result = run_batch(load_job(write_job(tmp_path, OUTPUTS[:1] + OUTPUTS[3:4])), workers=2, executor=pool)
    assert not result.failed and mended
    for key in ("head", "flyby"):
        got = folder_pixels(tmp_path / key)
        assert len(got) == len(serial_run[key])
        for x, y in zip(got, serial_run[key], strict=True):
            np.testing.assert_array_equal(x, y)
