"""Export a polynomial model file as a JSBSim aircraft (``hypergap export jsbsim``).

Writes ``DIR/aircraft/hypergap/hypergap.xml`` (the aircraft), ``DIR/aircraft/hypergap/trim.xml``
(an initialization file at the trim) and ``DIR/trim.json``.  JSBSim loads it with
``--root DIR`` (``jsbsim --root=DIR --aircraft=hypergap --initfile=trim``).

Exactness.  The model file's coefficients are polynomials (Laurent in Mach), so each one is
written as a JSBSim ``<function>``: a ``<sum>`` of ``<product>`` terms of ``<value>`` and
``<pow>`` of the properties below -- no tabulation error.  The forces are those of
:mod:`hypergap.dynamics.eom` (Liu et al. 2023, Eq. 13):

* ``LIFT`` = q S CL and ``DRAG`` = q S CD (JSBSim's wind axes: lift normal to the airspeed,
  positive up; drag along it, positive aft);
* ``PITCH`` = q S c Cm about the aerodynamic reference point, placed at the CG (JSBSim body axes
  x forward, y right, z down: a positive moment about y is nose up in both conventions, so Cm
  keeps its sign);
* the scramjet thrust T = q S_cap CT as an ``<external_reactions>`` force along body x (forward),
  applied z_T below the CG, which gives the moment z_T T of our equations (positive nose up).

Variables: ``alpha`` = ``aero/alpha-rad``; ``delta_e`` = ``fcs/elevator-pos-rad`` (positive
trailing edge down, as hypergap's and JSBSim's conventions agree); ``mach`` =
``velocities/mach``; ``phi`` = ``fcs/equivalence-ratio`` (declared by the file); ``altitude`` =
``position/h-sl-ft`` x 0.3048 (geometric altitude above the spherical planet's surface); a
``q_hat`` variable, when the model has one, = ``velocities/q-rad_sec`` c / (2 V).  The file has
no flight-control channels: setting ``fcs/elevator-pos-rad`` and ``fcs/equivalence-ratio`` from
Python or a script sets the surfaces directly.

Earth model.  The aircraft file declares its ``<planet>``: a sphere of radius
R = 6,356,766 m (the US 1976 radius), not rotating, GM = g0 R^2 (g0 = 9.80665 m/s^2), J2 = 0.
Against hypergap's flat Earth the only difference is then gravity g(h) = GM / (R + h)^2 and the
centripetal relief V^2 / (R + h) of level flight over a round Earth (6 % of g at 2 km/s): the
trim is computed in our model with the effective gravity g_eff = g(h) - V^2 / (R + h), the
exact vertical balance of level flight on that planet.  The remaining difference is the
turning of the local horizontal, V / (R + h) (3e-4 rad/s at Mach 6), which the initialization
file (no attitude rate) leaves to appear as a slow drift of alpha.

Units: JSBSim reads English units unless a ``unit`` attribute says otherwise; every number with
a unit carries its attribute (SI where JSBSim accepts it), and the force functions give lbf
(q in psf, S in ft^2).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

from hypergap.dynamics import FlightModel, TrimBounds, trim
from hypergap.fileio import atomic_write_text
from hypergap.surrogate.modelfile import ModelFile
from hypergap.units import FT, G0, LBF
from hypergap.validation import InputError, check_range
from hypergap.vocabulary import VARIABLES, OperatingPoint

__all__ = [
    "AIRCRAFT",
    "coefficient_xml",
    "window_xml",
    "CONTROL_PROPERTIES",
    "G0",
    "PLANET_GM",
    "PLANET_RADIUS",
    "JsbsimExport",
    "JsbsimTrim",
    "aircraft_xml",
    "effective_gravity",
    "export_jsbsim",
    "initialization_xml",
    "output_xml",
    "polynomial_xml",
    "trim_for_jsbsim",
]

#: Aircraft (and folder) name inside ``DIR/aircraft``.
AIRCRAFT = "hypergap"
#: Standard gravity [m/s^2] at the planet's surface.
#: Radius of the exported spherical planet [m] (US Standard Atmosphere 1976 r0).
PLANET_RADIUS = 6_356_766.0
#: Gravitational parameter of the exported planet [m^3/s^2], g0 R^2.
PLANET_GM = G0 * PLANET_RADIUS**2
#: JSBSim properties of the two controls (delta_e [rad], positive TE down; phi [-]).
CONTROL_PROPERTIES = {"delta_e": "fcs/elevator-pos-rad", "phi": "fcs/equivalence-ratio"}

_ALT_PROP = "aero/hypergap/altitude-m"
_QHAT_PROP = "aero/hypergap/q-hat"
_VARIABLE_PROPS = {
    "alpha": "aero/alpha-rad",
    "delta_e": CONTROL_PROPERTIES["delta_e"],
    "mach": "velocities/mach",
    "phi": CONTROL_PROPERTIES["phi"],
    "altitude": _ALT_PROP,
    "q_hat": _QHAT_PROP,
}


def effective_gravity(velocity, altitude) -> float:
    """g(h) - V^2 / (R + h) on the exported planet [m/s^2] (level flight, no rotation).

    Parameters
    ----------
    velocity : float
        Airspeed [m/s] (the planet does not rotate, so also the inertial speed).
    altitude : float
        Geometric altitude above the sphere [m].
    """
    r = PLANET_RADIUS + float(altitude)
    return PLANET_GM / r**2 - float(velocity) ** 2 / r


@dataclass(frozen=True)
class JsbsimTrim:
    """The trim that ``trim.xml`` starts from (the fields of ``trim.json``).

    Attributes
    ----------
    mach, altitude_m, velocity_mps : float
        Mach [-], geometric altitude [m], airspeed [m/s].
    alpha_rad, delta_e_rad, phi, gamma_rad : float
        Trim angle of attack, elevon (positive TE down), equivalence ratio, flight-path angle.
    gravity_mps2 : float
        The effective gravity the trim was computed with (see the module docstring) [m/s^2].
    """

    mach: float
    altitude_m: float
    velocity_mps: float
    alpha_rad: float
    delta_e_rad: float
    phi: float
    gamma_rad: float
    gravity_mps2: float


def trim_for_jsbsim(model_file: ModelFile, mach: float = 6.0, altitude: float = 25_000.0, *,
                    bounds: TrimBounds | None = None) -> tuple[JsbsimTrim, FlightModel]:
    """Level-flight trim on the exported planet (our model with the effective gravity).

    Parameters
    ----------
    model_file : ModelFile
        The polynomial model.
    mach : float
        Mach number [-].
    altitude : float
        Geometric altitude [m].
    bounds : TrimBounds, optional
        Trim limits (default: the model's domain).

    Returns
    -------
    (JsbsimTrim, FlightModel)
        The trim and the flight model it was computed on (g = g_eff).

    Raises
    ------
    InputError
        When the model does not trim there (the trim's own message).
    """
    mach = check_range("mach", mach, 1.0, 30.0, lo_open=True)
    altitude = check_range("altitude", altitude, 0.0, 80_000.0, unit="m")
    v = float(OperatingPoint.from_mach(mach, altitude).velocity)
    g_eff = effective_gravity(v, altitude)
    model = FlightModel.from_model_file(model_file, g=g_eff)
    point = trim(model, v, altitude, 0.0, bounds=bounds)
    if not point.trimmed:
        raise InputError("trim", f"the model does not trim at Mach {mach:g}, {altitude:g} m: "
                                 f"{point.message}")
    return JsbsimTrim(mach=mach, altitude_m=altitude, velocity_mps=v, alpha_rad=point.alpha,
                      delta_e_rad=point.delta_e, phi=point.phi, gamma_rad=0.0,
                      gravity_mps2=g_eff), model


def _num(x: float) -> str:
    return repr(float(x))


def polynomial_xml(poly, variables, indent: str = "", *, expressions=None) -> str:
    """A JSBSim ``<sum>`` of ``<product>`` terms equal to the polynomial.

    Parameters
    ----------
    poly : hypergap.surrogate.polynomial.Polynomial
        Coefficients and integer powers per term.
    variables : sequence of str
        Variable names of the powers' columns (the model's ``VARIABLES``).
    indent : str
        Prefix of every line.
    expressions : mapping of str to str, optional
        A JSBSim expression per variable name instead of its property (the centred, scaled
        variables of a local correction).

    Raises
    ------
    InputError
        For a variable with no JSBSim property.
    """
    lines = [f"{indent}<sum>", f"{indent}  <value>0.0</value>"]
    for c, row in zip(poly.coefficients, poly.powers, strict=True):
        factors = [f"<value>{_num(c)}</value>"]
        for name, p in zip(variables, row, strict=True):
            p = int(p)
            if p == 0:
                continue
            expr = (expressions or {}).get(name)
            if expr is None:
                prop = _VARIABLE_PROPS.get(name)
                if prop is None:
                    raise InputError("variables", f"model variable {name!r} has no JSBSim "
                                                  f"property; known: {sorted(_VARIABLE_PROPS)}")
                expr = f"<property>{prop}</property>"
            factors.append(expr if p == 1 else f"<pow>{expr}<value>{p}</value></pow>")
        if len(factors) == 1:  # the constant term
            lines.append(f"{indent}  {factors[0]}")
        else:
            lines.append(f"{indent}  <product>{''.join(factors)}</product>")
    lines.append(f"{indent}</sum>")
    return "\n".join(lines)


def window_xml(correction) -> str:
    """The C1 window w(x) of a local correction as a JSBSim expression: the product over the
    five variables of ``1 - t^2 (3 - 2 t)``, ``t = min(max((|x - c| - a) / r, 0), 1)``
    (:func:`hypergap.surrogate.correction.smooth_plateau`)."""
    factors = []
    for name, c, a, r in zip(VARIABLES, correction.center, correction.half_width,
                             correction.ramp, strict=True):
        x = f"<property>{_VARIABLE_PROPS[name]}</property>"
        t = (f"<min><max><quotient><difference><abs><difference>{x}<value>{_num(c)}</value>"
             f"</difference></abs><value>{_num(a)}</value></difference><value>{_num(r)}</value>"
             f"</quotient><value>0.0</value></max><value>1.0</value></min>")
        factors.append(f"<difference><value>1.0</value><product><pow>{t}<value>2</value></pow>"
                       f"<difference><value>3.0</value><product><value>2.0</value>{t}</product>"
                       f"</difference></product></difference>")
    return f"<product>{''.join(factors)}</product>"


def coefficient_xml(model_file: ModelFile, name: str, indent: str = "") -> str:
    """Coefficient ``name`` of a model file as a JSBSim expression, exactly
    C = P(x) + q_hat P_q(x) + w(x) Q(u) (:meth:`ModelFile.evaluate`): the polynomial, its
    pitch-rate part (``aero/hypergap/q-hat``) and the local correction when the file has them."""
    parts = [polynomial_xml(model_file.coefficients[name], VARIABLES, indent + "  ")]
    rate = model_file.rate_coefficients[name]
    if rate.n_terms:
        parts.append(f"{indent}  <product><property>{_QHAT_PROP}</property>\n"
                     f"{polynomial_xml(rate, VARIABLES, indent + '    ')}\n{indent}  </product>")
    corr = model_file.correction
    if corr is not None and name in corr.coefficients:
        u = {v: (f"<quotient><difference><property>{_VARIABLE_PROPS[v]}</property>"
                 f"<value>{_num(c)}</value></difference><value>{_num(a)}</value></quotient>")
             for v, c, a in zip(VARIABLES, corr.center, corr.half_width, strict=True)}
        q = polynomial_xml(corr.coefficients[name], VARIABLES, indent + "    ", expressions=u)
        parts.append(f"{indent}  <product>{window_xml(corr)}\n{q}\n{indent}  </product>")
    return "\n".join([f"{indent}<sum>", *parts, f"{indent}</sum>"])


def _force(name: str, body: str, scale_props: tuple[str, ...], extra: float = 1.0) -> str:
    props = "".join(f"<property>{p}</property>" for p in scale_props)
    return (f'      <function name="aero/hypergap/{name}">\n'
            f"        <product>{props}<value>{_num(extra)}</value>\n{body}\n"
            "        </product>\n      </function>")


def aircraft_xml(model_file: ModelFile, trim_point: JsbsimTrim) -> str:
    """The JSBSim aircraft file (``hypergap.xml``) of a model file.

    Parameters
    ----------
    model_file : ModelFile
        Polynomials and vehicle constants (SI).
    trim_point : JsbsimTrim
        Sets the initial value of ``fcs/equivalence-ratio``.
    """
    veh = model_file.vehicle
    ind = " " * 10
    cs_ft2 = veh.capture_area / FT**2
    sref_ft2 = veh.reference_area / FT**2
    cbar_ft = veh.reference_length / FT
    has_qhat = model_file.has_rate_terms
    qhat = ""
    if has_qhat:
        qhat = (f'    <function name="{_QHAT_PROP}">\n      <quotient><product>'
                "<property>velocities/q-rad_sec</property><property>metrics/cbarw-ft"
                "</property><value>0.5</value></product><max><property>velocities/vt-fps"
                "</property><value>1.0</value></max></quotient>\n    </function>\n")
    thrust = (f'      <function name="propulsion/hypergap/thrust-lbs">\n        <product>'
              f"<property>aero/qbar-psf</property><value>{_num(cs_ft2)}</value>\n"
              f"{coefficient_xml(model_file, 'CT', ind)}\n        </product>\n"
              "      </function>")
    return f"""<?xml version="1.0"?>
<!-- Written by hypergap export jsbsim from the model file "{model_file.name}".
     Frames: JSBSim body x forward, y right, z down; structural frame x aft, y right, z up.
     Controls: fcs/elevator-pos-rad (delta_e, positive trailing edge down) and
     fcs/equivalence-ratio (phi), read directly by the functions (no control law). -->
<fdm_config name="{AIRCRAFT}" version="2.0" release="BETA">
  <fileheader>
    <author>hypergap</author>
    <description>Polynomial aero-propulsive model exported exactly as JSBSim functions
    </description>
  </fileheader>
  <planet name="hypergap sphere (US 1976 radius, not rotating)">
    <equatorial_radius unit="M">{_num(PLANET_RADIUS)}</equatorial_radius>
    <polar_radius unit="M">{_num(PLANET_RADIUS)}</polar_radius>
    <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
    <GM unit="M3/SEC2">{_num(PLANET_GM)}</GM>
    <J2>0.0</J2>
  </planet>
  <metrics>
    <wingarea unit="M2">{_num(veh.reference_area)}</wingarea>
    <wingspan unit="M">{_num(veh.reference_length)}</wingspan>
    <chord unit="M">{_num(veh.reference_length)}</chord>
    <location name="AERORP" unit="M"><x>0.0</x><y>0.0</y><z>0.0</z></location>
    <location name="EYEPOINT" unit="M"><x>0.0</x><y>0.0</y><z>0.0</z></location>
    <location name="VRP" unit="M"><x>0.0</x><y>0.0</y><z>0.0</z></location>
  </metrics>
  <mass_balance>
    <!-- only I_yy is part of the longitudinal model; I_xx, I_zz are placeholders -->
    <ixx unit="KG*M2">{_num(veh.pitch_inertia)}</ixx>
    <iyy unit="KG*M2">{_num(veh.pitch_inertia)}</iyy>
    <izz unit="KG*M2">{_num(2.0 * veh.pitch_inertia)}</izz>
    <emptywt unit="KG">{_num(veh.mass)}</emptywt>
    <location name="CG" unit="M"><x>0.0</x><y>0.0</y><z>0.0</z></location>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <flight_control name="none">
    <property value="{_num(trim_point.phi)}">{CONTROL_PROPERTIES["phi"]}</property>
  </flight_control>
  <aerodynamics>
    <function name="{_ALT_PROP}">
      <product><property>position/h-sl-ft</property><value>{_num(FT)}</value></product>
    </function>
{qhat}    <axis name="LIFT">
{_force("lift-lbs", coefficient_xml(model_file, "CL", ind),
        ("aero/qbar-psf", "metrics/Sw-sqft"))}
    </axis>
    <axis name="DRAG">
{_force("drag-lbs", coefficient_xml(model_file, "CD", ind),
        ("aero/qbar-psf", "metrics/Sw-sqft"))}
    </axis>
    <axis name="PITCH">
{_force("pitch-lbsft", coefficient_xml(model_file, "Cm", ind),
        ("aero/qbar-psf", "metrics/Sw-sqft", "metrics/cbarw-ft"))}
    </axis>
  </aerodynamics>
  <external_reactions>
    <force name="scramjet" frame="BODY" unit="LBS">
{thrust}
      <location unit="M"><x>0.0</x><y>0.0</y><z>{_num(-veh.thrust_offset)}</z></location>
      <direction><x>1.0</x><y>0.0</y><z>0.0</z></direction>
    </force>
  </external_reactions>
</fdm_config>
<!-- reference: S = {sref_ft2:.6g} ft^2, c = {cbar_ft:.6g} ft, S_cap = {cs_ft2:.6g} ft^2,
     1 lbf = {LBF} N -->
"""


def initialization_xml(t: JsbsimTrim) -> str:
    """The JSBSim initialization file (``trim.xml``, version 1 format) at a trim.

    Level flight heading east at latitude and longitude 0; airspeed, altitude, alpha and
    gamma from the trim (theta = gamma + alpha); zero attitude rates.  The controls are not
    initialization data in JSBSim: set ``fcs/elevator-pos-rad`` to ``delta_e_rad`` (and
    ``fcs/equivalence-ratio`` to ``phi``, also the aircraft file's initial value) from
    ``trim.json`` after loading.
    """
    return f"""<?xml version="1.0"?>
<!-- hypergap trim: Mach {t.mach:g}, {t.altitude_m:g} m, delta_e = {t.delta_e_rad!r} rad
     (set fcs/elevator-pos-rad), phi = {t.phi!r} (set fcs/equivalence-ratio). -->
<initialize name="trim">
  <latitude unit="DEG">0.0</latitude>
  <longitude unit="DEG">0.0</longitude>
  <psi unit="DEG">90.0</psi>
  <phi unit="DEG">0.0</phi>
  <altitudeMSL unit="FT">{_num(t.altitude_m / FT)}</altitudeMSL>
  <vt unit="FT/SEC">{_num(t.velocity_mps / FT)}</vt>
  <alpha unit="RAD">{_num(t.alpha_rad)}</alpha>
  <beta unit="RAD">0.0</beta>
  <gamma unit="RAD">{_num(t.gamma_rad)}</gamma>
</initialize>
"""


#: Properties written by ``output.xml`` (JSBSim's ``--logdirectivefile``), with their units.
OUTPUT_PROPERTIES = (
    "position/h-sl-meters", "velocities/vt-fps", "velocities/mach", "aero/alpha-rad",
    "attitude/theta-rad", "velocities/q-rad_sec", "flight-path/gamma-rad",
    CONTROL_PROPERTIES["delta_e"], CONTROL_PROPERTIES["phi"],
)


def output_xml(rate_hz: float = 20.0) -> str:
    """A JSBSim output directive: ``hypergap.csv`` at ``rate_hz``, written into the ``--root``
    folder (JSBSim resolves the directive file and its output relative to it)."""
    props = "\n".join(f"  <property>{p}</property>" for p in OUTPUT_PROPERTIES)
    return (f'<?xml version="1.0"?>\n<output name="hypergap.csv" type="CSV" '
            f'rate="{rate_hz:g}">\n{props}\n</output>\n')


@dataclass(frozen=True)
class JsbsimExport:
    """Paths written by :func:`export_jsbsim` and the trim.

    Attributes
    ----------
    root : Path
        The folder to pass as JSBSim's ``--root``.
    aircraft, initialization, trim_json, output : Path
        ``aircraft/hypergap/hypergap.xml``, ``aircraft/hypergap/trim.xml``, ``trim.json``,
        ``output.xml`` (an output directive for the ``jsbsim`` executable).
    trim : JsbsimTrim
    """

    root: Path
    aircraft: Path
    initialization: Path
    trim_json: Path
    output: Path
    trim: JsbsimTrim


def export_jsbsim(model_file: ModelFile, out: str | Path, *, mach: float = 6.0,
                  altitude: float = 25_000.0, bounds: TrimBounds | None = None) -> JsbsimExport:
    """Write the JSBSim aircraft folder of a model file, trimmed at (mach, altitude).

    Parameters
    ----------
    model_file : ModelFile
        The polynomial model (e.g. :func:`hypergap.surrogate.modelfile.read_model_file`).
    out : str or Path
        The root folder (created).
    mach, altitude : float
        Trim condition [-, m] (default the paper's Mach 6, 25 km).
    bounds : TrimBounds, optional
        Trim limits.

    Returns
    -------
    JsbsimExport
    """
    if not isinstance(model_file, ModelFile):
        raise InputError("model_file", f"model_file must be a ModelFile, got "
                                       f"{type(model_file).__name__}")
    t, _ = trim_for_jsbsim(model_file, mach, altitude, bounds=bounds)
    root = Path(out)
    folder = root / "aircraft" / AIRCRAFT
    aircraft = atomic_write_text(folder / f"{AIRCRAFT}.xml", aircraft_xml(model_file, t))
    init = atomic_write_text(folder / "trim.xml", initialization_xml(t))
    fields = {k: v for k, v in asdict(t).items() if k != "gravity_mps2"}
    fields["gravity_mps2"] = t.gravity_mps2
    fields["controls"] = dict(CONTROL_PROPERTIES)
    if not all(math.isfinite(float(v)) for k, v in fields.items() if k != "controls"):
        raise InputError("trim", f"non-finite trim {fields}")
    tj = atomic_write_text(root / "trim.json", json.dumps(fields, indent=2) + "\n")
    output = atomic_write_text(root / "output.xml", output_xml())
    return JsbsimExport(root=root, aircraft=aircraft, initialization=init, trim_json=tj,
                        output=output, trim=t)


