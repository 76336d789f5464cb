"""The Radau IIA 5 method's constants, computed from its Butcher tableau (the stage system's
eigen-decomposition, the embedded error estimate, the dense output), and the integrator's controls."""

import math

import numpy as np

ORDER = 5
NEWTON_MAXITER = 6
NEWTON_MAXITER_FULL = 8
NEWTON_SIMPLIFIED, NEWTON_FULL = 0, 1
USE_JAC_DIFFERENCES, USE_JAC_MODEL, USE_JAC_FUSED = 0, 1, 2  # radau_chunk's use_jac
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
JAC_STAGE = 2  # the Jacobian is taken at this stage's predicted state (c = 1)
JAC_REUSE_RATE = 1e-3  # keep the Jacobian while the Newton contraction rate stays below
CAP_AFTER_FAIL = 0.6  # after a Newton failure, steps are capped at this times the failed step
CAP_GROWTH = 1.1  # and the cap grows by this factor per accepted step


def _method_constants():
    s6 = math.sqrt(6.0)
    A = np.array(
        [
            [(88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225],
            [(296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225],
            [(16 - s6) / 36, (16 + s6) / 36, 1 / 9],
        ]
    )
    c = A.sum(axis=1)
    b = A[2].copy()
    Ai = np.linalg.inv(A)
    ev, V = np.linalg.eig(Ai)
    kr = int(np.argmin(np.abs(ev.imag)))
    kc = int(np.argmax(ev.imag))
    mu_r = ev[kr].real
    mu_c = ev[kc]
    T = np.column_stack([V[:, kr].real, V[:, kc].real, V[:, kc].imag])
    TI = np.linalg.inv(T)
    # embedded order-3 solution with weight gamma0 = 1/mu_r on f(t0, y0)
    g0 = 1.0 / mu_r
    M = np.vstack([np.ones(3), c, c**2])
    b_hat = np.linalg.solve(M, [1 - g0, 0.5, 1 / 3])
    E = mu_r * (b_hat - b) @ Ai
    # collocation polynomial u(theta) = y0 + sum_k Q_k theta^(k+1), Q = VINV Z
    VINV = np.linalg.inv(np.column_stack([c, c**2, c**3]))
    return c, E, mu_r, mu_c, T, TI, VINV, Ai, A


C, E, MU_REAL, MU_COMPLEX, T, TI, VINV, A_INV, A_RK = _method_constants()
# complex block of TI A^-1 T is [[a, b], [-b, a]] with mu_c = a + ib: solved as (a - ib)/h - J
MU_C_SHIFT = complex(MU_COMPLEX.real, -MU_COMPLEX.imag)
