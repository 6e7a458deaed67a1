"""The Rivers designer importer: small hand-written save files, refusals, and the Alien where it is present."""

from __future__ import annotations

import os
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from twofold.errors import FileFormatError
from twofold.io.jsonfile import load, model_problems, save
from twofold.io.rivers import WHOLE_VIEW_SPACE, RiversImport, import_rivers
from twofold.model.core import Model, Stroke, Timeline

FIXTURES = Path(__file__).parent / "fixtures" / "rivers"
ALIEN = Path(os.environ.get("TWOFOLD_SHARED", Path(__file__).resolve().parents[3] / "shared")) / "rivers" / "alien.xml"
STROKE = "/Cartoon03SaveData/billboards/BillboardData[1]/strokes/StrokeData[1]"


@pytest.fixture(scope="module")
def two_billboards() -> RiversImport:
    """Two billboards (the second not moving in 3D); a ball with keys of 6 and 4 handles at two times."""
    return import_rivers(FIXTURES / "two-billboards.xml")


@pytest.fixture(scope="module")
def references() -> RiversImport:
    """Strokes that name each other: Booleans, sameZOrder, overlap constraints, visibility polygons."""
    return import_rivers(FIXTURES / "references.xml")


@pytest.fixture(scope="module")
def unknowns() -> RiversImport:
    """One stroke carrying things twofold does not read."""
    return import_rivers(FIXTURES / "unknowns.xml")


def views(stroke: Stroke) -> list[tuple[float, float, float]]:
    return [(k.yaw_deg, k.pitch_deg, k.time) for k in stroke.keys]


# ---------------------------------------------------------------------------------------------------
# what each element becomes

def test_grid_steps_become_degrees(two_billboards: RiversImport) -> None:
    # grid ±4 × ±2: yaw = X·45°, pitch = Y·45°; Y −2 is the view from above, X 4 the back
    m = two_billboards.model
    assert views(m.stroke("ball"))[:3] == [(0, 0, 0), (90, 0, 0), (0, -90, 0)]
    assert views(m.stroke("hat")) == [(-90, 45, 0), (180, 90, 0)]


def test_num_frames_becomes_the_timeline_long_enough_for_the_last_key(two_billboards: RiversImport) -> None:
    # numFrames 10, keys at frames 0 and 5
    assert two_billboards.model.timeline == Timeline(10)
    assert import_rivers(FIXTURES / "references.xml").model.timeline is not None


@pytest.mark.skipif(not ALIEN.exists(), reason="the alien model is read from the shared folder")
def test_the_alien_timeline_holds_its_last_key_at_frame_numframes() -> None:
    # numFrames 19 and keys at frames 0, 9 and 19: frames 0 … 19
    assert import_rivers(ALIEN).model.timeline == Timeline(20)


def test_handles_are_pixels_as_drawn(two_billboards: RiversImport) -> None:
    # no flip, no scale, no shift: the designer's y runs down, its origin is the centre of rotation
    hat = two_billboards.model.stroke("hat")
    np.testing.assert_array_equal(hat.keys[0].points, [[-15, -50], [0, -80], [15, -50]])
    assert hat.curve == "spline"


def test_billboards_become_groups_and_still_billboards_have_no_anchor(two_billboards: RiversImport) -> None:
    m = two_billboards.model
    assert [(g.id, g.strokes) for g in m.groups] == [("group-1", ("ball", "stroke-7")), ("group-2", ("hat",))]
    assert [s.anchor for s in m.strokes] == ["auto", "auto", "none"]


def test_unnamed_strokes_get_their_id_number(two_billboards: RiversImport) -> None:
    s = two_billboards.model.strokes[1]
    assert (s.id, s.name) == ("stroke-7", None)


