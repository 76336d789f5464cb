"""A run that leaves the film model's validity stops by name (or goes on and says so)."""

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast import params, validity
from frbfast.cases import load_case
from frbfast.film import dispatch
from frbfast.store import RunStore


class _Films:
    """A model stand-in whose films have the eccentricity and peak pressure given per step."""

    def __init__(self, eps, peak):
        self.eps, self.peak = eps, peak

    def film_outputs_along(self, t, y, p, tab, k=0):
        i = y[:, 0].astype(int)
        out = np.zeros((len(t), 2, dispatch.N_OUT))
        out[:, 0, dispatch.O_EPS] = self.eps[i]
        out[:, 1, dispatch.O_PMAX] = self.peak[i]
        return out, np.zeros(len(t))


def _guard(eps, peak):
    return validity.Guard(_Films(eps, peak), None, None, 1, lambda k, j: ("inner film", "outer film")[j], lambda t: 1000.0 * t)


def _feed(g, t, chunks):
    y = np.arange(len(t), dtype=float)[:, None]
    for a, b in chunks:
        g.check(t[a:b], y[a:b])


@pytest.mark.parametrize(
    "chunks", [[(0, 400)], [(0, 150), (150, 260), (260, 400)], [(0, 1)] + [(i, i + 1) for i in range(1, 400)]]
)
def test_near_contact_counts_its_duration_across_chunks(chunks):
    t = np.linspace(0.0, 0.04, 400)  # steps 1e-4 s apart
    eps = np.full(400, 0.5)
    eps[100:190] = 0.995  # 8.9e-3 s near contact: inside the model
    eps[200:320] = 0.995  # 1.19e-2 s: outside, from t[200]
    g = _guard(eps, np.zeros(400))
    _feed(g, t, chunks)
    assert len(g.findings) == 1
    f = g.first()
    assert f["kind"] == "near_contact" and f["film"] == "inner film" and f["t_s"] == pytest.approx(t[200])
    assert "within 1% of contact" in f["message"] and f"{validity.NEAR_CONTACT_S:g} s" in f["message"]


def test_a_peak_pressure_above_the_limit_is_found_once_at_its_first_step():
    t = np.linspace(0.0, 1.0, 50)
    peak = np.full(50, 1e6)
    peak[[20, 30]] = validity.PEAK_PRESSURE_LIMIT_PA * 1.5
    peak[25] = validity.PEAK_PRESSURE_LIMIT_PA  # at the limit: inside
    g = _guard(np.zeros(50), peak)
    _feed(g, t, [(0, 22), (22, 50)])
    assert [(f["kind"], f["film"], f["t_s"]) for f in g.findings] == [("peak_pressure", "outer film", t[20])]
    assert "300.0 MPa" in g.first()["message"] and "above 200 MPa" in g.first()["message"]


def test_a_run_outside_the_model_stops_by_name_and_keeps_its_partial_results(tmp_path):
    case = load_case("point_mass", {"gravity": 1e9})
    with pytest.raises(ru.RunupError, match=r"outer film \(ring in housing\)'s peak pressure reaches .* above 200 MPa"):
        ru.runup(case, out=tmp_path / "r.zarr", t_end=0.02, progress=False)
    m = RunStore.open(tmp_path / "r.zarr").meta
    assert m["status"] == "failed" and "isoviscous" in m["message"] and m["t_reached"] > 0


def test_going_on_outside_the_model_says_so_in_record_summary_and_warning(tmp_path):
    from frbfast.analysis.summary import analyse
    from frbfast.analysis.summary_text import format_summary

    case = load_case("point_mass", {"gravity": 1e9})
    with pytest.warns(params.AccuracyWarning, match="outside the model's validity"):
        r = ru.runup(case, out=tmp_path / "r.zarr", t_end=0.002, dt=5e-4, progress=False, outside_validity="warn")
    assert r.status == "complete" and r.meta["outside_validity"][0]["kind"] == "peak_pressure"
    s = analyse(r).summary
    assert s["outside_validity"] and "OUTSIDE THE MODEL'S VALIDITY" in format_summary(s)


def test_the_thesis_runup_window_stays_inside_the_model(tmp_path):
    r = ru.runup(load_case("point_mass"), out=tmp_path / "r.zarr", t_end=0.5, progress=False)
    assert r.meta["outside_validity"] == []


def test_a_run_that_would_take_hours_says_so_once_and_why(tmp_path, monkeypatch):
    """Judged at once and against a zero budget (the thresholds patched), the pace check fires after the
    first chunk, once, naming the pace, the projection, the mean step and where the run is."""
    import warnings
    from frbfast import run_stops

    monkeypatch.setattr(run_stops, "SLOW_AFTER_S", 0.0)
    monkeypatch.setattr(run_stops, "SLOW_PROJECTION_S", 0.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ru.runup(load_case("point_mass"), out=tmp_path / "r.zarr", t_end=0.04, chunk=1024, progress=False)
    pace = [w for w in caught if issubclass(w.category, params.PaceWarning)]
    assert len(pace) == 1
    text = str(pace[0].message)
    assert "advances slowly" in text and "h more at this pace" in text and "steps average" in text
    assert "RPM, largest eccentricity" in text and "--resume" in text


def test_the_pace_check_keeps_quiet_within_its_budget(tmp_path):
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ru.runup(load_case("point_mass"), out=tmp_path / "r.zarr", t_end=0.04, chunk=1024, progress=False)
    assert not [w for w in caught if issubclass(w.category, params.PaceWarning)]
