"""Evaluation: derived key views, correspondence, view weights, anchors, ordering, posing."""
