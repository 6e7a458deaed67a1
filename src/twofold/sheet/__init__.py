"""Double-sided sheets (Yeh et al.): a front and a back SVG on one silhouette, meshed, parameterised,
and rolled, twisted and folded into a `Frame`.

::

    from twofold.sheet import load_sheet, pose_sheet
    sheet = load_sheet("card.json")
    pose_sheet(sheet, time=1.5).to_png("card.png")

The authored data is in `twofold.sheet.model`, the file format in `twofold.sheet.document`, posing in
`twofold.sheet.evaluate`; the kernels are `mesh`, `harmonic`, `arap`, `clip` (rolling), `twist` and
`fold`.
"""

from twofold.sheet.document import document_from_sheet, load_sheet, loads_sheet, save_sheet, validate_sheet
from twofold.sheet.evaluate import SheetEvaluator, evaluator_for, pose_sheet
from twofold.sheet.model import (
    ArtSource,
    Fold,
    FoldLineKey,
    Handles,
    MeshSettings,
    Refinement,
    Roll,
    Sheet,
    SheetOutput,
    Twist,
)

__all__ = [
    "ArtSource",
    "Fold",
    "FoldLineKey",
    "Handles",
    "MeshSettings",
    "Refinement",
    "Roll",
    "Sheet",
    "SheetEvaluator",
    "SheetOutput",
    "Twist",
    "document_from_sheet",
    "evaluator_for",
    "load_sheet",
    "loads_sheet",
    "pose_sheet",
    "save_sheet",
    "validate_sheet",
]
