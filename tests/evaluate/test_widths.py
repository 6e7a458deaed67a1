"""Lines whose thickness varies along the curve, drawn as filled outlines (Di Fiore et al. §3.3)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
import shapely

from twofold.errors import ModelError
from twofold.evaluate.outline import width_outline
from twofold.io.jsonfile import document_from_model, model_from_document
from twofold.io.resample import flatten_bezier
from twofold.model import DeriveSwitches, KeyDrawing, Model, Stroke, Style

LINE = np.array([[-100.0, 0.0], [-50.0, 0.0], [0.0, 0.0], [50.0, 0.0], [100.0, 0.0]])


def straight(widths: list[float], ends: str = "round") -> tuple[shapely.Polygon, Model]:
    m = Model((Stroke("l", (KeyDrawing(0, 0, LINE, widths=widths),), closed=False,
                      style=Style(stroke="#000", ends=ends)),))
    d = m.pose(0, 0).drawable("l")
    assert d.line_outline is not None
    return shapely.Polygon(flatten_bezier(d.line_outline, True)), m


def thickness_at(poly: shapely.Polygon, x: float) -> float:
    cut = poly.intersection(shapely.LineString([(x + 256, -1000), (x + 256, 1000)]))
    return float(cut.length)


def test_the_line_is_as_thick_as_its_widths_say() -> None:
    poly, _ = straight([2, 10, 20, 10, 2])
    assert thickness_at(poly, 0) == pytest.approx(20, rel=0.02)
    assert thickness_at(poly, -50) == pytest.approx(10, rel=0.05)
    assert thickness_at(poly, -99) < 4


def test_round_ends_bulge_and_sharp_ends_point() -> None:
    round_, _ = straight([20, 20, 20, 20, 20], "round")
    sharp, _ = straight([20, 20, 20, 20, 20], "sharp")
    x0, _, x1, _ = round_.bounds
    assert x1 - x0 == pytest.approx(200 + 20, abs=0.5)  # a half circle of radius 10 at each end
    sx0, _, sx1, _ = sharp.bounds
    assert sx1 - sx0 == pytest.approx(200 + 20, abs=0.5)  # the point reaches half a width beyond
    assert sharp.area < round_.area


def test_a_closed_line_is_a_ring() -> None:
    t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    circle = np.c_[50 * np.cos(t), 50 * np.sin(t)]
    pts, subpaths = width_outline(np.repeat(circle, 3, axis=0)[:24], np.full(24, 6.0), True)
    assert len(subpaths) == 1  # outer and inner edge


def test_widths_are_blended_between_keys() -> None:
    keys = (KeyDrawing(0, 0, LINE, widths=[10] * 5), KeyDrawing(90, 0, LINE, widths=[30] * 5))
    m = Model((Stroke("l", keys, closed=False, derive=DeriveSwitches(False, False, False)),))
    d = m.pose(45, 0).drawable("l")
    poly = shapely.Polygon(flatten_bezier(d.line_outline, True))
    assert poly.intersection(shapely.LineString([(256, -1000), (256, 1000)])).length == pytest.approx(20, rel=0.02)


def test_round_trip_and_svg() -> None:
    _, m = straight([2, 10, 20, 10, 2], "sharp")
    assert model_from_document(document_from_model(m)) == m
    root = ET.fromstring(m.pose(0, 0).to_svg().split("\n", 1)[1])
    group = root.find("{http://www.w3.org/2000/svg}g")
    assert group is not None and group.get("data-stroke") == "l"
    assert group.find("{http://www.w3.org/2000/svg}path").get("fill-rule") == "evenodd"


def test_every_key_gives_widths_or_none_does() -> None:
    keys = (KeyDrawing(0, 0, LINE, widths=[1] * 5), KeyDrawing(90, 0, LINE))
    with pytest.raises(ModelError, match="either every key of a stroke gives widths or none does"):
        Model((Stroke("l", keys, closed=False),)).pose(0, 0)
    with pytest.raises(ModelError, match="3 widths, but the key has 5 points"):
        Model((Stroke("l", (KeyDrawing(0, 0, LINE, widths=[1, 2, 3]),), closed=False),)).pose(0, 0)
