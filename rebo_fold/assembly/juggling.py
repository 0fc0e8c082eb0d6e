"""The juggler's bounce: a hybrid flight/hit system (paper model, SI inside).

Coordinate ``y`` (m): height of the paddle surface (top plate) relative to
its rest position, i.e. the springs at rest length ``l_max``; the ball is a
point resting on it.  Reported heights are in mm above that rest position.

One bounce, starting from an apex ``h`` (ball at rest at ``y = h``):

1. **Fall** (flight, ``m·ÿ = −m·g``) to the paddle, which the motors hold at
   ``y = −p_com`` (pre-compressed).  Closed form: touchdown velocity
   ``v_c = −√(2g(h + p_com))``.
2. **Touchdown loss** (the ball–paddle loss model): the ball keeps the
   fraction ``e`` (its ``restitution``) of its speed.  This lumps the ball's
   own deformation (large for sand-filled medicine balls, small for shots)
   into one coefficient; with a paddle mass ``m_p > 0`` the ball then shares
   momentum with the paddle in a plastic impact, ``v+ = e·v_c·m/(m + m_p)``.
3. **Hit**: at contact the tendons are released and the spring pushes,
   ``(m + m_p)·ÿ = −K_es·y − B_s·ẏ − (m + m_p)·g`` with ``K_es = 3·K_s``,
   integrated by ``scipy.integrate.solve_ivp`` (DOP853) with events: the
   lowest point (non-terminal) and separation (terminal).
4. **Separation**: by default (the paper) when the spring reaches its rest
   length, ``y = 0`` moving up.  ``Separation.ZERO_FORCE`` instead ends the
   hit when the contact force ``−K_es·y − B_s·ẏ`` drops to zero, which is
   where a massless paddle would really let go when ``B_s > 0``
   (the two agree for ``B_s = 0``).
5. **Rise** (flight) to the next apex ``h' = y_e + v_e²/(2g)``; meanwhile the
   motors re-compress the spring to ``p_com``.  We assume they finish before
   the ball returns (check ``flight_time`` against your motors).

A hit that never reaches separation within 20 natural periods (too little
pre-compression, too much damping) is reported as ``captured``.  Compression
beyond ``hookean_limit`` (default 45 mm, roughly 2/3 of the REBO stroke,
after which layers stack and the linear spring no longer holds) is flagged
``beyond_hookean``.

Defaults that the paper does not give and that are ours: ``B_s = 5 N·s/m``,
restitution 0.9 for shots and 0.4 for medicine balls, massless paddle.
Calibrate them with :func:`rebo_fold.assembly.juggling_map.calibrate`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..choices import Separation
from ..errors import SpecError
from ..tolerances import TOL
from .params import JugglerParams

GRAVITY = 9.81   # m/s²


@dataclass(frozen=True)
class Ball:
    """A ball: mass (kg) and the fraction of touchdown speed it keeps (restitution)."""

    name: str
    mass: float
    restitution: float
    description: str = ""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise SpecError("mass", f"= {self.mass!r} kg must be positive", "mass = 1.0")
        if not (0 < self.restitution <= 1):
            raise SpecError("restitution", f"= {self.restitution!r} must be in (0, 1]", "restitution = 0.9")


BALLS = {
    "shot-1kg": Ball("shot-1kg", 1.0, 0.9, "1 kg shot, nearly elastic"),
    "shot-1.4kg": Ball("shot-1.4kg", 1.4, 0.9, "1.4 kg shot, nearly elastic"),
    "medicine-225g": Ball("medicine-225g", 0.225, 0.4, "225 g sand-filled medicine ball, highly damped"),
    "medicine-450g": Ball("medicine-450g", 0.45, 0.4, "450 g sand-filled medicine ball, highly damped"),
}


def get_ball(name: str) -> Ball:
    """A named ball; SpecError listing the names otherwise."""
    try:
        return BALLS[name]
    except KeyError:
        raise SpecError("ball", f"= {name!r} is not a known ball", ", ".join(BALLS)) from None


@dataclass(frozen=True)
class JugglingModel:
    """Everything one bounce depends on.  Units: mm, kg, N·s/m, m/s²."""

    ball: Ball = BALLS["shot-1kg"]
    precompression: float = 12.5        # p_com, mm
    damping: float = 5.0                # B_s, N·s/m
    robot: JugglerParams = field(default_factory=JugglerParams)
    paddle_mass: float = 0.0            # kg moving with the ball during the hit
    separation: Separation = Separation.REST_LENGTH
    hookean_limit: float = 45.0         # mm of compression
    gravity: float = GRAVITY
    flight: str = "exact"               # "exact" (closed form) or "ivp" (solve_ivp with events)
    rtol: float = 1e-10

    def __post_init__(self) -> None:
        stroke = self.robot.stroke
        if not (math.isfinite(self.precompression) and 0 < self.precompression <= stroke + TOL.tiny):
            raise SpecError("precompression", f"= {self.precompression!r} mm must be in (0, {stroke:g}] "
                            f"(l_max − l_min)", f"precompression = {min(12.5, stroke):g}")
        if not (math.isfinite(self.damping) and self.damping >= 0):
            raise SpecError("damping", f"= {self.damping!r} N·s/m must be ≥ 0", "damping = 5")
        if not (math.isfinite(self.paddle_mass) and self.paddle_mass >= 0):
            raise SpecError("paddle_mass", f"= {self.paddle_mass!r} kg must be ≥ 0", "paddle_mass = 0")
        if not self.hookean_limit > self.precompression:
            raise SpecError("hookean_limit", f"= {self.hookean_limit!r} mm must exceed the pre-compression "
                            f"{self.precompression:g} mm", "hookean_limit = 45")
        if not self.gravity > 0:
            raise SpecError("gravity", f"= {self.gravity!r} must be positive", "gravity = 9.81")
        if self.flight not in ("exact", "ivp"):
            raise SpecError("flight", f"= {self.flight!r} is not a flight solver", "exact or ivp")
        object.__setattr__(self, "separation", Separation(self.separation))

    def replace(self, **changes) -> JugglingModel:
        return replace(self, **changes)

    @property
    def stiffness(self) -> float:
        """``K_es = 3·K_s``, N/m."""
        return self.robot.effective_stiffness

    @property
    def hit_mass(self) -> float:
        return self.ball.mass + self.paddle_mass

    @property
    def stored_energy(self) -> float:
        """``½·K_es·p_com²``, J: what the released spring injects per hit."""
        return 0.5 * self.stiffness * (self.precompression * 1e-3) ** 2

    def as_dict(self) -> dict:
        return {"ball": self.ball.name, "ball_mass_kg": self.ball.mass, "restitution": self.ball.restitution,
                "precompression_mm": self.precompression, "damping_N_s_per_m": self.damping,
                "effective_stiffness_N_per_m": self.stiffness, "paddle_mass_kg": self.paddle_mass,
                "separation": self.separation.value, "hookean_limit_mm": self.hookean_limit,
                "gravity_m_per_s2": self.gravity}


@dataclass(frozen=True)
class Bounce:
    """One bounce.  Heights mm above the paddle's rest position; velocities mm/s (up +)."""

    apex: float                   # apex before this bounce
    contact_velocity: float       # ball velocity at touchdown (negative)
    post_impact_velocity: float   # after the touchdown loss
    exit_velocity: float          # at separation (nan if captured)
    exit_height: float            # paddle height at separation
    hit_duration: float           # s
    max_compression: float        # mm below rest length
    next_apex: float              # nan if captured
    flight_time: float            # s, separation to the next touchdown
    energy_injected: float        # J, ½·K_es·p_com²
    impact_loss: float            # J
    damping_loss: float           # J
    mean_power: float             # W, energy injected / hit duration
    captured: bool = False
    beyond_hookean: bool = False

    @property
    def ok(self) -> bool:
        return not (self.captured or self.beyond_hookean)

    def as_dict(self) -> dict:
        """Field values under unit-suffixed names (the CSV columns)."""
        return {f"{name}{suffix}": getattr(self, name) for name, suffix in BOUNCE_COLUMNS}


