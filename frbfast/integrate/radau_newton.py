"""Radau IIA 5's Newton iterations on the collocation system: the simplified one (one Jacobian, the
decoupled real and complex systems) and the full one (a Jacobian at every stage, the coupled system
reduced by the kinematic rows and the slow states), their stopping rules and verdicts."""

import math

import numpy as np
from numba import njit

from .common import S_FEV, S_JEV, S_LU, lu_factor, lu_solve
from .radau_constants import A_RK, C, MU_C_SHIFT, MU_COMPLEX, MU_REAL, NEWTON_FULL, NEWTON_MAXITER, T, TI
from .radau_linalg import jacobian, model_jacobian, solve_shifted


@njit(cache=True, fastmath=False)
def simplified_newton_update(h, Z, W, F, LUr, piv_r, LUc, piv_c, J, m, dW, dWc, scale):
    """One simplified-Newton correction of the stage increments Z (and their transform W =
    TI Z) from the stage derivatives F, with the decoupled factorisations (of J, their first m
    kinematic rows eliminated); returns the scaled RMS norm of the correction."""
    n = Z.shape[1]
    a_c = MU_COMPLEX.real / h
    b_c = MU_COMPLEX.imag / h
    for i in range(n):
        g0 = TI[0, 0] * F[0, i] + TI[0, 1] * F[1, i] + TI[0, 2] * F[2, i]
        g1 = TI[1, 0] * F[0, i] + TI[1, 1] * F[1, i] + TI[1, 2] * F[2, i]
        g2 = TI[2, 0] * F[0, i] + TI[2, 1] * F[1, i] + TI[2, 2] * F[2, i]
        dW[i] = g0 - MU_REAL / h * W[0, i]
        r1 = g1 - (a_c * W[1, i] + b_c * W[2, i])
        r2 = g2 - (-b_c * W[1, i] + a_c * W[2, i])
        dWc[i] = complex(r1, r2)
    solve_shifted(LUr, piv_r, J, m, MU_REAL / h, dW)
    solve_shifted(LUc, piv_c, J, m, MU_C_SHIFT / h, dWc)
    s = 0.0
    for i in range(n):
        v0 = dW[i] / scale[i]
        v1 = dWc[i].real / scale[i]
        v2 = dWc[i].imag / scale[i]
        s += v0 * v0 + v1 * v1 + v2 * v2
        W[0, i] += dW[i]
        W[1, i] += dWc[i].real
        W[2, i] += dWc[i].imag
    for k in range(3):
        for i in range(n):
            Z[k, i] = T[k, 0] * W[0, i] + T[k, 1] * W[1, i] + T[k, 2] * W[2, i]
    return math.sqrt(s / (3 * n))


@njit(cache=True, fastmath=False, inline="always")
def linearised_rhs(f3, J3, z, z_ev, f):
    """f = f3 + J3 (z - z_ev): the right-hand side at the step's end from the fused evaluation
    (f3, J3) at the stage value z_ev it was taken at."""
    n = f.size
    for i in range(n):
        s = f3[i]
        Ji = J3[i]
        for j in range(n):
            s += Ji[j] * (z[j] - z_ev[j])
        f[i] = s


@njit(cache=True, fastmath=False, inline="always")
def collocation_residual(h, Z, F, i, j):
    """Component j of stage i of the collocation residual G = Z - h (A x I) F."""
    return Z[i, j] - h * (A_RK[i, 0] * F[0, j] + A_RK[i, 1] * F[1, j] + A_RK[i, 2] * F[2, j])


@njit(cache=True, fastmath=False)
def stage_jacobians(fun, jac, use_jac, t, h, y, Z, F, p, tab, work, scale, Js, ystage, fstage, ytmp, ftmp):
    """J_k = J(t + c_k h, y + Z_k) at the three stages into Js (F holds the stage derivatives);
    returns the right-hand-side calls made for difference Jacobians."""
    nf = 0
    for k in range(3):
        for i in range(y.size):
            ystage[i] = y[i] + Z[k, i]
            fstage[i] = F[k, i]
        nf += jacobian(fun, jac, use_jac, t + C[k] * h, ystage, fstage, p, tab, work, scale, Js[k], ytmp, ftmp)
    return nf


