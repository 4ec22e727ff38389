"""Material fits replacing LS-OPT / Excel: Ogden + QLV cord, one-term Ogden pia.

The paper fits the cord to unconfined compression at 0.32, 2.83, 25.44 and 77.22 /s (the lowest
rate treated as quasi-static for the hyperelastic part first, then all parameters together, each
rate weighted equally, sum G_i < 1, G_i <= 1, initial G_i = 0.25, initial beta_i from the rates)
and the pia to one 0.05 /s tension curve. Here both are ``scipy.optimize.least_squares`` (trust
region reflective, box bounds) on a uniaxial single-element response:

* ``sum G_i < 1`` and ``0 < G_i < 1`` by reparametrisation, not a penalty:
  ``G_i = exp(z_i) / (1 + sum_j exp(z_j))`` (a softmax with the long-term share ``1 - sum G``);
  ``z_i = 0`` is the paper's initial ``G_i = 0.25``.
* the Prony terms are ordered, ``beta_1 < beta_2 < beta_3``, by fitting ``ln beta_1`` and the
  non-negative log ratios ``ln(beta_{i+1}/beta_i)`` (removes the permutation symmetry).
* ``mu``, ``alpha`` and ``beta_1`` are fitted in log space (positive, scale-free steps).
* each curve's residuals are divided by ``peak|stress| * sqrt(n_points)``: every rate weighs the
  same whatever its stress level or number of points (the paper's equal weighting).

Fit quality is the paper's Eq. 6 ``R^2 = 1 - RSS/TSS`` and the RMSE per curve. The forward model is
pluggable: ``single_element`` (``cordsim.materials.uniaxial.uniaxial_response``, the model the FE
solver runs) or ``incompressible`` (closed-form incompressible Ogden with the QLV hereditary
integral integrated exactly for a constant-rate ramp; fast, and an independent check).

Identifiability (virtual curves from Table 1, 2% noise; ``tests/test_fitting.py``): mu and alpha
come back within a few percent (their log-correlation is reported); the three Prony pairs do not.
Prony sets far from Table 1 fit the noisy curves better than Table 1 itself and still predict the
response at unseen rates (1-300 /s) within 1%: constant-rate ramps determine the rate response,
not the individual G_i, beta_i. Noise-free, all eight come back within 0.5%. The two QLV readings
are exact reparametrisations of each other (:func:`convert_reading`), so a fit cannot choose one.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import least_squares
from scipy.signal import lfilter

from cordsim.units import to_si

#: (spec, strain_rate_per_s, final_strain, n_steps) -> Dataset with engineering_strain,
#: nominal_stress, true_stress over coordinate time (the uniaxial_response contract)
ResponseFn = Callable[[Mapping[str, Any], float, float, int], xr.Dataset]

READINGS = ("overstress", "normalized")


@dataclass(frozen=True)
class Curve:
    """One uniaxial curve: engineering strain and nominal stress in Pa, tension positive."""

    strain_rate: float
    strain: np.ndarray
    stress: np.ndarray
    source: str

    @classmethod
    def from_frame(cls, df: pd.DataFrame, name: str) -> "Curve":
        """From a frame of :func:`cordsim.data.experimental.read_curve`; ``source`` is
        ``virtual`` for generated curves, otherwise ``name`` (the file name)."""
        source = "virtual" if (df["source"] == "virtual").all() else name
        return cls(float(df["strain_rate"].iloc[0]), df["engineering_strain"].to_numpy(float),
                   df["nominal_stress"].to_numpy(float), source)


def incompressible_response(spec: Mapping[str, Any], strain_rate_per_s: float,
                            final_strain: float, n_steps: int) -> xr.Dataset:
    """Homogeneous uniaxial stress of an incompressible one-term Ogden (+ QLV) solid.

    Cauchy stress ``sigma_E = mu (l^alpha - l^(-alpha/2))``; for an incompressible solid in
    uniaxial stress, relaxing the deviatoric stress reduces exactly to the scalar hereditary
    integral on ``sigma_E``, integrated with the exact exponential recursion (exact for
    ``sigma_E`` linear within a step).
    """
    mu, alpha = to_si("mu_Pa", spec["mu_Pa"]), float(spec["alpha"])
    duration = abs(final_strain) / strain_rate_per_s
    time = np.linspace(0.0, duration, n_steps + 1)
    strain = np.sign(final_strain) * strain_rate_per_s * time
    stretch = 1.0 + strain
    sigma_e = mu * (stretch**alpha - stretch ** (-0.5 * alpha))
    sigma = sigma_e.copy()
    visco = spec.get("viscoelastic")
    if visco:
        dt = time[1] - time[0]
        d_sigma = np.diff(sigma_e, prepend=0.0)
        g_sum = sum(term["G"] for term in visco["prony"])
        sigma = sigma_e * (1.0 if visco["reading"] == "overstress" else 1.0 - g_sum)
        for term in visco["prony"]:
            decay = np.exp(-term["beta_per_s"] * dt)
            gain = (1.0 - decay) / (term["beta_per_s"] * dt)
            sigma = sigma + term["G"] * lfilter([gain], [1.0, -decay], d_sigma)
    return xr.Dataset(
        {"engineering_strain": ("time", strain), "nominal_stress": ("time", sigma / stretch),
         "true_stress": ("time", sigma)},
        coords={"time": time},
    )


def single_element_response(spec: Mapping[str, Any], strain_rate_per_s: float,
                            final_strain: float, n_steps: int) -> xr.Dataset:
    """The materials package's uniaxial single-element response (the FE solver's laws)."""
    from cordsim.materials import build
    from cordsim.materials.uniaxial import uniaxial_response

    return uniaxial_response(build(dict(spec)), strain_rate_per_s, final_strain, n_steps)


RESPONSES: dict[str, ResponseFn] = {
    "single_element": single_element_response,
    "incompressible": incompressible_response,
}


def get_response(name: str) -> ResponseFn:
    """Forward model by name (``single_element`` or ``incompressible``)."""
    if name not in RESPONSES:
        raise ValueError(f"fitting.forward_model {name!r} is unknown; allowed: {list(RESPONSES)}")
    return RESPONSES[name]


def model_stress(response: ResponseFn, spec: Mapping[str, Any], curve: Curve,
                 n_steps: int) -> np.ndarray:
    """Model nominal stress at the curve's strains (ramp to the curve's extreme strain)."""
    final = curve.strain[np.argmax(np.abs(curve.strain))]
    ds = response(spec, curve.strain_rate, float(final), n_steps)
    sign = np.sign(final)
    return np.interp(sign * curve.strain, sign * ds["engineering_strain"].values,
                     ds["nominal_stress"].values)


def r_squared(y_exp: np.ndarray, y_model: np.ndarray) -> float:
    """Coefficient of determination, paper Eq. 6: ``1 - RSS/TSS``."""
    rss = np.sum((y_exp - y_model) ** 2)
    tss = np.sum((y_exp - np.mean(y_exp)) ** 2)
    return float(1.0 - rss / tss)


def rmse(y_exp: np.ndarray, y_model: np.ndarray) -> float:
    """Root-mean-square error, in the unit of the data."""
    return float(np.sqrt(np.mean((y_exp - y_model) ** 2)))


def cord_spec(template: Mapping[str, Any], mu: float, alpha: float,
              g: Sequence[float], beta: Sequence[float]) -> dict[str, Any]:
    """A material spec from ``template`` (nu, density, bulk form, QLV reading kept) with new
    Ogden and Prony values (SI)."""
    spec = copy.deepcopy(dict(template))
    spec["mu_Pa"], spec["alpha"] = float(mu), float(alpha)
    spec["viscoelastic"]["prony"] = [
        {"G": float(gi), "beta_per_s": float(bi)} for gi, bi in zip(g, beta)
    ]
    return spec


def ogden_spec(template: Mapping[str, Any], mu: float, alpha: float) -> dict[str, Any]:
    """A purely hyperelastic spec from ``template`` (any ``viscoelastic`` part removed)."""
    spec = {k: v for k, v in copy.deepcopy(dict(template)).items() if k != "viscoelastic"}
    spec["mu_Pa"], spec["alpha"] = float(mu), float(alpha)
    return spec


def convert_reading(spec: Mapping[str, Any], reading: str) -> dict[str, Any]:
    """The same deviatoric response written in the other QLV reading.

    The deviatoric Ogden stress is linear in mu and the recursion linear in it, so
    ``overstress (mu, G_i)`` equals ``normalized (mu (1 + sum G), G_i / (1 + sum G))`` exactly;
    only the bulk modulus (from mu0 and nu) scales with mu. Curve fits therefore cannot tell the
    readings apart: the reading decides how Table 1's numbers are read, not how well they fit.
    """
    if reading not in READINGS:
        raise ValueError(f"reading {reading!r} is unknown; allowed: {list(READINGS)}")
    visco = spec["viscoelastic"]
    if visco["reading"] == reading:
        return copy.deepcopy(dict(spec))
    g = [term["G"] for term in visco["prony"]]
    factor = 1.0 + sum(g) if reading == "normalized" else 1.0 - sum(g)
    beta = [term["beta_per_s"] for term in visco["prony"]]
    out = cord_spec(spec, spec["mu_Pa"] * factor, spec["alpha"], [gi / factor for gi in g], beta)
    out["viscoelastic"]["reading"] = reading
    return out


class CordParameters:
    """Map between the optimiser vector and (mu, alpha, G_1..3, beta_1..3) in SI.

    ``theta = [ln mu, ln alpha, z_1, z_2, z_3, ln beta_1, ln(beta_2/beta_1), ln(beta_3/beta_2)]``.
    """

    names = ("mu", "alpha", "G1", "G2", "G3", "beta1", "beta2", "beta3")
    coordinates = ("ln_mu", "ln_alpha", "z1", "z2", "z3", "ln_beta1", "ln_beta2_over_beta1",
                   "ln_beta3_over_beta2")

    @staticmethod
    def decode(theta: np.ndarray) -> dict[str, float]:
        ez = np.exp(theta[2:5])
        g = ez / (1.0 + ez.sum())
        beta = np.exp(np.cumsum(theta[5:8]))
        values = [np.exp(theta[0]), np.exp(theta[1]), *g, *beta]
        return dict(zip(CordParameters.names, map(float, values)))

    @staticmethod
    def encode(mu: float, alpha: float, g: Sequence[float], beta: Sequence[float]) -> np.ndarray:
        g = np.asarray(g, float)
        beta = np.sort(np.asarray(beta, float))
        if np.any(g <= 0) or g.sum() >= 1:
            raise ValueError(f"G_i must be > 0 with sum < 1; got {g.tolist()}")
        z = np.log(g / (1.0 - g.sum()))
        lb = np.log(beta)
        return np.array([np.log(mu), np.log(alpha), *z, lb[0], *np.diff(lb)])

    @staticmethod
    def bounds(b: Mapping[str, Sequence[float]]) -> tuple[np.ndarray, np.ndarray]:
        """Box bounds from SI ``{mu: [lo, hi], alpha: [...], beta: [...], z: [...]}`` (the
        ``fitting.bounds`` config section through :func:`cordsim.units.si_mapping`)."""
        mu, al, be, z = (np.asarray(b[k], float) for k in ("mu", "alpha", "beta", "z"))
        span = np.log(be[1] / be[0])
        lo = np.array([np.log(mu[0]), np.log(al[0]), *[z[0]] * 3, np.log(be[0]), 0.0, 0.0])
        hi = np.array([np.log(mu[1]), np.log(al[1]), *[z[1]] * 3, np.log(be[1]), span, span])
        return lo, hi


@dataclass
class FitResult:
    """Fitted parameters (SI), the spec to run them, per-curve quality and identifiability:
    ``correlation`` and ``coordinate_std`` refer to the optimiser coordinates (for the log
    coordinates the standard error is a relative error of the parameter). For the cord also the
    quality of the template's own numbers (Table 1) in each reading and the fit rewritten in the
    other reading (the same curves)."""

    part: str
    params: dict[str, float]
    spec: dict[str, Any]
    curves: list[dict[str, Any]]
    success: bool
    message: str
    nfev: int
    stage1: dict[str, float] = field(default_factory=dict)
    correlation: list[list[float]] = field(default_factory=list)
    coordinate_std: dict[str, float] = field(default_factory=dict)
    table1_by_reading: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    equivalent_other_reading: dict[str, Any] = field(default_factory=dict)
    r2_overall: float | None = None  # cord: all rates together (pooled_r_squared)
    convergence_curve_change: float | None = None  # cord: see fit_cord

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the workflow's ``results/fits/<part>.json``)."""
        return dict(self.__dict__)


