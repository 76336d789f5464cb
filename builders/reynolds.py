"""Finite-length film: the 2-D Reynolds equation with Swift-Stieber cavitation (the finite tables' reference).

The incompressible, isoviscous Reynolds equation of one film (docs/frb-model.md section 8),

    (1/R^2) d/dtheta (h^3 dp/dtheta) + d/dz (h^3 dp/dz) = 12 mu C V cos(psi - alpha),

in the variables of the short-bearing reduction (section 4: psi = theta - phi, zeta = 2 z / L,
H = h / C = 1 + eps cos psi, p - p_a = P0 pi, P0 = 3 mu L^2 V / (2 C^2)) reads

    beta d/dpsi (H^3 d pi/dpsi) + d/dzeta (H^3 d pi/dzeta) = 2 cos(psi - alpha),   beta = (L/D)^2,

with pi = 0 at the edges zeta = +-1 and pi periodic in psi (D = 2 R, R the film's mean radius).
beta = 0 is the short bearing, pi = -g (1 - zeta^2). Cavitation is the Reynolds (Swift-Stieber)
condition with the margin lambda = dp_c / P0: pi >= -lambda everywhere, the Reynolds equation
where pi > -lambda, and, where pi = -lambda, a film that would only suck harder (the
complementarity condition below). Its solution meets the cavitated zone with zero slope, and that
zone's width varies along psi and zeta, as in real films.

Discretisation: finite volumes on a tensor grid, psi = xi + b sin xi (xi uniform, n_psi points
over one turn; b < 1 gathers points near psi = pi, the thinnest film) and zeta uniform on [0, 1]
(the solution is even in zeta: the half film, symmetry at zeta = 0). Face coefficients take H
at the faces exactly, so the scheme is second order in both directions. With A the matrix of
-div(H^3 grad) and f the right-hand side the discrete problem is the linear complementarity problem

    w = pi + lambda >= 0,   A pi - f >= 0,   w (A pi - f) = 0,

solved by the primal-dual active-set method (Hintermueller, Ito & Kunisch, SIAM J. Optim. 13,
2002, 865-888): A is an M-matrix, so the active sets converge monotonically in finitely many
steps; each step factors the inactive block (scipy's SuperLU in its symmetric mode, A being
symmetric: :data:`SYMMETRIC_LU`), so the steps are the cost. A warm start (a neighbouring state's
cavitated set, or this state's from the half grid, prolonged) changes only how many steps it
takes: the solution is the problem's one fixed point, bit for bit.

Outputs are the short films' five integrals (frbfast/film/exact.py) with the same definitions,

    G_n = (3/4) int cos(psi) int_{-1}^{1} pi dzeta dpsi,  G_t likewise with sin(psi),
    J   = int f_full(psi) / H dpsi,  K_n = int f_full sin(psi) / H dpsi,  K_t = -int f_full cos(psi) / H dpsi,

f_full the full-film fraction of the width at psi (:func:`frbfast.builders.free_boundary.full_film_weights`:
the measure of the full-film region on that line, whatever its shape), the peak pressure max(pi) and the pressure-gradient shear
integral Q (:func:`_pressure_gradient_integral`). Each free boundary is placed from the contact's zero
slope: near it w = (kappa/2) s^2, so sqrt(w) is linear in the distance s and its two nearest free values
place the boundary to second order in the grid.

Accuracy (tests/test_reynolds.py): the forces converge at second order (Richardson error 6e-5 at
the default 512 x 64 grid for a thesis inner film), as does Q. The shear integrals J, K_n, K_t
depend on where the free boundary lies, which the discrete solution fixes only to O(h): they
converge irregularly, to about 2e-4 (lam = 0.5) and 5e-3 (lam = 0, eps = 0.8) at the default
grid. The peak pressure is the largest node value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import free_boundary

MAX_ACTIVE_SET_STEPS = 200
# A is symmetric positive definite: SuperLU with a minimum-degree ordering of A + A^T and pivots on
# the diagonal (its symmetric mode) fills about half as much as the default column ordering
SYMMETRIC_LU = {"permc_spec": "MMD_AT_PLUS_A", "diag_pivot_thresh": 0.0, "options": {"SymmetricMode": True}}
DEFAULT_N_PSI = 512
DEFAULT_N_ZETA = 64


@dataclass(frozen=True)
class Grid:
    """The solver's grid: n_psi points over one turn, n_zeta intervals over the half width."""

    n_psi: int = DEFAULT_N_PSI
    n_zeta: int = DEFAULT_N_ZETA
    stretch: float | None = None  # b in psi = xi + b sin(xi); None: chosen from eps

    def refined(self, factor=2):
        """The grid with every spacing divided by factor (for convergence studies)."""
        return Grid(self.n_psi * factor, self.n_zeta * factor, self.stretch)