@njit(cache=True, fastmath=False)
def full_newton_factor(n_kin, h, Js, M3, piv3):
    """Build and factor the full-Newton matrix of the collocation system from the stage
    Jacobians Js (3, n, n), the kinematic rows (the first n_kin states are positions whose
    derivatives are the next n_kin states, x' = v) eliminated:

        block (i, m) = delta_im I - h A_im dg/du|_m - h^2 sum_k A_ik A_km dg/dx|_k S,

    with u = (v, w) the other n - n_kin states per stage, g = (v', w') and S taking u to its
    velocity part. This is the 3n x 3n matrix I - h (A x I) diag(J_k) (n_kin = 0) with
    3 (n - n_kin) unknowns (point mass: 15 instead of 27, a factorisation six times cheaper)
    and far better conditioned: positions and velocities are not mixed in one pivoting
    (condition numbers ~1e15 -> ~3e5 measured on the point mass). Returns False if singular."""
    m = n_kin
    nu = M3.shape[0] // 3  # n - n_kin, less the slow states left out of the matrix (radau_chunk's n_slow)
    h2 = h * h
    J0, J1, J2 = Js[0], Js[1], Js[2]
    for bi in range(3):
        for bm in range(3):
            a = h * A_RK[bi, bm]
            a0 = h2 * A_RK[bi, 0] * A_RK[0, bm]
            a1 = h2 * A_RK[bi, 1] * A_RK[1, bm]
            a2 = h2 * A_RK[bi, 2] * A_RK[2, bm]
            Jm = Js[bm]
            for r in range(nu):
                # 1-D row views and unsigned column offsets: no negative-index tests per element
                row = M3[bi * nu + r, bm * nu : (bm + 1) * nu]
                jm = Jm[m + r, m:]
                j0, j1, j2 = J0[m + r], J1[m + r], J2[m + r]
                for c in range(np.uint64(nu)):
                    row[c] = -a * jm[c]
                for c in range(np.uint64(min(m, nu))):
                    row[c] -= a0 * j0[c] + a1 * j1[c] + a2 * j2[c]
    for q in range(3 * nu):
        M3[q, q] += 1.0
    return lu_factor(M3, piv3)


@njit(cache=True, fastmath=False, inline="always")
def solve3(h, j0, j1, j2, g0, g1, g2):
    """(d0, d1, d2) solving (I - h A diag(j0, j1, j2)) d = g, one state's stages on its own diagonal
    Jacobian entries j_k (3 x 3, Cramer's rule)."""
    a00, a01, a02 = 1.0 - h * A_RK[0, 0] * j0, -h * A_RK[0, 1] * j1, -h * A_RK[0, 2] * j2
    a10, a11, a12 = -h * A_RK[1, 0] * j0, 1.0 - h * A_RK[1, 1] * j1, -h * A_RK[1, 2] * j2
    a20, a21, a22 = -h * A_RK[2, 0] * j0, -h * A_RK[2, 1] * j1, 1.0 - h * A_RK[2, 2] * j2
    c0 = a11 * a22 - a12 * a21
    c1 = a12 * a20 - a10 * a22
    c2 = a10 * a21 - a11 * a20
    inv = 1.0 / (a00 * c0 + a01 * c1 + a02 * c2)
    d0 = (g0 * c0 + a01 * (a12 * g2 - g1 * a22) + a02 * (g1 * a21 - a11 * g2)) * inv
    d1 = (a00 * (g1 * a22 - a12 * g2) + g0 * c1 + a02 * (a10 * g2 - g1 * a20)) * inv
    d2 = (a00 * (a11 * g2 - g1 * a21) + a01 * (g1 * a20 - a10 * g2) + g0 * c2) * inv
    return d0, d1, d2


