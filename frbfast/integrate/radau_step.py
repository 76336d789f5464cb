"""Radau IIA 5's step around the Newton iteration: the monitor's margins, the error estimate, the next
step's size, the prediction of the stages, the dense output and the step points."""

import math

from numba import njit

from .common import S_FEV, S_MARGIN_INDEX, ST_BUFFER_FULL, ST_DONE, ST_MARGIN, ST_NONFINITE, ST_STEP_UNDERFLOW, rms_norm
from .radau_constants import C, E, MAX_FACTOR, MIN_FACTOR, MU_REAL, VINV
from .radau_linalg import solve_shifted
from .radau_newton import linearised_rhs


@njit(cache=True, fastmath=False)
def monitor_check(monitor, t, y, p, tab, work, mon, mon_old, n_margin, n_pairs, have_old):
    """(margin index violated or -1, number of direction reversals) at an accepted state."""
    monitor(t, y, p, tab, work, mon)
    bad = -1
    for k in range(n_margin):
        if not mon[k] > 0.0:
            bad = k
            break
    jumps = 0
    if have_old:
        for q in range(n_pairs):
            i = n_margin + 2 * q
            if mon[i] * mon_old[i] + mon[i + 1] * mon_old[i + 1] < 0.0:
                jumps += 1
    for k in range(mon.size):
        mon_old[k] = mon[k]
    return bad, jumps


@njit(cache=True, fastmath=False)
def trial_reversed(monitor, t, y, z, p, tab, work, ytmp, mon, mon_old, n_margin, n_pairs):
    """True if a direction pair of the monitor reversed between the step's start (mon_old) and
    the trial end state y + z (a discontinuity of the right-hand side lies inside the step)."""
    for i in range(y.size):
        ytmp[i] = y[i] + z[i]
    monitor(t, ytmp, p, tab, work, mon)
    for q in range(n_pairs):
        i = n_margin + 2 * q
        if mon[i] * mon_old[i] + mon[i + 1] * mon_old[i + 1] < 0.0:
            return True
    return False


@njit(cache=True, fastmath=False, inline="always")
def error_norm(fun, t, h, y, Z, f0, y_new, scale, err, ytmp, ftmp, LUr, piv_r, J, m, atol, rtol, rejected, p, tab, work, stats):
    """The step's scaled error norm: the embedded order-3 estimate f0 + (E . Z) / h through the
    (mu_real / h - J)^-1 filter (LU in LUr, of J with its first m rows eliminated), in units of
    atol + rtol max(|y|, |y_new|); after a
    rejection an estimate above 1 is refined once with f(t, y + err) (Hairer and Wanner, IV.8).
    Also writes y_new = y + Z_3 and the scale."""
    n = y.size
    for i in range(n):
        y_new[i] = y[i] + Z[2, i]
        scale[i] = atol[i] + rtol * max(abs(y[i]), abs(y_new[i]))
        ze = (E[0] * Z[0, i] + E[1] * Z[1, i] + E[2] * Z[2, i]) / h
        err[i] = f0[i] + ze
    solve_shifted(LUr, piv_r, J, m, MU_REAL / h, err)
    err_norm = rms_norm(err, scale)
    if err_norm > 1.0 and rejected:
        for i in range(n):
            ytmp[i] = y[i] + err[i]
        fun(t, ytmp, p, tab, work, ftmp)
        stats[S_FEV] += 1
        for i in range(n):
            err[i] = ftmp[i] + (E[0] * Z[0, i] + E[1] * Z[1, i] + E[2] * Z[2, i]) / h
        solve_shifted(LUr, piv_r, J, m, MU_REAL / h, err)
        err_norm = rms_norm(err, scale)
    return err_norm


@njit(cache=True, fastmath=False, inline="always")
def predict_stages(Z, Q_prev, r, have_prev):
    """Newton's starting guess: the last accepted step's collocation polynomial extrapolated over
    the new step (r = h / h_old), or zero without one. (Also after a rejection or a Newton failure:
    a zero start makes the first correction so large that the contraction-rate estimate looks
    fast and an unconverged solution passes.)"""
    n = Z.shape[1]
    for k in range(3):
        if have_prev:
            th = 1.0 + C[k] * r
            for i in range(n):
                Z[k, i] = Q_prev[0, i] * (th - 1.0) + Q_prev[1, i] * (th * th - 1.0) + Q_prev[2, i] * (th * th * th - 1.0)
        else:
            for i in range(n):
                Z[k, i] = 0.0


