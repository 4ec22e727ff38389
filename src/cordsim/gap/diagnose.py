"""The diagnosis: where the gap lies, which candidate explains it, and how far it shrinks.

:func:`diagnose` takes trials (:mod:`cordsim.gap.trials`), the emulators of the library
(:func:`emulators_from_library`) and the settings (``gap.diagnosis``,
:class:`~cordsim.gap.diagnosis.DiagnosisSettings`) and returns the report
(:class:`~cordsim.gap.diagnosis.Diagnosis`):

* ``where``: the fitted baseline's misfit split by channel and phase (:mod:`cordsim.gap.where`)
  over all trials, with ratings, durations and peaks per case;
* ``ranking``: the baseline, every candidate (and, with ``pairs``, every pair of candidates)
  fitted on the calibration trials only: fitted values, BIC with AR(1) residuals and effective
  sample size, the difference to the baseline and each parameter's identifiability;
* ``cause``: ``none`` when the baseline's calibration misfit is within the threshold: the larger
  of ``gap_threshold`` (relative RMS; the resolution set by noise, discretisation and emulator
  error) and ``noise_multiple`` times the data's own noise floor
  (:func:`~cordsim.gap.decision.noise_floor`: a model cannot fit below the noise, so digitised
  curves noisier than the virtual ones are not read as a gap by their noise alone); otherwise
  the best candidate by BIC among those that *resolve* the gap -- remove more of it than
  ``emulator_margin`` times their emulator's leave-one-out error, weighted over the
  calibration cases as the gap is (:func:`~cordsim.gap.decision.model_error`; a fit through an
  emulator that is 3% wrong can "explain" any 2% gap; a pair must also beat
  its best resolved member by ``pair_margin``, else the member is the candidate) -- when it
  beats the baseline by ``bic_margin``, leaves at most ``residual_fraction`` of the calibration
  gap (or less than the threshold) and shrinks the held-out gap; else ``unexplained`` (the
  best candidate is still reported, as partial). With ``gap_decision: per_channel`` each
  channel's gap is held against its own threshold and all of this is read on the channels
  above it only (:func:`~cordsim.gap.decision.judge`; every subset's inputs are in the report's
  ``scopes``), so that a channel without a gap (an indentation curve that an impact effect does
  not move) does not dilute the other's;
* ``answer``: the probability rule (:mod:`cordsim.gap.answer`): every model's Laplace evidence
  with the emulators' errors in the likelihood (:mod:`cordsim.gap.evidence`), the posterior
  ``model_probabilities`` (:mod:`cordsim.gap.decision`), each mechanism's presence probability
  (``mechanism_probabilities``), and the cause, pair or smallest set of candidates (``a|b``)
  whose probability exceeds ``name_probability``, a single cause widened to a set by the
  single candidates within ``bic_margin`` of it in BIC (its rivals); ``none`` as the point
  decision's, and ``unexplained`` when no set is probable or every model within it fails the
  resolution, residual and held-out gates, which allow for its emulator's error on the
  calibration and the held-out cases. ``cause`` stays the point decision;
* ``alternatives``: the other single candidates whose calibration BIC is within ``bic_margin``
  of the best candidate's (or below it), resolved or not: mechanisms these trials do not tell
  apart from the one named (reported, not decided on; pia tearing near its onset and cord
  damage are such a pair on an impact trajectory, docs/gap.md);
* ``shrinkage``: the gap before (baseline) and after (best candidate), overall and per phase,
  on the calibration and the held-out trials (other cases, never used in fitting the effect:
  the effect parameters are the calibration fit's; each held-out case's nuisances -- impact
  velocity, friction, cross-section, properties of its specimens -- and timing offsets are
  refitted, for the baseline and the candidate alike);
* ``fitted``: per case, the baseline's and the best candidate's values there and the trials'
  timing offsets: what :mod:`cordsim.gap.confirm` simulates to check the shrinkage.

Every model carries the library's discretisation mode where the library has one
(:mod:`cordsim.gap.fit`), so the library mesh's own error is not read as a gap.

The steps, in the order the trials pass through them: :func:`split_trials` (calibration and
held-out trials), :func:`fit_models` (every model on the calibration trials; the held-out refits
as a decision asks for them), :func:`read_scopes` (the ranking and the decision's inputs on each
set of channels a decision may read), :func:`decide_cause` (the point decision),
:func:`answer_of` (the probability rule) and :func:`assemble` (the report).

The truth of a virtual experiment is never an input: only the trial files are.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import xarray as xr

from cordsim.analysis import until_return
from cordsim.gap import emulator, space
from cordsim.gap.answer import Answer, Gates, decide_answer, mechanism_probabilities
from cordsim.gap.decision import (alternatives, applied_threshold, case_weights, judge, model_error,
                                  model_probabilities, noise_floor, noise_level, parsimonious)
from cordsim.gap.diagnosis import (BestCandidate, ChannelThreshold, Diagnosis, DiagnosisSettings,
                                   Evaluation, FittedValues, ModelCases, ParameterIdentifiability,
                                   RankingRow, ScopeVerdict, Shrinkage, Threshold, TrialCurves,
                                   Where, check_setting)
from cordsim.gap.fit import (FitResult, Predictor, fit_model, model_for, model_names,
                             refit_specimens)
from cordsim.gap.library import Case, load_runs
from cordsim.gap.space import BASELINE
from cordsim.gap.trials import Trial
from cordsim.gap.where import case_metrics, gap_split, model_at

log = logging.getLogger(__name__)

#: the emulators' checks by ``<effect>/<case>`` (:func:`emulators_from_library`)
Checks = Mapping[str, Mapping[str, Any]]


def emulators_from_library(datasets: Mapping[str, xr.Dataset],
                           nuisance: Mapping[str, tuple[float, float]], smoothing: float = 0.0,
                           anisotropic: bool = False, training: tuple[str, ...] = ("d",)
                           ) -> tuple[dict[tuple[str, str], emulator.Emulator],
                                      dict[str, dict[str, Any]]]:
    """Emulators by (effect, case) from the library's training runs, and their validation on
    the library's validation runs (``<effect>/<case>`` -> RMS and max error, share of peak) with
    the training runs' leave-one-out errors (``loo_rms_rel``, ``loo_max_rel``), impact runs over
    their contact (up to the return: the trials' window). Where the library has ``refined``
    runs, ``("refined", case)`` emulates the discretisation mode: refined minus baseline at the
    baseline's own points (its errors are shares of the mode's peak). ``training``: the designs
    the emulators are fitted on (``("d", "v")``: the validation runs too, which are then not
    checked)."""
    groups = _merged(load_runs(datasets), training)
    for (effect, case, design), g in groups.items():
        g["windows"] = ([until_return(g["x"], y)[0].size for y in g["Y"]]
                        if Case.from_key(case).channel == "impact" else None)
    for (effect, case, design), g in list(groups.items()):
        if effect == space.REFINED:
            groups[(effect, case, design)] = _mode(g, groups.get((BASELINE, case, design)),
                                                   case, design)
    ems, checks = {}, {}
    for (effect, case, design), g in sorted(groups.items()):
        if design != training[0]:
            continue
        dims = space.dimensions(effect, nuisance, Case.from_key(case).channel)
        ems[(effect, case)] = emulator.fit(dims, g["x"], g["points"], g["Y"], smoothing,
                                           g["windows"], anisotropic)
        val = groups.get((effect, case, "v"))
        if val is not None:
            v = emulator.validate(ems[(effect, case)], val["points"], val["Y"], val["windows"])
            loo = (emulator.cross_validate(dims, g["x"], g["points"], g["Y"], smoothing,
                                           g["windows"], anisotropic)
                   if len(g["points"]) >= 2 else None)
            checks[f"{effect}/{case}"] = {
                **asdict(v), "n_train": len(g["points"]), "kind": ems[(effect, case)].kind,
                "scales": ems[(effect, case)].scales.tolist(),
                "loo_rms_rel": loo.rms_rel if loo else None,
                "loo_max_rel": loo.max_rel if loo else None}
    return ems, checks


def _merged(groups: Mapping[tuple[str, str, str], dict[str, Any]], training: tuple[str, ...]
            ) -> dict[tuple[str, str, str], dict[str, Any]]:
    """The groups with the ``training`` designs' runs pooled under the first of them."""
    if len(training) == 1:
        return dict(groups)
    out: dict[tuple[str, str, str], dict[str, Any]] = {}
    for (effect, case, design), g in sorted(groups.items()):
        key = (effect, case, training[0] if design in training else design)
        if key in out:
            out[key] = {**out[key], "Y": np.vstack([out[key]["Y"], g["Y"]]),
                        "points": out[key]["points"] + g["points"]}
        else:
            out[key] = dict(g)
    return out


