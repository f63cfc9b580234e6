"""The down-slope solve: primal–dual or exact Newton on each grid, and grid sequencing.

Problem (:class:`camber.section.problem.SectionProblem`, docs/numerics/section.md):
∇·q + ρ g sin θ = 0 in the cross-section, q = (σxy, σxz) = η(|∇u|, p) ∇u from any camber
rheology, p from the bed-normal balance (:mod:`camber.section.pressure`), u = 0 on the rigid
boundary, stress-free flat surface, optional Coulomb side walls.

Algorithm
---------
1. Nested iteration (grid sequencing): the grid is halved while both cell counts stay even and
   >= 4 (choose counts with factors of 2: an odd count ends the sequence); the coarsest
   problem starts from the linear solution with a reference viscosity
   η_ref = τ(γ̇_ref, p_ref)/γ̇_ref (γ̇_ref = sqrt(g/D), p_ref = ρ g cos θ D/2), every finer one
   from the bilinear interpolation of the coarser solution.
2. On each grid, Newton: K δu = −R with the exact Jacobian K of R(u, p(u)), p re-evaluated from
   u by the bed-normal balance at every iterate and its sensitivity ∂p/∂∇u in K
   (:func:`camber.section.pressure.pressure_sensitivity`; it vanishes when N2 ≡ 0, and makes
   K non-symmetric otherwise), backtracking line search on |R|, stop at |R|/|F| <= tolerance
   (F the load vector). By default (``newton="primal_dual"``) K is the primal–dual tangent
   (:mod:`camber.section.primal_dual`): Newton on u and the flux direction w together, which
   removes the stall of the primal Newton at the wall–surface corner. The line searches are
   in :mod:`camber.section.line_search`.
3. Linear solver (:mod:`camber.section.linear_algebra`): ``"lu"``: scipy.sparse.linalg.splu
   with permc_spec="MMD_AT_PLUS_A" (symmetric mode and diagonal pivots: the exact K is
   symmetric positive definite for an increasing τ, the primal–dual K^pd is not symmetric but
   has a positive definite symmetric part for |w| < 1); ``"amg"``: conjugate gradients on K
   (exact Newton) or on the symmetric part of K^pd (primal–dual Newton: a modified Newton step
   there), preconditioned by pyamg smoothed
   aggregation, with an inexact-Newton forcing term; ``"auto"`` picks AMG above
   ``amg_threshold`` unknowns.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field, replace

import numpy as np

from camber.errors import ConvergenceError
from camber.section.discretisation import ElementOperators
from camber.section.geometry import SectionGrid, refine_nodal_values
from camber.section.line_search import backtrack, energy_search, evaluate_trial
from camber.section.linear_algebra import LinearSolver
from camber.section.pressure import lithostatic_pressure, wall_lithostatic_pressure
from camber.section.primal_dual import consistent_direction, direction_update
from camber.section.problem import LINEAR_SOLVERS, NEWTON_METHODS, SectionProblem, SolverOptions

__all__ = ["SectionProblem", "SolverOptions", "NewtonStep", "GridState", "ReferenceViscosity",
           "solve_section", "solve_on_grid", "grid_hierarchy", "LINEAR_SOLVERS",
           "NEWTON_METHODS"]


@dataclass(frozen=True)
class NewtonStep:
    """One Newton iterate: relative residual |R|/|F| after the step, the accepted step length,
    the linear iterations (1 per LU solve), the wall time (s) of the step and its kind
    ("newton"; "chord" when the last LU of the Newton matrix was reused and cut |R| by
    ``chord_reduction``; "energy" when the step length came from the energy line search;
    "picard" when the Newton step failed its line search and the Kačanov step was taken)."""

    nz: int
    ny: int
    iteration: int
    residual: float
    step_length: float
    linear_iterations: int
    seconds: float
    kind: str = "newton"


@dataclass(eq=False)
class GridState:
    """The converged state on one grid."""

    grid: SectionGrid
    operators: ElementOperators
    u_free: np.ndarray
    pressure: np.ndarray
    residual: float
    steps: list = field(default_factory=list)


class ReferenceViscosity:
    """A constant-viscosity law η (Pa s): τ = η γ̇, no normal stress differences; the first
    guess of the coarsest grid solves the linear problem with it."""

    def __init__(self, viscosity: float):
        self.viscosity = viscosity

    def viscometric(self, shear_rate, pressure=0.0):
        from camber.rheology import Viscometric

        g = np.asarray(shear_rate, dtype=float)
        return Viscometric(self.viscosity * g, 0 * g, 0 * g)

    def viscometric_derivative(self, shear_rate, pressure=0.0):
        from camber.rheology import Viscometric

        g = np.asarray(shear_rate, dtype=float)
        return Viscometric(self.viscosity + 0 * g, 0 * g, 0 * g)


class _Log:
    def __init__(self, verbose: bool):
        self.verbose = verbose
        self.console = None
        if verbose:
            from rich.console import Console

            self.console = Console(file=sys.stderr, highlight=False)

    def __call__(self, text: str):
        if self.console is not None:
            self.console.print(text)


def _reference_start(problem, ops, lith, f, common, linear):
    """The coarsest grid's first guess: the linear solution with η_ref (module docstring)."""
    depth = ops.grid.shape.max_depth
    rate_ref = np.sqrt(problem.gravity / depth)
    p_ref = np.full(1, problem.normal_weight * depth / 2)
    tau = float(np.asarray(problem.law.viscometric(np.full(1, rate_ref), p_ref)
                           .shear_stress).ravel()[0])
    reference = ReferenceViscosity(max(tau / rate_ref, 1e-300))
    r0, k0 = ops.assemble(reference, np.zeros(ops.grid.unknown_count), lith, f, **common)
    return linear(k0, -r0, 1.0)[0]


