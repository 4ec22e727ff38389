"""The gap study's material variants (cordsim.materials.damage / failure / poroviscous / variant)
against hand-computed answers, through the contract kernel (and the uniaxial driver)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import erf

import numba

from cordsim.materials import build, dispatch
from cordsim.materials.uniaxial import uniaxial_response

CORD = {"model": "ogden", "mu_Pa": 209.0, "alpha": 7.52, "nu": 0.499, "density_kg_m3": 1040.0,
        "viscoelastic": {"reading": "overstress",
                         "prony": [{"G": 0.033, "beta_per_s": 2.0},
                                   {"G": 0.296, "beta_per_s": 13.0},
                                   {"G": 0.406, "beta_per_s": 406.0}]}}
CORD_ELASTIC = {k: v for k, v in CORD.items() if k != "viscoelastic"}
PIA = {"model": "ogden", "mu_Pa": 42000.0, "alpha": 12.58, "nu": 0.49, "density_kg_m3": 1130.0}
PIA_LINEAR = {"model": "linear_elastic", "E_Pa": 39.3e6, "nu": 0.3, "density_kg_m3": 1130.0}
DAMAGE = {"softening": 0.5, "energy_scale_Pa": 100.0, "beta": 0.1}
FAILURE = {"failure_strain": 0.28, "band_strain": 0.05, "residual": 0.05}
DRAINAGE = {"nu_drained": 0.35, "permeability_m4_per_N_s": 1e-12, "drainage_length_mm": 2.5}
DT = 1e-5  # s: a step of the impact's time scale (the QLV terms are active)


def with_(spec, **sections):
    return {**spec, **sections}


def run(material, Fs, dt=DT):
    """Drive one point through the deformation gradients ``Fs``: stresses (n, 6), c, w."""
    state = material.new_state(1)
    out, cs, ws = [], [], []
    for F in Fs:
        sigma, c, w = material.kernel(material.params, state, 0, np.asarray(F, dtype=float), dt)
        out.append(sigma)
        cs.append(c)
        ws.append(w)
    return np.array(out), np.array(cs), np.array(ws)


def isochoric_uniaxial(lam):
    """F = diag(l, l^-1/2, l^-1/2) (J = 1): only the isochoric energy is loaded."""
    return np.diag([lam, lam**-0.5, lam**-0.5])


def ogden_w_iso(mu, alpha, lam):
    """Isochoric Ogden energy at F = diag(l, l^-1/2, l^-1/2), Eq. 1 (hand formula)."""
    return mu / alpha * (lam**alpha + 2.0 * lam ** (-alpha / 2.0) - 3.0)


def mixed_path(n=12, seed=3):
    """A loading-unloading history with shear, stretch and volume change (|F - I| up to ~0.35)."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(3, 3))
    amp = np.sin(np.linspace(0.0, math.pi, n)) * 0.3
    return [np.eye(3) + a * A / np.abs(A).max() for a in amp]


def rotation(seed=5):
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def voigt_to_matrix(s):
    return np.array([[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]])


# --- off values reproduce the base law ------------------------------------------------------

OFF = {"damage": {"softening": 0.0, "energy_scale_Pa": 100.0, "beta": 0.1},
       "failure": {"failure_strain": 0.28, "band_strain": 0.05, "residual": 1.0},
       "drainage": {"nu_drained": 0.499, "permeability_m4_per_N_s": 1e-12,
                    "drainage_length_mm": 2.5}}


@pytest.mark.parametrize("base, sections", [
    (CORD, ("damage", "drainage")), (CORD, ("damage",)), (CORD, ("drainage",)),
    (CORD_ELASTIC, ("damage", "failure")), (PIA, ("failure",)), (PIA_LINEAR, ("failure",))])
