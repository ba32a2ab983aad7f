"""The method interface: observation + interaction context -> support action (+ optional per-point
scores), and the protocol's completion of an orientation from a support point and direction."""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..geometry import rotation_from_axes, rotation_from_direction, rotations_from_axes, rotations_from_directions
from ..tasks.observation import Observation
from ..tasks.support import SupportAction


from ..provenance import FIRST_REVISION, BehaviourChange, revision_from  # noqa: F401 (FIRST_REVISION: registry)


def _fingers_radial(task: str) -> bool:
    from ..tasks.defaults import task_defaults

    return task_defaults(task).fingers_radial


def _radial(obs: Observation, points: np.ndarray) -> np.ndarray:
    """(C, 3) horizontal directions from the base's observed centroid to the points."""
    radial = np.asarray(points, dtype=np.float64) - obs.base_points[:, :3].mean(axis=0)
    radial[:, 2] = 0.0
    return radial


def protocol_action(obs: Observation, point, direction) -> SupportAction:
    """The support action at p_sp = point approached from `direction`, its orientation completed as
    the protocol defines: roll 0, or, on a task whose support grasps across a wall (pick-up's
    `support_fingers_radial`), the fingers opening along the radial from the base's centroid."""
    p = np.asarray(point, dtype=np.float64)
    if _fingers_radial(obs.task):
        return SupportAction(p, rotation_from_axes(direction, _radial(obs, p[None])[0]))
    return SupportAction(p, rotation_from_direction(direction))


def protocol_rotations(obs: Observation, points: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """(C, 3, 3): `protocol_action`'s orientations for many candidates at once."""
    if _fingers_radial(obs.task):
        return rotations_from_axes(directions, _radial(obs, points))
    return rotations_from_directions(directions)


def clear_of_failed(xyz: np.ndarray, context, radius: float) -> np.ndarray:
    """(N,) bool: the points at least `radius` from every earlier failed support of the episode
    (a sampler's next try goes elsewhere)."""
    keep = np.ones(len(xyz), bool)
    for c in context:
        if c.action is not None:
            keep &= np.linalg.norm(xyz - c.action.point, axis=1) >= radius
    return keep


@dataclass(frozen=True)
class ContextEntry:
    """One earlier failed attempt of this episode: (O, u, m) plus its scalar outcome."""

    observation: Observation
    action: SupportAction | None
    m: np.ndarray            # (3, 4) relative SE(3) of the base over the attempt (start frame)
    translation: float
    rotation: float
    reason: str
    motion: np.ndarray | None = None  # (6,) world-frame translation (m) + rotation vector (rad)


@dataclass(frozen=True)
class Decision:
    action: SupportAction | None          # None = do not support
    scores: np.ndarray | None = None      # (N,) per base point in [0, 1], for visualisation
    candidates: np.ndarray | None = None  # (K, 3) points the method considered best
    # method-specific trace for recordings (the llm method: its views, answer text and pixel)
    record: dict | None = None


class SupportMethod(ABC):
    """Base class. `needs_env` methods (the oracle) also receive the env to simulate what-ifs."""

    name = "method"
    needs_env = False
    # failure reasons that say the method could not reach what it depends on (an endpoint), not that
    # its support failed: a run in which every attempt fails so is no success rate (eval/runner.py)
    transport_reasons: frozenset = frozenset()
    # the changes of the method's behaviour that its config() does not show (a fixed bug, a new
    # rule), each on the tasks it touched: the revision on a task (part of a stored cell's identity,
    # so older cells read as stale) is derived from them (provenance.revision_from)
    behaviour_changes: tuple[BehaviourChange, ...] = ()
    # what `a3d-bench methods` says it is: "rule" (a baseline from geometry alone), "learned", "LLM-guided",
    # "privileged reference" (reads the simulator), "reference" (none), "data sampler" (made for datasets)
    role: str = "rule"
    revisions: dict[str, int] = {}  # a method from outside may still give its revisions as numbers

    def bind(self, task: str) -> None:
        """Called once before the first episode with the task it will run on: load what depends on
        the task here (a checkpoint) so that a mismatch is a clear error, not failed attempts."""

    def reset(self, episode_seed: int) -> None:
        """Called at the start of every episode (re-seed internal randomness here)."""

    @abstractmethod
    def act(self, obs: Observation, context: list[ContextEntry], env=None) -> Decision:
        ...

    def config(self) -> dict:
        return {}

    def transport_target(self) -> str:
        """What a transport failure could not reach (for the message), e.g. an endpoint's URL."""
        return ""

    @classmethod
    def revision_on(cls, task: str) -> int:
        """The revision this method runs at on `task` now (from its declared behaviour changes, or
        the numbers of an outside method's `revisions`)."""
        if cls.revisions:
            return cls.revisions.get(task, FIRST_REVISION)
        return revision_from(cls.behaviour_changes, task)

    def identity(self, task: str) -> dict:
        """What a stored result on `task` was made with: config() plus the task's revision."""
        return {**self.config(), "revision": self.revision_on(task)}