BOUNCE_COLUMNS = (("apex", "_mm"), ("contact_velocity", "_mm_per_s"), ("post_impact_velocity", "_mm_per_s"),
                  ("exit_velocity", "_mm_per_s"), ("exit_height", "_mm"), ("hit_duration", "_s"),
                  ("max_compression", "_mm"), ("next_apex", "_mm"), ("flight_time", "_s"),
                  ("energy_injected", "_J"), ("impact_loss", "_J"), ("damping_loss", "_J"), ("mean_power", "_W"),
                  ("captured", ""), ("beyond_hookean", ""))


def _event(fn: Callable[..., Any], **flags: Any) -> None:
    """Mark a function as a solve_ivp event (``terminal``, ``direction``: scipy reads them as attributes)."""
    for name, value in flags.items():
        setattr(fn, name, value)


def _hit(model: JugglingModel, v0: float):
    """Integrate the hit from ``y = −p`` with velocity ``v0`` (m/s).  Returns
    ``(t_end, y_end, v_end, y_min)``; ``t_end`` is None if captured."""
    from scipy.integrate import solve_ivp

    m, k, b, g = model.hit_mass, model.stiffness, model.damping, model.gravity

    def rhs(_t, s):
        return (s[1], (-k * s[0] - b * s[1]) / m - g)

    if model.separation is Separation.REST_LENGTH:
        def separate(_t, s):
            return s[0]
        _event(separate, direction=1.0)
    else:
        def separate(_t, s):
            return -k * s[0] - b * s[1]
        _event(separate, direction=-1.0)
    _event(separate, terminal=True)

    def lowest(_t, s):
        return s[1]
    _event(lowest, direction=1.0)

    p = model.precompression * 1e-3
    t_max = 20 * 2 * math.pi * math.sqrt(m / k)
    sol = solve_ivp(rhs, (0.0, t_max), (-p, v0), method="DOP853", rtol=model.rtol, atol=1e-13,
                    events=(separate, lowest))
    # the lowest-point event locates the true minimum between solver steps
    y_min = min([float(np.min(sol.y[0]))] + [float(e[0]) for e in sol.y_events[1]])
    if len(sol.t_events[0]) == 0:
        return None, float(sol.y[0, -1]), float(sol.y[1, -1]), y_min
    t_end = float(sol.t_events[0][0])
    y_end, v_end = (float(c) for c in sol.y_events[0][0])
    return t_end, y_end, v_end, y_min