def test_colours(two_billboards: RiversImport) -> None:
    m = two_billboards.model
    ball, line, hat = m.stroke("ball").style, m.stroke("stroke-7").style, m.stroke("hat").style
    assert (ball.fill, ball.stroke, ball.stroke_width, ball.opacity) == ("#ff8000", "#000000", 3.0, 1.0)
    # fill alpha 0 is no fill; the one painted colour's alpha becomes the opacity
    assert (line.fill, line.stroke, line.stroke_width, line.opacity) == (None, "#0000ff", 2.0, 0.5)
    # different alphas cannot share an opacity: the translucent one keeps its alpha
    assert (hat.fill, hat.stroke, hat.opacity) == ("#33669940", "#000000", 1.0)


def test_derived_view_switches(two_billboards: RiversImport) -> None:
    m = two_billboards.model
    d = m.stroke("ball").derive
    assert (d.reverse, d.poles, d.symmetric) == (True, True, False)
    d = m.stroke("stroke-7").derive
    assert (d.reverse, d.poles, d.symmetric) == (False, False, True)


def test_frames_are_key_times(two_billboards: RiversImport) -> None:
    assert [k.time for k in two_billboards.model.stroke("ball").keys] == [0, 0, 0, 5]


def test_open_splines_and_sharp_handles(two_billboards: RiversImport) -> None:
    m = two_billboards.model
    line = m.stroke("stroke-7")
    assert line.closed is False and m.stroke("ball").closed is True
    assert np.asarray(line.keys[0].sharp).tolist() == [False, True, False]
    assert np.asarray(m.stroke("hat").keys[0].sharp).tolist() == [False, True, False]


def test_different_handle_counts_are_resampled_and_reported(two_billboards: RiversImport) -> None:
    ball = two_billboards.model.stroke("ball")
    assert two_billboards.resampled == ("ball",)
    assert {len(k.points) for k in ball.keys} == {6}
    # the 6-handle front key is where it was drawn; the 4-handle side key is now 6 handles on its curve
    assert np.abs(ball.keys[1].points).max() <= 41
    assert two_billboards.warnings == ()


def test_metadata_and_canvas(two_billboards: RiversImport) -> None:
    m = two_billboards.model
    assert m.metadata.name == "two-billboards"
    assert m.canvas.background == "#ffffff" and m.canvas.width == m.canvas.height


def test_canvas_holds_the_model_in_every_view(two_billboards: RiversImport) -> None:
    m = two_billboards.model
    for yaw in range(-180, 180, 20):
        for pitch in (-90, -50, -10, 30, 70, 90):
            for d in m.pose(yaw, pitch, time=2.5).drawables:
                assert d.points.min() >= 0 and d.points.max() <= m.canvas.width, (yaw, pitch, d.stroke_id)


def test_visibility_polygons_override_the_default(references: RiversImport) -> None:
    # grid ±10 × ±3: yaw = X·18°, pitch = Y·30°
    m = references.model
    arm, eye = m.stroke("arm"), m.stroke("eye")
    assert arm.visible is False and m.stroke("body").visible is True
    assert [r.visible for r in arm.visibility] == [True]
    np.testing.assert_array_equal(arm.visibility[0].region.points, [[-36, -30], [36, -30], [36, 30], [-36, 30]])
    assert eye.visible is True and [r.visible for r in eye.visibility] == [False]
    np.testing.assert_array_equal(eye.visibility[0].region.points, [[144, -90], [180, -90], [180, 90], [144, 90]])


def test_overlap_constraints_in_file_order(references: RiversImport) -> None:
    got = [(c.id, c.above, c.below, c.region.points.tolist()) for c in references.model.constraints]
    square = [[0, 0], [90, 0], [90, 30], [0, 30]]
    whole = [list(p) for p in WHOLE_VIEW_SPACE]
    assert got == [
        ("overlap-1.1", "body", "arm", square),  # overPolygons: body above arm
        ("overlap-1.2", "arm", "body", [[-180, 60], [180, 60], [180, 90], [-180, 90]]),  # underPolygons
        # overlap-2 names stroke ID 99: skipped with a warning
        ("overlap-3", "pupil", "eye", whole),  # defaultType Over, no polygons: everywhere
        # defaultType Under: the polygon first, so that where both hold it wins (a cycle drops the later)
        ("overlap-4.1", "star", "stroke-8", square),
        ("overlap-4.2", "stroke-8", "star", whole),
    ]
    assert any("OverlapConstraintData[2]: overlap constraint names ID 99 (no such stroke)" in w
               for w in references.warnings)


