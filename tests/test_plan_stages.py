"""The workflow's start check (cordsim.config.workflow) and stage plans (cordsim.plan: common,
targets, meshes, materials, indentation, impact, studies, gap, figures): what each stage file of
workflow/rules/ reads, built from the shipped configurations."""

import copy
import json
import re
import shutil
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from cordsim.config.validate import ConfigError
from cordsim.config.workflow import check_start
from cordsim.plan.common import config_files
from cordsim.plan.figures import REPORT, figures_plan, unbenchmarked
from cordsim.plan.gap import EXAMPLE_TABLE, gap_plan
from cordsim.plan.impact import impact_plan, relax_group
from cordsim.plan.indentation import indentation_plan
from cordsim.plan.materials import materials_plan
from cordsim.plan.meshes import meshes_plan
from cordsim.plan.studies import studies_plan
from cordsim.plan.targets import REPRODUCTION_TABLE, Stage, Stages, reproduction_stage
from cordsim.studies.impact import impact_run_resources
from cordsim.gap.pipeline import merge as merged

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def load(name):
    return yaml.safe_load((ROOT / "config" / name).read_text())


@pytest.fixture(scope="module")
def paper():
    return load("config.yaml")


@pytest.fixture(scope="module")
def smoke(paper):
    return merged(paper, load("smoke.yaml"))


@pytest.fixture(scope="module")
def stages(paper):
    """The default run's stages, added in the Snakefile's include order."""
    reg = Stages()
    meshes = reg.add(meshes_plan(paper))
    reg.add(materials_plan(paper))
    reg.add(indentation_plan(paper))
    impact = reg.add(impact_plan(paper, reg, meshes.catalogue))
    studies = reg.add(studies_plan(paper, impact, meshes.catalogue))
    reg.add(gap_plan(paper))
    figures = reg.add(figures_plan(paper, reg, meshes.catalogue))
    reg.add(reproduction_stage())
    return SimpleNamespace(registry=reg, meshes=meshes, impact=impact, studies=studies,
                           figures=figures)


def test_stages_sum_their_plans_in_the_order_added():
    reg = Stages()
    a = reg.add(Stage(targets=("a.csv", "shared.png"), reproduction=("a_rows.csv",),
                      impact_runs={"r1": {"mesh": "m"}}))
    assert reg.add(Stage(targets=("shared.png", "page.html", "b.nc"),
                         benchmark_stages={"impact/r2.tsv": "b"},
                         impact_runs={"r2": {"mesh": "n"}})).targets[0] == "shared.png"
    assert a.targets == ("a.csv", "shared.png")
    assert reg.targets() == ["a.csv", "shared.png", "shared.png", "page.html", "b.nc"]
    # each final figure and table once, never the page itself nor a dataset
    assert reg.report_inputs("page.html") == ["a.csv", "shared.png"]
    assert reg.reproduction_parts() == ["a_rows.csv"]
    assert reg.impact_runs() == {"r1": {"mesh": "m"}, "r2": {"mesh": "n"}}
    assert reg.benchmark_stages() == {"impact/r2.tsv": "b"}


def test_a_bad_value_is_located_in_the_file_that_sets_it(paper, tmp_path):
    overlay = tmp_path / "bad.yaml"
    overlay.write_text("impact: {velocity_m_s: .nan}\n")
    config = merged(paper, {"impact": {"velocity_m_s": float("nan")}})
    with pytest.raises(ConfigError, match=re.escape(
            f"{overlay}: impact.velocity_m_s = nan: must be a finite number > 0 and < 100")):
        check_start(config, SCHEMA, [overlay], {}, {})


def test_a_command_line_value_is_typed_before_the_schema(paper):
    """--config impact={velocity_m_s: 4.2} arrives as a string; it passes once typed."""
    config = merged(paper, {"impact": {"velocity_m_s": "4.2"}})
    check_start(config, SCHEMA, [], {"impact": {"velocity_m_s": "4.2"}}, {})
    assert config["impact"]["velocity_m_s"] == 4.2


@pytest.mark.parametrize("threads", [0, SimpleNamespace(raw=0)])
def test_a_rule_with_no_thread_stops_the_run(paper, threads):
    with pytest.raises(ConfigError, match=r"^--set-threads impact_run=0: a rule needs threads "
                                          r">= 1$"):
        check_start(copy.deepcopy(paper), SCHEMA, [], {}, {"impact_run": threads})


def test_threads_from_an_expression_pass(paper):
    check_start(copy.deepcopy(paper), SCHEMA, [], {}, {"impact_run": SimpleNamespace(raw="2*n")})


