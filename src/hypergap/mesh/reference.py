"""Reference quantities for aerodynamic coefficients."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hypergap.validation import InputError, check_range

__all__ = ["Reference"]


@dataclass(frozen=True)
class Reference:
    """Reference area, lengths and moment point of the coefficients.

    Parameters
    ----------
    area : float
        Reference area S [m^2] (> 0).
    length : float
        Reference length for the pitching moment, e.g. the mean aerodynamic chord c [m] (> 0).
    moment_point : (x, y, z)
        Moment reference point in the body frame (x aft, y starboard, z up) [m].
    span : float or None
        Reference length for the rolling and yawing moments b [m] (> 0); ``None`` uses
        ``length``.

    Notes
    -----
    C_F = F / (q S), C_m = M_y / (q S c), C_l = L / (q S b), C_n = N / (q S b).
    """

    area: float
    length: float
    moment_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    span: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "area", check_range("area", self.area, 0.0, None, lo_open=True, unit="m^2")
        )
        object.__setattr__(
            self, "length", check_range("length", self.length, 0.0, None, lo_open=True, unit="m")
        )
        if self.span is not None:
            object.__setattr__(
                self, "span", check_range("span", self.span, 0.0, None, lo_open=True, unit="m")
            )
        mp = np.asarray(self.moment_point, dtype=float)
        if mp.shape != (3,) or not np.all(np.isfinite(mp)):
            raise InputError(
                "moment_point",
                f"moment_point must be 3 finite coordinates (x, y, z) [m], got "
                f"{self.moment_point!r}",
            )
        object.__setattr__(self, "moment_point", tuple(float(v) for v in mp))

    @property
    def lateral_length(self) -> float:
        """Length used for the rolling and yawing moments [m] (``span`` or ``length``)."""
        return self.length if self.span is None else float(self.span)
