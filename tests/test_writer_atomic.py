"""A bundle appears whole or not at all, and a user's files stay: a new folder is staged beside and
renamed in; an existing one is staged inside and committed under a journal, the manifest last.

The kill test runs a writer in a subprocess and SIGKILLs it at random instants
while it commits, many times, onto a fresh folder and onto a folder holding a
previous bundle and a user's own file; after every kill every file is whole and
the folder holds the old bundle, the new one, or (inside a commit) no manifest;
the next run finishes the commit and leaves no temporary behind.
"""

from __future__ import annotations

import errno
import json
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rebo_fold.outputs import OutputError, OutputSet, write_result
from rebo_fold.outputs import write as w


def _result(tag: str, names=("a.txt", "sub/b.txt"), size: int = 10):
    out = OutputSet("test")
    for n in names:
        out.add(n, (tag * size)[:size], format="txt")
    return out.result({}, None)


def _hidden(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".rebo-" in p.name)


def test_a_fresh_folder_gets_the_whole_bundle_and_no_temporary(tmp_path):
    manifest = write_result(_result("x"), tmp_path / "out")
    assert json.loads(manifest.read_text())["files"][1]["path"] == "sub/b.txt"
    assert (tmp_path / "out" / "sub" / "b.txt").read_text() == "x" * 10
    assert _hidden(tmp_path) == []


def test_force_replaces_the_previous_bundle_and_keeps_the_users_files(tmp_path):
    out = tmp_path / "out"
    write_result(_result("o", ("a.txt", "old-only.txt", "dir/c.txt")), out)
    (out / "notes.md").write_text("mine")
    (out / "mine").mkdir()
    (out / "mine" / "x.dat").write_bytes(b"1")
    with pytest.raises(OutputError, match="--force"):
        write_result(_result("n"), out)
    assert (out / "a.txt").read_text() == "o" * 10          # refused: nothing changed
    write_result(_result("n"), out, force=True)
    names = sorted(str(p.relative_to(out)) for p in out.rglob("*"))
    assert names == ["a.txt", "manifest.json", "mine", "mine/x.dat", "notes.md", "sub", "sub/b.txt"]
    assert (out / "notes.md").read_text() == "mine" and (out / "a.txt").read_text() == "n" * 10
    assert _hidden(tmp_path) == []


def test_other_files_in_the_folder_stay_without_force(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "readme.txt").write_text("keep")
    write_result(_result("x"), out)
    assert (out / "readme.txt").read_text() == "keep" and (out / "manifest.json").is_file()


def test_a_file_in_the_way_is_refused_before_anything(tmp_path):
    (tmp_path / "afile").write_text("x")
    for target in (tmp_path / "afile", tmp_path / "afile" / "sub"):
        with pytest.raises(OutputError, match=r"is a file|not a folder"):
            write_result(_result("x"), target)
    assert _hidden(tmp_path) == [] and (tmp_path / "afile").read_text() == "x"


def test_a_commit_a_kill_interrupted_is_finished_by_the_next_run(tmp_path):
    out = tmp_path / "out"
    write_result(_result("o", ("a.txt", "gone.txt")), out)
    dead = _dead_pid()
    stage = out / f".rebo-stage-{dead}-abcd"
    (stage / "new" / "sub").mkdir(parents=True)
    (stage / "new" / "sub" / "b.txt").write_text("n" * 10)       # a.txt already moved in before the kill
    (stage / "new" / "manifest.json").write_text(json.dumps({"tool": "rebo_fold", "files": [
        {"path": "a.txt"}, {"path": "sub/b.txt"}]}))
    (out / "a.txt").write_text("n" * 10)
    (out / "manifest.json").unlink()
    (stage / "journal.json").write_text(json.dumps({"moves": ["a.txt", "sub/b.txt"], "remove": ["gone.txt"]}))
    w.clean_stale(out)
    assert sorted(p.name for p in out.iterdir()) == ["a.txt", "manifest.json", "sub"]
    assert (out / "sub" / "b.txt").read_text() == "n" * 10


def test_a_stage_without_a_journal_is_removed_and_the_folder_kept(tmp_path):
    out = tmp_path / "out"
    write_result(_result("o"), out)
    stage = out / f".rebo-stage-{_dead_pid()}-abcd"
    (stage / "new").mkdir(parents=True)
    (stage / "new" / "a.txt").write_text("half")
    write_result(_result("n"), out, force=True)
    assert (out / "a.txt").read_text() == "n" * 10 and _hidden(out) == []


def test_a_full_disk_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    out = tmp_path / "out"
    write_result(_result("o"), out)

    def full(self, data):
        raise OSError(errno.ENOSPC, "No space left on device", str(self))

    monkeypatch.setattr(Path, "write_bytes", full)
    with pytest.raises(OSError, match="No space"):
        write_result(_result("n"), out, force=True)
    monkeypatch.undo()
    assert (out / "a.txt").read_text() == "o" * 10 and _hidden(tmp_path) == [] and _hidden(out) == []
    assert (out / "manifest.json").is_file()


