"""nu-gap fidelity of a surrogate against its original model, and the refinement loop."""

import numpy as np
import pytest

from hypergap.analysis.fidelity import loop_plants, model_gap, refine_surrogate
from hypergap.dynamics import TrimBounds
from hypergap.flightcontrol import Perturbation
from hypergap.robust import nu_gap
from hypergap.surrogate.build import SurrogateSettings, build_surrogate
from hypergap.units import DEG
from hypergap.validation import InputError

BOUNDS = TrimBounds(alpha=(-2 * DEG, 8 * DEG), delta_e=(-20 * DEG, 20 * DEG), phi=(0.0, 1.2))
SCALE = dict(input_scale=[5 * DEG, 0.2], output_scale=[5.0, DEG, 50.0, DEG, DEG])
V = np.linspace(1990.0, 2300.0, 6)
H = np.linspace(25_000.0, 27_000.0, 6)
DB = {"alpha": (-2 * DEG, 8 * DEG), "delta_e": (-20 * DEG, 20 * DEG), "mach": (6.0, 8.0),
      "phi": (0.0, 1.2), "altitude": (24e3, 28e3)}


def test_gap_of_a_model_to_itself_is_zero_and_grows_with_a_perturbation(toy):
    """delta_nu(P, P) = 0 (a metric); a 2 % and a 10 % lift change give nonzero gaps, the
    larger one the larger gap (the chordal distance grows with |P1 - P2| for small
    perturbations, Vinnicombe 2001 ch. 3)."""
    same = model_gap(toy, toy, V, H, bounds=BOUNDS, **SCALE)
    assert same.ok.all()
    np.testing.assert_allclose(same.nu, 0.0, atol=1e-6)  # the H-inf tolerance
    small = model_gap(Perturbation(CL=1.02).apply(toy), toy, V, H, bounds=BOUNDS, **SCALE)
    large = model_gap(Perturbation(CL=1.10).apply(toy), toy, V, H, bounds=BOUNDS, **SCALE)
    assert np.all(small.nu > 1e-4) and np.all(large.nu > small.nu)
    assert small.max_nu >= np.nanmax(small.nu)  # upper bounds
    # the pairing is per condition: equal to the direct nu-gap of the two plants
    lp_a = loop_plants(Perturbation(CL=1.02).apply(toy), V[:1], H[:1], bounds=BOUNDS, **SCALE)
    lp_b = loop_plants(toy, V[:1], H[:1], bounds=BOUNDS, **SCALE)
    assert small.nu[0] == pytest.approx(nu_gap(lp_a.plants[0], lp_b.plants[0]).value, abs=1e-9)
    np.testing.assert_allclose(small.points[:, 4], H)  # database coordinates of the trims


def toy_func(toy):
    def func(x):
        return toy.evaluate(x[:, 0], x[:, 1], x[:, 2], x[:, 3], x[:, 4])
    return func


@pytest.fixture(scope="module")
def crude(toy):
    s = SurrogateSettings(n_samples=40, n_validation=30, screening_iterations=16, n_bootstrap=20,
                          lhs_outer=2, max_terms=4, compare_paper=False, target_vaf=99.99)
    return build_surrogate(toy_func(toy), DB, s)


def test_refinement_respects_the_budget_and_reports_rounds(toy, toy_vehicle, crude):
    seen = []
    out = refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, target=1e-9,
                           bounds=BOUNDS, max_rounds=2, samples_per_round=12, seed=5, **SCALE,
                           progress=lambda d, n: seen.append((d, n)))
    # a target no fit of <= 4 terms meets: the whole budget is spent and reported
    assert not out.met and out.rounds == 2 and out.samples_added == 24
    # issue 14: steps reference plants, nu-gap before, 2 rounds, in order, ending at the total
    assert seen[:-1] == [(0, 4), (1, 4), (2, 4), (3, 4), (4, 4)] and seen[-1] == (4, 4)
    assert out.added_points.shape == (24, 5) and len(out.history) == 3
    assert out.history[0] == pytest.approx(out.before.max_nu)
    # the best round's surrogate is kept
    assert out.after.max_nu == pytest.approx(min(out.history))
    assert out.surrogate.training.n_points == crude.training.n_points + 12 * out.best_round
    # a target already met: no round
    seen.clear()
    easy = refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, target=0.99,
                            bounds=BOUNDS, max_rounds=3, samples_per_round=12, **SCALE,
                            progress=lambda d, n: seen.append((d, n)))
    assert easy.met and easy.rounds == 0 and easy.samples_added == 0
    assert seen[-1] == (5, 5) and seen[-2] == (2, 5)  # the rounds not needed end the bar
    assert easy.after is easy.before
    with pytest.raises(InputError, match="samples_per_round"):
        refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, target=0.1,
                         bounds=BOUNDS, max_rounds=1, samples_per_round=1, **SCALE)
    with pytest.raises(InputError, match="target"):
        refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, target=np.nan,
                         bounds=BOUNDS, max_rounds=1, samples_per_round=4, **SCALE)


