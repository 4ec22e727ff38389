"""`cordsim check-data DIR`: a folder of curves checked without a library, one line per file."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd

from cordsim.cli import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "diagnose" / "experiment"
#: the example's trials, three specimens per pellet, in the order the check lists them (names)
TRIALS = [f"{pellet}_{k:02d}.csv" for pellet in ("II", "I") for k in (1, 2, 3)]


def test_example_folder_passes(capsys):
    assert main(["check-data", str(EXAMPLE)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [f"{EXAMPLE}/impact/{name}: ok" for name in TRIALS]


def test_bad_copies_are_each_named_and_exit_2(tmp_path, capsys):
    folder = tmp_path / "experiment"
    shutil.copytree(EXAMPLE, folder)
    trial = folder / "impact" / "I_01.csv"
    df = pd.read_csv(trial)
    df.assign(displacement_mm=df.displacement_mm * 1e-3).to_csv(trial, index=False)
    (folder / "impact" / "III_01.csv").write_bytes(b"")
    (folder / "impact" / ".I_01.csv.x1y2.csv").write_bytes(b"")  # an interrupted copy: skipped
    assert main(["check-data", str(folder)]) == 2
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"{folder}/impact/III_01.csv: empty file; a header row and at least 2 data " \
                     "rows are required"
    assert out[1:4] == [f"{folder}/impact/{name}: ok" for name in TRIALS[:3]]
    assert out[4].startswith(f"{folder}/impact/I_01.csv: column 'displacement_mm' peaks at ")
    assert out[4].endswith("given in metres?")
    assert out[5:] == [f"{folder}/impact/{name}: ok" for name in TRIALS[4:]]


def test_folder_without_curves_is_one_error_line(tmp_path, capsys):
    assert main(["check-data", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cordsim check-data: error: DIR = ") and "no impact/*.csv" in err