def _mode(refined: Mapping[str, Any], base: Mapping[str, Any] | None, case: str, design: str
          ) -> dict[str, Any]:
    """The discretisation mode's runs: refined minus baseline curves at the same points."""
    if (base is None or refined["points"] != base["points"]
            or not np.array_equal(refined["x"], base["x"])):
        raise ValueError(f"library: the refined runs of {case} ({design}) are not the baseline's "
                         "points on the same grid; rebuild them with the library's plan")
    return {**refined, "Y": refined["Y"] - base["Y"]}


def diagnose(trials: Sequence[Trial], emulators: Mapping[tuple[str, str], emulator.Emulator],
             settings: DiagnosisSettings, emulator_errors: Checks | None = None) -> Diagnosis:
    """The report of one data set; see the module docstring. ``emulator_errors``: the
    emulators' checks (:func:`emulators_from_library`), for the resolution test; without them
    every candidate counts as resolved."""
    checks = emulator_errors or {}
    fitted = fit_models(split_trials(trials, emulators, settings), emulators, settings)
    readings = read_scopes(fitted, checks)
    decision = decide_cause(fitted, readings)
    return assemble(fitted, readings, decision, answer_of(fitted, decision, checks), checks)


@dataclass(frozen=True)
class TrialSets:
    """A data set's trials: all of them, those of the calibration cases (what every model is
    fitted to) and the others (held out: only their specimens and offsets are refitted)."""

    all: tuple[Trial, ...]
    calibration: tuple[Trial, ...]
    held_out: tuple[Trial, ...]

    @property
    def channels(self) -> tuple[str, ...]:
        """The calibration trials' channels, sorted."""
        return tuple(sorted({t.case.channel for t in self.calibration}))

    def calibration_of(self, channels: Sequence[str]) -> list[Trial]:
        return [t for t in self.calibration if t.case.channel in channels]

    def held_out_of(self, channels: Sequence[str]) -> list[Trial]:
        """The held-out trials of ``channels``; all of them where none is of these."""
        return [t for t in self.held_out if t.case.channel in channels] or list(self.held_out)