def curve_metrics(response: ResponseFn, spec: Mapping[str, Any], curves: Sequence[Curve],
                  n_steps: int) -> list[dict[str, Any]]:
    """R^2 (Eq. 6) and RMSE (Pa) of ``spec`` on each curve, with the curve's source."""
    out = []
    for c in curves:
        y = model_stress(response, spec, c, n_steps)
        out.append({"strain_rate_per_s": c.strain_rate, "r2": r_squared(c.stress, y),
                    "rmse_Pa": rmse(c.stress, y), "n_points": int(c.strain.size),
                    "source": c.source})
    return out


def pooled_r_squared(response: ResponseFn, spec: Mapping[str, Any], curves: Sequence[Curve],
                     n_steps: int) -> float:
    """R^2 (Eq. 6) of ``spec`` on all curves together: ``1 - RSS/TSS`` over every point, TSS
    about the mean of all points (the paper's overall R^2 = 0.98 beside its per-rate range)."""
    y = np.concatenate([c.stress for c in curves])
    model = np.concatenate([model_stress(response, spec, c, n_steps) for c in curves])
    return r_squared(y, model)


def curve_change(response: ResponseFn, spec_a: Mapping[str, Any], spec_b: Mapping[str, Any],
                 curves: Sequence[Curve], n_steps: int) -> float:
    """Largest difference between the model curves of two specs on ``curves``, as a fraction
    of each curve's peak |stress| (the paper's fit convergence measure, < 0.5%)."""
    return float(max(np.max(np.abs(model_stress(response, spec_a, c, n_steps)
                                   - model_stress(response, spec_b, c, n_steps)))
                     / np.max(np.abs(c.stress)) for c in curves))


