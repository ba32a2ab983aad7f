"""Applying an episode's hidden parameters (tasks/hidden.py) to the scene's physics.

A mixin of `A3DSupportEnv`. The shared parameters act on the base part and the table:
`mass_scale` (the base's mass and inertia, as a denser material) and `friction_scale` (the
friction of the base's and the table's materials, so base-table and gripper-base contacts both
change). Each task applies its own ones in `_apply_task_hidden` (thread hand and torque, rail
friction and asymmetry, centre-of-mass offset). Values are applied from the nominal physics
recorded when the scene was built, so `set_hidden` can switch draws inside one scene: the
oracle-blind method imagines other draws from a snapshot and restores the true one.
"""
from __future__ import annotations

from ..sim.builders import rigid_component, static_component
from .hidden import draw_hidden, selected


class HiddenDynamics:
    """Mixin: the episode's hidden draw, its application to the physics, privileged state."""

    hidden_prior: tuple = ()  # the task's HiddenParam prior (tasks/hidden.py)

    def _check_hidden_config(self) -> None:
        selected(self.hidden_prior, self.cfg.hidden)  # raises HiddenConfigError naming valid names

    def _draw_hidden(self) -> None:
        self.hidden = draw_hidden(self.hidden_prior, self._a3d_seed, self.cfg.hidden)

    def _record_nominal_physics(self) -> None:
        body = rigid_component(self.active.base)
        self._nominal_mass = (float(body.mass), body.inertia.copy(), body.cmass_local_pose)
        table = static_component(self.scene.actors["table"])
        materials = {}
        for comp in (body, table):
            for shape in comp.collision_shapes:
                m = shape.physical_material
                materials[id(m)] = (m, m.static_friction, m.dynamic_friction)
        self._nominal_materials = list(materials.values())

    def set_hidden(self, hidden: dict) -> None:
        """Make `hidden` (a full draw: every name of the prior) the physics of this scene."""
        missing = sorted({p.name for p in self.hidden_prior} - set(hidden))
        if missing:
            raise ValueError(f"hidden draw lacks {missing}")
        self.hidden = {k: float(v) for k, v in hidden.items()}
        body = rigid_component(self.active.base)
        mass, inertia, _ = self._nominal_mass
        s = self.hidden.get("mass_scale", 1.0)
        body.mass = mass * s
        body.inertia = inertia * s
        f = self.hidden.get("friction_scale", 1.0)
        for m, static, dynamic in self._nominal_materials:
            m.static_friction, m.dynamic_friction = static * f, dynamic * f
        self._apply_task_hidden(self.hidden)

    def _apply_task_hidden(self, hidden: dict) -> None:
        """Task-specific hidden physics (subclasses)."""

    def privileged(self) -> dict:
        """What only the simulator knows: the hidden draw and the operation's true direction. For
        methods that declare `needs_env` (the oracle) and for result/dataset labels, never for the
        observation."""
        return {"hidden": dict(self.hidden), "op_direction": self.operation_direction()}
