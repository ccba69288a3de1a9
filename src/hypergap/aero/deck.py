"""An aerodynamic deck of a panel mesh over a Mach x alpha grid (``hypergap aero``).

One call of :func:`hypergap.aero.panel_loads` on the broadcast grid (vectorized over the
conditions and panels); the result keeps the coefficients as (n_mach, n_alpha) arrays and the
face pressure coefficients for the VTU output.  Axes and signs are those of
:mod:`hypergap.aero.loads` (body frame x aft, y starboard, z up; Cm positive nose up).

Without a freestream state the deck is inviscid (pressure only).  Given one
(:class:`hypergap.aero.viscous.Freestream`, e.g. ``Freestream.at_altitude(h)``), every
coefficient includes the panel skin friction of :mod:`hypergap.aero.viscous` and the deck gains
the column ``CD_friction`` (the friction part of CD, already included in CD).
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

from hypergap.aero.loads import panel_loads
from hypergap.aero.pressure import PanelMethod
from hypergap.aero.viscous import Freestream, ViscousSettings
from hypergap.mesh.panel_mesh import PanelMesh
from hypergap.mesh.reference import Reference
from hypergap.validation import InputError, check_range, readonly

__all__ = ["DECK_COLUMNS", "VISCOUS_DECK_COLUMNS", "AeroDeck", "compute_deck"]

#: Columns of an inviscid ``deck.csv``, in order.
DECK_COLUMNS: tuple[str, ...] = ("mach", "alpha_deg", "CL", "CD", "Cm", "CX", "CZ", "L_over_D")
#: Columns of a deck with skin friction (a freestream state given): one more, the friction
#: part of CD (included in CD).
VISCOUS_DECK_COLUMNS: tuple[str, ...] = DECK_COLUMNS + ("CD_friction",)


@dataclass(frozen=True)
class AeroDeck:
    """Coefficients over a Mach x alpha grid.

    Attributes
    ----------
    mach : numpy.ndarray, shape (n_mach,)
        Mach numbers [-].
    alpha : numpy.ndarray, shape (n_alpha,)
        Angles of attack [rad].
    CL, CD, Cm, CX, CZ : numpy.ndarray, shape (n_mach, n_alpha)
        Lift, drag, pitching moment (nose up), body-frame x (aft) and z (up) force coefficients.
    cp : numpy.ndarray, shape (n_mach, n_alpha, n_faces)
        Pressure coefficient of every face.
    reference : Reference
        Reference quantities of the coefficients.
    method : PanelMethod
        Surface-pressure method.
    valid : numpy.ndarray of bool, shape (n_mach, n_alpha)
        False where a panel pressure failed (the coefficients there are NaN).
    freestream : Freestream or None
        Static freestream state of the skin friction; ``None``: an inviscid deck.
    viscous : ViscousSettings or None
        Friction options used (``None`` for an inviscid deck).
    CD_friction : numpy.ndarray, shape (n_mach, n_alpha), or None
        Skin-friction part of CD (included in CD); ``None`` for an inviscid deck.
    """

    mach: np.ndarray
    alpha: np.ndarray
    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    CX: np.ndarray
    CZ: np.ndarray
    cp: np.ndarray
    reference: Reference
    method: PanelMethod
    valid: np.ndarray
    freestream: Freestream | None = None
    viscous: ViscousSettings | None = None
    CD_friction: np.ndarray | None = None  # noqa: N815 (the coefficient's name)

    @property
    def has_friction(self) -> bool:
        """True when the coefficients include skin friction."""
        return self.CD_friction is not None

    @property
    def columns(self) -> tuple[str, ...]:
        """Column names of :meth:`rows` and :meth:`csv_text`."""
        return VISCOUS_DECK_COLUMNS if self.has_friction else DECK_COLUMNS

    @property
    def lift_to_drag(self) -> np.ndarray:
        """CL / CD, shape (n_mach, n_alpha) (NaN where CD = 0)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.CD != 0.0, self.CL / np.where(self.CD != 0.0, self.CD, 1.0),
                            np.nan)

    def rows(self) -> list[tuple[float, ...]]:
        """Table rows in :attr:`columns` order, Mach-major."""
        out = []
        ld = self.lift_to_drag
        for i, m in enumerate(self.mach):
            for j, a in enumerate(self.alpha):
                row = (float(m), float(np.degrees(a)), float(self.CL[i, j]),
                       float(self.CD[i, j]), float(self.Cm[i, j]), float(self.CX[i, j]),
                       float(self.CZ[i, j]), float(ld[i, j]))
                if self.has_friction:
                    row += (float(self.CD_friction[i, j]),)
                out.append(row)
        return out

    def csv_text(self) -> str:
        """The deck as CSV (header :attr:`columns`, ``repr``-exact floats)."""
        buf = io.StringIO()
        buf.write(",".join(self.columns) + "\n")
        for row in self.rows():
            buf.write(",".join(repr(v) for v in row) + "\n")
        return buf.getvalue()


