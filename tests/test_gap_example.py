"""The default run's gap stage (cordsim.gap.example, rule gap_example): the shipped example
folder diagnosed through the shipped library and set beside the truth it was made with."""

import json
from pathlib import Path

import pytest

from cordsim.gap.example import truth_table
from cordsim.gap.pipeline import diagnose_through

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "diagnose"


@pytest.fixture(scope="module")
def diagnosed(tmp_path_factory):
    out = tmp_path_factory.mktemp("example")
    rep = diagnose_through(EXAMPLE / "experiment", out)
    truth = json.loads((EXAMPLE / "truth" / "truth.json").read_text())
    return rep, truth, truth_table(rep, truth).set_index("quantity")


def test_the_example_is_diagnosed_as_its_hidden_effect(diagnosed):
    rep, truth, table = diagnosed
    assert set(truth["effects"]) == {"cord_damage"}
    assert table.loc["answer", "truth"] == "cord_damage"
    # pia tearing fits this impact-only folder as well in BIC (its emulator's 1.5% error
    # costs it the probability, not the fit), so the answer is the set of both
    assert table.loc["answer", "diagnosis"].startswith("cord_damage|pia_failure (P = ")
    assert table.loc["outcome", "diagnosis"] == "correct_set"
    assert (table.source == "virtual").all()
    for a, p in rep.mechanism_probabilities.items():
        row = table.loc[f"P({a} present)"]
        assert row.diagnosis == f"{p:.3f}"
        assert row.truth == ("hidden" if a == "cord_damage" else "absent")


def test_the_answer_model_parameters_stand_beside_the_hidden_values(diagnosed):
    rep, truth, table = diagnosed
    fitted = next(r for r in rep.ranking if r.model == rep.shrinkage.model).parameters
    for name, value in truth["effects"]["cord_damage"].items():
        row = table.loc[f"cord_damage.{name}"]
        assert row.diagnosis == f"{fitted[f'cord_damage.{name}']:.4g}"
        assert row.truth == f"{value:.4g}"
    gap = rep.shrinkage.before.calibration.total_rel_rms
    assert table.loc["calibration gap, baseline -> cord_damage", "diagnosis"].startswith(
        f"{gap:.4f} -> ")


def test_a_shrinkage_without_held_out_cases_has_no_held_out_row(diagnosed):
    rep, truth, _ = diagnosed
    shrink = rep.shrinkage
    alone = type(shrink)(shrink.model, type(shrink.before)(shrink.before.calibration, None),
                         type(shrink.after)(shrink.after.calibration, None))
    rows = truth_table(type(rep)(**{**rep.__dict__, "shrinkage": alone}), truth).quantity
    assert not rows.str.startswith("held-out").any()
    assert rows.str.startswith("calibration gap").sum() == 1
