"""Paint order: back to front by anchor depth, ties in model order."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.evaluate.ordering import depth_order, paint_order


def test_far_strokes_are_painted_first() -> None:
    assert depth_order(np.array([5.0, -3.0, 10.0, 0.0])).tolist() == [1, 3, 0, 2]


def test_ties_keep_the_model_order() -> None:
    assert depth_order(np.array([1.0, 0.0, 1.0, 0.0, 1.0])).tolist() == [1, 3, 0, 2, 4]


def test_without_rules_the_paint_order_is_the_depth_order() -> None:
    d = np.array([3.0, 1.0, 2.0])
    order, warnings = paint_order(d, 30.0, -10.0)
    assert order == depth_order(d).tolist() == [1, 2, 0] and warnings == []


@settings(max_examples=50, deadline=None)
@given(st.lists(st.sampled_from([-2.0, -1.0, 0.0, 0.5, 1.0, 7.0]), max_size=12))
def test_depth_order_is_a_stable_sort(depths: list) -> None:
    d = np.array(depths, dtype=float)
    order = depth_order(d)
    assert sorted(order.tolist()) == list(range(len(d)))
    assert order.tolist() == sorted(range(len(d)), key=lambda i: (d[i], i))
