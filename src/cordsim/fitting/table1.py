"""Table 1 of the paper beside the fits (:mod:`cordsim.fitting.fit`): ``results/tables/table1.csv``
(:func:`comparison_table`: each fitted parameter and each curve's fit quality, the paper's value
beside ours) and the material rows of ``results/tables/reproduction.csv``
(:func:`reproduction_rows`), as the other stages' modules write theirs."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from cordsim.data import paper
from cordsim.fitting.fit import TIGHT_TOLERANCE, spec_parameters
from cordsim.validation.reproduction import row

#: unit of each fitted parameter in the Table 1 comparison
PARAMETER_UNITS = {"mu": "Pa", "alpha": "1", "G": "1", "beta": "1/s"}


def comparison_table(fits: Mapping[str, Mapping[str, Any]],
                     truth: Mapping[str, Mapping[str, Any]] | None,
                     paper_directory=None) -> pd.DataFrame:
    """Table 1, fitted vs paper: one row per parameter, per-curve R^2 and RMSE, and the paper's
    fit-quality numbers beside ours. ``fits`` maps part -> :meth:`FitResult.to_dict`; ``truth``
    maps part -> spec of the material its virtual curves came from (parts fitted to real data
    are absent)."""
    rows = []
    for part, fit in fits.items():
        table = paper.table1(part, paper_directory)
        known = spec_parameters(truth[part]) if truth and truth.get(part) else {}
        source = ";".join(sorted({c["source"] for c in fit["curves"]}))
        for name, value in fit["params"].items():
            rows.append(_row(part, name, "", table.get(name), value, known.get(name),
                             PARAMETER_UNITS[name.rstrip("123")], source))
        for c in fit["curves"]:
            case = f"rate_{c['strain_rate_per_s']:g}_per_s"
            rows.append(_row(part, "r2", case, None, c["r2"], None, "1", c["source"]))
            rows.append(_row(part, "rmse", case, None, c["rmse_Pa"], None, "Pa", c["source"]))
        for reading, metrics in fit.get("table1_by_reading", {}).items():
            for c in metrics:
                case = f"rate_{c['strain_rate_per_s']:g}_per_s"
                rows.append(_row(part, f"r2_of_table1_as_{reading}", case, None, c["r2"], None,
                                 "1", c["source"]))
        r2 = [c["r2"] for c in fit["curves"]]
        mean_rmse = float(np.mean([c["rmse_Pa"] for c in fit["curves"]]))
        if part == "cord":
            reported = {("r2_min", "1"): ("cord_fit_r2_min", min(r2)),
                        ("r2_max", "1"): ("cord_fit_r2_max", max(r2)),
                        ("r2_overall", "1"): ("cord_fit_r2_overall", fit["r2_overall"]),
                        ("rmse_mean", "Pa"): ("cord_fit_rmse_mean", mean_rmse),
                        ("convergence_curve_change", "1"): ("fit_convergence_curve_difference",
                                                            fit["convergence_curve_change"])}
        else:
            reported = {("rmse_mean", "Pa"): ("pia_fit_rmse", mean_rmse)}
        case = "cord_all_rates" if part == "cord" else "pia_0.05_per_s"
        for (name, unit), (quantity, ours) in reported.items():
            rows.append(_row(part, name, "all_curves", paper.reported_value(
                quantity, case, directory=paper_directory), ours, None, unit, source))
    return pd.DataFrame(rows, columns=["part", "quantity", "case", "paper", "fitted", "truth",
                                       "unit", "rel_diff_vs_paper", "source"])


def _row(part, quantity, case, paper_value, fitted, truth, unit, source) -> dict[str, Any]:
    rel = (fitted - paper_value) / paper_value if paper_value else None
    return {"part": part, "quantity": quantity, "case": case, "paper": paper_value,
            "fitted": fitted, "truth": truth, "unit": unit, "rel_diff_vs_paper": rel,
            "source": source}


def reproduction_rows(table1: pd.DataFrame, paper_dir: str | Path | None = None) -> list[dict]:
    """The material rows of ``results/tables/reproduction.csv`` from ``table1.csv``: the paper's
    fit quality (cord R^2 range and mean RMSE, pia RMSE) and Table 1 parameters beside ours.

    On virtual curves the comparison of fit quality says only how well the procedure recovers a
    known model from data with the chosen noise, not how well the model fits tissue: the note
    says so."""

    def note(part: str) -> str:
        sources = set(table1.loc[table1["part"] == part, "source"])
        if sources == {"virtual"}:
            return ("fit to virtual curves generated from Table 1 with noise (no experimental "
                    "curves bundled): not the paper's fit to tissue data")
        return "fit to " + ", ".join(sorted(sources))

    def values(part: str, quantity: str) -> pd.Series:
        sel = (table1["part"] == part) & (table1["quantity"] == quantity)
        return table1.loc[sel, "fitted"].astype(float)

    def reported(quantity: str, case: str) -> float:
        return paper.reported_as_printed(quantity, case, directory=paper_dir)

    r2, rmse_cord, rmse_pia = values("cord", "r2"), values("cord", "rmse"), values("pia", "rmse")
    rows = [
        row("cord_fit_r2_min", "cord_all_rates", reported("cord_fit_r2_min", "cord_all_rates"),
            float(r2.min()), "1", note("cord")),
        row("cord_fit_r2_max", "cord_all_rates", reported("cord_fit_r2_max", "cord_all_rates"),
            float(r2.max()), "1", note("cord")),
        row("cord_fit_r2_overall", "cord_all_rates",
            reported("cord_fit_r2_overall", "cord_all_rates"),
            float(values("cord", "r2_overall").iloc[0]), "1",
            f"{note('cord')}; over all rates' points together (mean of the per-rate values: "
            f"{r2.mean():.4g})"),
        row("cord_fit_rmse_mean", "cord_all_rates",
            reported("cord_fit_rmse_mean", "cord_all_rates"), float(rmse_cord.mean()) / 1e3,
            "kPa", note("cord")),
        row("fit_convergence_curve_difference", "cord_all_rates",
            reported("fit_convergence_curve_difference", "cord_all_rates"),
            100 * float(values("cord", "convergence_curve_change").iloc[0]), "%",
            f"{note('cord')}; largest change of the fitted curves (share of each curve's peak) "
            f"when the optimiser goes on from its answer with tolerances {TIGHT_TOLERANCE:g} "
            "(the paper: LS-OPT's stopping rule)"),
        row("pia_fit_rmse", "pia_0.05_per_s", reported("pia_fit_rmse", "pia_0.05_per_s"),
            float(rmse_pia.mean()) / 1e3, "kPa", note("pia")),
    ]
    params = table1[table1["case"].isna() | (table1["case"] == "")]
    for rec in params.itertuples():
        prony = rec.quantity.startswith(("G", "beta"))
        rows.append(row(f"table1_{rec.quantity}", rec.part, float(rec.paper), float(rec.fitted),
                        rec.unit, note(rec.part) + ("; Prony terms are not identifiable from "
                                                    "constant-rate ramps" if prony else "")))
    return rows
