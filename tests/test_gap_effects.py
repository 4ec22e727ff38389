"""The effect catalogue (cordsim.gap.effects): table, ranges, apply() and its errors."""

from __future__ import annotations

import copy
import csv

import numpy as np
import pytest
import yaml

from cordsim.gap.effects import CANDIDATES, OUTSIDE, SUPPORT, apply, effects_table_path
from cordsim.materials import build

CONFIG = effects_table_path().parents[2] / "config" / "config.yaml"
MATERIALS = yaml.safe_load(CONFIG.read_text())["materials"]
ALL = {**CANDIDATES, **OUTSIDE}
#: the effects on a material (the support's: tests/test_solver_mounted_support.py)
ON_MATERIALS = {n: e for n, e in ALL.items() if e.part != SUPPORT}


def off_values(effect):
    return {p.name: p.off for p in effect.parameters}


def mid_values(effect):
    return {p.name: 0.5 * (p.low + p.high) for p in effect.parameters}


def response(material, n=10):
    """Stress, c, w of one point along a compression-shear history then back (a small driver
    through the contract kernel; the largest principal strain reaches ~0.5, past every pia
    failure strain)."""
    state, out = material.new_state(1), []
    for a in np.concatenate([np.linspace(0.0, 0.5, n), np.linspace(0.5, 0.1, n)]):
        F = np.diag([1.0 - a, 1.0 + 0.7 * a, 1.0 + 0.3 * a])
        F[0, 1] = 0.5 * a
        sigma, c, w = material.kernel(material.params, state, 0, F, 1e-4)
        out.append(np.concatenate([sigma, [c, w]]))
    return np.array(out)


def test_module_docstring_example_runs():
    import doctest

    import cordsim.gap.effects

    assert doctest.testmod(cordsim.gap.effects).failed == 0


def test_numpy_scalars_are_accepted():
    values = {"G": np.float32(0.125), "beta_per_s": np.int64(2000)}
    out = apply(MATERIALS, {"rate_extension": values})
    assert out["cord"]["viscoelastic"]["prony"][-1] == {"G": 0.125, "beta_per_s": 2000.0}


def test_catalogue_names_parts_and_sizes():
    assert set(CANDIDATES) == {"rate_extension", "cord_damage", "pia_failure", "fluid_flow"}
    assert len(OUTSIDE) >= 2 and not set(OUTSIDE) & set(CANDIDATES)
    for name, e in ALL.items():
        assert e.name == name and e.part in ("cord", "pia", SUPPORT) and e.description
        assert 1 <= len(e.parameters) <= 3  # at most three parameters per effect (docs/gap.md)
        for p in e.parameters:
            assert p.low <= p.high and p.source and p.unit


def test_table_rows_are_the_catalogue():
    """data/gap/effects.csv holds every parameter once, with a source and a reason."""
    with open(effects_table_path(), newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["effect"], r["parameter"]) for r in rows] == [
        (e.name, p.name) for e in ALL.values() for p in e.parameters]
    assert all(r["reason"] and r["scale"] in ("linear", "log") for r in rows)


@pytest.mark.parametrize("name", list(ON_MATERIALS))
def test_off_values_give_the_baseline_response(name):
    """apply() with every parameter at its off value: the built material responds exactly like
    the baseline (stress, wave speed and energy along a loading-unloading history)."""
    effect = ALL[name]
    out = apply(MATERIALS, {name: off_values(effect)})
    got = response(build(out[effect.part]))
    ref = response(build(MATERIALS[effect.part]))
    np.testing.assert_array_equal(got, ref)


@pytest.mark.parametrize("name", list(ON_MATERIALS))
def test_mid_range_values_change_the_response(name):
    """The same history with mid-range values differs from the baseline by more than 1e-6 of the
    largest stress (every effect acts; fluid_flow's is slow at literature permeabilities)."""
    effect = ALL[name]
    out = apply(MATERIALS, {name: mid_values(effect)})
    got = response(build(out[effect.part]))
    ref = response(build(MATERIALS[effect.part]))
    assert abs(got[:, :6] - ref[:, :6]).max() > 1e-6 * abs(ref[:, :6]).max()


def test_apply_keeps_its_input_and_other_parts():
    before = copy.deepcopy(MATERIALS)
    out = apply(MATERIALS, {"rate_extension": {"G": 0.1, "beta_per_s": 3000.0}})
    assert MATERIALS == before
    assert out["pia"] == MATERIALS["pia"] and out["pia_linear"] == MATERIALS["pia_linear"]
    assert out["cord"]["viscoelastic"]["prony"][-1] == {"G": 0.1, "beta_per_s": 3000.0}
    assert len(out["cord"]["viscoelastic"]["prony"]) == 4


