"""What CI installed, and which dependencies have shipped past their caps.

    python .ci/deps.py versions   # each requirement of pyproject.toml, its range and the version installed
    python .ci/deps.py caps       # each requirement whose newest release lies beyond its range (never fails)

Both read pyproject.toml (dependencies and every extra), so the lists cannot drift from it.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.version import InvalidVersion, Version

ROOT = Path(__file__).resolve().parent.parent


def requirements() -> list[tuple[str, Requirement]]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    rows = [("runtime", Requirement(r)) for r in project["dependencies"]]
    for extra, reqs in project.get("optional-dependencies", {}).items():
        rows += [(extra, Requirement(r)) for r in reqs]
    return rows


def newest(name: str) -> Version | None:
    """The newest release on the package index (what a fresh `pip install` could see)."""
    out = subprocess.run([sys.executable, "-m", "pip", "index", "versions", name], capture_output=True, text=True,
                         timeout=120).stdout
    match = re.search(r"Available versions:\s*(.+)", out)
    if not match:
        return None
    versions = []
    for text in match.group(1).split(","):
        try:
            v = Version(text.strip())
        except InvalidVersion:
            continue
        if not v.is_prerelease:
            versions.append(v)
    return max(versions) if versions else None


def versions() -> None:
    print(f"ci: Python {sys.version.split()[0]}; resolved versions (group, requirement, installed):")
    for group, req in requirements():
        try:
            have = metadata.version(req.name)
        except metadata.PackageNotFoundError:
            have = "not installed"
        print(f"ci:   {group:8} {str(req):32} {have}")


def caps() -> None:
    beyond = []
    for group, req in requirements():
        latest = newest(req.name)
        if latest is not None and latest not in req.specifier:
            beyond.append(f"{req.name} {latest} ({group}; allowed: {req.specifier})")
    if beyond:
        print("ci: newest releases beyond their caps -- test them, then raise the caps in pyproject.toml:")
        for line in beyond:
            print(f"ci:   {line}")
    else:
        print("ci: every dependency's newest release lies inside its range")


if __name__ == "__main__":
    {"versions": versions, "caps": caps}[sys.argv[1]]()
