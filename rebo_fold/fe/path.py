"""Path-following through a stroke: the geometrically nonlinear (corotational) shell under a driven plate.

What is solved: a rigid plate moves its nodes by the stroke s along a direction
(displacement control, their rotations held; the held nodes fixed), and at each stroke
the equilibrium of the corotational shell and crease springs
(``corotational``) is found by Newton's method from a tangent predictor.
Steps grow after easy steps and are cut after failed ones; a stroke that
cannot be reached after ``MAX_CUTS`` cuts stops the solve with a
``SolveError`` naming the step and the last converged stroke, or, with
``jumps``, is where the shell snaps as a test machine records it: to the
stable equilibrium it falls into at the next stroke (``PathSolver._jump``),
from which the path goes on.

Reported per converged stroke: the plate force F (N), the tangent dF/ds
(N/m, from the condensed tangent) and the number of negative pivots of the
tangent with the plate held.  The first stroke with a negative pivot is the
first bifurcation (or snap-back) under displacement control; a tangent dF/ds
falling to zero is a limit point of the force.  The secant stiffness over a
range is F(s)/s.

A solver given a rest-state rule (``rest``: creases whose natural angle has
relaxed, say) starts from that self-stressed state: the strokes are measured
from it, and the tangent at rest is the prestressed one.  Creases whose law
remembers (``creases.YieldingCrease``) take in every converged step, and every
solve starts from creases as folded (``cycles`` drives a solver through loading,
unloading and reloading).

Contact is the caller's ``contact.PenaltyContact`` (or None).  Units: mm, N, N/m.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SpecError
from . import elements as el
from .corotational import ElementSet, SpringSet, assemble_elements, exp_map, fd_tangent
from .linear import LinearSystem, SolveError

MAX_ITERATIONS = 14
STALL = 3                    # Newton gives up when its last STALL residuals have not halved the best before them
MAX_CUTS = 6
MAX_STEPS = 400
RTOL = 1e-7                  # residual / the force scale K0 * stroke of the solve
JUMP_ITERATIONS = 400        # of a snap's shifted Newton (``PathSolver._jump``)
JUMP_MOVE = 0.2              # mm (or rad): the largest move of a DOF in one of its iterations


@dataclass(frozen=True)
class StrokePoint:
    stroke: float            # mm
    force: float             # N, pushing back on the plate
    tangent: float           # N/m, dF/ds
    negative_pivots: int     # of the tangent with the plate held
    iterations: int
    contacts: int = 0        # active contact points


@dataclass(frozen=True)
class NonlinearCurve:
    """The force-stroke path of the nonlinear solve and what happened on it."""

    points: tuple[StrokePoint, ...]
    initial_stiffness: float                 # N/m, the tangent at rest (= the linear K of the same mesh)
    first_bifurcation: float | None          # mm: first stroke with a negative pivot (bracketed below it)
    limit_point: tuple[float, float] | None  # (stroke mm, force N) where dF/ds first crosses zero (interpolated)
    target: float                            # mm asked for
    stopped: str = ""                        # why the solve ended early, if it did
    mesh: dict = field(default_factory=dict)
    seconds: float = 0.0
    xyz: np.ndarray | None = field(default=None, repr=False)    # node positions at the last converged stroke
    rest_change: float = 0.0                 # mm: the rest state's plate position minus the mesh's
    designed_stiffness: float | None = None  # N/m: the tangent of the mesh as given, when the rest is another state
    jumps: tuple[float, ...] = ()            # mm: strokes where the shell snapped to another stable branch

    @property
    def strokes(self) -> np.ndarray:
        return np.array([0.0] + [p.stroke for p in self.points])

    @property
    def forces(self) -> np.ndarray:
        return np.array([0.0] + [p.force for p in self.points])

    @property
    def reached(self) -> float:
        return self.points[-1].stroke if self.points else 0.0

    @property
    def monotone(self) -> int:
        """How many points (rest included) the path has before its stroke first goes back (a snap-back)."""
        s = self.strokes
        back = np.flatnonzero(np.diff(s) <= 0)
        return int(back[0]) + 1 if len(back) else len(s)

    @property
    def reached_first(self) -> float:
        """The largest stroke reached before the first snap-back."""
        return float(self.strokes[: self.monotone].max())

    def secant(self, stroke: float) -> float:
        """F(s)/s in N/m, interpolated on the path before its first snap-back."""
        top = self.reached_first
        if not 0 < stroke <= top + 1e-12:
            raise SpecError("stroke", f"= {stroke:g} mm was not reached by the solve ({top:g} mm)",
                            f"stroke <= {top:g}")
        k = self.monotone
        return float(np.interp(stroke, self.strokes[:k], self.forces[:k])) / stroke * 1000.0

    def to_dict(self) -> dict[str, Any]:
        return {"stroke_mm": self.strokes.tolist(), "force_N": self.forces.tolist(),
                "tangent_N_per_m": [self.initial_stiffness] + [p.tangent for p in self.points],
                "negative_pivots": [0] + [p.negative_pivots for p in self.points],
                "contacts": [0] + [p.contacts for p in self.points],
                "initial_stiffness_N_per_m": self.initial_stiffness,
                "first_bifurcation_stroke_mm": self.first_bifurcation,
                "limit_point": None if self.limit_point is None else
                {"stroke_mm": self.limit_point[0], "force_N": self.limit_point[1]},
                "target_stroke_mm": self.target, "reached_stroke_mm": self.reached, "stopped": self.stopped,
                "rest_length_change_mm": self.rest_change, "snaps_at_stroke_mm": list(self.jumps),
                "designed_state_stiffness_N_per_m": self.designed_stiffness,
                "mesh": self.mesh, "seconds": self.seconds}


@dataclass
class Walk:
    """Where ``PathSolver._walk`` ended: its last state (x, R, f, K, lu) at ``stroke`` mm, the points it
    converged on, the strokes where it snapped, and why it stopped short of its goal ("" if it did not)."""

    state: tuple
    stroke: float
    points: list
    jumps: list
    stopped: str = ""


class _Pattern:
    """A CSR matrix of entries at fixed (row, column) positions, with duplicates, summed by one bincount: the
    shell's and the springs' tangent keep their sparsity along the path, so it is sorted once, not per
    Newton iteration."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, n: int):
        unique, self.inverse = np.unique(rows.astype(np.int64) * n + cols, return_inverse=True)
        self.indices = unique % n
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(unique // n, minlength=n))])
        self.n = n

    def matrix(self, values: np.ndarray) -> sp.csr_matrix:
        data = np.bincount(self.inverse, weights=values, minlength=len(self.indices))
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))


