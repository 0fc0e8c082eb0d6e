"""Project files: a full example parses; every bad value is one SpecError naming its key."""

from __future__ import annotations

import pytest

from rebo_fold.errors import SpecError
from rebo_fold.fabrication.parts import resolve_groups
from rebo_fold.fabrication.project import load_project, project_from_dict

GOOD = """
[project]
name = "lab-run"

[machine]
bed = "24x12in"
profile = "print"
kerf = 0.1
perforation = [2.0, 1.0]

[materials.yupo]
thickness = 0.2
areal_density = 250
sheet = [300, 600]

[materials.card]
thickness = 0.3

[[parts]]
preset = "juggler"
count = 3
material = "yupo"

[[parts]]
name = "soft"
material = "card"
rotate = false
[parts.spec]
cone_angle = 35
tuck = 6

[output]
formats = ["svg", "pdf"]
tile_paper = "letter"
zip = true
"""


def test_full_example_parses(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(GOOD)
    p = load_project(path)
    assert p.name == "lab-run" and p.machine.bed.width == pytest.approx(609.6)
    assert p.machine.perforation == (2.0, 1.0) and p.output.tile_paper.name == "letter" and p.output.zip
    # the 300 x 600 mm stock sheet is turned to lie on the 24 x 12 in bed
    s = p.sheet_size("yupo")
    assert (s.width, s.height) == (600.0, 300.0)
    groups = resolve_groups(p)
    assert [part.name for g in groups for part in g.parts] == ["juggler-outer", "juggler-inner", "soft"]
    soft = groups[1].parts[0]
    assert soft.source.spec.thickness == 0.3 and not soft.rotate     # the material decides the thickness


def base(**changes):
    data = {"parts": [{"preset": "juggler"}]}
    data.update(changes)
    return data


@pytest.mark.parametrize("data, key", [
    (base(machine={"kerf": 2}), "machine.kerf"),
    (base(machine={"bed": "huge"}), "machine.bed"),
    (base(machine={"bed": [600, -1]}), "machine.bed"),
    (base(machine={"gap": 0}), "machine.gap"),
    (base(machine={"profile": "simulator"}), "machine.profile"),
    (base(machine={"margin": 2}), "machine.margin"),
    (base(machine={"laser": 1}), "machine.laser"),
    (base(materials={"paper": {"thickness": -1}}), "materials.paper.thickness"),
    (base(output={"formats": ["svg", "eps"]}), "output.formats"),
    (base(output={"tile_paper": "a3"}), "output.tile_paper"),
    (base(output={"stem": "../evil"}), "output.stem"),
    ({"parts": [{"preset": "juggler", "count": 0}]}, "parts[0].count"),
    ({"parts": [{"preset": "juggler", "material": "steel"}]}, "parts[0].material"),
    ({"parts": [{"preset": "juggler"}, {"preset": "juggler"}]}, "parts[1].name"),
    ({"parts": []}, "parts"),
    ({"parts": [{"kind": "plate"}]}, "parts[0].kind"),
    ({"parts": [{"name": "x"}]}, "parts[0]"),
    ({"parts": [{"preset": "nope"}]}, "parts[0].preset"),
    ({"parts": [{"preset": "specimen-15"}]}, "parts[0].cone_angle"),
    ({"parts": [{"spec": {"cone_angle": 35, "sides": 5}}]}, "parts[0].spec.sides"),
    ({"parts": [{"spec": {"cone_angle": 10}}]}, "parts[0].spec.cone_angle"),
    ({"parts": [{"spec": {"thickness": 0.5}}]}, "parts[0].spec.thickness"),
    ({"parts": [{"preset": "juggler", "colour": "red"}]}, "parts[0].colour"),
    ({"parts": [{"preset": "juggler"}], "extra": 1}, "extra"),
])
def test_bad_values_name_their_key(data, key):
    with pytest.raises(SpecError) as err:
        resolve_groups(project_from_dict(data))
    assert err.value.parameter == key
    assert "\n" not in str(err.value)


def test_bad_toml_is_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[machine\nbed = 1")
    with pytest.raises(SpecError, match="not valid TOML"):
        load_project(path)
    with pytest.raises(SpecError, match="not found"):
        load_project(tmp_path / "missing.toml")


def test_another_module_can_contribute_parts():
    from rebo_fold.formats.drawing import Drawing, Path2D
    from rebo_fold.formats.layers import Operation
    from rebo_fold.fabrication.bundle import build_bundle
    from rebo_fold.fabrication.parts import Part, PartGroup, register_part_kind
    import numpy as np

    def plate(entry, material, ctx):
        tri = np.array([[0, 0], [60, 0], [30, 52]], float)
        d = Drawing(60, 52, [Path2D(Operation.CUT, tri, closed=True, role="outline")], [], "plate", "plate")
        return PartGroup(entry.name, "plate", entry.count, (Part(entry.name, d, material.name, entry.count),))

    register_part_kind("test-plate", plate)
    p = project_from_dict({"parts": [{"preset": "juggler-outer"}, {"kind": "test-plate", "name": "plate",
                                                                     "count": 2}],
                           "output": {"formats": ["svg"], "jobsheet": False}})
    b = build_bundle(p)
    assert sorted({a.part for a in b.layouts["paper"].placements}) == ["juggler-outer", "plate"]
    assert len(b.layouts["paper"].placements) == 3
