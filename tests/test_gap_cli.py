"""The gap commands' argument errors: one line naming the bad option, value and what is allowed,
exit status 2, and nothing simulated or written."""

from __future__ import annotations

import pytest
import yaml

from cordsim.cli import main
from cordsim.gap.virtual_experiment import parse_params


def run(capsys, *argv):
    rc = main(list(argv))
    return rc, capsys.readouterr().err


def test_unknown_effect_is_named(capsys, tmp_path):
    rc, err = run(capsys, "virtual-experiment", "--effect", "magic", "--seed", "1",
                  "--out", str(tmp_path / "v"))
    assert rc == 2 and "effect 'magic' is unknown" in err and "cord_damage" in err
    assert not (tmp_path / "v").exists()


def test_three_effects_and_negative_seed(capsys, tmp_path):
    rc, err = run(capsys, "virtual-experiment", "--effect", "cord_damage", "--effect",
                  "fluid_flow", "--effect", "pia_failure", "--seed", "1", "--out", str(tmp_path))
    assert rc == 2 and "two different ones" in err
    rc, err = run(capsys, "virtual-experiment", "--effect", "none", "--seed", "-1",
                  "--out", str(tmp_path))
    assert rc == 2 and "--seed -1" in err


@pytest.mark.parametrize("item, message", [
    ("G=9", "rate_extension.G = 9 (1) is out of range; allowed: [0, 0.25]"),
    ("G", "expected K=V"),
    ("G=abc", "value 'abc' is not a number"),
    ("softening=0.1", "rate_extension has no parameter 'softening'"),
])
def test_bad_params_are_named(capsys, tmp_path, item, message):
    rc, err = run(capsys, "virtual-experiment", "--effect", "rate_extension", "--params", item,
                  "--seed", "1", "--out", str(tmp_path))
    assert rc == 2 and message in err, err


def test_params_with_two_effects_need_the_effect_name():
    with pytest.raises(ValueError, match="effect.param=value"):
        parse_params(["G=0.1"], ["rate_extension", "cord_damage"])
    got = parse_params(["rate_extension.G=0.1", "cord_damage.softening=0.3"],
                       ["rate_extension", "cord_damage"])
    assert got == {"rate_extension": {"G": 0.1}, "cord_damage": {"softening": 0.3}}
    with pytest.raises(ValueError, match="effect 'fluid_flow' is not among"):
        parse_params(["fluid_flow.nu_drained=0.4"], ["rate_extension"])


def test_diagnose_errors_name_the_folder(capsys, tmp_path):
    rc, err = run(capsys, "diagnose", str(tmp_path / "nowhere"), "--out", str(tmp_path / "o"))
    assert rc == 2 and "EXPERIMENT_DIR" in err and "nowhere" in err
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"gap": {}}))
    (tmp_path / "exp").mkdir()
    (tmp_path / "lib").mkdir()
    rc, err = run(capsys, "diagnose", str(tmp_path / "exp"), "--out", str(tmp_path / "o"),
                  "--library", str(tmp_path / "lib"), "--config", str(cfg))
    assert rc == 2 and "holds no runs" in err
    cfg.write_text(yaml.safe_dump({"impact": {}}))
    rc, err = run(capsys, "diagnose", str(tmp_path / "exp"), "--out", str(tmp_path / "o"),
                  "--config", str(cfg))
    assert rc == 2 and "has no gap: section" in err


def test_virtual_settings_from_config_units_and_keys():
    """Config units converted once (mm -> m, ms -> s); counts stay integers; a typo is named."""
    from cordsim.gap.virtual_experiment import VirtualSettings
    vs = VirtualSettings.from_config({"n_trials": 2, "noise_displacement_mm": 0.02,
                                      "timing_offset_sd_ms": 0.1, "impact_mesh": "m"})
    assert vs.n_trials == 2 and isinstance(vs.n_trials, int)
    assert vs.noise_displacement == pytest.approx(20e-6)
    assert vs.timing_offset_sd == pytest.approx(1e-4)
    with pytest.raises(ValueError, match="gap.virtual.keys"):
        VirtualSettings.from_config({"noise_mm": 0.1})
    with pytest.raises(ValueError, match="gap.virtual.n_trials = 0"):
        VirtualSettings.from_config({"n_trials": 0})


def test_a_virtual_experiment_runs_in_float64_whatever_the_impact_precision(monkeypatch,
                                                                            tmp_path):
    """The configuration's float32 impact runs do not reach the gap stage's virtual experiments
    (effect variants have no float32 form): the impact section they get has no precision."""
    from cordsim.gap import pipeline
    cfg = pipeline.load_config([])
    assert cfg["impact"]["precision"] == "float32"
    given = {}
    monkeypatch.setattr(pipeline, "mesh_by_name", lambda *args: None)
    monkeypatch.setattr(pipeline, "generate", lambda *args: given.setdefault("impact", args[6]))
    pipeline.virtual_experiment(tmp_path, {"cord_damage": None}, 0, cfg)
    assert "precision" not in given["impact"]
    assert given["impact"]["subcycle"] == cfg["impact"]["subcycle"]