def solve_on_grid(problem: SectionProblem, grid: SectionGrid, u_start: np.ndarray | None,
                  options: SolverOptions, log: _Log | None = None,
                  level: str = "") -> GridState:
    """Newton on one grid from ``u_start`` (free-node values; None: reference linear guess).

    Each iteration first tries a *chord* step with the last LU when the previous step was a
    full Newton step in the fast phase (it must cut |R| by ``chord_reduction``, else it is
    discarded and a Newton step with a fresh Newton matrix is taken); the matrix is only
    assembled at accepted iterates, when a factorisation is needed.
    """
    log = log or _Log(False)
    ops = ElementOperators.build(grid)
    kind = options.linear_solver
    if kind == "auto":
        kind = "amg" if grid.unknown_count > options.amg_threshold else "lu"
    if kind == "amg" and grid.unknown_count <= options.direct_below:
        kind = "lu"  # a small grid of the sequence: a direct solve is cheaper than AMG setup
    linear = LinearSolver(kind, options.tolerance)
    lith = lithostatic_pressure(problem, ops)
    wall_p = wall_lithostatic_pressure(problem, ops)
    f = problem.forcing
    fnorm = ops.load_norm(f)
    common = dict(wall_pressure=wall_p, wall_friction=problem.wall_friction,
                  slip_regularisation=problem.slip_regularisation)
    if u_start is None:
        u = _reference_start(problem, ops, lith, f, common, linear)
    else:
        u = np.array(u_start, dtype=float)
    first = evaluate_trial(problem, ops, u, lith, f, common)
    if first is None:
        origin = "the reference linear guess" if u_start is None else \
            "the coarser grid's solution, interpolated"
        raise ConvergenceError(
            "section Newton", 0, np.inf, options.tolerance,
            f"grid {grid.nz}x{grid.ny}: the law refuses the starting state ({origin}), e.g. a "
            "negative pressure or a non-finite inertial number; a smaller coarse_tolerance "
            "or a larger regularisation delta may help")
    u, p, grad, r, rnorm = first
    rel = rnorm / fnorm
    steps: list = []
    history = [rel]
    chord_ready = False
    energy_mode = False
    lam_last = 1.0
    delta = problem.shear_rate_regularisation
    # the dual variable of the primal–dual Newton method, consistent at the start of a grid
    w = consistent_direction(*grad, delta) if options.newton == "primal_dual" else None
    log(f"{level}{grid.nz}×{grid.ny} cells, {grid.unknown_count} unknowns ({kind}, "
        f"{options.newton.replace('_', '–')} Newton): start |R|/|F| = {rel:.2e}")
    for it in range(1, options.max_iterations + 1):
        if rel <= options.tolerance:
            break
        t0 = time.perf_counter()
        found, kind_step, lin_its = None, "chord", 0
        if chord_ready and options.chord_reduction > 0:
            du = linear.lu.solve(-r)
            trial = evaluate_trial(problem, ops, u + du, lith, f, common)
            lin_its = 1
            if trial is not None and trial[4] <= options.chord_reduction * rnorm:
                found = (1.0, *trial)
        if found is None:
            kind_step = "newton"
            _, k = ops.assemble(problem.law, u, p, f, gradient=grad, direction=w,
                                pressure_tangent=True, **common)
            if w is not None and kind == "amg":
                k = 0.5 * (k + k.T)  # CG needs a symmetric matrix: the symmetric part of K^pd
            du, more = linear(k, -r, rel)
            lin_its += more
            if energy_mode:
                found = energy_search(problem, ops, u, du, r, lith, f, common)
                kind_step = "energy"
            else:
                # primal Newton: the damped steps on a new grid double λ (1/8, 1/4, 1/2, 1), so
                # trials above 2 λ_previous would only be rejected; primal–dual Newton takes the
                # full step right after a damped one, so its search starts at 1
                start = 1.0 if w is not None or lam_last < 1 / 16 else min(1.0, 2 * lam_last)
                found = backtrack(problem, ops, u, du, rnorm, lith, f, common,
                                   min_step=2.0**-10, start=start)
                if ((found is None or found[0] < options.stall_step) and options.stall_step > 0
                        and kind == "lu"):
                    # the residual line search stalls (the wall–surface corner on fine grids):
                    # minimise the energy along δu instead, on this and the following steps.
                    # LU path only: along AMG-CG's inexact directions (forcing 0.1) the energy
                    # minimum raised |R| 200× at 640 × 320 and CG then failed

                    energy_mode = True
                    found = energy_search(problem, ops, u, du, r, lith, f, common) or found
                    kind_step = "energy"
        if found is None:
            # Kačanov (Picard) fallback: K without the κ term is SPD for any iterate
            _, kp = ops.assemble(problem.law, u, p, f, picard=True, **common)
            du, more = linear(kp, -r, rel)
            lin_its += more
            kind_step = "picard"
            found = backtrack(problem, ops, u, du, rnorm, lith, f, common, min_step=2.0**-12)
        if found is None:
            history.append(rel)
            break
        if w is not None and kind_step != "picard":
            # the dual Newton update from the full direction δu, projected
            w = direction_update(w, *grad, *ops.gradient(ops.full_field(du)), delta)
        lam, u, p, grad, r, n_new = found
        if w is not None and kind_step == "picard":  # no dual direction: restart w there
            w = consistent_direction(*grad, delta)
        lam_last = lam
        # a chord step next only after a full step that converged fast enough to reach the
        # tolerance in at most chord_steps more at that rate, and never after Kačanov
        rate = n_new / rnorm if rnorm > 0 else 0.0
        chord_ready = (kind == "lu" and kind_step != "picard" and lam == 1.0
                       and rate <= options.chord_reduction
                       and (rate == 0.0 or np.log(options.tolerance * fnorm / max(n_new, 1e-300))
                            >= options.chord_steps * np.log(rate)))
        rnorm = n_new
        rel = rnorm / fnorm
        history.append(rel)
        seconds = time.perf_counter() - t0
        steps.append(NewtonStep(grid.nz, grid.ny, it, rel, lam, lin_its, seconds, kind_step))
        log(f"{level}  {kind_step} {it:2d}: |R|/|F| = {rel:.3e}  step = {lam:.3g}  "
            f"linear its = {lin_its}  ({seconds:.2f} s)")
        if not np.isfinite(rel):
            break
    if not rel <= options.tolerance:
        worst = int(np.argmax(np.abs(r))) if np.all(np.isfinite(r)) else 0
        node = ops.free_nodes[worst]
        zi, yi = grid.z.ravel()[node], grid.y.ravel()[node]
        tail = ", ".join(f"{h:.1e}" for h in history[-6:])
        raise ConvergenceError(
            "section Newton", len(history) - 1, float(rel), options.tolerance,
            f"grid {grid.nz}x{grid.ny}; last residuals {tail}; largest residual at z = {zi:.4g} m,"
            f" y = {yi:.4g} m; regularisation delta = {problem.shear_rate_regularisation:g} 1/s "
            "(a larger delta or a finer coarse grid may help)")
    return GridState(grid, ops, u, p, float(rel), steps)


