"""Configuration validation: the paper's config is valid, and each kind of bad value stops with
one line that names the key, the value and the allowed range."""

import copy
from pathlib import Path

import pytest
import yaml

from cordsim.config.schema import config_schema
from cordsim.config.validate import ConfigError, validate_config
from cordsim.gap.pipeline import merge as merged

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = config_schema()


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_paper_config_is_valid(config):
    validate_config(config, SCHEMA)


def test_smoke_config_is_valid(config):
    smoke = yaml.safe_load((ROOT / "config" / "smoke.yaml").read_text())
    validate_config(merged(config, smoke), SCHEMA)


def _with(config, path, value):
    """A copy of ``config`` with ``value`` at the key ``path``."""
    bad = copy.deepcopy(config)
    node = bad
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    return bad


@pytest.mark.parametrize(
    "path, value, expected",
    [
        (("materials", "cord", "mu_Pa"), -3.0, "materials.cord.mu_Pa = -3.0: must be > 0"),
        (("materials", "pia", "nu"), 0.5, "materials.pia.nu = 0.5: must be >= 0 and < 0.5"),
        (
            ("materials", "cord", "viscoelastic", "reading"),
            "linear",
            "materials.cord.viscoelastic.reading = 'linear': must be one of 'overstress', "
            "'normalized'",
        ),
        (
            ("materials", "cord", "viscoelastic", "prony", 1, "G"),
            1.5,
            "materials.cord.viscoelastic.prony[1].G = 1.5: must be >= 0 and <= 1",
        ),
        (("materials", "cord", "bulk_form"), "ln", "materials.cord.bulk_form = 'ln': must be one of"),
        (("materials", "cord", "viscoelastic", "history_precision"), "float16",
         "materials.cord.viscoelastic.history_precision = 'float16': must be one of 'float64', "
         "'float32'"),
        (("impact", "precision"), "double",
         "impact.precision = 'double': must be one of 'float64', 'float32'"),
    ],
)
def test_bad_value_names_key_value_and_range(config, path, value, expected):
    bad = _with(config, path, value)
    with pytest.raises(ConfigError) as err:
        validate_config(bad, SCHEMA)
    assert expected in str(err.value)


def test_typo_key_is_rejected_with_allowed_keys(config):
    bad = copy.deepcopy(config)
    bad["materials"]["pia"]["alhpa"] = bad["materials"]["pia"].pop("alpha")
    with pytest.raises(ConfigError) as err:
        validate_config(bad, SCHEMA)
    text = str(err.value)
    assert "materials.pia.alhpa: unknown key (allowed here: alpha," in text
    assert "materials.pia: missing required key ('alpha' is a required property)" in text


def test_a_nested_value_given_with_snakemake_config_says_to_use_an_overlay(config):
    """``--config 'impact={velocity_m_s: 4.5}'`` reaches the workflow as the string
    ``impact = '{velocity_m_s: 4.5}'``, replacing the whole section: one line says what to do."""
    bad = dict(config, impact="{velocity_m_s: 4.5}")
    with pytest.raises(ConfigError) as err:
        validate_config(bad, SCHEMA)
    line = str(err.value).splitlines()[1].strip()
    assert line.startswith("impact = '{velocity_m_s: 4.5}': must be a mapping")
    assert "--configfile" in line


def test_nested_command_line_values_get_their_yaml_types(config):
    """Snakemake hands ``--config 'impact={velocity_m_s: 4.2, formulation: full}'`` over as
    strings: typed, they validate, and the rest of the section is kept."""
    from cordsim.config.validate import type_command_line_values
    cfg = copy.deepcopy(config)
    cfg["impact"].update(velocity_m_s="4.2", formulation="full")
    type_command_line_values(cfg, {"impact": {"velocity_m_s": "4.2", "formulation": "full"},
                                   "materials": {"cord": {"viscoelastic": {"reading":
                                                                           "normalized"}}}})
    assert cfg["impact"]["velocity_m_s"] == 4.2 and cfg["impact"]["formulation"] == "full"
    assert cfg["materials"]["cord"]["viscoelastic"]["reading"] == "normalized"
    assert cfg["impact"]["pellets"] == config["impact"]["pellets"]
    validate_config(cfg, SCHEMA)


def test_unknown_top_level_section_is_rejected(config):
    bad = dict(config, materails={})
    with pytest.raises(ConfigError, match=r"materails: unknown key"):
        validate_config(bad, SCHEMA)


def schema_bounds(prop):
    """(lower, upper, lower_inclusive, upper_inclusive) of a numeric schema property."""
    inf = float("inf")
    if "exclusiveMinimum" in prop:
        lo, lo_inc = prop["exclusiveMinimum"], False
    else:
        lo, lo_inc = prop.get("minimum", -inf), "minimum" in prop
    if "exclusiveMaximum" in prop:
        hi, hi_inc = prop["exclusiveMaximum"], False
    else:
        hi, hi_inc = prop.get("maximum", inf), "maximum" in prop
    return float(lo), float(hi), lo_inc, hi_inc