def split_trials(trials: Sequence[Trial], emulators: Mapping[tuple[str, str], emulator.Emulator],
                 settings: DiagnosisSettings) -> TrialSets:
    """The trials by role, once the data are checked to hold a calibration case and the library
    to hold every case of the data."""
    cal = tuple(t for t in trials if t.case.key in settings.calibration)
    held = tuple(t for t in trials if t.case.key not in settings.calibration)
    check_setting("calibration", list(settings.calibration), bool(cal),
                  f"cases present in the data: {sorted({t.case.key for t in trials})}")
    missing = sorted({t.case.key for t in trials} - {c for _, c in emulators})
    if missing:
        raise ValueError(f"the library has no runs for case(s) {missing} of the data; "
                         f"library cases: {sorted({c for _, c in emulators})}")
    return TrialSets(tuple(trials), cal, held)


@dataclass(frozen=True)
class HeldOutRefit:
    """A model's held-out trials refitted at its calibration fit's effect parameters and
    discretisation amplitudes (:func:`~cordsim.gap.fit.refit_specimens`)."""

    values: dict[str, dict[str, float]]
    taus: dict[str, float]
    residuals: dict[str, np.ndarray]


class FittedModels:
    """Every model of a diagnosis fitted to the calibration trials, with its predictor, and its
    gaps on the calibration and the held-out trials. A model's held-out trials are refitted
    when a step first asks for them (each refit is a fit per held-out case, and only the
    baseline and the models a decision reads need one)."""

    def __init__(self, trials: TrialSets, predictors: Mapping[str, Predictor],
                 fits: Mapping[str, FitResult], settings: DiagnosisSettings) -> None:
        self.trials, self.settings = trials, settings
        self.predictors, self.fits = dict(predictors), dict(fits)
        self._refits: dict[str, HeldOutRefit] = {}

    def refit(self, name: str) -> HeldOutRefit:
        """The model's held-out trials refitted (none without held-out cases)."""
        if name not in self._refits:
            s = self.settings
            self._refits[name] = HeldOutRefit(*refit_specimens(
                self.predictors[name], self.trials.held_out, self.fits[name].values, s.tau_max,
                s.n_starts, s.seed, s.specimen_extrapolation, s.velocity_sd))
        return self._refits[name]

    def evaluation(self, name: str) -> Evaluation:
        """The model's gap on the calibration trials and on the held-out ones."""
        sc, trials = self.settings.split_compression, self.trials
        return Evaluation(gap_split(trials.calibration, self.fits[name].residuals, sc),
                          gap_split(trials.held_out, self.refit(name).residuals, sc)
                          if trials.held_out else None)

    def held_out_gaps(self, channels: Sequence[str], name: str) -> tuple[float, float] | None:
        """The held-out gaps of ``channels`` (:meth:`TrialSets.held_out_of`): the baseline's and
        the model's; None without held-out cases."""
        if not self.trials.held_out:
            return None
        held = self.trials.held_out_of(channels)
        before, after = (gap_split(held, self.refit(m).residuals,
                                   self.settings.split_compression).total_rel_rms
                         for m in (BASELINE, name))
        return before, after

    def with_held_out(self, name: str) -> FitResult:
        """The model's fit with the held-out trials' refitted values, offsets and residuals
        added (for metrics, figures)."""
        fit = self.fits[name]
        if not self.trials.held_out:
            return fit
        held = self.refit(name)
        return dataclasses.replace(fit, taus={**fit.taus, **held.taus},
                                   residuals={**fit.residuals, **held.residuals},
                                   trial_values={**fit.trial_values, **held.values})


