"""The diagnosis: where the gap lies, which candidate explains it, and how far it shrinks.

:func:`diagnose` takes trials (:mod:`cordsim.gap.trials`), the emulators of the library
(:func:`emulators_from_library`) and the settings (``gap.diagnosis``) and returns the report:

* ``where``: the fitted baseline's misfit split by channel and phase (:mod:`cordsim.gap.where`)
  over all trials, with ratings, durations and peaks per case;
* ``ranking``: the baseline, every candidate (and, with ``pairs``, every pair of candidates)
  fitted on the calibration trials only: fitted values, BIC with AR(1) residuals and effective
  sample size, the difference to the baseline and each parameter's identifiability;
* ``cause``: ``none`` when the baseline's calibration misfit is within the threshold: the larger
  of ``gap_threshold`` (relative RMS; the resolution set by noise, discretisation and emulator
  error) and ``noise_multiple`` times the data's own noise floor (:func:`~cordsim.gap.decision.noise_floor`: a model
  cannot fit below the noise, so digitised curves noisier than the virtual ones are not read
  as a gap by their noise alone); otherwise the best candidate by BIC among those that
  *resolve* the gap -- remove more of it than ``emulator_margin`` times their emulator's
  leave-one-out error, weighted over the calibration cases as the gap is (:func:`~cordsim.gap.decision.model_error`;
  a fit through an emulator that is 3% wrong can "explain" any 2% gap; a pair must also beat
  its best resolved member by ``pair_margin``, else the member is the candidate) -- when it
  beats the baseline by ``bic_margin``, leaves at most ``residual_fraction`` of the calibration
  gap (or less than the threshold) and shrinks the held-out gap; else ``unexplained`` (the
  best candidate is still reported, as partial). With ``gap_decision: per_channel`` each
  channel's gap is held against its own threshold and all of this is read on the channels
  above it only (:func:`~cordsim.gap.decision.judge`; every subset's inputs are in the report's ``scopes``), so
  that a channel without a gap (an indentation curve that an impact effect does not move)
  does not dilute the other's;
* ``answer``: the probability rule (:mod:`cordsim.gap.answer`): every model's Laplace evidence
  with the emulators' errors in the likelihood (:mod:`cordsim.gap.evidence`), the posterior
  ``model_probabilities`` (:mod:`cordsim.gap.decision`), each mechanism's presence probability
  (``mechanism_probabilities``), and the cause, pair or smallest set of candidates (``a|b``)
  whose probability exceeds ``name_probability``; ``none`` as the point decision's, and
  ``unexplained`` when no set is probable or its most probable model fails the point
  decision's resolution, residual and held-out tests. ``cause`` stays the point decision;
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
from cordsim.gap.answer import decide_answer, mechanism_probabilities
from cordsim.gap.decision import (alternatives, applied_threshold, case_weights, judge, model_error,
                                  model_probabilities, noise_floor, noise_level, parsimonious)
from cordsim.gap.fit import (FitResult, Predictor, fit_model, model_for, model_names,
                             refit_specimens)
from cordsim.gap.library import Case, load_runs
from cordsim.gap.trials import Trial
from cordsim.gap.where import case_metrics, gap_split, model_at

log = logging.getLogger(__name__)


def _check(key: str, value: Any, ok: bool, allowed: str) -> None:
    if not ok:
        raise ValueError(f"gap.diagnosis.{key} = {value!r} is out of range; allowed: {allowed}")


GAP_DECISIONS = ("pooled", "per_channel")


@dataclass(frozen=True)
class DiagnosisSettings:
    """``gap.diagnosis`` in SI: calibration case keys, candidates, thresholds, fit controls."""

    calibration: tuple[str, ...]
    candidates: tuple[str, ...]
    pairs: bool = True
    tau_max: float = 0.5e-3
    split_compression: float = 0.6
    gap_threshold: float = 0.03
    noise_multiple: float = 0.0
    bic_margin: float = 10.0
    residual_fraction: float = 0.35
    emulator_margin: float = 1.0
    pair_margin: float = 0.0
    gap_decision: str = "pooled"
    name_probability: float = 0.9
    max_rel_se: float = 0.25
    n_starts: int = 4
    seed: int = 0
    discretisation_amplitude: tuple[float, float] = (0.0, 3.0)
    specimen_extrapolation: float = 0.25
    velocity_sd: float = 0.05

    def __post_init__(self) -> None:
        _check("calibration", self.calibration, len(self.calibration) > 0, "at least one case")
        for c in self.calibration:
            Case.from_key(c)
        for c in self.candidates:
            space.effect_by_name(c)
        _check("timing_offset_max_ms", self.tau_max * 1e3, 0 <= self.tau_max <= 5e-3, "[0, 5]")
        _check("split_compression", self.split_compression, 0 < self.split_compression < 1,
               "(0, 1)")
        _check("gap_threshold", self.gap_threshold, 0 < self.gap_threshold < 1, "(0, 1)")
        _check("noise_multiple", self.noise_multiple, 0 <= self.noise_multiple <= 10, "[0, 10]")
        _check("bic_margin", self.bic_margin, self.bic_margin >= 0, ">= 0")
        _check("residual_fraction", self.residual_fraction, 0 < self.residual_fraction <= 1,
               "(0, 1]")
        _check("max_rel_se", self.max_rel_se, 0 < self.max_rel_se <= 1, "(0, 1]")
        _check("emulator_margin", self.emulator_margin, 0 <= self.emulator_margin <= 10,
               "[0, 10]")
        _check("pair_margin", self.pair_margin, self.pair_margin >= 0, ">= 0")
        _check("gap_decision", self.gap_decision, self.gap_decision in GAP_DECISIONS,
               f"{list(GAP_DECISIONS)}")
        _check("name_probability", self.name_probability,
               isinstance(self.name_probability, (int, float))
               and 0.5 < self.name_probability < 1, "(0.5, 1)")
        _check("n_starts", self.n_starts, self.n_starts >= 1, ">= 1")
        _check("specimen_extrapolation", self.specimen_extrapolation,
               0.0 <= self.specimen_extrapolation <= 1.0, "[0, 1]")
        _check("velocity_sd_m_s", self.velocity_sd, 0.0 < self.velocity_sd <= 1.0, "(0, 1]")
        amp = self.discretisation_amplitude
        _check("discretisation_amplitude", list(amp),
               len(amp) == 2 and 0.0 <= amp[0] < amp[1] <= 10.0,
               "[low, high] with 0 <= low < high <= 10")

    @classmethod
    def from_config(cls, section: Mapping[str, Any], candidates: Sequence[str]
                    ) -> DiagnosisSettings:
        allowed = {"calibration", "pairs", "timing_offset_max_ms", "split_compression",
                   "gap_threshold", "bic_margin", "residual_fraction", "max_rel_se", "n_starts",
                   "seed", "discretisation_amplitude", "emulator_margin", "pair_margin",
                   "noise_multiple", "gap_decision", "name_probability",
                   "specimen_extrapolation", "velocity_sd_m_s"}
        unknown = sorted(set(section) - allowed)
        _check("keys", unknown, not unknown, f"{sorted(allowed)}")
        kw = {k: tuple(v) if k == "discretisation_amplitude" else v
              for k, v in section.items()
              if k not in ("timing_offset_max_ms", "calibration", "velocity_sd_m_s")}
        return cls(calibration=tuple(section["calibration"]), candidates=tuple(candidates),
                   tau_max=1e-3 * section.get("timing_offset_max_ms", 0.5),
                   velocity_sd=section.get("velocity_sd_m_s", 0.05), **kw)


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
            groups[(effect, case, design)] = _mode(g, groups.get((space.BASELINE, case, design)),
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


def _ident(fit: FitResult) -> dict[str, Any]:
    if fit.identifiability is None:
        return {}
    i = fit.identifiability
    return {n: {"rel_std_error": se if math.isfinite(se) else None, "identifiable": ok}
            for n, se, ok in zip(i.names, i.rel_std_error, i.identifiable)
            if not n.startswith("tau[")}


def diagnose(trials: Sequence[Trial], emulators: Mapping[tuple[str, str], emulator.Emulator],
             settings: DiagnosisSettings,
             emulator_errors: Mapping[str, Mapping[str, Any]] | None = None) -> dict[str, Any]:
    """The report (a JSON-ready mapping) of one data set; see the module docstring.
    ``emulator_errors``: the emulators' checks (:func:`emulators_from_library`), for the
    resolution test; without them every candidate counts as resolved."""
    cal = [t for t in trials if t.case.key in settings.calibration]
    held = [t for t in trials if t.case.key not in settings.calibration]
    _check("calibration", list(settings.calibration), bool(cal),
           f"cases present in the data: {sorted({t.case.key for t in trials})}")
    missing = sorted({t.case.key for t in trials} - {c for _, c in emulators})
    if missing:
        raise ValueError(f"the library has no runs for case(s) {missing} of the data; "
                         f"library cases: {sorted({c for _, c in emulators})}")
    fits: dict[str, FitResult] = {}
    preds: dict[str, Predictor] = {}
    for name in model_names(settings.candidates, settings.pairs):
        pred = Predictor(model_for(name), emulators, settings.discretisation_amplitude,
                         frozenset(t.case.key for t in cal))
        preds[name] = pred
        fits[name] = fit_model(pred, cal, settings.tau_max, settings.n_starts, settings.seed,
                               max_rel_se=settings.max_rel_se,
                               specimen_margin=settings.specimen_extrapolation,
                               velocity_sd=settings.velocity_sd)
        log.info("%s: BIC %.1f (k = %d, n_eff = %.0f)", name, fits[name].bic, fits[name].k,
                 fits[name].n_eff)

    def evaluate(name: str) -> dict[str, Any]:
        out = {"calibration": gap_split(cal, fits[name].residuals, settings.split_compression)}
        if held:
            values, taus, res = refit_specimens(preds[name], held, fits[name].values,
                                                settings.tau_max, settings.n_starts,
                                                settings.seed, settings.specimen_extrapolation,
                                                settings.velocity_sd)
            out["held_out"] = gap_split(held, res, settings.split_compression)
            out["_held"] = (values, taus, res)
        return out

    sc = settings.split_compression
    evaluated = {space.BASELINE: evaluate(space.BASELINE)}

    def evaluated_for(name: str) -> dict[str, Any]:
        if name not in evaluated:
            evaluated[name] = evaluate(name)
        return evaluated[name]

    def scope_verdict(scope: tuple[str, ...]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        """The decision's inputs with the gap read on the calibration (and held-out) trials
        of the channels ``scope`` only -- the best resolved candidate, the held-out gaps before
        and after the chosen model -- and the ranking rows (every model's misfit and emulator
        error there)."""
        cal_s = [t for t in cal if t.case.channel in scope]
        gap = gap_split(cal_s, fits[space.BASELINE].residuals, sc)["total_rel_rms"]
        weights = case_weights(cal_s, fits[space.BASELINE].residuals)
        probs, log_z = model_probabilities(fits, cal_s, emulator_errors or {})
        rows = []
        for name, f in sorted(fits.items(), key=lambda kv: kv[1].bic):
            cal_rms = gap_split(cal_s, f.residuals, sc)["total_rel_rms"]
            em_err = model_error(name, weights, emulator_errors or {})
            rows.append({
                "model": name, "k": f.k, "loglik": f.loglik, "n_eff": f.n_eff, "bic": f.bic,
                "delta_bic": f.bic - fits[space.BASELINE].bic,
                "parameters": {k: v for k, v in f.values.items() if "." in k},
                "discretisation": {k: v for k, v in f.values.items()
                                   if k.startswith(space.DISCRETISATION)},
                "specimens": f.specimens(),
                "identifiability": _ident(f), "calibration_rel_rms": cal_rms,
                "emulator_error": em_err, "log_evidence": log_z[name],
                "probability": probs[name],
                "resolved": gap - cal_rms > settings.emulator_margin * em_err})
        candidates = [r for r in rows if r["model"] != space.BASELINE]
        best = parsimonious(next((r for r in candidates if r["resolved"]), None), candidates,
                            settings.pair_margin)
        chosen = (best or (candidates[0] if candidates else {"model": space.BASELINE}))["model"]
        return {"channels": list(scope), "gap": gap, "noise_floor": noise_floor(trials, cal_s),
                "best": None if best is None else
                {k: best[k] for k in ("model", "delta_bic", "calibration_rel_rms")},
                "chosen": chosen, "held": held_gaps(scope, chosen),
                "model_probabilities": probs}, rows

    def held_gaps(scope: tuple[str, ...], model: str) -> tuple[float, float] | None:
        """The held-out gaps of the channels ``scope`` (all held-out trials where none is of
        them): the baseline's and ``model``'s; None without held-out cases."""
        if not held:
            return None
        held_s = [t for t in held if t.case.channel in scope] or held
        return tuple(gap_split(held_s, evaluated_for(m)["_held"][2], sc)["total_rel_rms"]
                     for m in (space.BASELINE, model))

    base = evaluated[space.BASELINE]
    channels = sorted({t.case.channel for t in cal})
    scopes = ([tuple(channels)] if settings.gap_decision == "pooled" else
              [s for k in range(1, len(channels) + 1) for s in itertools.combinations(channels, k)])
    verdicts, rankings = {}, {}
    for s in scopes:
        verdicts["+".join(s)], rankings["+".join(s)] = scope_verdict(s)
    per_channel = {c: {"gap": base["calibration"]["channels"][c]["rel_rms"],
                       "noise_floor": noise_floor(trials, [t for t in cal if t.case.channel == c])}
                   for c in channels}
    cause, reason, scope = judge(verdicts, per_channel, settings.gap_threshold, asdict(settings))
    key = "+".join(scope or channels)
    verdict, ranking, chosen = verdicts[key], rankings[key], verdicts[key]["chosen"]
    probs = verdict["model_probabilities"]
    answer = decide_answer(cause, reason, verdict["gap"], applied_threshold(
        settings.gap_threshold, settings.noise_multiple, verdict["noise_floor"]), probs,
        {r["model"]: r for r in ranking}, lambda m: held_gaps(scope or tuple(channels), m),
        settings.name_probability, settings.residual_fraction)
    after = evaluated_for(chosen)
    shrink = {"model": chosen, "before": {k: v for k, v in base.items() if not k.startswith("_")},
              "after": {k: v for k, v in after.items() if not k.startswith("_")}}
    base_fit = _with_held(fits[space.BASELINE], base)
    chosen_fit = _with_held(fits[chosen], after)
    label = "virtual" if any(t.source == "virtual" for t in trials) else "digitised"
    return {
        "data_source": label,
        "calibration_cases": sorted({t.case.key for t in cal}),
        "held_out_cases": sorted({t.case.key for t in held}),
        "n_trials": len(trials),
        "where": {**gap_split(trials, base_fit.residuals, settings.split_compression),
                  "cases": case_metrics(preds[space.BASELINE], base_fit, trials),
                  "noise_rel": noise_level(trials)},
        "ranking": ranking,
        "answer": answer.label, "answer_kind": answer.kind, "answer_reason": answer.reason,
        "answer_model": answer.model, "probability": answer.probability,
        "mechanism_probabilities": mechanism_probabilities(probs),
        "model_probabilities": probs,
        "cause": cause, "cause_reason": reason, "best_candidate": chosen,
        "threshold": {"gap_threshold": settings.gap_threshold,
                      "noise_floor": verdict["noise_floor"],
                      "noise_multiple": settings.noise_multiple,
                      "applied": applied_threshold(settings.gap_threshold,
                                                   settings.noise_multiple, verdict["noise_floor"]),
                      "channels": {c: {**v, "applied": applied_threshold(
                          settings.gap_threshold, settings.noise_multiple, v["noise_floor"])}
                          for c, v in per_channel.items()}},
        "decision_channels": list(scope), "scopes": verdicts,
        "alternatives": alternatives(chosen, ranking, settings.bic_margin),
        "shrinkage": shrink,
        "after": {"cases": case_metrics(preds[chosen], chosen_fit, trials)},
        # per trial, the values each of the two models was fitted (or refitted) to there, and
        # the trials' timing offsets: what cordsim.gap.confirm simulates
        "fitted": {m: {"values": {t.name: f.values_for(t.name) for t in trials},
                       "taus": f.taus} for m, f in ((space.BASELINE, base_fit),
                                                    (chosen, chosen_fit))},
        "settings": {**asdict(settings), "tau_max_s": settings.tau_max},
        "_curves": _curves(trials, {space.BASELINE: (preds[space.BASELINE], base_fit),
                                    chosen: (preds[chosen], chosen_fit)}),
    }


def _with_held(fit: FitResult, ev: Mapping[str, Any]) -> FitResult:
    """The fit with the held-out cases' refitted values, offsets and residuals added (for
    metrics, figures)."""
    if "_held" not in ev:
        return fit
    values, taus, res = ev["_held"]
    return dataclasses.replace(fit, taus={**fit.taus, **taus}, residuals={**fit.residuals, **res},
                               trial_values={**fit.trial_values, **values})


def _curves(trials: Sequence[Trial], models: Mapping[str, tuple[Predictor, FitResult]]
            ) -> dict[str, Any]:
    """Per trial: data and each model at the trial's abscissae (for the figures)."""
    return {t.name: {"case": t.case.key, "x": t.x, "y": t.y,
                     **{m: model_at(p, f, t) for m, (p, f) in models.items()}} for t in trials}


__all__ = ["GAP_DECISIONS", "DiagnosisSettings", "diagnose", "emulators_from_library"]
