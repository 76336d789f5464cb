"""Run-up results: the :class:`RunupResult` of a run and :func:`load`, which reads one back from
its store alone.

A result holds the states at the output times (the integrator's dense output, every ``dt``)
and at its accepted steps. Positions and velocities along the run, the eccentricities [4.3]-[4.5]
and the ring speed ratio [4.6] come from the outputs. The film outputs (forces, peak pressures,
torques: docs/frb-model.md section 6) are computed from the step points: a film force is very sensitive to
the squeeze velocity of a nearly concentric film, and the dense output between steps carries
velocity errors (inside rtol of the velocities) that a film turns into forces the motion never
felt; at the steps the integrator's error control holds. Maxima of film outputs are therefore
over the accepted steps.

Units: SI throughout (m, m/s, rad/s, N, Pa, N m); RPM only in names that say so.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from . import params
from .film import dispatch
from .models import registry
from .models.contract import FRB_STATES
from .store import RunStore, StoreError, fingerprint

STATE_NAMES = FRB_STATES
STATE_UNITS = {"x": "m", "y": "m", "v": "m/s", "w": "rad/s", "t": "rad", "d": "K"}  # dT_*: K above the supply
PM_LAYOUT = tuple(range(len(FRB_STATES)))  # the point mass's: its states are FRB_STATES in order
STAT_NAMES = tuple(
    "steps accepted rejected rhs_evaluations jacobians factorisations newton_failures rhs_jumps status margin_index "
    "jump_steps".split()
)
FILM_QUANTITIES = {  # name -> (unit, meaning)
    "force_n": ("N", "pressure force on the inner body, magnitude"),
    "drag_n": ("N", "shear (drag) force on the inner body, magnitude"),
    "peak_pressure_pa": ("Pa", "highest absolute pressure in the film"),
    "min_pressure_pa": ("Pa", "lowest absolute pressure in the film"),
    "torque_on_ring_nm": ("N m", "shear torque of this film on the ring (about its axis)"),
    "eps": ("1", "eccentricity ratio of the film"),
    "lam": ("1", "dimensionless cavitation margin lambda of the film"),
    "alpha_rad": ("rad", "direction alpha of the film's squeeze-and-wedge velocity against its displacement"),
    "squeeze_wedge_speed_1_s": ("1/s", "speed V of the film's squeeze-and-wedge velocity over its clearance"),
}


THERMAL_QUANTITIES = {  # name -> (unit, meaning, column of point_mass_thermal.thermal_along)
    "temperature_c": ("degC", "mean temperature", 0),
    "mu_pa_s": ("Pa s", "oil viscosity at the film's temperature", 1),
    "power_loss_w": ("W", "viscous power dissipated in the film", 2),
    "oil_flow_m3_s": ("m3/s", "oil flow through the film (side leakage + supply-pressure flow)", 3),
    "heat_to_oil_w": ("W", "heat carried off by the supply oil", 4),
    "clearance_m": ("m", "radial clearance (with thermal growth)", 5),
}


def state_unit(name):
    """Unit of a state component by its name: positions m, velocities m/s, speeds rad/s, angles rad."""
    base = name.split(".")[-1] if name.startswith("v.") else name
    if name.startswith("v."):
        return "rad/s" if base.startswith("t") else "m/s"
    return STATE_UNITS.get(base[0], "1")


def frb_geometries(case):
    """The geometry of every FRB of a case (one for the point mass, one per journal for a rotor)."""
    return [f.geometry for f in case.frbs]


def load_table(case, method, accept_inaccurate=False):
    """The packed film table a run of ``case`` with film ``method`` passes to compiled code (a
    placeholder for the exact and rectangle films; the short table with the films' finite sections
    for finite films: :func:`frbfast.film.packing.run_tables`)."""
    from .film import packing

    return packing.run_tables(frb_geometries(case), case.options, method, accept_inaccurate)


@dataclass
class RunupResult:
    """Outputs of a run-up (SI units; derived quantities of docs/frb-model.md section 6 computed on demand).

    t : (n,) output times (s);  y : (n, n_state) states there (point mass: STATE_NAMES; rotor:
    meta["state_names"]);  t_step, y_step : the same at the integrator's accepted steps;
    meta : the store's record. ``state(name)`` gives one of STATE_NAMES for either model (for a
    rotor, the journal at the FRB). A result pickles (without its film table, loaded again
    where it is used), so it can leave a Dask worker or a notebook.
    """

    case: object
    store: str
    t: np.ndarray
    y: np.ndarray
    meta: dict
    t_step: np.ndarray = field(repr=False, default=None)
    y_step: np.ndarray = field(repr=False, default=None)
    _p: np.ndarray = field(repr=False, default=None)
    layout: tuple = PM_LAYOUT
    model_name: str = "point_mass"
    bearing: int = 0
    _tab: np.ndarray = field(repr=False, default=None)
    _films: tuple = field(repr=False, default=None)
    _thermal: dict = field(repr=False, default=None)  # at -> thermal_along's outputs (computed once each)
    verification: object = field(repr=False, default=None)  # the same run at rtol / 10 (runup(verify=True))

    # ---------------------------------------------------------------- plumbing
    def __getstate__(self):
        d = dict(self.__dict__)
        d["_tab"] = None  # the film table (69 MB) is loaded again where the result is used
        d["_films"] = None
        d["_thermal"] = None
        return d

    @property
    def model(self):
        """The run's :class:`frbfast.models.contract.Model`."""
        return registry.model_for(self.case, self.meta["settings"]["film"])

    @property
    def tab(self):
        if self._tab is None:
            self._tab = load_table(self.case, self.meta["settings"]["film"], accept_inaccurate=True)  # as the run did
        return self._tab

    def at_bearing(self, k):
        """The same run seen at FRB k of a rotor with several (its journal, ring and films)."""
        n = len(self.case.frbs)
        if not 0 <= k < n:
            raise params.ParameterError(f"bearing = {k!r}: the run has FRBs 0 .. {n - 1}")
        lay = self.case.layout_of(k) if n > 1 else self.layout
        if k == self.bearing and lay == self.layout:
            return self  # already seen there: its film and thermal outputs, once computed, serve both
        return replace(self, layout=lay, bearing=k, _films=None, _thermal=None)

    @property
    def geometry(self):
        """The :class:`frbfast.params.FRBGeometry` of the FRB this result is seen at."""
        return self.case.frbs[self.bearing].geometry

    # ---------------------------------------------------------------- states
    def state(self, name, at="outputs"):
        """One of STATE_NAMES along the run (m, m/s, rad/s), at the outputs or at="steps"."""
        y = self.y if at == "outputs" else self.y_step
        return y[:, self.layout[STATE_NAMES.index(name)]]

    def unbalance_angle(self, t):
        """Angle beta (rad) of the unbalance at time t (s)."""
        from .models.point_mass import shaft_speed

        return float(shaft_speed(self.model.speed_profile(self._p), float(t))[2])

    @property
    def status(self):
        return self.meta["status"]

    @property
    def stats(self):
        """Integrator counters by name."""
        return dict(self.meta["stats"])

    def _speeds(self, t):
        from .models.point_mass import shaft_speeds

        return shaft_speeds(np.ascontiguousarray(self.model.speed_profile(self._p)), np.ascontiguousarray(t))

    @property
    def shaft_speed(self):
        """Shaft speed w_s (rad/s) at the output times (from the speed profile)."""
        return self._speeds(self.t)

    @property
    def shaft_speed_rpm(self):
        return self.shaft_speed / params.RPM

    @property
    def step_shaft_speed_rpm(self):
        """Shaft speed (RPM) at the step points (the abscissa of the film outputs)."""
        return self._speeds(self.t_step) / params.RPM

    @property
    def ring_speed(self):
        """Ring speed w_r (rad/s)."""
        return self.state("w_r")

    @property
    def ring_speed_ratio(self):
        """FRSR = w_r / w_s [4.6] (NaN while the shaft stands still)."""
        ws = self.shaft_speed
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = self.ring_speed / ws
        ratio[~(ws > 0)] = np.nan
        return ratio

    @property
    def ring_locked(self):
        """True where the FRB this result is seen at has its ring held against rotation (a semi-floating
        ring bearing, ``ring_rotation = "locked"``)."""
        return self.case.frbs[self.bearing].ring.locked

    @property
    def pin_torque_nm(self):
        """The anti-rotation pin's torque on a locked ring (N m, about +z) at the step points: the
        reaction to the films' shear torques on it, T_pin = -(T_inner film on ring + T_outer film on
        ring), which keeps its spin at zero. ParameterError for a floating ring (no pin)."""
        if not self.ring_locked:
            raise params.ParameterError(
                f'run {self.case.name!r}: the ring floats (ring_rotation = "floating"): '
                "no pin, no pin torque; its spin is the state w_r"
            )
        return -(self.film("inner", "torque_on_ring_nm") + self.film("outer", "torque_on_ring_nm"))

    @property
    def eps_s(self):
        """|e_s| / (C_i + C_o) [4.3]."""
        g = self.geometry
        e = np.hypot(self.state("x_s"), self.state("y_s"))
        e /= g.C_inner + g.C_outer
        return e

    @property
    def eps_r(self):
        """|e_r| / C_o [4.4]."""
        e = np.hypot(self.state("x_r"), self.state("y_r"))
        e /= self.geometry.C_outer
        return e

    @property
    def eps_s_star(self):
        """|e_s - e_r| / C_i [4.5] (the shaft in the ring)."""
        dx = self.state("x_s") - self.state("x_r")
        e = np.hypot(dx, self.state("y_s") - self.state("y_r"), out=dx)
        e /= self.geometry.C_inner
        return e

    def radial_tangential_velocity(self, body="shaft"):
        """(radial, tangential) velocity (m/s) of 'shaft' or 'ring' about the housing centre."""
        return self.velocity(body, "radial"), self.velocity(body, "tangential")

    def velocity(self, body, component):
        """The radial or tangential velocity (m/s) of 'shaft' or 'ring' about the housing centre."""
        params.check_choice("body", body, ("shaft", "ring"))
        params.check_choice("component", component, ("radial", "tangential"))
        b = "s" if body == "shaft" else "r"
        x, yy, vx, vy = (self.state(f"{q}_{b}") for q in ("x", "y", "vx", "vy"))
        num = x * vx + yy * vy if component == "radial" else x * vy - yy * vx
        with np.errstate(invalid="ignore", divide="ignore"):
            num /= np.hypot(x, yy)
        return num

    # ---------------------------------------------------------------- films
    def _film_outputs(self, at="steps"):
        if at == "outputs":  # not cached: the outputs are many (and not what the maxima use)
            return self.model.film_outputs_along(
                np.ascontiguousarray(self.t), np.ascontiguousarray(self.y), self._p, self.tab, self.bearing
            )
        if self._films is None:
            self._films = self.model.film_outputs_along(
                np.ascontiguousarray(self.t_step), np.ascontiguousarray(self.y_step), self._p, self.tab, self.bearing
            )
        return self._films

    def keep_films_drop_table(self):
        """Compute the film outputs at the steps (kept), then let go of the film table (69 MB),
        here and in the verification run: for a process that reads the films and no more."""
        self._film_outputs()
        self._tab = None
        if self.verification is not None:
            self.verification.keep_films_drop_table()
        return self

    def film(self, which, quantity, at="steps"):
        """A film output: which = "inner" or "outer"; quantity one of FILM_QUANTITIES (force_n is
        the pressure force, drag_n the shear force); at the accepted steps (times ``t_step``, the
        default: what the maxima and plots use) or at="outputs" (times ``t``: the dense output,
        whose velocities between steps are not error-controlled; for comparing two runs at the
        same times)."""
        params.check_choice("which", which, ("inner", "outer"))
        params.check_choice("quantity", quantity, tuple(FILM_QUANTITIES))
        params.check_choice("at", at, ("steps", "outputs"))
        res = self._film_outputs(at)[0][:, 0 if which == "inner" else 1]
        if quantity == "force_n":
            return np.hypot(res[:, dispatch.O_FX], res[:, dispatch.O_FY])
        if quantity == "drag_n":
            return np.hypot(res[:, dispatch.O_DX], res[:, dispatch.O_DY])
        cols = {
            "peak_pressure_pa": dispatch.O_PMAX,
            "min_pressure_pa": dispatch.O_PMIN,
            "eps": dispatch.O_EPS,
            "lam": dispatch.O_LAM,
            "alpha_rad": dispatch.O_ALPHA,
            "squeeze_wedge_speed_1_s": dispatch.O_V,
            "torque_on_ring_nm": dispatch.O_TOUT if which == "inner" else dispatch.O_TIN,
        }
        return res[:, cols[quantity]]

    # ---------------------------------------------------------------- thermal films
    @property
    def is_thermal(self):
        """True for a run with thermal films (a case with an oil: docs/frb-model.md section 11)."""
        return self.model_name in ("point_mass_thermal", "rotor_frb_thermal")

    @property
    def thermal_data(self):
        """The :class:`frbfast.thermal_params.ThermalModel` of the FRB this result is seen at (None: isothermal)."""
        return self.case.frbs[self.bearing].thermal

    def _thermal_outputs(self, at):
        """The model's thermal outputs (films (n, 2, n_quantities), ring (n)) at the outputs or the steps, computed
        once for each and kept: a summary, a figure and an export read a dozen columns of them."""
        if not self.is_thermal:
            raise params.ParameterError(f"run {self.case.name!r} is isothermal (its case has no oil): no thermal outputs")
        self._thermal = self._thermal or {}
        if at not in self._thermal:
            t, y = (self.t, self.y) if at == "outputs" else (self.t_step, self.y_step)
            self._thermal[at] = self.model.thermal_along(
                np.ascontiguousarray(t), np.ascontiguousarray(y), self._p, self.tab, self.bearing
            )
        return self._thermal[at]

    def thermal(self, which, quantity, at="outputs"):
        """A thermal output along the run: which = "inner", "outer" or "ring" (temperature_c only);
        quantity one of THERMAL_QUANTITIES; at the outputs (default: the temperatures are states,
        error-controlled there too) or at="steps" (each computed once, then kept)."""
        params.check_choice("which", which, ("inner", "outer", "ring"))
        params.check_choice("quantity", quantity, tuple(THERMAL_QUANTITIES))
        params.check_choice("at", at, ("steps", "outputs"))
        if which == "ring":
            if quantity != "temperature_c":
                raise params.ParameterError(f"quantity = {quantity!r}: the ring has only temperature_c")
            y = self.y if at == "outputs" else self.y_step
            return self._thermal_outputs(at)[1] if y.shape[0] else np.empty(0)
        res = self._thermal_outputs(at)[0][:, 0 if which == "inner" else 1]
        return res[:, THERMAL_QUANTITIES[quantity][2]]

    # ---------------------------------------------------------------- export
    def to_xarray(self, films=True):
        """The run as an ``xarray.Dataset``: every state component by name (CF units), shaft
        speed, ring speed ratio and eccentricities at the outputs; with ``films`` the film
        outputs at the step points (dimension ``step``). Attributes: the store's record."""
        import json

        import xarray as xr

        names = self.meta["state_names"]
        data = {n: (("time",), self.y[:, i], {"units": state_unit(n)}) for i, n in enumerate(names)}
        data["shaft_speed"] = (("time",), self.shaft_speed, {"units": "rad/s", "long_name": "shaft speed"})
        data["ring_speed_ratio"] = (("time",), self.ring_speed_ratio, {"units": "1", "long_name": "w_r / w_s [4.6]"})
        for nm, v, ln in (
            ("eps_s", self.eps_s, "[4.3]"),
            ("eps_r", self.eps_r, "[4.4]"),
            ("eps_s_star", self.eps_s_star, "[4.5]"),
        ):
            data[nm] = (("time",), v, {"units": "1", "long_name": f"eccentricity ratio {ln}"})
        coords = {"time": ("time", self.t, {"units": "s"})}
        if self.is_thermal:
            for which in ("inner", "outer"):
                for q, (unit, meaning, _) in THERMAL_QUANTITIES.items():
                    data[f"{which}_{q}"] = (
                        ("time",),
                        self.thermal(which, q),
                        {"units": unit, "long_name": f"{which} film: {meaning}"},
                    )
            data["ring_temperature_c"] = (
                ("time",),
                self.thermal("ring", "temperature_c"),
                {"units": "degC", "long_name": "ring: mean temperature"},
            )
        if films:
            coords["step_time"] = ("step", self.t_step, {"units": "s"})
            for which in ("inner", "outer"):
                for q, (unit, meaning) in FILM_QUANTITIES.items():
                    data[f"{which}_{q}"] = (
                        ("step",),
                        self.film(which, q),
                        {"units": unit, "long_name": f"{which} film: {meaning}"},
                    )
        attrs = {
            "Conventions": "CF-1.10",
            "frbfast_run": json.dumps(self.meta),
            "case": self.case.name,
            "store": self.store,
            "bearing": self.bearing,
        }
        return xr.Dataset(data, coords=coords, attrs=attrs)


