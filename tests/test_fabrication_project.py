"""Project files: a full example parses; every bad value is one SpecError naming its key."""

from __future__ import annotations

import pytest

from rebo_fold.errors import SpecError
from rebo_fold.fabrication.kinds import resolve_groups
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


def robot(**options):
    """A robot entry (springs on paper) in a project with paper and 3 mm acrylic."""
    return {"materials": {"paper": {}, "acrylic": {"thickness": 3, "density": 1.19}},
            "parts": [{"kind": "robot", "material": "paper", **options}]}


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
    ({"parts": [{"kind": "gear"}]}, "parts[0].kind"),
    ({"parts": [{"name": "x"}]}, "parts[0]"),
    ({"parts": [{"preset": "nope"}]}, "parts[0].preset"),
    ({"parts": [{"preset": "specimen-15"}]}, "parts[0].cone_angle"),
    ({"parts": [{"spec": {"cone_angle": 35, "sides": 5}}]}, "parts[0].spec.sides"),
    ({"parts": [{"spec": {"cone_angle": 10}}]}, "parts[0].spec.cone_angle"),
    ({"parts": [{"spec": {"thickness": 0.5}}]}, "parts[0].spec.thickness"),
    ({"parts": [{"preset": "juggler", "colour": "red"}]}, "parts[0].colour"),
    ({"parts": [{"preset": "juggler"}], "extra": 1}, "extra"),
    (base(materials={"acrylic": {"thickness": 3, "density": 1.19, "areal_density": 3570}}),
     "materials.acrylic.density"),
    (base(materials={"acrylic": {"thickness": 3, "density": -1}}), "materials.acrylic.density"),
    (base(materials={"acrylic": {"thickness": 25}}), "materials.acrylic.thickness"),
    (robot(), "parts[0].plate_material"),
    (robot(plate_material="paper"), "parts[0].plate_material"),
    (robot(plate_material="steel"), "parts[0].plate_material"),
    (robot(plate_material="acrylic", spec={"plate": {"thickness": 4}}), "parts[0].spec.plate.thickness"),
    (robot(plate_material="acrylic", spec={"plate": {"kerf": 0.2}}), "parts[0].spec.plate.kerf"),
    (robot(plate_material="acrylic", spec={"params": {"dd": 40}}), "parts[0].spec.params.dd"),
    (robot(plate_material="acrylic", spec={"params": {"d": 22}}), "parts[0].spec.params.d"),
    (robot(plate_material="acrylic", spec={"spring": {"outer": {"cone_angle": 45, "tuck": 5, "thickness": 0.3},
                                                      "inner": {"cone_angle": 25, "base_side": 19, "tuck": 0}}}),
     "parts[0].spec.spring.outer.thickness"),
    (robot(plate_material="acrylic", engrave_text="yes"), "parts[0].engrave_text"),
    (robot(plate_material="acrylic", plates=["top"]), "parts[0].plates"),
    ({"parts": [{"kind": "plate", "plates": ["side"]}]}, "parts[0].plates"),
    ({"parts": [{"kind": "plate", "plates": ["top", "top"]}]}, "parts[0].plates"),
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
    import numpy as np

    from rebo_fold.fabrication.bundle import build_bundle
    from rebo_fold.fabrication.kinds import register_part_kind
    from rebo_fold.fabrication.parts import Part, PartGroup
    from rebo_fold.formats.drawing import Drawing, Path2D
    from rebo_fold.formats.layers import Operation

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


ROBOT = """
[machine]
kerf = 0.1

[materials.yupo]
thickness = 0.25
areal_density = 250

[materials.acrylic-4mm]
thickness = 4
density = 1.19

[[parts]]
kind = "robot"
count = 2
material = "yupo"
plate_material = "acrylic-4mm"
[parts.spec.params]
d = 40

[[parts]]
kind = "plate"
name = "spare"
plates = "top"
material = "acrylic-4mm"

[output]
formats = ["svg"]
"""


def test_robot_and_plate_entries_expand_into_springs_and_plates_on_their_materials(tmp_path):
    from rebo_fold.assembly.plates import plate_layout

    path = tmp_path / "robot.toml"
    path.write_text(ROBOT)
    project = load_project(path)
    robot_group, spare = resolve_groups(project)
    assert robot_group.name == "juggler" and robot_group.kind == "robot"        # a robot's default name
    parts = {p.name: p for p in robot_group.parts}
    assert {n: (p.count, p.material) for n, p in parts.items()} == {
        "juggler-outer": (6, "yupo"), "juggler-inner": (6, "yupo"),
        "juggler-bottom-plate": (2, "acrylic-4mm"), "juggler-top-plate": (2, "acrylic-4mm")}
    design = robot_group.design
    assert design.d == 40 and design.plate.thickness == 4 and design.plate.kerf == 0.1      # from the project
    assert {s.thickness for s in design.spring.parts().values()} == {0.25}
    # the slots are sized for the paper the springs are cut from, the outline grown by the machine's kerf
    layout = plate_layout(design, "bottom")
    assert {round(s.width, 9) for s in layout.slots} == {2 * 0.25 + design.plate.slot_clearance}
    outline = next(p for p in parts["juggler-bottom-plate"].drawing.paths if p.role == "outline")
    assert outline.is_arced and parts["juggler-bottom-plate"].drawing.circles
    x0, y0, x1, y1 = parts["juggler-bottom-plate"].footprint
    assert x1 - x0 == pytest.approx(layout.bounds[2] - layout.bounds[0] + 0.1)
    assert not parts["juggler-top-plate"].rotate            # engraved text has no angle: plates stay upright
    assert [p.name for p in spare.parts] == ["spare-top-plate"] and spare.parts[0].count == 1
    from rebo_fold.fabrication.bundle import build_bundle

    b = build_bundle(project)
    assert sorted(b.layouts) == ["acrylic-4mm", "yupo"]
    assert {a.part for a in b.layouts["acrylic-4mm"].placements} == {"juggler-bottom-plate", "juggler-top-plate",
                                                                     "spare-top-plate"}
    text = next(f.data for f in b.outputs.files if f.path.endswith("jobsheet.md")).decode()
    acrylic_ops = text.split("### acrylic-4mm (4 mm)")[1].split("Test score power")[0]
    assert "| 1 | LABEL |" in acrylic_ops and "| 2 | CUT |" in acrylic_ops and "MOUNTAIN" not in acrylic_ops
    plate_mass = b.project.materials["acrylic-4mm"].mass_g(parts["juggler-top-plate"].area)
    assert f"| juggler-top-plate | juggler | 2 | {x1 - x0:.1f} x {y1 - y0:.1f} | acrylic-4mm | {plate_mass:.1f} |" \
        in text
    assert "### juggler springs x 6" in text and "pass them through the plate slots" in text
