"""Finite-element rotors: Euler-Bernoulli / Timoshenko shaft elements, disks, supports, assembly,
Craig-Bampton reduction and modal analysis (the Campbell diagram on linearised FRBs is
:func:`frbfast.linear.campbell`).

Degrees of freedom: 4 per node, ``(x, y, rx, ry)``: translations (m) and small rotations (rad)
about the x and y axes, with the shaft axis z. For the bending slopes, ry = dx/dz and
rx = -dy/dz. Each plane is a cubic Hermite beam (Nelson & McVaugh 1976; with shear, Nelson
1980 / Przemieniecki), element length l, Phi = 12 E I / (kappa G A l^2) (0: Euler-Bernoulli):

    K  = E I / ((1 + Phi) l^3) [[12, 6l, -12, 6l], [6l, (4+Phi) l^2, -6l, (2-Phi) l^2], ...]
    Mt = rho A l / (1 + Phi)^2 [[13/35 + 7Phi/10 + Phi^2/3, ...]]       translational (consistent)
    Mr = rho I / ((1 + Phi)^2 l) [[6/5, (1/10 - Phi/2) l, ...]]           rotary inertia
    G  = 2 Mr coupling the planes (polar inertia 2 rho I per length): M q'' + (D + Omega G) q' + K q = F

For a rigid disk (mass m, polar Ip, transverse Id) at a node: m on x, y; Id on rx, ry, and the
gyroscopic moments Mx = Id rx'' + Ip Omega ry', My = Id ry'' - Ip Omega rx' (angular momentum
Ip Omega along z, tilted by the rotations).

A :class:`Rotor` is the assembled, constrained model (matrices over the free DOF, their names,
the bearing DOF, the gravity and unbalance load vectors). It can also be given directly as
matrices (a Jeffcott rotor, or one exported from another FE tool) with :func:`from_matrices`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..params import ParameterError

DOF_NAMES = ("x", "y", "rx", "ry")


# ------------------------------------------------------------------------------ elements


def _plane_matrices(l, E, I, rho, A, phi, rotary=True):
    """(K, Mt, Mr) of one plane of a beam element, DOF (w1, w1', w2, w2') with w' = dw/dz."""
    c = E * I / ((1.0 + phi) * l**3)
    K = c * np.array(
        [
            [12, 6 * l, -12, 6 * l],
            [6 * l, (4 + phi) * l * l, -6 * l, (2 - phi) * l * l],
            [-12, -6 * l, 12, -6 * l],
            [6 * l, (2 - phi) * l * l, -6 * l, (4 + phi) * l * l],
        ],
        float,
    )
    m = rho * A * l / (1.0 + phi) ** 2
    a = 13 / 35 + 7 * phi / 10 + phi**2 / 3
    b = (11 / 210 + 11 * phi / 120 + phi**2 / 24) * l
    cc = 9 / 70 + 3 * phi / 10 + phi**2 / 6
    d = (13 / 420 + 3 * phi / 40 + phi**2 / 24) * l
    e = (1 / 105 + phi / 60 + phi**2 / 120) * l * l
    f = (1 / 140 + phi / 60 + phi**2 / 120) * l * l
    Mt = m * np.array([[a, b, cc, -d], [b, e, d, -f], [cc, d, a, -b], [-d, -f, -b, e]])
    r = rho * I / ((1.0 + phi) ** 2 * l) if rotary else 0.0
    g = (1 / 10 - phi / 2) * l
    h = (2 / 15 + phi / 6 + phi**2 / 3) * l * l
    k = (1 / 30 + phi / 6 - phi**2 / 6) * l * l
    Mr = r * np.array([[6 / 5, g, -6 / 5, g], [g, h, -g, -k], [-6 / 5, -g, 6 / 5, -g], [g, -k, -g, h]])
    return K, Mt, Mr


# plane DOF (w1, w1', w2, w2') -> element DOF (8, node-major x, y, rx, ry):
# x-plane: w = x, w' = ry;  y-plane: w = y, w' = dy/dz = -rx
_XPLANE = (0, 3, 4, 7)
_YPLANE = (1, 2, 5, 6)
_YSIGN = np.array([1.0, -1.0, 1.0, -1.0])


