"""Unit conversion at the configuration boundary: the longest matching suffix wins."""

import pytest

from cordsim.units import si_mapping, split_unit, to_si


@pytest.mark.parametrize("key, name, factor", [
    ("element_size_mm", "element_size", 1e-3),
    ("face_area_mm2", "face_area", 1e-6),        # not "_mm" applied to "..._mm2"
    ("velocity_mm_s", "velocity", 1e-3),          # not "_s"
    ("velocity_m_s", "velocity", 1.0),
    ("density_kg_m3", "density", 1.0),
    ("beta_per_s", "beta", 1.0),
    ("mu_kPa", "mu", 1e3),
    ("pellet_mass_g", "pellet_mass", 1e-3),
    ("end_time_ms", "end_time", 1e-3),
    ("alpha", "alpha", None),
])
def test_suffix_gives_name_and_factor(key, name, factor):
    assert split_unit(key) == (name, factor)


def test_values_convert_and_dimensionless_pass_through():
    assert to_si("face_area_mm2", [314.0, 78.5]) == pytest.approx([314e-6, 78.5e-6])
    assert to_si("bulk_form", "paper") == "paper"
    assert si_mapping({"length_mm": 25.0, "nu": 0.49}) == pytest.approx({"length": 0.025,
                                                                         "nu": 0.49})
