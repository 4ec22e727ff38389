"""Cross-field configuration rules (cordsim.config.rules): the paper's and the smoke configs keep
them, and each broken rule stops with one line that starts with its key path."""

import copy
from pathlib import Path

import pytest
import yaml

from cordsim.config.validate import ConfigError
from cordsim.config.rules import check_consistency
from cordsim.gap.pipeline import merge as merged

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def paper():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def smoke(paper):
    """The paper's config with the smoke overlay: the gap stage enabled."""
    return merged(paper, yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text()))


@pytest.mark.parametrize("name", ["config.yaml", "gap_medium.yaml", "gap_full.yaml", "smoke.yaml"])
def test_shipped_configs_keep_every_rule(paper, name):
    overlay = yaml.safe_load((ROOT / "config" / name).read_text())
    check_consistency(merged(paper, overlay))


def broken(config, edit):
    bad = copy.deepcopy(config)
    edit(bad)
    with pytest.raises(ConfigError) as err:
        check_consistency(bad)
    return [line.strip() for line in str(err.value).splitlines()[1:]]


def _set(path, value):
    def edit(cfg):
        node = cfg
        for part in path[:-1]:
            node = node[part]
        node[path[-1]] = value
    return edit


CORD = ("materials", "cord")
PRONY = [{"G": 0.5, "beta_per_s": 2.0}, {"G": 0.6, "beta_per_s": 13.0}]
DRAINAGE = {"nu_drained": 0.45, "permeability_m4_per_N_s": 1e-12, "drainage_length_mm": 2.5}


@pytest.mark.parametrize("edit, expected", [
    (_set((*CORD, "viscoelastic"), {"reading": "normalized", "prony": PRONY}),
     "materials.cord.viscoelastic.prony: sum of G = 1.1: must be < 1"),
    (_set((*CORD, "viscoelastic"), {"reading": "overstress", "prony": PRONY}),
     "materials.cord.viscoelastic.prony: sum of G = 1.1: must be < 1"),
    (lambda c: (c["materials"]["cord"].update(nu=0.4, drainage=DRAINAGE)),
     "materials.cord.drainage.nu_drained = 0.45: must be <= materials.cord.nu = 0.4"),
    (_set(("impact", "output_interval_us"), 30000.0),
     "impact.output_interval_us = 30000.0: must be <= impact.end_time_ms = 25.0 ms (25000 us)"),
    (_set(("fitting", "bounds", "alpha"), [50.0, 0.5]),
     "fitting.bounds.alpha = [50.0, 0.5]: must be [low, high] with low < high"),
    (_set(("fitting", "bounds", "mu_Pa"), [10.0, 10.0]),
     "fitting.bounds.mu_Pa = [10.0, 10.0]: must be [low, high] with low < high"),
    (_set(("impact", "pellets"), [{"name": "I", "face_area_mm2": 314.0},
                                  {"name": "I", "face_area_mm2": 157.0}]),
     "impact.pellets[1].name = 'I': also the name of impact.pellets[0] (each pellet once)"),
    (_set(("impact", "mesh"), "impact_h0.5_t0.13_quarter"),
     "impact.mesh = 'impact_h0.5_t0.13_quarter': not among meshes.builds"),
    (_set(("studies", "pia", "meshes", 1), "impact_h0.8_t0.3_quarter"),
     "studies.pia.meshes[1] = 'impact_h0.8_t0.3_quarter': not among meshes.builds"),
    (_set(("indentation", "mesh_study", "meshes", 0), "indentation_h0.3_t0.13_quarter"),
     "indentation.mesh_study.meshes[0] = 'indentation_h0.3_t0.13_quarter': not among"),
    (lambda c: c["meshes"]["builds"].append({"case": "impact", "element_size_mm": 0.0001,
                                             "pia_thickness_mm": 0.13, "symmetry": "quarter"}),
     "meshes.builds[14].element_size_mm = 0.0001: about 3.85e+15 elements for "
     "impact_h0.0001_t0.13_quarter, over the guard of 5,000,000"),
])
def test_broken_rule_is_one_line_with_its_key_path(paper, edit, expected):
    lines = broken(paper, edit)
    assert len(lines) == 1 and lines[0].startswith(expected), lines


def test_finest_study_mesh_is_well_within_the_element_guard(paper):
    """The guard is no constraint on the study: its finest mesh is a tenth of it."""
    from cordsim.config.rules import MAX_ELEMENTS
    from cordsim.mesh import MeshSpec

    finest = MeshSpec("impact", 7e-3, 5e-3, 0.13e-3, 0.14, 0.2e-3, "quarter")
    assert finest.estimated_elements < 0.15 * MAX_ELEMENTS


@pytest.mark.parametrize("edit, expected", [
    (_set(("gap", "diagnosis", "calibration"), ["impact_III"]),
     "gap.diagnosis.calibration[0] = 'impact_III': not a case gap.cases runs (runs: impact_I, "
     "impact_II)"),
    (_set(("gap", "library", "impact_mesh"), "impact_h2_t0.13_quarter"),
     "gap.library.impact_mesh = 'impact_h2_t0.13_quarter': not among meshes.builds"),
    (_set(("gap", "library", "refinement"), {"impact_mesh": "impact_h0.9_t0.13_quarter"}),
     "gap.library.refinement.impact_mesh = 'impact_h0.9_t0.13_quarter': not among"),
    (_set(("gap", "nuisance", "velocity_m_s"), [4.8, 4.2]),
     "gap.nuisance.velocity_m_s = [4.8, 4.2]: must be [low, high] with low <= high"),
    (lambda c: (c["gap"]["cases"].update(indentation_rates_per_s=[0.5]),
                *(c["gap"][s].update(indentation_mesh="indentation_h1.2_t0.13_quarter")
                  for s in ("library", "virtual")),
                c["gap"]["library"]["refinement"].pop("indentation_mesh")),
     "gap.cases.indentation_rates_per_s[0] = 0.5: no entry of that rate_per_s"),
    (_set(("gap", "blind", "cases", 1, "effects"), {"cord_damage": {"softening": 0.9}}),
     "gap.blind.cases[1].effects (b05_cord_damage): effect cord_damage: softening = 0.9"),
    (lambda c: (c["materials"]["cord"].update(nu=0.4),
                c["gap"]["blind"]["cases"][1].update(effects={"fluid_flow": {"nu_drained": 0.45}})),
     "gap.blind.cases[1].effects (b05_cord_damage): effects fluid_flow: "
     "materials.cord.drainage.nu_drained = 0.45: must be <= materials.cord.nu = 0.4"),
])
def test_broken_gap_rule_is_one_line_with_its_key_path(smoke, edit, expected):
    lines = broken(smoke, edit)
    assert len(lines) == 1 and lines[0].startswith(expected), lines


def test_disabled_gap_stage_is_not_checked(paper):
    """The default run leaves the gap stage out: its references are not the run's."""
    bad = copy.deepcopy(paper)
    bad["gap"]["diagnosis"]["calibration"] = ["impact_IV"]
    check_consistency(bad)

