"""The authored 2.5D cartoon model: what the artist drew, nothing computed.

Every class is a frozen dataclass; point arrays are read-only numpy arrays, so a model can be shared
between evaluators and threads without copies. Editing makes a new value (``dataclasses.replace``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from twofold.frame import Frame
    from twofold.skeleton import Attachment, BoneOrderOverride, Skeleton, SkeletonAnimation

CurveKind = Literal["bezier", "spline", "subdivision"]
AnchorMode = Literal["auto", "none"]
ShapeBlend = Literal["polar", "linear"]
OrderSource = Literal["anchors", "extreme-frames"]
ViewScheme = Literal["delaunay", "grid"]

#: see `Model.depth_hysteresis_px`
DEFAULT_HYSTERESIS_PX = 2.0

CURVE_KINDS: tuple[str, ...] = ("bezier", "spline", "subdivision")
ANCHOR_MODES: tuple[str, ...] = ("auto", "none")
SHAPE_BLENDS: tuple[str, ...] = ("polar", "linear")


def _frozen_array(values: ArrayLike, dtype: type, ndim: int) -> NDArray:
    arr: NDArray = np.array(values, dtype=dtype)
    if arr.ndim != ndim:
        arr = arr.reshape((-1, 2) if ndim == 2 else (-1,))
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class Style:
    """How a stroke is painted. Colours are CSS colour strings; ``None`` means not painted."""

    fill: str | None = None
    stroke: str | None = "#000000"
    stroke_width: float = 2.0
    opacity: float = 1.0
    #: the ends of a line whose keys give widths per point: "round" or "sharp" (a point)
    ends: str = "round"


@dataclass(frozen=True)
class DeriveSwitches:
    """Which derived key views (Rivers §5.3) a stroke gets from its drawn keys."""

    reverse: bool = True
    poles: bool = True
    symmetric: bool = False


@dataclass(frozen=True, eq=False)
class KeyDrawing:
    """One drawing of a stroke in one view at one time.

    points : (N, 2) float
        Control points in the view's screen space: pixels, x right, y down, model origin at (0, 0).
        For ``bezier`` strokes the SVG layout: P0, then (C1, C2, P) per segment; a closed curve omits the
        final repetition of P0, so it has 3k points, an open one 3k + 1.
        For ``spline`` strokes: the on-curve handles.
        For ``subdivision`` strokes: the control polygon that is refined.
    sharp : (N,) bool
        Per handle of a ``spline`` stroke: a sharp corner instead of a smooth pass. Ignored for ``bezier``.
    tension : (N,) float in [0, 1]
        Per control point of a ``subdivision`` stroke: 0 approximates the point (cubic B-spline), 1 makes
        the curve pass through it (four-point scheme). None is all 0.
    widths : (N,) float ≥ 0
        Line thickness at each control point (pixels): the line is drawn as a filled outline whose width
        varies along the curve, instead of with the style's constant ``stroke_width``. None: constant.
    normals : (N,) float, degrees, NaN where free
        Per control point of a ``subdivision`` stroke: the direction of the curve's normal there (in the
        view's screen space, from +x toward +y), so that few points give an irregular outline (Di Fiore
        et al. §3.3, normal interpolation). None: all free.
    """

    yaw_deg: float
    pitch_deg: float
    points: NDArray[np.float64]
    time: float = 0.0
    sharp: NDArray[np.bool_] | None = None
    tension: NDArray[np.float64] | None = None
    widths: NDArray[np.float64] | None = None
    normals: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", _frozen_array(self.points, np.float64, 2))
        sharp = self.sharp
        if sharp is None:
            sharp = np.zeros(len(self.points), dtype=bool)
        object.__setattr__(self, "sharp", _frozen_array(sharp, np.bool_, 1))
        if self.tension is not None:
            object.__setattr__(self, "tension", _frozen_array(self.tension, np.float64, 1))
        if self.widths is not None:
            object.__setattr__(self, "widths", _frozen_array(self.widths, np.float64, 1))
        if self.normals is not None:
            object.__setattr__(self, "normals", _frozen_array(self.normals, np.float64, 1))

    def shape_parameter(self, curve: str) -> NDArray[np.float64]:
        """The per-point float the curve kind uses: sharpness (spline), tension (subdivision), else 0."""
        if curve == "subdivision":
            return np.zeros(len(self.points)) if self.tension is None else np.asarray(self.tension, float)
        return np.asarray(self.sharp, dtype=float)

    @property
    def view(self) -> tuple[float, float]:
        return (float(self.yaw_deg), float(self.pitch_deg))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, KeyDrawing):
            return NotImplemented
        return (
            self.yaw_deg == other.yaw_deg
            and self.pitch_deg == other.pitch_deg
            and self.time == other.time
            and self.points.shape == other.points.shape
            and bool(np.array_equal(self.points, other.points))
            and bool(np.array_equal(np.asarray(self.sharp), np.asarray(other.sharp)))
            and (self.tension is None) == (other.tension is None)
            and (self.tension is None or bool(np.array_equal(self.tension, np.asarray(other.tension))))
            and (self.widths is None) == (other.widths is None)
            and (self.widths is None or bool(np.array_equal(self.widths, np.asarray(other.widths))))
            and (self.normals is None) == (other.normals is None)
            and (self.normals is None or bool(np.array_equal(self.normals, np.asarray(other.normals), equal_nan=True)))
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True, eq=False)
class Region:
    """A polygon in the view space (yaw°, pitch°): the views where a rule holds.

    points : (K, 2) float, K ≥ 3
        Vertices (yaw°, pitch°). Yaw may run past ±180 so that a region can cross the seam (a polygon
        from yaw 170 to 190 covers 170..180 and −180..−170). A view is inside when it, or the same
        view at yaw ± 360, is inside the polygon (even–odd rule; the boundary counts as inside).
    """

    points: NDArray[np.float64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", _frozen_array(self.points, np.float64, 2))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Region):
            return NotImplemented
        return self.points.shape == other.points.shape and bool(np.array_equal(self.points, other.points))

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class VisibilityRule:
    """Inside ``region`` the stroke is shown (``visible``) or hidden; later rules override earlier ones."""

    visible: bool
    region: Region


@dataclass(frozen=True)
class OverlapConstraint:
    """Inside ``region``, stroke ``above`` is painted above stroke ``below`` (Rivers §4.2).

    Constraints are kept in the order they were added: where active constraints form a cycle, the most
    recently added one of the cycle is dropped.
    """

    above: str
    below: str
    region: Region
    id: str | None = None


@dataclass(frozen=True)
class KochanekBartels:
    """Tension, continuity and bias of a cubic through key views along each axis (0, 0, 0: Catmull–Rom-like)."""

    tension: float = 0.0
    continuity: float = 0.0
    bias: float = 0.0


@dataclass(frozen=True)
class ExtremeFrame:
    """A whole-object key view with its drawing order (Di Fiore et al. §3.2.2, the "Sorting Order").

    ``order`` lists every stroke id of the model, back to front, as the artist stacked them in the view
    (yaw°, pitch°). The shapes in that view are the strokes' own key drawings there.

    A frame of a ``part`` (a group id) orders only that group's strokes: it lists each member once, and
    the part's frames then decide the members' order among themselves in every view, in the places the
    model's order gives the members.
    """

    yaw_deg: float
    pitch_deg: float
    order: tuple[str, ...]
    part: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "order", tuple(self.order))


@dataclass(frozen=True)
class Stroke:
    """One stroke of the cartoon: its style, its curve and its key drawings."""

    id: str
    keys: tuple[KeyDrawing, ...]
    name: str | None = None
    style: Style = field(default_factory=Style)
    closed: bool = True
    curve: CurveKind = "spline"
    anchor: AnchorMode = "auto"
    derive: DeriveSwitches = field(default_factory=DeriveSwitches)
    #: Boolean expression over stroke ids or names (Rivers §4.4): what this stroke draws instead of itself
    boolean: str | None = None
    #: the id of a stroke this one is always painted immediately above (a pupil on its eye)
    same_depth_as: str | None = None
    #: the id of a stroke this one mirrors in the model's vertical plane; then ``keys`` is empty
    mirror_of: str | None = None
    #: shown by default; ``visibility`` rules override this inside their regions, later ones winning
    visible: bool = True
    visibility: tuple[VisibilityRule, ...] = ()
    #: the bone (or two weighted bones) of the model's skeleton this stroke is drawn on: its key views
    #: are then views of the bone, and its anchor sits in the bone's frame
    bone: Attachment | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "keys", tuple(self.keys))
        object.__setattr__(self, "visibility", tuple(self.visibility))

    @property
    def label(self) -> str:
        """The name if it has one, else the id: what messages call the stroke."""
        return self.name or self.id


@dataclass(frozen=True)
class Group:
    """Strokes that share one 3D anchor and move as one billboard (Rivers §5.2, grouping)."""

    id: str
    strokes: tuple[str, ...]
    name: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "strokes", tuple(self.strokes))


@dataclass(frozen=True)
class Canvas:
    """The drawing area in pixels; the model origin sits at its centre."""

    width: float = 512.0
    height: float = 512.0
    background: str | None = "#ffffff"


@dataclass(frozen=True)
class Metadata:
    name: str | None = None
    author: str | None = None
    license: str | None = None
    description: str | None = None


@dataclass(frozen=True)
class Timeline:
    """The model's animation timeline as the artist set it: ``frames`` frames, frame i at time i.

    Key drawings carry their time in frames; ``fps`` is the rate at which the timeline plays.
    """

    frames: int
    fps: float = 12.0


@dataclass(frozen=True)
class Model:
    """A 2.5D cartoon model: strokes with key drawings, groups, canvas and metadata.

    ``shape_blend`` picks how shapes are blended across key views: ``polar`` (default) separates each
    key's rotation from its shape, ``linear`` blends the points as the paper does.
    """

    strokes: tuple[Stroke, ...]
    groups: tuple[Group, ...] = ()
    canvas: Canvas = field(default_factory=Canvas)
    metadata: Metadata = field(default_factory=Metadata)
    shape_blend: ShapeBlend = "polar"
    constraints: tuple[OverlapConstraint, ...] = ()
    #: depth band (pixels) inside which a turntable or editor keeps the previous paint order
    depth_hysteresis_px: float = DEFAULT_HYSTERESIS_PX
    #: whole-object key views with explicit drawing orders (Di Fiore et al. level 1)
    extreme_frames: tuple[ExtremeFrame, ...] = ()
    #: where the paint order comes from: the anchors' depths, or the extreme frames' orders
    order_source: OrderSource = "anchors"
    #: how key views are blended: a Delaunay triangulation (Rivers §5.1) or row by row (Di Fiore §3.2.3)
    view_interpolation: ViewScheme = "delaunay"
    #: with ``view_interpolation="grid"``: a cubic through the keys along each axis, or None for linear
    cubic: KochanekBartels | None = None
    #: a 3D skeleton carrying the strokes that name a ``bone`` (Di Fiore et al. level 2), and its animation
    skeleton: Skeleton | None = None
    animation: SkeletonAnimation | None = None
    #: where bones coincide or cross: one bone's strokes in front of another's, in some views and times
    bone_overrides: tuple[BoneOrderOverride, ...] = ()
    #: the animation timeline (number of frames, playback rate), or None where none was set
    timeline: Timeline | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "strokes", tuple(self.strokes))
        object.__setattr__(self, "groups", tuple(self.groups))
        object.__setattr__(self, "constraints", tuple(self.constraints))
        object.__setattr__(self, "extreme_frames", tuple(self.extreme_frames))
        object.__setattr__(self, "bone_overrides", tuple(self.bone_overrides))

    def stroke(self, stroke_id: str) -> Stroke:
        for s in self.strokes:
            if s.id == stroke_id:
                return s
        raise KeyError(stroke_id)

    def pose(self, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0, time: float = 0.0,
             previous: Frame | None = None) -> Frame:
        """Evaluate the model in the view (yaw°, pitch°), rolled by ``roll``° at ``time``: a `Frame`.

        ``previous`` is the frame shown just before, if any: strokes whose depths lie within
        `depth_hysteresis_px` of each other keep its order (see `twofold.evaluate.ordering`).
        """
        from twofold.evaluate.pose import evaluator_for

        return evaluator_for(self).pose(yaw, pitch, roll, time, previous)
