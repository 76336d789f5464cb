"""Radau IIA of order 5 (three-stage collocation), compiled, for stiff ODEs y' = f(t, y).

Why this method: the FRB equations are stiff (film damping against small masses, eigenvalues to
~-3e8 1/s, so h lambda ~ 5e3 at the steps accuracy asks for: explicit methods are out) and their
solutions are lightly damped limit cycles (whirl) followed for ~10^5 periods. Radau IIA 5 is
L-stable and of order 5, so it does not damp the whirl numerically; BDF above order 2 is not
A-stable. benchmarks/RESULTS.md ("Five ways") compares it with scipy's LSODA, BDF and Radau on the
same compiled right-hand side.

The step is limited by the Newton iteration more than by the error estimate: the film force is
strongly nonlinear in the squeeze-wedge velocity (near V ~ 0 a film switches between full film and
cavitated within about one tolerance unit of velocity), so the simplified Newton iteration (one
Jacobian for all stages) contracts slowly once h lambda is large. Two measures: the Jacobian is
taken at the predicted end of the step (JAC_STAGE, from the last step's collocation polynomial)
instead of at its start; and after a Newton failure the step is capped (CAP_AFTER_FAIL times the
failed step, the cap growing by CAP_GROWTH per accepted step). ``newton=NEWTON_FULL`` is the
alternative: a Jacobian at every stage and iteration, the coupled stage system
(:func:`frbfast.integrate.radau_newton.full_newton_update`, reduced by the kinematic rows), whose steps the error estimate sets.
With ``use_jac=USE_JAC_FUSED`` the model's Jacobian call also returns the right-hand side, so an
iteration costs 3 model calls instead of 6, and the right-hand side at the end of an accepted step,
which the next step's error estimate needs, is linearised from the last fused evaluation at c = 1
(f_3 + J_3 dZ_3, dZ_3 below the Newton tolerance) instead of one more model call. Full Newton stops
at a tighter tolerance than the simplified iteration (:func:`frbfast.integrate.radau_newton.newton_tolerance`). What each choice
was measured against, and what was tried and dropped (a chord iteration, quadratic-convergence
acceptance, Rosenbrock methods, other tolerances): benchmarks/RESULTS.md, "History of measurements".

The implementation follows the classical simplified-Newton scheme (Hairer & Wanner, Solving
ODEs II, section IV.8): the stage system is decoupled by the eigen-decomposition of A^-1 into
one real and one complex n x n system, factored once per step size and Jacobian; the Jacobian
is the model's own (``jac``, e.g. analytic from the film tables) or a compiled forward-difference
one of the right-hand side, reused across steps while convergence stays fast (JAC_REUSE_RATE).
Error estimate: the embedded order-3 formula with the (mu_real/h - J)^-1 filter. Step size:
Gustafsson's predictive controller. Dense output: the collocation polynomial, from which results
are written at a constant interval dt whatever the internal steps. All method constants are computed
from the Butcher tableau (:mod:`frbfast.integrate.radau_constants`).

The parts, one job each, as scipy's ``integrate/_ivp/radau.py`` is a small core around its step:
``radau_constants`` (the tableau's constants, the controls), ``radau_settings`` (the settings record, the state
and counters a caller hands in), ``radau_workspace`` (the arrays of one call), ``radau_linalg`` (the Jacobian,
the shifted systems), ``radau_newton`` (the simplified and the full Newton iteration), ``radau_step`` (the first
step, error estimate, step size, prediction, dense output, the monitor) and this module's chunk kernel, which
runs the steps and writes the outputs.
"""

import math

from numba import njit, types
from numba.core.dispatcher import Dispatcher

