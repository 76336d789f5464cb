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
``radau_constants`` (the tableau's constants, the controls), ``radau_linalg`` (the Jacobian, the shifted
systems), ``radau_newton`` (the simplified and the full Newton iteration), ``radau_step`` (error
estimate, step size, prediction, dense output, the monitor) and this module's chunk kernel, which runs
the steps and writes the outputs.
"""

import math

import numpy as np
from numba import njit, types
from numba.core.dispatcher import Dispatcher

from .common import (JAC_SIG, JAC_TYPE, MONITOR_SIG, MONITOR_TYPE, N_STATS, RHS_SIG, RHS_TYPE, S_ACCEPTED, S_FEV,
                     S_JEV, S_JUMP_STEPS, S_JUMPS, S_LU, S_MARGIN_INDEX, S_NEWTON_FAIL, S_REJECTED, S_STATUS, S_STEPS,
                     ST_BUFFER_FULL, ST_DONE,
                     ST_MARGIN, ST_MAX_STEPS, ST_NONFINITE, ST_STEP_UNDERFLOW, arr, f64, rms_norm)

from .radau_constants import (A_INV, A_RK, C, CAP_AFTER_FAIL, CAP_GROWTH, E, JAC_REUSE_RATE,  # noqa: F401
                              JAC_STAGE, MAX_FACTOR, MIN_FACTOR, MU_C_SHIFT, MU_COMPLEX, MU_REAL, NEWTON_FULL,
                              NEWTON_MAXITER, NEWTON_MAXITER_FULL, NEWTON_SIMPLIFIED, ORDER, SAFETY, T, TI,
                              USE_JAC_DIFFERENCES, USE_JAC_FUSED, USE_JAC_MODEL, VINV)  # (re-exported)
from .radau_linalg import factor_real, factor_systems, jacobian
from .radau_newton import linearised_rhs, newton_tolerance, solve_collocation
from .radau_step import (dense_coefficients, error_norm, monitor_check, outputs_in_step, predict_stages, record_step,
                         step_factor, trial_reversed, write_dense_outputs)
# radau_chunk's settings: two small records, by named index (see :func:`settings`)
(O_RTOL, O_DT_OUT, O_H_MIN, O_H_MAX, O_H_JUMP, O_NEWTON_TOL) = range(6)
N_OPTS = 6
(F_USE_JAC, F_NEWTON, F_N_KIN, F_N_MARGIN, F_N_PAIRS, F_MAX_STEPS, F_N_SLOW) = range(7)
N_FLAGS = 7

CHUNK_SIG = types.int64(RHS_TYPE, JAC_TYPE, MONITOR_TYPE, types.int64[::1], arr, arr, arr, f64, arr, arr, arr, arr,
                        types.int64, types.float64[:, ::1], arr, types.float64[:, ::1], arr, types.int64[::1],
                        types.int64[::1])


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
        radau_chunk_kernel.compile(CHUNK_SIG)
        radau_chunk_kernel.disable_compile()
    return radau_chunk_kernel


def compile_chunk_aside():
    """Start compiling :func:`radau_chunk_kernel` into numba's cache in a child process, or None if one
    cannot be started. numba compiles on one core: a first run starts this when its model has to be
    compiled, compiles the model meanwhile, waits for the child and then loads the integrator from the
    cache (same machine, same code: what it loads is what it would have compiled).

    ``FRBFAST_COMPILE_ASIDE=0`` in the environment turns this off (a machine whose other cores are busy:
    the integrator then compiles in the run's own process)."""
    import os
    import subprocess
    import sys
    if os.environ.get("FRBFAST_COMPILE_ASIDE", "1").strip() == "0":
        return None
    try:
        return subprocess.Popen([sys.executable, "-c", "from frbfast.integrate import radau; radau.compiled_chunk()"],
                                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:
        return None


def compile_model_functions(fun, jac, monitor):
    """Compile a model's right-hand side, Jacobian and monitor to the integrator's signatures (or load
    them from numba's cache); a function compiled already costs nothing here."""
    for f, sig in ((fun, RHS_SIG), (jac, JAC_SIG), (monitor, MONITOR_SIG)):
        if isinstance(f, Dispatcher) and sig.args not in f.overloads:
            f.compile(sig)


@njit(cache=True, fastmath=False, nogil=True)
def radau_chunk_kernel(fun, jac, monitor, flags, opts, state, y, t_stop, p, tab, work, atol, k_out, out_y, out_t,
                       step_y, step_t, n_step_out, stats):
    """Advance y from t = state[0] towards t_stop, writing y at t = k dt_out (k >= k_out).

    Parameters
    ----------
    fun, jac, monitor : compiled model functions (see :mod:`frbfast.integrate.common`)
    flags : int64[N_FLAGS], opts : float64[N_OPTS]   the settings below, made by :func:`settings`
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

    Settings (flags and opts):

    use_jac : int   USE_JAC_MODEL (1): jac gives the Jacobian; USE_JAC_DIFFERENCES (0): forward
                    differences of fun; USE_JAC_FUSED (2): jac gives the Jacobian and writes the
                    right-hand side into its f0 argument, and full Newton takes its stage
                    derivatives from those calls (one model evaluation per stage instead of two)
    newton : int    NEWTON_SIMPLIFIED: one Jacobian for all stages, the stage system decoupled
                    (cost per iteration O(n^2) after one O(n^3) factorisation per step);
                    NEWTON_FULL: a Jacobian at every stage and iteration, the coupled 3n x 3n
                    system factored each iteration (for small models only)
    n_kin : int     the first n_kin states are positions whose derivatives are the next n_kin
                    states (x' = v exactly); their rows are solved exactly, leaving a 3 (n - n_kin)
                    system (full Newton) or two (n - n_kin) systems (simplified: the real and the
                    complex one, :func:`solve_shifted`). 0: no such structure assumed.
    n_slow : int    full Newton only: the last n_slow states are slow (not stiff at the steps the others
                    need: h |df/dy| below 1 in their couplings); the coupled system leaves them out
                    (3 (n - n_kin - n_slow) unknowns) and corrects each on its own diagonal Jacobian
                    entry (a 3 x 3 stage system); the iteration then contracts by about h times the
                    couplings left out. 0: none.
    n_margin, n_pairs : layout of the monitor output
    rtol : float                  relative tolerance
    dt_out : float                output interval (s)
    h_min, h_max : float          smallest step allowed (step-size underflow below), largest step
    h_jump : float                a step of at most h_jump over which a monitor pair reverses
                                  (a jump of the right-hand side inside the step) is accepted
                                  whatever its error estimate, and the controller restarts
                                  after it; its local error is O(h_jump * jump of f). 0: never.
    newton_tol : float            the Newton iteration stops when its estimated remaining error
                                  (scaled norm) is below this; <= 0: :func:`newton_tolerance`
    max_steps : int               step budget of this call

    Returns
    -------
    int : number of outputs written to the buffer.
    Stops after the step that reaches t_stop, before a step whose outputs would not fit the
    buffer or whose step point would not fit step_y (status ST_BUFFER_FULL), on a violated monitor margin
    (status ST_MARGIN, index in stats[S_MARGIN_INDEX]),
    on step-size underflow or on a non-finite right-hand side.
    """
    use_jac, newton, n_kin = flags[F_USE_JAC], flags[F_NEWTON], flags[F_N_KIN]
    n_margin, n_pairs, max_steps = flags[F_N_MARGIN], flags[F_N_PAIRS], flags[F_MAX_STEPS]
    n_slow = flags[F_N_SLOW]
    rtol, dt_out, h_min, h_max = opts[O_RTOL], opts[O_DT_OUT], opts[O_H_MIN], opts[O_H_MAX]
    h_jump, newton_tol = opts[O_H_JUMP], opts[O_NEWTON_TOL]
    n = y.size
    t = state[0]
    h = state[1]
    h_old = state[2]
    err_old = state[3]
    m_out = out_y.shape[0]
    m_step = step_y.shape[0]
    n_written = 0
    n_steps_written = 0
    n_step_out[0] = 0
    f0 = np.empty(n)
    ytmp = np.empty(n)
    ftmp = np.empty(n)
    ystage = np.empty(n)
    fstage = np.empty(n)
    scale = np.empty(n)
    full = newton == NEWTON_FULL
    # the simplified iteration's systems with the kinematic rows eliminated (full Newton eliminates
    # them in its own coupled system; its error filter keeps the whole real system)
    m_el = n_kin if not full else 0
    J = np.empty((n, n))
    LUr = np.empty((n - m_el, n - m_el))
    LUc = np.empty((n - m_el, n - m_el), dtype=np.complex128)
    piv_r = np.empty(n - m_el, dtype=np.int64)
    piv_c = np.empty(n - m_el, dtype=np.int64)
    Z = np.zeros((3, n))
    W = np.zeros((3, n))
    F = np.empty((3, n))
    Q = np.zeros((3, n))
    Q_prev = np.zeros((3, n))
    dW = np.empty(n)
    dWc = np.empty(n, dtype=np.complex128)
    err = np.empty(n)
    y_new = np.empty(n)
    fused = full and use_jac == USE_JAC_FUSED      # stage derivatives and Jacobians from one call
    jsteps = np.empty(n)
    z_ev = np.empty(n)              # fused full Newton: Z_3 at the last model evaluation
    n3 = 3 * (n - n_kin - n_slow) if full else 1
    Js = np.empty((3, n, n)) if full else np.empty((3, 1, 1))
    M3 = np.empty((n3, n3))
    piv3 = np.empty(n3, dtype=np.int64)
    r3 = np.empty(n3)
    gx = np.empty((3, max(n_kin, 1)))
    maxiter = NEWTON_MAXITER_FULL if full else NEWTON_MAXITER
    factors = (LUr, piv_r, LUc, piv_c, J, m_el)
    full_work = (Js, M3, piv3, r3, gx, jsteps, z_ev)
    scratch = (ystage, fstage, ytmp, ftmp, dW, dWc)
    mon = np.empty(n_margin + 2 * n_pairs)
    mon_old = np.empty(n_margin + 2 * n_pairs)
    if newton_tol <= 0.0:
        newton_tol = newton_tolerance(rtol, newton)

    fun(t, y, p, tab, work, f0)
    stats[S_FEV] += 1
    for i in range(n):
        if not math.isfinite(f0[i]):
            stats[S_STATUS] = ST_NONFINITE
            return 0
        scale[i] = atol[i] + rtol * abs(y[i])
    bad, _ = monitor_check(monitor, t, y, p, tab, work, mon, mon_old, n_margin, n_pairs, False)
    if bad >= 0:
        stats[S_STATUS] = ST_MARGIN
        stats[S_MARGIN_INDEX] = bad
        return 0
    if h <= 0.0:
        # first step from the size of f (Hairer's heuristic, order 5)
        d0 = rms_norm(y, scale)
        d1 = rms_norm(f0, scale)
        h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h = min(h, abs(t_stop - t), h_max)
    jac_due = True
    jac_fresh = False
    h_lu = -1.0
    have_prev = False
    rejected = False
    first = True
    steps = 0
    h_cap = h_max
    status = ST_DONE
    while t < t_stop:
        if steps >= max_steps:
            status = ST_MAX_STEPS
            break
        # room for this step's outputs?
        t_next_out = k_out * dt_out
        h_ctl = h                # the controller's step: a chunk that stops here hands it on unclipped by t_stop
        h = min(h, t_stop - t, h_max)
        if t_stop - (t + h) < 1e-12 * max(1.0, abs(t_stop)):
            h = t_stop - t
        n_pending = outputs_in_step(t, h, t_next_out, dt_out)
        if m_step > 0 and n_steps_written >= m_step:
            status = ST_BUFFER_FULL
            h = h_ctl
            break
        if n_written + n_pending > m_out:
            if n_written == 0:
                h = (m_out - 0.5) * dt_out + (t_next_out - t)
                continue
            status = ST_BUFFER_FULL
            h = h_ctl
            break
        if h < h_min:
            status = ST_STEP_UNDERFLOW
            break
        predict_stages(Z, Q_prev, h / h_old if have_prev else 0.0, have_prev)
        if jac_due and not full:
            # at the predicted end of the step (stage JAC_STAGE, c = 1) rather than at its start
            # (without a prediction, at the start). Measured on the full point-mass run-up: 2.06M
            # right-hand sides at c = 1, 2.26M at c = 0.75, 2.57M at c = 0.645, 2.29M at c = 1.15;
            # with the Jacobian at the step's start the steps were twice as many.
            tj = t + C[JAC_STAGE] * h if have_prev else t
            for i in range(n):
                ystage[i] = y[i] + Z[JAC_STAGE, i]
                fstage[i] = f0[i]
            if have_prev and not use_jac:
                fun(tj, ystage, p, tab, work, fstage)
                stats[S_FEV] += 1
            stats[S_FEV] += jacobian(fun, jac, use_jac, tj, ystage, fstage, p, tab, work, scale, J, ytmp, ftmp)
            stats[S_JEV] += 1
            jac_fresh = True
            jac_due = False
            h_lu = -1.0
        if h != h_lu and not full:
            if not factor_systems(J, h, LUr, piv_r, LUc, piv_c, m_el):
                h *= 0.5
                continue
            h_lu = h
            stats[S_LU] += 1
        converged, n_iter, rate, finite = solve_collocation(
            fun, jac, use_jac, fused, full, n_kin, maxiter, newton_tol, t, h, y, Z, W, F, p, tab, work, scale,
            factors, full_work, scratch, stats)
        steps += 1
        stats[S_STEPS] += 1
        # a jump of the right-hand side inside a step already as short as h_jump: step over it
        over_jump = False
        if n_pairs > 0 and h <= h_jump and finite:
            over_jump = trial_reversed(monitor, t + h, y, Z[2], p, tab, work, ytmp, mon, mon_old,
                                        n_margin, n_pairs)
        if not converged and not over_jump:
            stats[S_NEWTON_FAIL] += 1
            if jac_fresh or full:          # a fresh Jacobian did not help: a shorter, capped step
                h_cap = CAP_AFTER_FAIL * h
                h *= 0.5
            jac_due = True                 # (again) at the predicted end of the step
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
        err_norm = error_norm(fun, t, h, y, Z, f0, y_new, scale, err, ytmp, ftmp, LUr, piv_r, J, m_el,
                               atol, rtol, rejected, p, tab, work, stats)
        fac = min(SAFETY, SAFETY * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter))
        if over_jump:
            stats[S_JUMP_STEPS] += 1
            err_norm = min(err_norm, 1.0) if math.isfinite(err_norm) else 1.0
        if not math.isfinite(err_norm) or err_norm > 1.0:
            stats[S_REJECTED] += 1
            factor = MIN_FACTOR if not math.isfinite(err_norm) else max(MIN_FACTOR, fac * err_norm ** -0.25)
            h *= factor
            rejected = True
            continue
        # accepted
        stats[S_ACCEPTED] += 1
        dense_coefficients(Z, Q)
        t_new = t + h
        if n_pending > 0:
            write_dense_outputs(out_y, out_t, n_written, n_pending, k_out, dt_out, t, h, y, Q)
            n_written += n_pending
            k_out += n_pending
        for i in range(n):
            y[i] = y_new[i]
        t = t_new
        if m_step > 0:
            record_step(step_y, step_t, n_steps_written, t, y)
            n_steps_written += 1
        bad, jumps = monitor_check(monitor, t, y, p, tab, work, mon, mon_old, n_margin, n_pairs, not first)
        if bad >= 0:
            stats[S_MARGIN_INDEX] = bad
            status = ST_MARGIN
            break
        factor = step_factor(fac, err_norm, err_old, h, h_old, (not first) and (not rejected))
        if jumps > 0:
            # the right-hand side jumped inside this step: restart the controller there
            stats[S_JUMPS] += jumps
            factor = 1.0 if over_jump else min(factor, 1.0)
            err_old = 0.0
        else:
            err_old = err_norm
        for k in range(3):
            for i in range(n):
                Q_prev[k, i] = Q[k, i]
        have_prev = True
        h_old = h
        first = False
        rejected = False
        if 1.0 <= factor <= 1.2 and jac_fresh is False:
            factor = 1.0            # keep h and the factorisations
        h_next = min(h * factor, h_cap)
        h_cap = min(h_max, h_cap * CAP_GROWTH)
        if fused and jumps == 0:
            # f(t, y_new) to first order from the last fused evaluation at stage 3 (c = 1), taken
            # before the last Newton correction dZ_3 = Z_3 - Z_ev (below the Newton tolerance):
            # f = F_3 + J_3 dZ_3, error O(|dZ_3|^2); saves one model call per step
            linearised_rhs(F[2], Js[2], Z[2], z_ev, f0)
        else:
            fun(t, y, p, tab, work, f0)
            stats[S_FEV] += 1
        finite_f = True
        for i in range(n):
            if not math.isfinite(f0[i]):
                finite_f = False
        if not finite_f:
            status = ST_NONFINITE
            break
        for i in range(n):
            scale[i] = atol[i] + rtol * abs(y[i])
        jac_fresh = False
        if rate > JAC_REUSE_RATE or jumps > 0:
            jac_due = True
        h = h_next
    state[0] = t
    state[1] = h
    state[2] = h_old
    state[3] = err_old
    stats[S_STATUS] = status
    n_step_out[0] = n_steps_written
    return n_written


def settings(rtol, dt_out, h_min=1e-14, h_max=1e9, h_jump=0.0, newton_tol=0.0, use_jac=USE_JAC_MODEL,
             newton=NEWTON_SIMPLIFIED, n_kin=0, n_margin=0, n_pairs=0, max_steps=10 ** 9, n_slow=0):
    """(flags, opts): the settings record of :func:`radau_chunk` (meanings in its docstring)."""
    flags = np.zeros(N_FLAGS, dtype=np.int64)
    flags[F_USE_JAC], flags[F_NEWTON], flags[F_N_KIN], flags[F_N_SLOW] = use_jac, newton, n_kin, n_slow
    flags[F_N_MARGIN], flags[F_N_PAIRS], flags[F_MAX_STEPS] = n_margin, n_pairs, max_steps
    opts = np.zeros(N_OPTS)
    opts[O_RTOL], opts[O_DT_OUT], opts[O_H_MIN], opts[O_H_MAX] = rtol, dt_out, h_min, h_max
    opts[O_H_JUMP], opts[O_NEWTON_TOL] = h_jump, newton_tol
    return flags, opts


def no_step_record(n):
    """(step_y, step_t, n_step_out) for :func:`radau_chunk` that record no step points (n states)."""
    return np.empty((0, n)), np.empty(0), np.zeros(1, dtype=np.int64)


def new_state(t0=0.0, h0=0.0):
    """Integrator state (t, h, h_old, err_old) to start at t0 (h0 = 0: automatic first step)."""
    return np.array([t0, h0, 0.0, 0.0])


def new_stats():
    return np.zeros(N_STATS, dtype=np.int64)
