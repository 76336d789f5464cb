"""The model contract: what a model gives the run-up driver, the integrator and the results.

A model is a module of compiled equations of motion with one Python entry point, ``build(case) ->
Model``. The driver (:mod:`frbfast.runup`), the integrator's plan (:mod:`frbfast.integrate.policy`),
the validity guard and the results read a model only through the :class:`Model` record it returns;
nothing probes a module's attributes. :mod:`frbfast.models.registry` maps each kind of case to its
model's builder and to the way a run's store records that case.

The rules (as scipy's ``OdeSolver`` documents its own):

* **State.** ``state_names`` names every state, in order; their units follow the names
  (:func:`frbfast.results.state_unit`). ``layout`` gives, for the first FRB, the state index of each
  of ``x_s, y_s, x_r, y_r, vx_s, vy_s, vx_r, vy_r, w_r`` (:data:`FRB_STATES`), so that results, plots
  and monitors address a state by its name; a rotor's further FRBs by
  ``case.layout_of(k)``. Every run starts from the state 0 (centred, at rest).
* **Compiled functions** (numba, ``cache=True``, nopython), with a flat float parameter vector ``p``
  (``pack_params(film)``) and the packed film table ``tab``
  (:func:`frbfast.results.load_table`):

  - ``rhs(t, y, p, tab, work, dydt)``: dy/dt into ``dydt``; ``work`` is scratch of ``n_work`` floats;
  - ``jac(t, y, f0, steps, p, tab, work, J)``: d(dy/dt)/dy into ``J`` (``steps``: the difference
    steps of the states); with ``jac_writes_rhs`` it also writes dy/dt into ``f0``, equal to
    ``rhs``'s to rounding. The Jacobian only steers the Newton iteration (the solution is the
    right-hand side's), so a thermal model's temperature rows may leave out weak terms it documents
    (the oil flows' dependence on the motion); every other row is the derivative;
  - ``monitor(t, y, p, tab, work, out)``: the margins ``out[:n_margin(p)]`` that must stay positive
    (1 - eps of every film, then a model's own); with room, each film's squeeze-wedge velocity
    direction (2 per film: the literal-thesis shear jumps where it reverses);
  - ``film_outputs_along(t, y, p, tab, k)``: FRB ``k``'s film outputs along a trajectory, (n, 2,
    N_OUT) for its inner and outer film, and the shaft speed (n,) in rad/s.

  ``rhs``, ``jac`` and ``film_outputs_along`` are those of the case's film method
  (:func:`method_code`): each method's are compiled apart, with only that method's film kernel in
  them, so that a run compiles what it needs (a model module makes them per method, once, in a
  function ``compiled(method)``); ``p`` must be packed for the same method.

  They must be deterministic (the same inputs give bit-identical outputs) and must not allocate per
  call in ``rhs`` and ``jac`` where a table serves.
* **Integration.** ``state_atol`` (one absolute tolerance per state, in its unit); ``kinematic_full``
  (leading kinematic rows, y[i]' = y[i + m], that full Newton eliminates); ``kinematic_simplified``
  (those the simplified iteration eliminates as well); ``slow_states`` (trailing states slow enough
  for full Newton to correct them by fixed point, a thermal model's temperatures).
* **Python side.** ``speed_profile(p)`` the packed (3, n_knots) profile (knot times s, w_s rad/s,
  beta rad); ``margin_failure(k, y, p)`` says in words why the model's own margin ``k`` ran out, or
  None for a film's eccentricity (the driver words those); ``thermal_along(t, y, p, tab, k)``, for
  a model with thermal films, FRB ``k``'s thermal outputs (:data:`frbfast.results.THERMAL_QUANTITIES`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ..film import packing

# the states every model names, in this order, for its first FRB (Model.layout)
FRB_STATES = ("x_s", "y_s", "x_r", "y_r", "vx_s", "vy_s", "vx_r", "vy_r", "w_r")


def method_code(case):
    """The films' METHOD_* code of a case (:func:`frbfast.film.packing.method_code`): its film model
    evaluated by its film method. Every film of a run shares it."""
    return packing.method_code(case.options, case.run.film)


@dataclass(frozen=True)
class Model:
    """A model of a run-up case, as its module's ``build(case)`` returns it (module docstring: the
    contract).

    Attributes
    ----------
    name : str                  the model's name, recorded in a run's store ("point_mass", ...)
    case : object               the case the model runs (a rotor spec built into its rotor case)
    state_names : tuple of str  every state, in order
    layout : tuple of int       state index of each of FRB_STATES (the first FRB)
    rhs, jac, monitor, film_outputs_along : numba dispatchers (module docstring)
    n_work : int                scratch floats rhs, jac and monitor need
    state_atol : ndarray        absolute tolerance of each state (its unit)
    jac_writes_rhs : bool       jac also writes dy/dt into f0
    kinematic_full : int        leading kinematic rows full Newton eliminates
    kinematic_simplified : int  leading kinematic rows the simplified iteration eliminates
    slow_states : int           trailing states full Newton corrects by fixed point
    n_frbs : int                floating ring bearings in the model
    thermal : bool              the films' temperatures are states
    pack_params : callable      film method (or None: the case's) -> p
    n_margin : callable         p -> number of margins the monitor writes first
    speed_profile : callable    p -> (3, n_knots) packed speed profile
    margin_failure : callable   (k, y, p) -> str or None
    thermal_along : callable or None
    """

    name: str
    case: Any
    state_names: tuple
    layout: tuple
    rhs: Any
    jac: Any
    monitor: Any
    film_outputs_along: Any
    n_work: int
    state_atol: np.ndarray
    jac_writes_rhs: bool
    kinematic_full: int
    kinematic_simplified: int
    slow_states: int
    n_frbs: int
    thermal: bool
    pack_params: Callable
    n_margin: Callable
    speed_profile: Callable
    margin_failure: Callable = lambda k, y, p: None
    thermal_along: Callable | None = None

    def state_index(self, name):
        """The state index of one of FRB_STATES (the first FRB's) or of any name in state_names."""
        if name in FRB_STATES:
            return self.layout[FRB_STATES.index(name)]
        return self.state_names.index(name)
