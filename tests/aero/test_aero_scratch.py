"""The friction kernel's scratch pool and the running lengths set once per mesh."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.aero import RunningLengths, running_lengths
from hypergap.aero.primitives import ellipsoid
from hypergap.aero.scratch import FRESH, ScratchPool, current_pool, scratch_scope


def test_pool_hands_back_the_same_buffers_in_stack_order():
    pool = ScratchPool()
    a = pool.empty(100)
    mark = pool.mark()
    b = pool.empty((10, 5))
    pool.release(mark)
    c = pool.empty(50)  # b's buffer again
    assert b.shape == (10, 5) and c.shape == (50,)
    assert np.shares_memory(b, c) and not np.shares_memory(a, c)
    pool.release(0)  # every buffer back
    d = pool.empty(1000)  # a's buffer, grown: a fresh block
    assert d.size == 1000 and not np.shares_memory(a, d)
    assert pool.empty(3, bool).dtype == np.bool_


def test_scope_keeps_one_pool_per_thread_while_open():
    assert current_pool() is FRESH
    with scratch_scope() as outer:
        with scratch_scope() as inner:
            assert inner is outer and current_pool() is outer
        assert current_pool() is outer
    assert current_pool() is FRESH


MESH = ellipsoid((4.0, 1.0, 0.6), 2)


@settings(max_examples=30, deadline=None)
@given(alpha=st.floats(-1.2, 1.2), beta=st.floats(-1.2, 1.2),
       shift=st.tuples(*(st.floats(-50.0, 50.0),) * 3))
def test_running_lengths_of_a_convex_body(alpha, beta, shift):
    # Exact properties of x = d.c - min_v d.r: no centroid of a convex closed body lies
    # upstream of its leading vertex (x >= 0), a rigid translation changes nothing, and the
    # structure set once evaluates as the one-call function (tolerances: round-off of
    # coordinates of order 50 m)
    d = np.array([[np.cos(alpha) * np.cos(beta), -np.sin(beta), np.sin(alpha) * np.cos(beta)]])
    comp = np.zeros(MESH.n_faces, dtype=np.int64)
    x = running_lengths(MESH.vertices, MESH.faces, comp, MESH.centroids, d)
    assert x.min() > -1e-12
    moved = RunningLengths(MESH.vertices + np.array(shift), MESH.faces, comp)(
        MESH.centroids + np.array(shift), d)
    np.testing.assert_allclose(moved, x, atol=1e-11)
    assert x.max() > 0.5  # the body is 8 m long along some direction: not trivially zero