@njit(cache=True, fastmath=False, inline="always")
def slow_residual(h, Z, F, Js, gx, r3, m, nu, bi, j):
    """-G of slow state j at stage bi plus the other states' corrections of this iteration through its
    Jacobian rows: -G + h sum_k A_ik J_k[j, others] dZ_k (positions' dZ in gx, the others' in r3)."""
    g = -collocation_residual(h, Z, F, bi, j)
    for k in range(3):
        row = Js[k, j]
        acc = 0.0
        for c in range(m):
            acc += row[c] * gx[k, c]
        for r in range(nu):
            acc += row[m + r] * r3[k * nu + r]
        g += h * A_RK[bi, k] * acc
    return g


@njit(cache=True, fastmath=False)
def slow_updates(h, Z, F, Js, gx, r3, m, nu, scale):
    """The slow states' corrections of a full-Newton iteration (:func:`full_newton_update`): each on its
    own diagonal, with the others' corrections just found carried in through its Jacobian row (a block
    Gauss-Seidel step: exact when the others do not depend on it). Returns their sum of scaled squares."""
    n = Z.shape[1]
    s = 0.0
    for j in range(m + nu, n):
        g0 = slow_residual(h, Z, F, Js, gx, r3, m, nu, 0, j)
        g1 = slow_residual(h, Z, F, Js, gx, r3, m, nu, 1, j)
        g2 = slow_residual(h, Z, F, Js, gx, r3, m, nu, 2, j)
        d0, d1, d2 = solve3(h, Js[0, j, j], Js[1, j, j], Js[2, j, j], g0, g1, g2)
        Z[0, j] += d0
        Z[1, j] += d1
        Z[2, j] += d2
        for d in (d0, d1, d2):
            v = d / scale[j]
            s += v * v
    return s


@njit(cache=True, fastmath=False)
def full_newton_update(n_kin, h, Z, F, Js, M3, piv3, r3, gx, scale):
    """One Newton correction of the collocation system G(Z) = Z - h (A x I) F(y + Z) = 0 with
    the matrix factored by :func:`full_newton_factor` (from the Jacobians Js): solves
    (I - h (A x I) diag(J_k)) dZ = -G(Z). The kinematic rows are linear, dZ_x = -G_x + h (A x I)
    dZ_v, and are solved exactly; the others get the right-hand side
    -G_u,i - h sum_k A_ik dg/dx|_k G_x,k. gx (3, >= n_kin) is scratch space. The slow states (the last
    n - n_kin - r3.size / 3, radau_chunk's n_slow) are left out of the matrix: each is corrected on its
    own diagonal Jacobian entries, (I - h A diag_k J_jj) dZ_j = -G_j + h (A x J_j,others) dZ_others with the
    others' corrections of this iteration (their dependence on the slow states taken as zero).
    Returns the scaled RMS norm of dZ."""
    n = Z.shape[1]
    m = n_kin
    nu = r3.size // 3
    # residuals of the kinematic rows, gx[k, j] = G_x (zero once Z satisfies them)
    for bi in range(3):
        for j in range(m):
            gx[bi, j] = collocation_residual(h, Z, F, bi, j)
    for bi in range(3):
        for r in range(nu):
            j = m + r
            g = collocation_residual(h, Z, F, bi, j)
            # dZ_x = -G_x + h A dZ_v carries +h sum_k A_ik dg/dx|_k G_x,k into this row's residual
            for k in range(3):
                a = h * A_RK[bi, k]
                for c in range(m):
                    g += a * Js[k, j, c] * gx[k, c]
            r3[bi * nu + r] = -g
    lu_solve(M3, piv3, r3)
    s = 0.0
    for bi in range(3):
        for r in range(nu):
            d = r3[bi * nu + r]
            Z[bi, m + r] += d
            v = d / scale[m + r]
            s += v * v
    # the positions follow the velocities; their change counts in the norm
    for j in range(m):
        for bi in range(3):
            d = -gx[bi, j] + h * (A_RK[bi, 0] * r3[j] + A_RK[bi, 1] * r3[nu + j] + A_RK[bi, 2] * r3[2 * nu + j])
            Z[bi, j] += d
            gx[bi, j] = d  # kept for the slow states' coupling below
            v = d / scale[j]
            s += v * v
    if m + nu < n:
        s += slow_updates(h, Z, F, Js, gx, r3, m, nu, scale)
    return math.sqrt(s / (3 * n))