class PathSolver:
    """The corotational mesh of ``system`` (its elements and crease springs; its own kinematic map is not
    used), the ``held`` nodes fixed, the ``driven`` nodes on a rigid plate that moves along ``direction``;
    ``solve(stroke)`` follows the path (see module doc).  ``rest(solver)``, if given, solves the
    self-stressed rest state the path starts from (once): an object with the positions ``x`` (N, 3), the
    rotations ``R`` (N, 3, 3) and ``change``, the plate's position at rest minus the mesh's (mm; the curve's
    ``rest_change``); ``facts`` go first in ``mesh_facts``."""

    def __init__(self, system: LinearSystem, held: np.ndarray, driven: np.ndarray, contact: Any = None, *,
                 rest: Any = None, facts: dict | None = None, direction: tuple = (0.0, 0.0, -1.0)):
        self.system = system
        self.n = system.n_nodes
        _R, Km, Kb = system.element_data
        self.elements = ElementSet(system.xyz, system.tri, el.expand(Km, Kb))
        self.springs = SpringSet(system.pa, system.pb, system.frame, system.k_trans * system.length[:, None],
                                 system.k_rot * system.length[:, None], system.lines.law)
        self.contact = contact
        prescribed = np.zeros((self.n, 6), dtype=bool)
        prescribed[held] = prescribed[driven] = True
        self.free = np.flatnonzero(~prescribed.ravel())
        self.stroke_dir = np.zeros(6 * self.n)
        for axis, c in enumerate(direction):                # compression: the plate moves down
            if c:
                self.stroke_dir[6 * driven + axis] = c
        self.facts = dict(facts or {})
        self._rest_rule = rest
        self._pair_dofs = np.concatenate([6 * system.pa[:, None] + np.arange(6),
                                          6 * system.pb[:, None] + np.arange(6)], 1)
        pairs = self._pair_dofs
        self._pattern = _Pattern(np.concatenate([self.elements.rows, np.repeat(pairs, 12, 1).ravel()]),
                                 np.concatenate([self.elements.cols, np.tile(pairs, (1, 12)).ravel()]), 6 * self.n)
        self._rest: Any = None                          # relaxation.RestState, once solved

    def rest_state(self):
        """The self-stressed rest state of the solver's rest rule (solved once), or None when the mesh as
        given is the stress-free rest state."""
        if self._rest_rule is not None and self._rest is None:
            self._rest = self._rest_rule(self)
        return self._rest

    def commit(self, x: np.ndarray, R: np.ndarray) -> None:
        """A converged state: creases whose law remembers take it in; elastic ones have nothing to keep."""
        s = self.springs
        s.commit(x[s.pa], x[s.pb], R[s.pa], R[s.pb])

    # -- forces and tangent ----------------------------------------------------------
    def internal(self, x: np.ndarray, R: np.ndarray, tangent: bool = True):
        """Internal force (6N,) and, with ``tangent``, the tangent (6N x 6N, CSR) at state (x, R)."""
        s = self.springs
        f, shell = assemble_elements(self.elements, x, R, tangent)
        xa, xb, Ra, Rb = x[s.pa], x[s.pb], R[s.pa], R[s.pb]
        np.add.at(f, self._pair_dofs.ravel(), s.forces(xa, xb, Ra, Rb)[1].ravel())
        contact = None
        if self.contact is not None:
            fc, contact = self.contact.forces(x, tangent)
            f += fc
        if not tangent:
            return f, None
        springs = fd_tangent(s.component_forces, np.stack([xa, xb], 1), np.stack([Ra, Rb], 1))
        K = self._pattern.matrix(np.concatenate([shell[0], springs.ravel()]))
        if contact is not None and len(contact[0]):
            K = K + sp.csr_matrix((contact[0], (contact[1], contact[2])), shape=K.shape)
        return f, K

    @staticmethod
    def _update(x: np.ndarray, R: np.ndarray, du: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        d = du.reshape(-1, 6)
        return x + d[:, :3], np.einsum("nij,njk->nik", exp_map(d[:, 3:]), R)

    def _factor(self, K: sp.csr_matrix):
        return self._factor_ff(K[self.free][:, self.free])

    @staticmethod
    def _factor_ff(Kff: sp.spmatrix):
        Kff = Kff.tocsc()
        lu = spla.splu(Kff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        negative = int(np.sum(lu.U.diagonal() < 0))      # Sylvester: symmetric elimination, no pivoting
        return Kff, lu, negative

    def _reaction_tangent(self, K: sp.csr_matrix, lu) -> float:
        """dF/ds (N/mm) of the plate with the free DOFs in equilibrium."""
        t = self.stroke_dir
        Kt = K @ t
        kfd = Kt[self.free]
        dq = -lu.solve(kfd)
        du = t.copy()
        du[self.free] += dq
        return float(t @ (K @ du))

    # -- the path ----------------------------------------------------------------------
    def _at_rest(self, stroke: Any):
        """The stroke checked, and the state at rest: positions, rotations, forces, tangent, its factor and
        the plate's tangent dF/ds (N/mm)."""
        if isinstance(stroke, bool) or not isinstance(stroke, (int, float)) or not stroke > 0:
            raise SpecError("stroke", f"= {stroke!r} must be a positive number of mm", "stroke = 5")
        self.springs.reset()
        rest = self.rest_state()
        if rest is None:
            x = self.system.xyz.copy()
            R = np.repeat(np.eye(3)[None], self.n, axis=0)
        else:
            x, R = rest.x.copy(), rest.R.copy()
            self.commit(x, R)
        f, K = self.internal(x, R)
        _, lu, _ = self._factor(K)
        return x, R, f, K, lu, self._reaction_tangent(K, lu)

    def _designed(self) -> tuple[float, float | None]:
        """(rest length change mm, the stress-free folded state's tangent N/m or None when that is the rest)."""
        rest = self.rest_state()
        if rest is None:
            return 0.0, None
        saved, history = self.springs.rest, self.springs.history
        self.springs.rest = np.zeros_like(saved)
        self.springs.reset()                       # the folded state's creases: stress-free and not yet worked
        _, K = self.internal(self.system.xyz, np.repeat(np.eye(3)[None], self.n, axis=0))
        self.springs.rest, self.springs.history = saved, history
        _, lu, _ = self._factor(K)
        return rest.change, self._reaction_tangent(K, lu) * 1000.0

    def solve(self, stroke: float, steps: int = 20, progress=None, max_seconds: float | None = None,
              strict: bool = True, first_step: float | None = None, jumps: bool = False) -> NonlinearCurve:
        """Follow the path to ``stroke`` mm in about ``steps`` steps (grown and cut as needed).  A stroke that
        cannot be reached (past a snap-back the path turns back in the stroke itself, which displacement
        control cannot follow) raises ``SolveError`` (``strict``) or ends the path there, saying why; with
        ``jumps`` the solve does what a test machine does there instead: the shell snaps, at the next stroke,
        to the stable equilibrium it falls into (``_jump``), and the path goes on from it.
        ``first_step`` (mm) starts with a smaller step, so the record's first secant is the tangent at rest."""
        t0 = time.perf_counter()
        x, R, f, K, lu, k0 = self._at_rest(stroke)
        walk = self._walk((x, R, f, K, lu), 0.0, stroke, stroke / steps, abs(k0) * stroke, first_step=first_step,
                          jumps=jumps, strict=strict, progress=progress,
                          budget=None if max_seconds is None else (t0, max_seconds))
        points = walk.points
        bif = next((p.stroke for p in points if p.negative_pivots > 0), None)
        limit = next((_limit_between(a, b) for a, b in zip(points, points[1:]) if b.tangent <= 0), None)
        change, designed = self._designed()
        return NonlinearCurve(points=tuple(points), initial_stiffness=k0 * 1000.0, first_bifurcation=bif,
                              limit_point=limit, target=float(stroke), stopped=walk.stopped, mesh=self.mesh_facts(),
                              seconds=time.perf_counter() - t0, xyz=walk.state[0], rest_change=change,
                              designed_stiffness=designed, jumps=tuple(walk.jumps))

    def _walk(self, state, s: float, goal: float, ds_max: float, scale: float, *, first_step: float | None = None,
              jumps: bool = False, strict: bool = True, name: str = "path following", progress=None,
              budget: tuple[float, float] | None = None) -> Walk:
        """Displacement control from ``state`` (x, R, f, K, lu) at stroke ``s`` towards ``goal`` mm, either
        way, in steps of up to ``ds_max`` (the first ``first_step``; grown after easy steps, cut after failed
        ones), each converged step committed.  Where no equilibrium is found after ``MAX_CUTS`` cuts the shell
        snaps (``jumps``, see ``solve``) or the walk stops: a ``SolveError`` naming ``name`` and the last
        converged stroke when ``strict`` or before any step, else it ends there, saying why.  ``budget``
        (start, seconds) ends it when the time is spent."""
        x, R, f, K, lu = state
        ds = min(first_step or ds_max, ds_max)
        points: list[StrokePoint] = []
        jumped: list[float] = []
        cuts, stopped = 0, ""
        while abs(goal - s) > 1e-12 and len(points) < MAX_STEPS:
            if budget is not None and time.perf_counter() - budget[0] > budget[1]:
                stopped = f"time budget of {budget[1]:g} s spent at {s:.3f} mm"
                break
            step = math.copysign(min(ds, abs(goal - s)), goal - s)
            ok, new = self._newton(x, R, K, lu, step, scale, patient=cuts >= MAX_CUTS)
            if not ok and cuts >= MAX_CUTS and jumps:
                ok, new = self._jump(x, R, K, lu, step, scale)          # the machine goes on: a snap
                if ok:
                    jumped.append(s + step)
                    cuts, ds = 0, ds_max / 8.0                         # the new branch is a smooth one
            if not ok:
                cuts += 1
                ds = abs(step) / 2.0
                if cuts > MAX_CUTS:
                    error = SolveError(name, f"no equilibrium within {abs(step):.2g} mm past the last converged "
                                       f"stroke after {MAX_CUTS} step cuts", last_stroke=s)
                    if strict or not points:
                        raise error
                    stopped = str(error)
                    break
                continue
            s += step
            x, R, f, K, lu, point = self._accept(new, s)
            points.append(point)
            if progress:
                progress(f"stroke {s:.3f} mm: {point.force:.3f} N, tangent {point.tangent:.1f} N/m, "
                         f"{point.negative_pivots} negative pivot(s)")
            cuts = max(cuts - 1, 0)
            if point.iterations <= 4:
                ds = min(ds * 1.5, ds_max)
        if abs(goal - s) > 1e-12 and not stopped:
            stopped = f"{MAX_STEPS} steps taken, at {s:.3f} mm"
        return Walk((x, R, f, K, lu), s, points, jumped, stopped)

    def solve_arc(self, stroke: float, steps: int = 40, max_steps: int = MAX_STEPS) -> NonlinearCurve:
        """Follow the path to ``stroke`` mm by arc-length continuation (``continuation.arc_length``): through
        limit points and through snap-backs, where the stroke itself turns back.  Arc steps of about
        ``stroke / steps``; the free DOFs are scaled by their rate at rest, so one arc step is about as long
        in them as in the stroke."""
        from .continuation import arc_length

        t0 = time.perf_counter()
        x0, R0, _, K, lu, k0 = self._at_rest(stroke)
        rate = lu.solve((K @ self.stroke_dir)[self.free])        # |dq/ds| at rest
        problem = _ShellPath(self, x0, R0)
        points, why = arc_length(problem, dl=stroke / steps, q_scale=float(np.linalg.norm(rate)), s_max=stroke,
                                 max_steps=max_steps, rtol=RTOL, force_scale=abs(k0) * stroke)
        out = [StrokePoint(stroke=p.s, force=p.out[0], tangent=p.out[1], negative_pivots=p.out[2],
                           iterations=p.iterations, contacts=p.out[3]) for p in points]
        bif, limit = path_events(out)
        change, designed = self._designed()
        return NonlinearCurve(points=tuple(out), initial_stiffness=k0 * 1000.0, first_bifurcation=bif,
                              limit_point=limit, target=float(stroke), stopped=why,
                              mesh={**self.mesh_facts(), "method": "arc-length"},
                              seconds=time.perf_counter() - t0, xyz=problem.last_x, rest_change=change,
                              designed_stiffness=designed)

    def mesh_facts(self) -> dict:
        """The path's mesh, as every curve reports it (the caller's ``facts`` first)."""
        return {**self.facts, "nodes": self.n, "elements": len(self.system.tri), "dofs": len(self.free)}

    def _accept(self, state, s: float):
        """A converged state at stroke ``s``, committed and factored: (x, R, f, K, lu, its StrokePoint)."""
        x, R, f, K, iterations = state
        _, lu, negative = self._factor(K)
        self.commit(x, R)
        point = StrokePoint(stroke=s, force=float(self.stroke_dir @ f), tangent=self._reaction_tangent(K, lu) * 1e3,
                            negative_pivots=negative, iterations=iterations,
                            contacts=self.contact.active if self.contact is not None else 0)
        return x, R, f, K, lu, point

    def _predict(self, x, R, K, lu, step: float):
        """The state ``step`` mm further along the tangent at (x, R): the plate moved, the free DOFs with it."""
        t = self.stroke_dir * step
        du = t.copy()
        du[self.free] += -lu.solve((K @ t)[self.free])
        return self._update(x, R, du)

    def _jump(self, x, R, K, lu, step: float, scale: float):
        """Where displacement control finds no equilibrium near the last one (a snap-back), the stable one the
        shell falls into at the stroke ``step`` further.  Newton on the tangent shifted by mu D (D its
        diagonal) with mu the least that leaves no negative pivot, so every step goes down the energy (a
        Levenberg-Marquardt step, Nocedal & Wright ch. 4), each DOF's move capped at ``JUMP_MOVE``; mu halves
        after each step, so near the new equilibrium the steps are Newton's.  Accepted only where the tangent
        itself has no negative pivot (a stable equilibrium)."""
        x1, R1 = self._predict(x, R, K, lu, step)
        mu, floor = 0.0, 1e-6
        for it in range(1, JUMP_ITERATIONS + 1):
            f, K1 = self.internal(x1, R1)
            r = f[self.free]
            norm = float(np.abs(r).max())
            if not np.isfinite(norm):
                return False, None
            Kff = K1[self.free][:, self.free]
            diag = sp.diags(np.abs(Kff.diagonal()))
            while True:
                try:
                    _, lu1, negative = self._factor_ff(Kff + mu * diag if mu else Kff)
                except RuntimeError:
                    negative = 1
                if negative == 0:
                    break
                mu = max(4.0 * mu, floor)
                if mu > 1e3:
                    return False, None
            floor = max(mu / 16.0, 1e-6)              # the next shift starts near this one
            if norm <= RTOL * scale and mu == 0:
                return True, (x1, R1, f, K1, it)
            dq = -lu1.solve(r)
            dq *= min(1.0, JUMP_MOVE / max(float(np.abs(dq).max()), 1e-300))
            du = np.zeros(6 * self.n)
            du[self.free] = dq
            x1, R1 = self._update(x1, R1, du)
            mu = mu / 2.0 if mu > 1e-6 else 0.0
        return False, None

    def _newton(self, x, R, K, lu, step: float, scale: float, patient: bool = True):
        """Equilibrium at the next stroke (tangent predictor, then Newton); (ok, state).  Unless ``patient``
        it gives up once stalled (``STALL``): a smaller step is cheaper than iterations that do not converge,
        and the last try before a snap is patient, so the shell snaps only where Newton cannot go on."""
        x1, R1 = self._predict(x, R, K, lu, step)
        norms: list[float] = []
        for it in range(1, MAX_ITERATIONS + 1):
            f, K1 = self.internal(x1, R1)
            r = f[self.free]
            if not np.all(np.isfinite(r)):
                return False, None
            norm = float(np.abs(r).max())
            if norm <= RTOL * scale:
                return True, (x1, R1, f, K1, it)
            norms.append(norm)
            if not patient and it >= 2 * STALL and min(norms[-STALL:]) > 0.5 * min(norms[:-STALL]):
                return False, None                     # stalled (contact chattering, past a snap): cut the step
            Kff = K1[self.free][:, self.free].tocsc()
            try:
                lu1 = spla.splu(Kff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                options={"SymmetricMode": True})
            except RuntimeError:
                return False, None
            dq = -lu1.solve(r)
            if not np.all(np.isfinite(dq)) or np.abs(dq).max() > 0.5 * max(step, 1.0) * 10:
                return False, None
            du = np.zeros(6 * self.n)
            du[self.free] = dq
            x1, R1 = self._update(x1, R1, du)
        return False, None


class _ShellPath:
    """The corotational shell as an arc-length problem: state (x, R, s), residual the free DOFs' forces."""

    def __init__(self, solver: PathSolver, x: np.ndarray, R: np.ndarray):
        self.solver, self.x0, self.R0 = solver, x, R
        self.last_x = x
        self._K: sp.csr_matrix | None = None

    def start(self):
        return (self.x0, self.R0, 0.0)

    def evaluate(self, state):
        x, R, _s = state
        ps = self.solver
        f, K = ps.internal(x, R)
        self._f, self._K = f, K
        return f[ps.free], K[ps.free][:, ps.free].tocsc(), (K @ ps.stroke_dir)[ps.free]

    def update(self, state, dq, ds):
        x, R, s = state
        du = self.solver.stroke_dir * ds
        du[self.solver.free] += dq
        x1, R1 = self.solver._update(x, R, du)
        return (x1, R1, s + ds)

    def factor(self, Kff):
        return spla.splu(Kff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})

    def record(self, state, lu):
        """(force N, tangent dF/ds N/m, negative pivots, active contacts) at a converged point."""
        ps = self.solver
        self.last_x = state[0]
        ps.commit(state[0], state[1])
        assert self._K is not None
        negative = int(np.sum(lu.U.diagonal() < 0))
        contacts = ps.contact.active if ps.contact is not None else 0
        return (float(ps.stroke_dir @ self._f), ps._reaction_tangent(self._K, lu) * 1000.0, negative, contacts)


def path_events(points) -> tuple[float | None, tuple[float, float] | None]:
    """(first stroke with a negative pivot, the first limit point) of a path's points, either None."""
    bif = next((p.stroke for p in points if p.negative_pivots > 0), None)
    limit = next((_limit_between(a, b) for a, b in zip(points, points[1:]) if b.tangent <= 0 < a.tangent), None)
    return bif, limit


def _limit_between(a: StrokePoint, b: StrokePoint) -> tuple[float, float]:
    """Where dF/ds crosses zero between two points (the tangent taken linear in between): stroke, force."""
    if a.tangent <= 0:
        return a.stroke, a.force
    s = a.stroke + (b.stroke - a.stroke) * a.tangent / (a.tangent - b.tangent)
    return s, a.force + 0.5 * a.tangent * 1e-3 * (s - a.stroke)


__all__ = ["NonlinearCurve", "PathSolver", "StrokePoint", "path_events"]