def reading_metrics(response: ResponseFn, spec: Mapping[str, Any], curves: Sequence[Curve],
                    n_steps: int) -> dict[str, list[dict[str, Any]]]:
    """R^2 and RMSE on ``curves`` of ``spec``'s numbers (Table 1 as printed) read in each QLV
    reading: with measured curves, the reading that reproduces the paper's R^2 0.976-0.994 is
    evidence for the one the paper used (a fit cannot tell, see :func:`convert_reading`)."""
    visco = spec["viscoelastic"]
    return {reading: curve_metrics(response, {**spec, "viscoelastic": {**visco, "reading": reading}},
                                   curves, n_steps)
            for reading in READINGS}


#: least_squares tolerances of the convergence check (the fit itself uses SciPy's 1e-8)
TIGHT_TOLERANCE = 1e-12


def fit_cord(curves: Sequence[Curve], template: Mapping[str, Any], *,
             initial_g: Sequence[float], initial_beta_per_s: Sequence[float],
             initial_alpha: float, bounds: Mapping[str, Sequence[float]],
             response: ResponseFn, n_steps: int, max_nfev: int) -> FitResult:
    """Fit Ogden (mu, alpha) + three Prony terms to compression curves, the paper's way.

    Stage 1: the lowest-rate curve, purely hyperelastic (quasi-static), gives (mu, alpha) from
    ``initial_alpha`` and the small-strain modulus of that curve. Stage 2: all eight parameters on
    all curves with equal weight, from stage 1 and the paper's initial ``G_i``, ``beta_i``.
    ``template`` supplies nu, density, bulk form and the QLV reading (which must be one of
    :data:`READINGS`).
    """
    if len(curves) < 1:
        raise ValueError("fit_cord needs at least one compression curve")
    reading = template.get("viscoelastic", {}).get("reading")
    if reading not in READINGS:
        raise ValueError(f"viscoelastic.reading {reading!r} is unknown; allowed: {list(READINGS)}")
    lo, hi = CordParameters.bounds(bounds)
    slow = min(curves, key=lambda c: c.strain_rate)

    def hyper_residuals(t: np.ndarray) -> np.ndarray:
        spec = ogden_spec(template, np.exp(t[0]), np.exp(t[1]))
        return _weighted(model_stress(response, spec, slow, n_steps), slow)

    mu0 = _small_strain_modulus(slow) / (1.5 * initial_alpha)
    t0 = np.clip([np.log(mu0), np.log(initial_alpha)], lo[:2] + 1e-9, hi[:2] - 1e-9)
    s1 = least_squares(hyper_residuals, t0, bounds=(lo[:2], hi[:2]), max_nfev=max_nfev)
    stage1 = {"mu": float(np.exp(s1.x[0])), "alpha": float(np.exp(s1.x[1]))}

    def spec_of(theta: np.ndarray) -> dict[str, Any]:
        p = CordParameters.decode(theta)
        return cord_spec(template, p["mu"], p["alpha"], [p["G1"], p["G2"], p["G3"]],
                         [p["beta1"], p["beta2"], p["beta3"]])

    def residuals(theta: np.ndarray) -> np.ndarray:
        spec = spec_of(theta)
        return np.concatenate([_weighted(model_stress(response, spec, c, n_steps), c)
                               for c in curves])

    theta0 = CordParameters.encode(stage1["mu"], stage1["alpha"], initial_g, initial_beta_per_s)
    theta0 = np.clip(theta0, lo + 1e-9, hi - 1e-9)
    s2 = least_squares(residuals, theta0, bounds=(lo, hi), x_scale="jac", max_nfev=max_nfev)
    spec = spec_of(s2.x)
    # LS-OPT stopped when the curves changed by < 0.5%; our convergence in the same terms: how
    # far the curves move when the optimiser goes on from its answer with tolerances 10^4 tighter
    on = least_squares(residuals, s2.x, bounds=(lo, hi), x_scale="jac", max_nfev=max_nfev,
                       ftol=TIGHT_TOLERANCE, xtol=TIGHT_TOLERANCE, gtol=TIGHT_TOLERANCE)
    corr, rel = _identifiability(s2, CordParameters.coordinates)
    other = next(r for r in READINGS if r != reading)
    return FitResult("cord", CordParameters.decode(s2.x), spec,
                     curve_metrics(response, spec, curves, n_steps), bool(s2.success),
                     str(s2.message), int(s1.nfev + s2.nfev), stage1, corr, rel,
                     reading_metrics(response, template, curves, n_steps),
                     convert_reading(spec, other),
                     pooled_r_squared(response, spec, curves, n_steps),
                     curve_change(response, spec, spec_of(on.x), curves, n_steps))