def element_matrices(l, E, I, rho, A, phi=0.0, rotary=True):
    """(K, M, G) of a shaft element, 8 x 8 in DOF (x1, y1, rx1, ry1, x2, y2, rx2, ry2)."""
    Kp, Mt, Mr = _plane_matrices(l, E, I, rho, A, phi, rotary)
    K = np.zeros((8, 8))
    M = np.zeros((8, 8))
    G = np.zeros((8, 8))
    S = np.outer(_YSIGN, _YSIGN)
    ix, iy = np.ix_(_XPLANE, _XPLANE), np.ix_(_YPLANE, _YPLANE)
    K[ix] = Kp
    K[iy] = Kp * S
    M[ix] = Mt + Mr
    M[iy] = (Mt + Mr) * S
    # gyroscopic: polar inertia 2 rho I per length couples the slope fields; with slopes
    # (phi_x, phi_y) = (dx/dz, dy/dz) the plane equations get +Ip Omega phi_y' (x-plane) and
    # -Ip Omega phi_x' (y-plane); phi_y = -rx gives the signs below
    Gp = 2.0 * Mr if rotary else 2.0 * _plane_matrices(l, E, I, rho, A, phi, True)[2]
    G[np.ix_(_XPLANE, _YPLANE)] = Gp * _YSIGN[None, :]
    G[np.ix_(_YPLANE, _XPLANE)] = -(Gp * _YSIGN[:, None])
    return K, M, G


def disk_matrices(m, Ip, Id):
    """(M, G) of a rigid disk, 4 x 4 in the node's DOF (x, y, rx, ry)."""
    M = np.diag([m, m, Id, Id]).astype(float)
    G = np.zeros((4, 4))
    G[2, 3] = Ip  # Mx = Id rx'' + Ip Omega ry'
    G[3, 2] = -Ip  # My = Id ry'' - Ip Omega rx'
    return M, G


# ------------------------------------------------------------------------------ model description


@dataclass(frozen=True)
class Section:
    """A uniform shaft section: length (m), outer and inner radius (m), material, elements."""

    length: float
    r_outer: float
    r_inner: float = 0.0
    density: float = 7800.0
    youngs_modulus: float = 210e9
    poisson: float = 0.3
    n_elements: int = 1


@dataclass(frozen=True)
class Disk:
    """A rigid disk at a node: mass (kg), polar and transverse inertia (kg m^2), unbalance (kg m)
    at the angle ``unbalance_phase`` (rad) ahead of the reference unbalance angle beta: its load
    is u w^2 (cos(beta + phase), sin(beta + phase)) + u w' (sin(beta + phase), -cos(beta + phase))."""

    node: int
    mass: float
    Ip: float = 0.0
    Id: float = 0.0
    unbalance_kgm: float = 0.0
    unbalance_phase: float = 0.0


@dataclass(frozen=True)
class Support:
    """A support at a node: "hinge" (translations fixed), "clamp" (all fixed) or "spring"
    (linear stiffness k (N/m) and damping c (N s/m) on x and y)."""

    node: int
    kind: str = "hinge"
    k: float = 0.0
    c: float = 0.0