@njit(cache=True, fastmath=False, inline="always")
def outputs_in_step(t, h, t_next_out, dt_out):
    """How many output times k dt_out, from t_next_out on, fall in (t, t + h] (0 if dt_out <= 0)."""
    t_reach = t + h + 1e-12 * max(1.0, abs(t + h))  # k dt_out may round just past t + h
    if dt_out > 0.0 and t_reach >= t_next_out:
        return int(math.floor((t_reach - t_next_out) / dt_out)) + 1
    return 0


@njit(cache=True, fastmath=False, inline="always")
def dense_coefficients(Z, Q):
    """Q = V^-1 Z: the coefficients of the collocation polynomial u(s) = y + sum_k Q_k s^(k+1), s in [0, 1]."""
    for k in range(3):
        for i in range(Z.shape[1]):
            Q[k, i] = VINV[k, 0] * Z[0, i] + VINV[k, 1] * Z[1, i] + VINV[k, 2] * Z[2, i]


@njit(cache=True, fastmath=False, inline="always")
def write_dense_outputs(out_y, out_t, n_written, n_pending, k_out, dt_out, t, h, y, Q):
    """The dense output: the accepted step's collocation polynomial y + th (Q0 + th (Q1 + th Q2))
    at the n_pending output times k dt_out (k from k_out) inside [t, t + h]."""
    n = y.size
    for q in range(n_pending):
        tk = (k_out + q) * dt_out
        th = min((tk - t) / h, 1.0)
        for i in range(n):
            out_y[n_written + q, i] = y[i] + th * (Q[0, i] + th * (Q[1, i] + th * Q[2, i]))
        out_t[n_written + q] = tk


@njit(cache=True, fastmath=False, inline="always")
def record_step(step_y, step_t, k, t, y):
    """Step point k: the state y at the end t of an accepted step."""
    for i in range(y.size):
        step_y[k, i] = y[i]
    step_t[k] = t


@njit(cache=True, fastmath=False, inline="always")
def step_factor(fac, err_norm, err_old, h, h_old, predictive):
    """The next step's size factor (Gustafsson's predictive controller where ``predictive``: the
    step before was accepted too), within [MIN_FACTOR, MAX_FACTOR]."""
    factor = fac * err_norm**-0.25 if err_norm > 0.0 else MAX_FACTOR
    if predictive and h_old > 0.0 and err_old > 0.0 and err_norm > 0.0:
        factor = min(factor, fac * err_norm**-0.25 * (h / h_old) * (err_old / err_norm) ** 0.25)
    return min(MAX_FACTOR, max(MIN_FACTOR, factor))


@njit(cache=True, fastmath=False, inline="always")
def error_scale_if_finite(f0, y, atol, rtol, scale):
    """The error scale atol + rtol |y| into scale if every entry of the right-hand side f0 is finite (True);
    False, scale untouched, if one is not."""
    for i in range(y.size):
        if not math.isfinite(f0[i]):
            return False
    for i in range(y.size):
        scale[i] = atol[i] + rtol * abs(y[i])
    return True


@njit(cache=True, fastmath=False, inline="always")
def start_check(fun, monitor, t, y, p, tab, work, f0, scale, atol, rtol, mon, mon_old, n_margin, n_pairs, stats):
    """The right-hand side f0 and the error scale at a chunk's first point, and its monitor: ST_DONE if the
    run may go on, ST_NONFINITE for a non-finite right-hand side, ST_MARGIN for a violated margin (its
    index in stats[S_MARGIN_INDEX])."""
    fun(t, y, p, tab, work, f0)
    stats[S_FEV] += 1
    if not error_scale_if_finite(f0, y, atol, rtol, scale):
        return ST_NONFINITE
    bad, _ = monitor_check(monitor, t, y, p, tab, work, mon, mon_old, n_margin, n_pairs, False)
    if bad >= 0:
        stats[S_MARGIN_INDEX] = bad
        return ST_MARGIN
    return ST_DONE


@njit(cache=True, fastmath=False, inline="always")
def first_step(y, f0, scale, span, h_max):
    """The first step from the size of f (Hairer's heuristic, order 5), at most span and h_max (s)."""
    d0 = rms_norm(y, scale)
    d1 = rms_norm(f0, scale)
    h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    return min(h, abs(span), h_max)


