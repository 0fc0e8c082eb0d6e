"""Crease laws: what a crease line spring pushes and turns back with, and what it remembers.

The solver (``corotational.SpringSet``) asks a crease law two things: its line stiffness at rest (the
tangent per unit crease length, at each crease's rest fold angle: what the small-strain system uses),
and the resultants (forces, moments and energy) at a relative translation ``d`` and rotation ``phi`` of
the two faces, given what the crease remembers of its past (``history``).  ``ArcCrease`` is elastic;
``YieldingCrease`` wraps an elastic law with a fold that yields and remembers how far it was worked.  A
law that stiffens as a fold closes is one more class with the same four methods.

``ArcCrease``: the finite-width compliant crease as a line spring.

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

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from . import vec3

SERIES_BELOW = 0.05        # half-angle (rad) below which the closed forms lose digits: use series


class CreaseLaw(Protocol):
    """What the solver asks of a crease (see module doc).  Arrays are component-first (``vec3``): the
    stiffnesses ``kt``, ``kr`` (3, 1, P) already times each spring's crease length, ``d`` and ``phi``
    (3, S, P) for S states of P springs; ``history`` (P,)."""

    keeps_history: bool

    def stiffness(self, fold: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(P, 3) translational (axis, chord, bisector) and (P, 3) rotational stiffness per unit length
        at rest, for creases folded ``fold`` (rad, deviation from flat)."""
        ...

    def start(self, n: int) -> np.ndarray:
        """(n,) the history of creases as folded."""
        ...

    def resultants(self, kt, kr, d, phi, history) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(push (3, S, P), moment (3, S, P), energy (S, P)) of the springs."""
        ...

    def commit(self, kt, kr, d, phi, history) -> np.ndarray:
        """The history after a converged state (S = 1)."""
        ...


def linear_resultants(kt, kr, d, phi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The linear spring's push ``kt d``, moment ``kr phi`` and the energy (S, P) of its bending modes (fold,
    twist and the arc's opening along chord and bisector: all but the shear along the axis)."""
    push, moment = kt * d, kr * phi
    return push, moment, 0.5 * (push[1:] * d[1:]).sum(0) + 0.5 * vec3.dot(moment, phi)


