"""Physics model, element level: closed forms, rigid-body modes, symmetry, crease springs."""

from __future__ import annotations

import numpy as np
import pytest

from rebo_fold.errors import SpecError
from rebo_fold.fe import creases as crease
from rebo_fold.fe import elements as el
from rebo_fold.stiffness.physics.sheets.presets import PRESETS, load_sheet, resolve_sheet, sheet_preset
from rebo_fold.stiffness.physics.sheets.sheet import Sheet

E, NU, T = 3000.0, 0.3, 0.2
D = E * T ** 3 / (12 * (1 - NU ** 2))


def square_patch(n: int = 3, size: float = 4.0, distort: float = 0.3, seed: int = 0):
    """A distorted n x n patch of triangles in the z = 0 plane."""
    rng = np.random.default_rng(seed)
    g = np.linspace(0, size, n + 1)
    X, Y = np.meshgrid(g, g, indexing="ij")
    inner = (X > 0) & (X < size) & (Y > 0) & (Y < size)
    X = X + inner * rng.uniform(-distort, distort, X.shape)
    Y = Y + inner * rng.uniform(-distort, distort, Y.shape)
    xyz = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    idx = np.arange(X.size).reshape(X.shape)
    tris = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]
            tris += [(a, b, c), (a, c, d)]
    return xyz, np.array(tris)


def patch_energy(xyz, tris, u):
    K = el.shell_stiffness(xyz[tris], np.full(len(tris), E), np.full(len(tris), NU), np.full(len(tris), T))
    ue = u[tris].reshape(len(tris), 18)
    return 0.5 * np.einsum("ei,eij,ej->", ue, K, ue)


def test_element_matrix_is_symmetric_with_rigid_body_modes_of_zero_energy():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(20, 3, 3)) * 3
    K = el.shell_stiffness(x, np.full(20, E), np.full(20, NU), np.full(20, T))
    assert np.allclose(K, np.transpose(K, (0, 2, 1)), atol=1e-9 * np.abs(K).max())
    for xe, Ke in zip(x, K):
        # six rigid motions: translations and rotations about the origin (u = w x x, rotation = w)
        modes = []
        for d in range(3):
            t = np.zeros((3, 6))
            t[:, d] = 1
            modes.append(t.ravel())
            w = np.zeros(3)
            w[d] = 1
            r = np.zeros((3, 6))
            r[:, :3] = np.cross(w, xe)
            r[:, 3:] = w
            modes.append(r.ravel())
        for m in modes:
            assert m @ Ke @ m <= 1e-10 * np.abs(Ke).max() * (m @ m)


def test_dkt_patch_reproduces_constant_bending_and_twist_exactly():
    xyz, tris = square_patch()
    area = 16.0
    for kxx, kyy, kxy in ((1.0, 0.0, 0.0), (0.0, 0.7, 0.0), (0.0, 0.0, 0.5), (0.3, -0.2, 0.4)):
        x, y = xyz[:, 0], xyz[:, 1]
        w = 0.5 * kxx * x ** 2 + 0.5 * kyy * y ** 2 + kxy * x * y
        wx, wy = kxx * x + kxy * y, kyy * y + kxy * x
        u = np.zeros((len(xyz), 6))
        u[:, 2], u[:, 3], u[:, 4] = w, wy, -wx          # w,y = rx, w,x = -ry
        kappa = np.array([kxx, kyy, 2 * kxy])
        Db = D * np.array([[1, NU, 0], [NU, 1, 0], [0, 0, (1 - NU) / 2]])
        exact = 0.5 * kappa @ Db @ kappa * area
        assert patch_energy(xyz, tris, u) == pytest.approx(exact, rel=1e-10)


def test_membrane_patch_reproduces_constant_strain_exactly():
    xyz, tris = square_patch(seed=1)
    x, y = xyz[:, 0], xyz[:, 1]
    Dm = E * T / (1 - NU ** 2) * np.array([[1, NU, 0], [NU, 1, 0], [0, 0, (1 - NU) / 2]])
    for exx, eyy, gxy in ((1e-3, 0, 0), (0, 2e-3, 0), (0, 0, 1e-3), (1e-3, -5e-4, 7e-4)):
        u = np.zeros((len(xyz), 6))
        u[:, 0] = exx * x + 0.5 * gxy * y
        u[:, 1] = eyy * y + 0.5 * gxy * x          # symmetric gradient: no rigid rotation, drilling 0
        eps = np.array([exx, eyy, gxy])
        assert patch_energy(xyz, tris, u) == pytest.approx(0.5 * eps @ Dm @ eps * 16.0, rel=1e-10)


def test_strip_in_tension_is_a_bar_EA_over_L():
    # a long strip pulled along x with free sides carries N = E t eps (plane stress, uniaxial):
    # minimising over the lateral contraction, the axial stiffness is E t b / L.
    xyz, tris = square_patch(n=4, size=4.0, distort=0.0)
    K = el.shell_stiffness(xyz[tris], np.full(len(tris), E), np.full(len(tris), NU), np.full(len(tris), T))
    n = len(xyz)
    import scipy.sparse as sp
    dofs = (6 * tris[:, :, None] + np.arange(6)).reshape(len(tris), 18)
    Kg = sp.coo_matrix((K.ravel(), (np.repeat(dofs, 18, 1).ravel(), np.tile(dofs, (1, 18)).ravel())),
                       shape=(6 * n, 6 * n)).toarray()
    left, right = np.flatnonzero(xyz[:, 0] < 1e-9), np.flatnonzero(xyz[:, 0] > 4 - 1e-9)
    fixed = np.zeros((n, 6), dtype=bool)
    fixed[:, 2:] = True                       # plane problem: no bending, rotations held
    fixed[left, 0] = True
    fixed[left[0], 1] = True                  # one point holds the strip sideways
    fixed[right, 0] = True
    f = ~fixed.ravel()
    u = np.zeros(6 * n)
    u[6 * right] = 1e-3
    u[f] = np.linalg.solve(Kg[np.ix_(f, f)], -Kg[np.ix_(f, ~f)] @ u[~f])
    force = (Kg @ u)[6 * right].sum()
    assert force / 1e-3 == pytest.approx(E * T * 4.0 / 4.0, rel=1e-9)


