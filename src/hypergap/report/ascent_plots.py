"""Ascent tracking response (the analogue of the paper's Figure 6) and the ascent plan.

Altitudes are geometric h [km], as in every other report figure (the plan's geopotential H
stays in its tables); limit lines are labelled in the legends.
"""

from __future__ import annotations

from hypergap.report.figures import ImageFormat, figure_bytes, plt, styled
from hypergap.units import DEG

__all__ = ["ascent_figure", "ascent_plan_figure", "ascent_plan_plot"]


def _phase_lines(axes, plan) -> None:
    if plan is None:
        return
    for s in plan.summary[1:]:
        for ax in axes:
            ax.axvline(s.t_start, color="0.6", lw=0.8, ls=":")


@styled
def ascent_figure(sim, plan=None, *, actuator=None, title: str = "Ascent tracking") -> bytes:
    """V, h, alpha, gamma, delta_e, phi and the tracking errors versus time (SVG bytes: picking
    the lighter of both formats kept SVG, 152 KiB, for the default run).

    Parameters
    ----------
    sim : hypergap.flightcontrol.AscentSimulation
        The simulated ascent.
    plan : hypergap.guidance.AscentPlan, optional
        Draws the phase junctions and the trim schedule.
    actuator : hypergap.flightcontrol.ActuatorLimits, optional
        Draws the delta_e and phi limits.
    title : str
        Figure title.
    """
    t = sim.t
    fig, axes = plt.subplots(4, 2, figsize=(10, 10), sharex=True, layout="constrained")
    ax = axes.ravel()
    ax[0].plot(t, sim.x[:, 1], label="V")
    ax[0].plot(t, sim.reference[:, 0], "--", label="V command")
    ax[0].set_ylabel("V [m/s]")
    ax[1].plot(t, sim.x[:, 0] / 1e3, label="h")
    ax[1].plot(t, sim.reference[:, 1] / 1e3, "--", label="h command")
    ax[1].set_ylabel("h [km]")
    ax[2].plot(t, sim.x[:, 2] / DEG, label="alpha")
    ax[2].plot(t, sim.x_reference[:, 2] / DEG, "--", label="trim alpha")
    ax[2].set_ylabel("alpha [deg]")
    ax[3].plot(t, sim.flight_path_angle / DEG, label="gamma")
    ax[3].plot(t, (sim.x_reference[:, 3] - sim.x_reference[:, 2]) / DEG, "--",
               label="planned gamma")
    ax[3].set_ylabel("gamma [deg]")
    ax[4].plot(t, sim.u[:, 0] / DEG, label="delta_e")
    ax[5].plot(t, sim.u[:, 1], label="phi")
    if plan is not None:
        ax[4].plot(plan.t, plan.delta_e / DEG, "--", label="trim delta_e")
        ax[5].plot(plan.t, plan.phi, "--", label="trim phi")
    if actuator is not None:
        for k, lim in enumerate(actuator.delta_e):
            ax[4].axhline(lim / DEG, color="r", lw=0.8, label="delta_e limits" if k == 0 else None)
        for k, lim in enumerate(actuator.phi):
            ax[5].axhline(lim, color="r", lw=0.8, label="phi limits" if k == 0 else None)
    ax[4].set_ylabel("delta_e [deg]")
    ax[5].set_ylabel("phi [-]")
    ax[6].plot(t, sim.velocity_error)
    ax[6].set_ylabel("V error [m/s]")
    ax[7].plot(t, sim.altitude_error)
    ax[7].set_ylabel("h error [m]")
    _phase_lines(ax, plan)
    for a in ax:
        a.grid(True, alpha=0.3)
        if len(a.get_legend_handles_labels()[0]) > 1:
            a.legend(loc="best")
    for a in axes[-1]:
        a.set_xlabel("time [s]")
    m = sim.metrics
    fig.suptitle(f"{title}: max |h error| {m.max_altitude_error:.3g} m, max |V error| "
                 f"{m.max_velocity_error:.3g} m/s" + ("" if m.completed else " (aborted)"))
    return figure_bytes(fig, ImageFormat.SVG)


def ascent_plan_figure(plan) -> bytes:
    """SVG of :func:`ascent_plan_plot` (a line plot: picking the lighter of both formats kept
    SVG, 133 KiB, for the default run's plan)."""
    return figure_bytes(ascent_plan_plot(plan), ImageFormat.SVG)


@styled
def ascent_plan_plot(plan):
    """The planned ascent: h(V) path, a_c(V), gamma(t), gamma'(t) and the trim schedule.

    Parameters
    ----------
    plan : hypergap.guidance.AscentPlan
        The plan (altitudes drawn geometric, h [km]; limit lines labelled).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(2, 3, figsize=(10.5, 6.6), layout="constrained")
    ax = axes.ravel()
    for k, ph in enumerate(plan.phases):
        sel = plan.phase_index == k
        ax[0].plot(plan.velocity[sel], plan.altitude[sel] / 1e3, label=ph.name)
        ax[1].plot(plan.velocity[sel], plan.acceleration[sel], label=ph.name)
    ax[0].set_xlabel("V [m/s]")
    ax[0].set_ylabel("altitude h (geometric) [km]")
    ax[1].set_xlabel("V [m/s]")
    ax[1].set_ylabel("a_c [m/s²]")
    ax[2].plot(plan.t, plan.flight_path_angle / DEG)
    ax[2].set_ylabel("γ [deg]")
    ax[3].plot(plan.t, plan.flight_path_angle_rate / DEG, label="γ'")
    for k, lim in enumerate(plan.gamma_rate_limits):
        ax[3].axhline(lim / DEG, color="r", lw=0.8, ls="--",
                      label="γ' limits" if k == 0 else None)
    ax[3].set_ylabel("γ' [deg/s]")
    ax[4].plot(plan.t, plan.alpha / DEG, label="α")
    ax[4].plot(plan.t, plan.delta_e / DEG, label="δe")
    ax[4].set_ylabel("trim α, δe [deg]")
    ax[5].plot(plan.t, plan.phi, label="φ")
    ax[5].axhline(plan.phi_max, color="r", lw=0.8, ls="--", label="φ max")
    ax[5].set_ylabel("trim φ [-]")
    for a in ax[2:]:
        a.set_xlabel("time [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
    for a in ax[3:]:
        a.legend(loc="best")
    handles, labels = ax[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(handles), frameon=False)
    fig.suptitle(f"Ascent plan, {plan.duration:.1f} s (phases: "
                 + "; ".join(f"{s.name} h {s.altitude_start / 1e3:.2f}→{s.altitude_end / 1e3:.2f}"
                             f" km, Ma {s.mach_start:.2f}→{s.mach_end:.2f}"
                             for s in plan.summary) + ")", wrap=True)
    return fig
