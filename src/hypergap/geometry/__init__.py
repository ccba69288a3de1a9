"""Parametric vehicle geometry.

CST building blocks, fuselage, wing, elevons, scramjet flowpath and the mesh
(docs/geometry.md).  Public entry points: :func:`load_vehicle_config`, :func:`build_vehicle`.
"""

from hypergap._lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "config": ("VehicleConfig", "load_vehicle_config", "parse_vehicle_config"),
    "cst": ("CSTCurve", "bernstein_basis", "class_function"),
    "flowpath": ("FlowpathStations",),
    "massprops": ("MassProperties",),
    "vehicle": ("EXCLUDED_TAGS", "Vehicle", "VehicleSummary", "build_vehicle"),
})