def test_off_values_reproduce_the_base_kernel_bit_for_bit(base, sections):
    """Every effect at its off value: the variant wrapping (a different code path, compiled for
    its parameter type: composed split, QLV wrapper with zero Prony terms for an elastic law)
    gives the base kernel's stress, wave speed and energy exactly along a mixed
    loading-unloading history."""
    variant = build(with_(base, **{s: OFF[s] for s in sections}))
    baseline = build(base)
    assert type(variant.params).__name__ == "VariantParams"
    assert type(baseline.params).__name__ != "VariantParams"
    got, ref = run(variant, mixed_path()), run(baseline, mixed_path())
    for a, b in zip(got, ref):
        np.testing.assert_array_equal(a, b)


# --- cord_damage (Ogden-Roxburgh) -----------------------------------------------------------

def test_damage_loading_is_the_base_law_and_unloading_is_eta_times_it():
    """Elastic Table 1 cord: isochoric compression to l = 0.5, then back to l = 0.52. Loading is
    the base law bit for bit (W = W_max, eta = 1); at l = 0.52 on unloading the stress is eta x
    the base stress with eta from the hand-computed energies (W = mu/alpha (l^a + 2 l^-a/2 - 3);
    tolerance 1e-12: J = 1 to round-off, so the volumetric part is ~1e-16 of the isochoric)."""
    loading = [isochoric_uniaxial(l) for l in np.linspace(1.0, 0.5, 11)[1:]]
    unloading = [isochoric_uniaxial(l) for l in (0.51, 0.52)]
    damaged = build(with_(CORD_ELASTIC, damage=DAMAGE))
    base = build(CORD_ELASTIC)
    got, _, w = run(damaged, loading + unloading)
    ref, _, w_ref = run(base, loading + unloading)
    np.testing.assert_array_equal(got[:10], ref[:10])
    W_max = ogden_w_iso(209.0, 7.52, 0.5)
    W = ogden_w_iso(209.0, 7.52, 0.52)
    c = 100.0 + 0.1 * W_max
    eta = 1.0 - 0.5 * erf((W_max - W) / c)
    assert 0.65 < eta < 0.75  # inside the erf band (0.691): neither a no-op nor saturated
    np.testing.assert_allclose(got[-1], eta * ref[-1], rtol=1e-12, atol=1e-12 * abs(ref[-1]).max())
    # recoverable energy = int_0^W eta dW' at fixed W_max (quad: an independent integration)
    expected_w = quad(lambda x: 1.0 - 0.5 * erf((W_max - x) / c), 0.0, W, epsabs=0, epsrel=1e-12)[0]
    assert w[-1] == pytest.approx(expected_w, rel=1e-9)
    assert w_ref[-1] == pytest.approx(W, rel=1e-9)


def test_damage_with_qlv_loading_equals_the_qlv_baseline():
    """QLV cord + damage on a monotonic isochoric compression at 1e5 /s-scale steps: eta = 1 on
    the primary path, so the stress equals the QLV baseline bit for bit; the first unloading step
    is softer than the baseline's."""
    path = [isochoric_uniaxial(l) for l in (*np.linspace(1.0, 0.5, 21)[1:], 0.55)]
    got, _, _ = run(build(with_(CORD, damage=DAMAGE)), path)
    ref, _, _ = run(build(CORD), path)
    np.testing.assert_array_equal(got[:-1], ref[:-1])
    assert abs(got[-1][0]) < abs(ref[-1][0])


