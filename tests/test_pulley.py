"""The printed tendon spool: watertight, the kinematics' winding radius, a bore, an anchor hole."""

from __future__ import annotations

import io
import math
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
import trimesh

from rebo_fold.assembly.params import JugglerParams
from rebo_fold.assembly.pulley import PulleyGeometry, pulley_mesh, pulley_solid
from rebo_fold.assembly.robot import PulleySpec, RobotSpec
from rebo_fold.errors import SpecError
from rebo_fold.formats import render


@pytest.mark.parametrize("radius,spec", [(10.0, PulleySpec()), (6.0, PulleySpec(bore=4.2, hub_diameter=12.0)),
                                         (15.0, PulleySpec(width=12.0, flange_height=3.0))])
def test_spool_is_watertight_with_the_right_radii(radius, spec):
    mesh = pulley_mesh(radius, spec)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume
    assert len(pulley_solid(radius, spec).decompose()) == 1          # one printable body
    g = PulleyGeometry(radius, spec)
    v = mesh.vertices
    r = np.hypot(v[:, 0], v[:, 1])
    assert r.max() == pytest.approx(g.flange_radius, abs=1e-6)
    assert r.min() == pytest.approx(spec.bore / 2, rel=1e-3)          # the shaft bore (facets: cos(pi/n))
    assert v[:, 2].min() == pytest.approx(0) and v[:, 2].max() == pytest.approx(g.length)
    # the winding surface: a section through the core (clear of the anchor hole) is a circle of r_p
    z = g.core_start + 0.25 * spec.width
    pts = mesh.section(plane_origin=[0, 0, z], plane_normal=[0, 0, 1]).vertices
    rr = np.hypot(pts[:, 0], pts[:, 1])
    outer = rr[rr > spec.bore]
    assert outer.max() == pytest.approx(radius, abs=1e-6)
    assert outer.min() >= radius * math.cos(math.pi / spec.segments) - 1e-6
    assert 0.5 * spec.bore * math.cos(math.pi / spec.segments) - 1e-6 <= rr[rr < spec.bore].min()
    # solid volume close to the designed solid of revolution (less bore, screw and anchor holes)
    f, w = spec.flange_thickness, spec.width
    nominal = math.pi * (2 * f * g.flange_radius ** 2 + w * radius ** 2 + spec.hub_length * (spec.hub_diameter / 2) ** 2
                         - g.length * (spec.bore / 2) ** 2)
    assert 0.95 * nominal < mesh.volume < nominal


def test_stl_and_3mf_round_trip_in_millimetres():
    mesh = pulley_mesh(10.0)
    stl = trimesh.load(io.BytesIO(render(mesh, "stl")), file_type="stl")
    assert stl.is_watertight and np.allclose(stl.bounds, mesh.bounds, atol=1e-4)
    z = zipfile.ZipFile(io.BytesIO(render(mesh, "3mf")))
    assert {"[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"} <= set(z.namelist())
    model = ET.fromstring(z.read("3D/3dmodel.model"))
    assert model.get("unit") == "millimeter"
    ns = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"
    verts = np.array([[float(v.get(k)) for k in "xyz"] for v in model.iter(f"{ns}vertex")])
    tris = np.array([[int(t.get(k)) for k in ("v1", "v2", "v3")] for t in model.iter(f"{ns}triangle")])
    back = trimesh.Trimesh(verts, tris, process=False)
    assert back.is_watertight and back.volume == pytest.approx(mesh.volume, rel=1e-6)


@pytest.mark.parametrize("make,parameter", [
    (lambda: RobotSpec(params=JugglerParams(pulley_radius=3.0)), "pulley_radius"),
    (lambda: pulley_solid(4.0, PulleySpec()), "pulley_radius"),
    (lambda: PulleySpec(hub_diameter=8.0), "pulley.hub_diameter"),
    (lambda: PulleySpec(width=-1.0), "pulley.width"),
    (lambda: PulleySpec(segments=8), "pulley.segments"),
    (lambda: PulleySpec(hub_length=3.0), "pulley.hub_length"),
])
def test_bad_pulleys_are_refused(make, parameter):
    with pytest.raises(SpecError) as err:
        make()
    assert err.value.parameter == parameter and err.value.feasible
