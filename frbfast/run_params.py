"""A run's settings (SI units): the prescribed shaft speed and how a run-up is integrated and recorded
(:class:`RunSettings`), whatever its bearing and rotor. Re-exported by :mod:`frbfast.params`, whose
cases carry one."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .checks import ParameterError, check_choice, check_int, check_real, positive

RPM = 2.0 * math.pi / 60.0  # rad/s per RPM
METHODS = ("exact", "table", "rectangle")  # how a run's films are evaluated (docs/films.md)

# --------------------------------------------------------------------------- speed profile

MAX_SHAFT_SPEED_RPM = 1.0e6  # a shaft speed above any bearing's (turbochargers: up to about 350,000 RPM)
MAX_PROFILE_S = 3600.0  # simulated time a speed profile may last (s)


@dataclass(frozen=True)
class SpeedProfile:
    """Prescribed shaft speed: piecewise linear in time through (t_s, w_rad_s) knots.

    Held constant after the last knot. ``angle(t)`` is beta = integral of w dt, beta(0) = 0.
    Build with :meth:`constant`, :meth:`linear` or :meth:`table`.
    """

    t_s: tuple
    w_rad_s: tuple

    def __post_init__(self):
        t = np.asarray(self.t_s, float)
        w = np.asarray(self.w_rad_s, float)
        if t.ndim != 1 or t.size < 1 or t.size != w.size:
            raise ParameterError(f"speed profile: need equal-length time and speed lists, got {t.size} and {w.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
            raise ParameterError("speed profile: times and speeds must be finite numbers")
        if t[0] != 0.0:
            raise ParameterError(f"speed profile: first time = {t[0]!r} s: must be 0")
        if np.any(np.diff(t) <= 0):
            raise ParameterError("speed profile: times must increase strictly")
        if np.any(w < 0):
            raise ParameterError(f"speed profile: speed = {w.min() / RPM:g} RPM ({w.min()!r} rad/s): allowed >= 0")
        if np.any(w > MAX_SHAFT_SPEED_RPM * RPM):
            raise ParameterError(
                f"speed profile: speed = {w.max() / RPM:,.0f} RPM: allowed <= "
                f"{MAX_SHAFT_SPEED_RPM:,.0f} RPM (the fastest turbochargers turn about 350,000 RPM)"
            )
        if t[-1] > MAX_PROFILE_S:
            raise ParameterError(
                f"speed profile: it lasts {t[-1]:,.6g} s (simulated); allowed <= {MAX_PROFILE_S:g} s "
                "(a run-up takes seconds; a slower rate or a longer plateau: split the run)"
            )

    @classmethod
    def constant(cls, w_rad_s):
        return cls((0.0,), (check_real("shaft speed", w_rad_s, unit="rad/s", lo=0.0, lo_open=False),))

    @classmethod
    def linear(cls, w_start_rad_s, w_end_rad_s, accel_rad_s2):
        """Run-up w = w_start + w' t until w_end [2.15]."""
        w0 = check_real("start speed", w_start_rad_s, unit="rad/s", lo=0.0, lo_open=False)
        w1 = check_real("end speed", w_end_rad_s, unit="rad/s", lo=w0)
        a = check_real("run_up_rpm_per_s", accel_rad_s2, unit="rad/s^2", lo=0.0)
        return cls((0.0, (w1 - w0) / a), (w0, w1))

    @classmethod
    def table(cls, t_s, rpm):
        """User table of (t in s, shaft speed in RPM)."""
        return cls(tuple(float(x) for x in t_s), tuple(float(x) * RPM for x in rpm))

    @property
    def t_end(self):
        """Time of the last knot (s)."""
        return float(self.t_s[-1])

    def packed(self):
        """(3, n) array: knot times, speeds, and the angle beta at each knot."""
        t = np.asarray(self.t_s, float)
        w = np.asarray(self.w_rad_s, float)
        beta = np.zeros_like(t)
        beta[1:] = np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))
        return np.vstack([t, w, beta])


@dataclass(frozen=True)
class RunSettings:
    """How a run-up is run, whatever its bearing and rotor: the speed profile, the simulated time, the
    integrator's tolerances, the output interval and the film method. One record for every kind of case
    (a point-mass case's, a rotor case's), its defaults written here once (the case keys' defaults).

    speed : SpeedProfile        the prescribed shaft speed
    t_end : float or None       simulated time (s); None: the end of the speed profile
    rtol : float                the integrator's relative tolerance (1e-13 .. 0.1)
    atol : float                its absolute tolerance (m; a thermal model's temperatures have their own)
    output_dt : float           output interval (s)
    film : str                  how the films are evaluated: "table", "exact" or "rectangle" (METHODS)
    rectangle_points : int      samples of the rectangle rule around each film (film "rectangle")
    """

    speed: SpeedProfile
    t_end: float | None = None
    rtol: float = 1e-3
    atol: float = 1e-10
    output_dt: float = 1e-5
    film: str = "table"
    rectangle_points: int = 100

    def __post_init__(self):
        if not isinstance(self.speed, SpeedProfile):
            raise ParameterError(f"speed = {self.speed!r}: expected a frbfast.params.SpeedProfile")
        if self.t_end is not None:
            positive("t_end", self.t_end, "s")
        check_real("rtol", self.rtol, lo=1e-13, hi=0.1, lo_open=False)
        positive("atol", self.atol, "m")
        positive("output_dt", self.output_dt, "s")
        check_choice("film", self.film, METHODS)
        check_int("rectangle_points", self.rectangle_points, lo=3, hi=100_000)  # more adds nothing but time

    @property
    def duration(self):
        """Simulated time (s): t_end if given, else the end of the speed profile."""
        return self.t_end if self.t_end is not None else self.speed.t_end