@dataclass(frozen=True)
class FiniteFilm:
    """One finite-length film solution (dimensionless; see the module docstring)."""

    eps: float
    alpha: float
    lam: float
    length_ratio: float
    psi: np.ndarray  # (n_psi,) rad
    zeta: np.ndarray  # (n_zeta + 1,) from 0 (mid-plane) to 1 (edge)
    pressure: np.ndarray  # (n_psi, n_zeta + 1) pi = (p - p_a) / P0
    full_fraction: np.ndarray  # (n_psi,) full-film fraction of the half width on each psi line (1: no cavitation)
    G_n: float
    G_t: float
    J: float
    K_n: float
    K_t: float
    peak: float  # max pi
    Q: float  # int int H d pi/d psi dpsi dzeta (zeta over -1..1): the pressure-gradient shear
    active_set_steps: int
    cavitated: np.ndarray  # (n_psi, n_zeta) bool, the active set (pi = -lam) at the unknown nodes

    @property
    def integrals(self):
        """(G_n, G_t, J, K_n, K_t), ordered as frbfast.film.exact's."""
        return np.array([self.G_n, self.G_t, self.J, self.K_n, self.K_t])


def default_stretch(eps):
    """b of the psi grid: the spacing near psi = pi shrinks by (1 - b), which follows the width of
    the pressure peak, of order sqrt(1 - eps); b = 0 (uniform) at small eps."""
    return max(0.0, min(0.9, 1.0 - 2.0 * math.sqrt(max(1.0 - eps, 0.0))))


def _check(eps, alpha, lam, length_ratio, grid):
    if not (0.0 <= eps < 1.0):
        raise ValueError(f"eps = {eps!r}: the eccentricity ratio must be in [0, 1)")
    if not math.isfinite(alpha):
        raise ValueError(f"alpha = {alpha!r}: must be a finite angle (rad)")
    if not (lam >= 0.0):
        raise ValueError(f"lam = {lam!r}: the dimensionless cavitation margin must be >= 0 (inf: no cavitation)")
    if not (length_ratio > 0.0 and math.isfinite(length_ratio)):
        raise ValueError(f"length_ratio = {length_ratio!r}: L/D must be finite and > 0")
    if grid.n_psi < 8 or grid.n_zeta < 2:
        raise ValueError(f"grid = {grid!r}: needs n_psi >= 8 and n_zeta >= 2")


def _assemble(eps, alpha, length_ratio, grid, supply_line):
    """Matrix A (-div H^3 grad, times the cell volumes), right-hand side f and the grid."""
    n, m = grid.n_psi, grid.n_zeta
    b = default_stretch(eps) if grid.stretch is None else grid.stretch
    dxi = 2.0 * math.pi / n
    xi = dxi * np.arange(n)
    psi = xi + b * np.sin(xi)
    dpsi = 1.0 + b * np.cos(xi)  # d psi / d xi at the nodes
    xi_f = xi + 0.5 * dxi  # faces j + 1/2
    psi_f = xi_f + b * np.sin(xi_f)
    H_f = 1.0 + eps * np.cos(psi_f)
    a_f = length_ratio**2 * H_f**3 / (1.0 + b * np.cos(xi_f))
    H3 = (1.0 + eps * np.cos(psi)) ** 3
    dz = 1.0 / m
    # unknowns: zeta nodes k = 0 .. m-1 (k = m is the edge, pi = 0); index j * m + k
    h_k = np.full(m, dz)
    h_k[0] = 0.5 * dz  # half cell at the symmetry plane
    J_idx = np.repeat(np.arange(n), m)
    K_idx = np.tile(np.arange(m), n)
    idx = np.arange(n * m)
    rows, cols, vals = [], [], []
    diag = np.zeros(n * m)
    # psi faces (periodic): coefficient a_f h_k / dxi between (j, k) and (j + 1, k)
    c_psi = a_f[J_idx] * h_k[K_idx] / dxi
    nb = ((J_idx + 1) % n) * m + K_idx
    rows += [idx, nb]
    cols += [nb, idx]
    vals += [-c_psi, -c_psi]
    diag += c_psi
    np.add.at(diag, nb, c_psi)
    # zeta faces: coefficient dpsi H^3 dxi / dz between (j, k) and (j, k + 1); k + 1 = m is the edge
    c_z = dpsi[J_idx] * H3[J_idx] * dxi / dz
    inner = K_idx < m - 1
    up = idx + 1
    rows += [idx[inner], up[inner]]
    cols += [up[inner], idx[inner]]
    vals += [-c_z[inner], -c_z[inner]]
    diag += c_z
    np.add.at(diag, up[inner], c_z[inner])
    rows.append(idx)
    cols.append(idx)
    vals.append(diag)
    A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n * m, n * m))
    f = -2.0 * dpsi[J_idx] * np.cos(psi[J_idx] - alpha) * dxi * h_k[K_idx]
    fixed = np.zeros(n * m, dtype=bool)
    if supply_line:
        fixed[J_idx == 0] = True  # pi = 0 along psi = 0 (an axial groove at the widest gap)
    return A, f, fixed, psi, dpsi, dxi


