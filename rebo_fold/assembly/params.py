"""The juggler robot's geometric and actuation parameters (one frozen value).

Units at this interface: mm for lengths, N/m for stiffness, N·m for motor
torque.  The paper (arXiv 1910.13584) gives ``l_max = 88 mm``,
``l_min = 66 mm`` and ``K_s = 1035 N/m`` per spring; it gives neither the
plate circumradius ``d`` nor the pulley radius ``r_p``, so the defaults
``d = 35 mm`` and ``r_p = 10 mm`` (a 20 mm diameter tendon spool, our
choice) are assumptions.  With ``r_p = 10 mm`` the paper's ``l_min`` follows
from the torque limit ``tau_c = 0.2277 N·m``
(``l_min = l_max − (tau_c / r_p) / K_s``), see :meth:`from_torque_limit`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..errors import SpecError
from ..validate import number

# The range of each parameter: a bench-top robot, not a typo (mm, N/m).  A spring softer than
# 10 N/m cannot throw a ball: the hit would last minutes.
LIMITS = {"d": (1.0, 1000.0, "mm"), "l_max": (1.0, 2000.0, "mm"), "l_min": (0.1, 2000.0, "mm"),
          "pulley_radius": (0.5, 500.0, "mm"), "spring_stiffness": (10.0, 1e6, "N/m")}


@dataclass(frozen=True)
class JugglerParams:
    """Parameters of the three-REBO parallel juggler.

    ``d``: circumradius of the triangular plates (leg attachment radius), mm.
    ``l_max``: actuator (REBO) rest length, also the motor zero ``l_0``, mm.
    ``l_min``: shortest actuator length the motors can hold, mm.
    ``pulley_radius``: tendon spool radius ``r_p``, mm.
    ``spring_stiffness``: ``K_s`` of one REBO, N/m (three act in parallel).
    """

    d: float = 35.0
    l_max: float = 88.0
    l_min: float = 66.0
    pulley_radius: float = 10.0
    spring_stiffness: float = 1035.0

    def __post_init__(self) -> None:
        for name, (lo, hi, unit) in LIMITS.items():
            value = getattr(self, name)
            value = value.item() if hasattr(value, "item") else value      # numpy scalars become floats
            object.__setattr__(self, name, number(value, name, lo, hi, unit=unit, example=getattr(JugglerParams, name)))
        if self.l_min >= self.l_max:
            raise SpecError("l_min", f"= {self.l_min} mm must be below l_max = {self.l_max} mm",
                            f"l_min = {0.75 * self.l_max:g}")
        # Every reachable tilt must stay inside the arccos domains of the
        # forward map; the worst case is a corner of the length cube.
        worst = self.max_tilt_cos2()
        if worst >= 1.0:
            d_ok = self.d * math.sqrt(worst) * 1.01
            raise SpecError("d", f"= {self.d} mm is too small for the stroke {self.stroke:g} mm: a corner "
                            f"of the workspace leaves the arccos domain (cos²θ + cos²φ = {worst:.3g} ≥ 1)",
                            f"d ≥ {d_ok:.3g}")

    @property
    def l_0(self) -> float:
        """Motor zero: the paper sets ``l_0 = l_max`` (springs at rest)."""
        return self.l_max

    @property
    def stroke(self) -> float:
        """``l_max − l_min``, mm: also the largest pre-compression."""
        return self.l_max - self.l_min

    @property
    def effective_stiffness(self) -> float:
        """``K_es = 3·K_s``, N/m: the three springs act in parallel on the paddle."""
        return 3.0 * self.spring_stiffness

    @property
    def torque_limit(self) -> float:
        """Motor torque (N·m) implied by ``l_min``: ``tau_c = K_s·(l_max − l_min)·r_p``."""
        return self.spring_stiffness * (self.stroke * 1e-3) * (self.pulley_radius * 1e-3)

    @property
    def motor_angle_range(self) -> tuple[float, float]:
        """Motor angles (degrees) for ``l_min`` and ``l_max``; negative means tendon wound in."""
        return (math.degrees(-self.stroke / self.pulley_radius), 0.0)

    def max_tilt_cos2(self) -> float:
        """Largest ``cos²θ + cos²φ`` over the corners of ``[l_min, l_max]³``."""
        worst = 0.0
        for l1 in (self.l_min, self.l_max):
            for l2 in (self.l_min, self.l_max):
                for l3 in (self.l_min, self.l_max):
                    ct = (-2 * l1 + l2 + l3) / (6 * self.d)
                    cp = (-l2 + l3) / (2 * math.sqrt(3) * self.d)
                    worst = max(worst, ct * ct + cp * cp)
        return worst

    @classmethod
    def from_torque_limit(cls, torque_limit: float, **kwargs) -> JugglerParams:
        """Parameters whose ``l_min`` comes from the motor torque limit ``tau_c`` (N·m).

        ``l_min = l_max − (tau_c / r_p) / K_s``: the motor can hold a spring
        compressed until the spring force ``K_s·(l_max − l)`` equals the tendon
        force ``tau_c / r_p``.
        """
        torque_limit = number(torque_limit, "torque_limit", 1e-4, 100.0, unit="N·m", example=0.2277)
        kwargs.pop("l_min", None)
        # Validate the other fields first (with a placeholder l_min just below l_max).
        l_max = float(kwargs.get("l_max", cls.l_max))
        base = cls(**{**kwargs, "l_min": 0.999 * l_max}) if l_max > 0 else cls(**{**kwargs, "l_min": 1.0})
        force = torque_limit / (base.pulley_radius * 1e-3)          # N on the tendon
        l_min = base.l_max - force / base.spring_stiffness * 1e3    # mm
        if l_min <= 0:
            feasible = 0.9 * base.l_max * 1e-3 * base.spring_stiffness * base.pulley_radius * 1e-3
            raise SpecError("torque_limit", f"= {torque_limit} N·m would compress the springs past zero "
                            f"length (l_min = {l_min:.3g} mm)", f"torque_limit ≤ {feasible:.3g}")
        return replace(base, l_min=l_min)

    def as_dict(self) -> dict[str, float]:
        return {"d_mm": self.d, "l_max_mm": self.l_max, "l_min_mm": self.l_min,
                "pulley_radius_mm": self.pulley_radius, "spring_stiffness_N_per_m": self.spring_stiffness,
                "effective_stiffness_N_per_m": self.effective_stiffness, "torque_limit_Nm": self.torque_limit}