def test_damage_wave_speed_bounds_the_unloading_tangent():
    """Uniaxial strain F = diag(l, 1, 1), elastic cord (nu = 0.3 here, so the bulk term does not
    hide the isochoric tangent) + damage with a small energy scale (steep unloading): loaded to
    l = 0.6, then unloaded; at l = 0.602 (just past the turn, where the softening is steepest:
    ~5x the base tangent) the longitudinal modulus from a central difference of the
    Kirchhoff stress, d tau / d ln l - tau (kernel.py's measure), stays below the returned
    rho0 c^2, and exceeds the base law's (so the added term is needed)."""
    compressible = {**CORD_ELASTIC, "nu": 0.3}
    spec = with_(compressible, damage={"softening": 0.6, "energy_scale_Pa": 10.0, "beta": 0.0})
    mat, base = build(spec), build(compressible)
    history = [np.diag([l, 1.0, 1.0]) for l in np.linspace(1.0, 0.6, 41)]

    def modulus(material, lam, delta=1e-7):
        taus = []
        for l in (lam * (1 - delta), lam * (1 + delta)):
            state = material.new_state(1)
            for F in history + [np.diag([l, 1.0, 1.0])]:
                sigma, c, _ = material.kernel(material.params, state, 0, F, np.inf)
            taus.append(sigma[0] * l)  # tau = J sigma, J = l
        state = material.new_state(1)
        for F in history + [np.diag([lam, 1.0, 1.0])]:
            sigma, c, _ = material.kernel(material.params, state, 0, F, np.inf)
        tangent = (taus[1] - taus[0]) / (math.log1p(delta) - math.log1p(-delta)) - sigma[0] * lam
        return tangent, 1040.0 * c**2

    tangent, bound = modulus(mat, 0.602)
    _, bound_base = modulus(base, 0.602)
    assert tangent <= bound
    assert tangent > bound_base  # the base law's modulus alone would not be safe here


# --- pia_failure ----------------------------------------------------------------------------

@pytest.mark.parametrize("base", [PIA, PIA_LINEAR])
def test_pia_failure_softens_to_the_residual_and_never_recovers(base):
    """Isochoric tension (J = 1; tolerance 1e-9: for Ogden J - 1 ~ 1e-16 times a bulk modulus 50x
    the shear leaves the volumetric part ~1e-14 of the stress; the St. Venant-Kirchhoff pia's
    tensile tr E part is scaled too): below the 28% failure strain the base law
    bit for bit; at the middle of the band the stress scale is 1 - (1 - 0.05) / 2; beyond the band,
    on unloading to 10% and on reloading to 40%, 0.05 x the base stress. The wave speed stays the
    base law's (a safe bound)."""
    strains = [0.1, 0.2, 0.27, 0.28 + 0.025, 0.4, 0.1, 0.4]
    path = [isochoric_uniaxial(1.0 + e) for e in strains]
    got, c, _ = run(build(with_(base, failure=FAILURE)), path)
    ref, c_ref, _ = run(build(base), path)
    np.testing.assert_array_equal(got[:3], ref[:3])
    for i, scale in ((3, 1.0 - 0.95 / 2.0), (4, 0.05), (5, 0.05), (6, 0.05)):
        np.testing.assert_allclose(got[i], scale * ref[i], rtol=1e-9, atol=1e-9 * abs(ref[i]).max())
    np.testing.assert_array_equal(c, c_ref)


def test_torn_pia_resists_compression_but_not_dilatation():
    """Ogden pia. After tearing (isochoric stretch to 40%), a hydrostatic compression F = 0.98 I
    gives the base pressure exactly (S_iso = 0 there, S_vol kept) and a dilatation F = 1.02 I
    gives 0.05 x it
    (tolerance 1e-12: the isotropic isochoric part is round-off)."""
    mat, base = build(with_(PIA, failure=FAILURE)), build(PIA)
    for a, scale in ((0.98, 1.0), (1.02, 0.05)):
        got, _, _ = run(mat, [isochoric_uniaxial(1.4), a * np.eye(3)])
        ref, _, _ = run(base, [a * np.eye(3)])
        np.testing.assert_allclose(got[-1][:3], scale * ref[-1][:3], rtol=1e-12)


def test_pia_failure_in_uniaxial_tension_drops_to_the_residual():
    """The uniaxial-stress driver (lateral stress zero, state copied between trials): the nominal
    stress equals the base curve to 1e-9 below 28%, and 0.05 x the base at 40% (beyond the band;
    nearly incompressible pia: the volumetric share changes the ratio by < 1%)."""
    mat, base = build(with_(PIA, failure=FAILURE)), build(PIA)
    got = uniaxial_response(mat, 0.05, 0.4, n_steps=80)
    ref = uniaxial_response(base, 0.05, 0.4, n_steps=80)
    strain = ref.engineering_strain.values
    below = strain <= 0.275
    np.testing.assert_allclose(got.nominal_stress.values[below], ref.nominal_stress.values[below],
                               rtol=1e-9)
    assert got.nominal_stress.values[-1] == pytest.approx(0.05 * ref.nominal_stress.values[-1],
                                                          rel=0.01)


