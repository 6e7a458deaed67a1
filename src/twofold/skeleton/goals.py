"""IK goals stored in a model: a chain's end keyframed to targets in time (Di Fiore et al. §3.2.4).

The paper keys a character "by orienting skeleton bones in time", and notes that key frames "could
also be specified by exploiting inverse kinematics". An `IKGoal` is that second way as authored data:
a chain of bones (each the parent of the next) and a keyframed target position for the end of its last
bone, in skeleton space (the units of the bones' heads and lengths). At every time the animation is
sampled, the bones' keyed rotations come first (forward kinematics), then each goal in file order
moves its chain so that the end reaches the target from there:

- ``"chain"``: the general solver with joint limits (`twofold.skeleton.ik.solve_chain`);
- ``"two-bone"``: the analytic solver of a two-bone chain (`solve_two_bone`), bending toward ``bend``
  (a world direction; None keeps the current bend plane). It ignores joint limits.

A target out of reach is not an error: the chain stretches toward it, and the sampler reports how far
short the end stays (`GoalReport`), which the evaluator turns into a frame warning.

Targets are keyframed like the scene's values (`twofold.scene.keyframes.Track`: linear or smooth,
with easing); between and outside the keys they follow the track's rules.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from twofold.scene.keyframes import Track

GoalSolver = Literal["chain", "two-bone"]
GOAL_SOLVERS: tuple[str, ...] = ("chain", "two-bone")


@dataclass(frozen=True, eq=False)
class IKGoal:
    """The end of ``chain``'s last bone keyed to ``target`` (a track of (x, y, z) positions)."""

    chain: tuple[str, ...]
    target: Track
    solver: GoalSolver = "chain"
    #: for ``"two-bone"``: the world direction the middle joint bends toward; None keeps the current bend
    bend: tuple[float, float, float] | None = None
    id: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "chain", tuple(self.chain))
        if self.bend is not None:
            object.__setattr__(self, "bend", tuple(float(c) for c in self.bend))

    @property
    def label(self) -> str:
        return self.id if self.id is not None else "→".join(self.chain)


@dataclass(frozen=True)
class GoalReport:
    """How one goal did at one time: ``distance`` from the chain's end to its target after solving."""

    goal: str
    reached: bool
    distance: float
    target: tuple[float, float, float]


def goal_problems(goals: tuple[IKGoal, ...], bone_ids: set[str], parents: dict[str, str | None],
                  place: str = "/skeleton/ik") -> list[tuple[str, str]]:
    """The rules of IK goals, at their JSON pointers: known bones, a parent chain, a usable target track."""
    out: list[tuple[str, str]] = []
    for g, goal in enumerate(goals):
        where = f"{place}/{g}"
        if not goal.chain:
            out.append((f"{where}/chain", f"IK goal {goal.label}: the chain names no bone"))
        missing = [b for b in goal.chain if b not in bone_ids]
        for b in missing:
            out.append((f"{where}/chain/{goal.chain.index(b)}", f"IK goal {goal.label}: no bone {b!r} in the skeleton"))
        if not missing:
            for k in range(1, len(goal.chain)):
                if parents.get(goal.chain[k]) != goal.chain[k - 1]:
                    out.append((f"{where}/chain/{k}", f"IK goal {goal.label}: bone {goal.chain[k]!r} follows "
                                                      f"{goal.chain[k - 1]!r}, but its parent is "
                                                      f"{parents.get(goal.chain[k])!r}"))
        if goal.solver not in GOAL_SOLVERS:
            out.append((f"{where}/solver", f"IK goal {goal.label}: solver must be one of {', '.join(GOAL_SOLVERS)}, "
                                           f"got {goal.solver!r}"))
        elif goal.solver == "two-bone" and len(goal.chain) != 2:
            out.append((f"{where}/chain", f"IK goal {goal.label}: the two-bone solver needs 2 bones, "
                                          f"got {len(goal.chain)}"))
        keys = goal.target.keys
        if not keys:
            out.append((f"{where}/target", f"IK goal {goal.label}: the target has no keys"))
        previous = -np.inf
        for j, key in enumerate(keys):
            if len(key.value) != 3 or not all(np.isfinite(key.value)):
                out.append((f"{where}/target/keys/{j}/value", f"IK goal {goal.label}, target key {j}: expected 3 "
                                                              f"finite numbers (x, y, z), got {list(key.value)}"))
            if not np.isfinite(key.time) or key.time <= previous:
                out.append((f"{where}/target/keys/{j}/time", f"IK goal {goal.label}, target key {j}: time "
                                                             f"{key.time:g} is not after the previous key's {previous:g}"))
            previous = key.time
    return out


class GoalSolverSet:
    """A model's goals compiled for sampling: their target curves, solved in file order at a time."""

    def __init__(self, goals: tuple[IKGoal, ...]) -> None:
        from twofold.scene.keyframes import TrackCurve

        self.goals = goals
        self._curves = [TrackCurve(g.target) for g in goals]

    def apply(self, rig: object, rotations: NDArray[np.float64], time: float
              ) -> tuple[NDArray[np.float64], list[GoalReport]]:
        """``rotations`` (B, 4) after every goal has moved its chain at ``time``, and a report per goal."""
        from twofold.skeleton.ik import solve_chain, solve_two_bone

        reports = []
        for goal, curve in zip(self.goals, self._curves, strict=True):
            target = curve.sample(np.array([time]))[0]
            if goal.solver == "two-bone":
                result = solve_two_bone(rig, goal.chain[0], goal.chain[1], target,  # type: ignore[arg-type]
                                        bend_direction=goal.bend, rotations=rotations, tolerance=1e-6)
            else:
                result = solve_chain(rig, goal.chain, target, rotations=rotations)  # type: ignore[arg-type]
            rotations = result.rotations
            reports.append(GoalReport(goal.label, bool(result.reached), float(result.distance),
                                      (float(target[0]), float(target[1]), float(target[2]))))
        return rotations, reports
