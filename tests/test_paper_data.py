"""data/paper tables: well-formed, each reported value with the paper's sentence it is quoted
from, and that value written in it."""

from __future__ import annotations

from pathlib import Path

import pytest

from cordsim.data import paper

@pytest.mark.parametrize("name", sorted(paper.COLUMNS))
def test_tables_load_with_exact_columns(name):
    df = paper.load_table(name)
    assert len(df) > 0
    assert tuple(df.columns[: len(paper.COLUMNS[name])]) == paper.COLUMNS[name]


def test_table1_values_in_si():
    # Table 1 of the paper, typed in by hand here as an independent copy of the CSV.
    cord = paper.table1("cord")
    assert cord == {"mu": 209.0, "alpha": 7.52, "nu": 0.499, "G1": 0.033, "beta1": 2.0,
                    "G2": 0.296, "beta2": 13.0, "G3": 0.406, "beta3": 406.0}
    assert paper.table1("pia") == {"mu": 42e3, "alpha": 12.58, "nu": 0.49}
    assert paper.table1("pia_linear") == {"E": pytest.approx(39.3e6)}


def test_unknown_part_names_allowed_parts():
    with pytest.raises(paper.PaperDataError, match=r"'skull'.*allowed: \['cord', 'pia'"):
        paper.table1("skull")


def test_velocity_table_matches_fig11():
    v = paper.load_table("velocities").set_index("pellet")
    assert v.loc["II", "average_m_s"] == 2.92
    assert (v["min_m_s"] < v["average_m_s"]).all() and (v["average_m_s"] < v["max_m_s"]).all()


def test_every_reported_value_is_written_in_its_sentence():
    df = paper.load_table("reported")
    missing = [(q, c, v) for q, c, v, s in zip(df["quantity"], df["case"], df["value"],
                                               df["sentence"]) if not paper.value_in_sentence(v, s)]
    assert missing == []


def test_value_in_sentence_rejects_partial_numbers():
    # 0.8 must not be found inside 0.85, nor 7 inside 77 -- else the check above could not fail.
    assert not paper.value_in_sentence("0.8", "a size of 0.85 mm")
    assert not paper.value_in_sentence("7", "rate of 77 /s")
    assert paper.value_in_sentence("37100", "represented by 37,100 and 9,100 elements")


def test_reported_rows_are_unique_and_cover_the_headline_results():
    df = paper.load_table("reported")
    assert not df.duplicated(["quantity", "case", "unit"]).any()
    assert paper.reported_value("transverse_compression", "pellet_III") == pytest.approx(0.76)
    assert paper.reported_value("cord_fit_rmse_mean", "cord_all_rates") == pytest.approx(1010.0)
    assert paper.reported_value("unloading_duration_shortfall", "mean", unit="ms") == \
        pytest.approx(5.2e-3)
    assert paper.reported_value("cora_rating_mean", "all_pellets") == 0.815


def test_every_reported_value_has_its_source_sentence():
    """The paper's text is not part of the repository; the sentence each value is quoted from
    is, one per row of reported.csv, and must be there (a sentence, not a word or two)."""
    df = paper.load_table("reported")
    unsourced = [(q, c) for q, c, s in zip(df["quantity"], df["case"], df["sentence"])
                 if not isinstance(s, str) or len(s.split()) < 5]
    assert unsourced == []


def test_assumptions_have_reasons_and_cover_what_the_paper_omits():
    df = paper.load_table("assumptions").set_index("quantity")
    assert (df["reason"].str.len() > 40).all()
    assert {"cord_density", "pia_density", "pia_elastic_nu"} <= set(df.index)


def test_bad_unit_is_named(tmp_path):
    for name in paper.COLUMNS:
        (tmp_path / f"{name}.csv").write_text((paper.paper_dir() / f"{name}.csv").read_text())
    (tmp_path / "materials.csv").write_text(
        "part,model,parameter,value,unit,reference\ncord,ogden,mu,209,furlongs,x\n")
    with pytest.raises(paper.PaperDataError, match="row 2: unit 'furlongs' is unknown"):
        paper.load_table("materials", tmp_path)


def test_study_config_uses_table1_and_the_recorded_assumptions():
    # config/config.yaml (the lead's) and data/paper must not drift apart.
    import yaml

    cfg = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml")
                         .read_text())["materials"]
    cord, pia = paper.table1("cord"), paper.table1("pia")
    assert (cfg["cord"]["mu_Pa"], cfg["cord"]["alpha"], cfg["cord"]["nu"]) == \
        (cord["mu"], cord["alpha"], cord["nu"])
    assert [(t["G"], t["beta_per_s"]) for t in cfg["cord"]["viscoelastic"]["prony"]] == \
        [(cord[f"G{i}"], cord[f"beta{i}"]) for i in (1, 2, 3)]
    assert (cfg["pia"]["mu_Pa"], cfg["pia"]["alpha"], cfg["pia"]["nu"]) == \
        (pia["mu"], pia["alpha"], pia["nu"])
    assert cfg["pia_linear"]["E_Pa"] == pytest.approx(paper.table1("pia_linear")["E"])
    a = paper.load_table("assumptions").set_index("quantity")["value"].astype(str)
    assert cfg["cord"]["density_kg_m3"] == float(a["cord_density"])
    assert cfg["pia"]["density_kg_m3"] == float(a["pia_density"])
    assert cfg["pia_linear"]["nu"] == float(a["pia_elastic_nu"])
