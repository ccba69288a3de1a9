"""The declared keys [run] earth and [ascent] max_heat_flux_kw_m2 (docs/configuration.md)."""

import pytest

from hypergap.config import load_run_config
from hypergap.validation import InputError
from hypergap.vocabulary import EarthModel


def _cfg(tmp_path, text):
    p = tmp_path / "run.toml"
    p.write_text(text)
    return load_run_config(p)


def test_defaults_are_the_papers_flat_earth_and_no_heating_limit():
    cfg = load_run_config(None)
    assert EarthModel(cfg.run.earth) is EarthModel.FLAT
    assert cfg.ascent.max_heat_flux == 0.0


def test_values_are_read_and_converted(tmp_path):
    cfg = _cfg(tmp_path, '[run]\nearth = "spherical"\n[ascent]\nmax_heat_flux_kw_m2 = 1500.0\n')
    assert EarthModel(cfg.run.earth) is EarthModel.SPHERICAL
    assert cfg.ascent.max_heat_flux == pytest.approx(1.5e6, rel=1e-15)  # kW/m^2 -> W/m^2


@pytest.mark.parametrize("text,key", [
    ('[run]\nearth = "round"\n', "run.earth"),
    ("[run]\nearth = 1\n", "run.earth"),
    ("[ascent]\nmax_heat_flux_kw_m2 = -1.0\n", "ascent.max_heat_flux_kw_m2"),
    ("[ascent]\nmax_heat_flux_kw_m2 = nan\n", "ascent.max_heat_flux_kw_m2"),
    ("[ascent]\nmax_heat_flux_kw_m2 = inf\n", "ascent.max_heat_flux_kw_m2"),
])
def test_bad_values_refused_by_name(tmp_path, text, key):
    with pytest.raises(InputError) as info:
        _cfg(tmp_path, text)
    assert info.value.field == key
    assert key in str(info.value)