NEWTON_TOL_SIMPLIFIED = 0.03  # Hairer and Wanner's fnewt = min(0.03, sqrt(rtol)), for the simplified iteration
NEWTON_TOL_FULL = 1e-3  # full Newton (quadratic): see newton_tolerance


@njit(cache=True, fastmath=False)
def newton_tolerance(rtol, newton):
    """Stopping tolerance of the Newton iteration (scaled norm of the estimated remaining error).

    Simplified Newton: Hairer and Wanner's max(10 uround / rtol, min(0.03, sqrt(rtol))). Full
    Newton: min(1e-3, sqrt(rtol)): at 0.03 a stage solution stopped that early can leave the stiff
    squeeze velocity of a highly eccentric film off by several times its tolerance and the film's
    force there 20x off at isolated steps (the motion unaffected, the film outputs wrong); at 1e-3
    the film maxima of the thesis run-up agree with a run at rtol 1e-5 within 0.2 %
    (benchmarks/RESULTS.md, "Tolerance study"; the values tried: "History of measurements").
    Quadratic convergence makes the tighter tolerance cost about one more iteration on a fraction
    of the steps.
    """
    tol = NEWTON_TOL_FULL if newton == NEWTON_FULL else NEWTON_TOL_SIMPLIFIED
    return max(10.0 * 2.2e-16 / rtol, min(tol, math.sqrt(rtol)))


@njit(cache=True, fastmath=False, inline="always")
def evaluate_stages(fun, jac, fused, t, h, y, Z, F, p, tab, work, scale, Js, jsteps, ytmp, ftmp, z_ev, stats):
    """The right-hand side at the three stages y + Z_k (t + c_k h) into F; fused: with each stage's
    Jacobian into Js (and Z_3 of this evaluation kept in z_ev). False if any value is not finite."""
    n = y.size
    for k in range(3):
        for i in range(n):
            ytmp[i] = y[i] + Z[k, i]
        if fused:
            model_jacobian(jac, t + C[k] * h, ytmp, ftmp, p, tab, work, scale, Js[k], jsteps)
        else:
            fun(t + C[k] * h, ytmp, p, tab, work, ftmp)
        for i in range(n):
            F[k, i] = ftmp[i]
    if fused:
        stats[S_JEV] += 3
        for i in range(n):
            z_ev[i] = Z[2, i]
    else:
        stats[S_FEV] += 3
    finite = True
    for i in range(n):
        if not (math.isfinite(F[0, i]) and math.isfinite(F[1, i]) and math.isfinite(F[2, i])):
            finite = False
    return finite


NEWTON_CONTINUE, NEWTON_CONVERGED, NEWTON_DIVERGED = 0, 1, 2