def test_corridor_gradients_enter_the_refit_and_pull_its_derivatives(toy, toy_vehicle, crude):
    """With the reference's values and partials along a corridor (gradient-enhanced least
    squares, Roderick, Anitescu & Fischer 2010) the refitted surrogate's partials there are
    closer to the reference's than those of the value-only refit of the same samples."""
    from hypergap.analysis.fidelity import corridor_gradients
    from hypergap.vocabulary import COEFFICIENT_NAMES

    lp = loop_plants(toy, V, H, bounds=BOUNDS, **SCALE)
    corridor = lp.points[lp.ok]
    grads = corridor_gradients(toy, corridor)
    assert set(grads) == set(COEFFICIENT_NAMES) and grads["CL"].n_points == corridor.shape[0]
    kw = dict(target=1e-9, bounds=BOUNDS, max_rounds=1, samples_per_round=12, seed=5, **SCALE)
    plain = refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, **kw)
    ge = refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, corridor=corridor,
                          gradient_weight=1.0, **kw)
    assert ge.rounds == 1 and ge.samples_added == plain.samples_added

    def grad_err(res):
        if res.best_round == 0:
            return np.inf
        return sum(float(np.linalg.norm(res.surrogate.fits[k].polynomial.gradient(*corridor.T)
                                        - grads[k].gradients)) for k in COEFFICIENT_NAMES)
    assert ge.surrogate.gradient_data["CL"].n_points == corridor.shape[0]
    assert grad_err(ge) < grad_err(plain)
    with pytest.raises(InputError, match="gradient_weight"):
        refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, corridor=corridor,
                         gradient_weight=-1.0, **kw)


def test_corridor_correction_lowers_the_gap_at_points_between_the_corridor(toy, toy_vehicle,
                                                                         crude):
    """The local corridor correction, fitted to the residuals of the crude (4-term) fits in
    value and gradient at the reference's own trims midway between the judged conditions
    (corridor_trims), lowers the largest nu-gap at the judged conditions below that of the same
    refit without it; the kept surrogate's model file carries the correction (format 3)."""
    from hypergap.analysis.fidelity import corridor_trims
    from hypergap.surrogate.modelfile import FORMAT_CORRECTION, dumps_model_file
    from hypergap.surrogate.refinement import CorrectionSettings

    corridor = corridor_trims(toy, 0.5 * (V[1:] + V[:-1]), 0.5 * (H[1:] + H[:-1]),
                              bounds=BOUNDS)
    assert corridor.shape == (V.size - 1, 5)
    kw = dict(target=1e-9, bounds=BOUNDS, max_rounds=1, samples_per_round=12, seed=5,
              corridor=corridor, **SCALE)
    plain = refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H, **kw)
    corrected = refine_surrogate(crude, toy_func(toy), toy_vehicle, toy, V, H,
                                 correction=CorrectionSettings(), **kw)
    assert plain.surrogate.correction is None
    assert corrected.best_round == 1 and corrected.surrogate.correction is not None
    nu_plain = min(plain.history[1], plain.history[0])
    assert corrected.after.max_nu < 0.5 * nu_plain  # measured 0.0032 against 0.0136
    mf = corrected.surrogate.model_file(toy_vehicle)
    assert dumps_model_file(mf).startswith(f'format = "{FORMAT_CORRECTION}"')


def test_corridor_conditions_lie_between_the_judged_samples_and_skip_repeats():
    """Corridor conditions at 1/6, 1/2, 5/6 of each interval between judged samples: every
    judged sample lies midway between two corridor conditions, none coincides with a judged
    one, and a cruise that repeats one condition gets none (no data at a judged point)."""
    from types import SimpleNamespace

    from hypergap.analysis.ascent_path import path_samples
    from hypergap.pipeline.ascent_robustness import corridor_conditions

    n, cruise = 241, 60
    s = np.minimum(np.arange(n), n - 1 - cruise) / (n - 1 - cruise)  # climb, then cruise
    plan = SimpleNamespace(t=np.arange(n, dtype=float), velocity=1900.0 + 400.0 * s,
                           altitude=23_500.0 + 3000.0 * s, flight_path_angle=0.01 * (1 - s),
                           alpha=0.01 + 0.004 * s, delta_e=0.17 + 0.0 * s, phi=0.4 + 0.2 * s)
    judged = path_samples(plan, 12)
    v, h, g, guess = corridor_conditions(plan, judged)
    assert guess.shape == (v.size, 3) and h.size == v.size == g.size
    t_judged = judged.t
    t_corr = np.interp(v, plan.velocity[: n - cruise], plan.t[: n - cruise])
    step = np.diff(t_judged)[0]
    # in the climb: one corridor condition 1/6 of a judged interval on each side of a sample
    for tj in t_judged[1:-1][t_judged[1:-1] < n - 1 - cruise - step]:
        d = np.sort(np.abs(t_corr - tj))[:2]
        # judged and corridor indices are both rounded to the plan's 1 s samples: +-1 s
        np.testing.assert_allclose(d, step / 6, atol=1.0)
    span_v, span_h = np.ptp(plan.velocity), np.ptp(plan.altitude)
    gap = np.min(np.maximum(np.abs(v[:, None] - judged.velocity) / span_v,
                            np.abs(h[:, None] - judged.altitude) / span_h), axis=1)
    assert np.all(gap > 1e-3)
    assert np.all(v < plan.velocity[-1] - 1e-6)  # the repeated cruise condition is left out