def fit_pia(curves: Sequence[Curve], template: Mapping[str, Any], *, initial_alpha: float,
            bounds: Mapping[str, Sequence[float]], response: ResponseFn, n_steps: int,
            max_nfev: int) -> FitResult:
    """Fit a one-term Ogden to tension curves by least squares, curves weighted equally (for the
    paper's single average curve, minimising RSS is maximising its R^2, Excel's target)."""
    if len(curves) < 1:
        raise ValueError("fit_pia needs at least one tension curve")
    lo = np.log([bounds["mu"][0], bounds["alpha"][0]])
    hi = np.log([bounds["mu"][1], bounds["alpha"][1]])

    def residuals(t: np.ndarray) -> np.ndarray:
        spec = ogden_spec(template, *np.exp(t))
        return np.concatenate([_weighted(model_stress(response, spec, c, n_steps), c)
                               for c in curves])

    mu0 = np.mean([_small_strain_modulus(c) for c in curves]) / (1.5 * initial_alpha)
    t0 = np.clip(np.log([mu0, initial_alpha]), lo + 1e-9, hi - 1e-9)
    sol = least_squares(residuals, t0, bounds=(lo, hi), x_scale="jac", max_nfev=max_nfev)
    params = {"mu": float(np.exp(sol.x[0])), "alpha": float(np.exp(sol.x[1]))}
    spec = ogden_spec(template, params["mu"], params["alpha"])
    corr, rel = _identifiability(sol, ("ln_mu", "ln_alpha"))
    return FitResult("pia", params, spec, curve_metrics(response, spec, curves, n_steps),
                     bool(sol.success), str(sol.message), int(sol.nfev), {}, corr, rel)