def test_config_files_are_the_base_then_the_overlays_in_order():
    base, smoke, extra = (ROOT / "config" / f for f in ("config.yaml", "smoke.yaml", "x.yaml"))
    assert config_files([base, extra, smoke], [extra, smoke]) == [
        "config/config.yaml", "config/x.yaml", "config/smoke.yaml"]


def test_the_mesh_pattern_matches_exactly_the_catalogue(stages):
    meshes = stages.meshes
    names = sorted(meshes.catalogue)
    assert all(re.fullmatch(meshes.name_pattern, name) for name in names)
    assert not re.fullmatch(meshes.name_pattern, names[0] + "x")
    assert meshes.targets[0] == "results/meshes/quality.csv"
    assert meshes.targets[1:3] == (f"results/meshes/{names[0]}.npz",
                                   f"results/meshes/{names[0]}.msh")


def test_materials_fit_the_virtual_curves_unless_a_user_placed_some(paper, tmp_path):
    plan = materials_plan(paper)
    assert plan.curves == plan.virtual_curves and set(plan.truth) == {"cord", "pia"}
    assert plan.virtual_curves["cord"] == [
        f"results/virtual/cord_compression/rate_{r:g}.csv"
        for r in paper["single_element"]["cord_rates_per_s"]]
    shutil.copytree(ROOT / "data" / "experimental" / "schema", tmp_path / "schema")
    (tmp_path / "cord_compression").mkdir()
    (tmp_path / "cord_compression" / "trial.csv").write_text("")
    user = materials_plan(paper, tmp_path)
    assert [Path(p).name for p in user.curves["cord"]] == ["trial.csv"]
    assert user.curves["pia"] == plan.virtual_curves["pia"] and set(user.truth) == {"pia"}
    assert user.schemas["cord"] == f"{tmp_path}/schema/cord_compression.json"


def test_the_cord_is_run_in_each_reading_with_nothing_else_changed(paper):
    specs = materials_plan(paper).cord_specs
    assert set(specs) == {"overstress", "normalized"}
    cord = paper["materials"]["cord"]
    for reading, spec in specs.items():
        assert spec["viscoelastic"] == {**cord["viscoelastic"], "reading": reading}
        assert {k: v for k, v in spec.items() if k != "viscoelastic"} == {
            k: v for k, v in cord.items() if k != "viscoelastic"}


def test_indentation_default_runs_are_the_main_runs_of_the_default_reading(paper):
    plan = indentation_plan(paper)
    reading = paper["materials"]["cord"]["viscoelastic"]["reading"]
    rates = sorted(r["rate_per_s"] for r in paper["indentation"]["rates"])
    assert plan.default_reading == reading and plan.default_rates == rates
    assert all(f"_{reading}_r" in f for f in plan.default_files)
    assert len(plan.main_files) == len(rates) * len(paper["indentation"]["readings"])
    assert all(re.fullmatch(plan.run_pattern, name) for name in plan.runs)
    assert plan.run_files == [f"results/indentation/{n}.nc" for n in sorted(plan.runs)]


def test_impact_runs_are_looked_up_among_every_stage(stages, paper):
    impact, studies = stages.impact, stages.studies
    study_run = sorted(studies.impact_runs)[0]
    assert study_run not in impact.impact_runs
    spec = impact.run(study_run)  # a run another stage (studies) plans
    assert spec == studies.impact_runs[study_run]
    assert impact.relax_group(study_run) == relax_group(spec)
    assert impact.relaxation(relax_group(spec))["mesh"] == spec["mesh"]
    assert impact.run_resources(study_run) == impact_run_resources(
        stages.meshes.catalogue[spec["mesh"]])
    with pytest.raises(KeyError, match="I_unplanned"):
        impact.run("I_unplanned")
    pellets = [p["name"] for p in paper["impact"]["pellets"]]
    assert sorted(impact.decks) == sorted(pellets)
    assert all(impact.deck_run(p)["reading"] == impact.default_reading for p in pellets)


def test_study_benchmarks_are_the_runs_and_relaxations_no_validation_run_is(stages):
    impact, studies = stages.impact, stages.studies
    marked = studies.benchmark_stages
    assert set(marked.values()) == {"studies"}
    runs = {p.removeprefix("impact/").removesuffix(".tsv") for p in marked
            if not p.startswith("impact/relaxed/")}
    assert runs == set(studies.impact_runs) and not runs & set(impact.runs)
    validation = {relax_group(s) for s in impact.impact_runs.values()}
    assert not {p.removeprefix("impact/relaxed/").removesuffix(".tsv") for p in marked
                if p.startswith("impact/relaxed/")} & validation
    assert stages.figures.stage_benchmarks == marked