def test_boolean_names_become_ids(references: RiversImport) -> None:
    m = references.model
    assert m.stroke("body").boolean == "body + arm"
    # "dot" names two strokes (ids stroke-8, stroke-9): the first is used, with a warning; the id is quoted
    assert m.stroke("star").boolean == 'star - "stroke-8"'
    assert any("StrokeData[7]/booleanExp" in w and "2 strokes are named 'dot'" in w for w in references.warnings)
    # a name no stroke has: the expression is dropped, with a warning naming it
    assert m.stroke("stroke-11").boolean is None
    assert any("StrokeData[8]/booleanExp" in w and "'nobody'" in w and "not imported" in w
               for w in references.warnings)


def test_same_z_order_becomes_same_depth_as(references: RiversImport) -> None:
    m = references.model
    assert m.stroke("pupil").same_depth_as == "eye"
    assert m.stroke("stroke-11").same_depth_as is None
    assert any("StrokeData[8]/sameZOrder" in w and "'nobody'" in w for w in references.warnings)


def test_duplicate_names_get_id_numbers(references: RiversImport) -> None:
    m = references.model
    assert [(s.id, s.name) for s in m.strokes if s.name == "dot"] == [("stroke-8", "dot"), ("stroke-9", "dot")]


def test_cycles_are_broken_at_their_last_stroke(tmp_path: Path) -> None:
    text = (FIXTURES / "references.xml").read_text()
    text = text.replace("<name>arm</name>\n          <booleanExp />",
                        "<name>arm</name>\n          <booleanExp>arm + body</booleanExp>")
    text = text.replace("<name>eye</name>\n          <booleanExp />\n          <sameZOrder />",
                        "<name>eye</name>\n          <booleanExp />\n          <sameZOrder>pupil</sameZOrder>")
    result = import_rivers(write(tmp_path, "cycles.xml", text))
    m = result.model
    assert (m.stroke("body").boolean, m.stroke("arm").boolean) == ("body + arm", None)
    assert (m.stroke("eye").same_depth_as, m.stroke("pupil").same_depth_as) == ("pupil", None)
    assert any("StrokeData[2]/booleanExp" in w and "closes a cycle (body -> arm -> body)" in w for w in result.warnings)
    assert any("StrokeData[4]/sameZOrder" in w and "closes a cycle" in w for w in result.warnings)
    assert model_problems(m) == []


@pytest.mark.parametrize("fixture", ["two-billboards", "references", "unknowns"])
def test_models_are_valid_and_survive_a_save(fixture: str, tmp_path: Path) -> None:
    model = import_rivers(FIXTURES / f"{fixture}.xml").model
    assert model_problems(model) == []
    save(model, tmp_path / "m.json")
    assert load(tmp_path / "m.json") == model


# ---------------------------------------------------------------------------------------------------
# what is not carried over: warnings naming the element path

def test_unknown_elements_and_attributes_are_warnings_with_their_path(unknowns: RiversImport) -> None:
    w = unknowns.warnings
    assert f"{STROKE}/foo: unknown element <foo>, ignored" in w
    assert "/Cartoon03SaveData/cameraSpin: unknown element <cameraSpin>, ignored" in w
    assert (f"{STROKE}/frames/StrokeFrameData[1]/points/PointData[2]/spline/handles/Handle[1]/@tension: "
            "unknown attribute 'tension', ignored") in w
    assert any(x.startswith(f"{STROKE}/hysteresisBlocks: ") for x in w)
    assert any(x.startswith(f"{STROKE}/frames/StrokeFrameData[1]/hints: ") for x in w)
    assert any("spline mirroring Horizontal is not supported" in x for x in w)
    # and the stroke is there all the same
    assert [s.id for s in unknowns.model.strokes] == ["blob"]