@pytest.mark.parametrize("law, schema_def", [("ogden", "ogden"), ("linear_elastic", "linear_elastic"),
                                             ("prony", "prony_term"), ("damage", "damage"),
                                             ("failure", "failure"), ("drainage", "drainage")])
def test_schema_ranges_mirror_the_material_declarations(law, schema_def):
    """The schema and cordsim.materials.params declare the same keys and ranges (no drift)."""
    from cordsim.materials import PARAMETERS

    props = SCHEMA["$defs"][schema_def]["properties"]
    for p in PARAMETERS[law]:
        resolved = props[p.key]
        if "$ref" in resolved:
            resolved = SCHEMA["$defs"][resolved["$ref"].rsplit("/", 1)[1]]
        assert schema_bounds(resolved) == (p.lower, p.upper, p.lower_inclusive,
                                           p.upper_inclusive), p.key


def test_schema_choices_mirror_the_material_declarations():
    from cordsim.materials import CHOICES

    assert tuple(SCHEMA["$defs"]["ogden"]["properties"]["bulk_form"]["enum"]) == \
        CHOICES["ogden"][0].options
    for choice in CHOICES["viscoelastic"]:
        assert tuple(SCHEMA["$defs"]["viscoelastic"]["properties"][choice.key]["enum"]) == \
            choice.options


@pytest.mark.parametrize(
    "path, value, expected",
    [
        (("materials", "cord", "mu_Pa"), float("nan"),
         "materials.cord.mu_Pa = nan: must be a finite number > 0"),
        (("materials", "cord", "alpha"), float("inf"),
         "materials.cord.alpha = inf: must be a finite number > 0 and <= 50"),
        (("materials", "pia_linear", "nu"), float("-inf"),  # the linear law's range, not Ogden's
         "materials.pia_linear.nu = -inf: must be a finite number > -1 and < 0.5"),
        (("impact", "velocity_m_s"), float("nan"),
         "impact.velocity_m_s = nan: must be a finite number > 0 and < 100"),
        (("impact", "pellet_mass_g"), float("inf"),
         "impact.pellet_mass_g = inf: must be a finite number > 0 and < 1000"),
        (("impact", "friction"), float("nan"),
         "impact.friction = nan: must be a finite number >= 0 and <= 1"),
        (("impact", "rate_threshold_per_s"), float("inf"),  # no upper bound in the schema
         "impact.rate_threshold_per_s = inf: must be a finite number > 0"),
        (("indentation", "rates", 0, "target_dt_us"), float("nan"),  # oneOf null | number
         "indentation.rates[0].target_dt_us = nan: must be a finite number > 0 and <= 1000"),
        (("gap", "nuisance", "friction", 0), float("nan"),
         "gap.nuisance.friction[0] = nan: must be a finite number"),
    ],
)
def test_non_finite_number_is_rejected_once_with_its_range(config, path, value, expected):
    """YAML's .nan / .inf pass JSON Schema's comparisons; each is named once, with its range."""
    bad = _with(config, path, value)
    with pytest.raises(ConfigError) as err:
        validate_config(bad, SCHEMA)
    lines = str(err.value).splitlines()[1:]
    assert [line.strip() for line in lines] == [expected]


def test_an_error_line_names_the_file_that_sets_its_key(tmp_path):
    """The last source in merge order that holds the key names it; a list is replaced whole,
    so the file holding the list sets its items; --config values come last."""
    from cordsim.config.validate import ConfigError, locate, origin
    base = {"impact": {"velocity_m_s": 4.5, "pellets": [{"name": "I"}, {"name": "II"}]},
            "materials": {"cord": {"mu_Pa": 209.0}}}
    overlay = {"impact": {"velocity_m_s": float("nan"), "pellets": [{"name": "I"}]}}
    sources = [("config.yaml", base), ("my.yaml", overlay)]
    assert origin("impact.velocity_m_s", sources) == "my.yaml"
    assert origin("materials.cord.mu_Pa", sources) == "config.yaml"
    assert origin("impact.pellets[0].name", sources) == "my.yaml"
    assert origin("gap.enabled", sources) is None
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(base))
    (tmp_path / "my.yaml").write_text("impact: {velocity_m_s: .nan}\n")
    files = [tmp_path / "config.yaml", tmp_path / "my.yaml"]
    err = ConfigError("invalid configuration:\n  impact.velocity_m_s = nan: must be finite\n"
                      "  materials.cord.mu_Pa = -3.0: must be > 0\n  <top level>: odd")
    assert str(locate(err, files, {"materials": {"cord": {"mu_Pa": -3.0}}})).split("\n  ") == [
        "invalid configuration:", f"{files[1]}: impact.velocity_m_s = nan: must be finite",
        "--config: materials.cord.mu_Pa = -3.0: must be > 0", "<top level>: odd"]
