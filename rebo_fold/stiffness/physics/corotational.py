"""Geometrically nonlinear forces of the shell mesh: corotational elements and crease springs.

The element-independent corotational formulation (Rankin & Nour-Omid 1988;
Felippa & Haugen 2005): each triangle carries a frame that follows its
current corners (e1 along edge 1-2, e3 normal, as ``elements.frames``);
in that frame the strains are small, so the *same* local DKT + GT9 matrix
gives the energy of the local deformational displacements

    u_i = R_e (x_i - x_c) - X_i,      theta_i = log(R_e R_i R_e0^T)

(``R_i`` the node's rotation from the rest state, multiplicative).  The
internal force is the exact gradient of that energy with respect to the node
positions and spatial spins, derived by hand below (the frame's spin from
its corners, T_s^-1 of the rotation vectors); the tangent is the central
difference of that force, element by element and vectorised (36 force
evaluations over all elements at once).  A crease spring of ``crease``
works in the frame of its first node, rotated with it, on the relative
translation and the relative rotation log(R_a^T R_b): objective, and at rest
exactly the linear spring.  At the rest state the tangent is the linear
stiffness, so the nonlinear solve starts on the small-strain K.  A spring may
carry a rest rotation (``SpringSet.rest``: a crease whose natural angle has
relaxed, see ``relaxation``); the folded state is then self-stressed.  A spring
may also yield (``SpringSet.law``, see ``worked``): its bending modes then keep
the secant share of their stiffness that the largest demand committed so far
(``commit``) leaves them.

Units: mm, N, N mm; rotations in radians.
"""

from __future__ import annotations

import numpy as np

from . import elements as el

EPS_ROT = 1e-8          # below this rotation angle the series forms are used
BATCH = 20000           # element states per force call of fd_tangent (memory: ~10 kB each)


def skew(v: np.ndarray) -> np.ndarray:
    """(..., 3, 3) cross-product matrices of (..., 3) vectors."""
    z = np.zeros(v.shape[:-1])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def exp_map(w: np.ndarray) -> np.ndarray:
    """Rotation matrices exp([w]x) (Rodrigues), (..., 3) -> (..., 3, 3)."""
    th = np.linalg.norm(w, axis=-1)[..., None, None]
    small = th < EPS_ROT
    safe = np.where(small, 1.0, th)
    a = np.where(small, 1.0 - th ** 2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - th ** 2 / 24.0, (1.0 - np.cos(safe)) / safe ** 2)
    W = skew(w)
    return np.eye(3) + a * W + b * (W @ W)


def log_map(R: np.ndarray) -> np.ndarray:
    """Rotation vectors of rotation matrices (angles below pi), (..., 3, 3) -> (..., 3)."""
    c = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    th = np.arccos(c)
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    s = np.sin(th)
    small = th < 1e-6
    factor = np.where(small, 0.5 + th ** 2 / 12.0, th / (2.0 * np.where(small, 1.0, s)))
    return factor[..., None] * v


def ts_inverse(theta: np.ndarray) -> np.ndarray:
    """T_s(theta)^-1: maps the spatial spin of exp([theta]x) to the change of theta, (..., 3) -> (..., 3, 3)."""
    th = np.linalg.norm(theta, axis=-1)[..., None, None]
    small = th < 1e-4
    safe = np.where(small, 1.0, th)
    half = safe / 2.0
    c = np.where(small, 1.0 / 12.0 + th ** 2 / 720.0, (1.0 - half / np.tan(half)) / safe ** 2)
    outer = theta[..., :, None] * theta[..., None, :]
    return np.eye(3) * (1.0 - c * th ** 2) - 0.5 * skew(theta) + c * outer       # T T = theta theta^T - th^2 I