def fit_models(trials: TrialSets, emulators: Mapping[tuple[str, str], emulator.Emulator],
               settings: DiagnosisSettings) -> FittedModels:
    """The baseline, every candidate and (with ``pairs``) every pair fitted to the calibration
    trials."""
    cases = frozenset(t.case.key for t in trials.calibration)
    predictors, fits = {}, {}
    for name in model_names(settings.candidates, settings.pairs):
        predictors[name] = Predictor(model_for(name), emulators,
                                     settings.discretisation_amplitude, cases)
        fit = fit_model(predictors[name], trials.calibration, settings.tau_max,
                        settings.n_starts, settings.seed, max_rel_se=settings.max_rel_se,
                        specimen_margin=settings.specimen_extrapolation,
                        velocity_sd=settings.velocity_sd)
        log.info("%s: BIC %.1f (k = %d, n_eff = %.0f)", name, fit.bic, fit.k, fit.n_eff)
        fits[name] = fit
    return FittedModels(trials, predictors, fits, settings)


@dataclass(frozen=True)
class ScopeReading:
    """The decision's inputs on one set of channels and the ranking read there."""

    verdict: ScopeVerdict
    ranking: tuple[RankingRow, ...]


def read_scopes(fitted: FittedModels, checks: Checks) -> dict[str, ScopeReading]:
    """Each set of channels a decision may read (``a+b`` by name): all calibration channels
    together (``pooled``) or every subset of them (``per_channel``)."""
    channels = fitted.trials.channels
    scopes = ([channels] if fitted.settings.gap_decision == "pooled" else
              [s for k in range(1, len(channels) + 1) for s in itertools.combinations(channels, k)])
    return {"+".join(s): read_scope(fitted, s, checks) for s in scopes}