def _solve_lcp(A, f, lam, fixed, active=None):
    """Primal-dual active-set solution of w = pi + lam >= 0, A pi - f >= 0, w (A pi - f) = 0
    (with pi = 0 on the fixed nodes), from the initial active set ``active`` (none by default; a
    neighbouring state's set, a warm start, only shortens the iteration: the fixed point is the
    same). Returns pi, the cavitated mask and the steps taken."""
    N = f.size
    free0 = ~fixed
    A = A.tocsr()
    active = np.zeros(N, dtype=bool) if active is None or not math.isfinite(lam) else active & free0
    steps = 0
    scale = A.diagonal()
    while True:
        inactive = free0 & ~active
        pi = np.zeros(N)
        pi[active] = -lam
        rhs = f - A @ pi
        ii = np.flatnonzero(inactive)
        pi[ii] = spla.splu(A[ii][:, ii].tocsc(), **SYMMETRIC_LU).solve(rhs[ii])
        steps += 1
        if not math.isfinite(lam):
            return pi, active, steps
        mult = A @ pi - f
        mult[~active] = 0.0
        new_active = free0 & ((mult - scale * (pi + lam)) > 0.0)
        if np.array_equal(new_active, active):
            return pi, active, steps
        if steps >= MAX_ACTIVE_SET_STEPS:
            raise RuntimeError(f"the active-set iteration did not settle in {MAX_ACTIVE_SET_STEPS} steps")
        active = new_active


def _prolonged(cav):
    """A cavitated set on the grid with twice the points in psi and zeta from one on the grid (the
    warm start of a solve from the same state's solution on the half grid): the half grid's nodes
    are every other node, and a node between them starts cavitated where its neighbours on the half
    grid all are (the film's edge, beyond the last zeta node, is never cavitated)."""
    n, m = cav.shape
    out = np.zeros((2 * n, 2 * m), dtype=bool)
    out[0::2, 0::2] = cav
    out[1::2, 0::2] = cav & np.roll(cav, -1, axis=0)
    even = out[:, 0::2]
    out[:, 1:-1:2] = even[:, :-1] & even[:, 1:]
    return out


def _pressure_gradient_integral(P, H, m):
    """Q = int int H (d pi / d psi) dpsi dzeta over the film (zeta from -1 to 1), by central
    differences in xi (dpsi = psi' dxi and d/dpsi = (1/psi') d/dxi: psi' cancels) and Simpson in zeta.

    The pressure-gradient (Poiseuille) part of the shear differs between the film's two surfaces by
    h dp/dx; over the film that difference is R C P0 (L/2) Q, and integration by parts (H' =
    -eps sin psi, pi periodic) gives Q = eps int sin(psi) int pi dzeta dpsi = (4/3) eps G_t: the load
    couple e W sin(phi). Computed here from the field, independently of G_t, as a check.
    """
    dpi = 0.5 * (np.roll(P, -1, axis=0) - np.roll(P, 1, axis=0))  # d pi / d xi * dxi
    return float(2.0 * np.sum(H * _simpson(dpi, m)))