def test_mirror_bottom_to_top_warns_once_where_it_would_add_views(unknowns: RiversImport,
                                                                  two_billboards: RiversImport) -> None:
    hits = [x for x in unknowns.warnings if "mirrorBottomToTop" in x]
    assert len(hits) == 1 and hits[0].startswith(f"{STROKE}/mirrorBottomToTop: stroke 'blob' (ID 1)")
    assert "(0°, -45°)" in hits[0]
    # the ball has it too, but its keys are on the equator and at a pole, where reverse and poles give the same
    assert not any("mirrorBottomToTop" in x for x in two_billboards.warnings)


def test_many_unknown_elements_are_counted_not_listed(tmp_path: Path) -> None:
    text = (FIXTURES / "unknowns.xml").read_text()
    text = text.replace("<cameraSpin>0.5</cameraSpin>", "<extra />" * 500)
    (tmp_path / "many.xml").write_text(text)
    w = import_rivers(tmp_path / "many.xml").warnings
    assert len(w) < 70
    assert any("more unknown elements or attributes, not listed" in x for x in w)


def test_removing_any_element_never_crashes(tmp_path: Path) -> None:
    # the first element of each kind removed in turn: the import either succeeds (with warnings) or says
    # what is missing
    source = FIXTURES / "two-billboards.xml"
    first: dict[str, int] = {}
    for i, (_, kind) in enumerate(_with_kinds(ET.parse(source).getroot())):
        first.setdefault(kind, i)
    outcomes = set()
    for kind, i in first.items():
        tree = ET.parse(source)
        parents = {c: p for p in tree.getroot().iter() for c in p}
        victim = list(_with_kinds(tree.getroot()))[i][0]
        parents[victim].remove(victim)
        path = tmp_path / "cut.xml"
        tree.write(path)
        try:
            result = import_rivers(path)
        except FileFormatError as e:
            assert "missing required element" in str(e), (kind, str(e))
            outcomes.add("error")
        else:
            assert model_problems(result.model) == [], kind
            outcomes.add("ok")
    assert len(first) > 30 and outcomes == {"ok", "error"}


def _with_kinds(root: ET.Element, kind: str = ""):  # noqa: ANN202
    """Every element below ``root`` with its tag path (no indices), in document order."""
    for child in root:
        k = f"{kind}/{child.tag}"
        yield child, k
        yield from _with_kinds(child, k)


# ---------------------------------------------------------------------------------------------------
# files that are refused

def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_malformed_xml_names_line_and_column(tmp_path: Path) -> None:
    path = write(tmp_path, "bad.xml", "<?xml version=\"1.0\"?>\n<Cartoon03SaveData>\n  <gridMax><X>1</X>\n"
                                      "</Cartoon03SaveData>\n")
    with pytest.raises(FileFormatError, match=r"bad\.xml: line 4, column 3: not well-formed XML: mismatched tag"):
        import_rivers(path)


def test_an_entity_bomb_is_refused_quickly(tmp_path: Path) -> None:
    lol = "".join(f'  <!ENTITY lol{i} "{"&lol%d;" % (i - 1) * 10}">\n' for i in range(1, 10))
    bomb = ('<?xml version="1.0"?>\n<!DOCTYPE Cartoon03SaveData [\n  <!ENTITY lol0 "lol">\n' + lol
            + ']>\n<Cartoon03SaveData><numFrames>&lol9;</numFrames></Cartoon03SaveData>\n')
    path = write(tmp_path, "bomb.xml", bomb)
    start = time.perf_counter()
    with pytest.raises(FileFormatError, match=r"bomb\.xml: refused: the file has a document type declaration"):
        import_rivers(path)
    assert time.perf_counter() - start < 1.0