def test_the_default_run_ends_in_the_report_and_the_reproduction_table(stages):
    targets = stages.registry.targets()
    assert targets[-2:] == [REPORT, REPRODUCTION_TABLE]
    inputs = stages.registry.report_inputs(REPORT)
    assert REPORT not in inputs and REPRODUCTION_TABLE in inputs
    assert not any(t.endswith((".nc", ".npz", ".msh", ".xdmf", ".k")) for t in inputs)
    assert stages.registry.reproduction_parts() == [
        f"results/tables/reproduction/{s}.csv"
        for s in ("materials", "indentation", "impact", "studies")]


def test_a_disabled_gap_stage_adds_only_its_example(paper):
    plan = gap_plan(paper)
    assert plan.targets == ("results/gap/example/gap_report.json", EXAMPLE_TABLE)
    assert gap_plan(merged(paper, {"gap": {"example": {"enabled": False}}})).targets == ()
    ex = plan.example
    folder = ROOT / ex["experiment_dir"]
    assert [ROOT / f for f in ex["curves"]] == sorted((folder / "impact").glob("*.csv"))
    runs = json.loads((ROOT / ex["library_files"][0]).read_text())["runs"]
    library = paper["gap"]["example"]["library"]
    assert ex["library_files"][1:] == [f"{library}/runs/{r}.nc" for r in sorted(runs)]
    nowhere = merged(paper, {"gap": {"example": {"experiment_dir": "examples/nowhere"}}})
    with pytest.raises(ValueError, match=r"^gap.example.experiment_dir = 'examples/nowhere' "
                                         r"holds no impact/\*.csv"):
        gap_plan(nowhere)


def test_gap_confirmation_runs_get_their_own_channel_only(smoke):
    plan = gap_plan(smoke)
    assert plan.targets and plan.blind_names == sorted(c["name"] for c in
                                                       smoke["gap"]["blind"]["cases"])
    case = plan.confirm["impact_I"]
    assert case["indentation"] is None and "field_output_interval_us" not in case["impact"]
    assert case["mesh"] == f"results/meshes/{smoke['gap']['library']['impact_mesh']}.npz"
    assert set(case["library"]) == {"grid_step_ms", "impact_window_ms"}
    assert plan.virtual_indentation is None and plan.virtual_indentation_mesh == []
    # every role x case x trial, for the {bcase} of the rule
    assert plan.confirm_files == [f"results/gap/blind/{{bcase}}/confirm/{role}__{c}__1.nc"
                                  for role in ("baseline", "candidate")
                                  for c in ("impact_I", "impact_II")]
    assert re.fullmatch(plan.trial_pattern, "1") and not re.fullmatch(plan.trial_pattern, "2")
    assert plan.blind_report_files[0] == "results/gap/blind/{bcase}/report/gap_report.md"
    assert all(plan.library[Path(f).stem]["effect"] in ("none", "refined")
               for f in plan.mode_files)
    assert plan.diagnosis_params["emulator"] == plan.emulator


def test_the_figures_stage_refuses_a_study_mesh_that_is_not_built(paper):
    bad = merged(paper, {"impact": {"mesh": "impact_h9_t0.13_quarter"}})
    with pytest.raises(ValueError, match=r"^impact.mesh = 'impact_h9_t0.13_quarter' is not a "
                                         r"built mesh; allowed: one of \["):
        figures_plan(bad, Stages(), meshes_plan(paper).catalogue)


def test_the_gap_stage_adds_its_figure_and_tables_to_the_report(paper, smoke):
    off, on = (figures_plan(c, Stages(), meshes_plan(c).catalogue) for c in (paper, smoke))
    assert off.virtual_figures == ["fig3", "fig4", "fig5"]  # no user data ships
    assert on.virtual_figures == ["fig3", "fig4", "fig5", "gap_blind"]
    assert set(on.tables) > set(off.tables) and EXAMPLE_TABLE in off.tables.values()
    assert on.expected[:14] == [f"results/figures/fig{i}.png" for i in range(1, 14)] + [
        "results/figures/gap_blind.png"]


def test_unbenchmarked_rules_leave_out_all():
    rules = [SimpleNamespace(name=n, benchmark=b) for n, b in
             (("report", "x.tsv"), ("all", None), ("lsdyna", None), ("copy", None))]
    assert unbenchmarked(rules) == ["copy", "lsdyna"]
