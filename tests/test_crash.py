"""A defect is one line, never a traceback: exit 70, the details in a file, nothing written;
--debug shows the traceback; a dependency whose API moved is named with its version and our range."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rebo_fold import __version__
from rebo_fold.cli import app

LINE = re.compile(r"rebo: internal error: (\w+): (.*) \((.*)rebo_fold (\S+); details in (\S+)\)$")


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("REBO_DEBUG", raising=False)
    return tmp_path / "cache" / "rebo_fold" / "crashes"


def _boom(*args, **kwargs):
    raise RuntimeError("injected\nfailure")


def test_an_injected_failure_prints_one_line_exits_70_and_writes_the_details(tmp_path, cache, monkeypatch):
    monkeypatch.setattr("rebo_fold.jobs.pattern", _boom)
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["pattern", "--out", str(out)])
    assert res.exit_code == 70
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output
    m = LINE.match(lines[0])
    assert m, lines[0]
    assert m.group(1) == "RuntimeError" and m.group(2) == "injected failure" and m.group(4) == __version__
    details = Path(m.group(5))
    assert details.parent == cache and details.is_file()
    text = details.read_text()
    assert "Traceback (most recent call last)" in text and "_boom" in text and "RuntimeError: injected" in text
    assert not out.exists() and not any(".rebo-" in p.name for p in tmp_path.iterdir())


def test_a_failure_while_writing_leaves_nothing_behind(tmp_path, cache, monkeypatch):
    from rebo_fold.outputs import write

    def half(result, paths, root, stage):
        (stage / "half.svg").parent.mkdir(parents=True, exist_ok=True)
        (stage / "half.svg").write_bytes(b"<svg")
        raise KeyError("injected")

    monkeypatch.setattr(write, "_stage", half)
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("x")
    res = CliRunner().invoke(app, ["pattern", "--out", str(out)])
    assert res.exit_code == 70 and res.stderr.startswith("rebo: internal error: KeyError: 'injected'")
    assert sorted(p.name for p in out.iterdir()) == ["mine.txt"]


def test_a_relative_cache_home_is_ignored(tmp_path, monkeypatch):
    from rebo_fold.cli.crash import crash_folder

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("XDG_CACHE_HOME", "relcache")
    assert crash_folder() == tmp_path / "home" / ".cache" / "rebo_fold" / "crashes"


@pytest.mark.parametrize("value,debug", [("1", True), ("true", True), ("0", False), ("", False), ("no", False)])
def test_rebo_debug_turns_debugging_on_only_when_it_says_so(cache, monkeypatch, value, debug):
    monkeypatch.setattr("rebo_fold.jobs.info", _boom)
    monkeypatch.setenv("REBO_DEBUG", value)
    res = CliRunner().invoke(app, ["info"])
    assert res.exit_code == 70
    assert ("Traceback (most recent call last)" in res.stderr) is debug
    assert len(res.stderr.strip().splitlines()) > 1 if debug else len(res.stderr.strip().splitlines()) == 1


def test_debug_shows_the_traceback_instead(cache, monkeypatch):
    monkeypatch.setattr("rebo_fold.jobs.info", _boom)
    res = CliRunner().invoke(app, ["--debug", "info"])
    assert res.exit_code == 70
    assert "Traceback (most recent call last)" in res.stderr and "RuntimeError: injected" in res.stderr
    assert not cache.exists()


def test_a_dependency_api_that_moved_is_named_with_its_version_and_our_range(cache, monkeypatch):
    from importlib import metadata

    def moved(*args, **kwargs):
        raise ImportError("cannot import name 'FillRule' from 'manifold3d'", name="manifold3d")

    monkeypatch.setattr("rebo_fold.jobs.fold", moved)
    res = CliRunner().invoke(app, ["fold", "--layers", "1", "--no-preview"])
    assert res.exit_code == 70
    line = res.stderr.strip()
    have = metadata.version("manifold3d")
    assert f"manifold3d {have} is installed; rebo_fold supports manifold3d>=" in line, line
    assert line.startswith("rebo: internal error: ImportError: cannot import name 'FillRule'")


def test_a_real_process_exits_70_with_one_line(tmp_path):
    # the same handler in a real `rebo` process: a failure injected through Python's startup hook
    hook = tmp_path / "sitecustomize.py"
    hook.write_text("import rebo_fold.jobs as j\n"
                    "def boom(*a, **k):\n    raise ZeroDivisionError('injected')\n"
                    "j.info = boom\n")
    env = {"PYTHONPATH": f"{tmp_path}:{Path(__file__).resolve().parents[1]}", "XDG_CACHE_HOME": str(tmp_path),
           "PATH": "/usr/bin:/bin"}
    res = subprocess.run([sys.executable, "-m", "rebo_fold", "info"], capture_output=True, text=True, env=env,
                         timeout=120)
    assert res.returncode == 70, res.stderr
    assert res.stderr.count("\n") == 1 and res.stderr.startswith("rebo: internal error: ZeroDivisionError")