# ------------------------------------------------------------------------------ loading


def case_of_store(meta, path):
    """The case recorded in a store's record (rebuilt from its TOML), or StoreError."""
    from .cases import from_toml

    text = meta.get("case_toml")
    if text is None:
        raise StoreError(
            f"store {str(path)!r}: the run's case ({meta.get('case')!r}, a rotor given as "
            "matrices) is not recorded as TOML; pass it: load(path, case)"
        )
    try:
        return registry.case_from_record(meta.get("case_kind"), from_toml(meta["case"], text))
    except params.ParameterError as exc:
        raise StoreError(f"store {str(path)!r}: {exc}") from None


def load(path, case=None, *, _p=None, _tab=None):
    """Read a run's store (complete or partial) into a :class:`RunupResult`.

    The case is rebuilt from the store's own record (every parameter, as TOML), so a run made
    with overrides reads back as it was made; ``case`` is needed only for a rotor given as
    matrices. Either way the case's packed parameters must match the store's fingerprint.
    Only the rows the record vouches for are read (a store cut off between a resize and its
    next record holds more).
    """
    import os

    if not isinstance(path, (str, os.PathLike)):
        raise StoreError(f"load({path!r}): expected the path of a run's store (run.zarr), not {type(path).__name__}")
    store = RunStore.open(path)
    meta = store.meta
    if case is None:
        case = case_of_store(meta, path)
    model = registry.model_for(case, meta["settings"]["film"])
    case, names = model.case, model.state_names
    if _p is None:
        _p = model.pack_params(meta["settings"]["film"])
    if fingerprint(_p, meta["settings"]) != meta.get("fingerprint"):
        raise StoreError(
            f"store {str(path)!r}: case {case.name!r} is not the case that made this run "
            "(its parameters do not match the store's fingerprint)"
        )
    t, y = store.read()
    ts, ys = store.read_steps()
    if y.shape[1] != len(names):
        raise StoreError(f"store {str(path)!r} has {y.shape[1]} states, case {case.name!r} has {len(names)}")
    if list(meta.get("state_names", names)) != list(names):
        raise StoreError(
            f"store {str(path)!r}: its states are ordered {meta['state_names'][:4]} ..., this frbfast "
            f"orders case {case.name!r}'s {list(names)[:4]} ... (a store written by another version: "
            "read it with that version, or run the case again)"
        )
    return make_result(store, case, t, y, ts, ys, _p, _tab)


def make_result(store, case, t, y, t_step, y_step, p, tab):
    """The :class:`RunupResult` of a store's run with its rows in memory."""
    model = registry.model_for(case)
    rows = dict(case=model.case, store=str(store.path), t=t, y=y, meta=store.meta, t_step=t_step, y_step=y_step)
    return RunupResult(**rows, _p=p, _tab=tab, layout=model.layout, model_name=model.name)
