"""What a diagnosis is given and what it gives: its settings (``gap.diagnosis``,
:class:`DiagnosisSettings`) and its result (:class:`Diagnosis`), typed, with their JSON form.

:func:`cordsim.gap.diagnose.diagnose` computes a :class:`Diagnosis`; :mod:`cordsim.gap.report`
writes it (``gap_report.json`` is :meth:`Diagnosis.to_dict`) and reads it back
(:meth:`Diagnosis.from_dict`), and the scoring (:mod:`cordsim.gap.blind`,
:mod:`cordsim.gap.benchmark`) and the finite-element check (:mod:`cordsim.gap.confirm`) read its
attributes. Each part's JSON form is its fields by name, nested parts, mappings and sequences
in theirs, except where a part says otherwise (the case metrics, the answer, the settings); the
meaning of every entry is in :mod:`cordsim.gap.diagnose`'s docstring.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any, Self

import numpy as np

from cordsim.gap import space
from cordsim.gap.answer import Answer, members_of
from cordsim.gap.library import Case


def check_setting(key: str, value: Any, ok: bool, allowed: str) -> None:
    """Refuse a ``gap.diagnosis`` value out of its range, naming the key and what is allowed."""
    if not ok:
        raise ValueError(f"gap.diagnosis.{key} = {value!r} is out of range; allowed: {allowed}")


class _Record:
    """A part of the report whose JSON form is its fields by name."""

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (a JSON-ready mapping)."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Self:
        """The part from its JSON form."""
        return cls(**_typed_fields(cls, data))


def _plain(value: Any) -> Any:
    """``value`` in its JSON form: parts by theirs, mappings and sequences element by element."""
    if isinstance(value, _Record):
        return value.to_dict()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    return value


def _typed_fields(cls: type, data: Mapping[str, Any], skip: Sequence[str] = ()) -> dict[str, Any]:
    """The fields of dataclass ``cls`` (less ``skip``) from their JSON form in ``data``."""
    hints = typing.get_type_hints(cls)
    return {f.name: _typed(hints[f.name], data[f.name]) for f in fields(cls)
            if f.name not in skip}


def _typed(hint: Any, value: Any) -> Any:
    """A JSON value as the type ``hint`` says: parts, mappings and tuples of them; numbers,
    strings and booleans as JSON gives them."""
    if value is None:
        return None
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return _typed(next(a for a in args if a is not type(None)), value)
    if isinstance(hint, type) and issubclass(hint, _Record):
        return hint.from_dict(value)
    if origin is Mapping:
        return {k: _typed(args[1], v) for k, v in value.items()}
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_typed(args[0], v) for v in value)
        return tuple(_typed(a, v) for a, v in zip(args, value, strict=True))
    return value


GAP_DECISIONS = ("pooled", "per_channel")


@dataclass(frozen=True)
class DiagnosisSettings(_Record):
    """``gap.diagnosis`` in SI: calibration case keys, candidates, thresholds, fit controls.
    Its JSON form (the report's ``settings``) adds ``tau_max_s``, the same as ``tau_max``."""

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
    evidence_temperature: float = 1.0
    max_rel_se: float = 0.25
    n_starts: int = 4
    seed: int = 0
    discretisation_amplitude: tuple[float, float] = (0.0, 3.0)
    specimen_extrapolation: float = 0.25
    velocity_sd: float = 0.05

    def __post_init__(self) -> None:
        check_setting("calibration", self.calibration, len(self.calibration) > 0,
                      "at least one case")
        for c in self.calibration:
            Case.from_key(c)
        for c in self.candidates:
            space.effect_by_name(c)
        check_setting("timing_offset_max_ms", self.tau_max * 1e3, 0 <= self.tau_max <= 5e-3,
                      "[0, 5]")
        check_setting("split_compression", self.split_compression,
                      0 < self.split_compression < 1, "(0, 1)")
        check_setting("gap_threshold", self.gap_threshold, 0 < self.gap_threshold < 1, "(0, 1)")
        check_setting("noise_multiple", self.noise_multiple, 0 <= self.noise_multiple <= 10,
                      "[0, 10]")
        check_setting("bic_margin", self.bic_margin, self.bic_margin >= 0, ">= 0")
        check_setting("residual_fraction", self.residual_fraction,
                      0 < self.residual_fraction <= 1, "(0, 1]")
        check_setting("max_rel_se", self.max_rel_se, 0 < self.max_rel_se <= 1, "(0, 1]")
        check_setting("emulator_margin", self.emulator_margin, 0 <= self.emulator_margin <= 10,
                      "[0, 10]")
        check_setting("pair_margin", self.pair_margin, self.pair_margin >= 0, ">= 0")
        check_setting("gap_decision", self.gap_decision, self.gap_decision in GAP_DECISIONS,
                      f"{list(GAP_DECISIONS)}")
        check_setting("name_probability", self.name_probability,
                      isinstance(self.name_probability, (int, float))
                      and 0.5 < self.name_probability < 1, "(0.5, 1)")
        check_setting("evidence_temperature", self.evidence_temperature,
                      isinstance(self.evidence_temperature, (int, float))
                      and 1 <= self.evidence_temperature <= 100, "[1, 100]")
        check_setting("n_starts", self.n_starts, self.n_starts >= 1, ">= 1")
        check_setting("specimen_extrapolation", self.specimen_extrapolation,
                      0.0 <= self.specimen_extrapolation <= 1.0, "[0, 1]")
        check_setting("velocity_sd_m_s", self.velocity_sd, 0.0 < self.velocity_sd <= 1.0,
                      "(0, 1]")
        amp = self.discretisation_amplitude
        check_setting("discretisation_amplitude", list(amp),
                      len(amp) == 2 and 0.0 <= amp[0] < amp[1] <= 10.0,
                      "[low, high] with 0 <= low < high <= 10")

    @classmethod
    def from_config(cls, section: Mapping[str, Any], candidates: Sequence[str]
                    ) -> DiagnosisSettings:
        allowed = {"calibration", "pairs", "timing_offset_max_ms", "split_compression",
                   "gap_threshold", "bic_margin", "residual_fraction", "max_rel_se", "n_starts",
                   "seed", "discretisation_amplitude", "emulator_margin", "pair_margin",
                   "noise_multiple", "gap_decision", "name_probability", "evidence_temperature",
                   "specimen_extrapolation", "velocity_sd_m_s"}
        unknown = sorted(set(section) - allowed)
        check_setting("keys", unknown, not unknown, f"{sorted(allowed)}")
        kw = {k: tuple(v) if k == "discretisation_amplitude" else v
              for k, v in section.items()
              if k not in ("timing_offset_max_ms", "calibration", "velocity_sd_m_s")}
        return cls(calibration=tuple(section["calibration"]), candidates=tuple(candidates),
                   tau_max=1e-3 * section.get("timing_offset_max_ms", 0.5),
                   velocity_sd=section.get("velocity_sd_m_s", 0.05), **kw)

    def to_dict(self) -> dict[str, Any]:
        return {**super().to_dict(), "tau_max_s": self.tau_max}


@dataclass(frozen=True)
class PhaseGap(_Record):
    """One phase of one channel: its share of the total misfit and its relative RMS."""

    share: float
    rel_rms: float


@dataclass(frozen=True)
class ChannelGap(_Record):
    """One channel: its share of the total misfit, its relative RMS and its phases'."""

    share: float
    rel_rms: float
    phases: Mapping[str, PhaseGap]


@dataclass(frozen=True)
class GapSplit(_Record):
    """A model's misfit on some trials (:func:`cordsim.gap.where.gap_split`): the relative RMS
    over everything and the split by channel and phase."""

    total_rel_rms: float
    channels: Mapping[str, ChannelGap]


#: the impact phases whose durations a case's metrics give
DURATION_PHASES = ("loading", "rebound", "unloading")


@dataclass(frozen=True)
class PhaseDurations(_Record):
    """The impact phases' durations (s) of experiment and model; JSON form:
    ``<phase>_duration_<experiment|model>_s``."""

    loading_experiment_s: float | None
    loading_model_s: float | None
    rebound_experiment_s: float | None
    rebound_model_s: float | None
    unloading_experiment_s: float | None
    unloading_model_s: float | None

    def to_dict(self) -> dict[str, Any]:
        return {f"{phase}_duration_{who}_s": getattr(self, f"{phase}_{who}_s")
                for phase in DURATION_PHASES for who in ("experiment", "model")}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> PhaseDurations:
        return cls(**{f"{phase}_{who}_s": data[f"{phase}_duration_{who}_s"]
                      for phase in DURATION_PHASES for who in ("experiment", "model")})


@dataclass(frozen=True)
class CaseMeasures(_Record):
    """A case's ratings (CORA, ISO/TS 18571), peaks and (impact cases) phase durations over its
    trials: each the mean, or the half-width of the mean's 95% interval (None where there is
    none). JSON form: the fields with the durations' entries beside them."""

    cora: float | None
    iso18571: float | None
    peak_experiment: float | None
    peak_model: float | None
    durations: PhaseDurations | None

    def to_dict(self) -> dict[str, Any]:
        out = {"cora": self.cora, "iso18571": self.iso18571,
               "peak_experiment": self.peak_experiment, "peak_model": self.peak_model}
        return out if self.durations is None else {**out, **self.durations.to_dict()}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> CaseMeasures:
        impact = f"{DURATION_PHASES[0]}_duration_experiment_s" in data
        return cls(data["cora"], data["iso18571"], data["peak_experiment"], data["peak_model"],
                   PhaseDurations.from_dict(data) if impact else None)


@dataclass(frozen=True)
class CaseMetrics(_Record):
    """A case's measures over its trials (:func:`cordsim.gap.where.case_metrics`): their means,
    the half-widths of their 95% intervals and the number of trials. JSON form: the means'
    entries, ``n_trials`` and ``ci95``."""

    mean: CaseMeasures
    ci95: CaseMeasures
    n_trials: int

    def to_dict(self) -> dict[str, Any]:
        return {**self.mean.to_dict(), "n_trials": self.n_trials, "ci95": self.ci95.to_dict()}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> CaseMetrics:
        return cls(CaseMeasures.from_dict(data), CaseMeasures.from_dict(data["ci95"]),
                   data["n_trials"])


@dataclass(frozen=True)
class Where(GapSplit):
    """Where the gap lies: the fitted baseline's misfit on all trials, its metrics per case and
    each channel's noise sd estimated from the data (share of the peak)."""

    cases: Mapping[str, CaseMetrics]
    noise_rel: Mapping[str, float]


@dataclass(frozen=True)
class ParameterIdentifiability(_Record):
    """A fitted parameter's standard error relative to its range (None: not finite) and whether
    the data pin it."""

    rel_std_error: float | None
    identifiable: bool


@dataclass(frozen=True)
class RankingRow(_Record):
    """A model fitted on the calibration trials: its size, likelihood, effective sample size and
    BIC (and the difference to the baseline's), fitted values (effect parameters,
    discretisation amplitudes, each trial's specimen nuisances) and their identifiability,
    misfit, emulator error, evidence, posterior probability and whether it resolves the gap."""

    model: str
    k: int
    loglik: float
    n_eff: float
    bic: float
    delta_bic: float
    parameters: Mapping[str, float]
    discretisation: Mapping[str, float]
    specimens: Mapping[str, Mapping[str, float]]
    identifiability: Mapping[str, ParameterIdentifiability]
    calibration_rel_rms: float
    emulator_error: float
    log_evidence: float
    probability: float
    resolved: bool


@dataclass(frozen=True)
class BestCandidate(_Record):
    """The best resolved candidate of a scope: what the point decision reads of its row."""

    model: str
    delta_bic: float
    calibration_rel_rms: float


@dataclass(frozen=True)
class ScopeVerdict(_Record):
    """The point decision's inputs with the gap read on the calibration (and held-out) trials of
    ``channels`` only: the baseline's gap and noise floor there, the best resolved candidate
    (None: none), the model chosen (that one, else the best candidate, else the baseline), the
    held-out gaps (baseline, chosen model; None without held-out cases) and every model's
    posterior probability."""

    channels: tuple[str, ...]
    gap: float
    noise_floor: float
    best: BestCandidate | None
    chosen: str
    held: tuple[float, float] | None
    model_probabilities: Mapping[str, float]


@dataclass(frozen=True)
class ChannelThreshold(_Record):
    """One calibration channel's own gap (the baseline's relative RMS there), noise floor and
    the threshold applied to it."""

    gap: float
    noise_floor: float
    applied: float


@dataclass(frozen=True)
class Threshold(_Record):
    """The gap threshold: the setting, the noise floor of the channels decided on, the noise
    multiple, the threshold applied and each channel's own."""

    gap_threshold: float
    noise_floor: float
    noise_multiple: float
    applied: float
    channels: Mapping[str, ChannelThreshold]


@dataclass(frozen=True)
class Alternative(_Record):
    """A single candidate within ``bic_margin`` of the chosen model: its BIC difference to it
    and whether it resolves the gap."""

    model: str
    delta_bic: float
    resolved: bool


@dataclass(frozen=True)
class Evaluation(_Record):
    """A model's gap on the calibration trials and on the held-out ones (refitted specimens;
    None without held-out cases). JSON form: ``held_out`` only where there is one."""

    calibration: GapSplit
    held_out: GapSplit | None

    def to_dict(self) -> dict[str, Any]:
        out = {"calibration": self.calibration.to_dict()}
        return out if self.held_out is None else {**out, "held_out": self.held_out.to_dict()}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Evaluation:
        held = data.get("held_out")
        return cls(GapSplit.from_dict(data["calibration"]),
                   None if held is None else GapSplit.from_dict(held))


@dataclass(frozen=True)
class Shrinkage(_Record):
    """The gap before (the baseline) and after (``model``, the chosen one)."""

    model: str
    before: Evaluation
    after: Evaluation


@dataclass(frozen=True)
class ModelCases(_Record):
    """A model's metrics per case (the report's ``after``: the chosen model's)."""

    cases: Mapping[str, CaseMetrics]


@dataclass(frozen=True)
class FittedValues(_Record):
    """A model's values per trial (by name: shared values and its specimen's nuisances, fitted
    or, for a held-out trial, refitted) and the trials' timing offsets: what
    :mod:`cordsim.gap.confirm` simulates."""

    values: Mapping[str, Mapping[str, float]]
    taus: Mapping[str, float]


@dataclass(frozen=True)
class TrialCurves:
    """One trial's data and each reported model at its abscissae (for the figures; not in the
    JSON form)."""

    case: str
    x: np.ndarray
    y: np.ndarray
    models: Mapping[str, np.ndarray]


@dataclass(frozen=True)
class Diagnosis(_Record):
    """The report of one data set (:func:`cordsim.gap.diagnose.diagnose`). JSON form: the
    fields less ``curves``, the answer as ``answer`` (its label), ``answer_kind``,
    ``answer_reason``, ``answer_model`` and ``probability``; read back, it has no curves."""

    data_source: str
    calibration_cases: tuple[str, ...]
    held_out_cases: tuple[str, ...]
    n_trials: int
    where: Where
    ranking: tuple[RankingRow, ...]
    answer: Answer
    mechanism_probabilities: Mapping[str, float]
    model_probabilities: Mapping[str, float]
    cause: str
    cause_reason: str
    best_candidate: str
    threshold: Threshold
    decision_channels: tuple[str, ...]
    scopes: Mapping[str, ScopeVerdict]
    alternatives: tuple[Alternative, ...]
    shrinkage: Shrinkage
    after: ModelCases
    fitted: Mapping[str, FittedValues]
    settings: DiagnosisSettings
    #: the emulators' checks the resolution test read
    #: (:func:`cordsim.gap.diagnose.emulators_from_library`)
    emulator_validation: Mapping[str, Mapping[str, Any]]
    curves: Mapping[str, TrialCurves] | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict[str, Any]:
        out = {f.name: _plain(getattr(self, f.name)) for f in fields(self)
               if f.name not in ("answer", "curves")}
        a = self.answer
        return {**out, "answer": a.label, "answer_kind": a.kind, "answer_reason": a.reason,
                "answer_model": a.model, "probability": a.probability}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Diagnosis:
        answer = Answer(data["answer"], members_of(data["answer"], data["answer_kind"]),
                        data["answer_kind"], data["probability"], data["answer_model"],
                        data["answer_reason"])
        return cls(**_typed_fields(cls, data, skip=("answer", "curves")), answer=answer)


__all__ = ["DURATION_PHASES", "GAP_DECISIONS", "Alternative", "BestCandidate", "CaseMeasures",
           "CaseMetrics", "ChannelGap", "ChannelThreshold", "Diagnosis", "DiagnosisSettings",
           "Evaluation", "FittedValues", "GapSplit", "ModelCases", "ParameterIdentifiability",
           "PhaseDurations", "PhaseGap", "RankingRow", "ScopeVerdict", "Shrinkage",
           "Threshold", "TrialCurves", "Where", "check_setting"]