def arc_moments(rho: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """Second moments I_c (chord force) and I_b (bisector force) of the arc about its elastic centre (mm^3)."""
    a = np.maximum(np.asarray(rho, dtype=float) / 2.0, 1e-12)
    r = w / (2.0 * a)
    sc = np.sin(a) * np.cos(a)
    small = a < SERIES_BELOW
    i_c = np.where(small, w ** 3 * a ** 2 / 180.0, r ** 3 * (a + sc - 2.0 * np.sin(a) ** 2 / a))
    i_b = np.where(small, w ** 3 / 12.0, r ** 3 * (a - sc))
    return i_c, i_b


@dataclass(frozen=True)
class ArcCrease:
    """The elastic finite-width crease of the module doc: a sheet of modulus ``E_MPa``, Poisson ``nu`` and
    ``thickness`` (mm) whose crease is an arc of ``width`` (mm) with plate modulus ``fold_modulus`` (N mm:
    the crease factor times the sheet's D)."""

    E_MPa: float
    nu: float
    thickness: float
    width: float
    fold_modulus: float
    keeps_history = False

    def stiffness(self, fold: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        E, nu, t, w, Dc = self.E_MPa, self.nu, self.thickness, self.width, self.fold_modulus
        G = E / (2.0 * (1.0 + nu))
        i_c, i_b = arc_moments(fold, w)
        k_c = 1.0 / (i_c / Dc + w / (E * t))
        k_b = Dc / i_b
        k_e = np.full_like(k_c, G * t / w)
        trans = np.stack([k_e, k_c, k_b], axis=1)
        twist = 2.0 * (1.0 - nu) * Dc / w
        rot = np.stack([np.full_like(k_c, Dc / w), np.full_like(k_c, twist), np.full_like(k_c, twist)], axis=1)
        return trans, rot

    def start(self, n: int) -> np.ndarray:
        return np.zeros(n)

    def resultants(self, kt, kr, d, phi, history):
        push, moment, bent = linear_resultants(kt, kr, d, phi)
        return push, moment, 0.5 * push[0] * d[0] + bent

    def commit(self, kt, kr, d, phi, history):
        return history


@dataclass(frozen=True)
class YieldingCrease:
    """A worked crease (Pradier et al. 2016; Grey, Scarpa & Schenk 2020): an elastic law whose bending
    modes yield.  For a crease bent by ``phi`` (rad) from rest the virgin curve is bilinear, ``M = k phi``
    up to ``yield_rotation``, then ``M = k (phi_y + h (|phi| - phi_y))`` (``h`` = ``softening``, the
    share of the stiffness left); a worked crease unloads and reloads on the secant to the largest
    rotation it has been through and follows the virgin curve again past it (stiffness lost, no set).
    The law acts on all the bending modes together (fold, twist and the arc's opening along chord and
    bisector): a crease's demand is the fold rotation that would store their elastic energy, and all of
    them keep the secant share of the demand's virgin curve.  The history is the largest demand so far."""

    elastic: CreaseLaw
    yield_rotation: float        # rad
    softening: float             # share of the elastic stiffness past yield
    keeps_history = True

    def stiffness(self, fold: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.elastic.stiffness(fold)        # a crease as folded is not yet worked: the elastic tangent

    def start(self, n: int) -> np.ndarray:
        """(n,) the worked rotation of creases as folded: their yield rotation (nothing lost yet)."""
        return np.full(n, self.yield_rotation)

    def envelope(self, a: np.ndarray) -> np.ndarray:
        """The virgin curve's moment over the elastic stiffness (rad) at rotation ``a`` >= 0."""
        y = self.yield_rotation
        return np.where(a <= y, a, y + self.softening * (a - y))

    def secant(self, worked: np.ndarray) -> np.ndarray:
        """The share of its stiffness a crease worked to ``worked`` (>= the yield rotation) keeps."""
        return self.envelope(worked) / worked

    @staticmethod
    def demand(kr, bent) -> np.ndarray:
        """(S, P) the fold rotation (rad) that would store ``bent``, the elastic energy of the bending modes."""
        return np.sqrt(np.maximum(2.0 * bent, 0.0) / kr[0])

    def resultants(self, kt, kr, d, phi, history):
        push, moment, bent = linear_resultants(kt, kr, d, phi)
        keep = self.secant(np.maximum(history, self.demand(kr, bent)))
        push[1:] *= keep
        moment *= keep
        bent *= keep
        return push, moment, 0.5 * push[0] * d[0] + bent

    def commit(self, kt, kr, d, phi, history):
        return np.maximum(history, self.demand(kr, linear_resultants(kt, kr, d, phi)[2])[0])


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


def frames_between_faces(xyz: np.ndarray, tri: np.ndarray, tri_face: np.ndarray, node_face: np.ndarray,
                         a: np.ndarray, b: np.ndarray, axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The frames (P, 3, 3) of crease pairs (a, b) along ``axis`` (P, 3) between the flat faces that own
    their nodes (``node_face``; ``tri_face`` the triangles'), and ``opening`` (P,): +1 where turning face b
    about the axis (positive, in the frame's first row) opens the fold toward flat."""
    centre = np.zeros((int(max(node_face.max(), tri_face.max())) + 1, 3))
    np.add.at(centre, node_face, xyz)
    centre /= np.maximum(np.bincount(node_face, minlength=len(centre)), 1)[:, None]

    def into(nodes):
        d = centre[node_face[nodes]] - xyz[nodes]
        d -= np.einsum("pi,pi->p", d, axis)[:, None] * axis
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    p = xyz[tri]
    tri_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    face_n = np.zeros_like(centre)
    np.add.at(face_n, tri_face, tri_n)
    face_n /= np.linalg.norm(face_n, axis=1, keepdims=True).clip(1e-300)
    into_a, into_b = into(a), into(b)
    opening = -np.sign(np.einsum("pi,pi->p", np.cross(axis, into_b), into_a))
    return crease_frames(axis, into_a, into_b, face_n[node_face[a]]), opening


@dataclass(frozen=True, eq=False)
class CreaseLines:
    """Zero-length crease springs between node pairs: nodes ``a``, ``b`` (P,), frames (P, 3, 3), tributary
    crease length (P,) mm, rest fold (P,) rad (deviation from flat), ``opening`` (P,) +-1, and their law."""

    a: np.ndarray
    b: np.ndarray
    frame: np.ndarray
    length: np.ndarray
    fold: np.ndarray
    opening: np.ndarray
    law: CreaseLaw
