"""Panel aerodynamics on triangulated surfaces.

Local-inclination surface-pressure methods
(tangent wedge, modified Newtonian, Prandtl-Meyer), skin friction from the panels' edge state
(:func:`flat_plate_skin_friction`, :mod:`hypergap.aero.viscous`) and vectorized load
integration (:func:`panel_loads`, with quasi-steady pitch rate ``q_hat``).  The mesh and
the reference that the API takes (:class:`hypergap.mesh.PanelMesh`,
:class:`hypergap.mesh.Reference`) are imported from :mod:`hypergap.mesh`.  Frame and signs:
docs/architecture.md (x aft, y starboard, z up).
"""

from hypergap.aero.friction import (
    BoundaryLayerRegime,
    flat_plate_skin_friction,
    sutherland_viscosity,
)
from hypergap.aero.friction_sums import friction_coefficients
from hypergap.aero.integration import (
    PanelCoefficients,
    coefficients_from_body_vectors,
    freestream_direction,
    integrate_loads,
    load_weights,
    local_inclination,
)
from hypergap.aero.kernel import (
    ChunkSums,
    FrictionInputs,
    FrictionState,
    PanelGroup,
    RateMethod,
    chunked_loads,
    panel_chunk_loads,
    panel_chunk_rates,
)
from hypergap.aero.loads import PanelLoads, panel_loads
from hypergap.aero.pressure import (
    PanelFlag,
    PanelMethod,
    panel_pressure_coefficients,
    panel_pressure_partials,
)
from hypergap.aero.running_length import RunningLengths, running_lengths
from hypergap.aero.viscous import (
    Freestream,
    ViscousSettings,
    WallTemperatureMode,
    friction_stress,
)

__all__ = [
    "PanelCoefficients",
    "BoundaryLayerRegime",
    "Freestream",
    "ChunkSums",
    "FrictionInputs",
    "FrictionState",
    "PanelGroup",
    "RateMethod",
    "RunningLengths",
    "ViscousSettings",
    "WallTemperatureMode",
    "flat_plate_skin_friction",
    "friction_coefficients",
    "friction_stress",
    "running_lengths",
    "sutherland_viscosity",
    "PanelFlag",
    "PanelLoads",
    "PanelMethod",
    "coefficients_from_body_vectors",
    "freestream_direction",
    "integrate_loads",
    "load_weights",
    "local_inclination",
    "chunked_loads",
    "panel_chunk_loads",
    "panel_chunk_rates",
    "panel_loads",
    "panel_pressure_coefficients",
    "panel_pressure_partials",
]
