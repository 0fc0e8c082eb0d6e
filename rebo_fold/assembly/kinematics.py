"""Forward and inverse kinematics of the juggler (the paper's published map).

Forward map (arXiv 1910.13584), actuator lengths ``l = (l1, l2, l3)`` in mm::

    r     = (l1 + l2 + l3) / 3
    cos θ = (−2·l1 + l2 + l3) / (6·d)
    cos φ = (−l2 + l3) / (2·√3·d)
    p_c   = r · [cos θ, cos φ, √(1 − cos²θ − cos²φ)]

and the motors ``l_i = l_0 + r_p·θ_m,i`` with ``l_0 = l_max`` (so motor
angles are ≤ 0: negative means tendon wound in, spring compressed).

What the map implies (documented in docs/robot.md):

* Legs sit at 0°, 120° and 240° about +z (leg 1 on +x, leg 2 on the +y side):
  lengthening leg ``i`` moves ``p_c`` away from that leg.
* ``(l1, l2, l3) → (r, cos θ, cos φ)`` is linear and invertible, and
  ``(r, u, v) → r·(u, v, √(1−u²−v²))`` is a spherical change of variables, so
  the inverse is closed form on the whole domain ``z > 0``; no numerical
  solver is needed.
* Each leg's contribution to ``(cos θ, cos φ)`` has the same length ``1/(3d)``
  and the three are 120° apart, so a cyclic permutation of the legs rotates
  ``p_c`` by exactly 120° about z: the workspace has the plate's threefold
  symmetry (and a mirror ``y → −y`` from swapping legs 2 and 3).
* ``cos θ`` is half the x-slope of the plane through the three leg tips on a
  circle of radius ``d`` (that slope is ``(2·l1 − l2 − l3)/(3d)``), so the
  published map is a model, not the exact rigid-plate geometry; we reproduce
  it as published.

Everything is vectorised: lengths and points are arrays of shape ``(..., 3)``.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpecError
from .params import JugglerParams

SQRT3 = np.sqrt(3.0)
# mm; a length this far past a limit still counts as inside.  Files carry 6
# decimals, so commands read back from a CSV may sit ~1e-7 mm past a limit.
LIMIT_TOL = 1e-6


def _as_triples(values, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.shape[-1:] != (3,):
        raise SpecError(name, f"needs three values per point (shape (..., 3)), got shape {arr.shape}",
                        "[x, y, z] or [l1, l2, l3]")
    if not np.all(np.isfinite(arr)):
        raise SpecError(name, "contains NaN or infinite values", "finite numbers in mm")
    return arr


def tilt_cosines(params: JugglerParams, lengths) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(r, cos θ, cos φ)`` of actuator lengths (mm, -, -)."""
    l = np.asarray(lengths, dtype=float)
    l1, l2, l3 = l[..., 0], l[..., 1], l[..., 2]
    r = (l1 + l2 + l3) / 3.0
    u = (-2.0 * l1 + l2 + l3) / (6.0 * params.d)
    v = (-l2 + l3) / (2.0 * SQRT3 * params.d)
    return r, u, v


def check_lengths(params: JugglerParams, lengths, parameter: str = "lengths") -> None:
    """Raise SpecError if any length leaves ``[l_min, l_max]``."""
    l = np.asarray(lengths, dtype=float)
    low = l < params.l_min - LIMIT_TOL
    high = l > params.l_max + LIMIT_TOL
    if low.any() or high.any():
        bad = np.argwhere(low | high)[0]
        idx = tuple(bad)
        leg = idx[-1] + 1
        value = l[idx]
        bound = f"below l_min = {params.l_min:g}" if low[idx] else f"above l_max = {params.l_max:g}"
        where = f" (point {idx[0] if len(idx) > 1 else 0})" if l.ndim > 1 else ""
        raise SpecError(parameter, f"l{leg} = {value:.6g} mm{where} is {bound} mm",
                        f"lengths in [{params.l_min:g}, {params.l_max:g}] mm")


def lengths_to_position(params: JugglerParams, lengths, check: bool = True) -> np.ndarray:
    """Forward map: actuator lengths (mm) → top-plate point ``p_c`` (mm)."""
    l = _as_triples(lengths, "lengths")
    if check:
        check_lengths(params, l)
    r, u, v = tilt_cosines(params, l)
    w2 = 1.0 - u * u - v * v
    if np.any(w2 < 0):
        i = int(np.argmin(w2))
        raise SpecError("lengths", f"cos²θ + cos²φ = {1 - np.ravel(w2)[i]:.4g} > 1: outside the arccos domain "
                        "of the forward map", "legs whose differences are smaller than 2·d")
    return np.stack([r * u, r * v, r * np.sqrt(w2)], axis=-1)