class ElementSet:
    """The triangles of a mesh at their rest state: initial frames, local corners, local matrices."""

    def __init__(self, X: np.ndarray, tri: np.ndarray, K_local: np.ndarray):
        self.tri = tri
        self.dofs = element_dofs(tri)                                                           # (E, 18)
        x0 = X[tri]
        self.R0, _xy, _ = el.frames(x0)
        self.R0T = np.swapaxes(self.R0, -1, -2)[:, None]                                        # (E, 1, 3, 3)
        self.Xbar = np.einsum("eij,ekj->eki", self.R0, x0 - x0.mean(axis=1, keepdims=True))   # (E, 3, 3)
        self.K = K_local                                                                        # (E, 18, 18)

    def forces(self, xe: np.ndarray, Re: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Energy (..., E) and internal force (..., E, 18) -- per node (f_x, moment) -- of elements with
        corner positions ``xe`` (..., E, 3, 3) and corner rotations ``Re`` (..., E, 3, 3, 3); a leading
        axis holds several states of every element (``fd_tangent``'s perturbations)."""
        R, xy, _ = el.frames(xe)
        r = xe - xe.mean(axis=-2, keepdims=True)
        ubar = np.einsum("...ij,...kj->...ki", R, r) - self.Xbar                              # (..., E, 3, 3)
        Rbar = R[..., None, :, :] @ Re @ self.R0T                                                # R R_i R0^T
        tbar = log_map(Rbar)                                                                     # (..., E, 3, 3)
        lead = xe.shape[:-2]
        d = np.concatenate([ubar, tbar], axis=-1).reshape(*lead, 18)
        fl = np.matmul(self.K, d[..., None])[..., 0]
        energy = 0.5 * np.einsum("...i,...i->...", d, fl)
        fl = fl.reshape(*lead, 3, 6)
        G = np.einsum("...ji,...kj->...ki", R, fl[..., :3])                                     # Re^T g_u
        H = ts_inverse(tbar)
        M = np.einsum("...ji,...kj->...ki", R, np.einsum("...kji,...kj->...ki", H, fl[..., 3:]))  # Re^T H^T g_t
        fx = G - G.mean(axis=-2, keepdims=True)
        V = np.cross(G, r).sum(axis=-2) - M.sum(axis=-2)                                         # couples the spin
        P = np.einsum("...ij,...j->...i", R, V)
        e2, e3 = R[..., 1, :], R[..., 2, :]
        L = np.linalg.norm(xe[..., 1, :] - xe[..., 0, :], axis=-1)
        a, b = xy[..., 2, 0], xy[..., 2, 1]
        c12 = (-(P[..., 1] + P[..., 0] * a / b)[..., None] * e3 + P[..., 2:3] * e2) / L[..., None]
        c13 = (P[..., 0] / b)[..., None] * e3
        fx[..., 0, :] -= c12 + c13
        fx[..., 1, :] += c12
        fx[..., 2, :] += c13
        return energy, np.concatenate([fx, M], axis=-1).reshape(*lead, 18)


class SpringSet:
    """Crease springs: zero-length, in the frame of node a rotated with it (see module doc)."""

    def __init__(self, pa: np.ndarray, pb: np.ndarray, frame: np.ndarray, k_trans: np.ndarray, k_rot: np.ndarray,
                 law=None):
        self.pa, self.pb, self.F = pa, pb, frame
        self.kt, self.kr = k_trans, k_rot                    # (P, 3) times the crease length
        self.rest = np.zeros_like(k_rot)                     # (P, 3) rest relative rotation in the frame (rad)
        self.law = law                                       # worked.CreaseLaw, or None: elastic creases
        self.worked = np.zeros(len(pa))                      # (P,) largest bending demand so far (rad)
        self.reset()

    def _phi(self, xa, xb, Ra, Rb):
        r = xb - xa
        d = np.einsum("...ij,...kj,...k->...i", self.F, Ra, r)              # F0 Ra^T r
        theta = log_map(np.einsum("...ji,...jk->...ik", Ra, Rb))             # log(Ra^T Rb)
        return r, d, theta, np.einsum("...ij,...j->...i", self.F, theta) - self.rest

    def forces(self, xa: np.ndarray, xb: np.ndarray, Ra: np.ndarray, Rb: np.ndarray):
        """Energy (..., P) and force (..., P, 12): (f_xa, m_a, f_xb, m_b); a leading axis holds several
        states of every spring."""
        r, d, theta, phi = self._phi(xa, xb, Ra, Rb)
        push, moment = self.kt * d, self.kr * phi
        bent = 0.5 * (push[..., 1:] * d[..., 1:]).sum(-1) + 0.5 * (moment * phi).sum(-1)
        if self.law is not None:               # a crease that yields: its arc's bending modes soften (``worked``)
            keep = self.law.secant(np.maximum(self.worked, self.demand(push, d, moment, phi)))
            push[..., 1:] *= keep[..., None]
            moment *= keep[..., None]
            bent *= keep
        energy = 0.5 * push[..., 0] * d[..., 0] + bent
        g = np.einsum("...ij,...kj,...k->...i", Ra, self.F, push)            # Ra F0^T kt d
        h = np.einsum("...ji,...j->...i", self.F, moment)                    # F0^T moment (body frame)
        m = np.einsum("...ij,...kj,...k->...i", Ra, ts_inverse(theta), h)    # Ra H^T h
        return energy, np.concatenate([-g, np.cross(g, r) - m, g, m], axis=-1)

    def demand(self, push, d, moment, phi) -> np.ndarray:
        """(..., P) the fold rotation (rad) that would store the elastic energy of the crease's bending modes
        (fold, twist, the arc's opening along chord and bisector): what a worked crease remembers."""
        bent = (push[..., 1:] * d[..., 1:]).sum(-1) + (moment * phi).sum(-1)
        return np.sqrt(np.maximum(bent, 0.0) / self.kr[:, 0])

    def reset(self) -> None:
        """Every crease as folded: not yet worked."""
        if self.law is not None:
            self.worked = self.law.virgin(len(self.pa))

    def commit(self, xa: np.ndarray, xb: np.ndarray, Ra: np.ndarray, Rb: np.ndarray) -> None:
        """A converged state: each crease remembers the largest bending demand it has been through."""
        if self.law is not None:
            _, d, _, phi = self._phi(xa, xb, Ra, Rb)
            self.worked = np.maximum(self.worked, self.demand(self.kt * d, d, self.kr * phi, phi))


def element_dofs(tri: np.ndarray) -> np.ndarray:
    """(E, 18) global DOF numbers of each triangle's corners (6 a node)."""
    return (6 * tri[:, :, None] + np.arange(6)).reshape(len(tri), 18)


def assemble_elements(elements: ElementSet, x: np.ndarray, R: np.ndarray, tangent: bool = True):
    """The triangles' internal force (6N,) at state (x, R) and, with ``tangent``, their tangent as COO
    (values, rows, columns); N = len(x)."""
    dofs = elements.dofs
    xe, Re = x[elements.tri], R[elements.tri]
    f = np.zeros(6 * len(x))
    np.add.at(f, dofs.ravel(), elements.forces(xe, Re)[1].ravel())
    if not tangent:
        return f, None
    Ke = fd_tangent(elements.forces, xe, Re)
    return f, (Ke.ravel(), np.repeat(dofs, 18, 1).ravel(), np.tile(dofs, (1, 18)).ravel())


def fd_tangent(force, x: np.ndarray, R: np.ndarray, h_x: float = 1e-6, h_r: float = 1e-7) -> np.ndarray:
    """(E, n, n) central-difference Jacobian of ``force(x, R)`` (E, n) with respect to each node's
    position and spatial spin; ``x`` (E, k, 3), ``R`` (E, k, 3, 3), n = 6 k.  The 2 n perturbed states
    of every element go to ``force`` together, on a leading axis (in batches of about ``BATCH``
    element states): one call over many elements costs little more than one over a few.
    Symmetrised: at an equilibrium the spin-based tangent of a conservative system is symmetric."""
    E, k = x.shape[:2]
    n = 6 * k
    h = np.where(np.arange(n) % 6 < 3, h_x, h_r)
    per_call = max(1, BATCH // (2 * max(E, 1)))                # columns per call, two states each
    J = np.empty((E, n, n))
    for start in range(0, n, per_call):
        stop = min(start + per_call, n)
        cols = range(start, stop)
        xs = np.repeat(x[None], 2 * len(cols), axis=0)
        Rs = np.repeat(R[None], 2 * len(cols), axis=0)
        for i, col in enumerate(cols):
            node, c = divmod(col, 6)
            for j, sign in ((2 * i, 1.0), (2 * i + 1, -1.0)):
                if c < 3:
                    xs[j, :, node, c] += sign * h_x
                else:
                    w = np.zeros(3)
                    w[c - 3] = sign * h_r
                    Rs[j, :, node] = exp_map(w) @ R[:, node]
        f = force(xs, Rs)[1]                                            # (2 m, E, n)
        J[:, :, start:stop] = np.moveaxis((f[0::2] - f[1::2]) / (2 * h[start:stop])[:, None, None], 0, -1)
    return 0.5 * (J + np.transpose(J, (0, 2, 1)))
