"""hypergap._blas: one BLAS thread inside the small-matrix kernels, the caller's count after.

Reference: threadpoolctl's documented ``ThreadpoolController`` semantics (the thread count a
library reports is the one set last); the kernels' results must not depend on it.
"""

import threading

import control
import numpy as np
import pytest
from threadpoolctl import ThreadpoolController

from hypergap import _blas
from hypergap.robust import nu_gap


def _counts() -> list[int]:
    return [int(n) for _, _, n in _blas.blas_libraries()]


@pytest.fixture
def two_threads():
    """BLAS at 2 threads for the test (as with no environment variable on a 2-core machine)."""
    ctl = ThreadpoolController()
    with ctl.limit(limits=2, user_api="blas"):
        yield


def test_blas_libraries_found():
    # numpy's and scipy's BLAS are both loaded by the kernels' imports.
    assert len(_blas.blas_libraries()) >= 1


def test_limit_inside_and_restored_after(two_threads):
    before = _counts()
    seen = []

    @_blas.single_blas_threaded
    def kernel():
        seen.append(_counts())

    kernel()
    assert all(n == 1 for n in seen[0])
    assert _counts() == before


def test_reentrant_and_restored_on_exception(two_threads):
    before = _counts()
    with pytest.raises(RuntimeError, match="boom"):
        with _blas.single_blas_thread():
            with _blas.single_blas_thread():
                assert all(n == 1 for n in _counts())
            # leaving the inner block keeps the limit of the outer one
            assert all(n == 1 for n in _counts())
            raise RuntimeError("boom")
    assert _counts() == before


def test_threads_share_one_counter(two_threads):
    # The BLAS count is process-wide state: the caller's count comes back only when the last
    # thread leaves, and a thread leaving early does not restore it under the other.  (Whether
    # a set_num_threads issued from a non-main thread takes effect is OpenBLAS's business: with
    # scipy-openblas 0.3.31 it does not once the main thread has set a count, so only the
    # restoring logic is asserted here.)
    before = _counts()
    inside = threading.Event()
    release = threading.Event()

    def worker():
        with _blas.single_blas_thread():
            inside.set()
            release.wait(10)

    t = threading.Thread(target=worker)
    t.start()
    assert inside.wait(10)
    with _blas.single_blas_thread():
        assert _blas._depth == 2
    assert _blas._depth == 1  # the worker is still inside: nothing restored yet
    release.set()
    t.join(10)
    assert _blas._depth == 0
    assert _counts() == before


def test_nu_gap_independent_of_thread_setting(two_threads):
    # Vinnicombe (2001) nu-gap of two fixed plants: same value whatever the caller's setting
    # (to rounding: one vs several BLAS threads may sum in a different order).
    rng = np.random.default_rng(3)
    a = rng.standard_normal((6, 6))
    a -= (np.max(np.real(np.linalg.eigvals(a))) + 0.5) * np.eye(6)
    b, c = rng.standard_normal((6, 2)), rng.standard_normal((2, 6))
    P1 = control.ss(a, b, c, np.zeros((2, 2)))
    P2 = control.ss(a + 0.05 * rng.standard_normal((6, 6)), b, c, np.zeros((2, 2)))
    v2 = nu_gap(P1, P2).value
    with ThreadpoolController().limit(limits=1, user_api="blas"):
        v1 = nu_gap(P1, P2).value
    assert v2 == pytest.approx(v1, rel=1e-9)
    assert 0.0 < v1 < 1.0
