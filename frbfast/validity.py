"""Where a run leaves the film model's validity: near contact for too long, or a peak pressure too high.

The films are isoviscous, rigid and smooth (docs/frb-model.md): they hold while the oil film is thicker
than the surfaces' roughness and the pressure too low to raise the oil's viscosity or deform the
surfaces. A run outside that is not a result, so it stops with a :class:`OutsideValidity` naming the
film, the time and the speed, unless the user asks to go on (``outside_validity="warn"``); the run's
record and its summary then carry the warning.

    near contact   eps >= 1 - CONTACT_MARGIN in one film for longer than NEAR_CONTACT_S of simulated
                   time: the minimum film (1 - eps) C is then below a micrometre for the thesis's
                   clearances, the surfaces' roughness (Ra 0.1-0.4 um ground journals)
    peak pressure  above PEAK_PRESSURE_LIMIT_PA: at 200 MPa the Barus law mu = mu_0 exp(alpha p) with a
                   mineral oil's alpha of 1-3e-8 1/Pa raises the viscosity 7 to 400 times, which the
                   isoviscous film does not carry

Checked on the integrator's accepted steps chunk by chunk, in the store's writer thread (the check
overlaps the integration of the next chunk; a run stops at the end of the chunk after the one where
its limit was passed).
"""

from __future__ import annotations

import math
import threading

import numpy as np

CONTACT_MARGIN = 0.01  # a film within 1 % of contact (eps >= 0.99) ...
NEAR_CONTACT_S = 0.01  # ... for longer than this (s, simulated) is outside the model
PEAK_PRESSURE_LIMIT_PA = 2e8  # a peak film pressure above this (Pa) is outside the model
POLICIES = ("stop", "warn")


class Guard:
    """The validity checks of one run: :meth:`check` a chunk's step points (any thread); ``findings``
    lists what was passed, each once, first time first (dicts: kind, film, t_s, rpm, value, message)."""

    def __init__(self, model, p, tab, n_frbs, film_names, rpm_at):
        self._model, self._p, self._tab = model, p, tab
        self._n_frbs = n_frbs
        self._names = film_names  # film_names(k, j): "FRB 1 inner film (shaft in ring)", ...
        self._rpm_at = rpm_at  # rpm_at(t): shaft speed (RPM) at time t
        self._since = {}  # (k, j): time the film entered the near-contact band
        self._seen = set()
        self._lock = threading.Lock()
        self.findings = []

    def check(self, t, y):
        """Check the step points (t (m,), y (m, n_state)) of one chunk, in time order after the last."""
        if len(t) == 0:
            return
        from .film import dispatch

        t = np.ascontiguousarray(t)
        y = np.ascontiguousarray(y)
        for k in range(self._n_frbs):
            films = self._model.film_outputs_along(t, y, self._p, self._tab, k)[0]
            for j in range(films.shape[1]):
                self._contact(k, j, t, films[:, j, dispatch.O_EPS])
                self._pressure(k, j, t, films[:, j, dispatch.O_PMAX])

    def _contact(self, k, j, t, eps):
        near = np.concatenate([[False], eps >= 1.0 - CONTACT_MARGIN, [False]]).astype(np.int8)
        edges = np.flatnonzero(np.diff(near))  # each run of near-contact steps: [start, end)
        carried = self._since.get((k, j))  # a run that began in an earlier chunk
        start = None
        for a, b in zip(edges[::2], edges[1::2]):
            start = carried if (a == 0 and carried is not None) else float(t[a])
            if float(t[b - 1]) - start > NEAR_CONTACT_S:
                self._found(
                    "near_contact",
                    k,
                    j,
                    start,
                    float(np.max(eps[a:b])),
                    f"the {self._names(k, j)} is within {CONTACT_MARGIN:.0%} of contact (eps >= "
                    f"{1 - CONTACT_MARGIN:g}) from t = {start:.6g} s, {self._rpm_at(start):,.0f} RPM, for "
                    f"more than {NEAR_CONTACT_S:g} s: the film model does not hold there (no asperity "
                    "contact, no rub)",
                )
        self._since[(k, j)] = start if near[-2] else None

    def _pressure(self, k, j, t, peak):
        over = np.flatnonzero(peak > PEAK_PRESSURE_LIMIT_PA)
        if over.size:
            i = int(over[0])
            self._found(
                "peak_pressure",
                k,
                j,
                float(t[i]),
                float(peak[i]),
                f"the {self._names(k, j)}'s peak pressure reaches {peak[i] / 1e6:,.1f} MPa at t = "
                f"{t[i]:.6g} s, {self._rpm_at(float(t[i])):,.0f} RPM, above "
                f"{PEAK_PRESSURE_LIMIT_PA / 1e6:g} MPa: the isoviscous rigid film does not hold there "
                "(the oil's viscosity rises with pressure)",
            )

    def _found(self, kind, k, j, t, value, message):
        with self._lock:
            if (kind, k, j) in self._seen:
                return
            self._seen.add((kind, k, j))
            self.findings.append(
                dict(
                    kind=kind,
                    film=self._names(k, j),
                    t_s=t,
                    rpm=self._rpm_at(t),
                    value=value if math.isfinite(value) else None,
                    message=message,
                )
            )

    def first(self):
        """The earliest finding (or None)."""
        with self._lock:
            return min(self.findings, key=lambda f: f["t_s"]) if self.findings else None