def _flight_ivp(model: JugglingModel, y0: float, v0: float, target: str):
    """Flight by solve_ivp with events: ``target`` "apex" (v = 0) or "contact" (y = −p falling).

    Returns ``(t, y, v)`` at the event.  Used to cross-check the closed form.
    """
    from scipy.integrate import solve_ivp

    g, p = model.gravity, model.precompression * 1e-3

    def rhs(_t, s):
        return (s[1], -g)

    def apex(_t, s):
        return s[1]

    def contact(_t, s):
        return s[0] + p

    event = apex if target == "apex" else contact
    _event(event, terminal=True, direction=-1.0)
    t_max = 2 * (abs(v0) + math.sqrt(2 * g * max(y0 + p, 0) + v0 * v0)) / g + 1.0
    sol = solve_ivp(rhs, (0.0, t_max), (y0, v0), method="DOP853", rtol=model.rtol, atol=1e-13, events=event)
    t = float(sol.t_events[0][0])
    y, v = (float(c) for c in sol.y_events[0][0])
    return t, y, v


def bounce(model: JugglingModel, apex_mm: float) -> Bounce:
    """Simulate one bounce from an apex (mm above the paddle's rest position)."""
    g, p = model.gravity, model.precompression * 1e-3
    h = apex_mm * 1e-3
    if not (math.isfinite(apex_mm) and h > -p):
        raise SpecError("apex", f"= {apex_mm!r} mm must be above the pre-compressed paddle "
                        f"(> −{model.precompression:g} mm)", "apex = 100")
    m, mh, k = model.ball.mass, model.hit_mass, model.stiffness
    if model.flight == "ivp":
        _, _, v_c = _flight_ivp(model, h, 0.0, "contact")
    else:
        v_c = -math.sqrt(2 * g * (h + p))
    v_plus = model.ball.restitution * v_c * m / mh
    impact_loss = 0.5 * m * v_c ** 2 - 0.5 * mh * v_plus ** 2
    e_hit0 = 0.5 * mh * v_plus ** 2 + 0.5 * k * p ** 2 - mh * g * p
    t_end, y_e, v_e, y_min = _hit(model, v_plus)
    stored = model.stored_energy
    max_comp = -y_min * 1e3
    beyond = max_comp > model.hookean_limit
    if t_end is None:
        e_end = 0.5 * mh * v_e ** 2 + 0.5 * k * y_e ** 2 + mh * g * y_e
        return Bounce(apex_mm, v_c * 1e3, v_plus * 1e3, math.nan, math.nan, math.nan, max_comp, math.nan,
                      math.nan, stored, impact_loss, e_hit0 - e_end, math.nan, captured=True,
                      beyond_hookean=beyond)
    e_hit1 = 0.5 * mh * v_e ** 2 + 0.5 * k * y_e ** 2 + mh * g * y_e
    if model.flight == "ivp":
        t_up, y_apex, _ = _flight_ivp(model, y_e, v_e, "apex")
        t_down = math.sqrt(2 * (y_apex + p) / g)
        next_apex = y_apex
    else:
        next_apex = y_e + v_e ** 2 / (2 * g)
        t_up, t_down = v_e / g, math.sqrt(2 * (next_apex + p) / g)
    return Bounce(apex=apex_mm, contact_velocity=v_c * 1e3, post_impact_velocity=v_plus * 1e3,
                  exit_velocity=v_e * 1e3, exit_height=y_e * 1e3, hit_duration=t_end, max_compression=max_comp,
                  next_apex=next_apex * 1e3, flight_time=t_up + t_down, energy_injected=stored,
                  impact_loss=impact_loss, damping_loss=e_hit0 - e_hit1, mean_power=stored / t_end,
                  captured=False, beyond_hookean=beyond)


