"""Experimental CSV schema and reader: valid files load in SI, every violation is named."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from cordsim.data import experimental as ex


@pytest.fixture
def root(tmp_path):
    """A copy of data/experimental/schema with empty curve folders."""
    shutil.copytree(ex.experimental_dir() / "schema", tmp_path / "schema")
    for kind in ex.KINDS:
        (tmp_path / ex.load_schema(kind, tmp_path)["directory"]).mkdir()
    return tmp_path


def write(root, kind, name, text):
    path = root / ex.load_schema(kind, root)["directory"] / name
    path.write_text(text)
    return path


GOOD = "strain_rate_per_s,engineering_strain,nominal_stress_kPa\n" \
       "0.32,-0.1,-0.2\n0.32,-0.2,-0.5\n0.32,-0.3,-1.2\n"


def test_schemas_ship_for_every_kind_and_any_dropped_in_file_is_valid():
    # None ship; a user's digitised files are validated here too (read_curve raises if not).
    for kind in ex.KINDS:
        schema = ex.load_schema(kind)
        assert schema["kind"] == kind and schema["fields"]
        for path in ex.find_files(kind):
            assert len(ex.read_curve(path, kind)) >= 2


def test_valid_file_reads_in_si(root):
    path = write(root, "cord_compression", "jannesar_0.32.csv", GOOD)
    assert ex.find_files("cord_compression", root) == [path]
    df = ex.read_curve(path, "cord_compression", root)
    assert list(df.columns) == ["strain_rate", "engineering_strain", "nominal_stress", "source"]
    np.testing.assert_allclose(df["nominal_stress"], [-200.0, -500.0, -1200.0])  # kPa -> Pa
    assert (df["source"] == "digitised").all()


def test_hidden_files_are_not_curves(root):
    """A temporary ``.<name>.XXXX.csv`` (an interrupted copy or write) is not read as a trial."""
    path = write(root, "cord_compression", "jannesar_0.32.csv", GOOD)
    write(root, "cord_compression", ".jannesar_0.32.csv.k3x9.csv", GOOD[:20])
    assert ex.find_files("cord_compression", root) == [path]


def test_impact_trial_reads_time_and_displacement_in_si(root):
    path = write(root, "impact", "pelletI_1.csv", "pellet,trial,time_ms,displacement_mm\n"
                 "I,1,0.0,0.0\nI,1,0.5,1.1\nI,1,1.0,2.0\n")
    df = ex.read_curve(path, "impact", root)
    np.testing.assert_allclose(df["time"], [0.0, 5e-4, 1e-3])
    np.testing.assert_allclose(df["displacement"], [0.0, 1.1e-3, 2.0e-3])
    assert df["trial"].tolist() == [1, 1, 1]


@pytest.mark.parametrize("text, message", [
    (GOOD.replace("nominal_stress_kPa", "stress_kPa"),
     r"column 'stress_kPa' is not in the cord_compression schema"),
    ("strain_rate_per_s,engineering_strain\n0.32,-0.1\n0.32,-0.2\n",
     r"required column 'nominal_stress_kPa' is missing"),
    (GOOD.replace("-0.5", "abc"), r"column 'nominal_stress_kPa' row 3: value 'abc' is not a finite"),
    (GOOD.replace("-0.5", "0.5"),
     r"column 'nominal_stress_kPa' row 3: value 0.5 is outside the allowed range \[-10000.0, 0.0\]"
     r".*compression curves have engineering_strain <= 0"),
    (GOOD.replace("0.32,-0.2", "2.83,-0.2"), r"column 'strain_rate_per_s' row 3: value 2.83 differs"),
    (GOOD.replace("-0.2,", "-0.05,"), r"column 'engineering_strain' row 3: value -0.05 does not "
     r"continue the strictly decreasing"),
    ("strain_rate_per_s,engineering_strain,nominal_stress_kPa\n0.32,-0.1,-0.2\n",
     r"1 data rows; at least 2"),
])
def test_violations_name_file_column_row_and_value(root, text, message):
    path = write(root, "cord_compression", "bad.csv", text)
    with pytest.raises(ex.ExperimentalDataError, match=message) as err:
        ex.read_curve(path, "cord_compression", root)
    assert "bad.csv" in str(err.value)


def test_enum_and_integer_fields(root):
    path = write(root, "impact", "p.csv", "pellet,trial,time_ms,displacement_mm\n"
                 "IV,1,0,0\nIV,1,1,1\n")
    with pytest.raises(ex.ExperimentalDataError, match=r"'pellet' row 2: value 'IV' is not one of"):
        ex.read_curve(path, "impact", root)
    path.write_text("pellet,trial,time_ms,displacement_mm\nI,1.5,0,0\nI,1.5,1,1\n")
    with pytest.raises(ex.ExperimentalDataError, match=r"'trial' row 2: value '1.5' is not a finite"):
        ex.read_curve(path, "impact", root)


def test_unknown_kind_lists_the_allowed_kinds():
    with pytest.raises(ex.ExperimentalDataError, match=r"kind 'brain' is unknown; allowed"):
        ex.load_schema("brain")


EXAMPLE = ex.experimental_dir().parents[1] / "examples" / "diagnose" / "experiment" / "impact"


def impact_copy(root, edit):
    """The example trial I_01 with ``edit`` applied to its (pandas) table, in ``root``."""
    import pandas as pd

    df = pd.read_csv(EXAMPLE / "I_01.csv")
    path = root / "impact" / "I_01.csv"
    edit(df).to_csv(path, index=False)
    return path


@pytest.mark.parametrize("edit, message", [
    (lambda df: df.assign(displacement_mm=df.displacement_mm * 1e-3),
     r"column 'displacement_mm' peaks at 0.00\d+ mm; .*given in metres\?"),
    (lambda df: df.assign(time_ms=df.time_ms * 1e-3),
     r"column 'time_ms' spans 0.00\d+ ms; .*given in seconds\?"),
    (lambda df: df.assign(displacement_mm=-df.displacement_mm),
     r"column 'displacement_mm' is mostly negative \(\d+% of rows\): sign flipped\?"),
    (lambda df: df.assign(time_ms=df.time_ms + 12.0),
     r"column 'time_ms' starts at 12 ms; time is measured from first contact"),
])
def test_implausible_impact_trial_names_file_column_and_likely_cause(root, edit, message):
    path = impact_copy(root, edit)
    with pytest.raises(ex.ExperimentalDataError, match=rf"^{path}: {message}"):
        ex.read_curve(path, "impact", root)


def test_indentation_force_in_millinewtons_is_named(root):
    path = write(root, "indentation", "r50.csv", "compression_rate_per_s,transverse_compression,"
                 "force_N\n50,0.1,200\n50,0.2,600\n")
    with pytest.raises(ex.ExperimentalDataError, match=rf"^{path}: column 'force_N' peaks at 600 "
                       r"N; .*given in mN\?"):
        ex.read_curve(path, "indentation", root)


@pytest.mark.parametrize("content, message", [
    (b"", "empty file"),
    (b"pellet,trial,time_ms,displacement_mm\nI,1,0.0,0.1\nI,1,0.2\xe9,1.0\n",
     r"row 3 \(byte 56, 0xe9\) is not UTF-8"),
])
def test_unreadable_file_names_the_file(root, content, message):
    path = root / "impact" / "I_01.csv"
    path.write_bytes(content)
    with pytest.raises(ex.ExperimentalDataError, match=rf"^{path}: {message}"):
        ex.read_curve(path, "impact", root)


def test_the_diagnosis_reads_no_hidden_file(tmp_path):
    """A killed atomic write's ``.<name>.XXXX.csv`` beside the curves is not a trial."""
    from cordsim.gap.trials import read_experiment
    example = Path(__file__).resolve().parents[1] / "examples" / "diagnose" / "experiment"
    shutil.copytree(example, tmp_path / "exp")
    first = sorted((tmp_path / "exp" / "impact").glob("*.csv"))[0]
    (first.parent / f".{first.stem}.x1y2.csv").write_text("truncated")
    assert len(read_experiment(tmp_path / "exp")) == len(read_experiment(example))


def test_a_dense_impact_trace_is_resampled_to_the_experiments_rate(caplog):
    """A 1 MHz export of a 6 ms trajectory (6,001 rows) becomes the 4,500 Hz record the fits
    need (28 samples), the values interpolated, and the log says so; a 4,500 Hz one is kept."""
    from cordsim.gap.trials import resampled
    t = np.linspace(0.0, 6e-3, 6001)
    d = 5e-3 * np.sin(np.pi * t / 6e-3)
    with caplog.at_level("WARNING"):
        ts, ds = resampled(Path("trial.csv"), t, d)
    assert len(ts) == 28 and ts[1] - ts[0] == pytest.approx(1 / 4500)
    np.testing.assert_allclose(ds, 5e-3 * np.sin(np.pi * ts / 6e-3), atol=1e-9)
    assert "trial.csv: 6001 rows" in caplog.text and "4500 Hz" in caplog.text
    kept = np.arange(28) / 4500
    assert resampled(Path("t.csv"), kept, kept)[0] is kept