def read_scope(fitted: FittedModels, channels: tuple[str, ...], checks: Checks
               ) -> ScopeReading:
    """The gap read on the calibration (and held-out) trials of ``channels`` only: every
    model's ranking row there (best BIC first), the best resolved candidate, the model chosen
    and the held-out gaps before and after it."""
    settings, base = fitted.settings, fitted.fits[BASELINE]
    cal = fitted.trials.calibration_of(channels)
    gap = gap_split(cal, base.residuals, settings.split_compression).total_rel_rms
    weights = case_weights(cal, base.residuals)
    probs, log_z = model_probabilities(fitted.fits, cal, checks,
                                       settings.evidence_temperature)
    ranking = []
    for name, f in sorted(fitted.fits.items(), key=lambda kv: kv[1].bic):
        cal_rms = gap_split(cal, f.residuals, settings.split_compression).total_rel_rms
        em_err = model_error(name, weights, checks)
        ranking.append(RankingRow(
            model=name, k=f.k, loglik=f.loglik, n_eff=f.n_eff, bic=f.bic,
            delta_bic=f.bic - base.bic,
            parameters={k: v for k, v in f.values.items() if "." in k},
            discretisation={k: v for k, v in f.values.items()
                            if k.startswith(space.DISCRETISATION)},
            specimens=f.specimens(), identifiability=_identifiability(f),
            calibration_rel_rms=cal_rms, emulator_error=em_err, log_evidence=log_z[name],
            probability=probs[name],
            resolved=gap - cal_rms > settings.emulator_margin * em_err))
    candidates = [r for r in ranking if r.model != BASELINE]
    best = parsimonious(next((r for r in candidates if r.resolved), None), candidates,
                        settings.pair_margin)
    chosen = (best.model if best is not None else
              candidates[0].model if candidates else BASELINE)
    verdict = ScopeVerdict(
        channels=channels, gap=gap, noise_floor=noise_floor(fitted.trials.all, cal),
        best=None if best is None else BestCandidate(best.model, best.delta_bic,
                                                     best.calibration_rel_rms),
        chosen=chosen, held=fitted.held_out_gaps(channels, chosen), model_probabilities=probs)
    return ScopeReading(verdict, tuple(ranking))


def _identifiability(fit: FitResult) -> dict[str, ParameterIdentifiability]:
    if fit.identifiability is None:
        return {}
    i = fit.identifiability
    return {n: ParameterIdentifiability(se if math.isfinite(se) else None, ok)
            for n, se, ok in zip(i.names, i.rel_std_error, i.identifiable)
            if not n.startswith("tau[")}


@dataclass(frozen=True)
class PointDecision:
    """The point decision: cause, reason, the channels decided on (none where no channel's gap
    is above its threshold), the channels its reading is of (those, or all calibration
    channels), that reading, and each calibration channel's own gap and threshold."""

    cause: str
    reason: str
    channels: tuple[str, ...]
    scope: tuple[str, ...]
    reading: ScopeReading
    thresholds: dict[str, ChannelThreshold]


def decide_cause(fitted: FittedModels, readings: Mapping[str, ScopeReading]) -> PointDecision:
    """The point decision (:func:`~cordsim.gap.decision.judge`) from the scopes' verdicts and
    each calibration channel's gap and noise floor."""
    settings, trials = fitted.settings, fitted.trials
    base = fitted.evaluation(BASELINE).calibration
    thresholds = {}
    for c in trials.channels:
        floor = noise_floor(trials.all, trials.calibration_of((c,)))
        thresholds[c] = ChannelThreshold(base.channels[c].rel_rms, floor, applied_threshold(
            settings.gap_threshold, settings.noise_multiple, floor))
    cause, reason, channels = judge({k: r.verdict for k, r in readings.items()}, thresholds,
                                    settings.gap_threshold, settings)
    scope = channels or trials.channels
    return PointDecision(cause, reason, channels, scope, readings["+".join(scope)], thresholds)


