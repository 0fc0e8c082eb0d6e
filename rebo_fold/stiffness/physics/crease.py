"""The finite-width compliant crease as a line spring (per unit crease length).

A crease of width ``w`` folded by ``rho`` (the deviation from flat) is a
circular arc of the sheet, radius ``r = w / rho``, with plate modulus
``D_c = crease_factor * D``.  Zhu & Filipov (2019) give its fold stiffness
``D_c / w``; the same arc also lets the two faces move *apart*: clamped at both
faces, an arc bends when its ends are pushed along the chord or along the
bisector.  About the arc's elastic centre those modes decouple (Castigliano):

    chord:      k_c = 1 / (I_c / D_c + w / (E t)),  I_c = r^3 (a + sin a cos a - 2 sin^2 a / a)
    bisector:   k_b = D_c / I_b,                     I_b = r^3 (a - sin a cos a),   a = rho / 2
    along e:    k_e = G t / w      (in-plane shear of the strip)
    fold:       r_e = D_c / w
    normal rotations: r_n = 2 (1 - nu) D_c / w   (the strip twisting)

The shared crease line already keeps the faces' edges together through the
translations; the normal-rotation springs only say that the strip also resists
its edges tilting apart by twisting, as soft as the fold itself.  (A stiff value
there would act on the shell elements' drilling rotations, which different
elements define differently: OpenSees' ASDShellT3 and ShellDKGT then disagree
by 50 %; with the twisting value they agree within a few percent.)

A flat strip (rho -> 0) gives k_b = 12 D_c / w^3 (a clamped-clamped beam) and
k_c = E t / w (stretching); a 180-degree fin fold is a half circle that opens
like a hair clip.  The mesh puts both faces on the ideal crease line, so the
spring is zero-length: it acts on the relative motion of the two nodes of a
pair, in the frame (e, chord, bisector).  The same six diagonal stiffnesses
are what the OpenSees check gives its zeroLength elements.
"""

from __future__ import annotations

import numpy as np

from .sheet import Sheet

SERIES_BELOW = 0.05        # half-angle (rad) below which the closed forms lose digits: use series


def arc_moments(rho: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """Second moments I_c (chord force) and I_b (bisector force) of the arc about its elastic centre (mm^3)."""
    a = np.maximum(np.asarray(rho, dtype=float) / 2.0, 1e-12)
    r = w / (2.0 * a)
    sc = np.sin(a) * np.cos(a)
    small = a < SERIES_BELOW
    i_c = np.where(small, w ** 3 * a ** 2 / 180.0, r ** 3 * (a + sc - 2.0 * np.sin(a) ** 2 / a))
    i_b = np.where(small, w ** 3 / 12.0, r ** 3 * (a - sc))
    return i_c, i_b


def line_stiffness(sheet: Sheet, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-length stiffness (P, 3) translational (e, chord, bisector) and (P, 3) rotational."""
    E, nu, t, w = sheet.E_MPa, sheet.nu, sheet.thickness, sheet.crease_width
    Dc = sheet.crease_factor * sheet.plate_modulus
    G = E / (2.0 * (1.0 + nu))
    i_c, i_b = arc_moments(rho, w)
    k_c = 1.0 / (i_c / Dc + w / (E * t))
    k_b = Dc / i_b
    k_e = np.full_like(k_c, G * t / w)
    trans = np.stack([k_e, k_c, k_b], axis=1)
    twist = 2.0 * (1.0 - nu) * Dc / w
    rot = np.stack([np.full_like(k_c, Dc / w), np.full_like(k_c, twist), np.full_like(k_c, twist)], axis=1)
    return trans, rot


def crease_frames(axis: np.ndarray, into_a: np.ndarray, into_b: np.ndarray, normal_a: np.ndarray) -> np.ndarray:
    """(P, 3, 3) rows e, chord, bisector.  ``into_a/b``: unit directions from the crease into each face,
    normal to the axis.  For a 180-degree fold (both faces on one side) the chord is the face normal."""
    chord = into_a - into_b
    norm = np.linalg.norm(chord, axis=1)
    flat_fold = norm < 1e-6
    chord[flat_fold] = normal_a[flat_fold]
    chord /= np.linalg.norm(chord, axis=1, keepdims=True)
    chord -= np.einsum("pi,pi->p", chord, axis)[:, None] * axis
    chord /= np.linalg.norm(chord, axis=1, keepdims=True)
    bis = np.cross(axis, chord)
    return np.stack([axis, chord, bis], axis=1)