@njit(cache=True, fastmath=False, inline="always")
def newton_verdict(it, dw_norm, dw_old, rate, newton_tol, full):
    """(verdict, contraction rate) after iteration ``it`` with correction norm dw_norm: converged
    when the estimated remaining error rate / (1 - rate) |dW| is below newton_tol (or the
    correction vanishes); diverged when full Newton's rate reaches 2 (quadratic: a slow start is
    normal) or the simplified iteration's reaches 1 or would not converge within its budget."""
    if it > 0:
        rate = dw_norm / dw_old if dw_old > 0.0 else 0.0
        if dw_norm < 1e-3 * newton_tol or (rate < 1.0 and rate / (1.0 - rate) * dw_norm < newton_tol):
            return NEWTON_CONVERGED, rate
        if full:
            if rate >= 2.0:
                return NEWTON_DIVERGED, rate
        elif rate >= 1.0 or rate ** (NEWTON_MAXITER - it) / (1.0 - rate) * dw_norm > newton_tol:
            return NEWTON_DIVERGED, rate
    elif dw_norm == 0.0:
        return NEWTON_CONVERGED, rate
    return NEWTON_CONTINUE, rate


@njit(cache=True, fastmath=False)
def solve_collocation(
    fun,
    jac,
    use_jac,
    fused,
    full,
    n_kin,
    maxiter,
    newton_tol,
    t,
    h,
    y,
    Z,
    W,
    F,
    p,
    tab,
    work,
    scale,
    factors,
    full_work,
    scratch,
    stats,
):
    """Solve the collocation system of one step for the stage increments Z (Hairer & Wanner IV.8).

    Z = h (A kron I) F(t + c h, y + Z), from the predicted Z, by simplified Newton (the stage system
    transformed by T^-1 into one real and one complex n x n system, factored beforehand in LUr, LUc
    for this h) or by full Newton (a Jacobian at every stage and iteration, the coupled system
    factored each iteration). The iteration stops as :func:`newton_verdict` says.

    Returns
    -------
    (converged, n_iter, rate, finite) : whether it converged, the iterations taken, the last
    contraction-rate estimate and whether every right-hand side was finite.

    factors = (LUr, piv_r, LUc, piv_c, J, m_el), full_work = (Js, M3, piv3, r3, gx, jsteps, z_ev) and
    scratch = (ystage, fstage, ytmp, ftmp, dW, dWc) are work arrays, grouped to keep the call under
    30 arguments (CPython compiles a longer call as a *args call, which numba cannot inline).
    """
    LUr, piv_r, LUc, piv_c, J, m_el = factors
    Js, M3, piv3, r3, gx, jsteps, z_ev = full_work
    ystage, fstage, ytmp, ftmp, dW, dWc = scratch
    if not full:
        for k in range(3):
            for i in range(y.size):
                W[k, i] = TI[k, 0] * Z[0, i] + TI[k, 1] * Z[1, i] + TI[k, 2] * Z[2, i]
    converged = False
    dw_old = 0.0
    rate = 1.0
    n_iter = 0
    finite = True
    for it in range(maxiter):
        n_iter += 1
        finite = evaluate_stages(fun, jac, fused, t, h, y, Z, F, p, tab, work, scale, Js, jsteps, ytmp, ftmp, z_ev, stats)
        if not finite:
            break
        if full:
            # a Jacobian at every stage and iteration (fused: already taken with F)
            if not fused:
                stats[S_FEV] += stage_jacobians(
                    fun, jac, use_jac, t, h, y, Z, F, p, tab, work, scale, Js, ystage, fstage, ytmp, ftmp
                )
                stats[S_JEV] += 3
            stats[S_LU] += 1
            if not full_newton_factor(n_kin, h, Js, M3, piv3):
                break
            dw_norm = full_newton_update(n_kin, h, Z, F, Js, M3, piv3, r3, gx, scale)
        else:
            dw_norm = simplified_newton_update(h, Z, W, F, LUr, piv_r, LUc, piv_c, J, m_el, dW, dWc, scale)
        verdict, rate = newton_verdict(it, dw_norm, dw_old, rate, newton_tol, full)
        if verdict == NEWTON_CONVERGED:
            converged = True
            break
        if verdict == NEWTON_DIVERGED:
            break
        dw_old = dw_norm
    return converged, n_iter, rate, finite
