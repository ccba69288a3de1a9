"""The full aero-propulsive model (the paper's "original model") built from one vehicle.

``FullModel.evaluate(alpha, delta_e, mach, phi, altitude)`` returns CL, CD, Cm (panel
aerodynamics on the mesh at that elevon deflection, about the CG) and C_T (1-D scramjet), with
the forces and moments, for arrays of flight conditions.  Force model (Liu et al. 2023,
Eq. 13)::

    L = q S CL,  D = q S CD,  T = q S_cap CT,  M_y = q S c Cm + z_T T

Cm is aerodynamic only; the thrust acts along the body x axis (forward) on the thrust line,
z_T = z_CG - z_thrust_line (positive below the CG) so its moment is z_T T (nose up for
positive T): the model file and the flight model never count it twice.

Vectorization: the fixed panels' weights are computed once; the moving (elevon) panels'
normals, areas and centroids are rebuilt per condition from ``Vehicle.deflected_vertices``
(only faces touching a moving vertex), so any delta_e per condition is cheap.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

import numpy as np

from hypergap.aero import (
    FrictionState,
    PanelGroup,
    PanelMethod,
    RateMethod,
    RunningLengths,
    ViscousSettings,
    chunked_loads,
    freestream_direction,
)
from hypergap.aero.scratch import scratch_scope
from hypergap.atmosphere import standard_atmosphere
from hypergap.mesh import Reference
from hypergap.model.elevon import split_moving_panels
from hypergap.model.results import AeroPart, FullModelResult, ModelCurves, RateDerivatives
from hypergap.propulsion import CombustionParameters, scramjet_performance
from hypergap.validation import InputError, check_range
from hypergap.vocabulary import VehicleConstants, dynamic_pressure

__all__ = ["AeroPart", "DEFAULT_RATE_METHOD", "FullModel", "FullModelResult", "INPUT_LIMITS",
           "ModelCurves", "Q_HAT_STEP", "RateDerivatives", "RateMethod"]

#: Accepted ranges of the conditions (SI, rad).
ALPHA_LIMIT = np.pi / 6.0
DELTA_E_LIMIT = np.pi / 6.0
MACH_RANGE = (1.5, 25.0)
PHI_RANGE = (0.0, 10.0)
ALTITUDE_RANGE = (0.0, 86000.0)
#: The same ranges by variable (the order of :data:`hypergap.vocabulary.VARIABLES`), read-only:
#: what a flight model's finite-difference stencil may not leave (``FlightModel.from_full_model``).
INPUT_LIMITS: Mapping[str, tuple[float, float]] = MappingProxyType({
    "alpha": (-ALPHA_LIMIT, ALPHA_LIMIT), "delta_e": (-DELTA_E_LIMIT, DELTA_E_LIMIT),
    "mach": MACH_RANGE, "phi": PHI_RANGE, "altitude": ALTITUDE_RANGE,
})

#: condition x panel elements per chunk (bounds temporaries to a few tens of MiB)
_CHUNK = 1 << 17
#: Step in q_hat of the one-sided difference for CL_q, Cm_q [-].  Measured on the default
#: vehicle (docs/pitch-damping.md): truncation about 2e-6 relative against a 1e-6 step where the
#: loads are smooth in q_hat; a panel changing branch within the step (a kink) makes the
#: result that secant.  Round-off eps |C| / step ~ 1e-13.  q_hat in flight is ~ 1e-4..1e-3.
Q_HAT_STEP = 1e-4
#: How :class:`FullModel` computes CL_q, Cm_q unless told otherwise (the pipeline's models;
#: part of the database cache key, :func:`hypergap.pipeline.surrogate_stage.vehicle_hash`).
DEFAULT_RATE_METHOD = RateMethod.ANALYTIC


class FullModel:
    """Panel aerodynamics plus 1-D scramjet of one vehicle.

    Parameters
    ----------
    vehicle : hypergap.geometry.Vehicle
        Built vehicle (mesh, elevon kinematics, flowpath, mass properties, reference).
    combustion : CombustionParameters, optional
        Engine parameters (default hydrogen, eta_b = 0.9).
    method : PanelMethod or str
        Surface-pressure method (default tangent wedge + Prandtl-Meyer).
    gamma : float
        Ratio of specific heats of the panel method [-].
    viscous : ViscousSettings, optional
        Skin-friction options; default: the vehicle file's ``[viscous]`` table
        (``vehicle.config.viscous``), or the :class:`ViscousSettings` defaults.
    rate_method : RateMethod or str
        How CL_q, Cm_q are computed (``rates=True``): ``analytic`` (default, the closed-form
        q_hat derivative of the panel pressures from the same pass) or ``difference`` (the
        one-sided difference with step :data:`Q_HAT_STEP`, a second rotating-panel pass; the
        reference).

    Notes
    -----
    Panel pressures: :mod:`hypergap.aero` (tangent wedge / Prandtl-Meyer, Anderson,
    *Hypersonic and High-Temperature Gas Dynamics*, 2006, ch. 3); thrust:
    :mod:`hypergap.propulsion`.  Faces tagged as the inlet-capture and nozzle-exit planes are
    excluded by ``vehicle.integration_mask`` (the engine owns the flow between them).
    """

    def __init__(
        self,
        vehicle,
        *,
        combustion: CombustionParameters | None = None,
        method: PanelMethod | str = PanelMethod.TANGENT_WEDGE_PM,
        gamma: float = 1.4,
        viscous: ViscousSettings | None = None,
        rate_method: RateMethod | str = DEFAULT_RATE_METHOD,
    ) -> None:
        self.vehicle = vehicle
        self.combustion = CombustionParameters() if combustion is None else combustion
        self.method = PanelMethod.coerce(method)
        self.rate_method = RateMethod.coerce(rate_method)
        self.gamma = float(check_range("gamma", gamma, 1.0, 3.0, lo_open=True))
        if viscous is None:
            cfg = getattr(getattr(vehicle, "config", None), "viscous", None)
            viscous = ViscousSettings() if cfg is None else ViscousSettings(
                enabled=cfg.enabled, transition_reynolds=cfg.transition_reynolds,
                wall_mode=cfg.wall_mode, wall_temperature=cfg.wall_temperature,
                emissivity=cfg.emissivity)
        if not isinstance(viscous, ViscousSettings):
            raise InputError("viscous", "viscous must be a ViscousSettings")
        self.viscous = viscous
        mesh = vehicle.mesh(0.0)
        self.mesh = mesh
        # running-length grouping: the vehicle's shells of origin (one surface, but each wing's
        # boundary layer starts at its own leading edge); else the connected shells
        parts = getattr(vehicle, "surface_parts", None)
        self._components = mesh.face_component if parts is None else np.asarray(parts)
        integrate = np.asarray(vehicle.integration_mask, dtype=bool)
        if integrate.shape != (mesh.n_faces,):
            raise InputError("integration_mask", "integration_mask must have one entry per face")
        self._fixed, self._moving = split_moving_panels(mesh, vehicle.moving_vertices, integrate)
        mass = vehicle.mass
        self.cg = np.asarray(mass.cg, dtype=float)
        ref = vehicle.reference
        self.reference = Reference(
            area=ref.area, length=ref.length, moment_point=tuple(self.cg),
            span=getattr(ref, "span", None),
        )
        self._fixed_group = PanelGroup.fixed(
            mesh.normals[self._fixed], mesh.areas[self._fixed], mesh.centroids[self._fixed],
            self.reference, faces=np.flatnonzero(self._fixed))
        # leading points of the running-length components (undeflected mesh), set once
        self._lengths = RunningLengths(mesh.vertices, mesh.faces, self._components)
        fp = vehicle.flowpath
        self.flowpath = fp
        self.vehicle_constants = VehicleConstants(
            mass=float(mass.mass),
            pitch_inertia=float(mass.pitch_inertia),
            reference_area=float(self.reference.area),
            reference_length=float(self.reference.length),
            capture_area=float(fp.capture_area),
            thrust_offset=float(self.cg[2] - fp.thrust_line_z),
        )

    # ----------------------------------------------------------------------------------------
    @classmethod
    def from_config(cls, path: str | Path | None = None, **kwargs) -> FullModel:
        """Build the model from a vehicle TOML file (``None``: the default vehicle)."""
        from hypergap.geometry import build_vehicle, load_vehicle_config

        return cls(build_vehicle(load_vehicle_config(path)), **kwargs)

    @property
    def n_fixed_panels(self) -> int:
        """Number of integrated fixed faces."""
        return int(self._fixed_group.geometry[0].shape[0])

    @property
    def n_moving_panels(self) -> int:
        """Number of integrated faces that move with the elevons."""
        return self._moving.count

    # ----------------------------------------------------------------------------------------
    def aero_coefficients(self, alpha, delta_e, mach, altitude=None, *, rates: bool = False
                          ) -> AeroPart:
        """Aerodynamic coefficients (about the CG) for flat arrays of conditions.

        Parameters
        ----------
        alpha, delta_e, mach : numpy.ndarray, shape (n,)
            Angle of attack [rad], elevon deflection [rad], Mach number [-].
        altitude : numpy.ndarray, shape (n,), optional
            Geometric altitude [m] (US 1976 freestream for the skin friction); ``None``
            leaves the friction out (inviscid).
        rates : bool
            Also compute CL_q and Cm_q, the q_hat derivatives of the rotating-panel *pressure*
            loads at q_hat = 0, by ``rate_method``: analytic (closed form from the same panel
            pass, :func:`hypergap.aero.panel_chunk_rates`) or a one-sided difference (step
            :data:`Q_HAT_STEP`, one more inviscid panel evaluation).  The friction part of the
            rate derivatives is left out (measured below 0.1 % of Cm_q and 0.3 % of CL_q on
            the default vehicle, docs/pitch-damping.md).

        Returns
        -------
        AeroPart
        """
        n = alpha.size
        dirs = freestream_direction(alpha)
        friction = None
        if altitude is not None and self.viscous.enabled:
            atm = standard_atmosphere(altitude)
            friction = FrictionState(
                self._lengths, np.asarray(atm.pressure, dtype=float).reshape(-1),
                np.asarray(atm.temperature, dtype=float).reshape(-1),
                self.combustion.gas_constant, self.viscous)
        tot = np.zeros((n, 6))
        fric = np.zeros((n, 6))
        # d(pressure loads)/dq_hat at q_hat = 0
        rot = np.zeros((n, 6)) if rates else None
        failed = np.zeros(n, dtype=bool)
        mv = self._moving
        groups = [self._fixed_group]
        if mv.count:
            def moved(i0, i1):
                return mv.geometry(np.asarray(self.vehicle.deflected_vertices(delta_e[i0:i1]),
                                              dtype=float))
            groups.append(PanelGroup(mv.faces, moving=moved, cost=4 * mv.count))
        with scratch_scope():  # one scratch pool for both panel groups
            for group in groups:
                sums = chunked_loads(group, dirs, mach, self.gamma, self.method, self.reference,
                                     chunk_elements=_CHUNK, friction=friction,
                                     rates=self.rate_method if rates else None,
                                     rate_step=Q_HAT_STEP)
                tot += sums.pressure
                failed |= sums.failed
                if sums.friction is not None:
                    fric += sums.friction
                if rot is not None:
                    rot += sums.rate
        ca, sa = np.cos(alpha), np.sin(alpha)

        def lift(c):
            return -c[..., 0] * sa + c[..., 2] * ca

        def drag(c):
            return c[..., 0] * ca + c[..., 2] * sa

        t0 = tot + fric
        cl_q = cm_q = None
        if rot is not None:
            cl_q = lift(rot)
            cm_q = rot[:, 4].copy()
        return AeroPart(
            CL=lift(t0), CD=drag(t0), Cm=t0[:, 4].copy(),
            CL_friction=lift(fric), CD_friction=drag(fric), Cm_friction=fric[:, 4].copy(),
            CL_q=cl_q, Cm_q=cm_q, valid=~failed,
        )

    def evaluate(self, alpha, delta_e, mach, phi, altitude, *, rates: bool = False
                 ) -> FullModelResult:
        """Aero-propulsive coefficients, forces and moments (vectorized, broadcast).

        Parameters
        ----------
        alpha : array_like
            Angle of attack [rad], |alpha| <= pi/6.
        delta_e : array_like
            Elevon deflection, trailing edge down positive [rad], |delta_e| <= pi/6.
        mach : array_like
            Freestream Mach number [-], in [1.5, 25].
        phi : array_like
            Fuel equivalence ratio [-], in [0, 10].
        altitude : array_like
            Geometric altitude [m], in [0, 86000].
        rates : bool
            Also compute the pitch-damping derivatives CL_q, Cm_q (see
            :meth:`aero_coefficients`); ``False`` (default) leaves them ``None``.

        Returns
        -------
        FullModelResult

        Raises
        ------
        InputError
            For out-of-range or non-broadcastable inputs (the field is named).
        """
        a = check_range("alpha", alpha, -ALPHA_LIMIT, ALPHA_LIMIT, unit="rad")
        d = check_range("delta_e", delta_e, -DELTA_E_LIMIT, DELTA_E_LIMIT, unit="rad")
        m = check_range("mach", mach, *MACH_RANGE)
        p = check_range("phi", phi, *PHI_RANGE)
        h = check_range("altitude", altitude, *ALTITUDE_RANGE, unit="m")
        try:
            arrs = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, d, m, p, h)))
        except ValueError as exc:
            raise InputError("alpha", f"conditions do not broadcast: {exc}") from exc
        shape = arrs[0].shape
        a, d, m, p, h = (np.ascontiguousarray(x).reshape(-1) for x in arrs)

        aero = self.aero_coefficients(a, d, m, h, rates=rates)
        cl, cd, cm, valid = aero.CL, aero.CD, aero.Cm, aero.valid
        eng = scramjet_performance(self.flowpath, m.reshape(shape), a.reshape(shape),
                                   p.reshape(shape), h.reshape(shape), self.combustion)
        # the same freestream as the engine's C_T: V = M sqrt(gamma R T), rho = p / (R T)
        atm = standard_atmosphere(h)
        g_in, r_gas = self.combustion.gamma_inlet, self.combustion.gas_constant
        t_inf = np.asarray(atm.temperature, dtype=float)
        v = m * np.sqrt(g_in * r_gas * t_inf)
        q = dynamic_pressure(np.asarray(atm.pressure, dtype=float) / (r_gas * t_inf), v)
        k = self.vehicle_constants
        s, c = k.reference_area, k.reference_length

        def rs(x):
            return np.asarray(x).reshape(shape)

        thrust = eng.thrust.reshape(-1)
        return FullModelResult(
            CL=rs(cl), CD=rs(cd), Cm=rs(cm), CT=eng.thrust_coefficient,
            lift=rs(q * s * cl), drag=rs(q * s * cd), pitching_moment=rs(q * s * c * cm),
            thrust=rs(thrust), thrust_moment=rs(k.thrust_offset * thrust),
            dynamic_pressure=rs(q), velocity=rs(v),
            propulsion_flags=eng.flags, aero_valid=rs(valid), propulsion=eng,
            CD_friction=rs(aero.CD_friction), CL_friction=rs(aero.CL_friction),
            Cm_friction=rs(aero.Cm_friction),
            CL_q=None if aero.CL_q is None else rs(aero.CL_q),
            Cm_q=None if aero.Cm_q is None else rs(aero.Cm_q),
        )

    def rate_derivatives(self, alpha, delta_e, mach) -> RateDerivatives:
        """Pitch-damping derivatives CL_q, Cm_q at broadcast (alpha, delta_e, mach).

        The same derivative of the rotating-panel pressure loads as
        ``evaluate(..., rates=True)`` (quasi-steady: each panel sees V + omega x r, Etkin &
        Reid, *Dynamics of Flight*, 3rd ed., ch. 5; :func:`hypergap.aero.panel_loads`), by
        ``rate_method``, from one inviscid panel evaluation (analytic) or two (difference)
        (costs in docs/pitch-damping.md).

        Parameters
        ----------
        alpha, delta_e : array_like
            Angle of attack and elevon deflection [rad], |.| <= pi/6.
        mach : array_like
            Mach number [-], in [1.5, 25].

        Returns
        -------
        RateDerivatives
        """
        a = check_range("alpha", alpha, -ALPHA_LIMIT, ALPHA_LIMIT, unit="rad")
        d = check_range("delta_e", delta_e, -DELTA_E_LIMIT, DELTA_E_LIMIT, unit="rad")
        m = check_range("mach", mach, *MACH_RANGE)
        try:
            arrs = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, d, m)))
        except ValueError as exc:
            raise InputError("alpha", f"conditions do not broadcast: {exc}") from exc
        shape = arrs[0].shape
        aero = self.aero_coefficients(*(np.ascontiguousarray(x).reshape(-1) for x in arrs),
                                      rates=True)
        return RateDerivatives(CL_q=aero.CL_q.reshape(shape), Cm_q=aero.Cm_q.reshape(shape),
                               valid=aero.valid.reshape(shape))

    def curves(self, mach: float, altitude: float, alphas, delta_es, phi: float = 0.0
               ) -> ModelCurves:
        """Coefficients versus alpha for several delta_e (the paper's Figures 2-3 data).

        Parameters
        ----------
        mach : float
            Mach number [-] (the paper: 4).
        altitude : float
            Geometric altitude [m] (the paper: 25,900 m).
        alphas, delta_es : array_like
            Angles of attack and elevon deflections [rad].
        phi : float
            Equivalence ratio [-].

        Returns
        -------
        ModelCurves
        """
        al = np.atleast_1d(np.asarray(alphas, dtype=float))
        de = np.atleast_1d(np.asarray(delta_es, dtype=float))
        r = self.evaluate(al[None, :], de[:, None], mach, phi, altitude)
        return ModelCurves(
            mach=float(mach), altitude=float(altitude), phi=float(phi), alphas=al, delta_es=de,
            CL=r.CL, CD=r.CD, Cm=r.Cm, CT=r.CT,
        )
