"""IK goals stored in a model: chains keyed to targets in time, solved after the bone tracks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from twofold.cli import main
from twofold.errors import ModelError
from twofold.io.jsonfile import document_from_model, loads
from twofold.model import DeriveSwitches, KeyDrawing, Model, Stroke
from twofold.scene.keyframes import Track
from twofold.skeleton import (
    AnimationSampler,
    Attachment,
    Bone,
    HingeLimit,
    Skeleton,
    SkeletonAnimation,
    pose_skeleton,
)
from twofold.skeleton.goals import IKGoal

OFF = DeriveSwitches(False, False, False)
T = np.linspace(0, 2 * np.pi, 8, endpoint=False)


def dot(r: float) -> np.ndarray:
    return np.c_[r * np.sin(T), -r * np.cos(T)]


def reaching_arm(target: Track, solver: str = "chain", limit: HingeLimit | None = None) -> Model:
    """An upper arm (40) and a forearm (30) hanging down; a hand on the forearm's end."""
    skeleton = Skeleton((Bone("upper", length=40.0),
                         Bone("fore", parent="upper", length=30.0, limit=limit)))
    goal = IKGoal(("upper", "fore"), target, solver, bend=(0.0, 0.0, 1.0) if solver == "two-bone" else None,
                  id="reach")
    hand = Stroke("hand", (KeyDrawing(0, 0, dot(6) + [0, 30]), KeyDrawing(90, 0, dot(6) + [0, 30])), derive=OFF,
                  bone=Attachment("fore"))
    return Model((hand,), skeleton=skeleton, animation=SkeletonAnimation((), (goal,)))


def arm_end(model: Model, time: float) -> np.ndarray:
    assert model.skeleton is not None and model.animation is not None
    pose = pose_skeleton(model.skeleton, AnimationSampler(model.skeleton, model.animation).rotations(time))
    return pose.tails[pose.index("fore")]


SWEEP = Track.of([(0.0, (50.0, 20.0, 0.0)), (1.0, (-30.0, 40.0, 20.0))])


@pytest.mark.parametrize("solver", ["chain", "two-bone"])
def test_the_chain_end_follows_its_keyed_target(solver: str) -> None:
    m = reaching_arm(SWEEP, solver)
    for t in (0.0, 0.3, 1.0):
        target = SWEEP.at(t)
        np.testing.assert_allclose(arm_end(m, t), target, atol=1e-3)
        assert not any("IK goal" in w for w in m.pose(0, 0, time=t).warnings)


def test_the_stroke_on_the_chain_is_drawn_where_the_target_is() -> None:
    m = reaching_arm(SWEEP)
    frame = m.pose(0, 0, time=0.0)
    centre = frame.drawable("hand").points.mean(axis=0) - [m.canvas.width / 2, m.canvas.height / 2]
    # the hand is drawn 30 px down the forearm, i.e. at the forearm's tail, which the goal put at (50, 20)
    np.testing.assert_allclose(centre, [50.0, 20.0], atol=0.05)


def test_a_target_out_of_reach_stretches_the_chain_and_warns() -> None:
    far = Track.constant((200.0, 0.0, 0.0))
    m = reaching_arm(far)
    frame = m.pose(0, 0, time=0.0)  # no exception
    (line,) = [w for w in frame.warnings if "IK goal" in w]
    assert "reach" in line and "out of reach" in line and "130 short" in line
    np.testing.assert_allclose(arm_end(m, 0.0), [70.0, 0.0, 0.0], atol=1e-3)  # straight toward it


def test_the_chain_solver_respects_joint_limits() -> None:
    # the elbow bends only one way (0..90° about z); a target that would need the other way is not reached
    limit = HingeLimit((0.0, 0.0, 1.0), 0.0, 90.0)
    m = reaching_arm(Track.constant((-20.0, 30.0, 0.0)), "chain", limit)
    assert m.skeleton is not None and m.animation is not None
    rotations = AnimationSampler(m.skeleton, m.animation).rotations(0.0)
    angle = limit.angle_deg(rotations[1])
    assert -1e-6 <= angle <= 90.0 + 1e-6


def test_goals_round_trip_through_the_file() -> None:
    m = reaching_arm(Track.of([(0.0, (50.0, 20.0, 0.0), "in-out"), (1.0, (-30.0, 40.0, 20.0))], "smooth"),
                     "two-bone")
    doc = document_from_model(m)
    (entry,) = doc["skeleton"]["ik"]
    assert entry == {"id": "reach", "chain": ["upper", "fore"], "solver": "two-bone", "bend": [0, 0, 1],
                     "target": {"interpolation": "smooth",
                                "keys": [{"time": 0, "value": [50, 20, 0], "easing": "in-out"},
                                         {"time": 1, "value": [-30, 40, 20]}]}}
    again = loads(json.dumps(doc))
    for t in (0.0, 0.5, 1.0):
        np.testing.assert_allclose(arm_end(again, t), arm_end(m, t), atol=1e-9)


def _doc_with_goal(**goal: object) -> str:
    doc = document_from_model(reaching_arm(SWEEP))
    doc["skeleton"]["ik"][0].update(goal)
    return json.dumps(doc)


@pytest.mark.parametrize(("change", "pointer", "words"), [
    ({"chain": ["upper", "wrist"]}, "/skeleton/ik/0/chain/1", "no bone 'wrist'"),
    ({"chain": ["fore", "upper"]}, "/skeleton/ik/0/chain/1", "its parent is None"),
    ({"chain": ["upper"], "solver": "two-bone"}, "/skeleton/ik/0/chain", "needs 2 bones"),
    ({"target": {"keys": [{"time": 1, "value": [0, 0, 0]}, {"time": 0, "value": [1, 1, 1]}]}},
     "/skeleton/ik/0/target/keys/1/time", "not after the previous key"),
])
def test_bad_goals_are_reported_at_their_place(change: dict[str, object], pointer: str, words: str) -> None:
    with pytest.raises(ModelError) as err:
        loads(_doc_with_goal(**change))
    assert any(p == pointer and words in msg for p, msg in err.value.problems), err.value.problems


def test_validate_reports_a_bad_goal_without_a_traceback(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "arm.json"
    path.write_text(_doc_with_goal(chain=["upper", "wrist"]))
    code = main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert code != 0
    assert "/skeleton/ik/0/chain/1" in out + err and "Traceback" not in err


def test_solving_once_per_time_serves_every_view(monkeypatch: pytest.MonkeyPatch) -> None:
    from twofold.skeleton.goals import GoalSolverSet

    calls: list[float] = []
    apply = GoalSolverSet.apply

    def counted(self: GoalSolverSet, rig: object, rotations: np.ndarray, time: float):  # noqa: ANN202
        calls.append(time)
        return apply(self, rig, rotations, time)

    monkeypatch.setattr(GoalSolverSet, "apply", counted)
    m = reaching_arm(SWEEP)
    frames = [m.pose(yaw, 0, time=0.25) for yaw in range(0, 360, 45)]
    assert calls == [0.25]  # a turntable at one time solves the goals once
    m.pose(0, 0, time=0.5)
    assert calls == [0.25, 0.5]
    assert len({f.drawable("hand").points.tobytes() for f in frames}) > 1
