"""The physics model against OpenSees (the ``fe`` extra; skipped without it, and failed instead under
REBO_REQUIRE_ALL=1, as .ci/run sets it: in CI these tests never skip).

Same mesh, same element (ShellDKGT): K agrees to round-off.  Another element
technology (ASDShellT3: ANDeS membrane + MITC3 Reissner-Mindlin bending) on the
same refined mesh: K agrees within 3 %, over beta 20-45 deg, two sizes and two
thicknesses.  Two layers instead of eight keep the engine's runs short; the
layer count does not enter the comparison (both solve the same structure).
"""

from __future__ import annotations

import numpy as np
import pytest
from optional_parts import module

from rebo_fold.fe import elements as el
from rebo_fold.fe.linear import linear_stiffness
from rebo_fold.pattern.spec import ReboSpec
from rebo_fold.stiffness.physics.layer.assemble import System
from rebo_fold.stiffness.physics.layer.mesh import build_mesh
from rebo_fold.stiffness.physics.layer.reference_fe import reference_stiffness
from rebo_fold.stiffness.physics.sheets.sheet import Sheet

ops = module("openseespy.opensees", "fe")

SHEET = Sheet(E_MPa=3000.0, nu=0.3, thickness=0.2, crease_width=1.0, crease_factor=0.1)
OTHER_ELEMENT_TOL = 0.03


def opensees_element_matrix(x, E, nu, t):
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for i in range(3):
        ops.node(i + 1, *map(float, x[i]))
    ops.section("ElasticMembranePlateSection", 1, E, nu, t, 0.0)
    ops.element("ShellDKGT", 1, 1, 2, 3, 1)
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.integrator("LoadControl", 1.0)
    ops.algorithm("Linear")
    ops.analysis("Static")
    ops.timeSeries("Constant", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(1, *[0.0] * 6)
    ops.analyze(1)
    K = np.array(ops.printA("-ret")).reshape(18, 18)
    ops.wipe()
    return K


def test_element_matrix_is_opensees_shelldkgt():
    rng = np.random.default_rng(7)
    for _ in range(5):
        x = rng.normal(size=(3, 3)) * rng.uniform(0.5, 5.0)
        E, nu, t = rng.uniform(500, 5000), rng.uniform(0.1, 0.45), rng.uniform(0.05, 0.5)
        K = el.shell_stiffness(x[None], np.array([E]), np.array([nu]), np.array([t]))[0]
        Kops = opensees_element_matrix(x, E, nu, t)
        assert np.abs(K - Kops).max() <= 1e-10 * np.abs(Kops).max()


def _spec(beta, size, thickness):
    return ReboSpec(cone_angle=beta, base_side=size, tuck=0.3 * size, thickness=thickness, n_layers=2)


GRID = [(b, a, t) for b in (20.0, 45.0) for a in (20.0, 30.0) for t in (0.2, 0.3)]


@pytest.mark.parametrize("beta,size,thickness", GRID)
def test_same_mesh_same_element_same_stiffness(beta, size, thickness):
    s = System(build_mesh(_spec(beta, size, thickness), 2), SHEET.replace(thickness=thickness))
    k = linear_stiffness(s).stiffness
    assert reference_stiffness(s, "ShellDKGT").stiffness == pytest.approx(k, rel=1e-7)


@pytest.mark.parametrize("beta,size,thickness", GRID)
def test_another_element_technology_agrees_on_the_refined_mesh(beta, size, thickness):
    s = System(build_mesh(_spec(beta, size, thickness), 5), SHEET.replace(thickness=thickness))
    k = linear_stiffness(s).stiffness
    ref = reference_stiffness(s, "ASDShellT3").stiffness
    assert ref == pytest.approx(k, rel=OTHER_ELEMENT_TOL)


def test_the_two_technologies_converge_towards_each_other():
    gaps = []
    for level in (2, 5):
        s = System(build_mesh(_spec(45.0, 20.0, 0.2), level), SHEET)
        gaps.append(abs(reference_stiffness(s, "ASDShellT3").stiffness / linear_stiffness(s).stiffness - 1))
    assert gaps[1] < gaps[0]