def rate_sweep(response: ResponseFn, spec: Mapping[str, Any], rates_per_s: Sequence[float],
               final_strain: float, n_steps: int) -> xr.Dataset:
    """The response at several rates on one ``strain_rate`` dimension (``step`` along each
    ramp; ``time`` differs per rate and is a variable)."""
    parts = []
    for rate in rates_per_s:
        ds = response(spec, float(rate), final_strain, n_steps)
        parts.append(xr.Dataset({name: ("step", ds[name].values) for name in
                                 ("engineering_strain", "nominal_stress", "true_stress", "time")}))
    out = xr.concat(parts, dim="strain_rate").assign_coords(strain_rate=list(rates_per_s))
    meta = {"engineering_strain": ("1", "axial engineering strain (negative in compression)"),
            "nominal_stress": ("Pa", "axial nominal stress (force / undeformed area)"),
            "true_stress": ("Pa", "axial Cauchy stress"),
            "time": ("s", "time from the start of the ramp"),
            "strain_rate": ("1/s", "constant engineering strain rate of the ramp")}
    for name, (unit, long_name) in meta.items():
        out[name].attrs.update(units=unit, long_name=long_name)
    return out


def _weighted(model: np.ndarray, curve: Curve) -> np.ndarray:
    scale = np.max(np.abs(curve.stress)) * np.sqrt(curve.stress.size)
    return (model - curve.stress) / scale