def _prolong(coarse: GridState, fine: SectionGrid) -> np.ndarray:
    """The coarse solution bilinearly interpolated (in s, ζ) to the nested finer grid's free
    nodes."""
    cg = coarse.grid
    u = coarse.operators.full_field(coarse.u_free).reshape(cg.ny + 1, cg.nz + 1)
    if (2 * cg.ny, 2 * cg.nz) != (fine.ny, fine.nz):
        raise ValueError(f"grid {fine.nz}x{fine.ny} is not the nested refinement of "
                         f"{cg.nz}x{cg.ny}")
    return refine_nodal_values(u).ravel()[~fine.dirichlet.ravel()]


def grid_hierarchy(grid: SectionGrid, sequencing: bool = True) -> list[SectionGrid]:
    """[coarsest, ..., grid]: halvings of ``grid`` while both counts stay even and >= 4."""
    levels = [grid]
    while sequencing:
        coarser = levels[-1].coarsened()
        if coarser is None:
            break
        levels.append(coarser)
    return levels[::-1]


def solve_section(problem: SectionProblem, nz: int, ny: int,
                  options: SolverOptions | None = None, grading=None):
    """Solve the down-slope flow on an ``nz`` × ``ny`` grid; returns a
    :class:`camber.section.solution.SectionSolution` with the Newton report.
    ``grading``: a :class:`camber.section.geometry.Grading` of the grid (None: uniform).

    A granular layer at rest (tan θ <= μ_s) is returned as the exact state u = 0 without a
    solve, and a slope with no steady flow is refused
    (:func:`camber.section.physical_regime.flow_regime`).

    Raises
    ------
    ConvergenceError
        If Newton does not reach ``options.tolerance`` on some grid (the message gives the grid,
        the last residuals and where the residual is largest).
    InputError
        If no steady flow exists at this slope.
    """
    from camber.section.physical_regime import flow_regime, rest_solution
    from camber.section.solution import SectionSolution

    options = options or SolverOptions()
    regime = flow_regime(problem)  # decided before any solve (camber.section.physical_regime)
    if regime.kind == "no steady flow":
        raise regime.refusal("slope", problem.slope)
    if regime.at_rest:
        return rest_solution(problem, nz, ny, options)
    grid = SectionGrid.build(problem.shape, nz, ny, grading)
    levels = grid_hierarchy(grid, options.sequencing)
    log = _Log(options.verbose)
    t0 = time.perf_counter()
    steps: list = []
    state = None
    progress = None
    estimated = []  # the states of the last three grids, when they are solved to tolerance
    estimate_steps: list = []
    if options.verbose:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        progress = Progress(TextColumn("section solve"), BarColumn(),
                            TextColumn("grid {task.completed}/{task.total}"),
                            TimeElapsedColumn(), console=log.console, transient=True)
        task = progress.add_task("levels", total=len(levels))
        progress.start()
    try:
        for n, level in enumerate(levels):
            start = None if state is None else _prolong(state, level)
            level_options = options
            for_estimate = options.error_estimate and n >= len(levels) - 3
            if n < len(levels) - 1:
                coarse = options.coarse_tolerance
                if coarse is None:
                    coarse = 1e-1 if options.newton == "primal_dual" else 1e-5
                level_options = replace(options, tolerance=max(options.tolerance, coarse),
                                        direct_below=max(options.direct_below,
                                                         options.coarse_direct_below))
            state = solve_on_grid(problem, level, start, level_options, log,
                                  level=f"[{n + 1}/{len(levels)}] ")
            steps.extend(state.steps)
            if for_estimate and n < len(levels) - 1:
                # the error estimate needs this grid's converged solution; the next grid still
                # starts from the loosely solved one (from the converged one the 320 × 128
                # benchmark grid took 21 Newton steps instead of 14)
                full = solve_on_grid(problem, level, state.u_free,
                                     replace(level_options, tolerance=options.tolerance), log,
                                     level=f"[{n + 1}/{len(levels)}, for the error estimate] ")
                estimate_steps.extend(full.steps)  # reported apart from the solve's own steps
                estimated.append(full)
            elif for_estimate:
                estimated.append(state)
            if progress is not None:
                progress.advance(task)
    finally:
        if progress is not None:
            progress.stop()
    seconds = time.perf_counter() - t0
    log(f"section solve: {len(steps)} Newton steps on {len(levels)} grids, final |R|/|F| = "
        f"{state.residual:.2e} (tolerance {options.tolerance:g}), {seconds:.2f} s")
    solution = SectionSolution(problem, state.grid, state.operators, state.u_free,
                               state.pressure, tuple(steps), state.residual, options, seconds)
    if options.error_estimate:
        from camber.section.error_estimate import sequence_estimates

        coarser = [SectionSolution(problem, e.grid, e.operators, e.u_free, e.pressure, (),
                                   e.residual, options, 0.0) for e in estimated[:-1]]
        solution = replace(solution, discretisation_error=sequence_estimates(
            [*coarser, solution]), estimate_newton_steps=tuple(estimate_steps))
        for name, e in (solution.discretisation_error or {}).items():
            log(f"estimated discretisation error of the {name.replace('_', ' ')}: "
                f"{e.error:.2e} ({e.relative_error:.1e} relative; {e.status}, observed order "
                f"{e.observed_order:.2f})")
    return solution
