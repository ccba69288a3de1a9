"""The report page says every dropped point and headline finding in words and prints numbers,
not Python reprs (issue 14), from the typed results only (issue 13).

References: exact counts (a 41 x 41 grid has 1681 points; the untrimmed ones are the points
given as such), the issue's own case (the ascent-start controller's margin turns negative at
182.5 s), and the default run's Mach 6 / 25 km modes (results.json) whose engineering form is
worked by hand: -0.000212 +/- 0.0372j, omega_n 0.0372 rad/s.
"""

import re
from types import SimpleNamespace

import numpy as np

from hypergap.analysis.robustness import PlantMargins, PointStatus, RobustnessMap, TheoremCheck
from hypergap.dynamics.modes import ModalAnalysis, Mode
from hypergap.pipeline.report_sections import _modes_table
from hypergap.pipeline.report_summary import _fixed_controllers, _map_points_text, findings
from hypergap.report.html import HtmlReport

#: A Python complex repr such as (-9.325074031836869e-05-0.03793447505117535j) or (6.26+0j).
REPR = re.compile(r"\([-+]?[0-9.e+-]+[-+][0-9.e+-]*j\)")


def _map(no_trim=(), code=PointStatus.NO_TRIM):
    v, h = np.linspace(1800.0, 2400.0, 41), np.linspace(22e3, 28e3, 41)
    status = np.zeros((41, 41), int)
    for a, k in no_trim:
        status[a, k] = code.value
    nan = np.where(status == 0, 0.05, np.nan)
    return RobustnessMap("ascent start", 1933.0, 23495.0, v, h, nan, nan, 0.083,
                         status == 0, status, TheoremCheck(1681 - len(no_trim), 1679, 0, 300,
                                                           1379))


def test_untrimmed_map_points_are_counted_and_located():
    text = _map_points_text(_map(no_trim=((0, 40), (40, 0))))
    assert "41 x 41 = 1681 points, 2 without a plant" in text
    assert "V = 2400 m/s, h = 22000 m" in text and "V = 1800 m/s, h = 28000 m" in text
    assert "marked x on the maps" in text and "trim bounds" in text
    assert _map_points_text(_map()).endswith("41 x 41 = 1681 points, all trimmed.")


def test_untrimmed_map_points_say_why_each_did_not_trim():
    rmap = _map(no_trim=((0, 40), (40, 0)), code=PointStatus.OUT_OF_DOMAIN)
    status = rmap.status.copy()
    status[5, 5] = PointStatus.NOT_CONVERGED.value
    rmap = RobustnessMap(rmap.name, rmap.design_velocity, rmap.design_altitude,
                         rmap.velocities, rmap.altitudes, rmap.ncsm, rmap.nu_gap,
                         rmap.ncsm_design, status == 0, status, rmap.theorem)
    text = _map_points_text(rmap)
    assert "3 without a plant" in text
    assert "2 with Mach or altitude outside the model's domain: V = " in text
    assert "1 with the trim iterations did not converge: V = 1875 m/s, h = 22750 m" in text


def _study(name, t, margin):
    t = np.asarray(t, float)
    margin = np.asarray(margin, float)
    pm = PlantMargins(np.ones(t.size, bool), 0.08 + margin, np.full(t.size, 0.08),
                      np.full(t.size, 0.08), np.ones(t.size, bool))
    return SimpleNamespace(name=name, path=SimpleNamespace(t=t, margins=pm))


def test_neither_fixed_controller_holds_the_whole_ascent():
    t = np.arange(0.0, 300.0, 12.5)  # 182.5 s is sample 14.6: take the time itself
    t = np.sort(np.append(t, 182.5))
    start = _study("ascent start", t, np.where(t < 182.5, 0.02, -0.01))
    end = _study("terminal point", t, np.where(t < 100.0, -0.02, 0.01))
    text = _fixed_controllers(SimpleNamespace(robustness=(start, end)))
    assert text.startswith("Neither fixed controller keeps a positive gap margin for the "
                           "whole ascent")
    assert "ascent start" in text and "first turns negative at t = 182.5 s" in text
    assert "first turns negative at t = 0.0 s" in text
    one = _fixed_controllers(SimpleNamespace(robustness=(_study("ascent start", t,
                                                                np.full(t.size, 0.01)),)))
    assert "keeps a positive gap margin over the whole ascent" in one


def test_findings_skip_the_stages_a_run_does_not_have():
    # a model-file run without the issue-16 stages, heating or robustness studies
    env = SimpleNamespace(shape=(2, 2), ok=np.ones((2, 2), bool), mach=np.array([6.0, 7.0]),
                          altitude=np.array([25e3, 26e3]))
    o = SimpleNamespace(robustness=(), schedule=None, fidelity=None, boundaries=None,
                        heating=None, envelope=env, maps=())
    assert findings(o) == ["Trim envelope: 4 of the 2 x 2 = 4 grid points trimmed."]


def _mode(name, eigs):
    eigs = np.asarray(eigs, complex)
    wn = float(np.sqrt(abs(np.prod(eigs)))) if eigs.size == 2 else float(abs(eigs[0]))
    zeta = float(-np.sum(eigs).real / (2 * wn)) if eigs.size == 2 else -float(np.sign(
        eigs[0].real))
    return Mode(name, eigs, wn, zeta, bool(np.any(eigs.real > 0)), {})


def test_modes_table_prints_engineering_numbers_in_column_groups():
    sp = _mode("short period", [-1.317911428846492, 1.2008992727398196])
    ph = _mode("phugoid", [-0.0002116267765035042 - 0.037248856056224765j,
                           -0.0002116267765035042 + 0.037248856056224765j])
    hm = _mode("height", [0.002198854095980084])
    modes = ModalAnalysis(poles=np.array([]), zeros=np.array([]),
                          rhp_poles=np.array([0.002198854095980084, 1.2008992727398196]),
                          rhp_zeros=np.array([6.262780500472612 + 0j]), short_period=sp,
                          phugoid=ph, height=hm, participation=np.zeros((0, 0)),
                          state_names=())
    o = SimpleNamespace(trim_rows=(SimpleNamespace(mach=6.0, altitude=25e3, modes=modes),))
    rep = HtmlReport("t")
    rep.section("S").table(_modes_table(o))
    page = rep.render()
    assert REPR.search("(-9.325074031836869e-05-0.03793447505117535j)")  # the repr
    assert REPR.search("[(6.262780500472612+0j)]")
    assert not REPR.search(page) and "+0j" not in page
    assert "\u22120.000212\u00a0\u00b1\u00a00.0372j" in page  # the phugoid pair, printed once
    assert "0.0372</td>" in page  # its omega_n [rad/s]
    assert "6.26</td>" in page  # the RHP zero, not cut off
    assert page.count("<colgroup") == 5 and "\u03c9n [rad/s]" in page
    assert ">right half plane</th>" in page and ">short period</th>" in page