@dataclass
class Rotor:
    """An assembled, constrained rotor over its free DOF (SI units).

    M, D, K, G : (n, n) mass, damping, stiffness, gyroscopic (per rad/s of shaft speed) matrices
    dof : names of the free DOF, e.g. "n3.x";  bearings : per FRB the indices (ix, iy) of the
    journal's x and y DOF;  gravity : load vector per unit g along +x (N per m/s^2);
    unbalance_x, unbalance_y : unbalance load vectors (kg m): the load is
    unbalance_x c_x + unbalance_y c_y with c_x = w^2 cos b + w' sin b, c_y = w^2 sin b - w' cos b
    (an unbalance u at phase 0 on a node: u on its x in unbalance_x, u on its y in unbalance_y);
    z : node positions (m);  expansion, full_dof : for a reduced rotor, the physical DOF
    (:meth:`physical`, :meth:`physical_dof`)
    """

    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    G: np.ndarray
    dof: list
    bearings: list
    gravity: np.ndarray
    unbalance_x: np.ndarray
    unbalance_y: np.ndarray
    z: np.ndarray = field(default_factory=lambda: np.zeros(0))
    description: str = ""
    expansion: np.ndarray = None  # (n_full, n): physical DOF = expansion @ q (a reduced rotor), else None
    full_dof: list = None  # names of the physical DOF the expansion gives

    @property
    def n(self):
        return self.M.shape[0]

    def state_matrix(self, speed, K_extra=None, D_extra=None):
        """First-order matrix A of x' = A x, x = (q, q'), at shaft speed (rad/s), optionally with
        added stiffness and damping (e.g. linearised bearings)."""
        K = self.K + (K_extra if K_extra is not None else 0.0)
        D = self.D + speed * self.G + (D_extra if D_extra is not None else 0.0)
        Mi = np.linalg.inv(self.M)
        n = self.n
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ D]])

    def modes(self, speed=0.0, K_extra=None, D_extra=None, n_modes=None):
        """Damped natural frequencies (Hz, > 0), damping ratios, whirl direction ("forward",
        "backward", "" for planar) and mode shapes (complex, over the DOF), sorted by frequency."""
        lam, vec = np.linalg.eig(self.state_matrix(speed, K_extra, D_extra))
        keep = lam.imag > 1e-9 * max(1.0, np.abs(lam).max())
        lam, vec = lam[keep], vec[: self.n, keep]
        order = np.argsort(lam.imag)
        lam, vec = lam[order], vec[:, order]
        freq = lam.imag / (2 * np.pi)
        zeta = -lam.real / np.abs(lam)
        dirs = [self._whirl_direction(vec[:, k]) for k in range(vec.shape[1])]
        if n_modes is not None:
            freq, zeta, vec, dirs = freq[:n_modes], zeta[:n_modes], vec[:, :n_modes], dirs[:n_modes]
        return freq, zeta, dirs, vec

    def _whirl_direction(self, v):
        """Forward if the translational DOF orbit counter-clockwise (x to y) for e^{i w t}, w > 0."""
        ix = [i for i, d in enumerate(self.dof) if d.endswith(".x")]
        iy = [i for i, d in enumerate(self.dof) if d.endswith(".y")]
        if not ix or not iy:
            return ""
        x, y = v[ix], v[iy]
        # Re(x e^{iwt}) + i Re(y e^{iwt}) = a e^{iwt} + b e^{-iwt}: forward |a| = |x + i y| / 2,
        # backward |b| = |x - i y| / 2
        fwd = np.sum(np.abs(x + 1j * y) ** 2)
        bwd = np.sum(np.abs(x - 1j * y) ** 2)
        if abs(fwd - bwd) < 1e-6 * (fwd + bwd):
            return ""
        return "forward" if fwd > bwd else "backward"

    def reduce(self, n_modes):
        """Craig-Bampton reduction: the bearing DOF stay physical (boundary); the others are
        replaced by their static constraint modes and the lowest ``n_modes`` fixed-interface
        normal modes. Returns a new Rotor over (bearing DOF, modal coordinates)."""
        n_modes = int(n_modes)
        b = [i for pair in self.bearings for i in pair]
        inner = [i for i in range(self.n) if i not in b]
        if n_modes < 1 or n_modes > len(inner):
            raise ParameterError(f"n_modes = {n_modes}: allowed 1 .. {len(inner)} (the interior DOF)")
        Kii = self.K[np.ix_(inner, inner)]
        Kib = self.K[np.ix_(inner, b)]
        Mii = self.M[np.ix_(inner, inner)]
        psi = -np.linalg.solve(Kii, Kib)  # constraint modes
        w2, phi = _sym_eig(Kii, Mii)
        phi = phi[:, :n_modes]
        T = np.zeros((self.n, len(b) + n_modes))
        T[b, np.arange(len(b))] = 1.0
        T[np.ix_(inner, range(len(b)))] = psi
        T[np.ix_(inner, range(len(b), len(b) + n_modes))] = phi
        red = lambda A: T.T @ A @ T
        dof = [self.dof[i] for i in b] + [f"mode{k + 1}" for k in range(n_modes)]
        bearings = [(2 * k, 2 * k + 1) for k in range(len(self.bearings))]
        return Rotor(
            M=red(self.M),
            D=red(self.D),
            K=red(self.K),
            G=red(self.G),
            dof=dof,
            bearings=bearings,
            gravity=T.T @ self.gravity,
            unbalance_x=T.T @ self.unbalance_x,
            unbalance_y=T.T @ self.unbalance_y,
            z=self.z,
            description=f"{self.description}, Craig-Bampton with {n_modes} modes",
            expansion=self.physical() @ T,
            full_dof=self.physical_dof(),
        )

    def physical(self):
        """(n_phys, n) matrix giving the physical DOF from this rotor's coordinates (identity if
        the rotor is not reduced)."""
        return np.eye(self.n) if self.expansion is None else self.expansion

    def physical_dof(self):
        """Names of the physical DOF :meth:`physical` gives."""
        return list(self.dof) if self.full_dof is None else list(self.full_dof)


