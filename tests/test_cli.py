"""The command line as a user meets it: the shipped examples run (the scenario) and validate
(the virtual experiment folder), every --help says what the command does with an example, user
errors are one line naming the file, key or value (exit status 2, no traceback), --config takes
several files, and a failed rerun of a scenario leaves no result behind."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from cordsim.cli import COMMANDS, main
from cordsim.gap import report as gap_report
from cordsim.gap.trials import read_experiment
from cordsim.io import read_netcdf
from cordsim.solver.boxmesh import box_mesh

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EXAMPLE = EXAMPLES / "box_compression.yaml"


def scenario(tmp_path: Path, **changes) -> tuple[Path, Path]:
    """The example scenario copied to ``tmp_path`` with its output there and ``changes``
    (top-level key -> value, or ``run`` entries as ``run_<key>``); returns (scenario, output)."""
    cfg = yaml.safe_load(EXAMPLE.read_text())
    out = tmp_path / "box.nc"
    cfg["output"] = str(out)
    for key, value in changes.items():
        if key.startswith("run_"):
            cfg["run"][key[4:]] = value
        else:
            cfg[key] = value
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path, out


def error_line(capsys, argv: list[str], status: int = 2) -> str:
    """Run ``argv``; check the exit status and that stderr is one ``cordsim CMD: error:`` line."""
    assert main(argv) == status
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"cordsim {argv[0]}: error: "), err
    return err


def test_example_scenario_runs_and_writes_a_dataset(tmp_path, capsys):
    """examples/box_compression.yaml: the top face moved 0.1 m/s x the field time, every
    variable carries units, and the scenario is stored with the result."""
    path, out = scenario(tmp_path)
    assert main(["run", str(path)]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    ds = read_netcdf(out)
    assert ds.time.size >= 50 and all(v.attrs.get("units") for v in ds.data_vars.values())
    top = np.isclose(box_mesh((4e-3, 4e-3, 8e-3), (4, 4, 8)).nodes[:, 2], 8e-3)
    assert ds.displacement.values[-1][top, 2] == pytest.approx(-0.1 * float(ds.field_time[-1]))
    assert yaml.safe_load(ds.attrs["scenario"])["output"] == str(out)


def test_example_experiment_folder_is_valid_and_labelled_virtual():
    """examples/diagnose/experiment passes the data/experimental schema, every trial virtual,
    and its truth (which the diagnosis never reads) says so too."""
    trials = read_experiment(EXAMPLES / "diagnose" / "experiment")
    assert {t.case.key for t in trials} == {"impact_I", "impact_II"}
    assert all(t.source == "virtual" for t in trials)
    truth = json.loads((EXAMPLES / "diagnose" / "truth" / "truth.json").read_text())
    assert truth["source"] == "virtual"
    assert "VIRTUAL" in (EXAMPLES / "diagnose" / "README.md").read_text()


def test_example_is_diagnosed_through_the_shipped_library(tmp_path, capsys):
    """The README's command on a fresh clone: no library to build, no configuration to name;
    the report names its answer and the mid-size library's cases."""
    out = tmp_path / "report"
    assert main(["diagnose", str(EXAMPLES / "diagnose" / "experiment"), "--out", str(out)]) == 0
    assert capsys.readouterr().out.startswith("cause: ")
    report = gap_report.read(out / "gap_report.json")
    assert report.answer.label and set(report.where.cases) == {"impact_I", "impact_II"}


@pytest.mark.parametrize("command", [[], *([name] for name in COMMANDS)])
def test_every_help_says_what_with_an_example(capsys, command):
    with pytest.raises(SystemExit) as exit_:
        main([*command, "--help"])
    assert exit_.value.code == 0
    text = capsys.readouterr().out
    assert "example" in text and "cordsim " in text.split("example", 1)[1]
    if command == ["run"]:
        assert "SCENARIO" in text and "examples/box_compression.yaml" in text


def test_yaml_syntax_error_names_file_and_line(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("mesh: {box: {size_mm: [4, 4, 8]}\nparts: [\n")
    err = error_line(capsys, ["run", str(bad)])
    assert f"{bad}: YAML syntax error at line " in err
    err = error_line(capsys, ["diagnose", str(tmp_path), "--out", str(tmp_path / "o"),
                              "--config", str(bad)])
    assert str(bad) in err and "line" in err


@pytest.mark.parametrize("changes, named", [
    ({"bogus": 1}, "unknown keys ['bogus']"),
    ({"mesh": {"box": {"size_mm": [4, 4]}}}, "missing keys ['divisions']"),
    ({"run_end_time_ms": "abc"}, "run.end_time_ms = 'abc'; allowed: a finite number"),
    ({"run_end_time_ms": -1.0}, "end_time = -0.001 is outside the allowed range"),
    ({"bcs": [{"node_set": "top", "components": [2]}]}, "bcs[0].node_set = 'top'; allowed"),
    ({"parts": {"box": {"material": {"model": "rubber"}}}}, "rubber"),
])
def test_bad_scenario_is_one_line_naming_file_key_and_value(tmp_path, capsys, changes, named):
    path, out = scenario(tmp_path, **changes)
    err = error_line(capsys, ["run", str(path)])
    assert str(path) in err and named in err, err
    assert not out.exists()


def test_missing_file_is_named(tmp_path, capsys):
    missing = tmp_path / "nowhere.yaml"
    assert f"{missing}: No such file or directory" in error_line(capsys, ["run", str(missing)])


def test_config_takes_several_files(tmp_path, capsys):
    """``--config a.yaml b.yaml`` reads both (neither has a gap: section, and the error lists
    the two)."""
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("impact: {}\n")
    b.write_text("indentation: {}\n")
    err = error_line(capsys, ["diagnose", str(tmp_path), "--out", str(tmp_path / "o"),
                              "--config", str(a), str(b)])
    assert f"configuration [{str(a)!r}, {str(b)!r}] has no gap: section" in err


def test_missing_library_says_how_to_build_one(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("gap: {}\n")
    (tmp_path / "lib").mkdir()
    err = error_line(capsys, ["diagnose", str(tmp_path), "--out", str(tmp_path / "o"),
                              "--library", str(tmp_path / "lib"), "--config", str(cfg)])
    assert "holds no runs" in err and "data/gap_library/medium" in err
    assert "--configfile config/gap_medium.yaml -- gap_emulator_check" in err


@pytest.mark.parametrize("changes, status", [
    ({"run_max_cycles": 1}, 1),          # the run fails (max_cycles reached)
    ({"run_end_time_ms": -1.0}, 2),      # the scenario is refused before the run
])
def test_failed_rerun_leaves_no_result(tmp_path, capsys, changes, status):
    path, out = scenario(tmp_path)
    assert main(["run", str(path)]) == 0 and out.exists()
    path, out = scenario(tmp_path, **changes)
    err = error_line(capsys, ["run", str(path)], status)
    assert not out.exists() and not list(tmp_path.glob(".box.nc*")), err