def test_two_effects_on_the_cord_and_one_on_the_pia_compose():
    """rate_extension + cord_damage + fluid_flow on the cord and pia_failure on the pia in one
    call: the cord spec carries the fourth Prony term and both sub-mappings, and on the loading
    path (eta = 1 there) the cord responds like rate_extension alone up to the drainage's share."""
    chosen = {"rate_extension": {"G": 0.1, "beta_per_s": 3000.0},
              "cord_damage": mid_values(CANDIDATES["cord_damage"]),
              "pia_failure": mid_values(CANDIDATES["pia_failure"]),
              "fluid_flow": mid_values(CANDIDATES["fluid_flow"])}
    out = apply(MATERIALS, chosen)
    cord = out["cord"]
    assert len(cord["viscoelastic"]["prony"]) == 4 and {"damage", "drainage"} <= set(cord)
    assert "failure" in out["pia"]
    assert build(cord).name == "ogden+damage+drainage" and build(out["pia"]).name == "ogden+failure"
    two = apply(MATERIALS, {k: chosen[k] for k in ("rate_extension", "cord_damage")})
    one = apply(MATERIALS, {"rate_extension": chosen["rate_extension"]})
    got, ref = response(build(two["cord"])), response(build(one["cord"]))
    np.testing.assert_array_equal(got[:10, :6], ref[:10, :6])  # loading: damage inactive
    # unloading softer: the shear stress (isochoric; the normal ones carry the large pressure)
    assert abs(got[10:, 3] - ref[10:, 3]).max() > 0.01 * abs(ref[:, 3]).max()


@pytest.mark.parametrize("effects, words", [
    ({"tearing": {}}, ["'tearing'", "unknown", "rate_extension"]),
    ({"rate_extension": {"G": 0.3, "beta_per_s": 3000.0}},
     ["rate_extension", "G = 0.3", "[0, 0.25]"]),
    ({"rate_extension": {"G": 0.1, "beta_per_s": 50.0}}, ["beta_per_s = 50", "[1000, 10000]"]),
    ({"pia_failure": {"failure_strain": 0.1, "band_strain": 0.05, "residual": 0.05}},
     ["pia_failure", "failure_strain = 0.1", "[0.2, 0.48]"]),
    ({"cord_damage": {"softening": 0.2, "energy_scale_Pa": 100.0}},
     ["cord_damage", "missing", "beta"]),
    ({"fluid_flow": {"nu_drained": 0.35, "permeability": 1e-12, "drainage_length_mm": 1.0}},
     ["fluid_flow", "unknown parameter 'permeability'", "permeability_m4_per_N_s"]),
    ({"cord_stiffness": {"mu_scale": True}}, ["cord_stiffness", "mu_scale = True"]),
    ({"cord_stiffness": {"mu_scale": float("nan")}}, ["mu_scale = nan"]),
])
def test_apply_rejects_bad_names_and_values_with_the_reason(effects, words):
    with pytest.raises(ValueError) as err:
        apply(MATERIALS, effects)
    for w in words:
        assert w in str(err.value)


def test_apply_rejects_a_combination_the_material_cannot_take():
    """fluid_flow on a cord whose own nu is below the drained value: the combined spec is checked
    and the error names the effect and the key."""
    soft = {**MATERIALS, "cord": {**MATERIALS["cord"], "nu": 0.3}}
    with pytest.raises(ValueError, match=r"fluid_flow.*materials\.cord\.drainage\.nu_drained"):
        apply(soft, {"fluid_flow": mid_values(CANDIDATES["fluid_flow"])})


def test_fluid_flow_time_constants_over_the_literature_ranges():
    """The numbers quoted in fluid_flow's description: over the corners of the ranges (Table 1
    cord moduli) the shortest tau is 1.2 s (nu_d 0.45, k 1e-11, L 0.5 mm), so a 25 ms impact
    relaxes at most 1 - exp(-0.025 / tau) ~ 2% and the 1.44 s of the 0.5 /s indentation ~70%."""
    from cordsim.materials.moduli import bulk_from_shear
    from cordsim.materials.poroviscous import time_constant

    mu0 = 209.0 * 7.52 / 2.0
    p = {q.name: q for q in CANDIDATES["fluid_flow"].parameters}
    taus = [time_constant(bulk_from_shear(mu0, nu), mu0, k, L * 1e-3)
            for nu in (p["nu_drained"].low, p["nu_drained"].high)
            for k in (p["permeability_m4_per_N_s"].low, p["permeability_m4_per_N_s"].high)
            for L in (p["drainage_length_mm"].low, p["drainage_length_mm"].high)]
    assert min(taus) == pytest.approx(1.17, rel=0.01) and max(taus) > 1e7
    assert -np.expm1(-0.025 / min(taus)) == pytest.approx(0.021, abs=0.001)
    assert -np.expm1(-1.44 / min(taus)) == pytest.approx(0.71, abs=0.01)