# --- fluid_flow (poro-viscous drainage) -----------------------------------------------------

def test_drainage_relaxes_a_volume_step_from_undrained_to_drained_exponentially():
    """QLV cord + drainage: a volume step F = 0.99^(1/3) I applied over one step dt0, then held.
    The pressure is p_u (f + (1 - f) h0 exp(-t / tau)) exactly (the recursion integrates the ramp
    exactly: h0 = (1 - exp(-dt0/tau)) tau / dt0), with f = K_d / K and tau = 4 L^2 / (pi^2 k H_A)
    computed here from Eq. 1's moduli; dt = inf gives the drained f p_u. Tolerance 1e-10: the
    isotropic isochoric and QLV parts are round-off (~1e-16 of the bulk stress)."""
    L, k, nu_d = 1e-3, 4e-8, 0.35  # tau = 3.0 ms: the 8 ms hold covers 2.7 time constants
    mat = build(with_(CORD, drainage={"nu_drained": nu_d, "permeability_m4_per_N_s": k,
                                      "drainage_length_mm": L * 1e3}))
    base = build(CORD)
    mu0 = 209.0 * 7.52 / 2.0
    K = 2.0 * mu0 * 1.499 / (3.0 * (1.0 - 2.0 * 0.499))
    K_d = 2.0 * mu0 * (1.0 + nu_d) / (3.0 * (1.0 - 2.0 * nu_d))
    tau = 4.0 * L**2 / (math.pi**2 * k * (K_d + 4.0 / 3.0 * mu0))
    f = K_d / K
    F = 0.99 ** (1.0 / 3.0) * np.eye(3)
    dt0, dt = 1e-5, 2e-4
    state = mat.new_state(1)
    sigma = np.array(mat.kernel(mat.params, state, 0, F, dt0)[0])
    ref = np.array(base.kernel(base.params, base.new_state(1), 0, F, dt0)[0])
    p_u = -ref[:3].mean()
    h0 = -math.expm1(-dt0 / tau) * tau / dt0
    assert -sigma[:3].mean() == pytest.approx(p_u * (f + (1 - f) * h0), rel=1e-10)
    for n in range(1, 40):
        sigma = np.array(mat.kernel(mat.params, state, 0, F, dt)[0])
        expected = p_u * (f + (1.0 - f) * h0 * math.exp(-n * dt / tau))
        assert -sigma[:3].mean() == pytest.approx(expected, rel=1e-10), n
    sigma = np.array(mat.kernel(mat.params, state, 0, F, np.inf)[0])
    assert -sigma[:3].mean() == pytest.approx(f * p_u, rel=1e-10)
    assert f == pytest.approx(0.006004, rel=1e-4) and tau == pytest.approx(2.975e-3, rel=1e-3)


# --- composition and objectivity ------------------------------------------------------------

def test_damage_and_drainage_compose_additively_on_the_split():
    """QLV cord with damage and drainage along a mixed history: damage acts on S_iso, drainage on
    S_vol, the QLV recursion and the push-forward are linear, so sigma(both) = sigma(damage) +
    sigma(drainage) - sigma(base) to round-off (tolerance 1e-9 of the largest stress). A fast
    drainage (tau = 3 ms, steps of 0.5 ms) so that both effects change the stress by > 1%."""
    path, dt = mixed_path(), 5e-4
    fast = {**DRAINAGE, "permeability_m4_per_N_s": 4e-8, "drainage_length_mm": 1.0}
    both = run(build(with_(CORD, damage=DAMAGE, drainage=fast)), path, dt)[0]
    dmg = run(build(with_(CORD, damage=DAMAGE)), path, dt)[0]
    drn = run(build(with_(CORD, drainage=fast)), path, dt)[0]
    base = run(build(CORD), path, dt)[0]
    scale = abs(base).max()
    np.testing.assert_allclose(both, dmg + drn - base, rtol=0, atol=1e-9 * scale)
    assert abs(dmg - base).max() > 1e-2 * scale and abs(drn - base).max() > 1e-2 * scale


