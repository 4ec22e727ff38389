"""One record per law (cordsim.materials.law.Law): the registry, the declarations, the
validation and every wrapping of the kernel come from it, and a law added outside the package
(tests/neo_hookean_law.py, one module and one line) runs through the uniaxial driver and the
solver and matches its closed form."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from numba.core.registry import CPUDispatcher
from scipy.optimize import brentq

import neo_hookean_law
from cordsim.config.schema import config_schema
from cordsim.config.validate import ConfigError, validate_config
from cordsim.materials import CHOICES, LAWS, PARAMETERS, build, register_law
from cordsim.materials.params import VARIANTS
from cordsim.materials.uniaxial import uniaxial_response
from cordsim.solver.boxmesh import box_mesh
from cordsim.solver.engine import Engine
from cordsim.solver.model import NodalBC, PartSpec, symmetry

CONFIG = Path(__file__).parents[1] / "config" / "config.yaml"
MU, NU = 1.0e3, 0.45
NEO = {"model": "compressible_neo_hookean", "mu_Pa": MU, "nu": NU, "density_kg_m3": 1000.0}
PRONY = {"reading": "overstress", "prony": [{"G": 0.3, "beta_per_s": 20.0}]}
OFF = {"damage": {"softening": 0.0, "energy_scale_Pa": 100.0, "beta": 0.1},
       "failure": {"failure_strain": 0.28, "band_strain": 0.05, "residual": 1.0},
       "drainage": {"nu_drained": NU, "permeability_m4_per_N_s": 1e-12, "drainage_length_mm": 2.5}}


@pytest.fixture
def neo_hookean():
    """The test law registered for one test (the registry restored afterwards, so the package's
    own laws are what the other tests see)."""
    saved = [(table, dict(table)) for table in (LAWS, PARAMETERS, CHOICES)]
    register_law(neo_hookean_law.LAW)
    yield neo_hookean_law.LAW
    for table, entries in saved:
        table.clear()
        table.update(entries)


def closed_form_nominal(stretch):
    """Nominal axial stress of W = mu/2 (I1bar - 3) + K/2 (J - 1)^2 in uniaxial stress,
    F = diag(l, t, t), J = l t^2: sigma = mu J^(-5/3) (b - I1/3 I) + K (J - 1) I, the lateral
    stress mu J^(-5/3) (t^2 - l^2)/3 + K (J - 1) = 0 solved for t (brentq to round-off), then
    P = sigma_xx t^2 = mu J^(-5/3) (l^2 - t^2) t^2."""
    K = 2.0 * MU * (1.0 + NU) / (3.0 * (1.0 - 2.0 * NU))
    out = []
    for l in np.atleast_1d(stretch):
        def lateral(t):
            J = l * t * t
            return MU * J ** (-5.0 / 3.0) * (t * t - l * l) / 3.0 + K * (J - 1.0)
        t = brentq(lateral, 0.2, 5.0, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        out.append(MU * (l * t * t) ** (-5.0 / 3.0) * (l * l - t * t) * t * t)
    return np.array(out)


def test_the_registry_and_declarations_come_from_the_records():
    assert list(LAWS) == ["ogden", "linear_elastic"]
    for name, law in LAWS.items():
        assert law.name == name
        assert PARAMETERS[name] is law.parameters and CHOICES[name] is law.choices


def _schema_has_the_registry():
    schema = config_schema()["$defs"]
    assert schema["material"]["properties"]["model"]["enum"] == list(LAWS)
    for name, law in LAWS.items():
        keys = {"model", *(p.key for p in law.parameters), *(c.key for c in law.choices)}
        assert set(schema[name]["required"]) == keys
        assert set(schema[name]["properties"]) == keys | {"viscoelastic", *VARIANTS}


def test_schema_law_choices_equal_the_registry():
    """The config schema's law names and each law's keys are those of the registry."""
    _schema_has_the_registry()


def test_a_registered_law_is_a_configuration_model(neo_hookean):
    """Registering is all a law needs to be configured: the schema's model choice and the
    law's keys follow, with the messages every law's keys get."""
    _schema_has_the_registry()
    config = yaml.safe_load(CONFIG.read_text())
    config["materials"]["pia_linear"] = NEO
    validate_config(config, config_schema())
    config["materials"]["pia_linear"] = {**NEO, "nu": 0.5}
    with pytest.raises(ConfigError, match=r"materials.pia_linear.nu = 0.5: must be > -1 and "
                                          r"< 0.5"):
        validate_config(config, config_schema())
    # the third law of the schema's chain of models (ogden, linear_elastic, then this one)
    config["materials"]["pia_linear"] = {**NEO, "mu_Pa": float("nan")}
    with pytest.raises(ConfigError, match=r"materials.pia_linear.mu_Pa = nan: must be a finite "
                                          r"number > 0$"):
        validate_config(config, config_schema())


def test_registering_adds_the_law_everywhere(neo_hookean):
    assert LAWS["compressible_neo_hookean"] is neo_hookean
    assert PARAMETERS["compressible_neo_hookean"] is neo_hookean.parameters
    for spec in (NEO, {**NEO, "viscoelastic": PRONY}, {**NEO, "damage": OFF["damage"]}):
        assert build(spec).kernel is neo_hookean_law.kernel  # one kernel, every wrapping
    with pytest.raises(ValueError, match=r"^materials.neo.nu = 0.5: must be in \(-1, 0.5\)$"):
        build({**NEO, "nu": 0.5}, "materials.neo")
    with pytest.raises(ValueError, match="already taken"):
        register_law(neo_hookean)
    with pytest.raises(ValueError, match="fields must be the keys less their units"):
        register_law(replace(neo_hookean, name="no_density", parameters=neo_hookean.parameters[:2]))


def test_wave_speed_at_reference(neo_hookean):
    """c(F = I) from the kernel equals wave_speed0 = sqrt((K + 4/3 mu) / rho) (round-off)."""
    material = build(NEO)
    _, c, w = material.kernel(material.params, material.new_state(1), 0, np.eye(3), 1e-4)
    assert c == pytest.approx(material.wave_speed0, rel=1e-14) and w == 0.0


@pytest.mark.parametrize("final_strain", [-0.4, 0.3])
def test_uniaxial_response_matches_closed_form(neo_hookean, final_strain):
    """The uniaxial driver's nominal stress against the closed form at every step. Tolerance
    1e-10 relative: the driver's secant stops at a relative step in the lateral stretch of
    1e-13, which leaves a lateral stress of ~K x 1e-13 and moves the axial stress by about
    K/P x 1e-13 relative (K/P < 1e3 from the first step, 0.4 % strain); measured 1.4e-13."""
    ds = uniaxial_response(build(NEO), 1.0, final_strain, n_steps=100)
    got = ds.nominal_stress.values[1:]
    np.testing.assert_allclose(got, closed_form_nominal(ds.stretch.values[1:]), rtol=1e-10)


def test_effects_at_off_values_reproduce_the_bare_law_bit_for_bit(neo_hookean):
    """The variant wrapping of the test law (every effect at its off value) through the driver
    gives the bare law's response exactly: the variant body compiled around an outside law."""
    bare = uniaxial_response(build(NEO), 1.0, -0.3, n_steps=50)
    variant = uniaxial_response(build({**NEO, **OFF}), 1.0, -0.3, n_steps=50)
    np.testing.assert_array_equal(variant.nominal_stress.values, bare.nominal_stress.values)


