"""Double-sided sheets (Yeh et al.): a front and a back SVG on one silhouette, meshed, parameterised,
and rolled, twisted and folded into a `Frame`."""
