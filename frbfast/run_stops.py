"""Why a run-up stopped, or crawls, in words: the RunupError of a failed step, a film at contact or outside
the model's validity, and the one warning of a run that would need hours more."""

from __future__ import annotations

import math
import time
import warnings

import numpy as np

from . import params
from .integrate import common
from .models import point_mass
from .results import STAT_NAMES

FILMS = ("inner film (shaft in ring)", "outer film (ring in housing)")


class RunupError(RuntimeError):
    """A run-up stopped early; the message names the time, the shaft speed and the films' state.

    Attributes: t (s), rpm, film (name or None), eps (inner, outer), store (path of the partial
    results, readable with :func:`load`).
    """

    def __init__(self, message, *, t, rpm, film, eps, store):
        super().__init__(message)
        self.t, self.rpm, self.film, self.eps, self.store = t, rpm, film, eps, store


def rpm_at(model, p, t):
    return point_mass.shaft_speed(model.speed_profile(p), float(t))[0] / params.RPM


def failure(st, state, y, p, case, store, stats, model, layout):
    # a model's own margins (a thermal film's t_max) say in words why they ran out
    why = model.margin_failure(int(stats[common.S_MARGIN_INDEX]), y, p) if st == common.ST_MARGIN else None
    if why is not None:
        t = float(state[0])
        rpm = rpm_at(model, p, t)
        msg = (
            f"run-up of {case.name!r} stopped at t = {t:.6g} s, shaft speed {rpm:,.0f} RPM: {why}; "
            f"partial results in {str(store.path)!r}"
        )
        return RunupError(msg, t=t, rpm=rpm, film=None, eps=(float("nan"), float("nan")), store=str(store.path))
    frbs = case.frbs
    eps_all = eccentricities(case, layout, y)
    t = float(state[0])
    rpm = rpm_at(model, p, t)
    k = int(stats[common.S_MARGIN_INDEX]) if st == common.ST_MARGIN else int(np.argmax(eps_all))
    b = k // 2
    eps = (eps_all[2 * b], eps_all[2 * b + 1])
    prefix = f"FRB {b + 1} " if len(frbs) > 1 else ""
    film = prefix + FILMS[k % 2]
    k = k % 2
    if st == common.ST_MARGIN:
        why = f"eccentricity reached {eps[k]:.4f} >= 1 (contact; no rub model)"
    else:
        why = {
            common.ST_STEP_UNDERFLOW: "step size underflow",
            common.ST_NONFINITE: "non-finite right-hand side",
            common.ST_MAX_STEPS: "step budget exhausted",
        }.get(st, f"integrator status {st}")
    msg = (
        f"run-up of {case.name!r} stopped at t = {t:.6g} s, shaft speed {rpm:,.0f} RPM: {why}; "
        f"{film} at eps = {eps[k]:.4f} (eps_inner = {eps[0]:.4f}, eps_outer = {eps[1]:.4f}); "
        f"partial results in {str(store.path)!r}"
    )
    return RunupError(msg, t=t, rpm=rpm, film=film, eps=eps, store=str(store.path))


def eccentricities(case, layout, y):
    """[eps_inner, eps_outer] of each FRB in turn at the state y (by the cold clearances)."""
    frbs = case.frbs
    eps = []
    for b, c in enumerate(frbs):
        L = case.layout_of(b) if len(frbs) > 1 else layout
        xs, ys, xr, yr = (y[L[k]] for k in range(4))
        eps += [math.hypot(xs - xr, ys - yr) / c.geometry.C_inner, math.hypot(xr, yr) / c.geometry.C_outer]
    return eps


S_ACCEPTED, S_REJECTED = STAT_NAMES.index("accepted"), STAT_NAMES.index("rejected")  # in the stats array
SLOW_AFTER_S = 60.0  # wall time (s) before a run's pace is judged
SLOW_PROJECTION_S = 3600.0  # a run whose remaining wall time projects beyond this (s) says so, once


class Pace:
    """Says once (a :class:`frbfast.params.PaceWarning`) when a run, judged after SLOW_AFTER_S of wall time,
    would need more than SLOW_PROJECTION_S more at its pace so far, and why it crawls: its mean step, its
    rejected and accepted steps, where it is and how close its films are to contact."""

    def __init__(self, wall0, t0, accepted0):
        self.wall0, self.t0, self.accepted0 = wall0, t0, accepted0
        self.said = False

    def check(self, state, stats, t_end, case, layout, y, rpm_at):
        elapsed = time.perf_counter() - self.wall0
        done = float(state[0]) - self.t0
        if self.said or elapsed < SLOW_AFTER_S or done <= 0.0:
            return
        remaining = (t_end - float(state[0])) * elapsed / done
        if remaining <= SLOW_PROJECTION_S:
            return
        self.said = True
        steps = max(int(stats[S_ACCEPTED]) - self.accepted0, 1)
        eps = eccentricities(case, layout, y)
        warnings.warn(
            f"run-up of {case.name!r} advances slowly: {done:.4g} s simulated in {elapsed:,.0f} s, about "
            f"{remaining / 3600.0:,.1f} h more at this pace; its steps average {done / steps:.2g} s "
            f"({int(stats[S_REJECTED]):,} rejected, {int(stats[S_ACCEPTED]):,} accepted), "
            f"now at t = {float(state[0]):.4g} s, "
            f"{rpm_at(float(state[0])):,.0f} RPM, largest eccentricity {max(eps):.4f}: a film near contact "
            "or a fast whirl forces small steps; Ctrl-C keeps what is done (resume with --resume)",
            params.PaceWarning,
            stacklevel=5,
        )


def outside(finding, state, case, store, model, p):
    t = float(state[0])
    msg = (
        f"run-up of {case.name!r} stopped at t = {t:.6g} s, shaft speed {rpm_at(model, p, t):,.0f} RPM: "
        f'{finding["message"]}; partial results in {str(store.path)!r} (outside_validity="warn", '
        "frbfast runup --outside-validity warn, goes on and says so)"
    )
    return RunupError(
        msg, t=t, rpm=rpm_at(model, p, t), film=finding["film"], eps=(float("nan"), float("nan")), store=str(store.path)
    )