@njit(cache=True, fastmath=False, inline="always")
def next_derivative(fun, linearised, t, y, p, tab, work, F, Js, Z, z_ev, f0, scale, atol, rtol, stats):
    """f0 = f(t, y) at the end of an accepted step and the error scale there; False if f0 is not finite.
    ``linearised`` (fused full Newton, no jump in the step): f to first order from the last fused
    evaluation at stage 3 (c = 1), taken before the last Newton correction dZ_3 = Z_3 - Z_ev (below the
    Newton tolerance): f = F_3 + J_3 dZ_3, error O(|dZ_3|^2), which saves one model call per step."""
    if linearised:
        linearised_rhs(F[2], Js[2], Z[2], z_ev, f0)
    else:
        fun(t, y, p, tab, work, f0)
        stats[S_FEV] += 1
    return error_scale_if_finite(f0, y, atol, rtol, scale)


SHORTER = 1000  # plan_step's answer: a shorter step was set that fits the output buffer (not a status)


@njit(cache=True, fastmath=False, inline="always")
def plan_step(t, h, t_stop, h_max, h_min, k_out, dt_out, n_written, m_out, n_steps_written, m_step):
    """The next step from t: (h, outputs inside it, ST_DONE) to take it; the controller's h with
    ST_BUFFER_FULL when its outputs or its step point would not fit the buffers (a chunk that stops here
    hands on the controller's step, not clipped to t_stop); a step just short enough to fill an empty
    buffer with SHORTER; ST_STEP_UNDERFLOW below h_min. The step is clipped to t_stop and h_max, and
    stretched to t_stop when it would stop within round-off of it."""
    t_next_out = k_out * dt_out
    h_ctl = h
    h = min(h, t_stop - t, h_max)
    if t_stop - (t + h) < 1e-12 * max(1.0, abs(t_stop)):
        h = t_stop - t
    n_pending = outputs_in_step(t, h, t_next_out, dt_out)
    if m_step > 0 and n_steps_written >= m_step:
        return h_ctl, n_pending, ST_BUFFER_FULL
    if n_written + n_pending > m_out:
        if n_written == 0:
            return (m_out - 0.5) * dt_out + (t_next_out - t), n_pending, SHORTER
        return h_ctl, n_pending, ST_BUFFER_FULL
    if h < h_min:
        return h, n_pending, ST_STEP_UNDERFLOW
    return h, n_pending, ST_DONE


@njit(cache=True, fastmath=False, inline="always")
def accept_step(Z, Q, y, y_new, t, h, n_pending, out_y, out_t, n_written, k_out, dt_out, step_y, step_t, k_step):
    """An accepted step from t to t + h: the collocation polynomial's coefficients into Q, its n_pending
    dense outputs written, y advanced to y_new, and step point k_step recorded (if step_y has rows)."""
    dense_coefficients(Z, Q)
    t_new = t + h
    if n_pending > 0:
        write_dense_outputs(out_y, out_t, n_written, n_pending, k_out, dt_out, t, h, y, Q)
    for i in range(y.size):
        y[i] = y_new[i]
    if step_y.shape[0] > 0:
        record_step(step_y, step_t, k_step, t_new, y)
    return t_new


@njit(cache=True, fastmath=False, inline="always")
def rejection_factor(fac, err_norm):
    """The factor of a step rejected for its error estimate (MIN_FACTOR for a non-finite one)."""
    return MIN_FACTOR if not math.isfinite(err_norm) else max(MIN_FACTOR, fac * err_norm**-0.25)


@njit(cache=True, fastmath=False, inline="always")
def next_factor(fac, err_norm, err_old, h, h_old, predictive, jumps, over_jump, jac_fresh):
    """The factor of the step after an accepted one: :func:`step_factor`, at most 1 after a jump of the
    right-hand side inside the step (1 after a step taken over it: the controller restarts there), and
    exactly 1 for a growth up to 1.2 with a Jacobian not fresh (keeping h keeps the factorisations)."""
    factor = step_factor(fac, err_norm, err_old, h, h_old, predictive)
    if jumps > 0:
        factor = 1.0 if over_jump else min(factor, 1.0)
    if 1.0 <= factor <= 1.2 and jac_fresh is False:
        factor = 1.0
    return factor