def test_an_external_entity_is_refused(tmp_path: Path) -> None:
    path = write(tmp_path, "xxe.xml", '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
                                      "<Cartoon03SaveData><numFrames>&x;</numFrames></Cartoon03SaveData>\n")
    with pytest.raises(FileFormatError, match="refused"):
        import_rivers(path)


def test_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match=r"nothere\.xml: no such file"):
        import_rivers(tmp_path / "nothere.xml")


def test_a_folder(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="is a folder"):
        import_rivers(tmp_path)


def test_another_root_element(tmp_path: Path) -> None:
    path = write(tmp_path, "svg.xml", '<svg xmlns="http://www.w3.org/2000/svg"/>')
    with pytest.raises(FileFormatError, match=r"not a Rivers designer save file: the root element is "):
        import_rivers(path)


def test_a_bad_number_names_its_path(tmp_path: Path) -> None:
    text = (FIXTURES / "unknowns.xml").read_text().replace("<X>20</X><Y>0</Y>", "<X>twenty</X><Y>0</Y>", 1)
    with pytest.raises(FileFormatError, match=r"/Handle\[2\]/position/X: expected a number, found 'twenty'"):
        import_rivers(write(tmp_path, "nan.xml", text))


def test_a_repeated_stroke_id_is_refused(tmp_path: Path) -> None:
    text = (FIXTURES / "two-billboards.xml").read_text().replace("<ID>7</ID>", "<ID>3</ID>")
    with pytest.raises(FileFormatError, match=r"StrokeData\[2\]/ID: stroke ID 3 is already used by .*StrokeData\[1\]"):
        import_rivers(write(tmp_path, "dup.xml", text))


# ---------------------------------------------------------------------------------------------------
# the Alien, the paper's own model, read from the shared folder beside the project (never copied into it)

@pytest.fixture(scope="module")
def alien() -> RiversImport:
    if not ALIEN.exists():
        pytest.skip(f"the Alien ({ALIEN}) is not here: it is test data kept outside the project")
    return import_rivers(ALIEN)


def test_alien_counts(alien: RiversImport) -> None:
    m = alien.model
    assert len(m.strokes) == 32 and len(m.groups) == 25
    assert len({c.id.split(".")[0] for c in m.constraints if c.id}) == 9
    assert sorted(s.id for s in m.strokes if s.boolean) == ["lefthand", "righthand", "torso"]
    assert m.stroke("torso").boolean == "( torso + leftleg ) + rightleg"
    assert [m.stroke(p).same_depth_as for p in ("rightpupil", "centerpupil", "leftpupil")] == \
        ["righteye", "centereye", "lefteye"]
    assert sum(len(s.keys) for s in m.strokes) == 125


def test_alien_is_a_valid_model(alien: RiversImport) -> None:
    assert model_problems(alien.model) == []


def test_alien_warnings(alien: RiversImport) -> None:
    # only the right arm has keys between the equator and the pole, where mirrorBottomToTop would add views
    assert len(alien.warnings) == 1
    assert "stroke 'rightarm' (ID 11): mirrorBottomToTop" in alien.warnings[0]
    assert "head" in alien.resampled


def test_alien_keys_at_front_side_and_top(alien: RiversImport) -> None:
    for s in alien.model.strokes:
        drawn = {(k.yaw_deg, k.pitch_deg) for k in s.keys if k.time == 0}
        assert {(0, 0), (90, 0), (0, -90)} <= drawn, s.id


def _centre(model: Model, stroke_id: str, yaw: float, pitch: float) -> np.ndarray:
    frame = model.pose(yaw, pitch)
    return next(d.points.mean(axis=0) for d in frame.drawables if d.stroke_id == stroke_id)


