"""One function per command: validated values in, a ``JobResult`` (files, report, warnings) out.

Jobs write nothing; ``rebo_fold.outputs.write_result`` puts a result on disk.
The CLI only parses, calls a job, prints and writes; the Python API and the
server call the same jobs, so all three give the same bytes and the same words.

======================  ==========================================================
job                     what it makes
======================  ==========================================================
``info``, ``presets``   every derived quantity of a design; the built-in designs
``pattern``             crease patterns: SVG, DXF, FOLD, PNG per part
``fold``, ``preview``   folded meshes, printable solids, FOLD with the folded frame, PNG
``stiffness``           stiffness, force-stroke curve, stress-strain (+ plot)
``design``              springs for a target stiffness (+ plot, + patterns of the pick)
``build``               every part nested on the cutter's sheets
``robot``               the juggler's springs, plates, pulleys, BOM, assembly preview
``workspace``           the juggler's workspace (+ plot, mesh, boundary CSV)
``trajectory``          circle or waypoint motor commands (+ plot, CSV)
``juggle``              bounce-by-bounce juggling, fixed point, basin (+ plots, CSV)
``sweep``               a study over spec and sheet parameters on Dask: Parquet table (+ CSV, plots)
``calibrate``           a sheet file fitted to a lab's own force-stroke tests
``calibration_plan``    the cut files, specimen specs and test plan of a calibration kit
``motion``              the spring compressing for a 3D view: shapes, energy density, force (+ GLB)
======================  ==========================================================
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from .fabricate import build
    from .flat import info, pattern, presets
    from .folded import fold, preview
    from .hardware import robot
    from .juggler import juggle, trajectory, workspace
    from .lab import calibrate, calibration_plan
    from .moving import motion
    from .spring import design, stiffness
    from .study import sweep

# job -> its module (full names: the import graph sees them; a module is never named after a job)
_JOBS = {
    "info": "rebo_fold.jobs.flat",
    "presets": "rebo_fold.jobs.flat",
    "pattern": "rebo_fold.jobs.flat",
    "fold": "rebo_fold.jobs.folded",
    "preview": "rebo_fold.jobs.folded",
    "stiffness": "rebo_fold.jobs.spring",
    "design": "rebo_fold.jobs.spring",
    "build": "rebo_fold.jobs.fabricate",
    "robot": "rebo_fold.jobs.hardware",
    "workspace": "rebo_fold.jobs.juggler",
    "trajectory": "rebo_fold.jobs.juggler",
    "juggle": "rebo_fold.jobs.juggler",
    "sweep": "rebo_fold.jobs.study",
    "calibrate": "rebo_fold.jobs.lab",
    "calibration_plan": "rebo_fold.jobs.lab",
    "motion": "rebo_fold.jobs.moving",
}

__all__ = ["build", "calibrate", "calibration_plan", "design", "fold", "info", "juggle", "motion", "pattern",
           "presets", "preview", "robot", "stiffness", "sweep", "trajectory", "workspace"]


def __getattr__(name: str) -> Any:
    module = _JOBS.get(name)
    if module is None:
        raise AttributeError(f"module 'rebo_fold.jobs' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
