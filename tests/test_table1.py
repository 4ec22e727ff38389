"""Table 1 beside the fits and the material rows of the reproduction table
(cordsim.fitting.table1)."""

from __future__ import annotations

import pandas as pd
import pytest

from cordsim.fitting.table1 import comparison_table, reproduction_rows

CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0}


def test_table1_puts_fit_beside_paper_truth_and_source():
    fit = {"params": {"mu": 220.0, "alpha": 7.52}, "r2_overall": 0.985,
           "convergence_curve_change": 1e-5, "curves": [
        {"strain_rate_per_s": 0.32, "r2": 0.99, "rmse_Pa": 900.0, "source": "virtual"},
        {"strain_rate_per_s": 2.83, "r2": 0.98, "rmse_Pa": 1100.0, "source": "virtual"}]}
    t = comparison_table({"cord": fit}, {"cord": CORD}).set_index(["quantity", "case"])
    mu = t.loc[("mu", "")]
    assert (mu["paper"], mu["truth"], mu["unit"], mu["source"]) == (209.0, 209.0, "Pa", "virtual")
    assert mu["rel_diff_vs_paper"] == pytest.approx(11.0 / 209.0)
    assert t.loc[("r2", "rate_2.83_per_s"), "fitted"] == 0.98
    rmse = t.loc[("rmse_mean", "all_curves")]
    assert (rmse["paper"], rmse["fitted"]) == (1010.0, 1000.0)  # paper 1.01 kPa, mean of ours
    assert t.loc[("r2_min", "all_curves"), "paper"] == 0.976
    assert tuple(t.loc[("r2_overall", "all_curves"), ["paper", "fitted"]]) == (0.98, 0.985)
    converged = t.loc[("convergence_curve_change", "all_curves")]
    assert (converged["paper"], converged["fitted"]) == (0.005, 1e-5)
    real = comparison_table({"cord": {**fit, "curves": [
        {**c, "source": "j.csv"} for c in fit["curves"]]}}, {})
    assert real["truth"].isna().all() and (real["source"] == "j.csv").all()


def test_reproduction_rows_summarise_table1():
    """Fit-quality rows are the min / max / mean of the per-curve values, RMSE in kPa, and every
    row on virtual data says it is not the paper's fit to tissue."""
    table1 = pd.DataFrame([
        ("cord", "mu", None, 209.0, 210.0, "Pa", "virtual"),
        ("cord", "G1", None, 0.033, 0.1, "1", "virtual"),
        ("cord", "r2", "rate_0.32_per_s", None, 0.990, "1", "virtual"),
        ("cord", "r2", "rate_77.22_per_s", None, 0.998, "1", "virtual"),
        ("cord", "rmse", "rate_0.32_per_s", None, 200.0, "Pa", "virtual"),
        ("cord", "rmse", "rate_77.22_per_s", None, 400.0, "Pa", "virtual"),
        ("cord", "r2_overall", "all_curves", 0.98, 0.996, "1", "virtual"),
        ("cord", "convergence_curve_change", "all_curves", 0.005, 2e-5, "1", "virtual"),
        ("pia", "rmse", "rate_0.05_per_s", None, 3000.0, "Pa", "virtual"),
    ], columns=["part", "quantity", "case", "paper", "fitted", "unit", "source"])
    rows = {(r["quantity"], r["case"]): r for r in reproduction_rows(table1)}
    assert rows[("cord_fit_r2_min", "cord_all_rates")]["project"] == 0.990
    assert rows[("cord_fit_r2_max", "cord_all_rates")]["paper"] == 0.994
    assert rows[("cord_fit_rmse_mean", "cord_all_rates")]["project"] == pytest.approx(0.3)
    assert rows[("cord_fit_rmse_mean", "cord_all_rates")]["paper"] == pytest.approx(1.01)
    assert rows[("pia_fit_rmse", "pia_0.05_per_s")]["project"] == pytest.approx(3.0)
    overall = rows[("cord_fit_r2_overall", "cord_all_rates")]
    assert (overall["paper"], overall["project"]) == (0.98, 0.996)
    assert "mean of the per-rate values: 0.994" in overall["note"]
    converged = rows[("fit_convergence_curve_difference", "cord_all_rates")]
    assert converged["paper"] == 0.5 and converged["project"] == pytest.approx(2e-3)
    assert rows[("table1_mu", "cord")]["rel_diff"] == pytest.approx(1 / 209)
    assert "not identifiable" in rows[("table1_G1", "cord")]["note"]
    assert all("virtual curves" in r["note"] for r in rows.values())