from .. import compile_lock
from .common import (
    JAC_SIG,
    JAC_TYPE,
    MONITOR_SIG,
    MONITOR_TYPE,
    RHS_SIG,
    RHS_TYPE,
    S_ACCEPTED,
    S_JUMP_STEPS,
    S_JUMPS,
    S_LU,
    S_MARGIN_INDEX,
    S_NEWTON_FAIL,
    S_REJECTED,
    S_STATUS,
    S_STEPS,
    ST_DONE,
    ST_MARGIN,
    ST_MAX_STEPS,
    ST_NONFINITE,
    arr,
    f64,
)
from .radau_constants import (
    CAP_AFTER_FAIL,
    CAP_GROWTH,
    JAC_REUSE_RATE,
    NEWTON_FULL,
    NEWTON_MAXITER,
    NEWTON_MAXITER_FULL,
    NEWTON_SIMPLIFIED,
    SAFETY,
    USE_JAC_FUSED,
    USE_JAC_MODEL,
)
from .radau_linalg import factor_real, factor_systems, refresh_jacobian
from .radau_newton import newton_tolerance, solve_collocation
from .radau_settings import (
    F_MAX_STEPS,
    F_N_KIN,
    F_N_MARGIN,
    F_N_PAIRS,
    F_N_SLOW,
    F_NEWTON,
    F_USE_JAC,
    O_DT_OUT,
    O_H_JUMP,
    O_H_MAX,
    O_H_MIN,
    O_NEWTON_TOL,
    O_RTOL,
    new_state,
    new_stats,
    no_step_record,
    settings,
)
from .radau_step import (
    SHORTER,
    accept_step,
    error_norm,
    first_step,
    monitor_check,
    next_derivative,
    next_factor,
    plan_step,
    predict_stages,
    rejection_factor,
    start_check,
    trial_reversed,
)
from .radau_workspace import workspace

__all__ = [
    "NEWTON_FULL",
    "NEWTON_SIMPLIFIED",
    "USE_JAC_FUSED",
    "USE_JAC_MODEL",
    "compile_chunk_aside",
    "compile_model_functions",
    "compiled_chunk",
    "new_state",
    "new_stats",
    "newton_tolerance",
    "no_step_record",
    "radau_chunk",
    "radau_chunk_kernel",
    "settings",
]

CHUNK_SIG = types.int64(
    RHS_TYPE,
    JAC_TYPE,
    MONITOR_TYPE,
    types.int64[::1],
    arr,
    arr,
    arr,
    f64,
    arr,
    arr,
    arr,
    arr,
    types.int64,
    types.float64[:, ::1],
    arr,
    types.float64[:, ::1],
    arr,
    types.int64[::1],
    types.int64[::1],
)


def radau_chunk(fun, jac, monitor, *args):
    """:func:`radau_chunk_kernel` (arguments and result as there), compiled to its one signature first,
    and fun, jac and monitor to the model contract's (:func:`compile_model_functions`)."""
    compile_model_functions(fun, jac, monitor)
    return compiled_chunk()(fun, jac, monitor, *args)


def compiled_chunk():
    """:func:`radau_chunk_kernel` compiled to CHUNK_SIG (or loaded from numba's cache), and no other
    signature: one compiled integrator serves every model. Compiled when a run first needs it, not when
    this module is imported."""
    if not radau_chunk_kernel.signatures:
        with compile_lock.compiling_alone(radau_chunk_kernel, "integrator"):  # one process compiles, the rest load
            radau_chunk_kernel.compile(CHUNK_SIG)
        radau_chunk_kernel.disable_compile()
    return radau_chunk_kernel


def compile_chunk_aside():
    """Start compiling :func:`radau_chunk_kernel` into numba's cache in a child process, or None if one
    cannot be started or compiling aside is turned off (:mod:`frbfast.compile_aside`). numba compiles
    on one core: a first run starts this when it first compiles, compiles its model meanwhile, waits for
    the child and then loads the integrator from the cache."""
    from .. import compile_aside

    return compile_aside.child("from frbfast.integrate import radau; radau.compiled_chunk()")


def compile_model_functions(fun, jac, monitor):
    """Compile a model's right-hand side, Jacobian and monitor to the integrator's signatures (or load
    them from numba's cache); a function compiled already costs nothing here.

    Each compiles to its signature's argument types alone (:func:`model_signature`), as a call from Python with
    those arrays compiles it: numba keys its cache on what ``compile`` is given, so a function compiled to the
    whole signature (with its return type) would be compiled again, under a second key, by the first call
    from Python in another process, and the other way round."""
    for f, sig in ((fun, RHS_SIG), (jac, JAC_SIG), (monitor, MONITOR_SIG)):
        args = model_signature(sig)
        if isinstance(f, Dispatcher) and args not in f.overloads:
            f.compile(args)


def model_signature(sig):
    """What :func:`compile_model_functions` hands ``compile`` for a model function of the integrator's
    signature ``sig`` (RHS_SIG, JAC_SIG or MONITOR_SIG): its argument types (numba infers the return type,
    none for all three), the key of numba's cache entry (:func:`frbfast.numba_cache.in_cache`)."""
    return tuple(sig.args)