@dataclass(frozen=True)
class JuggleRun:
    """Bounce-by-bounce history from one starting apex."""

    model: JugglingModel
    start_apex: float
    bounces: tuple

    @property
    def apexes(self) -> np.ndarray:
        """Apex heights, mm: the start then each bounce's outcome (nan after a capture)."""
        return np.array([self.start_apex] + [b.next_apex for b in self.bounces])

    @property
    def ended(self) -> str | None:
        last = self.bounces[-1] if self.bounces else None
        return "captured" if last is not None and last.captured else None


def simulate(model: JugglingModel, start_apex: float = 100.0, bounces: int = 30,
             each: Callable[[int], None] | None = None) -> JuggleRun:
    """Bounce ``bounces`` times from ``start_apex`` (mm); stops early if the ball is captured.
    ``each(i)`` is called after bounce ``i`` (for a progress bar)."""
    if not (isinstance(bounces, int) and bounces >= 1):
        raise SpecError("bounces", f"= {bounces!r} must be a positive integer", "bounces = 30")
    history = []
    apex = start_apex
    for i in range(bounces):
        b = bounce(model, apex)
        history.append(b)
        if each is not None:
            each(i + 1)
        if b.captured:
            break
        apex = b.next_apex
    return JuggleRun(model, float(start_apex), tuple(history))
