"""Exporters, keyed by file suffix behind one ``export(obj, path)``.

Exporters read the computing packages (``pattern``, ``fold3d``, ...); those
never import this package.  Each entry names a module and a renderer
``render(obj, **options) -> bytes``; modules load on first use.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

# suffix -> (module, function).  Add a format by adding a line here.
REGISTRY: dict[str, tuple[str, str]] = {
    "svg": ("rebo_fold.formats.svg", "render_svg"),
    "dxf": ("rebo_fold.formats.dxf", "render_dxf"),
    "fold": ("rebo_fold.formats.fold", "render_fold"),
    "png": ("rebo_fold.formats.png", "render_png"),
    "stl": ("rebo_fold.formats.mesh3d", "render_stl"),
    "3mf": ("rebo_fold.formats.mesh3d", "render_3mf"),
    "obj": ("rebo_fold.formats.mesh3d", "render_obj"),
    "ply": ("rebo_fold.formats.mesh3d", "render_ply"),
    "glb": ("rebo_fold.formats.mesh3d", "render_glb"),
    "png3d": ("rebo_fold.formats.fold_preview", "render_png"),   # folded-state preview (a .png file)
}


def formats() -> list[str]:
    return sorted(REGISTRY)


def renderer(fmt: str) -> Callable[..., bytes]:
    fmt = fmt.lower().lstrip(".")
    if fmt not in REGISTRY:
        raise ValueError(f"unknown format {fmt!r}; known: {', '.join(formats())}")
    module, func = REGISTRY[fmt]
    return getattr(importlib.import_module(module), func)


def render(obj: Any, fmt: str, **options: Any) -> bytes:
    """The bytes of ``obj`` in format ``fmt`` (a suffix such as 'svg')."""
    return renderer(fmt)(obj, **options)


def export(obj: Any, path: str | Path, **options: Any) -> Path:
    """Write ``obj`` to ``path`` in the format its suffix names (atomically)."""
    from ..outputs.write import atomic_write

    path = Path(path)
    atomic_write(path, render(obj, path.suffix, **options))
    return path
