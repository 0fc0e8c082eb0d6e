"""The layers stay in order: kernels compute values only; formats, fabrication, jobs and the CLI sit above.

Every import of every module is read from its source (module level and inside
functions), so a lazy import cannot hide a wrong dependency.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "rebo_fold"
KERNELS = ("pattern", "fold3d", "stiffness", "assembly")
# what a kernel may never import: presentation and everything above it
FORBIDDEN = ("matplotlib", "rebo_fold.formats", "rebo_fold.fabrication", "rebo_fold.jobs", "rebo_fold.cli",
             "rebo_fold.outputs", "rebo_fold.api", "rebo_fold.server", "typer", "svgwrite", "ezdxf")
LAYERS = {  # package: what it may not import (the layers above it)
    "formats": ("rebo_fold.fabrication", "rebo_fold.jobs", "rebo_fold.cli", "rebo_fold.server"),
    "fabrication": ("rebo_fold.jobs", "rebo_fold.cli", "rebo_fold.server"),
    "outputs": ("rebo_fold.jobs", "rebo_fold.cli", "rebo_fold.server", "rebo_fold.fabrication"),
    "jobs": ("rebo_fold.cli", "rebo_fold.server"),
    "sweeps": ("rebo_fold.cli", "rebo_fold.server", "rebo_fold.formats", "rebo_fold.outputs", "matplotlib"),
}


def _module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(path: Path, root: Path = PACKAGE.parent) -> set[str]:
    """Every module ``path`` imports, absolute (relative imports resolved against ``root``)."""
    tree = ast.parse(path.read_text(), str(path))
    here = _module_name(path, root).split(".")
    if path.name != "__init__.py":
        here = here[:-1]                       # the package a plain module sits in
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return out


def _violations(package: str, forbidden: tuple[str, ...]) -> list[str]:
    bad = []
    for path in sorted((PACKAGE / package).rglob("*.py")):
        for mod in sorted(imports(path)):
            if any(mod == f or mod.startswith(f + ".") for f in forbidden):
                bad.append(f"{path.relative_to(PACKAGE.parent)} imports {mod}")
    return bad


@pytest.mark.parametrize("kernel", KERNELS)
def test_kernels_compute_values_only(kernel):
    assert _violations(kernel, FORBIDDEN) == []


@pytest.mark.parametrize("package", sorted(LAYERS))
def test_no_layer_imports_a_layer_above_it(package):
    assert _violations(package, LAYERS[package]) == []


def test_the_walker_sees_lazy_and_relative_imports(tmp_path):
    # the check must be able to fail: a kernel module importing presentation inside a function
    probe = tmp_path / "rebo_fold" / "pattern" / "probe.py"
    probe.parent.mkdir(parents=True)
    probe.write_text("def f():\n    from ..formats.svg import render_svg\n    import matplotlib.pyplot\n")
    found = imports(probe, tmp_path)
    assert {"rebo_fold.formats.svg", "matplotlib.pyplot"} <= found
    assert any(m.startswith("rebo_fold.formats") for m in found)
