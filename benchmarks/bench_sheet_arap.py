"""ARAP shape manipulation benchmark (Yeh et al. §6.1-6.2): construction and one drag at the paper's size.

The paper reports 0.018 s for the mesh manipulation engine on a shape mesh of 3,800 triangles (2.66 GHz
CPU). Target (issue: sheet ARAP): one solve, both steps, at least 10× faster: ≤ 1.8 ms. The mesh is a
seeded Delaunay triangulation of a jittered grid in a 600 × 300 rectangle (about 3,800 triangles).
Construction (checks, assembly, both factorisations) is timed too; it happens once per set of handles.
Two handle sets: 4 handles (step 1 through the kept per-handle responses) and 48 handles (more than
the solver keeps responses for, so step 1 back-substitutes too). Run:
`.venv/bin/python benchmarks/bench_sheet_arap.py`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay

sys.path.insert(0, str(Path(__file__).parent))

from timing import dragging, median_seconds  # noqa: E402
from twofold.sheet.arap import ArapSolver  # noqa: E402

PAPER_SOLVE_S = 0.018
TARGET_S = PAPER_SOLVE_S / 10


def rectangle_mesh(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """About 3,800 triangles: a 62 × 32 grid over 600 × 300, interior points jittered, Delaunay."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.linspace(0.0, 600.0, 62), np.linspace(0.0, 300.0, 32))
    v = np.c_[x.ravel(), y.ravel()]
    inside = (v[:, 0] > 0) & (v[:, 0] < 600) & (v[:, 1] > 0) & (v[:, 1] < 300)
    v[inside] += rng.uniform(-2.5, 2.5, (int(inside.sum()), 2))
    return v, Delaunay(v).simplices


def main() -> int:
    v, t = rectangle_mesh()
    rng = np.random.default_rng(1)
    corners = [int(np.argmin(np.hypot(*(v - c).T))) for c in ((0, 0), (600, 0), (0, 300), (600, 300))]
    many = np.r_[corners, rng.choice(np.setdiff1d(np.arange(len(v)), corners), 44, replace=False)]
    print(f"ARAP at the paper's size: {len(v):,} vertices, {len(t):,} triangles "
          f"(paper: 3,800 triangles, one solve 0.018 s)")
    rows = []
    for name, handles in (("4 handles", np.array(corners)), ("48 handles", many)):
        t_build = median_seconds(lambda: ArapSolver(v, t, handles), 3, repeat=5)
        solver = ArapSolver(v, t, handles)
        one_drag = dragging(solver, v, handles)

        t_solve = median_seconds(one_drag, 200)
        t_step1 = median_seconds(lambda: solver.similarity_step(v[handles]), 200)
        verdict = "ok" if t_solve <= TARGET_S else "MISS"
        rows.append((name, f"{t_build * 1e3:.1f} ms", f"{t_step1 * 1e3:.3f} ms", f"{t_solve * 1e3:.3f} ms",
                     f"{PAPER_SOLVE_S / t_solve:.0f}×", verdict))
    head = ("handles", "construction", "step 1 only", "solve (both)", "vs paper", f"≤ {TARGET_S * 1e3:.1f} ms")
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head))]
    for r in [head, *rows]:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)))
    return 0 if all(r[-1] == "ok" for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
