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
relaxed); the folded state is then self-stressed.  What a spring pushes and turns
back with is its crease law's (``creases``): linear for an elastic crease; a
law with a memory (a worked crease) takes in each converged state (``commit``).

Units: mm, N, N mm; rotations in radians.
"""

from __future__ import annotations

import numpy as np

from . import elements as el
from . import vec3
from .creases import CreaseLaw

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


class ElementSet:
    """The triangles of a mesh at their rest state: initial frames, local corners, local matrices."""

    def __init__(self, X: np.ndarray, tri: np.ndarray, K_local: np.ndarray):
        self.tri = tri
        self.dofs = element_dofs(tri)                                                           # (E, 18)
        self.rows = np.repeat(self.dofs, 18, 1).ravel()          # the COO positions of their tangent's entries
        self.cols = np.tile(self.dofs, (1, 18)).ravel()
        x0 = X[tri]
        R0, _xy, _ = el.frames(x0)
        Xbar = np.einsum("eij,ekj->eki", R0, x0 - x0.mean(axis=1, keepdims=True))             # (E, 3, 3)
        # component-first (``vec3``), broadcasting over (corner, state, element)
        self.R0T = np.ascontiguousarray(np.transpose(R0, (2, 1, 0)))[:, :, None]               # (3, 3, 1, E)
        self.Xbar = np.ascontiguousarray(np.transpose(Xbar, (2, 1, 0)))[:, :, None]           # (3, 3, 1, E)
        self.K = K_local                                                                        # (E, 18, 18)

    def forces(self, xe: np.ndarray, Re: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Energy (..., E) and internal force (..., E, 18) -- per node (f_x, moment) -- of elements with
        corner positions ``xe`` (..., E, 3, 3) and corner rotations ``Re`` (..., E, 3, 3, 3); a leading
        axis holds several states of every element."""
        lead, E = xe.shape[:-3], xe.shape[-3]
        x = np.ascontiguousarray(np.transpose(xe.reshape(-1, E, 3, 3), (3, 2, 0, 1)))
        Q = np.ascontiguousarray(np.transpose(Re.reshape(-1, E, 3, 3, 3), (3, 4, 2, 0, 1)))
        energy, f = self.component_forces(x, Q)
        return energy.reshape(*lead, E), np.moveaxis(f, 0, -1).reshape(*lead, E, 18)

    def component_forces(self, x: np.ndarray, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``forces`` component-first (``vec3``): corners x (coordinate, corner, state, element), rotations
        Q (3, 3, corner, state, element); energy (state, element), force (18, state, element)."""
        E = x.shape[-1]
        R, L, a, b = el.frame_components(x)
        Rc = R[:, :, None]                                                    # the same frame for every corner
        r = x - x.mean(axis=1, keepdims=True)
        ubar = vec3.mv(Rc, r) - self.Xbar
        # log(R R_i R0^T) = R log(R_i W) with W = R0^T R (log is isotropic): one product per corner, not two
        W = vec3.mm(self.R0T, R)
        tbar = vec3.mv(Rc, vec3.log_map(vec3.mm(Q, W[:, :, None])))
        d = np.transpose(np.concatenate([ubar, tbar]), (2, 3, 1, 0)).reshape(-1, E, 18)
        fl = np.matmul(self.K, d[..., None])[..., 0]
        energy = 0.5 * np.einsum("...i,...i->...", d, fl)
        fl = np.transpose(fl.reshape(-1, E, 3, 6), (3, 2, 0, 1))               # (6, corner, state, element)
        G = vec3.mtv(Rc, fl[:3])                                              # R^T g_u
        M = vec3.mtv(Rc, vec3.ts_inverse_t(tbar, fl[3:]))                     # R^T H^T g_t
        fx = G - G.mean(axis=1, keepdims=True)
        P = vec3.mv(R, vec3.cross(G, r).sum(axis=1) - M.sum(axis=1))        # couples the frame's spin
        e2, e3 = R[1], R[2]
        c12 = (-(P[1] + P[0] * a / b) * e3 + P[2] * e2) / L
        c13 = (P[0] / b) * e3
        fx[:, 0] -= c12 + c13
        fx[:, 1] += c12
        fx[:, 2] += c13
        return energy, np.transpose(np.concatenate([fx, M]), (1, 0, 2, 3)).reshape(18, -1, E)


class SpringSet:
    """Crease springs: zero-length, in the frame of node a rotated with it (see module doc); what they push
    and turn back with is their crease law's (``creases``)."""

    def __init__(self, pa: np.ndarray, pb: np.ndarray, frame: np.ndarray, k_trans: np.ndarray, k_rot: np.ndarray,
                 law: CreaseLaw):
        self.pa, self.pb, self.F = pa, pb, frame
        self.kt, self.kr = k_trans, k_rot                    # (P, 3) times the crease length
        self.rest = np.zeros_like(k_rot)                     # (P, 3) rest relative rotation in the frame (rad)
        self.law = law
        self.history = law.start(len(pa))                    # (P,) what each crease remembers (``creases``)

    def _phi(self, xa, xb, Ra, Rb):
        """The frame F0 (3, 3, 1, P), the relative position r, its components d in the frame, the relative
        rotation theta and its components phi past the rest rotation; component-first (``vec3``): positions
        (3, S, P), rotations (3, 3, S, P)."""
        F = np.transpose(self.F, (1, 2, 0))[:, :, None]                      # (3, 3, 1, P)
        r = xb - xa
        d = vec3.mv(F, vec3.mtv(Ra, r))                                       # F0 Ra^T r
        theta = vec3.log_map(vec3.mtm(Ra, Rb))                                # log(Ra^T Rb)
        return F, r, d, theta, vec3.mv(F, theta) - self.rest.T[:, None]

    def forces(self, xa: np.ndarray, xb: np.ndarray, Ra: np.ndarray, Rb: np.ndarray):
        """Energy (..., P) and force (..., P, 12): (f_xa, m_a, f_xb, m_b) of springs whose nodes are at ``xa``,
        ``xb`` (..., P, 3) turned by ``Ra``, ``Rb`` (..., P, 3, 3); a leading axis holds several states of
        every spring."""
        lead, P = xa.shape[:-2], xa.shape[-2]
        x = np.transpose(np.stack([xa, xb], -2).reshape(-1, P, 2, 3), (3, 2, 0, 1))
        Q = np.transpose(np.stack([Ra, Rb], -3).reshape(-1, P, 2, 3, 3), (3, 4, 2, 0, 1))
        energy, f = self.component_forces(x, Q)
        return energy.reshape(*lead, P), np.moveaxis(f, 0, -1).reshape(*lead, P, 12)

    def component_forces(self, x: np.ndarray, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``forces`` component-first (``vec3``): nodes a, b at x (coordinate, node, state, spring) turned
        by Q (3, 3, node, state, spring); energy (state, spring), force (12, state, spring)."""
        xa, xb, Ra, Rb = x[:, 0], x[:, 1], Q[:, :, 0], Q[:, :, 1]
        F, r, d, theta, phi = self._phi(xa, xb, Ra, Rb)
        push, moment, energy = self.law.resultants(self.kt.T[:, None], self.kr.T[:, None], d, phi, self.history)
        g = vec3.mv(Ra, vec3.mtv(F, push))                                    # Ra F0^T push
        m = vec3.mv(Ra, vec3.ts_inverse_t(theta, vec3.mtv(F, moment)))        # Ra H^T F0^T moment
        return energy, np.concatenate([-g, vec3.cross(g, r) - m, g, m])

    def reset(self) -> None:
        """Every crease as folded: nothing remembered yet."""
        self.history = self.law.start(len(self.pa))

    def commit(self, xa: np.ndarray, xb: np.ndarray, Ra: np.ndarray, Rb: np.ndarray) -> None:
        """A converged state: a law with a memory (a worked crease) takes it in."""
        if self.law.keeps_history:
            _, _, d, _, phi = self._phi(xa.T[:, None], xb.T[:, None], np.transpose(Ra, (1, 2, 0))[:, :, None],
                                        np.transpose(Rb, (1, 2, 0))[:, :, None])
            self.history = self.law.commit(self.kt.T[:, None], self.kr.T[:, None], d, phi, self.history)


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
    Ke = fd_tangent(elements.component_forces, xe, Re)
    return f, (Ke.ravel(), elements.rows, elements.cols)


def fd_tangent(component_forces, x: np.ndarray, R: np.ndarray, h_x: float = 1e-6, h_r: float = 1e-7) -> np.ndarray:
    """(E, n, n) central-difference Jacobian of the force with respect to each node's position and spatial
    spin, at nodes ``x`` (E, k, 3) turned by ``R`` (E, k, 3, 3), n = 6 k.  ``component_forces`` is an
    ``ElementSet``'s or ``SpringSet``'s: the 2 n perturbed states of every element go to it together, on
    its state axis (in batches of about ``BATCH`` element states).
    Symmetrised: at an equilibrium the spin-based tangent of a conservative system is symmetric."""
    E, k = x.shape[:2]
    n = 6 * k
    h = np.where(np.arange(n) % 6 < 3, h_x, h_r)
    per_call = max(1, BATCH // (2 * max(E, 1)))                # columns per call, two states each
    turns = np.transpose(exp_map(np.concatenate([np.eye(3), -np.eye(3)]) * h_r), (1, 2, 0))  # +-h_r about each axis
    xc = np.transpose(x, (2, 1, 0))                                   # (3, k, E)
    Rc = np.transpose(R, (2, 3, 1, 0))                                # (3, 3, k, E)
    turned = vec3.mm(turns[:, :, :, None, None], Rc[:, :, None])      # (3, 3, turn, k, E)
    J = np.empty((E, n, n))
    for start in range(0, n, per_call):
        stop = min(start + per_call, n)
        states = 2 * (stop - start)
        xs = np.repeat(xc[:, :, None], states, axis=2)                # (3, k, state, E)
        Rs = np.repeat(Rc[:, :, :, None], states, axis=3)             # (3, 3, k, state, E)
        for i, col in enumerate(range(start, stop)):
            node, c = divmod(col, 6)
            for j, sign in ((2 * i, 1.0), (2 * i + 1, -1.0)):
                if c < 3:
                    xs[c, node, j] += sign * h_x
                else:
                    Rs[:, :, node, j] = turned[:, :, c - 3 + (3 if sign < 0 else 0), node]
        f = component_forces(xs, Rs)[1]                                # (n, state, E)
        J[:, :, start:stop] = np.transpose((f[:, 0::2] - f[:, 1::2]) / (2 * h[start:stop])[:, None], (2, 0, 1))
    return 0.5 * (J + np.transpose(J, (0, 2, 1)))