def test_alien_stands_upright_faces_right_and_is_seen_from_above(alien: RiversImport) -> None:
    m = alien.model
    # front: the head above the feet (y down)
    assert _centre(m, "head", 0, 0)[1] < _centre(m, "stroke-9", 0, 0)[1]
    # side (yaw 90): the face, eyes and mouth, to the right of the head's centre
    assert _centre(m, "centereye", 90, 0)[0] > _centre(m, "head", 90, 0)[0] + 50
    # top (pitch −90): the eyes at the front of the head, the bottom of the image
    assert _centre(m, "centereye", 0, -90)[1] > _centre(m, "head", 0, -90)[1] + 50
    # and the head is painted above the torso from above
    order = [d.stroke_id for d in m.pose(0, -90).drawables]
    assert order.index("head") > order.index("torso")


def test_alien_renders(alien: RiversImport, tmp_path: Path) -> None:
    m = alien.model
    for i, (yaw, pitch) in enumerate([(0, 0), (90, 0), (0, -90), (45, -30)]):
        m.pose(yaw, pitch).to_png(tmp_path / f"{i}.png", size=128)
        assert (tmp_path / f"{i}.png").stat().st_size > 1000


def _views() -> list[tuple[float, float]]:
    return [(float(y), float(p)) for p in (-60, -30, 0, 30) for y in range(-180, 180, 30)]


def test_alien_pupils_stay_on_their_eyes(alien: RiversImport) -> None:
    import shapely

    from twofold.io.resample import flatten_bezier

    m = alien.model
    for yaw, pitch in _views():
        frame = m.pose(yaw, pitch)
        order = frame.order
        for eye, pupil in (("righteye", "rightpupil"), ("centereye", "centerpupil"), ("lefteye", "leftpupil")):
            assert order.index(pupil) == order.index(eye) + 1, (yaw, pitch, eye)
            outline = shapely.Polygon(flatten_bezier(frame.drawable(eye).points, True)).buffer(2.0)
            assert outline.contains(shapely.Point(frame.drawable(pupil).points.mean(axis=0))), (yaw, pitch, pupil)


def test_alien_boolean_torso_and_hands_are_single_shapes(alien: RiversImport) -> None:
    """Around the turntable and from above, below and the side, each union is one outline.

    (Steep views far from every key can part a finger tip from the hand: at (−120°, −60°) a 7 px² sliver.)
    """
    m = alien.model
    views = [(float(y), float(p)) for p in (-30, 0, 30) for y in range(-180, 180, 15)] + [(0.0, -90.0), (0.0, 60.0)]
    for yaw, pitch in views:
        frame = m.pose(yaw, pitch)
        for sid in ("torso", "lefthand", "righthand"):
            if sid in frame.order:
                assert len(frame.drawable(sid).parts()) == 1, (yaw, pitch, sid)


def test_alien_key_views_give_back_the_drawings(alien: RiversImport) -> None:
    """At a drawn key view each stroke is its key drawing, up to the anchor's placement."""
    from twofold.evaluate.pose import evaluator_for

    m = alien.model
    ev = evaluator_for(m)
    for yaw, pitch in [(0.0, 0.0), (90.0, 0.0), (0.0, -90.0)]:
        frame = m.pose(yaw, pitch)
        for i, s in enumerate(m.strokes):
            if s.boolean or s.id not in frame.order:
                continue
            key = next(k for k in ev.stroke_keys[i].keys if k.source == "drawn" and k.time == 0
                       and (k.yaw_deg, k.pitch_deg) == (yaw, pitch))
            drawn = key.points - key.points.mean(axis=0)
            got = frame.drawable(s.id).points[::3]  # on-curve points are the spline's handles
            got = got - got.mean(axis=0)
            assert np.abs(np.sort(got, axis=0) - np.sort(drawn, axis=0)).max() < 1e-6, (yaw, pitch, s.id)
