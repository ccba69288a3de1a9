"""Engine model parameters and per-condition status flags of the 1-D scramjet."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from hypergap.atmosphere import GAS_CONSTANT_AIR
from hypergap.validation import InputError, check_range

__all__ = ["CombustionParameters", "EngineFlag", "H2_LOWER_HEATING_VALUE"]

#: Lower heating value of hydrogen at 298 K [J/kg]: 119.96 MJ/kg (NIST Chemistry WebBook
#: standard enthalpy of combustion of H2, -241.83 kJ/mol for water vapour, / 2.01588 g/mol;
#: also Heiser & Pratt, *Hypersonic Airbreathing Propulsion*, AIAA 1994, Table 2.2).
H2_LOWER_HEATING_VALUE = 1.1996e8


class EngineFlag(enum.IntFlag):
    """Status of the engine at one flight condition (bit flags; ``OK`` when none is set).

    ``THERMALLY_CHOKED`` and ``UNSTART`` mark off-design results: the reported numbers are the
    documented fall-backs (performance frozen at the choking limit; zero thrust for an unstarted
    inlet), never NaN.
    """

    OK = 0
    #: The heat release of the requested phi would drive the combustor exit Mach number below 1;
    #: the heat release is limited to ``limiting_phi``.
    THERMALLY_CHOKED = 1
    #: A ramp shock is detached, or the intake contraction exceeds the isentropic limit
    #: (A2 / A1 below A*/A at the inlet Mach number): the inlet unstarts, thrust is set to 0.
    UNSTART = 2
    #: The ramp shocks miss the cowl lip; part of the captured-area flow spills (informative).
    SPILLAGE = 4
    #: The first ramp's flow deflection ``ramp_angles[0] + alpha`` is not positive: the forebody
    #: expands the flow instead of compressing it (treated as an isentropic turn).
    FOREBODY_EXPANSION = 8
    #: phi <= 1e-9: no fuel, specific impulse reported as 0 (informative).
    NO_FUEL = 16


@dataclass(frozen=True)
class CombustionParameters:
    """Thermochemical and model parameters of the scramjet (calorically perfect, two gamma).

    Attributes
    ----------
    fuel_air_stoichiometric : float
        Stoichiometric fuel/air mass ratio f_st [-]; 0.0292 for hydrogen/air
        (2 H2 + O2 + 3.76 N2: 4.032 / 137.3 = 0.0294; Heiser & Pratt 1994 use 0.0291).
    heating_value : float
        Fuel lower heating value H [J/kg]; 1.2e8 (hydrogen, 119.96 MJ/kg, see
        :data:`H2_LOWER_HEATING_VALUE`).
    combustion_efficiency : float
        Share of the fuel's heating value released in the combustor, eta_b in (0, 1] [-].
    gamma_inlet : float
        Ratio of specific heats of the air from the freestream to the combustor entry (the value
        the aero panel method uses) [-].
    gamma_burner : float
        Ratio of specific heats of the gas in the combustor and nozzle [-]; 1.3 by default, a
        mid value for hot combustion products (Heiser & Pratt 1994, section 5.2 use 1.238 for
        the burner with 1.36 for the compression).
    gas_constant : float
        Specific gas constant R of air and products (taken equal) [J/(kg K)]; by default
        the US 1976 value of air, R*/M0 = 8314.32/28.9644 = 287.053
        (:data:`hypergap.atmosphere.GAS_CONSTANT_AIR`).
    combustor_steps : int
        Number of constant-area heat-addition steps of the stepped ("ladder tube") combustor
        between A3 and A4; each is followed by an isentropic area step [-].
    """

    fuel_air_stoichiometric: float = 0.0292
    heating_value: float = 1.2e8
    combustion_efficiency: float = 0.9
    gamma_inlet: float = 1.4
    gamma_burner: float = 1.3
    gas_constant: float = GAS_CONSTANT_AIR
    combustor_steps: int = 4

    def __post_init__(self) -> None:
        check_range("fuel_air_stoichiometric", self.fuel_air_stoichiometric, 0.0, 1.0,
                    lo_open=True)
        check_range("heating_value", self.heating_value, 0.0, None, lo_open=True, unit="J/kg")
        check_range("combustion_efficiency", self.combustion_efficiency, 0.0, 1.0, lo_open=True)
        check_range("gamma_inlet", self.gamma_inlet, 1.0, 5.0 / 3.0, lo_open=True)
        check_range("gamma_burner", self.gamma_burner, 1.0, 5.0 / 3.0, lo_open=True)
        check_range("gas_constant", self.gas_constant, 0.0, None, lo_open=True, unit="J/(kg K)")
        if not isinstance(self.combustor_steps, int) or not 1 <= self.combustor_steps <= 64:
            raise InputError(
                "combustor_steps",
                f"combustor_steps = {self.combustor_steps!r} must be an integer in [1, 64]",
            )

    @property
    def cp_inlet(self) -> float:
        """Specific heat at constant pressure of the inlet air, gamma R/(gamma - 1) [J/(kg K)]."""
        return self.gamma_inlet * self.gas_constant / (self.gamma_inlet - 1.0)

    @property
    def cp_burner(self) -> float:
        """Specific heat at constant pressure in the combustor and nozzle [J/(kg K)]."""
        return self.gamma_burner * self.gas_constant / (self.gamma_burner - 1.0)
