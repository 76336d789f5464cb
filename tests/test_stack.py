"""Stack scratch arrays (frbfast.stack): layout, independence between calls, and that they (and
the fused point-mass Jacobian built on them) allocate nothing on the heap."""

import numpy as np
import pytest
from numba import njit
from numba.core.runtime import rtsys

import frbfast.runup as ru
from frbfast.cases import load_case
from frbfast.film import dispatch
from frbfast.models import point_mass
from frbfast.stack import stack_empty

N = 7


@njit(cache=True, fastmath=False)
def _fill(x):
    a = stack_empty((5, 3))
    b = stack_empty(N)
    for i in range(5):
        for j in range(3):
            a[i, j] = x + 10 * i + j
    for i in range(N):
        b[i] = -x * i
    return a.copy(), b.copy(), a.strides, b.shape[0]


@njit(cache=True, fastmath=False)
def _nested_sums(n):
    # each call's array is its own: an inner call must not overwrite the outer one's
    s = 0.0
    for k in range(n):
        a = stack_empty(4)
        for i in range(4):
            a[i] = k + i
        inner = _fill(float(k))[1]
        s += a[0] + a[3] - (k + 3) - k + inner[1] + k
    return s


_JAC_TABLE = point_mass.compiled(dispatch.METHOD_TABLE)[1]  # the table films' Jacobian


@njit(cache=True, fastmath=False)
def _jacobians(t, Y, p, tab, work, n):
    f = np.empty(9)
    J = np.empty((9, 9))
    steps = np.full(9, 1e-12)
    s = 0.0
    for _ in range(n):
        for i in range(t.size):
            _JAC_TABLE(t[i], Y[i], f, steps, p, tab, work, J)
            s += J[8, 8]
    return s


@pytest.fixture
def nrt_stats():
    from numba.core.runtime import _nrt_python

    _nrt_python.memsys_enable_stats()
    yield lambda: rtsys.get_allocation_stats().alloc
    _nrt_python.memsys_disable_stats()


def test_layout_and_independence():
    a, b, strides, nb = _fill(0.5)
    assert np.array_equal(a, 0.5 + np.add.outer(10 * np.arange(5), np.arange(3)))
    assert np.array_equal(b, -0.5 * np.arange(N)) and nb == N
    assert strides == (24, 8)
    assert _nested_sums(100) == 0.0


def test_non_literal_sizes_are_refused():
    @njit
    def bad(n):
        return stack_empty(n)[0]

    with pytest.raises(Exception, match="stack_empty"):
        bad(3)


def test_no_heap_allocation(nrt_stats, tmp_path):
    _fill(1.0)
    before = nrt_stats()
    _fill(1.0)
    assert nrt_stats() - before == 2  # the two returned copies, nothing else
    before = nrt_stats()
    _nested_sums(1000)
    assert nrt_stats() - before == 2000  # the inner calls' returned copies only
    # the fused point-mass Jacobian on run-up states where the table's spline serves both films
    case = load_case("point_mass")
    r = ru.runup(case, t_end=0.05, dt=1e-3, out=tmp_path / "r", progress=False)
    t, Y = np.ascontiguousarray(r.t[10:]), np.ascontiguousarray(r.y[10:])
    p, tab, work = point_mass.pack_params(case), ru.load_table(case, "table"), np.empty(point_mass.N_WORK)
    counts = []
    for n in (1, 1, 20):  # the same allocations (the call's own) however many calls
        before = nrt_stats()
        _jacobians(t, Y, p, tab, work, n)
        counts.append(nrt_stats() - before)
    assert counts[1] == counts[2] < 10, counts
