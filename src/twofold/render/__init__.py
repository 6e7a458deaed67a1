"""Renderers: a `Frame` to SVG, RGBA pixels, PNG, GIF, MP4, PNG folders and contact sheets.

Every writer reads frames only, and every file is written atomically.
"""

from twofold.render.color import parse_color
from twofold.render.raster import backend_name, encode_png, rasterize, write_png
from twofold.render.sheet import contact_sheet_png, contact_sheet_svg, view_label, write_contact_sheet
from twofold.render.svg import frame_to_svg, pixel_size, write_svg
from twofold.render.video import animation_kind, write_animation

__all__ = [
    "animation_kind", "backend_name", "contact_sheet_png", "contact_sheet_svg", "encode_png", "frame_to_svg",
    "parse_color", "pixel_size", "rasterize", "view_label", "write_animation", "write_contact_sheet", "write_png",
    "write_svg",
]