def _sym_eig(K, M):
    """Generalised symmetric eigenproblem K v = w^2 M v, ascending, M-normalised."""
    from scipy.linalg import eigh

    return eigh(K, M)


# ------------------------------------------------------------------------------ assembly


def assemble(
    sections, disks=(), supports=(), bearing_nodes=(), shear=False, rotary_inertia=True, unbalance_kgm=0.0, description=""
):
    """A :class:`Rotor` from shaft sections (left to right), disks, supports and the nodes of
    the FRB journals. ``unbalance_kgm`` is distributed over the shaft by mass (a uniform mass
    eccentricity); disks carry their own. Nodes are numbered from 0 at the left end."""
    if not sections:
        raise ParameterError("sections: need at least one shaft section")
    lengths, props = [], []
    for k, s in enumerate(sections):
        for name, v in (
            ("length", s.length),
            ("r_outer", s.r_outer),
            ("density", s.density),
            ("youngs_modulus", s.youngs_modulus),
        ):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParameterError(f"section {k}: {name} = {v!r}: must be a positive number (SI units)")
        if not (0.0 <= s.r_inner < s.r_outer):
            raise ParameterError(
                f"section {k}: r_inner = {s.r_inner!r} m with r_outer = {s.r_outer!r} m: need 0 <= r_inner < r_outer"
            )
        if not (-1.0 < s.poisson < 0.5):
            raise ParameterError(f"section {k}: poisson = {s.poisson!r}: allowed (-1, 0.5)")
        if int(s.n_elements) < 1:
            raise ParameterError(f"section {k}: n_elements = {s.n_elements!r}: need at least 1")
        for _ in range(int(s.n_elements)):
            lengths.append(s.length / int(s.n_elements))
            props.append(s)
    n_nodes = len(lengths) + 1
    nd = 4 * n_nodes
    K = np.zeros((nd, nd))
    M = np.zeros((nd, nd))
    G = np.zeros((nd, nd))
    D = np.zeros((nd, nd))
    for e, (l, s) in enumerate(zip(lengths, props)):
        A = math.pi * (s.r_outer**2 - s.r_inner**2)
        I = math.pi / 4.0 * (s.r_outer**4 - s.r_inner**4)
        phi = 0.0
        if shear:
            Gm = s.youngs_modulus / (2.0 * (1.0 + s.poisson))
            kap = 6.0 * (1.0 + s.poisson) / (7.0 + 6.0 * s.poisson)  # Cowper, solid circle (used for tubes too)
            phi = 12.0 * s.youngs_modulus * I / (kap * Gm * A * l * l)
        ke, me, ge = element_matrices(l, s.youngs_modulus, I, s.density, A, phi, rotary_inertia)
        sl = slice(4 * e, 4 * e + 8)
        K[sl, sl] += ke
        M[sl, sl] += me
        G[sl, sl] += ge
    rigid_x = np.zeros(nd)
    rigid_x[0::4] = 1.0
    rigid_y = np.zeros(nd)
    rigid_y[1::4] = 1.0
    shaft_mass = float(rigid_x @ M @ rigid_x)
    # uniform mass eccentricity of the shaft: work-equivalent loads M r / m_shaft per unit unbalance
    ux = unbalance_kgm / shaft_mass * (M @ rigid_x)
    uy = unbalance_kgm / shaft_mass * (M @ rigid_y)
    for d in disks:
        _check_node("disk", d.node, n_nodes)
        if not math.isfinite(d.unbalance_phase):
            raise ParameterError(f"disk at node {d.node}: unbalance_phase = {d.unbalance_phase!r}: must be a finite angle (rad)")
        for name, v in (("mass", d.mass), ("Ip", d.Ip), ("Id", d.Id), ("unbalance_kgm", d.unbalance_kgm)):
            if not (math.isfinite(v) and v >= 0):
                raise ParameterError(f"disk at node {d.node}: {name} = {v!r}: must be >= 0 (SI units)")
        md, gd = disk_matrices(d.mass, d.Ip, d.Id)
        sl = slice(4 * d.node, 4 * d.node + 4)
        M[sl, sl] += md
        G[sl, sl] += gd
        # u (cos ph, sin ph) rotated: the x load u cos ph c_x - u sin ph c_y, the y load u sin ph c_x + u cos ph c_y
        # with (c_x, c_y) the loads of a unit unbalance at phase 0 (see Rotor: unbalance_x multiplies c_x)
        cp, sp = math.cos(d.unbalance_phase), math.sin(d.unbalance_phase)
        ux[4 * d.node] += d.unbalance_kgm * cp
        ux[4 * d.node + 1] += d.unbalance_kgm * sp
        uy[4 * d.node] -= d.unbalance_kgm * sp
        uy[4 * d.node + 1] += d.unbalance_kgm * cp
    gravity = M @ rigid_x
    fixed = set()
    for s in supports:
        _check_node("support", s.node, n_nodes)
        if s.kind == "hinge":
            fixed |= {4 * s.node, 4 * s.node + 1}
        elif s.kind == "clamp":
            fixed |= {4 * s.node + j for j in range(4)}
        elif s.kind == "spring":
            if not (s.k >= 0 and s.c >= 0):
                raise ParameterError(f"spring support at node {s.node}: k = {s.k!r}, c = {s.c!r}: must be >= 0")
            for j in (0, 1):
                K[4 * s.node + j, 4 * s.node + j] += s.k
                D[4 * s.node + j, 4 * s.node + j] += s.c
        else:
            raise ParameterError(f"support at node {s.node}: kind = {s.kind!r}: allowed hinge, clamp, spring")
    for b in bearing_nodes:
        _check_node("bearing", b, n_nodes)
        if 4 * b in fixed:
            raise ParameterError(f"bearing at node {b}: that node's translations are fixed by a support")
    free = [i for i in range(nd) if i not in fixed]
    pos = {i: k for k, i in enumerate(free)}
    dof = [f"n{i // 4}.{DOF_NAMES[i % 4]}" for i in free]
    sub = lambda A: A[np.ix_(free, free)]
    z = np.concatenate([[0.0], np.cumsum(lengths)])
    return Rotor(
        M=sub(M),
        D=sub(D),
        K=sub(K),
        G=sub(G),
        dof=dof,
        bearings=[(pos[4 * b], pos[4 * b + 1]) for b in bearing_nodes],
        gravity=gravity[free],
        unbalance_x=ux[free],
        unbalance_y=uy[free],
        z=z,
        description=description or f"{len(lengths)} elements, {n_nodes} nodes",
    )