def answer_of(fitted: FittedModels, decision: PointDecision, checks: Checks) -> Answer:
    """The probability rule's answer (:func:`~cordsim.gap.answer.decide_answer`) on the point
    decision's reading; ``checks`` give each model's emulator error on the held-out cases."""
    settings, verdict = fitted.settings, decision.reading.verdict
    ranking = decision.reading.ranking
    gates = Gates(verdict.gap, applied_threshold(settings.gap_threshold, settings.noise_multiple,
                                                 verdict.noise_floor),
                  settings.residual_fraction, settings.emulator_margin)
    held = fitted.trials.held_out_of(decision.scope)

    def held_error(model: str) -> float:
        return (model_error(model, case_weights(held, fitted.refit(BASELINE).residuals), checks)
                if held else 0.0)

    def rivals(cause: str) -> tuple[str, ...]:
        return tuple(sorted(a.model for a in alternatives(cause, ranking, settings.bic_margin)))

    return decide_answer(
        decision.cause, decision.reason, gates, verdict.model_probabilities,
        {r.model: r for r in ranking}, lambda m: fitted.held_out_gaps(decision.scope, m),
        held_error, rivals, settings.name_probability)


def assemble(fitted: FittedModels, readings: Mapping[str, ScopeReading],
             decision: PointDecision, answer: Answer, checks: Checks) -> Diagnosis:
    """The report: the decisions with their inputs, and the baseline and the chosen model over
    all trials (held-out ones refitted): where the gap lies, the shrinkage, the metrics, the
    fitted values and the curves."""
    trials, settings, verdict = fitted.trials, fitted.settings, decision.reading.verdict
    chosen = verdict.chosen
    models = {m: (fitted.predictors[m], fitted.with_held_out(m)) for m in (BASELINE, chosen)}
    base_pred, base_fit = models[BASELINE]
    split = gap_split(trials.all, base_fit.residuals, settings.split_compression)
    return Diagnosis(
        data_source="virtual" if any(t.source == "virtual" for t in trials.all) else "digitised",
        calibration_cases=tuple(sorted({t.case.key for t in trials.calibration})),
        held_out_cases=tuple(sorted({t.case.key for t in trials.held_out})),
        n_trials=len(trials.all),
        where=Where(split.total_rel_rms, split.channels,
                    cases=case_metrics(base_pred, base_fit, trials.all),
                    noise_rel=noise_level(trials.all)),
        ranking=decision.reading.ranking, answer=answer,
        mechanism_probabilities=mechanism_probabilities(verdict.model_probabilities),
        model_probabilities=verdict.model_probabilities,
        cause=decision.cause, cause_reason=decision.reason, best_candidate=chosen,
        threshold=Threshold(settings.gap_threshold, verdict.noise_floor, settings.noise_multiple,
                            applied_threshold(settings.gap_threshold, settings.noise_multiple,
                                              verdict.noise_floor), decision.thresholds),
        decision_channels=decision.channels,
        scopes={k: r.verdict for k, r in readings.items()},
        alternatives=alternatives(chosen, decision.reading.ranking, settings.bic_margin),
        shrinkage=Shrinkage(chosen, fitted.evaluation(BASELINE), fitted.evaluation(chosen)),
        after=ModelCases(case_metrics(*models[chosen], trials.all)),
        fitted={m: FittedValues({t.name: f.values_for(t.name) for t in trials.all}, f.taus)
                for m, (_, f) in models.items()},
        settings=settings, emulator_validation=checks,
        curves={t.name: TrialCurves(t.case.key, t.x, t.y,
                                    {m: model_at(p, f, t) for m, (p, f) in models.items()})
                for t in trials.all})


__all__ = ["FittedModels", "PointDecision", "ScopeReading", "TrialSets", "answer_of", "assemble",
           "decide_cause", "diagnose", "emulators_from_library", "fit_models", "read_scope",
           "read_scopes", "split_trials"]
