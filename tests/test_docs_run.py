"""Every fenced shell and Python block of README.md and docs/*.md runs, in a temporary folder.

Rules (so a reader can trust what the docs show):

* ``bash``/``sh``/``shell`` blocks: each line is a command; it must exit 0.
* ``console`` blocks: ``$ `` lines are commands, the lines after one are what it
  prints.  A command whose shown output starts with ``rebo: error:`` must fail
  with exit 2 and print that error; any other must exit 0.  Every shown line
  (but ``...``) must appear in what the command printed (spaces normalised),
  so the numbers in the docs are the toolkit's numbers.  ``$ cat FILE`` of a
  file that does not exist yet shows the file the reader is meant to have:
  it is written with the shown content.
* ``python`` blocks run as scripts; a block of ``>>>`` lines runs as a doctest.
* ``toml`` blocks whose first line is ``# rebo ... --spec NAME.toml ...`` are
  written to NAME.toml and that command is run.
* ``rebo`` commands run in-process; ``pip install ...`` is dropped (the test
  runs in the installed package) and ``python -m pytest`` is the suite itself.
  Anything else runs in bash.
* A block right after ``<!-- docs-test: skip (reason) -->`` is not run; one right after
  ``<!-- docs-test: needs PART -->`` runs where that optional part is installed (it skips otherwise,
  naming the install command, and fails under REBO_REQUIRE_ALL=1: see optional_parts).

Each block gets a fresh folder with ``examples/`` linked in.
"""

from __future__ import annotations

import doctest
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
RUN = ("bash", "sh", "shell", "console", "python", "toml")
FENCE = re.compile(r"(<!-- docs-test: skip[^>]*-->\s*\n)?(?:<!-- docs-test: needs (\w+) -->\s*\n)?```(\w*)\n(.*?)```",
                   re.S)
NEEDS = {"sweep": ("distributed", "pyarrow"), "cholmod": ("cholespy",)}   # part -> the modules its blocks need


def blocks() -> list:
    out = []
    for path in DOCS:
        text = path.read_text()
        for m in FENCE.finditer(text):
            needs, lang, body = m.group(2), m.group(3), m.group(4)
            if lang not in RUN or m.group(1):
                continue
            if lang == "toml" and not body.startswith("# rebo "):
                continue
            line = text[: m.start(3)].count("\n") + 1
            out.append(pytest.param(lang, body, needs, id=f"{path.relative_to(ROOT)}:{line}"))
    return out


def _norm(text: str) -> str:
    return " ".join(text.split())


def _run(command: str, cwd: Path) -> tuple[int, str]:
    """Exit code and printed text (stdout and stderr) of one documented command."""
    command = re.sub(r"^pip install [^&;]*(&&\s*)?", "", command.strip())
    if not command or command.startswith("python -m pytest"):
        return 0, ""
    words = shlex.split(command, comments=True)
    if words and words[0] == "rebo" and not re.search(r"[|&;<>]", command.split("#")[0]):
        old = os.getcwd()
        os.chdir(cwd)
        try:
            res = CliRunner().invoke(app, words[1:], catch_exceptions=False)
        finally:
            os.chdir(old)
        return res.exit_code, res.output
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
           "MPLBACKEND": "Agg"}
    proc = subprocess.run(["bash", "-c", command], cwd=cwd, capture_output=True, text=True, timeout=600, env=env)
    return proc.returncode, proc.stdout + proc.stderr


def _console(body: str, cwd: Path) -> None:
    steps: list[tuple[str, list[str]]] = []
    for line in body.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps:
            steps[-1][1].append(line)
    assert steps, "a console block with no $ command"
    for command, shown in steps:
        cat = re.fullmatch(r"cat (\S+)(\s+#.*)?", command)
        if cat and not (cwd / cat.group(1)).exists():
            (cwd / cat.group(1)).write_text("\n".join(shown) + "\n")
            continue
        code, printed = _run(command, cwd)
        expected = [s for s in shown if s.strip() and s.strip() != "..."]
        failing = bool(expected) and expected[0].startswith("rebo: error:")
        assert code == (2 if failing else 0), f"$ {command} exited {code}:\n{printed}"
        text = _norm(printed)
        missing = [s for s in expected if _norm(s) not in text]
        if failing:       # an error is one line, however the docs wrap it
            missing = [] if _norm(" ".join(expected)) in text else ["\n".join(expected)]
        assert not missing, f"$ {command} did not print:\n" + "\n".join(missing) + f"\n--- it printed:\n{printed}"


@pytest.mark.parametrize("lang,body,needs", blocks())
def test_documented_block_runs(lang, body, needs, tmp_path, monkeypatch):
    if needs:
        from optional_parts import module

        for name in NEEDS[needs]:
            module(name, needs)
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    if lang == "console":
        _console(body, tmp_path)
    elif lang == "python":
        if body.lstrip().startswith(">>>"):
            test = doctest.DocTestParser().get_doctest(body, {}, "docs", None, 0)
            runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
            runner.run(test)
            assert runner.failures == 0, f"{runner.failures} doctest example(s) failed"
        else:
            exec(compile(body, "<docs>", "exec"), {"__name__": "__docs__"})
    elif lang == "toml":
        command = body.splitlines()[0][2:]
        name = re.search(r"--spec (\S+\.toml)", command).group(1)
        (tmp_path / name).write_text(body)
        code, printed = _run(command, tmp_path)
        assert code == 0, f"{command}:\n{printed}"
    else:
        for line in body.splitlines():
            if line.strip() and not line.lstrip().startswith("#"):
                code, printed = _run(line, tmp_path)
                assert code == 0, f"{line}:\n{printed}"


def test_the_runner_catches_a_wrong_number(tmp_path):
    with pytest.raises(AssertionError, match="did not print"):
        _console("$ rebo info --cone-angle 35\nalpha_deg 99.0000\n", tmp_path)
    with pytest.raises(AssertionError, match="exited 2"):
        _console("$ rebo info --cone-angle 5\n", tmp_path)
