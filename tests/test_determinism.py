"""Every command, run in two processes with different PYTHONHASHSEED, writes byte-identical files.

Each process runs the whole list of commands in-process (one interpreter per
seed), so set and dict ordering that depends on string hashing would show.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

COMMANDS = [
    ["pattern", "--preset", "juggler", "--format", "svg,dxf,fold,png", "--out", "pattern"],
    ["pattern", "--cone-angle", "35", "--profile", "simulator", "--out", "pattern-sim"],
    ["pattern", "--preset", "juggler", "--profile", "print", "--perforate", "2/1", "--out", "pattern-print"],
    ["fold", "--preset", "juggler", "--format", "stl,3mf,obj,ply,glb,fold", "--out", "fold"],
    ["preview", "--cone-angle", "35", "--views", "isometric,sections", "--out", "preview"],
    ["stiffness", "--preset", "juggler", "--plot", "stiffness.png"],
    ["design", "--stiffness", "1000", "--out", "design", "--plot", "design.png"],
    ["build", "--preset", "juggler", "--count", "2", "--zip", "--out", "build"],
    ["robot", "--out", "robot"],
    ["workspace", "--order", "8", "--mesh-resolution", "12", "--out", "workspace"],
    ["trajectory", "circle", "--out", "trajectory"],
    ["juggle", "--bounces", "8", "--out", "juggle"],
]

DRIVER = """
import sys
from typer.testing import CliRunner
from rebo_fold.cli import app
for args in {commands!r}:
    res = CliRunner().invoke(app, args, catch_exceptions=False)
    assert res.exit_code == 0, (args, res.output)
"""


def _digests(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_every_command_writes_the_same_bytes_under_two_hash_seeds(tmp_path):
    runs = []
    for seed in ("0", "4"):     # seeds under which ezdxf once ordered its CLASSES section differently
        folder = tmp_path / f"seed{seed}"
        folder.mkdir()
        env = {**os.environ, "PYTHONHASHSEED": seed, "MPLBACKEND": "Agg"}
        subprocess.run([sys.executable, "-c", DRIVER.format(commands=COMMANDS)], cwd=folder, env=env, check=True,
                       timeout=900)
        runs.append(_digests(folder))
    first, second = runs
    assert len(first) > 60 and set(first) == set(second)
    differ = sorted(name for name in first if first[name] != second[name])
    assert differ == []
