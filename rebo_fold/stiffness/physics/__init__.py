"""Physics stiffness: a converged shell model of the folded REBO, checked against OpenSees.

Entry points (units: N/m, N, mm, degrees; lazy: importing this package builds
nothing and never imports openseespy):

* ``layer_stiffness(spec, sheet=None, level="fast", rig=Rig())`` -> ``PhysicsResult``
  (K, discretisation, energy split, rig, flags) of one layer;
* ``PhysicsModel(sheet, level, rig)`` -- the ``StiffnessModel`` for ``predict``,
  ``force_stroke`` and ``design`` (``design`` then searches sides, size, layer
  height, cone angle and sheet: ``designer.design_physics``);
* ``physics_force_stroke(design, model, bifurcation=False)`` -> ``PhysicsCurve``
  (the ``ForceStrokeCurve`` interface, plus model, discretisation, first bifurcation);
* ``compressed_state(design, stroke_mm, model)`` -> deformed fold3d vertices;
* ``path_solve(spec, level, sheet, stroke_mm, contact=True)`` -> ``NonlinearCurve``: the
  corotational path through the stroke (limit point, bifurcation, ply contact);
* ``path_solver(spec, level, sheet, contact)`` and ``cycles(solver, stroke_mm, count)`` -> the legs of a
  cyclic test under displacement control (a sheet whose creases yield: ``Sheet.crease_law``, ``layer.worked``);
* ``Sheet``, ``sheet_preset``, ``load_sheet``, ``resolve_sheet``, ``PRESETS``;
* ``layer.reference_fe.reference_stiffness(system, element)`` -- the OpenSees check.

The folders, each one thing a reader asks about (each imports only those above it in this list):

* ``sheets/`` -- the sheet and its creases: ``Sheet`` (and its crease law), the named sheets, the packaged
  calibrations;
* ``layer/`` -- the folded spring's model and its layers: the mesh, the rig, the small-strain K of a layer
  (``solve``), the n-layer condensation, ply contact (``plies``), the nonlinear path, relaxed and worked
  creases, force-stroke and the compressed shape;
* ``design/`` -- the interval every K carries, the scaling laws and the designer's surrogate;
* ``model.py`` -- ``PhysicsModel``, the ``StiffnessModel`` that puts them together;
* ``lab/`` -- the virtual paper test, a lab's records and their calibration, calibration v1's fit.

The shell solver underneath, with no REBO in it, is ``rebo_fold.fe``.

See docs/physics.md for the formulation, verification, calibration and scaling laws.
"""

from __future__ import annotations

from typing import Any

# name -> the module that defines it (full names: the import graph sees them)
_EXPORTS = {
    "Sheet": "rebo_fold.stiffness.physics.sheets.sheet",
    "sheet_preset": "rebo_fold.stiffness.physics.sheets.presets",
    "load_sheet": "rebo_fold.stiffness.physics.sheets.presets",
    "resolve_sheet": "rebo_fold.stiffness.physics.sheets.presets",
    "PRESETS": "rebo_fold.stiffness.physics.sheets.presets",
    "load_fit": "rebo_fold.stiffness.physics.sheets.calibration",
    "Rig": "rebo_fold.stiffness.physics.layer.assemble",
    "System": "rebo_fold.stiffness.physics.layer.assemble",
    "build_mesh": "rebo_fold.stiffness.physics.layer.mesh",
    "ShellMesh": "rebo_fold.stiffness.physics.layer.mesh",
    "layer_stiffness": "rebo_fold.stiffness.physics.layer.solve",
    "PhysicsResult": "rebo_fold.stiffness.physics.layer.solve",
    "condensed_stiffness": "rebo_fold.stiffness.physics.layer.condense",
    "path_solve": "rebo_fold.stiffness.physics.layer.path",
    "path_solver": "rebo_fold.stiffness.physics.layer.path",
    "PhysicsCurve": "rebo_fold.stiffness.physics.layer.stroke",
    "CompressedState": "rebo_fold.stiffness.physics.layer.stroke",
    "PhysicsModel": "rebo_fold.stiffness.physics.model",
    "physics_force_stroke": "rebo_fold.stiffness.physics.model",
    "compressed_state": "rebo_fold.stiffness.physics.model",
    "design_physics": "rebo_fold.stiffness.physics.model",
    "DesignSpace": "rebo_fold.stiffness.physics.design.designer",
    "SolveError": "rebo_fold.fe.linear",
    "PathSolver": "rebo_fold.fe.path",
    "NonlinearCurve": "rebo_fold.fe.path",
    "cycles": "rebo_fold.fe.cycles",
    "Branch": "rebo_fold.fe.cycles",
    "CreaseLaw": "rebo_fold.fe.creases",
    "ArcCrease": "rebo_fold.fe.creases",
    "YieldingCrease": "rebo_fold.fe.creases",
}


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        from importlib import import_module

        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(name)


__all__ = sorted(_EXPORTS)