def _check_node(what, node, n_nodes):
    if not (isinstance(node, (int, np.integer)) and 0 <= node < n_nodes):
        raise ParameterError(f"{what} node = {node!r}: out of range; the shaft has nodes 0 .. {n_nodes - 1}")


def from_matrices(
    M,
    K,
    D=None,
    G=None,
    bearing_dof=None,
    dof=None,
    gravity=None,
    unbalance_x=None,
    unbalance_y=None,
    description="rotor from matrices",
):
    """A :class:`Rotor` given directly as matrices over free DOF, with the bearing DOF named:
    ``bearing_dof`` = [(ix, iy), ...] indices (or DOF names) of each FRB journal's x and y."""
    M = np.asarray(M, float)
    n = M.shape[0]
    for name, A in (("M", M), ("K", K), ("D", D), ("G", G)):
        if A is not None and np.shape(A) != (n, n):
            raise ParameterError(f"{name}: shape {np.shape(A)}, expected ({n}, {n}) like M")
    dof = list(dof) if dof is not None else [f"q{i}" for i in range(n)]
    if len(dof) != n:
        raise ParameterError(f"dof: {len(dof)} names for {n} DOF")
    pairs = []
    for pair in bearing_dof or []:
        idx = []
        for v in pair:
            if isinstance(v, str):
                if v not in dof:
                    raise ParameterError(f"bearing_dof: no DOF named {v!r}")
                v = dof.index(v)
            if not (0 <= int(v) < n):
                raise ParameterError(f"bearing_dof: index {v!r} out of range 0 .. {n - 1}")
            idx.append(int(v))
        pairs.append(tuple(idx))
    if np.any(np.linalg.eigvalsh(0.5 * (M + M.T)) <= 0):
        raise ParameterError("M: must be symmetric positive definite")
    z = np.zeros(n)
    return Rotor(
        M=M,
        K=np.asarray(K, float),
        D=np.zeros((n, n)) if D is None else np.asarray(D, float),
        G=np.zeros((n, n)) if G is None else np.asarray(G, float),
        dof=dof,
        bearings=pairs,
        gravity=z.copy() if gravity is None else np.asarray(gravity, float),
        unbalance_x=z.copy() if unbalance_x is None else np.asarray(unbalance_x, float),
        unbalance_y=z.copy() if unbalance_y is None else np.asarray(unbalance_y, float),
        description=description,
    )