def position_to_lengths(params: JugglerParams, points, check: bool = True) -> np.ndarray:
    """Inverse map in closed form: point ``p_c`` (mm) → actuator lengths (mm).

    ``r = |p|``, ``(cos θ, cos φ) = (x, y)/r``, then the linear map is solved:
    ``l1 = r − 2d·cos θ``, ``l2,3 = r + d·cos θ ∓ √3·d·cos φ``.
    With ``check`` an unreachable target raises SpecError naming the violated
    limit and a reachable point nearby.
    """
    p = _as_triples(points, "target")
    r = np.linalg.norm(p, axis=-1)
    if np.any(p[..., 2] <= 0):
        i = np.unravel_index(np.argmin(p[..., 2]), p.shape[:-1]) if p.ndim > 1 else ()
        raise SpecError("target", f"z = {p[i][2]:.6g} mm must be > 0 (outside the arccos domain of the map)",
                        f"[0, 0, {(params.l_min + params.l_max) / 2:g}]")
    u = p[..., 0] / r
    v = p[..., 1] / r
    d = params.d
    lengths = np.stack([r - 2 * d * u, r + d * u - SQRT3 * d * v, r + d * u + SQRT3 * d * v], axis=-1)
    if check:
        _check_target(params, p, lengths)
    return lengths


def _check_target(params: JugglerParams, p: np.ndarray, lengths: np.ndarray) -> None:
    low = lengths < params.l_min - LIMIT_TOL
    high = lengths > params.l_max + LIMIT_TOL
    if not (low.any() or high.any()):
        return
    idx = tuple(np.argwhere(low | high)[0])
    point_idx, leg = idx[:-1], idx[-1] + 1
    # Clamp 0.01 mm inside the limits so the printed (rounded) suggestion is itself reachable.
    inset = min(0.01, 0.25 * params.stroke)
    near = lengths_to_position(params, np.clip(lengths[point_idx], params.l_min + inset, params.l_max - inset),
                               check=False)
    bound = f"below l_min = {params.l_min:g}" if low[idx] else f"above l_max = {params.l_max:g}"
    label = f"point {point_idx[0]} " if point_idx else ""
    xyz = ", ".join(f"{c:.4g}" for c in p[point_idx])
    raise SpecError("target", f"{label}[{xyz}] mm is outside the workspace: it needs l{leg} = "
                    f"{lengths[idx]:.6g} mm, {bound} mm",
                    "[" + ", ".join(f"{c:.3f}" for c in near) + "] mm (lengths clamped to the limits)")


def reachable(params: JugglerParams, points) -> np.ndarray:
    """Boolean mask: which points (mm) lie inside the workspace."""
    p = np.asarray(points, dtype=float)
    ok = p[..., 2] > 0
    safe = np.where(ok[..., None], p, [0.0, 0.0, 1.0])
    l = position_to_lengths(params, safe, check=False)
    inside = np.all((l >= params.l_min - LIMIT_TOL) & (l <= params.l_max + LIMIT_TOL), axis=-1)
    return ok & inside


def length_margin(params: JugglerParams, lengths) -> np.ndarray:
    """Signed distance (mm) of each length triple to the nearest limit; negative = outside."""
    l = np.asarray(lengths, dtype=float)
    return np.min(np.minimum(l - params.l_min, params.l_max - l), axis=-1)


def lengths_to_motor_angles(params: JugglerParams, lengths) -> np.ndarray:
    """Motor angles (degrees) from ``l_i = l_0 + r_p·θ_m,i``."""
    return np.degrees((np.asarray(lengths, dtype=float) - params.l_0) / params.pulley_radius)


def motor_angles_to_lengths(params: JugglerParams, angles_deg) -> np.ndarray:
    """Actuator lengths (mm) from motor angles (degrees)."""
    return params.l_0 + params.pulley_radius * np.radians(np.asarray(angles_deg, dtype=float))


def forward(params: JugglerParams, motor_angles_deg, check: bool = True) -> np.ndarray:
    """Motor angles (degrees) → top-plate point (mm)."""
    angles = _as_triples(motor_angles_deg, "motor_angles")
    return lengths_to_position(params, motor_angles_to_lengths(params, angles), check=check)


def inverse(params: JugglerParams, points, check: bool = True) -> np.ndarray:
    """Top-plate point (mm) → motor angles (degrees); raises SpecError if unreachable."""
    return lengths_to_motor_angles(params, position_to_lengths(params, points, check=check))


def jacobian(params: JugglerParams, lengths) -> np.ndarray:
    """``∂p_c/∂l`` (shape ``(..., 3, 3)``, rows x, y, z; columns l1, l2, l3)."""
    r, u, v = tilt_cosines(params, lengths)
    w = np.sqrt(1.0 - u * u - v * v)
    d = params.d
    # d(r, u, v)/dl is constant; chain with d p / d(r, u, v).
    a = np.array([[1 / 3, 1 / 3, 1 / 3],
                  [-2 / (6 * d), 1 / (6 * d), 1 / (6 * d)],
                  [0.0, -1 / (2 * SQRT3 * d), 1 / (2 * SQRT3 * d)]])
    one, zero = np.ones_like(r), np.zeros_like(r)
    dp = np.stack([np.stack([u, r * one, zero], -1),
                   np.stack([v, zero, r * one], -1),
                   np.stack([w, -r * u / w, -r * v / w], -1)], -2)
    return dp @ a


def jacobian_determinant(params: JugglerParams, lengths) -> np.ndarray:
    """``det ∂p_c/∂l = r² / (6√3·d²·√(1 − cos²θ − cos²φ))`` (closed form, always > 0)."""
    r, u, v = tilt_cosines(params, lengths)
    return r * r / (6.0 * SQRT3 * params.d ** 2 * np.sqrt(1.0 - u * u - v * v))


def rotate_z(points, degrees: float) -> np.ndarray:
    """Rotate points (mm) about the z axis (used for the threefold symmetry)."""
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.asarray(points, dtype=float) @ rot.T
