"""Indentation case: preload trigger, support/indenter balance, run planning and the
post-processing (force at compressions, mesh-study table, reproduction rows, Fig. 6)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from cordsim.config.validate import ConfigError, validate_config
from cordsim.mesh import MeshSpec, build
from cordsim.plan.indentation import convergence_table, mass_scaling_check, plan
from cordsim.reporting.plots.indentation import NO_DATA_NOTE, fig6
from cordsim.scenarios.common import y_extent
from cordsim.scenarios.indentation import apply_preload, indent
from cordsim.scenarios.indentation_metrics import (FORCE_WINDOW, excess_variation, force_at,
                                                   inertia_summary)
from cordsim.scenarios.indentation_model import build_model
from cordsim.scenarios.indentation_settings import IndentationSetup
from cordsim.validation.indentation import reproduction_rows, within_sd_limit

ROOT = Path(__file__).resolve().parents[1]
MATERIALS = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["materials"]
STUDY = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["indentation"]
SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())

#: small, cheap model: the paper's porcine section, 10 mm long, 1.5 mm elements (66 hexes);
#: 5 /s mass-scaled to 10 us and a 0.05 N preload keep it to a few thousand cycles
SETUP = IndentationSetup(rate=5.0, final_compression=0.12, preload=0.05, target_dt=10e-6)


@pytest.fixture(scope="module")
def indented():
    """(mesh, model, preload, state at the preload, dataset of the indentation phase)."""
    mesh = build(MeshSpec("indentation", 4.5e-3, 3.15e-3, 0.13e-3, 10e-3, 1.5e-3, "quarter"))
    model = build_model(mesh, {p: MATERIALS[p] for p in ("cord", "pia")}, SETUP)
    pre = apply_preload(model, SETUP)
    x_pre = model.engine.x.copy()
    ds = indent(model, pre, SETUP, progress=False)
    return mesh, model, pre, x_pre, ds


def test_preload_phase_ends_at_the_preload_force(indented):
    """The trigger fires on the first cycle whose full-specimen force, averaged over the last 2%
    of travel, reaches 0.05 N, so the overshoot is one cycle's change of that mean (5%: bounds
    it loosely). At the trigger the highest pia node under the face sits on it and the lowest on
    the support, each within 20 um (penalty penetration g = f dt^2 / (0.1 m): ~5 um here), so the
    depth after preload that compression is measured from is the deformed specimen's depth to
    40 um of 4-5 mm (1%), once the half window of travel between preload and trigger is added."""
    mesh, model, pre, x_pre, ds = indented
    assert SETUP.preload <= pre.force <= 1.05 * SETUP.preload
    outer = mesh.node_sets["outer"]
    y_face = y_extent(mesh)[1] - model.travel(pre.trigger_time)  # x_pre is the state then
    xo = x_pre[outer]
    under_face = np.hypot(xo[:, 0], xo[:, 2]) < math.sqrt(SETUP.face_area / math.pi) - SETUP.fillet
    top, bottom = xo[under_face, 1].max(), xo[:, 1].min()
    assert top == pytest.approx(y_face, abs=20e-6)
    assert bottom == pytest.approx(y_extent(mesh)[0], abs=20e-6)
    # the preload is dated at the centre of its averaging window, half a window of travel
    # before that state
    travel = model.travel(pre.trigger_time) - model.travel(pre.time)
    assert travel == pytest.approx(0.5 * FORCE_WINDOW * model.depth0, rel=0.05)
    assert top - bottom == pytest.approx(pre.depth - travel, rel=0.01)
    # the indentation histories start there: half a window, then one output step (the first
    # row, a single cycle's force, is dropped), up to 1.5 steps (the row is a step's middle)
    c0 = travel / pre.depth + SETUP.output_step
    assert c0 - 0.5 * SETUP.output_step <= ds["compression"].values[0] <= c0 + SETUP.output_step


def test_support_reaction_balances_indenter_force(indented):
    """No body force and no y constraint on the symmetry planes, so support force - indenter
    force = rate of change of the cord's y momentum. Once inertia is negligible (kinetic/internal
    < 2%, the usual quasi-static bar being 5-10%; past the preload transient at 5% compression)
    the two forces averaged over 2% compression windows, which smooth the per-cycle chatter of
    the few contact nodes of this coarse mesh, agree to 5%. And cycle by cycle the balance is
    exact: over 100 more cycles the sum of the kicks m (v_{n+1/2} - v_{n-1/2}) equals the sum
    of dt_n (F_support - F_indenter) of the two force channels to round-off (1e-9 of the
    impulse), so neither channel misses or mis-signs a force."""
    mesh, model, pre, x_pre, ds = indented
    assert inertia_summary(ds)["max_kinetic_internal_ratio"] < 0.02
    fi, fs = ds["indenter_force"].values, ds["support_force"].values
    late = ds["compression"].values >= 0.05
    width = int(round(0.02 / SETUP.output_step))
    kernel = np.ones(width) / width
    mean_i, mean_s = (np.convolve(f[late], kernel, "valid") for f in (fi, fs))
    assert np.max(np.abs(mean_s / mean_i - 1.0)) < 0.05

    eng = model.engine
    kicks = balance = impulse = 0.0
    for _ in range(100):
        dt_prev, v_prev = eng.dt_half, eng.v[:, 1].copy()
        dt_n = 0.5 * (dt_prev + eng.cycle())  # the kick of v_{n-1/2} -> v_{n+1/2}
        # m dv of the kick, with the mass the kick used (dynamic scaling may have raised it)
        kicks += model.factor * float(eng.mass @ (eng.v[:, 1] - v_prev))
        balance += dt_n * (model.support_force() - model.indenter_force())
        impulse += dt_n * model.indenter_force()
    assert kicks == pytest.approx(balance, abs=1e-9 * impulse)


def test_setup_rejects_bad_input():
    base = {"rate_per_s": 5.0, "final_compression": 0.7}
    assert IndentationSetup.from_config(base).rate == 5.0
    with pytest.raises(ValueError, match="unknown key.*preload_kN"):
        IndentationSetup.from_config({**base, "preload_kN": 0.2})
    with pytest.raises(ValueError, match=r"rate_per_s = -1.0 .*\(0, 1e4\]"):
        IndentationSetup.from_config({**base, "rate_per_s": -1.0})
    with pytest.raises(ValueError, match=r"fillet = 0.003 .*\[0, 0.002498\) m"):
        IndentationSetup.from_config({**base, "fillet_mm": 3.0})  # face radius is 2.5 mm
    with pytest.raises(ValueError, match=r"target_dt = -2e-06"):
        IndentationSetup.from_config({**base, "target_dt_us": -2.0})
    with pytest.raises(ValueError, match=r"mass_scaling = 'always' .*\('initial', 'dynamic'\)"):
        IndentationSetup.from_config({**base, "mass_scaling": "always"})


def test_plan_names_every_run_once():
    """Six main runs (3 rates x 2 readings); the 0.45 mm mesh-study run is the main 50 /s run of
    the default reading; the mass check adds one less-scaled, shorter run."""
    section = STUDY
    p = plan(section, MATERIALS)
    assert len(p.main) == 6 and len(p.runs) == 6 + 2 + 1
    study = "indentation_h0.45_t0.13_quarter"
    assert p.mesh_study[study] == p.main[(50.0, "overstress")] == f"{study}_overstress_r50"
    scaled, reference = p.mass_check
    assert scaled == p.main[(0.5, "overstress")]
    assert reference == f"{study}_overstress_r0.5_dt40us"
    assert p.runs[reference]["setup"]["final_compression"] == pytest.approx(0.62)
    cord = p.runs[p.main[(5.0, "normalized")]]["materials"]["cord"]
    assert cord["viscoelastic"]["reading"] == "normalized"
    bad = {**section, "mass_scaling_check": {**section["mass_scaling_check"],
                                             "target_dt_us": 100.0}}
    with pytest.raises(ValueError, match="mass_scaling_check.target_dt_us = 100.0"):
        plan(bad, MATERIALS)


def test_bad_indentation_value_is_named():
    """A bad indentation value is reported with its key path by the study schema."""
    schema = {"type": "object",
              "properties": {"indentation": SCHEMA["properties"]["indentation"]},
              "$defs": SCHEMA["$defs"]}
    validate_config({"indentation": STUDY}, schema)
    bad = {**STUDY, "model": {**STUDY["model"], "indenter_friction": 2.0}}
    with pytest.raises(ConfigError, match="indentation.model.indenter_friction = 2.0"):
        validate_config({"indentation": bad}, schema)


def _synthetic(compression, force, support=None, size_mm=0.45):
    """A dataset with the variables the post-processing reads."""
    n = len(compression)
    ds = xr.Dataset({
        "compression": ("time", np.asarray(compression, float)),
        "indenter_force": ("time", np.asarray(force, float)),
        "support_force": ("time", np.asarray(force if support is None else support, float)),
        "kinetic_internal_ratio": ("time", np.full(n, 1e-3)),
        "element_volume": ("element", np.array([1.0, 1.0, 2.0, 0.5])),
        "element_part": ("element", np.array([0, 0, 0, 1])),
    }, coords={"part": ["cord", "pia"]})
    ds.attrs.update(element_size_mm=size_mm, n_elements=4, target_dt_s=np.nan,
                    added_mass_full_kg=0.0)
    return ds


def test_force_at_convergence_and_excess_variation():
    """Exact on a linear force; excess variation 0 for a monotonic curve and (TV / rise - 1)
    for a wiggle: F = 0, 1, 0.5, 2 has TV 3 over a rise of 2, so 0.5."""
    c = np.linspace(0.0, 0.6, 61)
    fine, coarse = _synthetic(c, 0.1 + 2.0 * c), _synthetic(c, 0.1 + 2.2 * c, size_mm=0.8)
    assert force_at(fine, [0.1, 0.5]) == pytest.approx([0.3, 1.1], rel=1e-12)
    with pytest.raises(ValueError, match="compressions = 0.7"):
        force_at(fine, [0.7])
    assert excess_variation(fine, 0.1, 0.5) == pytest.approx(0.0, abs=1e-12)
    assert excess_variation(_synthetic([0, 0.1, 0.2, 0.3], [0, 1, 0.5, 2]), 0, 0.3) == 0.5
    table = convergence_table({0.45: fine, 0.8: coarse}, [0.1, 0.5])
    row = table[(table.element_size_mm == 0.8) & (table.compression == 0.5)].iloc[0]
    assert row.rel_diff_to_finest == pytest.approx(1.2 / 1.1 - 1.0, rel=1e-9)
    check = mass_scaling_check(coarse, fine, 0.5)
    assert check["force_rel_diff"] == pytest.approx(1.2 / 1.1 - 1.0, rel=1e-9)


def test_reproduction_rows_and_sd_limit():
    """Pia share 0.5 / 4.5 of the synthetic volume; no curves: no limit. The model F = c against
    a corridor of SD 0.01 whose mean is c up to 0.4 and 1.2 c beyond (0.09 N off at 0.45): the
    last compression inside is 0.4."""
    c = np.linspace(0.0, 0.8, 81)
    runs = {rate: _synthetic(c, c) for rate in (0.5, 5.0, 50.0)}
    paper = {"pia_area_fraction": 7.0, "indentation_within_one_sd_limit_compression": 60.0,
             "indentation_agreement_limit_compression": 60.0,
             "indentation_divergence_onset_compression": 60.0}
    rows = pd.DataFrame(reproduction_rows(runs, [], paper)).set_index("quantity")
    assert rows.loc["pia_area_fraction", "project"] == pytest.approx(100 * 0.5 / 4.5)
    assert math.isnan(rows.loc["indentation_within_one_sd_limit_compression", "project"])
    ce = np.linspace(0.05, 0.7, 14)
    curve = pd.DataFrame({"compression_rate": 5.0, "transverse_compression": ce,
                          "force": np.where(ce > 0.4, 1.2 * ce, ce), "force_sd": 0.01})
    assert within_sd_limit(runs[5.0], curve) == pytest.approx(0.4)
    curves = [curve.assign(compression_rate=r) for r in (0.5, 5.0, 50.0)]
    rows = pd.DataFrame(reproduction_rows(runs, curves, paper)).set_index("quantity")
    assert rows.loc["indentation_within_one_sd_limit_compression", "project"] == \
        pytest.approx(40.0)


def test_fig6_says_when_no_experimental_curves_are_bundled():
    c = np.linspace(0.0, 0.7, 30)
    runs = {(rate, reading): _synthetic(c, rate * c) for rate in (0.5, 5.0)
            for reading in ("overstress", "normalized")}
    fig = fig6(runs, "overstress", [], 0.6)
    ax = fig.axes[0]
    assert NO_DATA_NOTE in ax.get_title()
    assert len(ax.lines) == 4 + 1  # four model curves and the 60% mark


@pytest.mark.slow
def test_mass_scaling_check_passes_on_a_coarse_model():
    """The mass-scaling criterion (force within 1% of a run with less scaling) on the 66-element model at 5 /s, preload 0.2 N: mass scaled to 10 us
    (the pia ~90x its mass: it alone sets the step) against 5 us, force at 10, 20 and 30%
    compression within 1% and kinetic / internal energy below 1%. Measured 0.4-0.6% (forces at
    equal travel agree to 0.1-0.5% for 10, 5, 2.5 us and no scaling, with or without mass
    scaling the per-cycle force chatters by 7-8%: the mean-force readings and the averaged
    preload trigger are what make the check pass; one instantaneous sample per output step and
    an instantaneous trigger gave 3.5-7%; kinetic / internal 0.2%)."""
    mesh = build(MeshSpec("indentation", 4.5e-3, 3.15e-3, 0.13e-3, 10e-3, 1.5e-3, "quarter"))
    materials = {p: MATERIALS[p] for p in ("cord", "pia")}
    runs = []
    for target in (10e-6, 5e-6):
        setup = IndentationSetup(rate=5.0, final_compression=0.32, preload=0.2, target_dt=target)
        model = build_model(mesh, materials, setup)
        ds = indent(model, apply_preload(model, setup), setup, progress=False)
        ds.attrs.update(target_dt_s=target, added_mass_full_kg=model.factor *
                        model.engine.added_mass)
        runs.append(ds)
    for checkpoint in (0.1, 0.2, 0.3):
        check = mass_scaling_check(runs[0], runs[1], checkpoint)
        print(checkpoint, check)
        assert abs(check["force_rel_diff"]) < 0.01
        assert check["max_kinetic_internal_ratio_scaled"] < 0.01
