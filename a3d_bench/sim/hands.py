"""The support's hand: what its fingers can do when they close on a part (pick-up's rim grasp).

Two hands, each a frozen `HandSpec` with its numbers and their sources:
  SPRING_HAND  benchmark 0.3/0.4's on every task, and 1.0's blocking support on screw, push and pull
               (its pads; its fingers never close there): ManiSkill's floating Panda gripper as shipped (finger PD 1e3 N/m to a
               target 1 cm past closed, force limit 100 N that the spring never reaches, pad
               friction 2.0, a 10 cm torsional patch), the hand fixed where it was placed;
  FRANKA_HAND  benchmark 1.0's pick-up support, a Franka Hand: each finger force-limited to the hand's continuous
               grasping force, a drive stiff enough that the limit always binds on contact, pads of
               the real fingertip's size and friction, and a compliant close: while the fingers
               close the hand floats along its finger axis (as an arm under impedance control
               yields), so it centres on the wall and both fingers pinch it.
Which hand a task uses is part of the task's definition (A3DSupportEnv.support_hand), versioned
with the task, not a user setting.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class HandSpec:
    name: str
    finger_force_limit: float   # N per finger: the drive's force limit
    finger_stiffness: float     # N/m: the finger drive toward its (closed) target
    finger_damping: float       # N s/m
    pad_friction: float         # static = dynamic friction of the finger pads
    pad_patch_radius: float     # m: PhysX's torsional friction patch radius of a finger contact
    stroke: float               # m: both fingers together, fully open
    compliant_close: bool       # the hand floats along its finger axis while the fingers close

    def __post_init__(self):
        if not (self.finger_force_limit > 0 and self.finger_stiffness > 0 and self.finger_damping >= 0
                and self.pad_friction > 0 and self.pad_patch_radius > 0 and self.stroke > 0):
            raise ValueError(f"HandSpec {self.name!r}: every number must be positive: {self}")

    def urdf_config(self) -> dict:
        """ManiSkill's urdf_config for the floating gripper's finger links with these pads."""
        link = dict(material="pad", patch_radius=self.pad_patch_radius, min_patch_radius=self.pad_patch_radius)
        return dict(_materials=dict(pad=dict(static_friction=self.pad_friction, dynamic_friction=self.pad_friction,
                                             restitution=0.0)),
                    link=dict(panda_leftfinger=dict(link), panda_rightfinger=dict(link)))


# ManiSkill 3's FloatingPandaGripper as shipped (mani_skill/agents/robots/floating_panda_gripper)
SPRING_HAND = HandSpec("spring", finger_force_limit=100.0, finger_stiffness=1e3, finger_damping=1e2,
                       pad_friction=2.0, pad_patch_radius=0.1, stroke=0.08, compliant_close=False)

# Franka Hand: grasping force 70 N continuous (140 N peak) and 80 mm stroke (Franka Emika, Panda
# datasheet / FCI documentation of the Franka Hand); the fingertip pad is 17 x 17 mm with sliding
# friction 1 (MuJoCo Menagerie, franka_emika_panda/panda.xml: fingertip_pad_collision_1, half size
# 8.5 mm; friction "1 0.005 0.0001"). A drive of 1e4 N/m to 1 cm past closed pushes >= 100 N before
# its limit, so on any wall the 70 N limit is what presses (tests/sim/test_franka_hand.py).
FRANKA_HAND = HandSpec("franka", finger_force_limit=70.0, finger_stiffness=1e4, finger_damping=1e2,
                       pad_friction=1.0, pad_patch_radius=0.0085, stroke=0.08, compliant_close=True)

HANDS = {h.name: h for h in (SPRING_HAND, FRANKA_HAND)}
