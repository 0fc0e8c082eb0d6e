"""Long work shows a progress bar on a terminal, and nothing when piped or with --quiet."""

from __future__ import annotations

import io

import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app
from rebo_fold.cli import progress as progress_module

runner = CliRunner()


@pytest.fixture
def terminal(monkeypatch):
    """stderr as a terminal: rich draws into a buffer we can read."""
    from rich import console

    buffer = io.StringIO()
    original = console.Console

    def make(*args, **kwargs):
        kwargs.update(file=buffer, force_terminal=True, width=100)
        return original(*args, **kwargs)

    monkeypatch.setattr(progress_module, "_is_terminal", lambda: True)
    monkeypatch.setattr(console, "Console", make)
    return buffer


@pytest.mark.parametrize("args", [
    ["build", "--preset", "juggler-outer", "--format", "svg"],
    ["pattern", "--format", "dxf"],
    ["juggle", "--bounces", "400", "--json"],
])
def test_a_terminal_sees_the_bar(args, tmp_path, terminal):
    out = [] if args[0] == "juggle" else ["--out", str(tmp_path / "o")]
    res = runner.invoke(app, [*args, *out])
    assert res.exit_code == 0, res.output
    drawn = terminal.getvalue()
    assert "rebo:" in drawn and ("\x1b[" in drawn), drawn[:200]       # rich's escape codes: a live bar


def test_quiet_and_pipes_see_nothing(tmp_path, terminal):
    res = runner.invoke(app, ["pattern", "--format", "dxf", "--quiet", "--out", str(tmp_path / "q")])
    assert res.exit_code == 0 and terminal.getvalue() == ""
    assert res.stderr == ""


def test_the_bar_reports_fractions():
    seen = []
    from rebo_fold import jobs
    from rebo_fold.jobs.juggler import juggler_params

    jobs.juggle(juggler_params(), bounces=400, progress=lambda text, fraction=None: seen.append((text, fraction)))
    fractions = [f for _, f in seen if f is not None]
    assert fractions and fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
