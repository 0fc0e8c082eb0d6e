"""Ply contact: the distance to a face is continuous over its edges, the forces are the penalty energy's gradient,
and the assembled tangent is the forces' derivative on a real mesh with plies pressed together."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from rebo_fold.fe.contact import ONSET, PenaltyContact, closest

TRI = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]])


@pytest.mark.parametrize("point,distance,towards", [
    ((0.5, 0.5, 0.3), 0.3, (0, 0, 1)),            # over the face: the plane's distance, along the normal
    ((0.5, 0.5, -0.3), 0.3, (0, 0, -1)),          # under it: the same, the other way
    ((1.0, -0.4, 0.3), 0.5, (0, -0.8, 0.6)),      # past the edge y = 0: to the edge
    ((-0.3, -0.4, 0.0), 0.5, (-0.6, -0.8, 0)),    # past the corner at the origin: to the corner
    ((1.5, 1.5, 0.0), 0.5 ** 0.5, (0.5 ** 0.5, 0.5 ** 0.5, 0)),     # past the hypotenuse
])
def test_the_distance_is_to_the_closest_point_of_the_face(point, distance, towards):
    _, bary, dist, unit, _ = closest(np.array(point), TRI)
    assert dist == pytest.approx(distance, abs=1e-12)
    np.testing.assert_allclose(unit, towards, atol=1e-12)
    np.testing.assert_allclose(np.array(point) - bary @ TRI, dist * unit, atol=1e-12)
    assert bary.min() >= 0 and bary.sum() == pytest.approx(1.0)


def test_the_distance_and_its_direction_do_not_jump_over_a_shared_edge():
    """A point sliding at constant height over two faces sharing an edge, one folded down by 20 degrees: the
    node-to-face test that only counted projections on a face lost the node at the edge's far side (a jump of
    the force where a node slides off a face)."""
    c, s = np.cos(np.radians(20)), np.sin(np.radians(20))
    a = np.array([[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [-2.0, 1.0, 0.0]])
    b = np.array([[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [2.0 * c, 1.0, -2.0 * s]])
    xs = np.linspace(-1.0, 1.0, 2001)
    pts = np.column_stack([xs, np.full_like(xs, 1.0), np.full_like(xs, 0.15)])
    da, db = closest(pts, np.broadcast_to(a, (len(xs), 3, 3)))[2], closest(pts, np.broadcast_to(b, (len(xs), 3, 3)))[2]
    nearest = np.minimum(da, db)
    step = xs[1] - xs[0]
    assert np.abs(np.diff(nearest)).max() <= 1.01 * step         # Lipschitz 1, as a distance is
    assert nearest.min() == pytest.approx(0.15, abs=1e-12)


class _Band:
    """The penalty of one node-face pair, its energy written out (what the forces must be the gradient of)."""

    def __init__(self, t: float = 0.2, k: float = 5000.0):
        self.contact = PenaltyContact.__new__(PenaltyContact)
        self.contact.t, self.t, self.k = t, t, k

    def energy(self, P: np.ndarray) -> float:
        g = closest(P[0], P[1:])[2] - self.t
        d = ONSET * self.t
        if g >= 0:
            return 0.0
        if g > -d:
            return float(-self.k * g ** 3 / (6.0 * d))
        return float(0.5 * self.k * (g + 0.5 * d) ** 2 + self.k * d * d / 24.0)


@pytest.mark.parametrize("node", [(0.6, 0.5, 0.19), (0.6, 0.5, 0.05), (2.1, -0.05, 0.1), (-0.05, -0.1, 0.08)])
def test_the_pair_forces_are_the_gradient_of_the_penalty_energy(node):
    """On the face, within the onset band and past it, beside an edge and a corner: every corner's reaction
    included (the closest point moves with the face, and the energy does not notice to first order)."""
    band = _Band()
    P = np.vstack([node, TRI])
    f = band.contact._pair_forces(P, np.array(band.k))
    h = 1e-7
    grad = np.zeros((4, 3))
    for i in range(4):
        for j in range(3):
            Pp, Pm = P.copy(), P.copy()
            Pp[i, j] += h
            Pm[i, j] -= h
            grad[i, j] = (band.energy(Pp) - band.energy(Pm)) / (2 * h)
    assert np.abs(f).max() > 0
    np.testing.assert_allclose(f, grad, atol=1e-6 * np.abs(f).max() + 1e-9)
    np.testing.assert_allclose(f.sum(axis=0), 0.0, atol=1e-9)    # a pair is in balance


def test_the_assembled_tangent_is_the_derivative_of_the_contact_forces_on_a_pressed_layer():
    """A one-layer specimen squashed until its plies overlap: the COO tangent times a random motion is the
    central difference of the assembled forces (every pair's DOFs in their places), and it is symmetric."""
    from rebo_fold.stiffness.physics.layer.mesh import build_mesh
    from rebo_fold.stiffness.physics.layer.plies import ply_contact
    from rebo_fold.stiffness.physics.sheets.calibration import specimen

    mesh = build_mesh(specimen(45, n_layers=1), 1)
    contact = ply_contact(mesh, 0.2)
    z = mesh.xyz[:, 2]
    x = mesh.xyz.copy()
    x[:, 2] = z.min() + (z - z.min()) * 0.015                     # 0.15 mm high: plies pressed together
    _, (v, r, c) = contact.forces(x)
    assert contact.active > 10
    n = 6 * mesh.n_nodes
    K = sp.csr_matrix((v, (r, c)), shape=(n, n))
    assert abs(K - K.T).max() <= 1e-6 * abs(K).max()
    rng = np.random.default_rng(3)
    move = np.zeros((mesh.n_nodes, 6))
    move[:, :3] = rng.normal(size=(mesh.n_nodes, 3))
    eps = 1e-6
    fp, _ = contact.forces(x + eps * move[:, :3], tangent=False)
    fm, _ = contact.forces(x - eps * move[:, :3], tangent=False)
    np.testing.assert_allclose(K @ move.ravel(), (fp - fm) / (2 * eps), atol=1e-4 * np.abs(fp - fm).max() / (2 * eps))
