"""Safe output: atomic files, no overwrite without force, no path outside --out."""

from __future__ import annotations

import json

import pytest

from rebo_fold import preset, write_patterns
from rebo_fold.outputs import OutputError, OutputSet, write_result


def test_commit_writes_files_and_manifest(tmp_path):
    out = OutputSet("test")
    out.add("a/b.txt", "hello", format="txt", part="x", profile="-")
    manifest = write_result(out.result({}, None), tmp_path)
    assert (tmp_path / "a" / "b.txt").read_text() == "hello"
    data = json.loads(manifest.read_text())
    assert data["files"] == [{"path": "a/b.txt", "format": "txt", "part": "x", "profile": "-"}]
    assert not [p for p in tmp_path.rglob("*.tmp")]


def test_paths_outside_the_folder_are_refused_before_anything_is_written(tmp_path):
    out = OutputSet("test")
    out.add("ok.txt", "1")
    out.add("../escape.txt", "2")
    with pytest.raises(OutputError, match="leaves the output folder"):
        write_result(out.result({}, None), tmp_path / "o")
    assert not (tmp_path / "escape.txt").exists() and not (tmp_path / "o" / "ok.txt").exists()


def test_existing_files_are_kept_without_force(tmp_path):
    (tmp_path / "f.txt").write_text("old")
    out = OutputSet("test")
    out.add("new.txt", "n")
    out.add("f.txt", "new")
    with pytest.raises(OutputError, match="--force"):
        write_result(out.result({}, None), tmp_path)
    assert (tmp_path / "f.txt").read_text() == "old" and not (tmp_path / "new.txt").exists()
    write_result(out.result({}, None), tmp_path, force=True)
    assert (tmp_path / "f.txt").read_text() == "new"


def test_duplicate_names_are_a_bug():
    out = OutputSet("test")
    out.add("x", "1")
    with pytest.raises(ValueError):
        out.add("x", "2")


def test_write_patterns_is_one_call(tmp_path):
    manifest = write_patterns(preset("juggler"), tmp_path, formats=("dxf",))
    files = json.loads(manifest.read_text())["files"]
    assert [f["path"] for f in files] == ["rebo-outer.dxf", "rebo-inner.dxf"]
