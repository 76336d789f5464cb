"""The arrays one call of :func:`frbfast.integrate.radau.radau_chunk_kernel` works in, allocated once per
call (a chunk of steps) and grouped as its helpers take them."""

import numpy as np
from numba import njit


@njit(cache=True, fastmath=False, inline="always")
def workspace(n, m_el, n_kin, n_slow, full, n_monitor):
    """The chunk's arrays for n states: the right-hand side at the step's start f0, the error scale, the
    step's end and its error, the stages Z, their Newton iterates W and derivatives F, the collocation
    coefficients Q and the last step's Q_prev, two monitor outputs (n_monitor values each), and three
    groups: the factorisations (LUr, piv_r, LUc, piv_c, J, m_el: the simplified iteration's systems with
    the first m_el kinematic rows eliminated), full Newton's (Js, M3, piv3, r3, gx, jsteps, z_ev, its
    3 (n - n_kin - n_slow) coupled unknowns) and the scratch vectors (ystage, fstage, ytmp, ftmp, dW, dWc)."""
    J = np.empty((n, n))
    LUr = np.empty((n - m_el, n - m_el))
    LUc = np.empty((n - m_el, n - m_el), dtype=np.complex128)
    piv_r = np.empty(n - m_el, dtype=np.int64)
    piv_c = np.empty(n - m_el, dtype=np.int64)
    n3 = 3 * (n - n_kin - n_slow) if full else 1
    Js = np.empty((3, n, n)) if full else np.empty((3, 1, 1))
    full_work = (
        Js,
        np.empty((n3, n3)),
        np.empty(n3, dtype=np.int64),
        np.empty(n3),
        np.empty((3, max(n_kin, 1))),
        np.empty(n),
        np.empty(n),
    )
    scratch = (np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n, dtype=np.complex128))
    return (
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.zeros((3, n)),
        np.zeros((3, n)),
        np.empty((3, n)),
        np.zeros((3, n)),
        np.zeros((3, n)),
        np.empty(n_monitor),
        np.empty(n_monitor),
        (LUr, piv_r, LUc, piv_c, J, m_el),
        full_work,
        scratch,
    )
