"""Exact, vectorized gas dynamics of a calorically perfect gas (any gamma > 1, radians).

Submodules, all re-exported here:

- :mod:`~hypergap.gasdynamics.shocks`: normal and weak oblique shocks (closed-form cubic),
  maximum and sonic deflection angles, a fast panel-method Cp kernel;
- :mod:`~hypergap.gasdynamics.expansion`: Prandtl-Meyer function, its inverse for every
  nu < nu_max, expansion fans with the vacuum limit;
- :mod:`~hypergap.gasdynamics.isentropic`: stagnation ratios, area-Mach relation;
- :mod:`~hypergap.gasdynamics.rayleigh`: Rayleigh flow (heat addition, thermal choking);
- :mod:`~hypergap.gasdynamics.newtonian`: Rayleigh pitot Cp_max and modified Newtonian Cp;
- :mod:`~hypergap.gasdynamics.partials`: closed-form dCp/dM, dCp/dtheta of the panel laws.

Every function broadcasts over numpy arrays; scalar arguments give float results.  Invalid
input (NaN, Mach <= 1 for supersonic relations, gamma <= 1, angles out of range) raises
:class:`hypergap.validation.InputError` naming the value and the allowed range.  See
``docs/gasdynamics.md`` for methods, sources and validation results.
"""

from hypergap.gasdynamics.expansion import (
    PrandtlMeyerExpansion,
    inverse_prandtl_meyer,
    max_prandtl_meyer,
    prandtl_meyer,
    prandtl_meyer_expansion,
    prandtl_meyer_pressure_coefficient,
)
from hypergap.gasdynamics.isentropic import (
    IsentropicRatios,
    isentropic_ratios,
    mach_from_area_ratio,
)
from hypergap.gasdynamics.newtonian import (
    modified_newtonian_cp,
    pitot_pressure_coefficient,
    pitot_pressure_ratio,
)
from hypergap.gasdynamics.partials import (
    modified_newtonian_cp_partials,
    oblique_shock_cp_partials,
    prandtl_meyer_cp_partials,
)
from hypergap.gasdynamics.rayleigh import (
    RayleighHeatAddition,
    RayleighRatios,
    rayleigh_heat_addition,
    rayleigh_mach_from_total_temperature_ratio,
    rayleigh_max_heat_addition,
    rayleigh_ratios,
)
from hypergap.gasdynamics.shocks import (
    NormalShock,
    ObliqueShock,
    max_deflection_angle,
    normal_shock,
    oblique_shock,
    oblique_shock_pressure_coefficient,
    shock_angle_residual,
    sonic_deflection_angle,
)

__all__ = [
    "IsentropicRatios",
    "NormalShock",
    "ObliqueShock",
    "PrandtlMeyerExpansion",
    "RayleighHeatAddition",
    "RayleighRatios",
    "inverse_prandtl_meyer",
    "isentropic_ratios",
    "mach_from_area_ratio",
    "max_deflection_angle",
    "max_prandtl_meyer",
    "modified_newtonian_cp",
    "modified_newtonian_cp_partials",
    "normal_shock",
    "oblique_shock",
    "oblique_shock_cp_partials",
    "oblique_shock_pressure_coefficient",
    "pitot_pressure_coefficient",
    "pitot_pressure_ratio",
    "prandtl_meyer",
    "prandtl_meyer_expansion",
    "prandtl_meyer_cp_partials",
    "prandtl_meyer_pressure_coefficient",
    "rayleigh_heat_addition",
    "rayleigh_mach_from_total_temperature_ratio",
    "rayleigh_max_heat_addition",
    "rayleigh_ratios",
    "shock_angle_residual",
    "sonic_deflection_angle",
]
