"""Published parameters of the Taga (1991) walker, as frozen dataclasses.

Every value is the one printed in the appendix (see docs/model.md). Names follow docs/model.md so
that a scenario can override any of them by name (``WalkerParams.with_overrides``).
SI units throughout: kg, m, s, N, N·m.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field, fields

KNEE_STOP_READINGS = ("b", "a", "printed")
HIP_VISCOSITY_FORMS = ("angle", "linear", "off")


class ParameterError(ValueError):
    """A parameter value is invalid; the message names the parameter."""


@dataclass(frozen=True)
class Body:
    """Segment masses (kg), lengths (m) and inertias (kg·m², about the centre of mass).

    ``I1``/``I2`` default to the slender-rod value m·l²/12 of the paper.
    """

    M: float = 48.0  # trunk, a point mass at the hip
    m1: float = 7.0  # thigh
    l1: float = 0.5
    m2: float = 4.0  # shank
    l2: float = 0.6
    g: float = 9.8  # gravity, m/s²
    I1: float | None = None
    I2: float | None = None

    def __post_init__(self):
        if self.I1 is None:
            object.__setattr__(self, "I1", self.m1 * self.l1**2 / 12.0)
        if self.I2 is None:
            object.__setattr__(self, "I2", self.m2 * self.l2**2 / 12.0)


@dataclass(frozen=True)
class Joints:
    """Passive joint elements.

    b1: hip viscosity (N·m·s/rad per rad of swing angle), b2: knee viscosity (N·m·s/rad),
    bk: knee-stop viscosity (N·m·s/rad²), kk: knee-stop stiffness (N·m/rad, or N·m for the
    printed step reading). ``knee_stop``: "b" = {b2 + bk f(q)} q' + kk f(q) (default),
    "a" = {b2 + bk h(q)} q' + kk f(q), "printed" = {b2 + bk f(q)} q' + kk h(q).
    ``hip_viscosity``: "angle" = b1 |x5 − π/2| x5' (default), "linear" = b1 x5', "off".
    """

    b1: float = 10.0
    b2: float = 10.0
    bk: float = 1000.0
    kk: float = 10000.0
    knee_stop: str = "b"
    hip_viscosity: str = "angle"


@dataclass(frozen=True)
class Ground:
    """Visco-elastic ground: kg stiffness (N/m), bg damping (N·s/m, acts while moving down)."""

    kg: float = 10000.0
    bg: float = 1000.0


@dataclass(frozen=True)
class TorqueGains:
    """Torque per unit neuron output (N·m): p{f,e}{h,k,a} = flexor/extensor of hip, knee, ankle."""

    pfh: float = 15.0
    peh: float = 85.0
    pfk: float = 15.0
    pek: float = 15.0
    pfa: float = 100.0
    pea: float = 75.0


@dataclass(frozen=True)
class Neural:
    """Matsuoka rhythm generator: time constants (s), adaptation gain, weights (dimensionless).

    Neurons 1–4 (hips) use ``tau_hip``/``tau_prime_hip``; 5–12 (knees, ankles) use
    ``tau_knee_ankle``/``tau_prime_knee_ankle``. Weights: ``w_fe`` flexor↔extensor of each
    pair, ``w_rl`` left↔right hips, ``w_hka`` hip → knee and ankle extensors.
    """

    tau_hip: float = 0.05
    tau_prime_hip: float = 0.6
    tau_knee_ankle: float = 0.025
    tau_prime_knee_ankle: float = 0.3
    beta: float = 2.5
    w_fe: float = -2.0
    w_rl: float = -1.0
    w_hka: float = -1.0


@dataclass(frozen=True)
class Feedback:
    """Sensory feedback gains a1..a8 (per rad, per rad/s for a8; docs/model.md, Sensory feedback)."""

    a1: float = 1.5
    a2: float = 1.0
    a3: float = 1.5
    a4: float = 1.5
    a5: float = 3.0
    a6: float = 1.5
    a7: float = 3.0
    a8: float = 1.5


_GROUPS = ("body", "joints", "ground", "torques", "neural", "feedback")


@dataclass(frozen=True)
class WalkerParams:
    """All parameters of one walker; ``u0`` is the tonic input to every neuron (5.5 walks)."""

    body: Body = field(default_factory=Body)
    joints: Joints = field(default_factory=Joints)
    ground: Ground = field(default_factory=Ground)
    torques: TorqueGains = field(default_factory=TorqueGains)
    neural: Neural = field(default_factory=Neural)
    feedback: Feedback = field(default_factory=Feedback)
    u0: float = 5.5

    def __post_init__(self):
        validate(self)

    @staticmethod
    def names() -> list[str]:
        """Every parameter name accepted by ``with_overrides``."""
        out = ["u0"]
        for g in _GROUPS:
            out += [f.name for f in fields(WalkerParams.__dataclass_fields__[g].default_factory)]
        return out

    def get(self, name: str):
        if name == "u0":
            return self.u0
        for g in _GROUPS:
            group = getattr(self, g)
            if name in group.__dataclass_fields__:
                return getattr(group, name)
        raise ParameterError(f"unknown parameter {name!r}; known: {', '.join(self.names())}")

    def with_overrides(self, overrides: dict | None = None, **kw) -> "WalkerParams":
        """A copy with parameters replaced by their names in docs/model.md, e.g. ``{"l1": 0.52}``."""
        changes = dict(overrides or {}, **kw)
        top = {}
        per_group: dict[str, dict] = {g: {} for g in _GROUPS}
        for name, value in changes.items():
            if name == "u0":
                top["u0"] = value
                continue
            for g in _GROUPS:
                if name in getattr(self, g).__dataclass_fields__:
                    per_group[g][name] = value
                    break
            else:
                raise ParameterError(f"unknown parameter {name!r}; known: {', '.join(self.names())}")
        for g, ch in per_group.items():
            if ch:
                group = getattr(self, g)
                if g == "body":  # inertias follow a changed mass or length unless given
                    ch.setdefault("I1", None if ("m1" in ch or "l1" in ch) else group.I1)
                    ch.setdefault("I2", None if ("m2" in ch or "l2" in ch) else group.I2)
                top[g] = dataclasses.replace(group, **ch)
        return dataclasses.replace(self, **top)


def validate(p: WalkerParams, check_oscillation: bool = False) -> None:
    """Raise ParameterError naming the first invalid parameter.

    ``check_oscillation`` also asks each oscillator pair to satisfy eq. 5 (docs/model.md, Neural rhythm generator),
    1 + τ/τ' < −w_fe < 1 + β, for the hip and for the knee/ankle time constants.
    """
    positive = {
        "M": p.body.M, "m1": p.body.m1, "l1": p.body.l1, "m2": p.body.m2, "l2": p.body.l2,
        "I1": p.body.I1, "I2": p.body.I2,
        "tau_hip": p.neural.tau_hip, "tau_prime_hip": p.neural.tau_prime_hip,
        "tau_knee_ankle": p.neural.tau_knee_ankle,
        "tau_prime_knee_ankle": p.neural.tau_prime_knee_ankle,
    }
    non_negative = {
        "g": p.body.g, "b1": p.joints.b1, "b2": p.joints.b2, "bk": p.joints.bk,
        "kk": p.joints.kk, "kg": p.ground.kg, "bg": p.ground.bg, "beta": p.neural.beta,
    }
    for name, v in {**positive, **non_negative, "u0": p.u0}.items():
        if not isinstance(v, (int, float)) or isinstance(v, bool) or v != v or abs(v) == float("inf"):
            raise ParameterError(f"parameter {name} must be a finite number, got {v!r}")
    for name, v in positive.items():
        if v <= 0:
            raise ParameterError(f"parameter {name} must be > 0, got {v}")
    for name, v in non_negative.items():
        if v < 0:
            raise ParameterError(f"parameter {name} must be >= 0, got {v}")
    if p.joints.knee_stop not in KNEE_STOP_READINGS:
        raise ParameterError(f"parameter knee_stop must be one of {KNEE_STOP_READINGS}, got {p.joints.knee_stop!r}")
    if p.joints.hip_viscosity not in HIP_VISCOSITY_FORMS:
        raise ParameterError(
            f"parameter hip_viscosity must be one of {HIP_VISCOSITY_FORMS}, got {p.joints.hip_viscosity!r}")
    if check_oscillation:
        n = p.neural
        for tau_name, tau, taup_name, taup in (
            ("tau_hip", n.tau_hip, "tau_prime_hip", n.tau_prime_hip),
            ("tau_knee_ankle", n.tau_knee_ankle, "tau_prime_knee_ankle", n.tau_prime_knee_ankle),
        ):
            lo, hi = 1.0 + tau / taup, 1.0 + n.beta
            if not lo < -n.w_fe < hi:
                raise ParameterError(
                    f"parameters {tau_name}={tau}, {taup_name}={taup}: oscillation condition "
                    f"1 + tau/tau' < -w_fe < 1 + beta fails ({lo:.4g} < {-n.w_fe:.4g} < {hi:.4g} is false)")
