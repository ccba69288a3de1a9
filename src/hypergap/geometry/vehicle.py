"""The vehicle: geometry, cached mesh with movable elevons, flowpath, mass and references.

Reference quantities (defaults, overridable in ``[reference]``): S = the total planform area
(the projection on the x-y plane of body, engine and both exposed wings, elevons neutral),
c = the body length L, moment point = the centre of gravity.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from hypergap.geometry.assembly import TAG_NAMES, body_surface, wing_surface
from hypergap.geometry.config import MeshConfig, VehicleConfig
from hypergap.geometry.elevon import HingeSet
from hypergap.geometry.engine import EngineLayout, design_engine
from hypergap.geometry.flowpath import FlowpathStations
from hypergap.geometry.fuselage import Fuselage
from hypergap.geometry.join import join_shells, root_fairing_ring
from hypergap.geometry.massprops import MassProperties, compute_mass_properties
from hypergap.geometry.wing import WingGeometry
from hypergap.mesh import PanelMesh, Reference
from hypergap.validation import check_finite

__all__ = ["Vehicle", "VehicleSummary", "build_vehicle", "vehicle_shells", "EXCLUDED_TAGS"]

#: Faces whose forces belong to the propulsion model (left out of the panel integration).
EXCLUDED_TAGS: tuple[str, ...] = ("inlet_capture", "nozzle_exit")


@dataclass(frozen=True)
class VehicleSummary:
    """JSON-able summary of a vehicle (SI units, radians)."""

    name: str
    length: float
    span: float
    volume: float
    wetted_area: float
    planform_area: float
    wing_area: float
    n_faces: int
    n_vertices: int
    n_moving_vertices: int
    mass: float
    cg: tuple[float, float, float]
    pitch_inertia: float
    reference_area: float
    reference_length: float
    capture_area: float
    inlet_area: float
    isolator_area: float
    combustor_exit_area: float
    nozzle_exit_area: float
    cowl_lip: tuple[float, float]
    ramp_start_x: tuple[float, ...]
    ramp_angles: tuple[float, ...]
    nozzle_exit_x: float
    thrust_line_z: float
    tag_areas: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """Plain-Python dictionary (for ``json.dump``)."""
        from dataclasses import asdict

        return asdict(self)


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A built vehicle (use :func:`build_vehicle`).

    Attributes
    ----------
    config : VehicleConfig
    fuselage : Fuselage
    layout : EngineLayout
    wing : WingGeometry
        The starboard wing (the port wing is its mirror image).
    flowpath : FlowpathStations
    base_mesh : PanelMesh
        The mesh at delta_e = 0.
    hinges : HingeSet
        Moving vertices and their hinge axes.
    mass : MassProperties
    reference : Reference
    surface_parts : ndarray of int, shape (n_faces,)
        Shell each face comes from: 0 body + engine, 1 starboard wing, 2 port wing (with their
        root fairings).  The grouping of the skin-friction running lengths (each wing's boundary
        layer starts at its own leading edge, not at the nose).
    """

    config: VehicleConfig
    fuselage: Fuselage
    layout: EngineLayout
    wing: WingGeometry
    flowpath: FlowpathStations
    base_mesh: PanelMesh
    hinges: HingeSet
    mass: MassProperties
    reference: Reference
    surface_parts: np.ndarray

    # ---------------------------------------------------------------- mesh
    def mesh(self, delta_e: float = 0.0) -> PanelMesh:
        """Closed, outward mesh with both elevons at ``delta_e`` [rad] (positive TE down).

        Same connectivity and tags at every deflection; only :attr:`moving_vertices` move.
        """
        d = float(check_finite("delta_e", delta_e))
        if d == 0.0:
            return self.base_mesh
        v = np.array(self.base_mesh.vertices)
        v[self.hinges.indices] = self.hinges.rotate(d)
        return self.base_mesh.with_vertices(v)

    @property
    def moving_vertices(self) -> np.ndarray:
        """Indices of the vertices that move with delta_e."""
        return self.hinges.indices

    def deflected_vertices(self, delta_e) -> np.ndarray:
        """Coordinates of :attr:`moving_vertices` at many deflections [m].

        Parameters
        ----------
        delta_e : array_like, shape (m,)
            Deflections [rad], |delta_e| <= 30 deg.

        Returns
        -------
        ndarray, shape (m, n_moving, 3)
        """
        return self.hinges.rotate(np.atleast_1d(np.asarray(delta_e, dtype=float)))

    @cached_property
    def integration_mask(self) -> np.ndarray:
        """Faces to integrate aerodynamically (False on the engine capture/exit planes)."""
        m = ~self.base_mesh.tag_mask(*EXCLUDED_TAGS)
        m.flags.writeable = False
        return m

    # ---------------------------------------------------------------- sizes
    @property
    def length(self) -> float:
        """Body length [m]."""
        return self.fuselage.length

    @property
    def span(self) -> float:
        """Tip-to-tip span [m]."""
        return 2.0 * (self.wing.root_y + self.wing.config.semispan)

    @property
    def volume(self) -> float:
        """Enclosed volume of the mesh (body + engine pod + wings) [m^3]."""
        return float(self.base_mesh.volume)

    @property
    def wetted_area(self) -> float:
        """Surface area of every face except the engine capture and exit planes [m^2]
        (the base is included)."""
        return float(self.base_mesh.areas[self.integration_mask].sum())

    @property
    def planform_area(self) -> float:
        """Projected area on the x-y plane (the downward-facing faces) [m^2]."""
        m = self.base_mesh
        nz = m.normals[:, 2]
        return float(-(m.areas * np.minimum(nz, 0.0)).sum())

    def summary(self) -> VehicleSummary:
        """Main figures of the vehicle."""
        m = self.base_mesh
        fp = self.flowpath
        areas = {n: float(m.areas[m.tag_mask(n)].sum()) for n in m.tag_names}
        return VehicleSummary(
            name=self.config.name, length=self.length, span=self.span, volume=self.volume,
            wetted_area=self.wetted_area, planform_area=self.planform_area,
            wing_area=2.0 * self.wing.area, n_faces=m.n_faces, n_vertices=m.n_vertices,
            n_moving_vertices=int(self.moving_vertices.size), mass=self.mass.mass,
            cg=tuple(float(c) for c in self.mass.cg), pitch_inertia=self.mass.pitch_inertia,
            reference_area=self.reference.area, reference_length=self.reference.length,
            capture_area=fp.capture_area, inlet_area=fp.inlet_area,
            isolator_area=fp.isolator_area, combustor_exit_area=fp.combustor_exit_area,
            nozzle_exit_area=fp.nozzle_exit_area, cowl_lip=tuple(fp.cowl_lip),
            ramp_start_x=tuple(fp.ramp_start_x), ramp_angles=tuple(fp.ramp_angles),
            nozzle_exit_x=fp.nozzle_exit_x, thrust_line_z=fp.thrust_line_z, tag_areas=areas,
        )


