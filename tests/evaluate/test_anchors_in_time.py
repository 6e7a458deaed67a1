"""`Evaluator.anchors_at`: the anchors posing uses, between key times too."""

from __future__ import annotations

import dataclasses

import numpy as np

from twofold.evaluate.pose import evaluator_for
from twofold.model.core import Model


def test_anchors_at_key_times_and_between_them(head_model: Model) -> None:
    # the nose drawn again at time 2, moved 10 px right in every view: its anchor moves with it
    nose = head_model.stroke("nose")
    later = tuple(dataclasses.replace(k, points=k.points + [10.0, 0.0], time=2.0) for k in nose.keys)
    model = dataclasses.replace(head_model, strokes=tuple(
        dataclasses.replace(s, keys=s.keys + later) if s.id == "nose" else s for s in head_model.strokes))
    ev = evaluator_for(model)
    assert list(ev.layers) == [0.0, 2.0]
    np.testing.assert_array_equal(ev.anchors_at(0.0), ev.anchors[0])
    np.testing.assert_array_equal(ev.anchors_at(7.0), ev.anchors[1])  # clamped after the last key time
    np.testing.assert_allclose(ev.anchors_at(0.5), 0.75 * ev.anchors[0] + 0.25 * ev.anchors[1])
    i = [k.stroke.id for k in ev.stroke_keys].index("nose")
    assert ev.anchors_at(2.0)[i, 0] - ev.anchors_at(0.0)[i, 0] > 5.0
    assert ev.anchors_at(0.0).shape == (len(ev.stroke_keys), 3)