def test_qlv_wrapping_is_stiffer_and_relaxes(neo_hookean):
    """QLV around the test law (overstress, G = 0.3): at a rate far above beta the response is
    above the elastic one, towards (1 + G) times its isochoric part; far below it equals it."""
    qlv = build({**NEO, "viscoelastic": PRONY})
    slow = uniaxial_response(qlv, 1e-4, -0.2, n_steps=50).nominal_stress.values[-1]
    fast = uniaxial_response(qlv, 1e4, -0.2, n_steps=50).nominal_stress.values[-1]
    elastic = closed_form_nominal(0.8)[0]
    assert slow == pytest.approx(elastic, rel=1e-3)
    assert 1.2 < fast / elastic < 1.3 + 1e-9


def test_single_element_compression_matches_closed_form(neo_hookean):
    """One hex, symmetry planes x = y = z = 0, the top moved at a constant engineering rate of
    1/s from the homogeneous velocity field, through cordsim.solver.engine.Engine: the nominal
    stress (top force / A0) at 10 and 20 % compression against the closed form. Tolerance 1e-4:
    at this rate the FE's own bulk viscosity and inertia are a few 1e-6 of the stress (measured
    7e-6 and 4e-6)."""
    H, rate = 1e-3, 1.0
    mesh = box_mesh((H, H, H), (1, 1, 1))
    sets = mesh.node_sets
    top = sets["zmax"]
    eng = Engine(mesh, {"box": PartSpec(build(NEO), "full")},
                 bcs=[symmetry(sets["xmin"], 0), symmetry(sets["ymin"], 1),
                      symmetry(sets["zmin"], 2),
                      NodalBC(top, (2,), "velocity", lambda t: -rate * H)])
    eng.v[:, 0] = 0.5 * rate * mesh.nodes[:, 0]
    eng.v[:, 1] = 0.5 * rate * mesh.nodes[:, 1]
    strain, stress = [], []
    while eng.t < 0.2 / rate:
        strain.append((eng.x[top, 2].mean() - H) / H)
        eng.cycle()
        stress.append(eng.f_int[top, 2].sum() / H**2)
    strain, stress = np.array(strain), np.array(stress)
    for e in (-0.1, -0.2):
        i = np.argmin(np.abs(strain - e))
        assert stress[i] == pytest.approx(closed_form_nominal(1.0 + strain[i])[0], rel=1e-4)


def test_an_outside_law_stays_out_of_the_package_cache(neo_hookean):
    """After the test law ran bare, in QLV and with effects: no disk-cached function of the
    package was compiled for its parameter type (it would make that function's cache index
    unreadable wherever tests/ cannot be imported)."""
    for spec in (NEO, {**NEO, "viscoelastic": PRONY}, {**NEO, **OFF}):
        uniaxial_response(build(spec), 1.0, -0.1, n_steps=2)
    cached = [f for name, module in list(sys.modules.items()) if name.startswith("cordsim.")
              for f in vars(module).values()
              if isinstance(f, CPUDispatcher) and type(f._cache).__name__ != "NullCache"]
    assert cached
    for f in cached:
        assert not any("NeoHookeanParams" in str(sig) for sig in f.signatures), f.__name__