def _simpson(P, m):
    """int_0^1 of each row of P (m + 1 equally spaced values) by Simpson's rule (m even), which
    integrates the parabolic profile of the short film exactly; trapezoid if m is odd."""
    if m % 2:
        return (np.sum(P, axis=1) - 0.5 * P[:, 0] - 0.5 * P[:, -1]) / m
    w = np.full(m + 1, 2.0)
    w[1::2] = 4.0
    w[0] = w[-1] = 1.0
    return P @ w / (3.0 * m)


def solve(eps, alpha, lam, length_ratio, grid=Grid(), supply_line=False, warm=None):
    """Solve one finite-length film.

    Parameters
    ----------
    eps : float         eccentricity ratio e / C, in [0, 1)
    alpha : float       rad, direction of the squeeze-and-wedge velocity relative to the displacement
    lam : float         dp_c / P0 (0: cavitation at the edge pressure; inf: no cavitation)
    length_ratio : float  L / D of the film (D = 2 R, R the mean radius)
    grid : Grid
    supply_line : bool  hold pi = 0 along psi = 0 (the widest gap), as Raimondi and Boyd's 360 degree
                        bearing with its axial oil groove there does; False for a floating ring's films
    warm : FiniteFilm, optional  a solution whose cavitated set starts the active-set iteration (fewer
                        steps, the same solution): a neighbouring state's on the same grid, or this
                        state's on the half grid (n_psi / 2 x n_zeta / 2; its set prolonged)

    Returns
    -------
    FiniteFilm
    """
    eps, alpha, lam, length_ratio = float(eps), float(alpha), float(lam), float(length_ratio)
    _check(eps, alpha, lam, length_ratio, grid)
    A, f, fixed, psi, dpsi, dxi = _assemble(eps, alpha, length_ratio, grid, supply_line)
    start = None
    if warm is not None and warm.cavitated.shape == (grid.n_psi, grid.n_zeta):
        start = warm.cavitated.ravel()
    elif warm is not None and tuple(2 * k for k in warm.cavitated.shape) == (grid.n_psi, grid.n_zeta):
        start = _prolonged(warm.cavitated).ravel()
    pi, active, steps = _solve_lcp(A, f, lam, fixed, start)
    n, m = grid.n_psi, grid.n_zeta
    zeta = np.linspace(0.0, 1.0, m + 1)
    P = np.zeros((n, m + 1))
    P[:, :m] = pi.reshape(n, m)
    if math.isfinite(lam):
        full = np.sum(free_boundary.full_film_weights(P + lam, zeta[1] - zeta[0]), axis=1)  # the active nodes hold -lam
    else:
        full = np.ones(n)
    width = 2.0 * _simpson(P, m)  # int_{-1}^{1} pi dzeta
    wq = dpsi * dxi  # d psi weights (periodic)
    H = 1.0 + eps * np.cos(psi)
    return FiniteFilm(
        eps=eps,
        alpha=alpha,
        lam=lam,
        length_ratio=length_ratio,
        psi=psi,
        zeta=zeta,
        pressure=P,
        full_fraction=full,
        G_n=0.75 * float(np.sum(np.cos(psi) * width * wq)),
        G_t=0.75 * float(np.sum(np.sin(psi) * width * wq)),
        J=float(np.sum(full / H * wq)),
        K_n=float(np.sum(full * np.sin(psi) / H * wq)),
        K_t=-float(np.sum(full * np.cos(psi) / H * wq)),
        peak=float(P.max()),
        Q=_pressure_gradient_integral(P, H, m),
        active_set_steps=steps,
        cavitated=active.reshape(n, m),
    )


def richardson(eps, alpha, lam, length_ratio, grid=Grid(), supply_line=False, order=2):
    """The integrals on grid and on grid.refined(), and Richardson's estimate of the error of the
    finer one: (fine - coarse) / (2^order - 1). Returns (fine, error), arrays of five."""
    coarse = solve(eps, alpha, lam, length_ratio, grid, supply_line).integrals
    fine = solve(eps, alpha, lam, length_ratio, grid.refined(), supply_line).integrals
    return fine, (fine - coarse) / (2.0**order - 1.0)