def _grid(name: str, values, lo, hi, unit: str, lo_open: bool) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(name, f"{name} must be a non-empty list of numbers, got {values!r}")
    arr = np.asarray(check_range(name, arr, lo, hi, lo_open=lo_open, hi_open=True, unit=unit))
    if np.any(np.diff(arr) <= 0.0):
        raise InputError(name, f"{name} = {arr.tolist()} must be strictly increasing")
    return arr


def compute_deck(
    mesh: PanelMesh,
    reference: Reference,
    mach,
    alpha,
    *,
    gamma: float = 1.4,
    method: PanelMethod | str = PanelMethod.TANGENT_WEDGE_PM,
    freestream: Freestream | None = None,
    viscous: ViscousSettings | None = None,
) -> AeroDeck:
    """Panel-method coefficients of ``mesh`` over the grid ``mach`` x ``alpha``.

    Parameters
    ----------
    mesh : PanelMesh
        Closed, outward-oriented surface in the body frame [m].
    reference : Reference
        Reference area, length and moment point.
    mach : array_like, shape (n_mach,)
        Strictly increasing Mach numbers (> 1).
    alpha : array_like, shape (n_alpha,)
        Strictly increasing angles of attack [rad] in (-pi/2, pi/2).
    gamma : float
        Ratio of specific heats.
    method : PanelMethod or str
        Surface-pressure method of :func:`hypergap.aero.panel_loads`.
    freestream : Freestream, optional
        Static freestream state (one for the whole grid, e.g. ``Freestream.at_altitude(h)``):
        given, skin friction is added (:mod:`hypergap.aero.viscous`: Eckert laminar, van
        Driest II turbulent, per panel from its own edge state); ``None``: inviscid.
    viscous : ViscousSettings, optional
        Friction options (default :class:`ViscousSettings`); only used with ``freestream``.

    Returns
    -------
    AeroDeck
    """
    m = _grid("mach", mach, 1.0, None, "", True)
    a = _grid("alpha", alpha, -np.pi / 2, np.pi / 2, "rad", True)
    if freestream is not None and not isinstance(freestream, Freestream):
        raise InputError("freestream", f"freestream must be a Freestream, got "
                                       f"{type(freestream).__name__}")
    if freestream is not None and np.ndim(freestream.pressure) + np.ndim(
            freestream.temperature) != 0:
        raise InputError("freestream", "freestream must be one state (scalar pressure and "
                                       "temperature) for the whole deck")
    viscous = ViscousSettings() if viscous is None else viscous
    if not isinstance(viscous, ViscousSettings):
        raise InputError("viscous", "viscous must be a ViscousSettings")
    viscid = freestream is not None and viscous.enabled
    res = panel_loads(mesh, m[:, None], a[None, :], gamma=gamma, reference=reference,
                      method=method, return_cp=True,
                      freestream=freestream if viscid else None, viscous=viscous)
    return AeroDeck(
        mach=readonly(m), alpha=readonly(a), CL=res.CL, CD=res.CD, Cm=res.Cm, CX=res.CX,
        CZ=res.CZ, cp=res.cp, reference=reference, method=res.method, valid=res.valid,
        freestream=freestream if viscid else None, viscous=viscous if viscid else None,
        CD_friction=res.CD_friction if viscid else None,
    )
