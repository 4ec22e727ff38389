"""The HTML report, rendered from a small fake results tree: the banner first (SMOKE only for the
smoke configuration), the verdict before the contents and the figures, figures in the paper's
order with their captions, stage cost sums (computed by hand from the benchmark TSVs written
here), the virtual flag exactly where a table's ``source`` or ``note`` says virtual, embedded
figures, missing inputs named, and bad input named."""

from __future__ import annotations

import base64
import os
from html import escape
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from cordsim.io import save_figure, write_csv  # noqa: E402
from cordsim.data.paper import load_table  # noqa: E402
from cordsim.reporting.plots.captions import FIGURES  # noqa: E402
from cordsim.reporting.costs import read_benchmark, run_record, stage_costs  # noqa: E402
from cordsim.reporting.report import VIRTUAL_BADGE, Banner, git_commit, render  # noqa: E402
from cordsim.validation.reproduction import (COLUMNS, JUDGED_COLUMNS, complete,  # noqa: E402
                                            row, table)

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def bench(path, rows):
    """A Snakemake benchmark TSV: one (s, max_rss, cpu_time) row per repeat."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + "".join(f"{s}\t0:00:01\t{rss}\t1\t1\t1\t0\t0\t50\t{cpu}\n"
                                     for s, rss, cpu in rows))


@pytest.fixture
def tree(tmp_path, monkeypatch):
    """results/ with the three named tables, one figure and benchmarks of two stages."""
    monkeypatch.chdir(tmp_path)
    write_csv(pd.DataFrame({
        "quantity": ["transverse_compression", "table1_mu", "unloading_duration_shortfall"],
        "case": ["pellet_I", "cord", "mean"], "paper": [63.0, 209.0, 60.0],
        "project": [61.0, 300.0, None], "unit": ["%", "Pa", "%"],
        "rel_diff": [-2 / 63, 91 / 209, None], "tolerance": [5.0, 20.9, None],
        "within": ["true", "false", ""],
        "note": ["close", "fit to virtual curves generated from Table 1", "no trials"]}
    )[JUDGED_COLUMNS], "results/tables/reproduction.csv")
    write_csv(pd.DataFrame({"part": ["cord", "pia"], "quantity": ["mu", "mu"],
                            "ours": [210.0, 41000.0], "source": ["virtual", "jin2006.csv"]}),
              "results/tables/table1.csv")
    write_csv(pd.DataFrame({"mesh": ["impact_h0.8_t0.13_quarter"], "min_scaled_jacobian": [0.707]}),
              "results/meshes/quality.csv")
    fig, ax = plt.subplots(figsize=(1, 1))
    ax.plot([0, 1])
    for stem in ("fig4", "fig12", "fig3", "extra"):
        save_figure(fig, f"results/figures/{stem}")
    plt.close(fig)
    bench(tmp_path / "results/benchmarks/meshes/a.tsv", [(1.5, 100.0, 1.0)])
    bench(tmp_path / "results/benchmarks/meshes/deep/b.tsv", [(2.0, 300.0, 2.0), (2.5, 200.0, 3.0)])
    bench(tmp_path / "results/benchmarks/materials/c.tsv", [(10.0, "-", "-")])
    return tmp_path


VERDICT = "results/tables/reproduction.csv"
TABLES = {"Table 1": "results/tables/table1.csv", "Mesh quality": "results/meshes/quality.csv"}
FIGURE_STEMS = ("fig4", "fig12", "fig3", "extra")  # given out of the paper's order
INPUTS = [VERDICT, *TABLES.values(),
          *(f"results/figures/{s}.{ext}" for s in FIGURE_STEMS for ext in ("png", "pdf"))]
STUDY = Banner(("config/config.yaml",), "abc1234", "2026-01-02 03:04 UTC", "host (Linux)")
SMOKE = Banner(("config/config.yaml", "config/smoke.yaml"), None, "2026-01-02 03:04 UTC",
               "host (Linux)")
ASSUMPTIONS = pd.DataFrame({"quantity": ["qlv_reading", "cord_density"],
                            "value": ["overstress", "1040"], "unit": ["", "kg/m^3"],
                            "reason": ["evidence <b>here</b>", "not stated"],
                            "source": ["fits", "docs/design.md"]})


def page(tree, inputs=INPUTS, **overrides) -> str:
    kwargs = dict(banner=STUDY, verdict=VERDICT,
                  expected=["results/figures/fig4.png", "results/figures/fig7.png", VERDICT,
                            *TABLES.values()],
                  tables=TABLES, assumptions=ASSUMPTIONS,
                  open_questions={"QLV reading": ["qlv_reading"], "Densities": ["cord_density"]},
                  virtual_figures=["fig4"], benchmark_root="results/benchmarks", title="demo")
    kwargs.update(overrides)
    return render(inputs, **kwargs)


VERDICT_HEADING = "Verdict: every number the paper reports"
FIGURES_HEADING = "Figures, in the order of the paper"


def section(html: str, heading: str) -> str:
    match = re.search(rf"<h2>{re.escape(heading)}</h2>(.*?)</section>", html, re.S)
    assert match, heading
    return match.group(1)


def test_stage_costs_sum_wall_time_per_stage(tree):
    costs = stage_costs("results/benchmarks").set_index("stage")
    # meshes: a (1.5 s) + b (mean of its two repeats, (2.0 + 2.5) / 2 = 2.25 s) = 3.75 s
    assert costs.loc["meshes", "n_jobs"] == 2
    assert costs.loc["meshes", "wall_s"] == pytest.approx(3.75, rel=1e-12)
    assert costs.loc["meshes", "cpu_s"] == pytest.approx(1.0 + 2.5, rel=1e-12)
    assert costs.loc["meshes", "max_rss_mb"] == 300.0
    assert costs.loc["materials", "wall_s"] == 10.0
    assert pd.isna(costs.loc["materials", "max_rss_mb"])  # Snakemake's "-": unmeasured, not 0


def test_stage_costs_count_a_job_for_the_stage_that_ran_it(tree):
    # a study's impact run is benchmarked under impact/ by rule impact_run: stage_of moves it
    bench(tree / "results/benchmarks/impact/I_overstress.tsv", [(4.0, 50.0, 4.0)])
    bench(tree / "results/benchmarks/impact/I_mesh_h0.4.tsv", [(30.0, 80.0, 29.0)])
    bench(tree / "results/benchmarks/studies/richardson.tsv", [(1.0, 10.0, 1.0)])
    costs = stage_costs("results/benchmarks",
                        {"impact/I_mesh_h0.4.tsv": "studies"}).set_index("stage")
    assert costs.loc["impact", "n_jobs"] == 1 and costs.loc["impact", "wall_s"] == 4.0
    assert costs.loc["studies", "n_jobs"] == 2 and costs.loc["studies", "wall_s"] == 31.0
    assert costs.loc["studies", "max_rss_mb"] == 80.0
    cost = section(page(tree, stage_of={"impact/I_mesh_h0.4.tsv": "studies"}),
                   "Cost of each stage")
    assert "<td>studies</td><td>2</td><td>31</td>" in cost


def test_run_record_spans_first_start_to_last_end(tree):
    # each job ends at its file's modification time and started its wall time earlier
    root = tree / "results/benchmarks"
    t0 = 1_800_000_000.0
    os.utime(root / "meshes/a.tsv", (t0 + 100.0, t0 + 100.0))        # 98.5 .. 100
    os.utime(root / "meshes/deep/b.tsv", (t0 + 50.0, t0 + 50.0))     # 47.75 .. 50
    os.utime(root / "materials/c.tsv", (t0 + 200.0, t0 + 200.0))     # 190 .. 200
    bench(root / "report/report.tsv", [(3.0, 1.0, 3.0)])             # an earlier report's
    rec = run_record("results/benchmarks", commit="abc1234", machine="host", cores=2,
                     config_files=["config/config.yaml"], exclude=["report/report.tsv"])
    assert rec["started"] == "2027-01-15T08:00:47+00:00"               # t0 + 47.75, to the s
    assert rec["finished"] == "2027-01-15T08:03:20+00:00"              # t0 + 200
    assert rec["elapsed_s"] == pytest.approx(200.0 - 47.75, abs=1e-6)
    assert rec["jobs"] == 3 and "report" not in rec["stages"]
    assert rec["stages"]["meshes"] == {"jobs": 2, "wall_s": 3.75, "cpu_s": 3.5}
    assert rec["stages"]["materials"] == {"jobs": 1, "wall_s": 10.0, "cpu_s": None}
    # busy: the measured CPU (3.5 s; c's is unmeasured) over elapsed x cores
    assert rec["load"]["busy"] == pytest.approx(3.5 / (152.25 * 2), abs=5e-4)
    assert len(rec["load"]["loadavg"]) == 3
    assert rec["commit"] == "abc1234" and rec["cores"] == 2


def test_run_record_refuses_a_tree_without_benchmarks(tmp_path):
    with pytest.raises(ValueError, match="no benchmark TSVs"):
        run_record(tmp_path, commit=None, machine="host", cores=2, config_files=[])


def test_report_embeds_figures_and_renders_every_table(tree):
    html = page(tree)
    png = base64.b64encode((tree / "results/figures/fig4.png").read_bytes()).decode()
    assert f"data:image/png;base64,{png}" in html
    assert 'src="http' not in html and "<link" not in html  # self-contained
    for heading in TABLES:
        assert "<table>" in section(html, heading)
    verdict = section(html, VERDICT_HEADING)
    assert "<td>transverse_compression</td>" in verdict
    assert "<td>-3.1746</td>" in verdict  # rel_diff -2/63 shown in percent, to 6 digits
    costs = section(html, "Cost of each stage")
    assert "<td>meshes</td><td>2</td><td>3.75</td>" in costs
    assert "<td>total</td><td>3</td><td>13.75</td>" in costs
    assert "Not measured" not in costs
    assert "in the sums: fit_material, table1." in section(
        page(tree, unbenchmarked=["fit_material", "table1"]), "Cost of each stage")


def test_virtual_flag_exactly_where_the_source_says_virtual(tree):
    html = page(tree)
    table1 = section(html, "Table 1")
    assert VIRTUAL_BADGE in table1 and "1 rows built on virtual data" in table1
    assert table1.count('<tr class="virtual">') == 1
    assert re.search(r'<tr class="virtual"><td>cord</td>', table1)
    assert VIRTUAL_BADGE not in section(html, "Mesh quality")
    # the reproduction table's material rows say virtual in their note, not in a source column
    verdict = section(html, VERDICT_HEADING)
    assert verdict.count('<tr class="virtual">') == 1
    assert re.search(r'<tr class="virtual"><td>table1_mu</td>', verdict)
    assert "1 rows built on virtual data (yellow" in verdict
    figures = section(html, FIGURES_HEADING)
    assert figures.count(VIRTUAL_BADGE) == 1
    assert VIRTUAL_BADGE not in section(page(tree, virtual_figures=[]), FIGURES_HEADING)
    # a virtual figure that was not built is not claimed present
    assert "virtual (generated) data: fig4." in page(tree, virtual_figures=["fig4", "fig7"])


def test_banner_first_then_verdict_then_contents(tree):
    html = page(tree)
    body = html.split("<body>\n", 1)[1]
    assert body.startswith('<header class="banner" id="banner">')
    banner = body.split("</header>", 1)[0]
    assert "config (config/config.yaml)" in banner and "abc1234" in banner
    assert "2026-01-02 03:04 UTC" in banner and "host (Linux)" in banner
    assert "SMOKE" not in html
    order = [html.index(s) for s in ("</header>", f"<h2>{VERDICT_HEADING}</h2>",
                                     '<nav id="contents">', f"<h2>{FIGURES_HEADING}</h2>",
                                     "<h2>Table 1</h2>", "<h2>Cost of each stage</h2>")]
    assert order == sorted(order)
    contents = html.split('<nav id="contents">', 1)[1].split("</nav>", 1)[0]
    for heading, anchor in ((VERDICT_HEADING, "verdict-every-number-the-paper-reports"),
                            ("Table 1", "table-1"), ("Inputs given", "inputs-given")):
        assert f'<a href="#{anchor}">{heading}</a>' in contents
        assert f'<section id="{anchor}"><h2>{heading}</h2>' in html


def test_smoke_configuration_says_so_in_large_type_and_on_every_figure(tree):
    html = page(tree, banner=SMOKE)
    banner = html.split("<body>\n", 1)[1].split("</header>", 1)[0]
    assert 'class="banner smoke"' in banner and '<p class="smoke-flag">SMOKE</p>' in banner
    assert "config + smoke (config/config.yaml, config/smoke.yaml)" in banner
    assert "unknown (not a git checkout)" in banner
    assert "<title>SMOKE: demo</title>" in html
    assert section(html, FIGURES_HEADING).count("SMOKE configuration") == len(FIGURE_STEMS)
    assert SMOKE.smoke and not STUDY.smoke


def test_verdict_counts_and_colours_each_judged_row(tree):
    verdict = section(page(tree), VERDICT_HEADING)
    assert "<b>1 of 2</b> judged numbers are within their tolerance, 1 outside; 1 not judged" \
        in verdict
    head = re.search(r"<table><tr>(.*?)</tr>", verdict).group(1)
    assert re.findall(r"<th>(.*?)</th>", head) == [
        "quantity", "case", "paper", "ours", "unit", "rel_diff_%", "tolerance", "within", "note"]
    assert '<td class="within-true">true</td>' in verdict
    assert '<td class="within-false">false</td>' in verdict


def test_figures_in_the_paper_order_with_both_captions(tree):
    figures = section(page(tree), FIGURES_HEADING)
    ids = re.findall(r'<figure id="([^"]+)">', figures)
    # fig7 is expected but absent: named in its place; the project's own figures come last
    assert ids == ["fig3", "fig4", "fig7", "fig12", "extra"]
    fig4 = figures.split('<figure id="fig4">', 1)[1].split("</figure>", 1)[0]
    assert "<h3>Fig. 4</h3>" in fig4
    assert f"<b>Shows:</b> {escape(FIGURES['fig4'].ours)}" in fig4
    assert "<b>The paper:</b> Optimized response of the hyper-viscoelastic Ogden" in fig4
    assert "missing: not produced" in figures.split('<figure id="fig7">', 1)[1]
    assert "no caption recorded" in figures.split('<figure id="extra">', 1)[1]


def test_every_paper_figure_has_a_caption_in_order():
    assert list(FIGURES)[:13] == [f"fig{i}" for i in range(1, 14)]
    assert all(FIGURES[f"fig{i}"].title == f"Fig. {i}" for i in range(1, 14))
    assert all(c.ours and c.paper for c in FIGURES.values())


def test_git_commit_tolerates_no_repository(tmp_path):
    assert git_commit(tmp_path) is None
    assert git_commit(Path(__file__).parent)  # this checkout


def test_missing_inputs_are_named_and_every_input_listed(tree):
    html = page(tree)
    assert '<li class="missing"><code>results/figures/fig7.png</code></li>' in html
    assert '<li class="missing"><code>results/figures/fig4.png</code></li>' not in html
    given = section(html, "Inputs given")
    assert all(f"<code>{p}</code>" in given for p in INPUTS)
    partial = page(tree, inputs=INPUTS[1:])
    assert '<li class="missing"><code>results/tables/reproduction.csv</code></li>' in partial
    assert "missing: <code>results/tables/reproduction.csv</code> was not given" in partial


def test_open_questions_come_from_assumption_rows_escaped(tree):
    qa = section(page(tree), "Open questions answered")
    assert "<h3>QLV reading</h3>" in qa and "<td>overstress</td>" in qa
    assert "evidence &lt;b&gt;here&lt;/b&gt;" in qa  # CSV text is escaped, never markup
    with pytest.raises(ValueError, match=r"open_questions\['Densities'\] = \['rho_cord'\]"):
        page(tree, open_questions={"Densities": ["rho_cord"]})


def test_bad_benchmarks_are_named(tree):
    bad = tree / "results/benchmarks/meshes/bad.tsv"
    bad.write_text("seconds\n1.0\n")
    with pytest.raises(ValueError, match=r"bad.tsv: benchmark columns \['s', 'max_rss'"):
        read_benchmark(bad)
    bad.unlink()
    (tree / "results/benchmarks/loose.tsv").write_text(HEADER)
    with pytest.raises(ValueError, match="loose.tsv: benchmark outside a stage folder"):
        stage_costs("results/benchmarks")


# --- the report configuration -------------------------------------------------------------

def test_report_open_questions_name_recorded_assumptions():
    """Every assumption the report's open-questions section quotes exists in
    data/paper/assumptions.csv (a renamed row would otherwise vanish from the report)."""
    from pathlib import Path

    import yaml

    from cordsim.data import paper

    root = Path(__file__).resolve().parents[1]
    figs = yaml.safe_load((root / "config" / "config.yaml").read_text())["figures"]
    quantities = set(paper.load_table("assumptions")["quantity"])
    for topic, names in figs["report"]["open_questions"].items():
        assert set(names) <= quantities, topic


def test_complete_adds_every_reported_number_no_stage_wrote_with_the_reason():
    reported = pd.DataFrame({
        "quantity": ["transverse_compression", "unloading_duration_shortfall",
                     "unloading_duration_shortfall", "literature_pia_damage_strain_min"],
        "case": ["pellet_I", "mean", "mean", "jin_2006"], "value": ["63", "60", "5.2", "20"],
        "unit": ["%", "%", "ms", "%"], "sentence": ["s"] * 4})
    stages = table([row("transverse_compression", "pellet_I", 63.0, 61.0, "%"),
                    row("unloading_duration_shortfall", "mean", 60.0, 50.0, "%")])
    out = complete(stages, reported)
    assert len(out) == 4 and list(out.columns) == COLUMNS
    added = out.iloc[2:].set_index("unit")
    assert added.loc["ms", "quantity"] == "unloading_duration_shortfall"
    assert added.loc["ms", "paper"] == 5.2 and pd.isna(added.loc["ms", "project"])
    assert added.loc["ms", "note"] == "not computed by any stage in this configuration"
    assert added.loc["%", "note"].startswith("quoted by the paper from the literature")
    assert complete(out, reported).equals(out)  # nothing left to add


def test_complete_covers_the_shipped_reported_table():
    out = complete(table([]), load_table("reported"))
    assert len(out) == len(load_table("reported")) and out["project"].isna().all()