def _small_strain_modulus(curve: Curve) -> float:
    """Secant modulus over the first quarter of the curve's strain (initial-guess only)."""
    reach = np.abs(curve.strain) <= 0.25 * np.max(np.abs(curve.strain))
    x, y = curve.strain[reach], curve.stress[reach]
    return float(max(np.sum(x * y) / np.sum(x * x), 1e-12))


def _identifiability(sol, names: Sequence[str]) -> tuple[list[list[float]], dict[str, float]]:
    """Correlation matrix and standard errors of the fitted (log/softmax) coordinates
    from the Gauss-Newton covariance ``s^2 (J^T J)^-1``; large |correlation| means traded-off."""
    jac = sol.jac
    dof = max(jac.shape[0] - jac.shape[1], 1)
    s2 = 2.0 * sol.cost / dof
    cov = s2 * np.linalg.pinv(jac.T @ jac)
    std = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(std, std)
    return (np.nan_to_num(corr).round(4).tolist(),
            {n: float(s) for n, s in zip(names, std)})


def spec_parameters(spec: Mapping[str, Any]) -> dict[str, float]:
    """Fitted-parameter names (SI) of a material spec: mu, alpha and G_i, beta_i if QLV."""
    out = {"mu": float(to_si("mu_Pa", spec["mu_Pa"])), "alpha": float(spec["alpha"])}
    for i, term in enumerate((spec.get("viscoelastic") or {}).get("prony", []), start=1):
        out[f"G{i}"], out[f"beta{i}"] = float(term["G"]), float(term["beta_per_s"])
    return out
