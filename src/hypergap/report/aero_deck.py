"""The ``hypergap aero`` page: CL, CD, Cm and L/D versus alpha, one line per Mach, and the deck.

Built with the report's figure helper (:func:`hypergap.report.figures.png_bytes`) and HTML
builder (:class:`hypergap.report.html.HtmlReport`).
"""

from __future__ import annotations

import numpy as np

from hypergap.report.cp_field import cp_field_png
from hypergap.report.figures import plt, png_bytes
from hypergap.report.html import Figure, HtmlReport, Table

__all__ = ["deck_curves_png", "deck_page_html"]


def deck_curves_png(deck) -> bytes:
    """PNG of four panels (CL, CD, Cm, L/D versus alpha [deg]), one line per Mach; with
    friction the CD panel also shows CD_friction (dashed).

    Parameters
    ----------
    deck : hypergap.aero.deck.AeroDeck
    """
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.5), constrained_layout=True)
    a = np.degrees(deck.alpha)
    series = (("CL", deck.CL), ("CD", deck.CD), ("Cm", deck.Cm), ("L/D", deck.lift_to_drag))
    for ax, (name, values) in zip(axes.ravel(), series, strict=True):
        for i, m in enumerate(deck.mach):
            line, = ax.plot(a, values[i], "o-", ms=3, label=f"M = {m:g}")
            if name == "CD" and deck.CD_friction is not None:
                ax.plot(a, deck.CD_friction[i], "--", color=line.get_color(),
                        label="_friction" if i else "CD_friction (dashed)")
        if name == "CD" and deck.CD_friction is not None:
            ax.legend(fontsize=8)
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    return png_bytes(fig)


def deck_page_html(deck, mesh, *, source: str, notes: tuple[str, ...] = ()) -> str:
    """The self-contained HTML page of a deck.

    Parameters
    ----------
    deck : hypergap.aero.deck.AeroDeck
        The coefficients.
    mesh : hypergap.mesh.PanelMesh
        The surface (for the Cp picture at the middle of the grid).
    source : str
        Name of the mesh file (shown in the title).
    notes : tuple of str
        Extra lines (repairs made, reference defaults used).
    """
    ref = deck.reference
    if deck.freestream is None:
        physics = "pressure only, inviscid"
    else:
        v = deck.viscous
        wall = (f"wall at {v.wall_temperature:g} K" if v.wall_mode.value == "fixed" else
                f"radiative-equilibrium wall, emissivity {v.emissivity:g}")
        physics = (f"pressure and skin friction at p = {float(deck.freestream.pressure):.6g} Pa, "
                   f"T = {float(deck.freestream.temperature):.6g} K, transition Re_x "
                   f"{v.transition_reynolds:.3g}, {wall}")
    page = HtmlReport(
        f"Aerodynamic deck of {source}",
        f"Panel method {deck.method.value} on {mesh.n_faces} faces ({physics}). "
        f"Reference area {ref.area:.6g} m^2, length {ref.length:.6g} m, moment point "
        f"({ref.moment_point[0]:.6g}, {ref.moment_point[1]:.6g}, {ref.moment_point[2]:.6g}) m "
        "in the body frame (x aft, y starboard, z up); Cm positive nose up.",
    )
    sec = page.section("Coefficients")
    sec.figure(Figure("CL, CD, Cm and L/D versus angle of attack, one line per Mach number",
                      deck_curves_png(deck)))
    for line in notes:
        sec.paragraph(line, css="note")
    i, j = len(deck.mach) // 2, len(deck.alpha) // 2
    cp = page.section("Surface pressure")
    cp.figure(Figure(
        f"Cp per face at Mach {deck.mach[i]:g}, alpha {np.degrees(deck.alpha[j]):g} deg",
        cp_field_png(mesh, deck.cp[i, j]),
    ))
    rows = tuple(tuple(r[:5]) + tuple(r[7:]) for r in deck.rows())
    head = ("Mach", "alpha [deg]", "CL", "CD", "Cm", "L/D") + (
        ("CD_friction",) if deck.CD_friction is not None else ())
    page.section("Deck").table(Table("deck.csv", head, rows))
    return page.render()
