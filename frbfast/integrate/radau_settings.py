"""The settings of :func:`frbfast.integrate.radau.radau_chunk_kernel` (two small records read by named
index) and the arrays a caller hands it: the integrator's state, its counters, an empty step record."""

import numpy as np

from .common import N_STATS
from .radau_constants import NEWTON_SIMPLIFIED, USE_JAC_MODEL

(O_RTOL, O_DT_OUT, O_H_MIN, O_H_MAX, O_H_JUMP, O_NEWTON_TOL) = range(6)
N_OPTS = 6
(F_USE_JAC, F_NEWTON, F_N_KIN, F_N_MARGIN, F_N_PAIRS, F_MAX_STEPS, F_N_SLOW) = range(7)
N_FLAGS = 7


def settings(
    rtol,
    dt_out,
    h_min=1e-14,
    h_max=1e9,
    h_jump=0.0,
    newton_tol=0.0,
    use_jac=USE_JAC_MODEL,
    newton=NEWTON_SIMPLIFIED,
    n_kin=0,
    n_margin=0,
    n_pairs=0,
    max_steps=10**9,
    n_slow=0,
):
    """(flags, opts): the settings record of :func:`frbfast.integrate.radau.radau_chunk`.

    Parameters
    ----------
    rtol : float          relative tolerance
    dt_out : float        output interval (s)
    h_min, h_max : float  smallest step allowed (step-size underflow below), largest step (s)
    h_jump : float        a step of at most h_jump (s) over which a monitor pair reverses (a jump of the
                          right-hand side inside the step) is accepted whatever its error estimate, and the
                          controller restarts after it; its local error is O(h_jump * jump of f). 0: never.
    newton_tol : float    the Newton iteration stops when its estimated remaining error (scaled norm) is
                          below this; <= 0: :func:`frbfast.integrate.radau_newton.newton_tolerance`
    use_jac : int         USE_JAC_MODEL (1): jac gives the Jacobian; USE_JAC_DIFFERENCES (0): forward
                          differences of fun; USE_JAC_FUSED (2): jac gives the Jacobian and writes the
                          right-hand side into its f0 argument, and full Newton takes its stage derivatives
                          from those calls (one model evaluation per stage instead of two)
    newton : int          NEWTON_SIMPLIFIED: one Jacobian for all stages, the stage system decoupled (cost per
                          iteration O(n^2) after one O(n^3) factorisation per step); NEWTON_FULL: a Jacobian
                          at every stage and iteration, the coupled 3n x 3n system factored each iteration
                          (for small models only)
    n_kin : int           the first n_kin states are positions whose derivatives are the next n_kin states
                          (x' = v exactly); their rows are solved exactly, leaving a 3 (n - n_kin) system
                          (full Newton) or two (n - n_kin) systems (simplified: the real and the complex one,
                          :func:`frbfast.integrate.radau_linalg.solve_shifted`). 0: no such structure assumed.
    n_margin, n_pairs : int   layout of the monitor's output (margins, then pairs)
    max_steps : int       step budget of one call
    n_slow : int          full Newton only: the last n_slow states are slow (not stiff at the steps the others
                          need: h |df/dy| below 1 in their couplings); the coupled system leaves them out
                          (3 (n - n_kin - n_slow) unknowns) and corrects each on its own diagonal Jacobian entry
                          (a 3 x 3 stage system); the iteration then contracts by about h times the couplings
                          left out. 0: none.
    """
    flags = np.zeros(N_FLAGS, dtype=np.int64)
    flags[F_USE_JAC], flags[F_NEWTON], flags[F_N_KIN], flags[F_N_SLOW] = use_jac, newton, n_kin, n_slow
    flags[F_N_MARGIN], flags[F_N_PAIRS], flags[F_MAX_STEPS] = n_margin, n_pairs, max_steps
    opts = np.zeros(N_OPTS)
    opts[O_RTOL], opts[O_DT_OUT], opts[O_H_MIN], opts[O_H_MAX] = rtol, dt_out, h_min, h_max
    opts[O_H_JUMP], opts[O_NEWTON_TOL] = h_jump, newton_tol
    return flags, opts


def no_step_record(n):
    """(step_y, step_t, n_step_out) for :func:`frbfast.integrate.radau.radau_chunk` that record no step
    points (n states)."""
    return np.empty((0, n)), np.empty(0), np.zeros(1, dtype=np.int64)


def new_state(t0=0.0, h0=0.0):
    """Integrator state (t, h, h_old, err_old) to start at t0 (h0 = 0: automatic first step)."""
    return np.array([t0, h0, 0.0, 0.0])


def new_stats():
    """The counters (int64[N_STATS], indices S_* of :mod:`frbfast.integrate.common`), zero."""
    return np.zeros(N_STATS, dtype=np.int64)
