"""The figures' data reduction: a curve drawn as its envelope keeps every range's extremes, in order."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from frbfast import plots


def _envelope_one_range_at_a_time(x, v, n_bins):
    """The envelope written out range by range: each range's first smallest and first largest value
    that is not NaN, the earlier first; a range of NaN only, its first point twice."""
    edges = np.linspace(0, x.size, n_bins + 1).astype(int)
    idx = []
    for a, b in zip(edges[:-1], edges[1:]):
        ok = [i for i in range(a, b) if not np.isnan(v[i])]
        if not ok:
            idx += [a, a]
            continue
        lo = min(ok, key=lambda i: (v[i], i))
        hi = min(ok, key=lambda i: (-v[i], i))
        idx += sorted((lo, hi))
    return x[idx], v[idx]


values = hnp.arrays(
    float,
    st.integers(9, 80),
    elements=st.one_of(st.floats(-3.0, 3.0).map(lambda f: round(f, 1)), st.just(np.nan), st.just(np.inf), st.just(-np.inf)),
)


@settings(max_examples=100, deadline=None)
@given(v=values, n_bins=st.integers(1, 4))
def test_the_envelope_keeps_each_ranges_first_extremes_in_order(v, n_bins):
    x = np.arange(v.size) * 0.5
    xe, ve = plots.envelope(x, v, n_bins)
    xr, vr = _envelope_one_range_at_a_time(x, v, n_bins)
    assert np.array_equal(xe, xr) and np.array_equal(ve, vr, equal_nan=True)


def test_a_short_curve_is_drawn_whole_and_a_long_one_keeps_its_peaks():
    x = np.linspace(0.0, 9.0, 900_001)
    v = np.sin(40.0 * x)
    v[123_456] = 5.0  # a single spike
    short_x, short_v = plots.envelope(x[:4000], v[:4000])
    assert np.array_equal(short_x, x[:4000]) and np.array_equal(short_v, v[:4000])
    xe, ve = plots.envelope(x, v)
    assert xe.size == 2 * plots.ENVELOPE_BINS and np.all(np.diff(xe) >= 0.0)
    assert ve.max() == 5.0 and xe[np.argmax(ve)] == x[123_456] and ve.min() == v.min()


def test_a_figure_series_frees_each_figure_as_it_is_written_and_restores_the_collector(tmp_path):
    """Inside report.figure_series the objects alive before it are frozen out of the garbage collector,
    yet the figures written are freed as the series goes on (the one before is collected as the next is
    written: a flat memory), and the collector sees everything again after the block, also after an error
    inside it."""
    import gc
    import weakref

    from matplotlib.figure import Figure

    from frbfast import report

    assert gc.get_freeze_count() == 0
    alive = []
    with report.figure_series():
        assert gc.get_freeze_count() > 0
        with report.figure_series():  # nested: frozen once
            for k in range(3):
                fig = Figure()
                fig.add_subplot().plot([0.0, 1.0], [k, 2.0 * k])
                alive.append(weakref.ref(fig))
                report.save(fig, tmp_path / f"f{k}.png")
                del fig
                assert all(ref() is None for ref in alive[:-1])
        assert gc.get_freeze_count() > 0
    assert gc.get_freeze_count() == 0
    try:
        with report.figure_series():
            raise KeyError("inside")
    except KeyError:
        pass
    assert gc.get_freeze_count() == 0
    assert all((tmp_path / f"f{k}.png").stat().st_size > 1000 for k in range(3))
