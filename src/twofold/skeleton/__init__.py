"""3D skeletons for 2.5D characters (Di Fiore et al. 2001, level 2): bones, keyframed poses, FK and IK,
strokes attached to bones, each stroke's view of the camera, and drawing order from the bones.
"""
