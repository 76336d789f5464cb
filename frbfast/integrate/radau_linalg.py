"""Radau IIA 5's linear algebra: the Jacobian (the model's or differences of the right-hand side) and the
real and complex shifted systems (mu / h - J) the simplified Newton iteration factors."""

from numba import njit

from .common import S_FEV, S_JEV, lu_factor, lu_solve
from .radau_constants import C, JAC_STAGE, MU_C_SHIFT, MU_REAL


@njit(cache=True, fastmath=False, inline="always")
def model_jacobian(jac, t, y, f, p, tab, work, scale, J, steps):
    """The model's own Jacobian at (t, y) into J, suggesting difference steps
    sqrt(eps) * max(|y_j|, scale_j) (written to ``steps``); f as in the jac contract."""
    for j in range(y.size):
        steps[j] = 1.49e-8 * max(abs(y[j]), scale[j])
    jac(t, y, f, steps, p, tab, work, J)


@njit(cache=True, fastmath=False)
def jacobian(fun, jac, use_jac, t, y, f0, p, tab, work, scale, J, ytmp, ftmp):
    """The model's Jacobian (use_jac) or a forward-difference one, step sqrt(eps) * max(|y_j|, scale_j).
    Returns the number of right-hand-side calls made here."""
    n = y.size
    if use_jac:
        model_jacobian(jac, t, y, f0, p, tab, work, scale, J, ytmp)
        return 0
    for j in range(n):
        ytmp[j] = y[j]
    for j in range(n):
        h = 1.49e-8 * max(abs(y[j]), scale[j])
        ytmp[j] = y[j] + h
        h = ytmp[j] - y[j]
        fun(t, ytmp, p, tab, work, ftmp)
        for i in range(n):
            J[i, j] = (ftmp[i] - f0[i]) / h
        ytmp[j] = y[j]
    return n


@njit(cache=True, fastmath=False, inline="always")
def shifted(J, s, m, A):
    """A = s I - J with the first m (kinematic) rows eliminated (:func:`solve_shifted`): over the
    other n - m states u, A = s I - J_uu - J_ux S / s, S taking u to its first m entries (the
    kinematic rows' velocities). m = 0: A = s I - J."""
    nu = J.shape[0] - m
    for a in range(nu):
        for b in range(nu):
            A[a, b] = -J[m + a, m + b]
        A[a, a] += s
        for b in range(m):
            A[a, b] -= J[m + a, b] / s


@njit(cache=True, fastmath=False)
def solve_shifted(LU, piv, J, m, s, r):
    """Solve (s I - J) w = r in place, with LU from :func:`shifted`. With m > 0 the first m rows
    are kinematic (x' = v, the velocities the m states after them): s w_x - w_v = r_x eliminates
    w_x = (r_x + w_v) / s, the other rows solve (s I - J_uu - J_ux S / s) w_u = r_u + J_ux r_x / s."""
    if m == 0:
        lu_solve(LU, piv, r)
        return
    n = r.size
    for a in range(m, n):
        acc = r[a]
        for b in range(m):
            acc += J[a, b] * r[b] / s
        r[a] = acc
    u = r[m:]
    lu_solve(LU, piv, u)
    for b in range(m):
        r[b] = (r[b] + r[m + b]) / s


@njit(cache=True, fastmath=False)
def factor_real(J, h, LUr, piv_r, m):
    """LU of mu_real/h - J (its first m kinematic rows eliminated): the real system of the
    simplified iteration, and the error estimate's filter."""
    shifted(J, MU_REAL / h, m, LUr)
    return lu_factor(LUr, piv_r)


@njit(cache=True, fastmath=False)
def factor_systems(J, h, LUr, piv_r, LUc, piv_c, m):
    """LU of mu_real/h - J and of conj(mu_complex)/h - J (the decoupled stage systems), their first m
    kinematic rows eliminated (m = 0: the whole systems)."""
    shifted(J, MU_C_SHIFT / h, m, LUc)
    return factor_real(J, h, LUr, piv_r, m) and lu_factor(LUc, piv_c)


@njit(cache=True, fastmath=False, inline="always")
def refresh_jacobian(fun, jac, use_jac, have_prev, t, h, y, Z, f0, p, tab, work, scale, J, ystage, fstage, ytmp, ftmp, stats):
    """A fresh Jacobian into J at the predicted end of the step (stage JAC_STAGE, c = 1, from the last
    step's collocation polynomial) rather than at its start (without a prediction, at the start), counting
    its model calls in stats. Measured on the full point-mass run-up: 2.06M right-hand sides at c = 1,
    2.26M at c = 0.75, 2.57M at c = 0.645, 2.29M at c = 1.15; with the Jacobian at the step's start the
    steps were twice as many."""
    n = y.size
    tj = t + C[JAC_STAGE] * h if have_prev else t
    for i in range(n):
        ystage[i] = y[i] + Z[JAC_STAGE, i]
        fstage[i] = f0[i]
    if have_prev and not use_jac:
        fun(tj, ystage, p, tab, work, fstage)
        stats[S_FEV] += 1
    stats[S_FEV] += jacobian(fun, jac, use_jac, tj, ystage, fstage, p, tab, work, scale, J, ytmp, ftmp)
    stats[S_JEV] += 1
