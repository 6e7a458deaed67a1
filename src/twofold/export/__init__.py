"""Exports of twofold art for other programs: Lottie, sprite sheets, a standalone HTML viewer."""
