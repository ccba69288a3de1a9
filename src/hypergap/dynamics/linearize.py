"""Linearization about trim: exact Jacobians as python-control state-space models.

dx' = A dx + B du, y = C dx with A = df/dx, B = df/du from
:func:`hypergap.dynamics.eom.eom_jacobian` (chain rule through the coefficient partials: exact
for polynomial model files; see :mod:`hypergap.dynamics.model` for other coefficient objects).

Two state sets are offered:

* ``StateSet.FLIGHT``: [h, V, alpha, theta, q], the flight-model states;
* ``StateSet.CONTROL``: [V, gamma, h, alpha, q], the control-design set of Liu et al. (2023,
  section 4.2), obtained by the exact similarity transform x_c = T x_f (gamma = theta - alpha):
  A_c = T A T^-1, B_c = T B, C_c = C T^-1.

Outputs are chosen by name among ``h, V, alpha, theta, q, gamma``.
"""

from __future__ import annotations

import enum

import control
import numpy as np

from hypergap._blas import single_blas_threaded
from hypergap.dynamics.eom import eom_jacobian
from hypergap.validation import InputError, as_enum
from hypergap.vocabulary import CONTROL_STATE_NAMES, INPUT_NAMES, STATE_NAMES

__all__ = ["OUTPUT_NAMES", "StateSet", "linearize", "linearize_arrays", "output_matrix",
           "state_transform"]

#: Names accepted as outputs.
OUTPUT_NAMES: tuple[str, ...] = ("h", "V", "alpha", "theta", "q", "gamma")

_FLIGHT_ROWS = {
    "h": (1.0, 0, 0, 0, 0), "V": (0, 1.0, 0, 0, 0), "alpha": (0, 0, 1.0, 0, 0),
    "theta": (0, 0, 0, 1.0, 0), "q": (0, 0, 0, 0, 1.0), "gamma": (0, 0, -1.0, 1.0, 0),
}


class StateSet(enum.Enum):
    """State vector of a linear model."""

    FLIGHT = STATE_NAMES
    CONTROL = CONTROL_STATE_NAMES

    @property
    def names(self) -> tuple[str, ...]:
        """State names in order."""
        return self.value


def state_transform(states: StateSet) -> np.ndarray:
    """T with x_states = T x_flight (5 x 5)."""
    return np.array([_FLIGHT_ROWS[n] for n in StateSet(states).names], dtype=float)


def output_matrix(outputs, states: StateSet = StateSet.FLIGHT) -> np.ndarray:
    """C (n_out x 5) selecting the named outputs from the given state set."""
    outs = tuple(outputs)
    if not outs:
        raise InputError("outputs", "outputs must name at least one of " + str(OUTPUT_NAMES))
    for o in outs:
        if o not in _FLIGHT_ROWS:
            raise InputError("outputs", f"output {o!r} is not one of {list(OUTPUT_NAMES)}")
    c_f = np.array([_FLIGHT_ROWS[o] for o in outs], dtype=float)
    t = state_transform(states)
    return c_f @ np.linalg.inv(t)


@single_blas_threaded
def linearize_arrays(model, x, u, *, states: StateSet = StateSet.FLIGHT, outputs=("V", "h")):
    """A, B, C, D over many operating points (vectorized).

    Parameters
    ----------
    model : FlightModel
    x : array_like
        Operating states [h, V, alpha, theta, q], shape (..., 5).
    u : array_like
        Operating inputs [delta_e, phi], shape (..., 2).
    states : StateSet
    outputs : sequence of str

    Returns
    -------
    A, B, C, D : numpy.ndarray
        Shapes (..., 5, 5), (..., 5, 2), (n_out, 5), (n_out, 2).
    """
    states = as_enum("states", states, StateSet)
    _, jac = eom_jacobian(model, x, u)
    a = jac[..., :5]
    b = jac[..., 5:]
    t = state_transform(states)
    if states is not StateSet.FLIGHT:
        ti = np.linalg.inv(t)
        a = t @ a @ ti
        b = t @ b
    c = output_matrix(outputs, states)
    d = np.zeros((c.shape[0], 2))
    return a, b, c, d


@single_blas_threaded
def linearize(model, trim_point, *, states: StateSet = StateSet.FLIGHT, outputs=("V", "h")
              ) -> control.StateSpace:
    """Linear model about a trim point, with named states, inputs and outputs.

    Parameters
    ----------
    model : FlightModel
    trim_point : TrimPoint
        The operating point (any status; a non-trimmed point gives the Jacobian there).
    states : StateSet
        ``FLIGHT`` ([h, V, alpha, theta, q]) or ``CONTROL`` ([V, gamma, h, alpha, q]).
    outputs : sequence of str
        Output names among ``h, V, alpha, theta, q, gamma``.

    Returns
    -------
    control.StateSpace
        Inputs ``delta_e`` [rad] and ``phi`` [-]; SI units and radians.
    """
    a, b, c, d = linearize_arrays(model, trim_point.state, trim_point.input, states=states,
                                  outputs=outputs)
    return make_statespace(a, b, c, d, states, outputs)


def make_statespace(a, b, c, d, states, outputs, name=None) -> control.StateSpace:
    """Build a named :class:`control.StateSpace` (states, inputs, outputs labelled)."""
    kw = {} if name is None else {"name": name}
    return control.ss(a, b, c, d, states=list(StateSet(states).names),
                      inputs=list(INPUT_NAMES), outputs=list(outputs), **kw)

