"""The finite-element confirmation of a diagnosis (cordsim.gap.confirm), with the analytic model
of test_gap_diagnose standing in for the finite-element runs: where the runs are the physics the
emulators were fitted to, the gaps from the runs equal the emulated ones to the emulators'
error."""

from __future__ import annotations

import json

import numpy as np
import pytest
from test_gap_diagnose import GRID, NOMINAL, NUIS, forward, library, settings, trials_from

from cordsim.gap import confirm
from cordsim.gap.diagnose import diagnose
from cordsim.gap.diagnosis import Diagnosis
from cordsim.gap.fit import discretisation_key


@pytest.fixture(scope="module")
def damaged():
    """A diagnosis of cord-damage data (softening 0.4), pellet I calibrating, II held out, read
    back from its JSON form as the workflow's confirmation reads it."""
    ems = library(["none", "cord_damage", "rate_extension"])
    trials = trials_from({**NOMINAL, "cord_damage.softening": 0.4}, np.random.default_rng(0))
    rep = diagnose(trials, ems, settings())
    return trials, Diagnosis.from_dict(json.loads(json.dumps(rep.to_dict())))


def test_run_points_are_the_fitted_values_over_the_fixed_nuisances(damaged):
    _, rep = damaged
    assert rep.best_candidate == "cord_damage"
    fitted = rep.fitted["cord_damage"].values
    point = confirm.run_point(rep, "candidate", "impact_II#1", {**NUIS, "extra": (2.0, 2.0)})
    assert point["extra"] == 2.0
    assert point["velocity_m_s"] == fitted["impact_II#1"]["velocity_m_s"]
    assert point["cord_damage.softening"] == fitted["impact_II#1"]["cord_damage.softening"]
    base = confirm.run_point(rep, "baseline", "impact_I#2", NUIS)
    assert not [k for k in base if "." in k or k.startswith("discretisation")]
    # a held-out specimen's nuisances are its own refit, the effect the calibration's
    assert fitted["impact_II#1"]["cord_damage.softening"] == fitted["impact_I#1"][
        "cord_damage.softening"]
    with pytest.raises(ValueError, match=r"role = 'best'; allowed: baseline, candidate"):
        confirm.run_point(rep, "best", "impact_I#1", NUIS)
    with pytest.raises(ValueError, match=r"no fitted values of 'none' for trial 'impact_III#1'"):
        confirm.run_point(rep, "baseline", "impact_III#1", NUIS)


def test_runs_of_the_emulated_physics_give_the_emulated_gaps(damaged):
    """One run per trial (each its own specimen). Before: the baseline's gap (~26-28% of the
    peak) from the runs within 2% of the emulated one; after: the candidate's below 5% of it,
    the size of the emulators' error (~0.5% of the peak, test_gap_diagnose); held-out
    shrinkage > 90%."""
    trials, rep = damaged
    curves = {(role, t.name): (GRID, forward(t.case.key, confirm.run_point(rep, role, t.name,
                                                                           NUIS)))
              for role in confirm.ROLES for t in trials}
    out = confirm.confirmation(trials, rep, curves, {}, 0.6)
    assert out["model"] == "cord_damage" and "virtual" in out["source"]
    for part in ("calibration", "held_out"):
        c = out[part]
        assert c["before"] == pytest.approx(c["emulated_before"], rel=0.02)
        assert c["after"] < 0.05 * c["before"]
    assert out["held_out"]["shrinkage"] > 0.9


def test_the_fitted_discretisation_amplitude_adds_the_mode():
    class Mode:
        def predict(self, values):
            return np.full(3, values["cord_scale"])

    run = confirm._Run(np.arange(3.0), np.zeros(3), Mode())
    x, y = run.curve("impact_I", {discretisation_key("impact"): 0.5, "cord_scale": 2.0})
    assert y.tolist() == [1.0, 1.0, 1.0]
    assert run.curve("impact_I", {"cord_scale": 2.0})[1].tolist() == [0.0, 0.0, 0.0]
