"""A double-sided sheet as the artist authored it (Yeh et al.): two SVGs, operations, keyframes.

Nothing here is computed: the mesh, the parameterisation and every posed state are built by
`twofold.sheet.evaluate` from these values and never stored on them.

Coordinates are the front SVG's user units (pixels, x right, y down), in which the silhouette, the
regions of interest, corner points, twist lines, fold lines and handles are all given. The back SVG
is laid on the other side of the sheet: mirrored about the silhouette's vertical centre line, so that
what is drawn on the back behind a point of the front is what a fold shows there.

Operations are applied in order to the flat sheet:

- `Roll` (§4.1): the packed front/back strip seen through a window that slides with ``amount``
  (0: the front, 1: the back) across the region of interest between its corners a, c, b, d.
- `Twist` (§4.2): the strip between two lines twisted by the cosine family with frequency ``alpha``
  (radians over the strip's length) and phase ``beta``, by ``amount`` (0: flat).
- `Fold` (§4.3): the part of the sheet (or of the region of interest) on one side of a line turned over
  it by ``angle`` (0: flat, 180°: folded flat, showing its other side), forward (over the sheet) or
  backward (under it), with the Bézier refinement of the crease. Folds may follow folds.
- `Handles` (§6.2): control points dragged to keyframed positions, the mesh following as rigidly as
  possible.

Every keyframed number is a `twofold.scene.keyframes.Track` (the scene's rules: linear or smooth,
easing per key); a fold line is keyed by its own `FoldLineKey` list, its in-betweens moved along the
boundary of the region (Fig. 11).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from twofold.scene.keyframes import Track

FoldDirection = Literal["forward", "backward"]
FOLD_DIRECTIONS: tuple[str, ...] = ("forward", "backward")


def _points(value: ArrayLike | None, rows: int | None = None) -> NDArray[np.float64] | None:
    if value is None:
        return None
    a = np.array(value, dtype=np.float64).reshape(-1, 2)
    if rows is not None and len(a) != rows:
        from twofold.errors import SheetError

        raise SheetError(f"expected {rows} points (x, y), got {len(a)}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class ArtSource:
    """One side's SVG: a path (relative to the sheet file when it was read from one) or the SVG text itself."""

    path: str | None = None
    text: str | None = None

    def __post_init__(self) -> None:
        if (self.path is None) == (self.text is None):
            from twofold.errors import SheetError

            raise SheetError("an SVG source is either a path or the SVG text, exactly one of them")


@dataclass(frozen=True)
class MeshSettings:
    """The boundary-aware triangulation: edge length along the silhouette and inside (pixels).

    None: chosen from the silhouette's size (about 1/100 of its perimeter along it; inside, the mesh's
    default, `twofold.sheet.mesh.DEFAULT_INTERIOR_STEPS` boundary steps).
    """

    boundary_step: float | None = None
    interior_step: float | None = None


@dataclass(frozen=True, eq=False)
class Roll:
    """Rolling (§4.1). corners : (4, 2) the points a, c, b, d marked on the region's silhouette."""

    corners: NDArray[np.float64]
    amount: Track
    roi: NDArray[np.float64] | None = None
    #: 0..1: how strongly the cylindrical mapping compresses the window's edges (a depth cue); 0 is flat
    cylinder: float = 0.0
    #: the shading map 1 − 2(2u − 0.5)² laid over the rolled part
    shading: bool = True
    id: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "corners", _points(self.corners, 4))
        object.__setattr__(self, "roi", _points(self.roi))


@dataclass(frozen=True, eq=False)
class Twist:
    """Twisting (§4.2) of the strip between two lines, each (2, 2): its two end points.

    The lines are the strip's two edges (the paper's pair of sketched boundary lines): across the strip
    y runs from −1 on the first to +1 on the second; along it x runs from the lines' start to their end.
    """

    lines: tuple[NDArray[np.float64], NDArray[np.float64]]
    amount: Track
    #: frequency α of the cosine family, radians over the strip's length (x runs 0..1 along the lines), as
    #: in the paper's Fig. 8 (π to 2.8π): more gives more front and back regions
    alpha: float = float(2 * np.pi)
    #: phase between neighbouring curves, radians in (0, π); the paper fixes it at π/2 in practice
    beta: float = float(np.pi / 2)
    shading: bool = True
    id: str | None = None

    def __post_init__(self) -> None:
        a, b = self.lines
        object.__setattr__(self, "lines", (_points(a, 2), _points(b, 2)))


@dataclass(frozen=True, eq=False)
class FoldLineKey:
    """Where the fold line is at ``time``: (2, 2), two points on it (extended to the region's boundary)."""

    time: float
    line: NDArray[np.float64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "time", float(self.time))
        object.__setattr__(self, "line", _points(self.line, 2))


@dataclass(frozen=True)
class Refinement:
    """The cubic Bézier crease of §4.3, Fig. 10: control points at ``theta_deg`` to P1–P2, ``length`` long.

    ``length`` None is |P1P2| / 2, the paper's default, as ``theta_deg`` 45 is.
    """

    theta_deg: float = 45.0
    length: float | None = None


@dataclass(frozen=True, eq=False)
class Fold:
    """Folding (§4.3): the part of the region on the side of ``line`` where ``part`` lies turns over."""

    line: tuple[FoldLineKey, ...]
    #: a point of the part that folds (at rest, in sheet coordinates)
    part: NDArray[np.float64]
    angle: Track
    direction: FoldDirection = "forward"
    roi: NDArray[np.float64] | None = None
    refine: Refinement | None = field(default_factory=Refinement)
    id: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "line", tuple(self.line))
        object.__setattr__(self, "part", _points(self.part, 1)[0])  # type: ignore[index]
        object.__setattr__(self, "roi", _points(self.roi))


@dataclass(frozen=True, eq=False)
class Handles:
    """Point handles (§6.2): ``points`` (H, 2) at rest, dragged to ``positions`` (a track of 2H numbers)."""

    points: NDArray[np.float64]
    positions: Track
    id: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", _points(self.points))


Operation = Roll | Twist | Fold | Handles


@dataclass(frozen=True)
class SheetOutput:
    """How the sheet is shown: picture size (None: the front SVG's), background, frames per second."""

    width: float | None = None
    height: float | None = None
    background: str | None = "#ffffff"
    fps: float = 24.0


@dataclass(frozen=True)
class Sheet:
    """A double-sided sheet: front and back art, how it is meshed, and the operations on it."""

    front: ArtSource
    back: ArtSource
    operations: tuple[Operation, ...] = ()
    mesh: MeshSettings = field(default_factory=MeshSettings)
    output: SheetOutput = field(default_factory=SheetOutput)
    #: seconds; None: the last key of any operation (at least 1)
    duration: float | None = None
    name: str | None = None
    #: the folder that relative SVG paths are read from (the sheet file's); not written to files
    base: str = "."

    def __post_init__(self) -> None:
        object.__setattr__(self, "operations", tuple(self.operations))
