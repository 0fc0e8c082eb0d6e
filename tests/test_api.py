"""The top-level Python API: every name is what it says (export is the function), typed and lazy."""

from __future__ import annotations

import subprocess
import sys

import rebo_fold
from rebo_fold import jobs


def test_every_public_name_resolves_and_all_lists_them():
    assert sorted(rebo_fold.__all__) == sorted([*rebo_fold._EXPORTS, "__version__", "jobs"])
    for name in rebo_fold.__all__:
        assert getattr(rebo_fold, name) is not None
    assert sorted(jobs.__all__) == sorted(jobs._JOBS)
    for name in jobs.__all__:
        assert callable(getattr(jobs, name)), name


def test_export_is_the_function_even_after_the_exporters_are_imported():
    code = ("import rebo_fold.formats.svg, rebo_fold.formats.dxf\n"
            "from rebo_fold import export, jobs\n"
            "import rebo_fold.jobs.flat\n"
            "print(callable(export), type(export).__name__, callable(jobs.pattern), type(jobs.pattern).__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["True", "function", "True", "function"]


def test_importing_the_package_loads_nothing_heavy():
    code = ("import sys, rebo_fold, rebo_fold.cli\n"
            "names = ('trimesh', 'manifold3d', 'scipy', 'matplotlib', 'ezdxf', 'shapely')\n"
            "heavy = [m for m in names if m in sys.modules]\n"
            "print(','.join(heavy) or 'none')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "none"


def test_the_package_ships_its_type_marker():
    from pathlib import Path

    assert (Path(rebo_fold.__file__).parent / "py.typed").is_file()
