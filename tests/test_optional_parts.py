"""The skip-or-fail switch: a test that needs a part that is absent skips, naming the command that installs
it, and fails instead under REBO_REQUIRE_ALL=1 (as .ci/run sets it)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent

NEEDS_ABSENT_PARTS = '''
from optional_parts import module, program

def test_needs_a_program():
    program("no-such-program-rebo", "inkscape")

def test_needs_a_module():
    module("no_such_module_rebo", "fe")
'''


@pytest.mark.parametrize("require_all", ["", "1"])
def test_an_absent_part_skips_with_the_install_command_or_fails_when_every_part_is_required(tmp_path, require_all):
    (tmp_path / "test_needs.py").write_text(NEEDS_ABSENT_PARTS)
    env = {**os.environ, "REBO_REQUIRE_ALL": require_all, "PYTHONPATH": str(TESTS)}
    res = subprocess.run([sys.executable, "-m", "pytest", "-rsf", "-p", "no:cacheprovider", "-o", "addopts=",
                          str(tmp_path)], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    if require_all:
        assert res.returncode == 1 and "2 failed" in res.stdout, res.stdout
        assert "REBO_REQUIRE_ALL=1 requires every optional part" in res.stdout
    else:
        assert res.returncode == 0 and "2 skipped" in res.stdout, res.stdout
    assert "install it with: apt-get install -y inkscape" in res.stdout
    assert 'install it with: pip install ".[fe]"' in res.stdout
