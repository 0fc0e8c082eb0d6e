"""A user's files are never lost: --force replaces exactly the old manifest's files, the folder itself is
never moved or re-created, and the --out values that can only be mistakes are refused before any work."""

from __future__ import annotations

import os
import stat
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app


def _run(*args: str):
    return CliRunner().invoke(app, list(args))


def _tree(folder: Path) -> dict[str, tuple[str, int, str]]:
    """Every entry below ``folder`` (links not followed): kind, mode, and a file's bytes or a link's target."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = os.lstat(p)
            kind = "link" if stat.S_ISLNK(st.st_mode) else "dir" if stat.S_ISDIR(st.st_mode) else "file"
            what = os.readlink(p) if kind == "link" else p.read_bytes().hex()[:64] if kind == "file" else ""
            out[str(p.relative_to(folder))] = (kind, stat.S_IMODE(st.st_mode), what)
    return out


def test_force_keeps_a_symlinked_folder_its_target_and_the_folder_mode(tmp_path):
    out, elsewhere = tmp_path / "p", tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "precious.txt").write_text("keep me")
    assert _run("pattern", "--out", str(out)).exit_code == 0
    (out / "linked-dir").symlink_to(elsewhere, target_is_directory=True)
    (out / "notes").mkdir()
    (out / "notes" / "n.md").write_text("mine")
    out.chmod(0o700)
    ino = out.stat().st_ino
    res = _run("pattern", "--format", "svg", "--out", str(out), "--force")
    assert res.exit_code == 0, res.output
    assert (out / "linked-dir").is_symlink() and (elsewhere / "precious.txt").read_text() == "keep me"
    assert (out / "notes" / "n.md").read_text() == "mine"
    assert stat.S_IMODE(out.stat().st_mode) == 0o700 and out.stat().st_ino == ino   # the same folder, its mode
    names = {p.name for p in out.iterdir()}
    assert not any(n.endswith((".dxf", ".fold")) for n in names), "the old bundle's other files were not removed"
    assert not any(".rebo-" in n for n in names) and not any(".rebo-" in p.name for p in tmp_path.iterdir())


def test_force_replaces_a_file_keeping_its_mode(tmp_path):
    out = tmp_path / "p"
    assert _run("pattern", "--format", "svg", "--out", str(out)).exit_code == 0
    svg = next(out.glob("*.svg"))
    svg.chmod(0o640)
    assert _run("pattern", "--format", "svg", "--cone-angle", "40", "--out", str(out), "--force").exit_code == 0
    assert stat.S_IMODE(svg.stat().st_mode) == 0o640 and "40" in (out / "manifest.json").read_text()


def test_a_read_only_folder_is_refused_with_exit_1_and_left_alone(tmp_path):
    out = tmp_path / "ro"
    out.mkdir()
    (out / "mine.txt").write_text("x")
    out.chmod(0o555)
    try:
        before = _tree(out)
        res = _run("pattern", "--out", str(out), "--force")
        assert res.exit_code == 1, res.output
        assert res.stderr.strip() == f"rebo: error: cannot write {out}: the folder is read-only"
        assert _tree(out) == before and stat.S_IMODE(out.stat().st_mode) == 0o555
        assert not any(".rebo-" in p.name for p in tmp_path.iterdir())
    finally:
        out.chmod(0o755)


@pytest.mark.parametrize("where", [".", ".."])
def test_out_dot_and_dot_dot_keep_every_file_and_folder_they_held(tmp_path, monkeypatch, where):
    work = tmp_path / "project" / "work"
    (work / "src").mkdir(parents=True)
    (work / "src" / "a.py").write_text("print(1)")
    (work / "data.csv").write_text("1,2")
    (tmp_path / "project" / "README").write_text("hello")
    (work / "link").symlink_to(tmp_path, target_is_directory=True)
    folder = work if where == "." else work.parent
    before = _tree(folder)
    monkeypatch.chdir(work)
    t = time.perf_counter()
    res = _run("pattern", "--format", "svg,fold", "--out", where)
    assert res.exit_code == 0, res.output
    assert time.perf_counter() - t < 30
    after = _tree(folder)
    assert {k: v for k, v in after.items() if k in before} == before       # everything it held, as it was
    added = sorted(set(after) - set(before))
    assert added and all(k.endswith((".svg", ".fold", "manifest.json")) and "/" not in k for k in added), added
    # a second run without --force is refused; with --force it replaces exactly its own files
    assert _run("pattern", "--format", "svg,fold", "--out", where).exit_code == 2
    assert _run("pattern", "--format", "svg", "--out", where, "--force").exit_code == 0
    final = _tree(folder)
    assert {k: v for k, v in final.items() if k in before} == before
    assert not any(k.endswith(".fold") for k in final) and any(k.endswith(".svg") for k in final)


@pytest.mark.parametrize("out", ["", "   ", "/", "~", "HOME"])
def test_forbidden_outs_are_refused_in_under_a_second_with_nothing_staged(tmp_path, monkeypatch, out):
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(tmp_path)
    value = str(home) if out in ("~", "HOME") else out
    before = _tree(tmp_path)
    t = time.perf_counter()
    res = _run("build", "--preset", "juggler", "--out", value, "--force")
    took = time.perf_counter() - t
    assert res.exit_code == 2, res.output
    line = res.stderr.strip()
    assert line.startswith("rebo: error: --out") and "\n" not in line
    assert ("empty" in line) if not out.strip() else ("root folder" in line or "home folder" in line)
    assert took < 1.0, f"refused after {took:.2f} s"
    assert _tree(tmp_path) == before


def test_the_api_refuses_the_same_outs(tmp_path, monkeypatch):
    from rebo_fold import jobs, write_result
    from rebo_fold.outputs import OutputError
    from rebo_fold.pattern.presets import preset

    monkeypatch.setenv("HOME", str(tmp_path))
    result = jobs.pattern(preset("juggler-outer"), formats=("svg",))
    for out in ("", "/", tmp_path):
        with pytest.raises(OutputError, match="--out"):
            write_result(result, out, force=True)


def test_force_never_removes_a_file_outside_the_folder_that_an_old_manifest_names(tmp_path):
    import json

    out, elsewhere = tmp_path / "p", tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "keep.svg").write_text("mine")
    (tmp_path / "outside.svg").write_text("mine too")
    assert _run("pattern", "--format", "svg", "--out", str(out)).exit_code == 0
    (out / "linked").symlink_to(elsewhere, target_is_directory=True)
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["files"] += [{"path": "linked/keep.svg"}, {"path": "../outside.svg"}, {"path": str(tmp_path / "x")}]
    (out / "manifest.json").write_text(json.dumps(manifest))
    assert _run("pattern", "--format", "svg", "--out", str(out), "--force").exit_code == 0
    assert (elsewhere / "keep.svg").read_text() == "mine" and (tmp_path / "outside.svg").read_text() == "mine too"
