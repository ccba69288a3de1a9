"""Targets and requirements of a run: ``value op required``, met, missed or not evaluated.

Light on purpose (numpy only): ``hypergap run`` prints the requirements of an up-to-date run
from its results.json without loading the stages.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Requirement"]


@dataclass(frozen=True)
class Requirement:
    """One target or requirement of the run: ``value op required`` (``op`` ``"<="`` or
    ``">="``); ``value`` None when its stage did not complete (then not evaluated)."""

    name: str
    value: float | None
    op: str
    required: float
    unit: str = ""

    @property
    def met(self) -> bool | None:
        """True or False; None (not evaluated) without a finite value."""
        if self.value is None or not math.isfinite(self.value):
            return None
        return bool(self.value <= self.required if self.op == "<=" else
                    self.value >= self.required)

    @property
    def status(self) -> str:
        """``"met"``, ``"MISSED"`` or ``"not evaluated"``."""
        return "not evaluated" if self.met is None else ("met" if self.met else "MISSED")

    @classmethod
    def from_dict(cls, entry: dict) -> Requirement:
        """The requirement of a results.json entry (:meth:`to_dict`)."""
        return cls(name=entry["name"], value=entry["value"], op=entry["op"],
                   required=entry["required"], unit=entry.get("unit", ""))

    def to_dict(self) -> dict:
        """The results.json entry (keys name, value, op, required, unit, met)."""
        finite = self.value is not None and math.isfinite(self.value)
        return {"name": self.name, "value": float(self.value) if finite else None,
                "op": self.op, "required": float(self.required), "unit": self.unit,
                "met": self.met}
