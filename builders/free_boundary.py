"""Where a finite film is full: the free boundary between its full and its cavitated region, placed below a
grid cell from the contact's zero slope, and the full-film measure of each node's control volume (what the
shear integrals J, K_n, K_t of :mod:`frbfast.builders.reynolds` integrate over), whatever the cavitated
zone's shape. Second order in the grid on a field whose free boundary is known (tests/test_reynolds.py)."""

import numpy as np

SUBSAMPLES = 32  # per direction in each quarter of a grid cell the free boundary crosses (its area)


def level_set(w):
    """A level set of the full-film region on the nodes (w = pi + lam, shape (n_psi, m + 1), the last
    column the edge): sqrt(w) where the film is full; at a cavitated node next to full ones, the linear
    extrapolation of sqrt(w) from the two nearest full nodes along a grid line (near a free boundary
    w = (kappa/2) s^2, the contact's zero slope, so sqrt(w) is linear in the distance s: the zero falls
    where the boundary lies, to second order), the one nearest zero over the four directions; -max sqrt(w)
    at a cavitated node with no full neighbour. The edge keeps sqrt(lam)."""
    n, m1 = w.shape
    m = m1 - 1
    S = np.sqrt(np.maximum(w, 0.0))
    F = w > 0.0
    k = np.arange(m1)

    def neighbours(V, K):
        """(value, known) 1 and 2 steps away in each of the four directions: psi periodic, zeta mirrored at
        the mid-plane (zeta = 0), nothing beyond the edge."""
        out = [
            (np.roll(V, -1, 0), np.roll(K, -1, 0), np.roll(V, -2, 0), np.roll(K, -2, 0)),
            (np.roll(V, 1, 0), np.roll(K, 1, 0), np.roll(V, 2, 0), np.roll(K, 2, 0)),
        ]
        for d in (1, -1):
            k1, k2 = np.abs(k + d), np.abs(k + 2 * d)
            k1c, k2c = np.minimum(k1, m), np.minimum(k2, m)
            out.append((V[:, k1c], K[:, k1c] & (k1 <= m)[None, :], V[:, k2c], K[:, k2c] & (k2 <= m)[None, :]))
        return out

    cands = []
    for s1, f1, s2, f2 in neighbours(S, F):  # next to the full film: from its sqrt(w)
        two = f1 & f2 & (s2 > s1)
        c = np.where(two, np.minimum(2.0 * s1 - s2, -1e-12 * s1), -s1)
        cands.append(np.where(f1, c, -np.inf))
    phi = np.where(F, S, np.max(cands, axis=0))
    for _ in range(2):  # one and two nodes further: the extension's own line
        known = np.isfinite(phi)
        with np.errstate(invalid="ignore"):  # (unknown neighbours: -inf, masked out)
            cands = [np.where(k1 & k2, np.minimum(2.0 * v1 - v2, v1), -np.inf) for v1, k1, v2, k2 in neighbours(phi, known)]
        phi = np.where(known, phi, np.max(cands, axis=0))
    far = -(S.max() if S.max() > 0 else 1.0)
    phi = np.where(np.isfinite(phi), np.minimum(phi, np.where(F, np.inf, -1e-300)), far)
    phi = np.where(F, S, phi)
    phi[:, m] = S[:, m]  # the edge: pi = 0, w = lam
    return phi


def full_film_weights(w, dz):
    """The full-film measure of each node's control volume (shape of w, in zeta units: an interior
    node of a full film dz, the mid-plane's and the edge's dz / 2; a full line sums to 1), for any shape of
    the cavitated zone: the region where the bilinear interpolant of :func:`level_set` is positive,
    whose area is exact in the cells it fills or leaves and sampled SUBSAMPLES^2 times in each quarter
    of a cell the boundary crosses (each quarter belongs to the control volume of its corner node)."""
    phi = level_set(w)
    n, m1 = phi.shape
    m = m1 - 1
    c00, c01 = phi[:, :m], phi[:, 1:]
    c10, c11 = np.roll(phi, -1, 0)[:, :m], np.roll(phi, -1, 0)[:, 1:]  # periodic in psi
    corners = np.stack([c00, c10, c01, c11], axis=-1)  # (n, m, 4)
    frac = np.zeros((n, m, 4))  # full fraction of each cell's four quarters
    frac[np.all(corners > 0.0, axis=-1)] = 1.0
    mixed = np.any(corners > 0.0, axis=-1) & ~np.all(corners > 0.0, axis=-1)
    if np.any(mixed):
        c = corners[mixed]  # (N, 4)
        t = (np.arange(SUBSAMPLES) + 0.5) / (2 * SUBSAMPLES)
        for q, (qa, qb) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):  # quarter at corner q
            u = (0.5 * qa + t)[:, None]
            v = (0.5 * qb + t)[None, :]
            val = (
                c[:, 0, None, None] * (1 - u) * (1 - v)
                + c[:, 1, None, None] * u * (1 - v)
                + c[:, 2, None, None] * (1 - u) * v
                + c[:, 3, None, None] * u * v
            )
            frac[mixed, q] = np.mean(val > 0.0, axis=(1, 2))
    q = 0.25 * dz * frac  # each quarter's full area (in xi-steps x zeta)
    out = np.zeros((n, m1))
    out[:, :m] += q[..., 0]
    out[:, :m] += np.roll(q[..., 1], 1, 0)  # the quarter at corner (j + 1, k) is node j + 1's
    out[:, 1:] += q[..., 2]
    out[:, 1:] += np.roll(q[..., 3], 1, 0)
    return out