def film_outputs(fp, dx, dy, vx, vy, w_inner, w_outer, grid=Grid()):
    """The physical outputs of one film (the layout of :func:`frbfast.film.dispatch.film_outputs`)
    from this solver, state by state: the reference of ``frbfast.film.evaluate(film_model="finite")``.
    fp is a short film's packed parameters (:func:`frbfast.film.packing.pack_film`, method "exact");
    the states are equal-length 1-D arrays. Returns (n, N_OUT)."""
    from frbfast.film import dispatch, packing

    state = [
        np.ascontiguousarray(a)
        for a in np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, float)) for a in (dx, dy, vx, vy, w_inner, w_outer)))
    ]
    short = dispatch.calls_for(dispatch.method_of(fp)).outputs_batch(
        fp, dispatch.NO_TABLE, dispatch.NO_TABLE, dispatch.FilmMotion(*state)
    )
    res = np.empty_like(short)
    ld = packing.film_length_ratio(fp)
    for i in range(short.shape[0]):
        eps, V, lam, alpha = (short[i, k] for k in (dispatch.O_EPS, dispatch.O_V, dispatch.O_LAM, dispatch.O_ALPHA))
        sol = solve(eps, alpha, lam, ld, grid)
        lowest = lam if sol.cavitated.any() else -float(sol.pressure.min())
        phi = math.atan2(state[1][i], state[0][i])
        dispatch.assemble(
            fp,
            eps,
            math.cos(phi),
            math.sin(phi),
            V,
            alpha,
            lam,
            sol.integrals,
            lowest,
            -sol.peak,
            state[4][i],
            state[5][i],
            res[i],
        )
    return res


def _g(psi, eps, alpha):
    return np.cos(psi - alpha) / (1.0 + eps * np.cos(psi)) ** 3


def short_flux_continuous(eps, alpha, lam):
    """The short-bearing limit of the Swift-Stieber film with a margin (lam > 0), closed form per psi.

    Where g = cos(psi - alpha) / H^3 exceeds lam the profile across the width is not the parabola
    -g (1 - zeta^2) clipped at -lam (frbfast.film.exact's rule, whose slope jumps where the clip
    starts) but the flux-continuous one that meets -lam with zero slope,

        pi = -lam  for |zeta| < zeta_c,   pi = -lam + g (|zeta| - zeta_c)^2  outside,
        zeta_c = 1 - sqrt(lam / g),

    (the curvature 2 g is the Reynolds equation's), so that per psi

        int_{-1}^{1} pi dzeta = -2 lam + (2/3) lam^(3/2) g^(-1/2),   full-film fraction = sqrt(lam / g);

    where g <= lam the film is full, int pi = -(4/3) g. It is the limit L/D -> 0 of :func:`solve`
    at a fixed lam > 0. Integrated over psi by adaptive quadrature with the break points g = lam.

    Returns
    -------
    ndarray (5,) : (G_n, G_t, J, K_n, K_t), defined as in :func:`solve`.
    """
    import scipy.integrate as si
    import scipy.optimize as so

    eps, alpha, lam = float(eps), float(alpha), float(lam)
    _check(eps, alpha, lam, 1.0, Grid())
    grid = np.linspace(-math.pi, math.pi, 2049)
    d = _g(grid, eps, alpha) - lam
    breaks = [
        so.brentq(lambda x: _g(x, eps, alpha) - lam, grid[i], grid[i + 1], xtol=1e-15)
        for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    ]

    def width(psi):
        g = _g(psi, eps, alpha)
        if g <= lam:
            return -(4.0 / 3.0) * g, 1.0
        return -2.0 * lam + (2.0 / 3.0) * lam**1.5 / math.sqrt(g), math.sqrt(lam / g)

    def H(psi):
        return 1.0 + eps * math.cos(psi)

    kernels = [
        lambda x: 0.75 * math.cos(x) * width(x)[0],
        lambda x: 0.75 * math.sin(x) * width(x)[0],
        lambda x: width(x)[1] / H(x),
        lambda x: width(x)[1] * math.sin(x) / H(x),
        lambda x: -width(x)[1] * math.cos(x) / H(x),
    ]
    return np.array(
        [si.quad(k, -math.pi, math.pi, points=breaks or None, limit=400, epsabs=1e-13, epsrel=1e-12)[0] for k in kernels]
    )