@njit(cache=True, fastmath=False, nogil=True)
def radau_chunk_kernel(
    fun, jac, monitor, flags, opts, state, y, t_stop, p, tab, work, atol, k_out, out_y, out_t, step_y, step_t, n_step_out, stats
):
    """Advance y from t = state[0] towards t_stop, writing y at t = k dt_out (k >= k_out).

    Parameters
    ----------
    fun, jac, monitor : compiled model functions (see :mod:`frbfast.integrate.common`)
    flags : int64[N_FLAGS], opts : float64[N_OPTS]   the settings, made by
                         :func:`frbfast.integrate.radau_settings.settings` (their meanings there)
    state : float64[4]   (t, h, h_old, err_old) in and out; h = 0 picks a first step; a call that stops for a
                         full buffer hands on the controller's h, not clipped to t_stop (so the state at
                         a chunk's end does not depend on t_stop: a run extends to a later t_stop)
    y : float64[n]       state vector, updated in place
    t_stop : float       end of the integration
    p, tab, work : model arrays passed through to fun and monitor
    atol : float64[n]    absolute tolerance per state
    k_out : int          output times k dt_out from index k_out on
    out_y : float64[m, n], out_t : float64[m]   output buffer (this chunk)
    step_y : float64[m_s, n], step_t : float64[m_s]   the accepted step points (t, y at the end of
                    every accepted step: the trajectory the integrator accepted, whose error the
                    controller bounds, unlike the dense output between steps; m_s = 0: not recorded)
    n_step_out : int64[1]         out: the number of step points written into step_y, step_t
    stats : int64[N_STATS]        counters, accumulated; stats[S_STATUS] gets the status

    Returns
    -------
    int : number of outputs written to the buffer. Stops after the step that reaches t_stop, before a step whose
    outputs or step point would not fit the buffers (ST_BUFFER_FULL), on a violated monitor margin (ST_MARGIN, its
    index in stats[S_MARGIN_INDEX]), on step-size underflow or on a non-finite right-hand side.
    """
    use_jac, newton, n_kin = flags[F_USE_JAC], flags[F_NEWTON], flags[F_N_KIN]
    n_margin, n_pairs, max_steps, n_slow = flags[F_N_MARGIN], flags[F_N_PAIRS], flags[F_MAX_STEPS], flags[F_N_SLOW]
    rtol, dt_out, h_min, h_max = opts[O_RTOL], opts[O_DT_OUT], opts[O_H_MIN], opts[O_H_MAX]
    h_jump, newton_tol = opts[O_H_JUMP], opts[O_NEWTON_TOL]
    n = y.size
    t, h, h_old, err_old = state[0], state[1], state[2], state[3]
    m_out, m_step = out_y.shape[0], step_y.shape[0]
    n_written, n_steps_written = 0, 0
    n_step_out[0] = 0
    full = newton == NEWTON_FULL
    m_el = n_kin if not full else 0  # kinematic rows eliminated (full Newton: in its own coupled system)
    fused = full and use_jac == USE_JAC_FUSED  # stage derivatives and Jacobians from one call
    f0, scale, y_new, err, Z, W, F, Q, Q_prev, mon, mon_old, factors, full_work, scratch = workspace(
        n, m_el, n_kin, n_slow, full, n_margin + 2 * n_pairs
    )
    LUr, piv_r, LUc, piv_c, J, _ = factors
    Js, z_ev = full_work[0], full_work[6]
    ystage, fstage, ytmp, ftmp = scratch[0], scratch[1], scratch[2], scratch[3]
    maxiter = NEWTON_MAXITER_FULL if full else NEWTON_MAXITER
    newton_tol = newton_tolerance(rtol, newton) if newton_tol <= 0.0 else newton_tol
    status = start_check(fun, monitor, t, y, p, tab, work, f0, scale, atol, rtol, mon, mon_old, n_margin, n_pairs, stats)
    if status != ST_DONE:
        stats[S_STATUS] = status
        return 0
    h = first_step(y, f0, scale, t_stop - t, h_max) if h <= 0.0 else h
    jac_due, jac_fresh, h_lu, h_cap = True, False, -1.0, h_max
    have_prev, rejected, first, steps = False, False, True, 0
    while t < t_stop:
        if steps >= max_steps:
            status = ST_MAX_STEPS
            break
        h, n_pending, status = plan_step(t, h, t_stop, h_max, h_min, k_out, dt_out, n_written, m_out, n_steps_written, m_step)
        if status == SHORTER:
            status = ST_DONE
            continue
        if status != ST_DONE:
            break
        predict_stages(Z, Q_prev, h / h_old if have_prev else 0.0, have_prev)
        if jac_due and not full:
            refresh_jacobian(
                fun, jac, use_jac, have_prev, t, h, y, Z, f0, p, tab, work, scale, J, ystage, fstage, ytmp, ftmp, stats
            )
            jac_fresh, jac_due, h_lu = True, False, -1.0
        if h != h_lu and not full:
            if not factor_systems(J, h, LUr, piv_r, LUc, piv_c, m_el):
                h *= 0.5
                continue
            h_lu = h
            stats[S_LU] += 1
        converged, n_iter, rate, finite = solve_collocation(
            fun, jac, use_jac, fused, full, n_kin, maxiter, newton_tol, t, h, y, Z, W, F, p, tab, work, scale,
            factors, full_work, scratch, stats)  # fmt: skip
        steps += 1
        stats[S_STEPS] += 1
        # a jump of the right-hand side inside a step already as short as h_jump: step over it
        over_jump = False
        if n_pairs > 0 and h <= h_jump and finite:
            over_jump = trial_reversed(monitor, t + h, y, Z[2], p, tab, work, ytmp, mon, mon_old, n_margin, n_pairs)
        if not converged and not over_jump:
            stats[S_NEWTON_FAIL] += 1
            if jac_fresh or full:  # a fresh Jacobian did not help: a shorter, capped step
                h_cap = CAP_AFTER_FAIL * h
                h *= 0.5
            jac_due = True  # (again) at the predicted end of the step
            rejected = True
            continue
        # error estimate
        if full:
            # the filter (mu_real/h - J)^-1 with the Jacobian at the last stage (c = 1)
            if not factor_real(Js[2], h, LUr, piv_r, 0):
                h *= 0.5
                rejected = True
                continue
            stats[S_LU] += 1
        err_norm = error_norm(
            fun, t, h, y, Z, f0, y_new, scale, err, ytmp, ftmp, LUr, piv_r, J, m_el, atol, rtol, rejected, p, tab, work, stats
        )
        fac = min(SAFETY, SAFETY * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter))
        if over_jump:
            stats[S_JUMP_STEPS] += 1
            err_norm = min(err_norm, 1.0) if math.isfinite(err_norm) else 1.0
        if not math.isfinite(err_norm) or err_norm > 1.0:
            stats[S_REJECTED] += 1
            h *= rejection_factor(fac, err_norm)
            rejected = True
            continue
        # accepted
        stats[S_ACCEPTED] += 1
        t = accept_step(Z, Q, y, y_new, t, h, n_pending, out_y, out_t, n_written, k_out, dt_out, step_y, step_t, n_steps_written)
        n_written += n_pending
        k_out += n_pending
        n_steps_written += 1 if m_step > 0 else 0
        bad, jumps = monitor_check(monitor, t, y, p, tab, work, mon, mon_old, n_margin, n_pairs, not first)
        if bad >= 0:
            stats[S_MARGIN_INDEX] = bad
            status = ST_MARGIN
            break
        factor = next_factor(fac, err_norm, err_old, h, h_old, (not first) and (not rejected), jumps, over_jump, jac_fresh)
        stats[S_JUMPS] += jumps
        err_old = 0.0 if jumps > 0 else err_norm  # a jump of the right-hand side: the controller restarts
        for k in range(3):
            for i in range(n):
                Q_prev[k, i] = Q[k, i]
        have_prev, h_old, first, rejected = True, h, False, False
        h_next = min(h * factor, h_cap)
        h_cap = min(h_max, h_cap * CAP_GROWTH)
        if not next_derivative(fun, fused and jumps == 0, t, y, p, tab, work, F, Js, Z, z_ev, f0, scale, atol, rtol, stats):
            status = ST_NONFINITE
            break
        jac_fresh = False
        if rate > JAC_REUSE_RATE or jumps > 0:
            jac_due = True
        h = h_next
    state[0], state[1], state[2], state[3] = t, h, h_old, err_old
    stats[S_STATUS] = status
    n_step_out[0] = n_steps_written
    return n_written
