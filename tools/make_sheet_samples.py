"""Author the bundled double-sided sheet samples (Yeh et al., *Double-sided 2.5D graphics*), CC0-1.0.

    python tools/make_sheet_samples.py                  # writes src/twofold/samples/sheets/
    python tools/make_sheet_samples.py --preview DIR    # also renders contact sheets of times into DIR

Each sample is a front SVG, a back SVG and a sheet (``<name>.json``, ``<name>-front.svg``,
``<name>-back.svg``); the sheet names its SVGs by relative path.

- ``orange``: an orange peeled in three regions (Fig. 16, top). The front is the peel (dimpled rind, a
  highlight, stem and leaf), the back the inside of the peel: the zest edge, the pale pith and the
  segments' pale imprints. Three folds, each in its own wedge of the peel (its region of interest), peel
  one after another, forward: each fold line starts at the rind and slides inward along the wedge's border
  (Fig. 11) while the flap turns 0 → 180°, so that the peel comes away from the edge and lies over the
  fruit showing its inside.
- ``ribbon``: a ribbon with swallowtail ends, red with white dots on the front, gold with stripes on
  the back, twisted between two lines along it (§4.2): the amount goes 0 → 1 and back.
- ``card``: a greeting card folded in half and in half again (Fig. 15's idea). The front, the inside
  seen flat, is a picture with its title; folded in half forward, the right half turns over and shows the
  back's left half (the cover and a note); the second fold tucks the lower half behind, backward, and
  leaves the cover.
- ``bottle``: a lemonade bottle whose label turns round (§4.1, Fig. 2): a roll on the label's region of
  interest with the cylindrical mapping (0.6) shows the back label and turns back.

The back of each sheet is drawn as seen from behind. This script draws it in the front's coordinates
(what lies behind each point of the front) and then mirrors it about the silhouette's vertical centre
line, which is the flip `twofold.sheet.art.mirrored` undoes when it lays the back on the sheet.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import shapely

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "src" / "twofold" / "samples" / "sheets"

Doc = dict[str, Any]


# ----------------------------------------------------------------------------------------------- svg


def _n(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _pts(points: Any) -> str:
    return " ".join(f"{_n(x)},{_n(y)}" for x, y in np.asarray(points, dtype=float).reshape(-1, 2))


def _d(points: Any, closed: bool = True) -> str:
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    body = "M" + " L".join(f"{_n(x)} {_n(y)}" for x, y in p)
    return body + (" Z" if closed else "")


def _attrs(**kw: Any) -> str:
    return " ".join(f'{k.replace("_", "-")}="{v}"' for k, v in kw.items() if v is not None)


def circle(cx: float, cy: float, r: float, **kw: Any) -> str:
    return f'<circle cx="{_n(cx)}" cy="{_n(cy)}" r="{_n(r)}" {_attrs(**kw)}/>'


def ellipse(cx: float, cy: float, rx: float, ry: float, angle: float = 0.0, **kw: Any) -> str:
    t = f' transform="rotate({_n(angle)} {_n(cx)} {_n(cy)})"' if angle else ""
    return f'<ellipse cx="{_n(cx)}" cy="{_n(cy)}" rx="{_n(rx)}" ry="{_n(ry)}"{t} {_attrs(**kw)}/>'


def path(d: str, **kw: Any) -> str:
    return f'<path d="{d}" {_attrs(**kw)}/>'


def polygon(points: Any, **kw: Any) -> str:
    return f'<polygon points="{_pts(points)}" {_attrs(**kw)}/>'


def rect(x: float, y: float, w: float, h: float, rx: float = 0.0, **kw: Any) -> str:
    r = f' rx="{_n(rx)}"' if rx else ""
    return f'<rect x="{_n(x)}" y="{_n(y)}" width="{_n(w)}" height="{_n(h)}"{r} {_attrs(**kw)}/>'


def group(items: list[str], id: str | None = None, transform: str | None = None) -> str:
    head = "<g" + (f' id="{id}"' if id else "") + (f' transform="{transform}"' if transform else "") + ">"
    return head + "\n" + "\n".join("  " + i for i in items) + "\n</g>"


def svg(width: float, height: float, body: list[str], comment: str) -> str:
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            f"<!-- {comment} Part of twofold's samples, CC0-1.0 (made by tools/make_sheet_samples.py). -->\n"
            f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_n(width)} {_n(height)}" '
            f'width="{_n(width)}" height="{_n(height)}">\n' + "\n".join(body) + "\n</svg>\n")


def seen_from_behind(items: list[str], centre_x: float) -> list[str]:
    """Art drawn where it lies behind the front, flipped to be the back as seen from behind."""
    return [group(items, id="seen-from-behind", transform=f"translate({_n(2 * centre_x)} 0) scale(-1 1)")]


def ring(geom: shapely.Geometry) -> str:
    """A path of a shapely polygon (with its holes, even–odd)."""
    polys = [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon" and g.area > 1e-6]
    parts = []
    for p in polys:
        parts.append(_d(np.asarray(p.exterior.coords)[:-1]))
        parts += [_d(np.asarray(h.coords)[:-1]) for h in p.interiors]
    return " ".join(parts)


def arc_points(cx: float, cy: float, r: float, a0: float, a1: float, n: int) -> np.ndarray:
    t = np.radians(np.linspace(a0, a1, n))
    return np.stack([cx + r * np.cos(t), cy + r * np.sin(t)], axis=1)


# ----------------------------------------------------------------------------------------------- letters

# A small single-stroke capital alphabet on a 4 × 6 grid (x right, y down), each letter a list of polylines.
_GLYPHS: dict[str, list[list[tuple[float, float]]]] = {
    "A": [[(0, 6), (2, 0), (4, 6)], [(0.7, 4), (3.3, 4)]],
    "B": [[(0, 0), (0, 6), (3, 6), (4, 5), (4, 4), (3, 3), (0, 3)], [(0, 0), (2.8, 0), (3.7, 0.8), (3.7, 2.2),
                                                                    (2.8, 3)]],
    "C": [[(4, 1), (3, 0), (1, 0), (0, 1), (0, 5), (1, 6), (3, 6), (4, 5)]],
    "D": [[(0, 0), (0, 6), (2.5, 6), (4, 4.5), (4, 1.5), (2.5, 0), (0, 0)]],
    "E": [[(4, 0), (0, 0), (0, 6), (4, 6)], [(0, 3), (3, 3)]],
    "F": [[(4, 0), (0, 0), (0, 6)], [(0, 3), (3, 3)]],
    "G": [[(4, 1), (3, 0), (1, 0), (0, 1), (0, 5), (1, 6), (3, 6), (4, 5), (4, 3.5), (2.3, 3.5)]],
    "H": [[(0, 0), (0, 6)], [(4, 0), (4, 6)], [(0, 3), (4, 3)]],
    "I": [[(2, 0), (2, 6)], [(0.8, 0), (3.2, 0)], [(0.8, 6), (3.2, 6)]],
    "K": [[(0, 0), (0, 6)], [(4, 0), (0, 3.5)], [(1.4, 2.4), (4, 6)]],
    "L": [[(0, 0), (0, 6), (4, 6)]],
    "M": [[(0, 6), (0, 0), (2, 3.5), (4, 0), (4, 6)]],
    "N": [[(0, 6), (0, 0), (4, 6), (4, 0)]],
    "O": [[(1, 0), (3, 0), (4, 1), (4, 5), (3, 6), (1, 6), (0, 5), (0, 1), (1, 0)]],
    "P": [[(0, 6), (0, 0), (3, 0), (4, 1), (4, 2), (3, 3), (0, 3)]],
    "R": [[(0, 6), (0, 0), (3, 0), (4, 1), (4, 2), (3, 3), (0, 3)], [(2, 3), (4, 6)]],
    "S": [[(4, 1), (3, 0), (1, 0), (0, 1), (0, 2), (1, 3), (3, 3), (4, 4), (4, 5), (3, 6), (1, 6), (0, 5)]],
    "T": [[(0, 0), (4, 0)], [(2, 0), (2, 6)]],
    "U": [[(0, 0), (0, 5), (1, 6), (3, 6), (4, 5), (4, 0)]],
    "V": [[(0, 0), (2, 6), (4, 0)]],
    "W": [[(0, 0), (1, 6), (2, 2.5), (3, 6), (4, 0)]],
    "X": [[(0, 0), (4, 6)], [(4, 0), (0, 6)]],
    "Y": [[(0, 0), (2, 3), (4, 0)], [(2, 3), (2, 6)]],
    "Z": [[(0, 0), (4, 0), (0, 6), (4, 6)]],
    "!": [[(2, 0), (2, 4)], [(2, 5.8), (2, 6)]],
    ".": [[(2, 5.8), (2, 6)]],
    ",": [[(2.2, 5.4), (1.6, 7)]],
    "'": [[(2, 0), (2, 1.6)]],
    "0": [[(1, 0), (3, 0), (4, 1), (4, 5), (3, 6), (1, 6), (0, 5), (0, 1), (1, 0)]],
    "1": [[(0.8, 1.2), (2, 0), (2, 6)], [(0.8, 6), (3.2, 6)]],
    "2": [[(0, 1), (1, 0), (3, 0), (4, 1), (4, 2.2), (0, 6), (4, 6)]],
    "5": [[(4, 0), (0.3, 0), (0, 2.8), (3, 2.5), (4, 3.5), (4, 5), (3, 6), (1, 6), (0, 5)]],
    "%": [[(4, 0), (0, 6)], [(0.6, 0.4), (1.4, 0.4), (1.4, 1.6), (0.6, 1.6), (0.6, 0.4)],
          [(2.6, 4.4), (3.4, 4.4), (3.4, 5.6), (2.6, 5.6), (2.6, 4.4)]],
    " ": [],
}


def text_width(text: str, size: float) -> float:
    """Width of ``text`` in :func:`lettering` at cap height ``size``."""
    s = size / 6.0
    return max(0.0, len(text) * 5.6 * s - 1.6 * s)


def lettering(text: str, x: float, y: float, size: float, colour: str, width: float,
              anchor: str = "middle", id: str | None = None) -> str:
    """``text`` as one filled outline of its strokes, cap height ``size``, baseline at ``y`` (anchored at ``x``).

    Filled, not stroked: a fold or a roll clips the art by its outlines, and a filled letter is clipped
    exactly where a stroked one would paint half its width past the clip.
    """
    s = size / 6.0
    w = text_width(text, size)
    x0 = x - w / 2 if anchor == "middle" else (x - w if anchor == "end" else x)
    top = y - size
    lines = []
    for i, ch in enumerate(text.upper()):
        for line in _GLYPHS[ch]:
            lines.append([(x0 + (i * 5.6 + px) * s, top + py * s) for px, py in line])
    return line_fill(lines, width, id=id, fill=colour)


def line_fill(lines: list[Any], width: float, **kw: Any) -> str:
    """Polylines of ``width`` (round caps and joins) as one filled path."""
    geoms = [shapely.LineString(p).buffer(width / 2, quad_segs=3) for p in lines]
    return path(ring(shapely.union_all(geoms).simplify(0.05)), fill_rule="evenodd", **kw)


# ----------------------------------------------------------------------------------------------- documents


def track(*keys: tuple[float, float] | tuple[float, float, str], smooth: bool = False) -> Doc:
    out: Doc = {"keys": []}
    if smooth:
        out["interpolation"] = "smooth"
    for k in keys:
        key: Doc = {"time": k[0], "value": k[1]}
        if len(k) > 2:
            key["easing"] = k[2]
        out["keys"].append(key)
    return out


def sheet_doc(name: str, operations: list[Doc], output: Doc, duration: float, mesh: Doc | None = None) -> Doc:
    doc: Doc = {"format": "twofold-sheet", "version": 1, "name": name, "front": f"{name}-front.svg",
                "back": f"{name}-back.svg"}
    if mesh:
        doc["mesh"] = mesh
    doc.update({"output": output, "duration": duration, "operations": operations})
    return doc


def _r(v: float) -> float:
    return round(float(v), 2)


def _rp(points: Any) -> list[list[float]]:
    return [[_r(x), _r(y)] for x, y in np.asarray(points, dtype=float).reshape(-1, 2)]


# ----------------------------------------------------------------------------------------------- orange

ORANGE_C = (160.0, 176.0)
ORANGE_R = 118.0
#: the wedges of peel that come away, in order: (axis direction in degrees on the screen, y down)
ORANGE_WEDGES = (345.0, 90.0, 195.0)
ORANGE_HALF_ANGLE = 42.0
#: where each fold line ends, as a fraction of the radius from the centre
ORANGE_DEPTH = 0.74


def orange() -> tuple[str, str, Doc]:
    cx, cy = ORANGE_C
    R = ORANGE_R
    rng = np.random.default_rng(16)
    W = H = 320.0
    disk = shapely.Point(cx, cy).buffer(R, 64)

    def stem_and_leaf(leaf: str, rib: str) -> list[str]:
        leaf_pts = [(163, 50), (178, 30), (205, 20), (232, 24), (214, 40), (188, 52), (165, 56)]
        stem = path("M153 64 L154 46 Q160 41 167 46 L168 64 Z", id="stem", fill="#6b4a2b")
        leaf_path = path("M163 52 C175 30 205 16 234 24 C220 42 196 56 165 58 Z", id="leaf", fill=leaf)
        vein_pts = [(167 + 61 * t, 53 - 29 * t - 6 * t * (1 - t)) for t in np.linspace(0, 1, 9)]
        vein = line_fill([vein_pts], 1.6, id="leaf-vein", fill=rib)
        del leaf_pts
        return [stem, leaf_path, vein]

    # ---- front: the peel
    front: list[str] = [circle(cx, cy, R, id="rind-edge", fill="#d8641a")]
    front.append(circle(cx, cy, R - 3, id="peel", fill="#f7931e"))
    shade = disk.buffer(-3).difference(shapely.Point(cx - 22, cy - 26).buffer(R + 4, 64))
    front.append(path(ring(shade), id="shade", fill="#ea7d12"))
    front.append(ellipse(cx - 46, cy - 52, 34, 20, -35, id="highlight", fill="#ffb454"))
    front.append(ellipse(cx - 56, cy - 60, 12, 6, -35, id="shine", fill="#ffd9a0"))
    pores = []
    count = 0
    while count < 170:
        r = R * math.sqrt(rng.uniform(0.0, 0.93))
        t = rng.uniform(0, 2 * math.pi)
        x, y = cx + r * math.cos(t), cy + r * math.sin(t)
        if math.hypot(x - (cx - 46), y - (cy - 52)) < 30:
            continue
        colour = "#e0700f" if rng.uniform() < 0.75 else "#ffad4d"
        pores.append(ellipse(x, y, rng.uniform(1.1, 1.9), rng.uniform(0.9, 1.4), rng.uniform(0, 180),
                             fill=colour))
        count += 1
    front.append(group(pores, id="pores"))
    front.append(path("M156 66 L160 60 L164 66 L160 70 Z", id="stem-scar", fill="#8a6a2a"))
    front += stem_and_leaf("#3f8f2e", "#2b6b1f")

    # ---- back: the inside of the peel, drawn where it lies behind the front
    back: list[str] = [circle(cx, cy, R, id="zest", fill="#d8641a")]
    back.append(circle(cx, cy, R - 3.5, id="pith", fill="#fbefd2"))
    segments = []
    n_seg = 11
    for k in range(n_seg):
        a0 = 360.0 / n_seg * k + 2.2
        a1 = 360.0 / n_seg * (k + 1) - 2.2
        outer = arc_points(cx, cy, R - 16, a0, a1, 12)
        inner = arc_points(cx, cy, 14, a1, a0, 3)
        segments.append(polygon(np.vstack([outer, inner]), fill="#f6dca8"))
    back.append(group(segments, id="segment-imprints"))
    fibres = []
    for k in range(18):
        a = rng.uniform(0, 360)
        r0, r1 = rng.uniform(30, 60), rng.uniform(70, R - 12)
        p = np.array([[cx + r0 * math.cos(math.radians(a)), cy + r0 * math.sin(math.radians(a))],
                      [cx + r1 * math.cos(math.radians(a + rng.uniform(-8, 8))),
                       cy + r1 * math.sin(math.radians(a + rng.uniform(-8, 8)))]])
        fibres.append(line_fill([p], 1.4, fill="#fffaf0"))
    back.append(group(fibres, id="pith-fibres"))
    back.append(circle(cx, cy, 10, id="core", fill="#fffaf0"))
    back += stem_and_leaf("#86b94a", "#5e9433")

    # ---- the sheet: three folds, one per wedge of peel
    ops: list[Doc] = []
    for i, axis in enumerate(ORANGE_WEDGES):
        t0 = 0.5 + 1.0 * i
        t1 = t0 + 1.0
        a = math.radians(axis)
        u = np.array([math.cos(a), math.sin(a)])
        v = np.array([-u[1], u[0]])
        c = np.array([cx, cy])
        roi = np.vstack([c, arc_points(cx, cy, R * 1.25, axis - ORANGE_HALF_ANGLE, axis + ORANGE_HALF_ANGLE, 9)])

        def chord(d: float) -> list[list[float]]:
            m = c + d * R * u
            return _rp([m - v * R * 0.5, m + v * R * 0.5])

        ops.append({
            "type": "fold", "id": f"peel-{i + 1}",
            "line": {"keys": [{"time": _r(t0), "line": chord(0.95)}, {"time": _r(t1), "line": chord(ORANGE_DEPTH)}]},
            "part": _rp(c + 0.99 * R * u)[0],
            "direction": "forward",
            "roi": _rp(roi),
            "angle": track((t0, 0, "in-out"), (t1, 180)),
            "refine": {"theta": 35},
        })
    doc = sheet_doc("orange", ops, {"width": W, "height": H, "background": "#fff8ec", "fps": 24},
                    duration=4.0)
    front_svg = svg(W, H, front, "The front of the orange sheet: the peel.")
    back_svg = svg(W, H, seen_from_behind(back, cx),
                   "The back of the orange sheet, seen from behind: the inside of the peel.")
    return front_svg, back_svg, doc



# ----------------------------------------------------------------------------------------------- ribbon

RIBBON_W, RIBBON_H = 480.0, 140.0
RIBBON_TOP, RIBBON_BOTTOM = 44.0, 96.0
RIBBON_LEFT, RIBBON_RIGHT = 16.0, 464.0
#: the ends are cut on the slant, this far along the ribbon
RIBBON_SLANT = 26.0
#: where the twist starts and ends along the ribbon (x): from end to end
RIBBON_TWIST = (RIBBON_LEFT, RIBBON_RIGHT)


def ribbon() -> tuple[str, str, Doc]:
    W, H = RIBBON_W, RIBBON_H
    top, bottom, left, right = RIBBON_TOP, RIBBON_BOTTOM, RIBBON_LEFT, RIBBON_RIGHT
    mid = (top + bottom) / 2
    outline = [(left + RIBBON_SLANT, top), (right, top), (right - RIBBON_SLANT, bottom), (left, bottom)]
    shape = shapely.Polygon(outline)
    cx = (left + right) / 2

    def edges(colour: str, inset: float, width: float) -> list[str]:
        band = shapely.box(left - 5, top + inset, right + 5, top + inset + width)
        band2 = shapely.box(left - 5, bottom - inset - width, right + 5, bottom - inset)
        return [path(ring(shape.intersection(band)), fill=colour), path(ring(shape.intersection(band2)), fill=colour)]

    # ---- front: red satin, white dots, a darker hem along each edge
    front = [polygon(outline, id="ribbon", fill="#d7263d")]
    front += edges("#9e1b2c", 0.0, 4.0)
    front += edges("#f6d6da", 6.5, 1.6)
    dots = []
    for i, x in enumerate(np.arange(left + 34, right - 10, 19.0)):
        y = mid - 9 if i % 2 == 0 else mid + 9
        if shape.buffer(-5).contains(shapely.Point(x, y)):
            dots.append(circle(x, y, 4.2, fill="#ffffff"))
    front.append(group(dots, id="dots"))

    # ---- back: gold with slanting stripes and a deep blue hem, drawn where it lies behind the front
    back = [polygon(outline, id="ribbon", fill="#f4b41a")]
    stripes = []
    for x in np.arange(left - 40, right + 40, 16.0):
        band = shapely.Polygon([(x, top - 2), (x + 7, top - 2), (x + 7 + 28, bottom + 2), (x + 28, bottom + 2)])
        piece = shape.intersection(band)
        if not piece.is_empty and piece.area > 1:
            stripes.append(path(ring(piece), fill="#e08e0b"))
    back.append(group(stripes, id="stripes"))
    back += edges("#1d3a6e", 0.0, 4.0)
    back += edges("#fff4d6", 6.5, 1.6)

    x0, x1 = RIBBON_TWIST
    ops = [{
        "type": "twist", "id": "twist",
        "lines": [[[x0, top - 4], [x1, top - 4]], [[x0, bottom + 4], [x1, bottom + 4]]],
        "alpha": _r(2.6 * math.pi), "beta": _r(math.pi / 2), "shading": True,
        "amount": track((0.4, 0, "in-out"), (1.8, 1), (2.4, 1, "in-out"), (3.8, 0)),
    }]
    doc = sheet_doc("ribbon", ops, {"width": W, "height": H, "background": "#f3f6fb", "fps": 24}, duration=4.2)
    front_svg = svg(W, H, front, "The front of the ribbon sheet: red with white dots.")
    back_svg = svg(W, H, seen_from_behind(back, cx), "The back of the ribbon sheet, seen from behind: gold stripes.")
    return front_svg, back_svg, doc


# ----------------------------------------------------------------------------------------------- card

CARD_W, CARD_H = 360.0, 240.0


def card() -> tuple[str, str, Doc]:
    W, H = CARD_W, CARD_H
    hw, hh = W / 2, H / 2
    rng = np.random.default_rng(15)

    # ---- front: the card opened flat, seen from the printed side: a picture and its title
    front = [rect(0, 0, W, H, 10, id="card", fill="#bfe3f5")]
    front.append(path("M0 168 C70 138 130 150 190 170 C250 190 300 160 360 150 L360 230 Q360 240 350 240 "
                      "L10 240 Q0 240 0 230 Z", id="hill-far", fill="#8cc084"))
    front.append(path("M0 200 C90 170 170 196 240 206 C300 214 330 196 360 190 L360 230 Q360 240 350 240 "
                      "L10 240 Q0 240 0 230 Z", id="hill-near", fill="#5fa55a"))
    front.append(circle(318, 50, 21, id="sun", fill="#ffd23f"))
    rays = []
    for k in range(10):
        a = math.radians(36 * k + 8)
        p0 = (318 + 26 * math.cos(a), 50 + 26 * math.sin(a))
        p1 = (318 + 34 * math.cos(a), 50 + 34 * math.sin(a))
        rays.append(line_fill([[p0, p1]], 3, fill="#ffb400"))
    front.append(group(rays, id="rays"))
    balloons = []
    for (x, y, colour) in ((70, 124, "#ef476f"), (102, 112, "#ffd166"), (128, 132, "#118ab2"),
                           (232, 130, "#06d6a0"), (262, 116, "#ef476f")):
        balloons.append(line_fill([[(x, y + 22), (x + 6, y + 44), (x - 2, y + 64)]], 1.2, fill="#555555"))
        balloons.append(ellipse(x, y, 15, 19, fill=colour))
        balloons.append(polygon([(x - 4, y + 22), (x + 4, y + 22), (x, y + 17)], fill=colour))
        balloons.append(ellipse(x - 5, y - 7, 3.5, 6, -25, fill="#ffffff", opacity="0.55"))
    front.append(group(balloons, id="balloons"))
    flowers = []
    for k in range(14):
        fx, fy = rng.uniform(12, W - 12), rng.uniform(205, 232)
        flowers.append(circle(fx, fy, 3.2, fill=["#ffffff", "#ffd166", "#ef476f"][k % 3]))
    front.append(group(flowers, id="flowers"))
    front.append(lettering("HAPPY", hw - 10, 44, 24, "#1d3557", 4.0, id="title-happy"))
    front.append(lettering("BIRTHDAY!", hw - 10, 80, 24, "#1d3557", 4.0, id="title-birthday"))

    # ---- back, as seen from behind, that is, as it is read when the card is turned over left to right.
    # The first fold (forward, the right half over the left) shows the back's left half the right way
    # up; the second (backward, the lower half behind) leaves its top-left quarter: the cover.
    back = [rect(0, 0, W, H, 10, id="card", fill="#fff4e0")]
    # the cover (top left quarter)
    back.append(rect(10, 10, hw - 20, hh - 20, 6, id="cover-frame", fill="#ef476f"))
    back.append(rect(16, 16, hw - 32, hh - 32, 4, id="cover", fill="#fff4e0"))
    heart = "M90 92 C70 78 58 66 58 54 C58 44 66 38 74 38 C81 38 87 42 90 48 C93 42 99 38 106 38 " \
            "C114 38 122 44 122 54 C122 66 110 78 90 92 Z"
    back.append(path(heart, id="heart", fill="#ef476f"))
    back.append(ellipse(76, 50, 5, 8, -30, id="heart-shine", fill="#ffffff", opacity="0.6"))
    back.append(lettering("FOR YOU", hw / 2, 30, 11, "#1d3557", 2.4, id="cover-title"))
    back.append(lettering("LOVE", hw / 2 + 42, 99, 8, "#ef476f", 1.8, id="cover-love"))
    # the note (bottom left quarter), read under the cover once the card is folded in half
    back.append(lettering("DEAR SAM,", 22, hh + 30, 10, "#1d3557", 2.0, anchor="start", id="note-1"))
    back.append(lettering("HAVE A", 22, hh + 56, 10, "#1d3557", 2.0, anchor="start", id="note-2"))
    back.append(lettering("WONDERFUL DAY!", 22, hh + 78, 10, "#1d3557", 2.0, anchor="start", id="note-3"))
    back.append(lettering("ANNA", hw - 24, hh + 104, 10, "#ef476f", 2.0, anchor="end", id="note-4"))
    # the right half lies behind the picture's left half: small stars and the card maker's mark
    stars = []
    for k in range(9):
        sx, sy = rng.uniform(hw + 20, W - 20), rng.uniform(20, H - 40)
        r = rng.uniform(4, 7)
        pts = [(sx + (r if j % 2 == 0 else r * 0.45) * math.cos(math.radians(90 + 36 * j)),
                sy - (r if j % 2 == 0 else r * 0.45) * math.sin(math.radians(90 + 36 * j))) for j in range(10)]
        stars.append(polygon(pts, fill="#ffd166"))
    back.append(group(stars, id="stars"))
    back.append(lettering("TWOFOLD CARDS", hw + hw / 2, H - 16, 6, "#8d99ae", 1.2, id="maker"))

    ops: list[Doc] = [
        {"type": "fold", "id": "in-half", "line": _rp([(hw, 0), (hw, H)]), "part": [_r(W * 0.75), _r(hh)],
         "direction": "forward", "angle": track((0.4, 0, "in-out"), (1.6, 180)), "refine": False},
        {"type": "fold", "id": "in-quarters", "line": _rp([(0, hh), (hw, hh)]), "part": [_r(hw / 2), _r(H * 0.75)],
         "direction": "backward", "angle": track((2.2, 0, "in-out"), (3.4, 180)), "refine": False},
    ]
    doc = sheet_doc("card", ops, {"width": W, "height": H, "background": "#ffffff", "fps": 24}, duration=4.0)
    front_svg = svg(W, H, front, "The front of the card sheet: the picture, opened flat.")
    back_svg = svg(W, H, back, "The back of the card sheet, seen from behind: the cover and a note.")
    return front_svg, back_svg, doc


# ----------------------------------------------------------------------------------------------- bottle

BOTTLE_W, BOTTLE_H = 200.0, 400.0
#: the body's sides and the label's top and bottom
BOTTLE_BODY = (44.0, 156.0)
BOTTLE_LABEL = (196.0, 300.0)


def _bottle_outline() -> str:
    l, r = BOTTLE_BODY
    return (f"M86 28 L114 28 L114 44 L112 46 L112 92 C112 120 {_n(r)} 132 {_n(r)} 166 L{_n(r)} 372 "
            f"Q{_n(r)} 388 {_n(r - 16)} 388 L{_n(l + 16)} 388 Q{_n(l)} 388 {_n(l)} 372 L{_n(l)} 166 "
            f"C{_n(l)} 132 88 120 88 92 L88 46 L86 44 Z")


def bottle() -> tuple[str, str, Doc]:
    W, H = BOTTLE_W, BOTTLE_H
    l, r = BOTTLE_BODY
    top, bottom = BOTTLE_LABEL

    def glass() -> list[str]:
        items = [path(_bottle_outline(), id="glass", fill="#2f8f5b")]
        items.append(path(f"M{_n(l + 8)} 170 C{_n(l + 8)} 140 90 126 94 100 L96 100 C96 128 {_n(l + 18)} 146 "
                          f"{_n(l + 18)} 172 L{_n(l + 18)} 366 L{_n(l + 8)} 366 Z", id="glass-shine",
                          fill="#6cc592"))
        items.append(path(f"M{_n(r - 14)} 172 L{_n(r - 8)} 172 L{_n(r - 8)} 368 L{_n(r - 14)} 368 Z",
                          id="glass-edge", fill="#21714a"))
        items.append(rect(84, 20, 32, 26, 4, id="cap", fill="#d62828"))
        ridges = [rect(83.4 + k * 4, 24, 1.2, 18, fill="#a61e1e") for k in range(1, 8)]
        items.append(group(ridges, id="cap-ridges"))
        return items

    # ---- front: the bottle and its front label
    front = glass()
    front.append(rect(l, top, r - l, bottom - top, id="label", fill="#fff0b3"))
    front.append(rect(l, top + 6, r - l, 4, id="label-band-top", fill="#f4a259"))
    front.append(rect(l, bottom - 10, r - l, 4, id="label-band-bottom", fill="#f4a259"))
    front.append(ellipse(100, 236, 22, 15, -12, id="lemon", fill="#ffd60a"))
    front.append(ellipse(121, 232, 5, 3, -12, id="lemon-tip", fill="#ffd60a"))
    front.append(ellipse(94, 231, 7, 4, -20, id="lemon-shine", fill="#fff3a3"))
    front.append(path("M104 222 C110 208 124 206 130 210 C124 220 114 224 104 222 Z", id="lemon-leaf",
                      fill="#52b788"))
    front.append(lettering("LEMONADE", 100, 276, 11, "#c1121f", 2.4, id="brand"))
    front.append(lettering("FRESH", 100, 290, 6, "#7a5c00", 1.3, id="tagline"))

    # ---- back, as seen from behind: the same glass and the back label
    back = glass()
    back.append(rect(l, top, r - l, bottom - top, id="label", fill="#d7ecf7"))
    back.append(rect(l, top + 6, r - l, 4, id="label-band-top", fill="#4d908e"))
    back.append(rect(l, bottom - 10, r - l, 4, id="label-band-bottom", fill="#4d908e"))
    back.append(lettering("LEMONS", 100, 230, 7, "#1d3557", 1.5, id="line-1"))
    back.append(lettering("WATER SUGAR", 100, 244, 6, "#1d3557", 1.3, id="line-2"))
    bars = []
    x = 70.0
    widths = [2, 1, 1, 3, 1, 2, 1, 1, 2, 3, 1, 1, 2, 1, 3, 1, 2, 1, 1, 2, 1, 3, 2, 1]
    for k, w in enumerate(widths):
        if k % 2 == 0:
            bars.append(rect(x, 252, w * 1.2, 24, fill="#222222"))
        x += w * 1.2 + 0.6
    back.append(rect(66, 249, x - 66 + 3, 30, id="barcode-ground", fill="#ffffff"))
    back.append(group(bars, id="barcode"))
    back.append(lettering("500 ML", 100, 292, 6, "#1d3557", 1.3, id="volume"))

    ops = [{
        "type": "roll", "id": "turn-label",
        "corners": _rp([(l, top), (r, top), (l, bottom), (r, bottom)]),
        "roi": _rp([(l - 12, top), (r + 12, top), (r + 12, bottom), (l - 12, bottom)]),
        "cylinder": 0.6, "shading": True,
        "amount": track((0.3, 0, "in-out"), (1.8, 1), (2.4, 1, "in-out"), (3.9, 0)),
    }]
    doc = sheet_doc("bottle", ops, {"width": W, "height": H, "background": "#fdf6e3", "fps": 24}, duration=4.2)
    front_svg = svg(W, H, front, "The front of the bottle sheet: the glass and the front label.")
    back_svg = svg(W, H, back, "The back of the bottle sheet, seen from behind: the back label.")
    return front_svg, back_svg, doc


# ----------------------------------------------------------------------------------------------- main

SAMPLES = {"orange": orange, "ribbon": ribbon, "card": card, "bottle": bottle}


def write(names: list[str]) -> list[Path]:
    from twofold.sheet.document import save_sheet, sheet_from_document

    OUT.mkdir(parents=True, exist_ok=True)
    written = []
    for name in names:
        front, back, doc = SAMPLES[name]()
        (OUT / f"{name}-front.svg").write_text(front, encoding="utf-8")
        (OUT / f"{name}-back.svg").write_text(back, encoding="utf-8")
        target = OUT / f"{name}.json"
        save_sheet(sheet_from_document(doc, OUT), target)
        written.append(target)
    return written


def preview(sheets: list[Path], folder: Path, columns: int = 5, size: int = 240) -> None:
    from PIL import Image

    from twofold.sheet.document import load_sheet
    from twofold.sheet.evaluate import evaluator_for

    folder.mkdir(parents=True, exist_ok=True)
    for target in sheets:
        sheet = load_sheet(target)
        ev = evaluator_for(sheet)
        for warning in ev.warnings:
            print(f"{target.name}: warning: {warning}", file=sys.stderr)
        times = np.linspace(0.0, ev.duration, columns * 2)
        tiles = []
        for t in times:
            rgba = ev.frame(float(t)).to_rgba(size)
            tiles.append(Image.fromarray(rgba))
        w, h = tiles[0].size
        gap = 4
        sheet_img = Image.new("RGBA", (w * columns + gap * (columns - 1), h * 2 + gap), "#808080")
        for k, tile in enumerate(tiles):
            sheet_img.paste(tile, ((k % columns) * (w + gap), (k // columns) * (h + gap)))
        sheet_img.save(folder / f"{target.stem}.png")
        print(f"{folder / (target.stem + '.png')}: times {', '.join(f'{t:.2f}' for t in times)}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help=f"samples to write (default: all of {', '.join(SAMPLES)})")
    ap.add_argument("--preview", type=Path, help="also render contact sheets of times into this folder")
    args = ap.parse_args(argv)
    names = args.names or list(SAMPLES)
    sheets = write(names)
    if args.preview:
        preview(sheets, args.preview)
    return 0


if __name__ == "__main__":
    sys.exit(main())