def test_the_cli_says_a_full_disk_in_one_line_with_exit_1(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from rebo_fold.cli import app

    def full(self, data):
        raise OSError(errno.ENOSPC, "No space left on device", str(self))

    monkeypatch.setattr(Path, "write_bytes", full)
    res = CliRunner().invoke(app, ["pattern", "--format", "dxf", "--out", str(tmp_path / "o")])
    assert res.exit_code == 1
    assert res.stderr.strip().splitlines()[-1].startswith("rebo: error: cannot write") and "No space" in res.stderr
    assert not (tmp_path / "o").exists() and _hidden(tmp_path) == []


def test_a_stale_single_file_temporary_is_removed(tmp_path):
    stale = tmp_path / f".plot.png.rebo-{_dead_pid()}-xyz.tmp"
    stale.write_bytes(b"half")
    w.write_file(tmp_path / "plot.png", b"png", False, (".png",), "--plot")
    assert (tmp_path / "plot.png").read_bytes() == b"png" and not stale.exists()


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


WRITER = """
import sys
from rebo_fold.outputs import OutputSet, write_result
tag, force = sys.argv[2], sys.argv[3] == "1"
out = OutputSet("kill")
for i in range(150):
    out.add(f"d{i % 7}/f{i:03d}.bin", tag.encode() * 40000, format="bin")
write_result(out.result({}, None), sys.argv[1], force=force)
"""


def _state(out: Path) -> str:
    """'absent', 'old', 'new' or 'committing' (no manifest) -- failing on a half-written file or a manifest
    that lists a file that is not there."""
    if not out.exists():
        return "absent"
    files = [p for p in out.rglob("*") if p.is_file() and ".rebo-stage-" not in str(p)]
    assert all(p.stat().st_size == 40000 for p in files if p.name not in ("manifest.json", "user.txt"))
    if not (out / "manifest.json").exists():
        assert any(p.name.startswith(".rebo-stage-") for p in out.iterdir()), "no manifest and no journal"
        return "committing"
    manifest = json.loads((out / "manifest.json").read_text())
    listed = {f["path"] for f in manifest["files"]}
    present = {str(p.relative_to(out)) for p in files} - {"manifest.json", "user.txt"}
    assert present == listed, f"files {sorted(present ^ listed)[:3]} not matching the manifest"
    tags = {(out / p).read_bytes()[:1] for p in listed}
    assert len(tags) == 1
    return tags.pop().decode()


@pytest.mark.parametrize("start", ["fresh", "previous"])
def test_sigkill_at_random_instants_never_leaves_half_a_bundle(tmp_path, start):
    rng = random.Random(7)
    script = tmp_path / "writer.py"
    script.write_text(WRITER)
    seen = set()
    # the first kill lands as the commit starts, the last long after it ended, the rest anywhere between
    delays = [0.0] + [rng.uniform(0.0, 0.05) for _ in range(10)] + [0.5]
    for run, delay in enumerate(delays):
        parent = tmp_path / f"run{run}"
        parent.mkdir()
        out = parent / "out"
        if start == "previous":
            subprocess.run([sys.executable, str(script), str(out), "o", "0"], check=True)
            (out / "user.txt").write_text("mine")
        proc = subprocess.Popen([sys.executable, str(script), str(out), "n", "1"])
        deadline = time.monotonic() + 30
        while proc.poll() is None and not any(".rebo-" in p.name for p in
                                              [*parent.iterdir(), *(out.iterdir() if out.is_dir() else [])]):
            if time.monotonic() > deadline:
                proc.kill()
                pytest.fail("the writer never started its commit")
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        state = _state(out)
        seen.add(state)
        assert state in (("absent", "n") if start == "fresh" else ("o", "n", "committing"))
        if start == "previous":
            assert (out / "user.txt").read_text() == "mine"
        # the next run cleans what the killed one left
        subprocess.run([sys.executable, str(script), str(out), "n", "1"], check=True)
        assert _state(out) == "n" and _hidden(parent) == [] and _hidden(out) == []
    assert {"absent", "n"} <= seen or {"o", "n"} <= seen, seen   # kills landed before and after the commit


def test_each_command_has_its_own_default_folder(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from rebo_fold.cli import app

    monkeypatch.chdir(tmp_path)
    runs = [["pattern", "--format", "dxf"], ["fold", "--layers", "1", "--format", "stl", "--no-preview",
                                              "--no-solid"],
            ["preview", "--layers", "1", "--views", "side"]]
    for args in runs:
        res = CliRunner().invoke(app, args)
        assert res.exit_code == 0, (args, res.output)
    folders = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.glob("out/*"))
    assert folders == ["out/fold", "out/pattern", "out/preview"]
    assert all((tmp_path / f / "manifest.json").is_file() for f in folders)