@pytest.mark.parametrize("spec", [with_(CORD, damage=DAMAGE, drainage=DRAINAGE),
                                  with_(PIA, failure=FAILURE)], ids=["cord", "pia"])
def test_variants_are_objective(spec):
    """A superposed rotation R F along the whole history gives R sigma R^T, the same c and w
    (tolerance 1e-10 of the largest stress: round-off of the eigen-solve and push-forward)."""
    mat = build(spec)
    path = [isochoric_uniaxial(1.35) @ F for F in mixed_path()]  # the pia passes its failure strain
    R = rotation()
    s, c, w = run(mat, path)
    sr, cr, wr = run(mat, [R @ F for F in path])
    scale = abs(s).max()
    for a, b in zip(s, sr):
        np.testing.assert_allclose(voigt_to_matrix(b), R @ voigt_to_matrix(a) @ R.T,
                                   rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(cr, c, rtol=1e-12)
    np.testing.assert_allclose(wr, w, rtol=1e-10)


CORD_F32 = with_(CORD, viscoelastic={**CORD["viscoelastic"], "history_precision": "float32"})


@pytest.mark.parametrize("spec", [with_(CORD, damage=DAMAGE, drainage=DRAINAGE),
                                  with_(PIA, failure=FAILURE), CORD_F32,
                                  with_(CORD_F32, damage=DAMAGE)],
                         ids=["cord", "pia", "qlv_float32", "cord_float32"])
def test_variant_block_loop_vectorises(spec):
    """The solver's loop over a block of points compiles to vector code with every variant: a
    libm call in a variant (damage had math.erf) keeps it scalar, 4-5x slower per point."""
    mat = build(spec)
    dispatch.register(mat.params, mat.kernel)
    n = 8
    args = (mat.params, mat.new_state(n), 0, n, np.repeat(np.eye(3)[:, :, None], n, axis=2), 0,
            DT, np.empty((dispatch.N_OUT, n)))
    loop = dispatch._block_loop_uncached  # compiled here, so its IR is at hand
    loop(*args)
    assert " x double>" in loop.inspect_llvm(tuple(numba.typeof(a) for a in args))


@pytest.mark.parametrize("spec", [CORD, with_(CORD, damage=DAMAGE, drainage=DRAINAGE)],
                         ids=["qlv", "variant"])
def test_float32_histories_halve_their_memory_and_stay_within_rounding(spec):
    """``history_precision: float32`` over an impact-like history (65% uniaxial compression and
    release in 6 ms, then rest, to 25 ms at the impact runs' 1.3 us step: 19,231 steps). Each
    step rounds the stored histories once, a random walk of about sqrt(n) 2^-24 (1 + sum G) =
    1.4e-5 of the stress; the stress stays within that of the float64 run (measured 3.4e-6 for
    the QLV cord, 8.5e-7 with damage and drainage), differs from it (the option acts) and the
    history array takes half the bytes."""
    dt = 1.3e-6
    t = np.arange(0.0, 25e-3, dt)
    lam = 1.0 - 0.65 * np.sin(np.pi * np.minimum(t, 6e-3) / 6e-3)
    path = [np.diag([v, v**-0.5, v**-0.5]) for v in lam]
    single = with_(spec, viscoelastic={**spec["viscoelastic"], "history_precision": "float32"})
    m64, m32 = build(spec), build(single)
    assert m32.new_state(4).history.nbytes * 2 == m64.new_state(4).history.nbytes
    s64, s32 = run(m64, path, dt)[0], run(m32, path, dt)[0]
    err = np.abs(s32 - s64).max() / np.abs(s64).max()
    sum_g = sum(term["G"] for term in spec["viscoelastic"]["prony"])
    assert 0.0 < err < math.sqrt(len(t)) * 2.0**-24 * (1.0 + sum_g)


@pytest.mark.slow
def test_single_element_damage_unloading_follows_eta():
    """Solver run (one full-integration element, symmetry planes, mass scaled to 800 steps):
    elastic cord + damage compressed to 30% and smoothly released (top displacement
    -0.3 H sin(pi t / T)), against the same run without damage. Loading: the nominal stresses agree
    to 0.2% (eta = 1; the damaged run's larger wave-speed bound changes the steps, so not bit for
    bit); unloading: their ratio is the hand-computed eta of the isochoric energies to 0.3%
    (measured 0.06-0.08%: J = 1 only to nu = 0.499 and the run is dynamic). ~45 s, mostly the
    element loop's compilation for the two kernels."""
    from cordsim.solver.boxmesh import box_mesh
    from cordsim.solver.engine import Engine
    from cordsim.solver.model import NodalBC, PartSpec, symmetry

    H, peak, T, t_end = 1e-3, 0.3, 1.0, 0.75

    def run_box(spec):
        mesh = box_mesh((H, H, H), (1, 1, 1))
        sets, top = mesh.node_sets, mesh.node_sets["zmax"]
        eng = Engine(mesh, {"box": PartSpec(build(spec), "full")}, target_dt=t_end / 800,
                     bcs=[symmetry(sets["xmin"], 0), symmetry(sets["ymin"], 1),
                          symmetry(sets["zmin"], 2),
                          NodalBC(top, (2,), "displacement",
                                  lambda t: -peak * H * math.sin(math.pi * t / T))])
        rate0 = peak * math.pi / T  # homogeneous start: no start-up wave
        eng.v[:, 0] = 0.5 * rate0 * mesh.nodes[:, 0]
        eng.v[:, 1] = 0.5 * rate0 * mesh.nodes[:, 1]
        t, strain, stress = [], [], []
        while eng.t < t_end * (1 - 1e-9):
            t.append(eng.t)
            strain.append((eng.x[top, 2].mean() - H) / H)
            eng.cycle()
            stress.append(eng.f_int[top, 2].sum() / H**2)
        return np.array(t), np.array(strain), np.array(stress)

    t, strain, stress = run_box(with_(CORD_ELASTIC, damage=DAMAGE))
    tb, _, stress_b = run_box(CORD_ELASTIC)
    W_max = ogden_w_iso(209.0, 7.52, 1.0 + strain.min())
    for frac in (0.2, 0.35, 0.6, 0.7, 0.74):
        i, j = np.argmin(abs(t - frac * T)), np.argmin(abs(tb - frac * T))
        ratio = stress[i] / stress_b[j]
        if frac < 0.5:
            assert ratio == pytest.approx(1.0, rel=2e-3), frac
        else:
            W = ogden_w_iso(209.0, 7.52, 1.0 + strain[i])
            eta = 1.0 - 0.5 * erf((W_max - W) / (100.0 + 0.1 * W_max))
            assert eta < 0.95 and ratio == pytest.approx(eta, rel=3e-3), frac


@pytest.mark.parametrize("spec, message", [
    (with_(CORD, damage={**DAMAGE, "softening": 1.2}),
     "materials.cord.damage.softening = 1.2: must be in [0, 1)"),
    (with_(PIA, failure={**FAILURE, "residual": 0.0}),
     "materials.cord.failure.residual = 0.0: must be in (0, 1]"),
    (with_(PIA, failure={**FAILURE, "strain": 0.3}), "materials.cord.failure.strain: unknown key"),
    (with_(CORD, drainage={"nu_drained": 0.35}),
     "materials.cord.drainage: missing key(s) permeability_m4_per_N_s, drainage_length_mm"),
    (with_(CORD, drainage={**DRAINAGE, "nu_drained": 0.4999}),
     "materials.cord.drainage.nu_drained = 0.4999: must be <= materials.cord.nu = 0.499"),
    (with_(CORD, damage=[0.5]), "materials.cord.damage = [0.5]: must be a mapping"),
])
def test_variant_specs_are_validated_with_key_value_and_range(spec, message):
    with pytest.raises(ValueError) as err:
        build(spec, "materials.cord")
    assert message in str(err.value)
