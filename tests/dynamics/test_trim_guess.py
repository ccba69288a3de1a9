"""A trim guess of the wrong shape or with non-finite entries is refused by name (issue 12).

Before: ``trim(..., guess=(0.0, 0.2))`` failed inside numpy with a broadcast error.
"""

import math

import pytest

from hypergap.atmosphere import standard_atmosphere
from hypergap.dynamics import trim
from hypergap.dynamics.trim import solve_trim
from hypergap.validation import InputError


def _speed(mach, h):
    return mach * standard_atmosphere(h).speed_of_sound


@pytest.mark.parametrize("guess", [(0.0, 0.2), (0.0, 0.1, 0.5, 0.0), [[0.0, 0.1, 0.5]] * 2,
                                   (0.0, math.nan, 0.5), (0.0, 0.1, math.inf), ("a", 0.1, 0.5),
                                   "0.1"])
def test_bad_guess_names_the_guess(rich_model, guess):
    with pytest.raises(InputError) as info:
        trim(rich_model, _speed(7.0, 26000.0), 26000.0, guess=guess)
    assert info.value.field == "guess"


def test_good_guess_shapes_trim_the_same_point(rich_model):
    # (3,) and (N, 3) are both accepted and reach the unguessed trim (the residual tolerance of
    # the solver, 1e-9 of the weight, bounds the difference in the trim variables well below
    # 1e-6 on this smooth model)
    v, h = _speed(7.0, 26000.0), 26000.0
    ref = trim(rich_model, v, h)
    assert ref.ok
    one = trim(rich_model, v, h, guess=(ref.alpha, ref.delta_e, ref.phi))
    assert one.ok and one.alpha == pytest.approx(ref.alpha, abs=1e-6)
    sol = solve_trim(rich_model, [v, v], [h, h], guess=[(ref.alpha, ref.delta_e, ref.phi)] * 2)
    assert sol.point(1).ok and sol.point(1).phi == pytest.approx(ref.phi, abs=1e-6)
