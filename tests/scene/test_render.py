"""Rendering scenes: view angles from orientations and cameras, placement and size, order by distance, the
frame of the whole scene, and end to end to GIF, MP4 and PNG files."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from twofold.errors import RenderError
from twofold.frame import Frame
from twofold.render.raster import write_png
from twofold.render.svg import write_svg
from twofold.scene import (
    Camera,
    Scene,
    SceneError,
    SceneRenderer,
    Track,
    canvas_size,
    load_scene,
    render_scene_frames,
    scene_frame,
    write_scene,
)

from conftest import BALL_RADIUS, look_from, make_scene


def one_view(scene: Scene, time: float = 0.0) -> tuple[float, float, float]:
    views, _ = SceneRenderer(scene).views(time)
    assert len(views) == 1
    v = views[0]
    return v.yaw_deg, v.pitch_deg, v.roll_deg


def around(yaw_deg: float, pitch_deg: float, distance: float = 500.0) -> tuple[float, float, float]:
    """The position, seen from the origin, that sees an unturned object at view (yaw, pitch)."""
    a, b = math.radians(yaw_deg), math.radians(pitch_deg)
    # the camera's direction is the third row of R = Rx(pitch)·Ry(yaw): (−cos p sin y, sin p, cos p cos y)
    return (-distance * math.cos(b) * math.sin(a), distance * math.sin(b), distance * math.cos(b) * math.cos(a))


# ------------------------------------------------------------------------------------------ view angles


def test_an_object_turned_30_about_the_vertical_seen_from_its_front_poses_at_yaw_30() -> None:
    scene = make_scene([("ball", (0, 0, 0), (30, 0, 0), 1.0)], look_from((0, 0, 500)))
    assert np.allclose(one_view(scene), (30.0, 0.0, 0.0), atol=1e-9)


@pytest.mark.parametrize(("yaw", "pitch"), [(45.0, 0.0), (-45.0, 0.0), (0.0, -30.0), (0.0, 30.0),
                                            (120.0, -20.0), (-150.0, 60.0)])
def test_a_camera_around_an_unturned_object_sees_the_view_of_its_place(yaw: float, pitch: float) -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from(around(yaw, pitch)))
    assert np.allclose(one_view(scene), (yaw, pitch, 0.0), atol=1e-9)


def test_a_camera_on_the_objects_right_sees_negative_yaw() -> None:
    # world +x is the right of the front view: from there the object shows its right side, turned away
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((500, 0, 0)))
    assert np.allclose(one_view(scene), (-90.0, 0.0, 0.0), atol=1e-9)


def test_object_yaw_and_camera_height_compose_into_one_view() -> None:
    scene = make_scene([("ball", (0, 0, 0), (30, 0, 0), 1.0)], look_from(around(0.0, -30.0)))
    assert np.allclose(one_view(scene), (30.0, -30.0, 0.0), atol=1e-9)


def test_object_pitch_and_roll_seen_from_the_front() -> None:
    tilted = make_scene([("ball", (0, 0, 0), (0, 20, 0), 1.0)], look_from((0, 0, 500)))
    assert np.allclose(one_view(tilted), (0.0, 20.0, 0.0), atol=1e-9)  # its front up: seen from below
    rolled = make_scene([("ball", (0, 0, 0), (0, 0, 15), 1.0)], look_from((0, 0, 500)))
    assert np.allclose(one_view(rolled), (0.0, 0.0, 15.0), atol=1e-9)


def test_pitch_of_a_turned_object_is_its_own_not_the_worlds() -> None:
    # yaw 90 then pitch 30 about its own x axis: from the front camera its front points right and up,
    # which is the view yaw 90 rolled: not a view from below
    scene = make_scene([("ball", (0, 0, 0), (90, 30, 0), 1.0)], look_from((0, 0, 500)))
    yaw, pitch, roll = one_view(scene)
    assert yaw == pytest.approx(90.0) and pitch == pytest.approx(0.0, abs=1e-9) and roll == pytest.approx(-30.0)


def test_camera_roll_is_image_roll() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500), roll=10.0))
    assert np.allclose(one_view(scene), (0.0, 0.0, 10.0), atol=1e-9)


def test_a_camera_orientation_is_the_view_it_gives_an_unturned_object() -> None:
    cam = Camera(Track.constant((0, 0, 0)), orientation=Track.constant((40.0, -25.0, 5.0)))
    # put the object on the camera's axis, 500 in front
    from twofold.scene.camera import view_matrix

    ahead = view_matrix(40.0, -25.0, 5.0).T @ np.array([0.0, 0.0, -500.0])
    scene = make_scene([("ball", tuple(ahead), (0, 0, 0), 1.0)], cam)
    assert np.allclose(one_view(scene), (40.0, -25.0, 5.0), atol=1e-9)


def test_perspective_sees_an_object_off_to_the_side_along_its_line_of_sight() -> None:
    # the camera looks straight ahead (−z); the object is 45° to its left, so the camera sees its right
    # side (x > 0): as from a camera on its right, yaw −45
    cam = Camera(Track.constant((0, 0, 0)))
    scene = make_scene([("ball", (-300, 0, -300), (0, 0, 0), 1.0)], cam)
    assert np.allclose(one_view(scene), (-45.0, 0.0, 0.0), atol=1e-9)
    # and the same from a camera turned to face it
    turned = Camera(Track.constant((0, 0, 0)), orientation=Track.constant((-45.0, 0.0, 0.0)))
    views, _ = SceneRenderer(make_scene([("ball", (-300, 0, -300), (0, 0, 0), 1.0)], turned)).views(0.0)
    assert np.allclose((views[0].yaw_deg, views[0].pitch_deg, views[0].roll_deg), (-45.0, 0.0, 0.0), atol=1e-9)
    assert np.allclose(views[0].screen_xy, (80.0, 60.0))  # now in the middle of the picture


def test_turning_a_perspective_camera_in_place_moves_objects_but_never_turns_them() -> None:
    views = []
    for pan in (-20.0, 0.0, 15.0):
        cam = Camera(Track.constant((0, 0, 0)), orientation=Track.constant((pan, 0.0, 0.0)))
        v, _ = SceneRenderer(make_scene([("ball", (-100, 0, -400), (10, 0, 0), 1.0)], cam)).views(0.0)
        views.append(v[0])
    assert all(np.allclose((v.yaw_deg, v.pitch_deg, v.roll_deg), (views[0].yaw_deg, views[0].pitch_deg,
                                                                 views[0].roll_deg), atol=1e-9) for v in views)
    assert len({round(v.screen_xy[0], 3) for v in views}) == 3


def test_orthographic_views_do_not_depend_on_where_the_object_is() -> None:
    cam = look_from((0, 0, 1000), projection="orthographic")
    scene = make_scene([("a", (0, 0, 0), (20, 0, 0), 1.0), ("b", (400, -200, -300), (20, 0, 0), 1.0)], cam)
    views, _ = SceneRenderer(scene).views(0.0)
    assert len(views) == 2
    for v in views:
        assert np.allclose((v.yaw_deg, v.pitch_deg, v.roll_deg), (20.0, 0.0, 0.0), atol=1e-9)


# ------------------------------------------------------------------------------ placement, size, order


def test_an_object_at_the_look_at_point_is_drawn_at_the_canvas_centre_at_focal_over_depth() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 2.0)], look_from((0, 0, 400), fov=90.0))
    frame = scene_frame(scene, time=0.0)
    ball = frame.drawable("ball/ball")
    focal = 60.0  # half the 120 px canvas height / tan 45°
    k = focal / 400.0 * 2.0
    assert np.allclose(ball.points.mean(axis=0), [80.0, 60.0], atol=1e-9)
    top = ball.points[:, 1].min()
    assert top == pytest.approx(60.0 - k * BALL_RADIUS)
    assert ball.style.stroke_width == pytest.approx(3.0 * k)  # line widths scale with the object


def test_doubling_the_distance_halves_the_drawn_size() -> None:
    def height(distance: float) -> float:
        f = scene_frame(make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, distance))), time=0)
        return float(np.ptp(f.drawable("ball/ball").points[:, 1]))

    assert height(600.0) == pytest.approx(height(300.0) / 2)


def test_orthographic_size_is_fixed_by_ortho_height() -> None:
    def height(distance: float) -> float:
        cam = look_from((0, 0, distance), projection="orthographic", ortho_height=240.0)
        f = scene_frame(make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], cam), time=0)
        return float(np.ptp(f.drawable("ball/ball").points[:, 1]))

    assert height(300.0) == pytest.approx(height(3000.0)) == pytest.approx(2 * BALL_RADIUS * 120 / 240)


def test_objects_are_painted_far_first_with_ids_prefixed_by_the_object() -> None:
    objects = [("mid", (0, 0, -200), (0, 0, 0), 1.0), ("near", (0, 0, 100), (0, 0, 0), 1.0),
               ("far", (0, 0, -700), (0, 0, 0), 1.0)]
    frame = scene_frame(make_scene(objects, look_from((0, 0, 400), (0, 0, -100))), time=0.0)
    assert frame.order == ["far/ball", "far/nose", "mid/ball", "mid/nose", "near/ball", "near/nose"]
    depths = [d.depth for d in frame.drawables]
    assert depths[0] < depths[2] < depths[4]  # larger is nearer
    assert len(set(frame.order)) == len(frame.order)


def test_equal_distances_keep_the_document_order() -> None:
    objects = [("left", (-100, 0, 0), (0, 0, 0), 1.0), ("right", (100, 0, 0), (0, 0, 0), 1.0)]
    frame = scene_frame(make_scene(objects, look_from((0, 0, 500))), time=0.0)
    assert [d.stroke_id.split("/")[0] for d in frame.drawables][::2] == ["left", "right"]


def test_orthographic_order_is_by_depth_along_the_axis_perspective_by_distance() -> None:
    # "side" is farther from the camera (1,140 against 800) but nearer along its axis (700 against 800)
    objects = [("ahead", (0, 0, 0), (0, 0, 0), 1.0), ("side", (900, 0, 100), (0, 0, 0), 1.0)]
    ortho = look_from((0, 0, 800), projection="orthographic")
    assert scene_frame(make_scene(objects, ortho), time=0.0).order[0] == "ahead/ball"
    persp = look_from((0, 0, 800))
    assert scene_frame(make_scene(objects, persp), time=0.0).order[0] == "side/ball"


def test_a_turned_object_shows_its_nose_on_the_side_it_turned_to() -> None:
    frame = scene_frame(make_scene([("ball", (0, 0, 0), (60, 0, 0), 1.0)], look_from((0, 0, 500))), time=0.0)
    nose, ball = frame.drawable("ball/nose"), frame.drawable("ball/ball")
    assert nose.points.mean(axis=0)[0] > ball.points.mean(axis=0)[0] + 10  # faces screen right
    assert frame.order == ["ball/ball", "ball/nose"]  # and is in front


def test_objects_behind_the_camera_are_not_drawn() -> None:
    objects = [("front", (0, 0, 0), (0, 0, 0), 1.0), ("behind", (0, 0, 900), (0, 0, 0), 1.0)]
    frame = scene_frame(make_scene(objects, look_from((0, 0, 500))), time=0.0)
    assert {d.stroke_id.split("/")[0] for d in frame.drawables} == {"front"}
    assert frame.warnings == ()


def test_model_time_maps_the_scene_time() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500)))
    obj = scene.objects[0]
    import dataclasses

    remapped = dataclasses.replace(obj, model_time=Track.of([(0.0, 10.0), (1.0, 30.0)]))
    scene = dataclasses.replace(scene, objects=(remapped,))
    views, _ = SceneRenderer(scene).views(0.5)
    assert views[0].model_time == pytest.approx(20.0)
    assert SceneRenderer(make_scene([("b", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500)))).views(0.25)[0][0] \
        .model_time == 0.25


def test_the_frame_is_on_the_scenes_canvas_and_renders() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500)))
    frame = scene_frame(scene, frame=3)
    assert isinstance(frame, Frame) and (frame.width, frame.height) == (160.0, 120.0)
    assert frame.time == pytest.approx(0.3) and frame.background == "#ffffff"
    assert 'data-stroke="ball/ball"' in frame.to_svg()
    rgba = frame.to_rgba(size=160)
    assert rgba.shape == (120, 160, 4)
    r, g, b = rgba[60, 80, :3]  # the nose is in the middle, in front of the ball
    assert b > 200 and r < 100


def test_sizes_keep_the_aspect_or_set_the_canvas() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500)))
    assert canvas_size(scene) == (160, 120) and canvas_size(scene, 320) == (320, 240)
    assert canvas_size(scene, (100, 100)) == (100, 100)
    small = scene_frame(scene, time=0, size=80).drawable("ball/ball").points
    big = scene_frame(scene, time=0).drawable("ball/ball").points
    assert np.allclose(small * 2, big)  # the same picture, half the pixels
    with pytest.raises(RenderError, match="size 0"):
        canvas_size(scene, 0)
    with pytest.raises(RenderError, match=r"size \(10, -1\)"):
        canvas_size(scene, (10, -1))


def test_scene_frame_needs_one_of_frame_and_time_and_a_frame_inside() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500)))
    with pytest.raises(RenderError, match="either frame"):
        scene_frame(scene)
    with pytest.raises(RenderError, match="either frame"):
        scene_frame(scene, frame=1, time=0.1)
    with pytest.raises(RenderError, match=r"frame 10: the scene has 10 frames at 10 fps \(0\.\.9\)"):
        scene_frame(scene, frame=10)
    assert scene_frame(scene, frame=19, fps=20).time == pytest.approx(0.95)


def test_frames_step_at_the_frame_rate_and_stop_before_the_end() -> None:
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], look_from((0, 0, 500)))
    times = [f.time for f in render_scene_frames(scene)]
    assert times == pytest.approx([i / 10 for i in range(10)])
    assert len(list(render_scene_frames(scene, fps=24))) == 24


# ------------------------------------------------------------------------------------ at render time


def test_a_camera_inside_an_object_at_an_unchecked_time_leaves_it_out_with_a_warning() -> None:
    # the camera flies through the ball between 0 and 1 s; frames at 10 fps see it at 0.5 s
    cam = Camera(Track.of([(0.0, (0, 0, 500)), (1.0, (0, 0, -500))]), look_at=Track.constant((0, -1000, -2000)))
    scene = make_scene([("ball", (0, 0, 0), (0, 0, 0), 1.0)], cam)
    frame = scene_frame(scene, time=0.5)
    assert frame.drawables == ()
    assert len(frame.warnings) == 1 and "object 'ball': the camera is inside it" in frame.warnings[0]


def test_a_camera_looking_at_itself_at_render_time_is_a_scene_error() -> None:
    cam = Camera(Track.of([(0.0, (0, 0, 500)), (1.0, (0, 0, 300))]), look_at=Track.constant((0, 0, 400)))
    scene = make_scene([("ball", (0, 0, -1000), (0, 0, 0), 1.0)], cam)
    with pytest.raises(SceneError, match=r"/camera/look_at: at time 0.5 s the camera looks at its own position"):
        scene_frame(scene, time=0.5)


# ------------------------------------------------------------------------------------------ end to end


@pytest.fixture
def turning_scene(write_scene_doc: Callable, scene_doc: Callable) -> Scene:
    doc = scene_doc()
    doc["output"] = {"width": 64, "height": 48, "fps": 8}
    doc["duration"] = 0.75
    doc["camera"]["position"] = {"interpolation": "smooth",
                                 "keys": [{"time": 0, "value": [-300, 0, 400], "easing": "in"},
                                          {"time": 0.75, "value": [300, -100, 400]}]}
    doc["objects"].append({"id": "spinner", "model": "ball.json", "position": [120, 0, -200],
                           "orientation": {"keys": [{"time": 0, "value": [0, 0, 0]},
                                                    {"time": 0.75, "value": [180, 0, 0]}]}})
    return load_scene(write_scene_doc(doc))


def test_render_scene_to_a_gif(turning_scene: Scene, tmp_path: Path) -> None:
    out = tmp_path / "scene.gif"
    assert write_scene(turning_scene, out) == 6
    frames = iio.imread(out, index=None)
    assert frames.shape[0] == 6 and frames.shape[1:3] == (48, 64)
    assert not np.array_equal(frames[0], frames[-1])


def test_render_scene_to_a_png_folder_and_an_mp4(turning_scene: Scene, tmp_path: Path) -> None:
    folder = tmp_path / "frames"
    assert write_scene(turning_scene, f"{folder}/", size=128) == 6
    files = sorted(p.name for p in folder.iterdir())
    assert files == [f"frame_{i:04d}.png" for i in range(6)]
    assert iio.imread(folder / "frame_0005.png").shape[:2] == (96, 128)
    mp4 = tmp_path / "scene.mp4"
    assert write_scene(turning_scene, mp4, fps=16) == 12
    assert mp4.stat().st_size > 0


def test_one_frame_to_png_and_svg(turning_scene: Scene, tmp_path: Path) -> None:
    frame = scene_frame(turning_scene, frame=2)
    write_png(frame, tmp_path / "f.png", size=int(max(frame.width, frame.height)))
    assert iio.imread(tmp_path / "f.png").shape[:2] == (48, 64)
    write_svg(frame, tmp_path / "f.svg")
    text = (tmp_path / "f.svg").read_text()
    assert 'data-stroke="spinner/nose"' in text and 'data-stroke="ball/ball"' in text


def test_an_unknown_output_kind_fails_before_rendering(turning_scene: Scene, tmp_path: Path) -> None:
    with pytest.raises(RenderError, match="unknown animation kind '.avi'"):
        write_scene(turning_scene, tmp_path / "a.avi")


def test_lines_of_varying_width_are_placed_and_scaled_with_their_object() -> None:
    from twofold.model.core import KeyDrawing, Model, Stroke, Style

    line = Stroke("line", (KeyDrawing(0, 0, [[-40, 0], [0, -10], [40, 0]], widths=[1.0, 6.0, 1.0]),
                           KeyDrawing(90, 0, [[-40, 0], [0, -10], [40, 0]], widths=[1.0, 6.0, 1.0])),
                  closed=False, style=Style(stroke="#000000"))
    model = Model((line,))
    alone = model.pose(0, 0).drawable("line")
    assert alone.line_outline is not None
    scene = make_scene([("a", (0, 0, 0), (0, 0, 0), 2.0)], look_from((0, 0, 400), fov=90.0), model=model)
    d = scene_frame(scene, time=0.0).drawable("a/line")
    k = 60.0 / 400.0 * 2.0
    centre = np.array([model.canvas.width / 2, model.canvas.height / 2])
    assert d.line_outline is not None
    assert np.allclose(d.line_outline, (alone.line_outline - centre) * k + [80.0, 60.0])
    assert np.allclose(d.points, (alone.points - centre) * k + [80.0, 60.0])
