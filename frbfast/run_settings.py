"""A run-up's settings: runup's arguments and the case's defaults, each checked by name, as the run's store
records them (and its fingerprint hashes), with the integrator's plan for the model; the rest of runup's
arguments checked, and the case's tolerance judged."""

from __future__ import annotations

import warnings
from typing import NamedTuple

from . import params, validity
from .integrate import radau
from .integrate.policy import NEWTON_CHOICES, IntegratorPlan, integrator_plan

VERIFY_FACTOR = 10.0  # verify=True reruns at rtol / VERIFY_FACTOR and atol / VERIFY_FACTOR
RTOL_CONVERGED = 1e-2  # above it a run's headline numbers are not converged (runup warns)


class Settings(NamedTuple):
    """A run's checked settings (what its store records and its fingerprint hashes: :meth:`record`) and
    the integrator's plan for its model."""

    film: str
    dt: float
    t_end: float
    rtol: float
    atol: float
    chunk: int
    h_max: float
    h_min: float
    h_jump: float
    newton: str
    newton_tol: float
    plan: IntegratorPlan

    def record(self):
        return dict(
            film=self.film,
            dt=self.dt,
            t_end=self.t_end,
            rtol=self.rtol,
            atol=self.atol,
            chunk=self.chunk,
            h_max=self.h_max,
            h_min=self.h_min,
            h_jump=self.h_jump,
            newton=self.newton,
            newton_tol=self.newton_tol,
        )


def settings_of(model, film, dt, t_end, chunk, h_max, h_min, h_jump, newton, newton_tol):
    """The run's :class:`Settings` from runup's arguments and the case's defaults, each checked by name."""
    case = model.case
    method = params.check_choice("film", film or case.run.film, params.METHODS)
    dt = params.positive("dt", dt if dt is not None else case.run.output_dt, "s")
    t_end = params.positive("t_end", t_end if t_end is not None else case.run.duration, "s")
    if t_end < 2 * dt:
        raise params.ParameterError(
            f"dt = {dt!r} s: a run of t_end = {t_end!r} s needs outputs at least every "
            f"t_end / 2 = {t_end / 2:g} s (at least 3 output times)"
        )
    chunk = params.check_int("chunk", chunk, lo=1)
    h_max = params.positive("h_max", h_max, "s") if h_max is not None else t_end
    h_min = params.positive("h_min", h_min, "s")
    if h_max < h_min:
        raise params.ParameterError(f"h_max = {h_max!r} s: must be at least h_min = {h_min!r} s")
    h_jump = params.check_real("h_jump", h_jump, lo=0.0, lo_open=False, unit="s")
    newton_choice = params.check_choice("newton", newton, NEWTON_CHOICES)
    plan = integrator_plan(model, method, newton_choice, case.options.literal_thesis_rule)
    newton_tol = (
        float(radau.newton_tolerance(case.run.rtol, plan.newton_code))
        if newton_tol is None
        else params.check_real("newton_tol", newton_tol, lo=0.0, hi=1.0)
    )
    return Settings(method, dt, t_end, case.run.rtol, case.run.atol, chunk, h_max, h_min, h_jump, plan.newton, newton_tol, plan)


def check_options(case, s, resume, out, accept_inaccurate_table, verify, outside_validity):
    """The rest of runup's arguments checked by name, and the case's tolerance judged (AccuracyWarning)."""
    if resume and out is None:
        raise params.ParameterError("resume = True needs out = the store of the run to continue")
    params.check_bool("accept_inaccurate_table", accept_inaccurate_table)
    params.check_bool("verify", verify)
    params.check_choice("outside_validity", outside_validity, validity.POLICIES)
    if verify and case.run.rtol / VERIFY_FACTOR < 1e-13:
        raise params.ParameterError(
            f"rtol = {case.run.rtol!r}: verify=True reruns at rtol / {VERIFY_FACTOR:g}, which must be >= 1e-13"
        )
    if s.t_end > params.MAX_PROFILE_S:
        raise params.ParameterError(
            f"t_end = {s.t_end!r} s: allowed <= {params.MAX_PROFILE_S:g} s of simulated time "
            "(a run-up takes seconds; split a longer run)"
        )
    if case.run.rtol > RTOL_CONVERGED:
        warnings.warn(
            f"rtol = {case.run.rtol:g}: above {RTOL_CONVERGED:g} the run's maxima, jump speeds and whirl ratios "
            "are not converged (they move with the tolerance); use the "
            "default rtol, or --verify to see how far they move",
            params.AccuracyWarning,
            stacklevel=4,
        )
