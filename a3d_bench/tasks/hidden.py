"""Hidden episode parameters (benchmark v0.3): kinematics and dynamics that only interaction reveals.

Each task declares a prior: one `HiddenParam` per quantity (thread hand, torque scale, masses,
frictions, rail asymmetry, centre-of-mass offset...). Every episode draws them from its own seed
on a separate random stream, so the visible randomisation (assembly, pose) of a seed is the same
whatever the hidden draw, and the same seed always gives the same draw. They change the physics
and are never in a method's observation; they are written into results and dataset rows as
`hidden_<name>` labels.

`TaskConfig.hidden` picks what is drawn: "all" (the benchmark), "none" (every parameter at its
nominal value: a v0.2-like episode), or comma-separated names (those drawn, the rest nominal: the
effect of one parameter alone).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError

HIDDEN_STREAM = 0x48494444  # the hidden draw's own stream: np.random.default_rng([seed, HIDDEN_STREAM])


class HiddenConfigError(ConfigError):
    """A `hidden` selection naming parameters the task does not have."""


@dataclass(frozen=True)
class HiddenParam:
    """One hidden quantity: uniform on [lo, hi], or one of `choices` with equal probability.

    `nominal` is its value when nothing is hidden (`hidden="none"`); it lies in the prior's range
    unless `nominal_off_prior` says the prior never draws it (pick-up's load: hidden="none" is the
    object with no load, while every benchmark episode carries one)."""

    name: str
    nominal: float
    lo: float | None = None
    hi: float | None = None
    choices: tuple[float, ...] = ()
    doc: str = ""
    nominal_off_prior: bool = False

    def __post_init__(self):
        if self.choices:
            if self.nominal not in self.choices and not self.nominal_off_prior:
                raise ValueError(f"hidden {self.name}: nominal {self.nominal} not in {self.choices}")
        elif self.lo is None or self.hi is None or self.lo > self.hi:
            raise ValueError(f"hidden {self.name}: needs lo <= hi or choices")
        elif not self.lo <= self.nominal <= self.hi and not self.nominal_off_prior:
            raise ValueError(f"hidden {self.name}: needs lo <= nominal <= hi (or nominal_off_prior=True)")

    def draw(self, rng: np.random.Generator) -> float:
        if self.choices:
            return float(self.choices[int(rng.integers(len(self.choices)))])
        return float(rng.uniform(self.lo, self.hi))

    def describe(self) -> str:
        dist = (f"one of {list(self.choices)}" if self.choices else f"uniform [{self.lo:g}, {self.hi:g}]")
        return f"{self.name}: {dist}, nominal {self.nominal:g}. {self.doc}"


# applied to every task's base part and the table (tasks/hidden_physics.py)
BASE_HIDDEN = (
    HiddenParam("mass_scale", 1.0, 0.7, 1.4, doc="the base's mass and inertia / the catalog's"),
    HiddenParam("friction_scale", 1.0, 0.7, 1.3, doc="the base's and the table's friction / nominal"),
)


def selected(prior: tuple[HiddenParam, ...], hidden: str) -> set[str]:
    """The names drawn from the prior for a `TaskConfig.hidden` value; the rest stay nominal."""
    names = [p.name for p in prior]
    if hidden == "all":
        return set(names)
    if hidden == "none":
        return set()
    want = [h.strip() for h in hidden.split(",") if h.strip()]
    unknown = [h for h in want if h not in names]
    if unknown or not want:
        raise HiddenConfigError(f"hidden={hidden!r}: unknown parameter(s) {unknown or [hidden]}; valid: 'all', "
                                f"'none' or comma-separated names from {names}")
    return set(want)


def draw_hidden(prior: tuple[HiddenParam, ...], seed: int, hidden: str = "all") -> dict[str, float]:
    """The episode's hidden parameters: every parameter is drawn (so a selection never shifts the
    others' values), then the unselected ones are set to nominal."""
    rng = np.random.default_rng([int(seed), HIDDEN_STREAM])
    pick = selected(prior, hidden)
    values = {p.name: p.draw(rng) for p in prior}
    return {p.name: (values[p.name] if p.name in pick else float(p.nominal)) for p in prior}


def draw_prior(prior: tuple[HiddenParam, ...], rng: np.random.Generator) -> dict[str, float]:
    """One draw from the prior with a caller's generator (oracle-blind's imagined episodes)."""
    return {p.name: p.draw(rng) for p in prior}
