"""Every job runs in memory: files as bytes with their manifest entries, a strict-JSON report, nothing written."""

from __future__ import annotations

import json

import ezdxf
import pytest

from rebo_fold import jobs, preset
from rebo_fold.assembly.robot import RobotSpec
from rebo_fold.choices import PatternFormat, Profile, TrajectoryKind
from rebo_fold.errors import SpecError
from rebo_fold.fabrication.project import project_for_design
from rebo_fold.formats.strict_json import dumps
from rebo_fold.jobs.juggler import juggler_params
from rebo_fold.pattern.spec import ReboSpec

CASES = {
    "info": lambda: jobs.info(preset("juggler")),
    "presets": lambda: jobs.presets(),
    "pattern": lambda: jobs.pattern(preset("juggler"), formats=tuple(PatternFormat), profile=Profile.PRINT),
    "fold": lambda: jobs.fold(ReboSpec(n_layers=2), formats=("stl", "glb", "fold"), preview=False),
    "preview": lambda: jobs.preview(ReboSpec(n_layers=2), views=("isometric",)),
    "stiffness": lambda: jobs.stiffness(preset("juggler"), plot=True),
    "design": lambda: jobs.design(1000, patterns=True, plot=True),
    "build": lambda: jobs.build(project_for_design(preset("juggler-outer"), "outer", 2)),
    "robot": lambda: jobs.robot(RobotSpec(), preview=False),
    "workspace": lambda: jobs.workspace(juggler_params(), order=6, mesh_resolution=8, plot=True, bundle=True),
    "trajectory": lambda: jobs.trajectory(juggler_params(), TrajectoryKind.CIRCLE, csv=True),
    "juggle": lambda: jobs.juggle(juggler_params(), bounces=5, csv=True),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_job_returns_everything_in_memory_and_writes_nothing(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = CASES[name]()
    assert result.command == name
    assert list(tmp_path.iterdir()) == []                       # a job writes nothing
    json.loads(dumps(result.report))                            # strict JSON (no NaN)
    manifest = json.loads(dumps(result.manifest()))
    assert manifest["command"] == name and manifest["units"]["length"] == "mm"
    assert [f["path"] for f in manifest["files"]] == [f.path for f in result.bundle]
    for f in result.files:
        assert isinstance(f.data, bytes) and f.data and f.format
    assert all(isinstance(w, str) for w in result.warnings)


def test_a_pattern_job_builds_each_drawing_once_for_every_2d_format():
    result = jobs.pattern(preset("juggler"), formats=("svg", "dxf", "png"))
    assert set(result.values.drawings) == {"outer", "inner"}
    doc = ezdxf.read(__import__("io").StringIO(result.file("rebo-outer.dxf").data.decode()))
    assert doc.header["$INSUNITS"] == 4 and not doc.audit().has_errors


def test_single_files_are_not_in_the_bundle_unless_asked():
    result = jobs.stiffness(preset("juggler"), plot=True)
    assert result.file("plot").data[:8] == b"\x89PNG\r\n\x1a\n" and result.bundle == ()
    both = jobs.workspace(juggler_params(), order=6, mesh_resolution=8, plot=True, bundle=True)
    assert both.file("plot") in both.bundle


def test_a_job_refuses_bad_values_with_the_parameter_named():
    with pytest.raises(SpecError, match=r"^springs: "):      # the field; the CLI names its flag --springs
        jobs.stiffness(preset("juggler"), springs=0)
    with pytest.raises(SpecError, match=r"^part: "):
        jobs.pattern(ReboSpec(), part="outer")
