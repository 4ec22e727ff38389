"""Fitting a model (baseline, one effect, or two) to trials through the emulators.

A model's prediction for a case is its emulator's curve at the point (effect parameters +
simulated nuisances). Two effects at once are predicted by first-order superposition of their
changes from the baseline, y_a + y_b - y_0 (the library holds single effects only; the error of
that approximation is part of what the blind suite's combined cases measure). Where the library
has a discretisation mode for the case (``refined`` runs: the baseline on a finer mesh minus the
baseline), every model, the baseline included, adds ``a`` times it, ``a`` in ``amplitude``
(0: the library mesh; 1: the refinement mesh; beyond 1: towards the converged solution), fitted
on the calibration trials and carried to the held-out ones like an effect parameter: the data's
distance from the library mesh is one property of the model, not of a specimen, and without it
the library mesh's discretisation error is a gap that the most flexible candidate absorbs. Each
channel has its own ``a`` (:func:`discretisation_key`): impact and
indentation have their own meshes and refinement ratios, so the converged solution lies at a
different ``a`` in each (1 / (1 - r^-p) for ratio r and order p).

Each trial is its own specimen: its nuisances (:data:`cordsim.gap.space.NUISANCES`: impact
velocity, friction, cross-section scale, those its case's emulators vary) are its own
coordinates, while the effect parameters and discretisation amplitudes are shared by every
trial: a mechanism is a property of the tissue, a velocity or a cord's size of one specimen and
one shot, and one velocity for three specimens would leave their scatter as a gap that a
flexible candidate absorbs. Each impact trial also gets its own timing offset tau (the model
curve is read at t - tau): the experiments' zero-time is set by first contact, which a
4,500 Hz camera places only to within a sample or so.

Fit: bounded least squares (:func:`scipy.optimize.least_squares`, trf) in unit-cube
coordinates from several seeded starts, with residuals scaled per channel (two passes: first by
1% of the channel's peak, then by each channel's RMS misfit from the first pass, so a channel
with larger noise does not dominate). The fitted model is scored with the AR(1) likelihood and
BIC of :mod:`cordsim.gap.stats`, and its parameters' identifiability from the Fisher
information at the optimum.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import qmc

from cordsim.gap import stats
from cordsim.gap.emulator import Emulator
from cordsim.gap.library import Case
from cordsim.gap.space import BASELINE, DISCRETISATION, NUISANCES, REFINED, Dimension
from cordsim.gap.trials import Trial


def discretisation_key(channel: str) -> str:
    """The fit's key of a channel's discretisation-mode amplitude (``discretisation_impact``):
    each channel has its own library and refinement meshes, so its own refinement ratio and its
    own distance from the converged solution."""
    return f"{DISCRETISATION}_{channel}"


@dataclass(frozen=True)
class Model:
    """A model to fit: its name and the effects it adds to the baseline (none, one or two)."""

    name: str
    effects: tuple[str, ...]


def model_for(name: str) -> Model:
    """``none``, ``<effect>`` or ``<a>+<b>``."""
    return Model(name, () if name == BASELINE else tuple(name.split("+")))


def model_names(candidates: Sequence[str], pairs: bool) -> list[str]:
    """The models a diagnosis ranks: the baseline, each candidate, and with ``pairs`` each
    pair of candidates (``a+b``)."""
    names = [BASELINE, *candidates]
    if pairs:
        names += [f"{a}+{b}" for a, b in itertools.combinations(candidates, 2)]
    return names


@dataclass
class Predictor:
    """Curves of a model on each case's grid: emulators by (effect, case key); ``amplitude``:
    the bounds of the discretisation mode's amplitude; ``cases``: the case keys the model is
    fitted to (None: every case of the library). Its dimensions are those of these cases'
    emulators only, so a library that holds more (indentation runs next to impact-only data)
    adds no parameter the data cannot see: no impact velocity for indentation data, no
    indentation amplitude for impact data. A case outside ``cases`` whose channel has no fitted
    amplitude is predicted on the library mesh (a = 0)."""

    model: Model
    emulators: Mapping[tuple[str, str], Emulator]
    amplitude: tuple[float, float]
    cases: frozenset[str] | None = None
    dims: tuple[Dimension, ...] = field(init=False)

    def __post_init__(self) -> None:
        keys: dict[str, Dimension] = {}
        for (effect, case), em in sorted(self.emulators.items()):
            if self.cases is not None and case not in self.cases:
                continue
            if effect in (BASELINE, *self.model.effects):
                for d in em.dims:  # nuisances have the same bounds in every emulator
                    keys.setdefault(d.key, d)
            elif effect == REFINED:
                key = discretisation_key(Case.from_key(case).channel)
                keys[key] = Dimension(key, *map(float, self.amplitude), False)
        self.dims = tuple(sorted(keys.values(), key=lambda d: (_is_nuisance(d), d.key)))

    def specimen_keys(self, case: str) -> tuple[str, ...]:
        """The nuisances that ``case``'s curves depend on (its emulators' dimensions)."""
        return tuple(d.key for d in self.emulators[(BASELINE, case)].dims
                     if d.key in NUISANCES and d.key in {e.key for e in self.dims})

    def curve(self, case: str, values: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        base = self.emulators[(BASELINE, case)]
        if len(self.model.effects) == 1:
            y = self.emulators[(self.model.effects[0], case)].predict(values)
        else:
            y0 = base.predict(values)
            y = y0 + sum(self.emulators[(e, case)].predict(values) - y0
                         for e in self.model.effects)
        mode = self.emulators.get((REFINED, case))
        amplitude = discretisation_key(Case.from_key(case).channel)
        if mode is not None and any(d.key == amplitude for d in self.dims):
            y = y + values[amplitude] * mode.predict(values)
        return base.x, y


def _is_nuisance(d: Dimension) -> bool:
    return "." not in d.key


@dataclass(frozen=True)
class Sensitivity:
    """The residuals' derivatives at a fit's optimum in the fit's coordinates (the unit cube for
    parameters and nuisances, tau / tau_max in [-1, 1] for timing offsets): what the Fisher
    information and the Laplace evidence (:mod:`cordsim.gap.evidence`) are computed from."""

    names: tuple[str, ...]
    #: per trial: d (data - model) / d coordinate, (samples, coordinates)
    jacobian: dict[str, np.ndarray]
    #: each coordinate's allowed width (1 in the unit cube, 2 for an offset)
    widths: np.ndarray
    #: whether the optimum lies on the coordinate's bound
    at_bound: np.ndarray


@dataclass
class FitResult:
    """A fitted model: its shared values (effect parameters, discretisation amplitudes and the
    values held fixed), every trial's values (the shared ones and its specimen's nuisances),
    timing offsets, residuals and scores."""

    model: str
    values: dict[str, float]
    unit: dict[str, float]
    trial_values: dict[str, dict[str, float]]
    taus: dict[str, float]
    residuals: dict[str, np.ndarray]
    loglik: float
    k: int
    n_eff: float
    bic: float
    sigma: dict[str, float]
    identifiability: stats.Identifiability | None = None
    sensitivity: Sensitivity | None = None
    cost: float = np.nan

    def values_for(self, trial: str) -> dict[str, float]:
        """The values a trial (by name) is predicted with."""
        return self.trial_values[trial]

    def specimens(self) -> dict[str, dict[str, float]]:
        """Per trial, its fitted specimen nuisances."""
        return {t: {k: v for k, v in vals.items() if k in NUISANCES and k not in self.values}
                for t, vals in self.trial_values.items()}


def shift_curve(trial: Trial, x: np.ndarray, y: np.ndarray, tau: float) -> np.ndarray:
    """A model trajectory (``y`` on ``x``) at the trial's times with its offset ``tau``: zero
    before contact."""
    return np.interp(trial.x - tau, x, y, left=0.0)


def _mask(trial: Trial, x_grid: np.ndarray) -> np.ndarray:
    return trial.x <= x_grid[-1]


def residuals(pred: Predictor, trials: Sequence[Trial],
              values: Mapping[str, Mapping[str, float]], taus: Mapping[str, float]
              ) -> dict[str, np.ndarray]:
    """Data minus model per trial (samples inside the model's grid); ``values`` by trial name."""
    out, cache = {}, {}
    for tr in trials:
        vals = values[tr.name]
        key = (tr.case.key, tuple(sorted(vals.items())))
        if key not in cache:
            cache[key] = pred.curve(tr.case.key, vals)
        x, y = cache[key]
        m = _mask(tr, x)
        if tr.case.channel == "impact":
            model = shift_curve(tr, x, y, taus.get(tr.name, 0.0))
        else:
            model = np.interp(tr.x, x, y)
        out[tr.name] = (tr.y - model)[m]
    return out


def score(res: Mapping[str, np.ndarray], trials: Sequence[Trial], k: int
          ) -> tuple[float, float, float, dict[str, float]]:
    """(log-likelihood, n_eff, BIC, sigma per channel): AR(1) per trial, one sd per channel."""
    ll, n_eff, sigma = 0.0, 0.0, {}
    for channel in sorted({t.case.channel for t in trials}):
        series = [res[t.name] for t in trials if t.case.channel == channel]
        fit = stats.profile_loglik(series)
        ll += fit.loglik
        n_eff += fit.n_eff
        sigma[channel] = fit.sigma
    # a few strongly correlated samples can hold fewer than 2 independent ones (a short smoke
    # trial: 20 samples, phi ~ 0.9): the penalty then uses 2, the reported n_eff stays the estimate
    return ll, n_eff, stats.bic(ll, k, max(n_eff, 2.0)), sigma


def fit_model(pred: Predictor, trials: Sequence[Trial], tau_max: float, n_starts: int = 4,
              seed: int = 0, fix: Mapping[str, float] | None = None,
              max_rel_se: float = 0.25, identify: bool = True, specimen_margin: float = 0.0,
              velocity_sd: float = 0.05) -> FitResult:
    """Fit ``pred``'s parameters (all of its dimensions, less those in ``fix``, which are held at
    the given values): the shared ones, each trial's specimen nuisances and each impact trial's
    timing offset (module docstring), to ``trials``; with ``identify``, also their
    identifiability (Fisher information at the optimum). A specimen's nuisances may lie
    ``specimen_margin`` of their library range beyond it on either side (the emulators' linear
    tail carries the curves there): specimens vary beyond any library's bounds. An impact trial
    with a measured velocity holds its specimen's velocity within 2 ``velocity_sd`` of it (and
    starts there)."""
    fix = dict(fix or {})
    free = [d for d in pred.dims if d.key not in fix]
    shared = [d for d in free if d.key not in NUISANCES]
    by_key = {d.key: d for d in free}
    own = [(t, by_key[k]) for t in trials for k in pred.specimen_keys(t.case.key)
           if k in by_key]
    impact = [t for t in trials if t.case.channel == "impact"]
    n_shared, n_unit = len(shared), len(shared) + len(own)
    peak = {c: max(float(np.max(np.abs(t.y))) for t in trials if t.case.channel == c)
            for c in {t.case.channel for t in trials}}

    def unpack(z):
        common = dict(fix)
        common.update({d.key: d.from_unit(float(u)) for d, u in zip(shared, z[:n_shared])})
        values = {t.name: dict(common) for t in trials}
        for (t, d), u in zip(own, z[n_shared:n_unit]):
            values[t.name][d.key] = d.from_unit(float(u))
        taus = {t.name: float(tau_max * s) for t, s in zip(impact, z[n_unit:])}
        return common, values, taus

    def fun(z, scale):
        _, values, taus = unpack(z)
        res = residuals(pred, trials, values, taus)
        return np.concatenate([res[t.name] / scale[t.case.channel] for t in trials])

    own_lo, own_hi, own_start = _specimen_bounds(own, specimen_margin, velocity_sd)
    lo = np.concatenate([np.zeros(n_shared), own_lo, -np.ones(len(impact))])
    hi = np.concatenate([np.ones(n_shared), own_hi, np.ones(len(impact))])
    starts = [np.full(n_shared, 0.5)]
    if n_shared and n_starts > 1:
        starts += list(qmc.LatinHypercube(d=n_shared, seed=seed).random(n_starts - 1))
    scale = {c: 0.01 * p for c, p in peak.items()}
    best = None
    for s0 in starts:  # specimens start at their nominal centre, offsets at zero
        z0 = np.concatenate([s0, own_start, np.zeros(len(impact))])
        sol = least_squares(fun, z0, bounds=(lo, hi), args=(scale,), method="trf",
                            x_scale=1.0, diff_step=1e-4, max_nfev=200)
        if best is None or sol.cost < best.cost:
            best = sol
    # second pass: each channel weighted by its own misfit
    _, values, taus = unpack(best.x)
    res = residuals(pred, trials, values, taus)
    scale = {c: max(float(np.sqrt(np.mean(np.concatenate(
        [res[t.name] for t in trials if t.case.channel == c]) ** 2))), 1e-6 * peak[c])
        for c in peak}
    best = least_squares(fun, best.x, bounds=(lo, hi), args=(scale,), method="trf",
                         diff_step=1e-4, max_nfev=200)
    common, values, taus = unpack(best.x)
    res = residuals(pred, trials, values, taus)
    k = best.x.size
    ll, n_eff, bic, sigma = score(res, trials, k)
    names = ([d.key for d in shared] + [f"{d.key}[{t.name}]" for t, d in own]
             + [f"tau[{t.name}]" for t in impact])
    ident = sens = None
    if k and identify:
        sens = _sensitivity(lambda z: residuals(pred, trials, *unpack(z)[1:]), best.x, lo, hi,
                            names, trials)
        whitened = np.vstack([stats.whiten(sens.jacobian[t.name],
                                           stats.ar1_coefficient(res[t.name]))
                              / sigma[t.case.channel] for t in trials])
        ident = stats.identifiability_of(whitened, names, sens.widths, max_rel_se)
    return FitResult(pred.model.name, common, {d.key: float(u) for d, u in
                                               zip(shared, best.x[:n_shared])}, values, taus,
                     res, ll, k, n_eff, bic, sigma, ident, sens, float(best.cost))


def _specimen_bounds(own: Sequence[tuple[Trial, Dimension]], margin: float, velocity_sd: float
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit-cube bounds and start of each specimen coordinate: the library range widened by
    ``margin`` each side (start at its centre), or for a measured velocity its +- 2
    ``velocity_sd`` interval within that (start at the measurement; a measurement beyond the
    widened range keeps a sliver at its nearest end)."""
    lo, hi, start = [], [], []
    for t, d in own:
        a, b, c = -margin, 1.0 + margin, 0.5
        if d.key == "velocity_m_s" and t.velocity is not None:
            a0, b0 = a, b
            a = min(max(d.to_unit(t.velocity - 2.0 * velocity_sd), a0), b0 - 1e-6)
            b = max(min(d.to_unit(t.velocity + 2.0 * velocity_sd), b0), a0 + 1e-6)
            a, b = min(a, b - 1e-6), max(b, a + 1e-6)
            c = min(max(d.to_unit(t.velocity), a), b)
        lo.append(a)
        hi.append(b)
        start.append(c)
    return np.array(lo), np.array(hi), np.array(start)


def _sensitivity(residual_fn, z: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                 names: Sequence[str], trials: Sequence[Trial], step: float = 1e-3
                 ) -> Sensitivity:
    """The per-trial Jacobian of ``residual_fn`` (coordinates -> residuals per trial) at ``z``
    by central differences of ``step`` x each coordinate's width."""
    widths = hi - lo
    sizes = [residual_fn(z)[t.name].size for t in trials]
    jac = stats.jacobian(lambda c: np.concatenate([residual_fn(c)[t.name] for t in trials]), z,
                         step * widths)
    rows = np.split(jac, np.cumsum(sizes)[:-1])
    edge = 1e-6 * widths
    return Sensitivity(tuple(names), {t.name: r for t, r in zip(trials, rows)}, widths,
                       (z <= lo + edge) | (z >= hi - edge))


def refit_specimens(pred: Predictor, trials: Sequence[Trial], values: Mapping[str, float],
                    tau_max: float, n_starts: int = 4, seed: int = 0,
                    specimen_margin: float = 0.0, velocity_sd: float = 0.05
                    ) -> tuple[dict[str, dict[str, float]], dict[str, float],
                               dict[str, np.ndarray]]:
    """Held-out trials at the calibration fit's effect parameters and discretisation-mode
    amplitude: each trial's specimen nuisances (impact velocity, friction, cross-section scale:
    properties of the specimens and the rig, not of the mechanism, and different in every
    experiment) and each impact trial's timing offset are fitted again, case by case. Returns
    (values per trial, offsets, residuals)."""
    fix = {k: v for k, v in values.items()  # effect parameters and the discretisation modes:
           if "." in k or k.startswith(DISCRETISATION)}  # transferred
    per_trial, taus, res = {}, {}, {}
    for case in sorted({t.case.key for t in trials}):
        f = fit_model(pred, [t for t in trials if t.case.key == case], tau_max, n_starts, seed,
                      fix=fix, identify=False,  # the report's identifiability is calibration's
                      specimen_margin=specimen_margin, velocity_sd=velocity_sd)
        per_trial.update(f.trial_values)
        taus.update(f.taus)
        res.update(f.residuals)
    return per_trial, taus, res
