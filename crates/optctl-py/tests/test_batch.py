"""Batches: every method on (N, n) inputs equals a loop of single calls, bit for bit, in
C or Fortran order, on strided views and other dtypes, on one thread and on several;
float64 inputs are read in place (no copy made)."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import optctl
from conftest import panda_states

METHODS = {
    "rnea": 3,
    "mass_matrix": 1,
    "coriolis": 2,
    "generalized_gravity": 1,
    "mdot": 2,
    "forward_dynamics": 3,
    "regressor": 3,
    "regressor_slotine_li": 4,
    "regressor_paper": 4,
}


def inputs(model, rng, count, k):
    q, qd, qdd = panda_states(model, rng, count)
    return [q, qd, qdd, qdd[:, ::-1].copy()][:k]


def call(model, name, xs):
    f = getattr(model, name)
    return f(*xs, 1.3) if name == "regressor_paper" else f(*xs)


@pytest.fixture(autouse=True)
def restore_threads():
    yield
    optctl.set_num_threads(None)


@pytest.mark.parametrize("name", sorted(METHODS))
def test_batch_equals_loop(panda, rng, name):
    xs = inputs(panda, rng, 70, METHODS[name])
    if name == "forward_dynamics":
        xs[2] = panda.rnea(*xs)
    batch = call(panda, name, xs)
    loop = np.stack([call(panda, name, [x[k] for x in xs]) for k in range(70)])
    assert batch.shape == loop.shape and batch.dtype == np.float64
    assert np.array_equal(batch, loop)
    for threads in (1, 2, 3):
        optctl.set_num_threads(threads)
        assert optctl.get_num_threads() == threads
        assert np.array_equal(call(panda, name, xs), loop)


def test_layouts_and_dtypes(panda, rng):
    q, qd, qdd = panda_states(panda, rng, 40)
    ref = panda.rnea(q, qd, qdd)
    f = [np.asfortranarray(x) for x in (q, qd, qdd)]
    assert all(x.flags["F_CONTIGUOUS"] and not x.flags["C_CONTIGUOUS"] for x in f)
    assert np.array_equal(panda.rnea(*f), ref)
    # Strided views: every other state, and reversed joints of a wider array.
    wide = [np.repeat(x, 2, axis=0) for x in (q, qd, qdd)]
    assert np.array_equal(panda.rnea(*(w[::2] for w in wide)), ref)
    big = np.zeros((40, 14))
    big[:, ::2] = q
    assert np.array_equal(panda.rnea(big[:, ::2], qd, qdd), ref)
    assert np.array_equal(panda.rnea(q[0, ::-1][::-1], qd[0], qdd[0]), ref[0])
    # Other dtypes and sequences are converted.
    q32 = q.astype(np.float32)
    assert np.array_equal(panda.rnea(q32, qd, qdd), panda.rnea(q32.astype(np.float64), qd, qdd))
    assert np.array_equal(panda.rnea(q[0].tolist(), tuple(qd[0]), qdd[0]), ref[0])
    ints = np.arange(7)
    assert np.array_equal(panda.generalized_gravity(ints), panda.generalized_gravity(ints.astype(float)))
    # Non-native byte order.
    assert np.array_equal(panda.rnea(q.astype(">f8"), qd, qdd), ref)
    # An empty batch.
    assert panda.rnea(q[:0], qd[:0], qdd[:0]).shape == (0, 7)
    assert panda.mass_matrix(q[:0]).shape == (0, 7, 7)


def peak_bytes(f) -> int:
    tracemalloc.start()
    tracemalloc.reset_peak()
    f()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak


def test_float64_inputs_are_not_copied(panda, rng):
    """numpy reports its allocations to tracemalloc: with float64 inputs the call
    allocates the output only; with float32 inputs it also holds converted copies."""
    count = 20000
    q, qd, qdd = panda_states(panda, rng, count)
    out_bytes = count * 7 * 8
    panda.rnea(q, qd, qdd)
    peak = peak_bytes(lambda: panda.rnea(q, qd, qdd))
    assert out_bytes <= peak < out_bytes + 64 * 1024
    f = [np.asfortranarray(x) for x in (q, qd, qdd)]
    assert peak_bytes(lambda: panda.rnea(*f)) < out_bytes + 64 * 1024
    q32 = q.astype(np.float32)
    assert peak_bytes(lambda: panda.rnea(q32, qd, qdd)) >= 2 * out_bytes


def test_batch_errors_name_the_state(panda, rng):
    q, qd, qdd = panda_states(panda, rng, 100)
    qd[63, 2] = np.nan
    for threads in (1, 2):
        optctl.set_num_threads(threads)
        with pytest.raises(optctl.ModelError, match=r"qd\[63, 2\] = NaN is not finite"):
            panda.rnea(q, qd, qdd)
    with pytest.raises(optctl.ModelError, match=r"qd has shape \(7,\): expected \(100, 7\)"):
        panda.rnea(q, qd[0], qdd)
    with pytest.raises(ValueError):
        optctl.set_num_threads(0)


def test_batch_releases_the_gil(panda, rng):
    """Two Python threads running batches at once give the same results as one."""
    import threading

    q, qd, qdd = panda_states(panda, rng, 4000)
    ref = panda.regressor(q, qd, qdd)
    out = [None, None]

    def work(i):
        out[i] = panda.regressor(q, qd, qdd)

    ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert all(np.array_equal(o, ref) for o in out)
