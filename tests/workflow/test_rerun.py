"""Incremental reruns (issues 2 and 8): after a complete smoke run, changing one configuration value
makes `snakemake -n` list exactly the jobs downstream of it, and nothing else."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

import cordsim
from snakemake_dry_run import dry_run

pytestmark = pytest.mark.workflow


def overlay(tmp_path, mapping):
    path = tmp_path / "overlay.yaml"
    path.write_text(yaml.safe_dump(mapping))
    return path


def test_complete_smoke_run_is_up_to_date(smoke_dir):
    assert dry_run(smoke_dir) == {}


# What each stage reruns when its simulations change (smoke config: one pellet and one rate,
# both QLV readings for impact); the report and the reproduction table sit above everything.
REPORT = {"reproduction_table": 1, "report": 1, "all": 1}
IMPACT = {"impact_run": 2, "impact_figure": 5, "impact_qlv_reading": 1, "impact_reproduction": 1,
          "impact_runs_table": 1, "lsdyna_deck": 1, "impact_fields": 2}
INDENTATION = {"indentation_run": 2, "fig6": 1, "indentation_convergence": 1,
               "indentation_mass_scaling": 1, "indentation_reproduction": 1,
               "indentation_runs_table": 1}
# The studies' impact runs (smoke: pellet I in the default reading): the 3 meshes of the GCI
# triplet (its impact overrides -- an end past the deformation peak, subcycling -- set even the
# coarse member apart from the validation run), the minimum, average and maximum velocities of
# the pellet's trials (the validation runs go at the pellets' common average, not at any of
# these), pia 0.13 / 0.2 / 0.27 mm (their end at separation sets even the 0.13 mm one apart from
# the validation run), the bare cord (0 mm: no pia material) and the linear elastic pia: 11
# runs; then their tables and figures
STUDY_RUNS = {"mesh": 3, "velocity": 3, "pia_ogden": 3, "pia_bare": 1, "pia_linear": 1}
# Relaxed states (impact_relax): one per QLV reading for the validation runs, which the velocity
# runs and the coarse convergence member share (they differ only after the relaxation), plus one
# per other mesh or pia material
STUDY_RELAX = {"mesh": 2, "velocity": 0, "pia_ogden": 2, "pia_bare": 1, "pia_linear": 1}
STUDIES = {"study_richardson": 1, "study_table": 2, "study_figure": 3, "study_reproduction": 1}
# The gap stage (smoke: impact pellets I and II, one candidate, two blind cases): its library
# (the baseline, the candidate, the baseline again on the refinement mesh), virtual experiments
# and confirmation runs (each blind diagnosis's baseline and best candidate on both pellets)
# read the cord and pia materials and the impact section, never indentation (smoke has no
# indentation case)
GAP = {"gap_library_run": 30, "gap_virtual": 2, "gap_emulator_check": 1, "gap_diagnose_blind": 2,
       "gap_blind_summary": 1, "gap_paper": 1, "gap_discrimination": 1,
       "gap_confirm_run": 8, "gap_confirm": 2}


def runs(*groups, relax=True):
    """impact_run jobs: the 2 validation runs plus the study runs of ``groups``; with ``relax``
    also their relaxations (impact_relax jobs)."""
    out = {"impact_run": 2 + sum(STUDY_RUNS[g] for g in groups)}
    if relax:
        out["impact_relax"] = 2 + sum(STUDY_RELAX[g] for g in groups)
    return out


@pytest.mark.parametrize(
    "change, expected",
    [
        (  # the cord is in both validation cases and every study run: all rerun
            {"materials": {"cord": {"mu_Pa": 210.0}}},
            {"single_element_cord": 2, "virtual_cord_curves": 1, "fit_material": 1, "fig4": 1,
             "table1": 1, "materials_reproduction": 1, **IMPACT, **INDENTATION, **STUDIES,
             **runs(*STUDY_RUNS), **GAP, **REPORT},
        ),
        (  # a pia material value: both cases, the pia fit and every study run with an Ogden pia
            # -- never the linear elastic pia run nor the bare cord
            {"materials": {"pia": {"alpha": 12.0}}},
            {"single_element_pia": 1, "virtual_pia_curves": 1, "fit_material": 1, "fig5": 1,
             "table1": 1, "materials_reproduction": 1, **IMPACT, **INDENTATION, **STUDIES,
             **runs("mesh", "velocity", "pia_ogden"), **GAP, **REPORT},
        ),
        (  # the linear elastic pia's modulus: its one run, the pia table, Fig. 10, the rows
            {"materials": {"pia_linear": {"E_Pa": 40.0e+6}}},
            {"impact_relax": 1, "impact_run": 1, "study_table": 1, "study_figure": 1,
             "study_reproduction": 1, **REPORT},
        ),
        (  # the nominal pellet velocity: only the gap stage, whose library and virtual
            # experiments centre on it, and the report -- not the reproduction table (no gap
            # row); the validation runs and the studies go at the trials' common average speed
            # (impact.velocity_source: common_average)
            {"impact": {"velocity_m_s": 4.0}},
            {**GAP, "report": 1, "all": 1},
        ),
        (  # every pellet at the reported velocity instead: the impact case and the studies at
            # it -- never the velocity study (the paper's table gives its velocities) or Figs 3,
            # 11, nor a relaxation (the pellet arrives after it)
            {"impact": {"velocity_source": "reported"}},
            {**IMPACT, **runs("mesh", "pia_ogden", "pia_bare", "pia_linear", relax=False),
             "study_richardson": 1, "study_table": 1, "study_figure": 1, "study_reproduction": 1,
             **GAP, **REPORT},
        ),
        (  # the working precision: every impact run but the relaxations (float64 always)
            # and their tables and figures -- never a gap run (float64 always:
            # cordsim.gap.jobs.NOT_GAP_IMPACT_KEYS)
            {"impact": {"precision": "float64"}},
            {**IMPACT, **runs(*STUDY_RUNS, relax=False), **STUDIES, **REPORT},
        ),
        (  # the field output step: the validation runs (they take the frames), their field
            # files and everything that reads the runs (the deck reads their section) -- no study
            # or gap run (they take no frames), no relaxation (the frames come after it)
            {"impact": {"field_output_interval_us": 1000.0}},
            {**IMPACT, **REPORT},
        ),
        (  # the GCI safety factor: the convergence table and the rows, no simulation
            {"studies": {"mesh_convergence": {"safety_factor": 1.5}}},
            {"study_richardson": 1, "study_reproduction": 1, **REPORT},
        ),
        (  # the convergence runs' subcycling: those runs and the convergence table only
            {"studies": {"mesh_convergence": {"impact": {"subcycle": 2}}}},
            {"impact_run": STUDY_RUNS["mesh"], "study_richardson": 1, "study_reproduction": 1,
             **REPORT},
        ),
        (  # the indenter friction: the indentation case only
            {"indentation": {"model": {"indenter_friction": 0.2}}},
            {**INDENTATION, **REPORT},
        ),
        (  # the emulators' smoothing: the gap stage's fits and the report, never a library run
            # (a run reads only its channel's gap.library keys, cordsim.gap.library.RUN_SETTINGS)
            # nor the reproduction table (no gap row)
            {"gap": {"library": {"smoothing": 1.0e-6}}},
            {**{k: v for k, v in GAP.items() if k not in ("gap_library_run", "gap_virtual")},
             "report": 1, "all": 1},
        ),
        (  # the indentation library's depth: no run of an impact-only suite, only the report,
            # whose banner names the configuration files
            {"gap": {"library": {"final_compression": 0.8}}},
            {"report": 1, "all": 1},
        ),
        (  # the virtual data's noise: the fits, never a simulation
            {"fitting": {"virtual": {"noise_fraction": 0.03}}},
            {"virtual_cord_curves": 1, "virtual_pia_curves": 1, "fit_material": 2, "fig4": 1,
             "fig5": 1, "table1": 1, "materials_reproduction": 1, **REPORT},
        ),
    ],
)
def test_one_value_reruns_exactly_its_downstream_jobs(smoke_dir, tmp_path, change, expected):
    assert dry_run(smoke_dir, overlay(tmp_path, change)) == expected


@pytest.mark.parametrize("module, edit, expected", [
    # a module of the indentation case (settings, model, run or its metrics: each in the
    # indentation hash, cordsim.plan.common): the indentation runs, and the gap library's (its
    # hash holds every scenario) -- no warm-up, whose rerun would rerun every simulation
    *[(module, "code", {**INDENTATION, **GAP, **REPORT})
      for module in ("scenarios/indentation.py", "scenarios/indentation_settings.py",
                     "scenarios/indentation_model.py", "scenarios/indentation_metrics.py")],
    # a module of the impact case (settings, model, run or its metrics: each in the impact hash,
    # cordsim.plan.common):
    # every impact run and relaxation, validation and study alike, all that reads them, and the
    # gap library -- not the LS-DYNA deck (it reads the mesh and its params, no run)
    *[(module, "code", {**{k: v for k, v in IMPACT.items() if k != "lsdyna_deck"}, **STUDIES,
                        **runs(*STUDY_RUNS), **GAP, **REPORT})
      for module in ("scenarios/impact.py", "scenarios/impact_settings.py",
                     "scenarios/impact_model.py", "scenarios/impact_metrics.py")],
    # a case's plan: no job (the runs get what it plans as params; the runs table follows its
    # script, like every analysis rule)
    ("plan/impact.py", "code", {}),
    ("plan/indentation.py", "code", {}),
    # a diagnosis module: no job (analysis rules follow their scripts; docs/gap.md)
    ("gap/where.py", "code", {}),
    # a plotting module: exactly the figures it draws, and the report that shows them
    ("reporting/plots/impact.py", "code", {"impact_figure": 5, "report": 1, "all": 1}),
    ("reporting/plots/studies.py", "code", {"study_figure": 3, "report": 1, "all": 1}),
    # the plotting modules' shared helpers: the figures of both
    ("reporting/plots/common.py", "code",
     {"impact_figure": 5, "study_figure": 3, "report": 1, "all": 1}),
    # the compiled code: the warm-up and every simulation
    ("solver/hex8.py", "code", None),
    # a comment or a docstring changes no result: no job, in a simulation's code or a figure's
    ("analysis/_checks.py", "comment", {}),
    ("solver/hex8.py", "docstring", {}),
    ("reporting/plots/impact.py", "comment", {}),
])
def test_a_source_edit_reruns_the_simulations_that_read_it(smoke_dir, tmp_path, module, edit,
                                                            expected):
    package = Path(cordsim.__file__).parent
    src = tmp_path / "src"  # a copy of the package, beside the project's data (it reads them)
    shutil.copytree(package, src / "cordsim", ignore=shutil.ignore_patterns("__pycache__"))
    (tmp_path / "data").symlink_to(package.parents[1] / "data")
    edited = src / "cordsim" / module
    text = edited.read_text()
    if edit == "docstring":
        start = text.index('"""') + 3
        text = text[:start] + "Edited. " + text[start:]
    edited.write_text(text + {"code": "\n_AN_EDIT = 1\n", "comment": "\n# an edit\n",
                              "docstring": ""}[edit])
    jobs = dry_run(smoke_dir, env={**os.environ, "PYTHONPATH": str(src)})
    if expected is None:
        assert jobs["numba_warmup"] == 1 and jobs["impact_run"] == runs(*STUDY_RUNS)["impact_run"]
        assert jobs["indentation_run"] == 2 and jobs["gap_library_run"] == GAP["gap_library_run"]
    else:
        assert jobs == expected


def test_bad_value_stops_before_any_job_with_key_value_and_range(smoke_dir, tmp_path):
    bad = overlay(tmp_path, {"materials": {"cord": {"mu_Pa": -3.0}}})
    out = subprocess.run(["snakemake", "-n", "--configfiles", "config/smoke.yaml", str(bad)],
                         cwd=smoke_dir, capture_output=True, text=True)
    assert out.returncode != 0
    assert f"{bad}: materials.cord.mu_Pa = -3.0: must be > 0" in out.stdout + out.stderr
    assert "Job stats" not in out.stdout + out.stderr
