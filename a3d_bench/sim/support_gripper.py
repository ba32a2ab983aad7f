"""The floating Panda support gripper with a configurable root PD (stiffness decides what it can resist).

The stock FloatingPandaGripper's root PD (1e3 N/m) is too soft to support anything (20 N
moves it 2 cm). This agent keeps its URDF but exposes the root stiffness, damping and force
limit; `support_gripper_class` makes a subclass for one setting so every env can choose its own.
Only `pd_joint_pos` is offered: the support executor drives the root joints directly.
"""
from __future__ import annotations

from functools import lru_cache

from mani_skill.agents.controllers import PDJointPosControllerConfig, PDJointPosMimicControllerConfig
from mani_skill.agents.registration import register_agent
from mani_skill.agents.robots.floating_panda_gripper import FloatingPandaGripper

from .gripper_shape import TCP_OFFSET  # noqa: F401  (re-exported: the hand's geometry lives there)
from .hands import SPRING_HAND, HandSpec


@register_agent()
class SupportGripper(FloatingPandaGripper):
    uid = "a3d_support_gripper"
    root_stiffness = 1e4  # N/m (and N m / rad for the rotations)
    root_damping = 200.0
    root_force_limit = 300.0

    @property
    def _controller_configs(self):
        root = PDJointPosControllerConfig(
            joint_names=self.root_joint_names, lower=None, upper=None, stiffness=self.root_stiffness,
            damping=self.root_damping, force_limit=self.root_force_limit, normalize_action=False)
        gripper = PDJointPosMimicControllerConfig(
            self.gripper_joint_names, -0.01, 0.04, self.gripper_stiffness, self.gripper_damping,
            self.gripper_force_limit,
            mimic={"panda_finger_joint2": {"joint": "panda_finger_joint1"}})
        return dict(pd_joint_pos=dict(root=root, gripper=gripper))


@lru_cache(maxsize=None)
def support_gripper_class(stiffness: float, damping: float, force_limit: float,
                          hand: HandSpec = SPRING_HAND) -> type[SupportGripper]:
    """A SupportGripper subclass with the given root PD and hand (cached: one class per setting)."""
    if stiffness == SupportGripper.root_stiffness and damping == SupportGripper.root_damping \
            and force_limit == SupportGripper.root_force_limit and hand == SPRING_HAND:
        return SupportGripper
    attrs = {"root_stiffness": float(stiffness), "root_damping": float(damping),
             "root_force_limit": float(force_limit)}
    if hand != SPRING_HAND:
        attrs |= {"gripper_stiffness": hand.finger_stiffness, "gripper_damping": hand.finger_damping,
                  "gripper_force_limit": hand.finger_force_limit, "urdf_config": hand.urdf_config()}
    return type(f"SupportGripper_k{stiffness:g}_{hand.name}", (SupportGripper,), attrs)