def _bottom_z(fus: Fuselage) -> float:
    lay = fus.layout
    x = np.linspace(0.0, fus.length, 2001)
    return float(min(np.min(lay.keel(x)), lay.lip_z, lay.cowl_te_z))


def build_vehicle(config: VehicleConfig) -> Vehicle:
    """Build the vehicle geometry, mesh, flowpath, mass properties and references.

    Parameters
    ----------
    config : VehicleConfig
        From :func:`hypergap.geometry.load_vehicle_config`.

    Returns
    -------
    Vehicle

    Raises
    ------
    InputError
        For impossible parameter combinations (named by their configuration key).
    """
    layout, flowpath = design_engine(config.engine, config.fuselage.length)
    fus = Fuselage(config.fuselage, layout)
    wing = WingGeometry(config.wing, config.elevon, config.mesh, fus, _bottom_z(fus))
    shells = vehicle_shells(fus, wing, config.mesh)
    joined = join_shells([(v, f) for v, f, _, _ in shells])
    tags = np.concatenate([t for _, _, t, _ in shells])[joined.origin]
    base = PanelMesh(joined.vertices, joined.faces, tags, TAG_NAMES)
    (_, _, _, mr), (_, _, _, ml) = shells[1], shells[2]
    idx_r = joined.find_vertices(shells[1][0][mr])
    idx_l = joined.find_vertices(shells[2][0][ml])
    p, d = wing.hinge_axis()
    pl = p * np.array([1.0, -1.0, 1.0])
    dl = -d * np.array([1.0, -1.0, 1.0])  # mirrored, then reversed to keep +y
    idx = np.concatenate([idx_r, idx_l])
    ap = np.concatenate([np.tile(p, (idx_r.size, 1)), np.tile(pl, (idx_l.size, 1))])
    ad = np.concatenate([np.tile(d, (idx_r.size, 1)), np.tile(dl, (idx_l.size, 1))])
    pts = np.array(base.vertices[idx])
    parts = np.ascontiguousarray(joined.shell)
    for a in (idx, pts, ap, ad, parts):
        a.flags.writeable = False
    hinges = HingeSet(idx, pts, ap, ad)
    wetted = ~base.tag_mask(*EXCLUDED_TAGS)
    mass = compute_mass_properties(config.mass, base.vertices, base.faces, wetted)
    nz = base.normals[:, 2]
    planform = float(-(base.areas * np.minimum(nz, 0.0)).sum())
    ref = Reference(
        area=config.reference.area or planform,
        length=config.reference.length or config.fuselage.length,
        moment_point=tuple(float(c) for c in mass.cg),
        span=2.0 * (wing.root_y + config.wing.semispan),
    )
    return Vehicle(config, fus, layout, wing, flowpath, base, hinges, mass, ref, parts)


def vehicle_shells(fus: Fuselage, wing: WingGeometry, mesh: MeshConfig, *,
                   fairings: bool = True) -> list[tuple]:
    """The closed shells joined into the vehicle surface: body, starboard and port wing.

    Parameters
    ----------
    fus : Fuselage
    wing : WingGeometry
    mesh : MeshConfig
    fairings : bool
        Extend each wing by its root fairing (:func:`hypergap.geometry.join.root_fairing_ring`);
        ``False`` gives the bare wings touching the body (the three-shell surface of earlier
        versions, kept for comparisons).

    Returns
    -------
    list of (vertices, faces, tags, moving) for body, starboard wing, port wing
        ``moving`` is the boolean vertex mask of the elevons (all False for the body).
    """
    vb, fb, tb = body_surface(fus, mesh)
    ring = root_fairing_ring(wing.grid()[0][0], fus) if fairings else None
    return [(vb, fb, tb, np.zeros(vb.shape[0], dtype=bool)),
            wing_surface(wing, mirror=False, root_fairing=ring),
            wing_surface(wing, mirror=True, root_fairing=ring)]
