"""Reproduction-table rows: relative difference computed, columns enforced."""

import math

import pytest

from cordsim.io import write_csv
from cordsim.validation.reproduction import COLUMNS, combine, row, table


def test_rel_diff_is_computed_from_the_values():
    r = row("transverse compression", "pellet I", 63.0, 66.15, "%")
    assert r["rel_diff"] == pytest.approx(0.05, rel=1e-12)
    assert math.isnan(row("x", "c", 63.0, float("nan"), "%")["rel_diff"])
    assert math.isnan(row("x", "c", 0.0, 1.0, "%")["rel_diff"])


def test_combine_checks_columns(tmp_path):
    good = tmp_path / "a.csv"
    write_csv(table([row("q", "c", 1.0, 2.0, "mm", "n")]), good)
    bad = tmp_path / "b.csv"
    bad.write_text("quantity,value\nq,1\n")
    df = combine([good, good])
    assert list(df.columns) == COLUMNS and len(df) == 2 and df["rel_diff"].iloc[0] == 1.0
    with pytest.raises(ValueError, match="b.csv: columns"):
        combine([good, bad])



def _rules(*rows):
    import pandas as pd
    return pd.DataFrame(rows, columns=["quantity", "case", "tolerance", "unit", "comparison",
                                       "reason"])


def test_judge_reads_each_comparison_and_leaves_unjudged_rows_empty():
    from cordsim.validation.reproduction import JUDGED_COLUMNS, judge
    df = table([row("transverse_compression", "pellet_I", 63.0, 65.9, "%"),
                row("transverse_compression", "pellet_III", 76.0, 79.5, "%"),
                row("impact_mesh_difference_max", "m", 1.5, 1.49, "%"),
                row("impact_mesh_difference_max", "n", 1.5, 1.51, "%"),
                row("element_count_cord", "h", 100.0, 111.0, "count"),
                row("element_count_cord", "exact", 100.0, 111.0, "count"),
                row("no_rule", "c", 1.0, 1.0, "1"),
                row("transverse_compression", "pellet_II", 70.0, math.nan, "%")])
    rules = _rules(("transverse_compression", "*", 3, "%", "abs", ""),
                   ("impact_mesh_difference_max", "*", 0, "%", "at_most", ""),
                   ("element_count_cord", "*", 0.1, "1", "rel", ""),
                   ("element_count_cord", "exact", 0.12, "1", "rel", ""))
    out = judge(df, rules)
    assert list(out.columns) == JUDGED_COLUMNS
    assert list(out["within"]) == ["true", "false", "true", "false", "false", "true", "", ""]
    assert list(out["tolerance"][:6]) == pytest.approx([3, 3, 0, 0, 10.0, 12.0])
    assert math.isnan(out["tolerance"].iloc[6])


def test_judge_refuses_a_rule_in_another_unit_or_an_unknown_comparison():
    from cordsim.validation.reproduction import judge
    df = table([row("transverse_compression", "pellet_I", 63.0, 65.9, "%")])
    with pytest.raises(ValueError, match="unit '1' differs"):
        judge(df, _rules(("transverse_compression", "*", 0.03, "1", "abs", "")))
    with pytest.raises(ValueError, match="comparison = 'near'"):
        judge(df, _rules(("transverse_compression", "*", 3, "%", "near", "")))


def test_shipped_tolerances_name_reported_quantities_in_their_units():
    from cordsim.data.paper import load_table
    reported = load_table("reported")
    units = dict(zip(reported["quantity"], reported["unit"]))
    for r in load_table("tolerances").itertuples():
        assert r.reason, r.quantity
        if r.quantity.startswith("table1_"):
            assert r.comparison == "rel"
            continue
        assert r.quantity in units, r.quantity
        assert r.unit == ("1" if r.comparison == "rel" else units[r.quantity]), r.quantity