def test_crease_spring_is_k_delta_theta_and_the_arc_has_its_flat_limits():
    sheet = Sheet(E_MPa=E, nu=NU, thickness=T, crease_width=0.8, crease_factor=0.5)
    trans, rot = sheet.crease_law().stiffness(np.array([1e-4, 1.0, np.pi]))
    k = 0.5 * D / 0.8
    assert np.allclose(rot[:, 0], k)                                   # fold: f D / w
    assert trans[0, 2] == pytest.approx(12 * 0.5 * D / 0.8 ** 3, rel=1e-6)     # flat strip, transverse
    assert trans[0, 1] == pytest.approx(E * T / 0.8, rel=1e-3)                  # flat strip, stretching
    assert trans[2, 1] < trans[1, 1] < trans[0, 1]                     # a tighter fold opens more easily
    # the spring energy of a relative rotation about the crease axis is k L dtheta^2 / 2
    axis = np.array([[0.0, 0.0, 1.0]])
    F = crease.crease_frames(axis, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]), np.array([[0, 0, 1.0]]))
    L, dtheta = 2.5, 0.03
    Kr = np.einsum("pji,pj,pjk->pik", F, rot[1:2] * L, F)[0]
    rel = dtheta * axis[0]
    assert 0.5 * rel @ Kr @ rel == pytest.approx(0.5 * k * L * dtheta ** 2, rel=1e-12)


def test_sheet_validation_names_the_parameter_and_a_feasible_value():
    with pytest.raises(SpecError, match=r"sheet\.nu.*outside.*try nu = 0\.499"):
        Sheet(E_MPa=3000, nu=0.7, thickness=0.2, crease_width=0.5)
    with pytest.raises(SpecError, match=r"sheet\.E_MPa"):
        Sheet(E_MPa=-1, nu=0.3, thickness=0.2, crease_width=0.5)
    with pytest.raises(SpecError, match=r"sheet\.crease_width"):
        Sheet(E_MPa=3000, nu=0.3, thickness=0.2, crease_width=0.001)
    with pytest.raises(SpecError, match="not a preset"):
        sheet_preset("cardboard-box")


def test_presets_and_a_user_toml_sheet(tmp_path):
    for name in PRESETS:
        s = sheet_preset(name)
        assert s.name == name and s.plate_modulus > 0 and s.crease_stiffness > 0
    p = tmp_path / "mine.toml"
    p.write_text('name = "my PP"\nE_GPa = 1.5\nnu = 0.4\nthickness = 0.3\ncrease_width = 0.6\ngrammage_gsm = 270\n')
    s = resolve_sheet(str(p))
    assert (s.name, s.E_MPa, s.thickness) == ("my PP", 1500.0, 0.3)
    assert s.density == pytest.approx(900.0) and s.areal_mass == pytest.approx(270.0)
    p.write_text('E_GPa = 1.5\nnu = 0.4\nthickness = 0.3\n')
    with pytest.raises(SpecError, match="crease_width"):
        load_sheet(p)


def test_importing_the_stiffness_packages_builds_nothing_and_loads_no_engine():
    import subprocess
    import sys

    code = ("import sys, rebo_fold.stiffness, rebo_fold.stiffness.physics as p; "
            "assert 'openseespy' not in sys.modules and 'cholespy' not in sys.modules; "
            "assert not any(m.startswith('rebo_fold.stiffness.physics.') for m in sys.modules)")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=str(__import__("pathlib").Path(__file__).parents[1]))


def test_a_failed_solve_is_a_spec_error_naming_the_step_and_the_last_converged_stroke():
    from rebo_fold.fe.linear import SolveError

    err = SolveError("step 7 of the stroke", "Newton did not converge", last_stroke=12.5)
    assert isinstance(err, SpecError)                       # the CLI prints it as one line and exits 2
    assert "step 7 of the stroke" in str(err) and "last converged stroke 12.500 mm" in str(err)


def test_the_stiffness_package_offers_the_physics_model_lazily():
    import rebo_fold.stiffness as st
    from rebo_fold.stiffness.physics.model import PhysicsModel

    assert st.PhysicsModel is PhysicsModel


def test_cholmod_solves_as_superlu_does_when_the_fast_extra_is_installed():
    import scipy.sparse as sp
    from optional_parts import module

    from rebo_fold.fe.linear import Factor

    module("cholespy", "cholmod")
    rng = np.random.default_rng(3)
    a = sp.random(60, 60, density=0.1, random_state=rng)
    K = (a @ a.T + sp.identity(60) * 5.0).tocsr()
    b = rng.normal(size=60)
    f = Factor(K)
    assert f.backend == "cholmod"
    np.testing.assert_allclose(K @ f.solve(b), b, rtol=1e-10, atol=1e-10)
