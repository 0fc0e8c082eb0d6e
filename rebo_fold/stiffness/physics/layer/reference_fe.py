"""The cross-check: the same folded shell solved by OpenSees (``pip install ".[fe]"``).

OpenSees is an established, widely used finite-element engine.  We hand it the
mesh of ``mesh.build_mesh`` as it is: every triangle becomes a shell element
(``ShellDKGT`` -- DKT bending with the GT9 membrane, the same element as the
fast model -- or ``ASDShellT3`` -- ANDeS membrane with MITC3 Reissner-Mindlin
bending, a different element technology), on an ``ElasticMembranePlateSection``;
every crease pair becomes a ``zeroLength`` element oriented along the crease
(local x = crease axis, y = chord) with the six line stiffnesses of ``crease``
times the pair's crease length; the rig is fixed nodes and an imposed axial
displacement of the top ring (twist held).  K is the summed axial reaction of
the top ring over the stroke.  openseespy is imported here only.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ....errors import SpecError
from .assemble import System

ELEMENTS = ("ShellDKGT", "ASDShellT3")


@dataclass(frozen=True)
class ReferenceResult:
    stiffness: float          # N/m
    element: str
    seconds: float
    nodes: int
    elements: int


def _opensees():
    try:
        import openseespy.opensees as ops
    except ImportError as exc:       # pragma: no cover - the fe extra is installed in CI
        raise SpecError("reference", f"OpenSees is not available ({exc})", 'pip install ".[fe]"') from None
    return ops


def reference_stiffness(system: System, element: str = "ShellDKGT") -> ReferenceResult:
    """Axial K (N/m) of ``system``'s mesh, sheet and rig computed by OpenSees."""
    if element not in ELEMENTS:
        raise SpecError("element", f"= {element!r} is not a reference element", " or ".join(ELEMENTS))
    if system.rig.twist != "held":
        raise SpecError("twist", "the OpenSees check holds the twist (imposed ring displacement)", "twist = held")
    ops = _opensees()
    t0 = time.perf_counter()
    m, sheet = system.mesh, system.sheet
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for i, (x, y, z) in enumerate(m.xyz):
        ops.node(i + 1, float(x), float(y), float(z))
    ops.section("ElasticMembranePlateSection", 1, sheet.E_MPa, sheet.nu, sheet.thickness, 0.0)
    for e, (a, b, c) in enumerate(m.tri):
        ops.element(element, e + 1, int(a) + 1, int(b) + 1, int(c) + 1, 1)
    # crease springs: one elastic material per distinct stiffness value
    mats: dict[float, int] = {}

    def mat(k: float) -> int:
        key = float(f"{k:.12g}")
        if key not in mats:
            mats[key] = len(mats) + 1
            ops.uniaxialMaterial("Elastic", mats[key], key)
        return mats[key]

    base = len(m.tri) + 1
    for p in range(len(system.pa)):
        ks = np.concatenate([system.k_trans[p], system.k_rot[p]]) * system.length[p]
        tags = [mat(k) for k in ks]
        e_ax, chord = system.frame[p, 0], system.frame[p, 1]
        ops.element("zeroLength", base + p, int(system.pa[p]) + 1, int(system.pb[p]) + 1,
                    "-mat", *tags, "-dir", 1, 2, 3, 4, 5, 6, "-orient", *map(float, e_ax), *map(float, chord))
    clamp = 1 if system.rig.ends == "clamped" else 0
    bottom, top = m.ring(0), m.ring(2 * m.spec.n_layers)
    for i in bottom:
        ops.fix(int(i) + 1, 1, 1, 1, clamp, clamp, clamp)
    for i in top:
        ops.fix(int(i) + 1, 1, 1, 0, clamp, clamp, clamp)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    stroke = 1.0
    for i in top:
        ops.sp(int(i) + 1, 3, stroke)
    ops.constraints("Transformation")
    ops.numberer("RCM")
    ops.system("UmfPack")
    ops.test("NormDispIncr", 1e-12, 5, 0)
    ops.algorithm("Linear")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise SpecError("reference", "OpenSees failed to solve the linear system")
    ops.reactions()
    force = sum(ops.nodeReaction(int(i) + 1, 3) for i in top)   # reaction on the imposed ring = spring force
    out = ReferenceResult(stiffness=force / stroke * 1000.0, element=element, seconds=time.perf_counter() - t0,
                          nodes=m.n_nodes, elements=m.n_elements)
    ops.wipe()
    return out
