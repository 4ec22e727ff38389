"""The finite-element model is the judge: a diagnosis's baseline and its best candidate simulated
at their fitted values, and the gap before and after read from those runs, not the emulators.

The diagnosis fits through emulators, so a cause it names could be an emulator's artefact. For
the report's baseline and its best candidate (``best_candidate``, the model its shrinkage is
of), every trial of the data is simulated on the library's mesh
(:func:`cordsim.gap.library.run_case`) at the model's fitted values for that trial: the shared
effect parameters and its own specimen's nuisances (refitted for a held-out trial); nuisances
the fit held fixed keep their fixed value. As in the fit, each
run adds the fitted discretisation-mode amplitude times the library's mode emulator (the same
term for both models), so the library mesh's own error is not read as a gap, and each trial
keeps its fitted timing offset. The shrinkage is ``1 - after / before`` of the relative RMS
gap (:func:`cordsim.gap.where.gap_split`) on the calibration cases and on the held-out ones.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from cordsim.gap import space
from cordsim.gap.diagnosis import Diagnosis
from cordsim.gap.emulator import Emulator
from cordsim.gap.fit import discretisation_key, residuals
from cordsim.gap.library import Case
from cordsim.gap.trials import Trial
from cordsim.gap.where import gap_split

#: the two simulated models of a report: its baseline and its best candidate
ROLES = ("baseline", "candidate")


def model_of(report: Diagnosis, role: str) -> str:
    """The model a role stands for in ``report``."""
    if role not in ROLES:
        raise ValueError(f"role = {role!r}; allowed: {', '.join(ROLES)}")
    return space.BASELINE if role == "baseline" else report.best_candidate


def fitted_values(report: Diagnosis, role: str, trial: str) -> dict[str, float]:
    """The fitted values of the role's model for ``trial`` (by name, ``impact_I#1``: effect
    parameters, the specimen's nuisances and the discretisation amplitude, as the fit holds
    them)."""
    model = model_of(report, role)
    values = report.fitted[model].values if model in report.fitted else {}
    if trial not in values:
        raise ValueError(f"the report has no fitted values of {model!r} for trial {trial!r} "
                         f"(trials: {sorted(values)})")
    return dict(values[trial])


def run_point(report: Diagnosis, role: str, trial: str,
              nuisance: Mapping[str, tuple[float, float]]) -> dict[str, float]:
    """The library-run point (:func:`cordsim.gap.library.run_case`) of the role's model for
    ``trial``: its fitted effect parameters and nuisances over the nuisances' fixed values,
    without the discretisation amplitude (a run is on the library mesh itself)."""
    values = fitted_values(report, role, trial)
    return {**space.fixed_nuisances(nuisance),
            **{k: float(v) for k, v in values.items() if not k.startswith(space.DISCRETISATION)}}


@dataclass(frozen=True)
class _Run:
    """One trial's simulated curve plus its discretisation mode (for
    :func:`cordsim.gap.fit.residuals`, which reads a model through ``curve``)."""

    x: np.ndarray
    y: np.ndarray
    mode: Emulator | None

    def curve(self, case: str, values: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        amplitude = values.get(discretisation_key(Case.from_key(case).channel), 0.0)
        if self.mode is not None and amplitude:
            return self.x, self.y + amplitude * self.mode.predict(values)
        return self.x, self.y


def confirmation(trials: Sequence[Trial], report: Diagnosis,
                 curves: Mapping[tuple[str, str], tuple[np.ndarray, np.ndarray]],
                 modes: Mapping[str, Emulator], split_compression: float) -> dict[str, Any]:
    """The gap of the simulated baseline and best candidate (``curves``: (role, trial name) ->
    the run's (x, y) on the library grid; ``modes``: case -> the discretisation-mode emulator)
    on the calibration and the held-out trials, and the shrinkage, beside the emulated one."""
    res: dict[str, dict[str, np.ndarray]] = {}
    for role in ROLES:
        taus = report.fitted[model_of(report, role)].taus
        res[role] = {}
        for t in trials:
            run = _Run(*curves[(role, t.name)], modes.get(t.case.key))
            res[role].update(residuals(run, [t], {t.name: fitted_values(report, role, t.name)},
                                       taus))
    out: dict[str, Any] = {"model": report.best_candidate,
                           "source": "virtual (finite-element runs at the fitted values)"}
    s = report.shrinkage
    for part, keys, emulated in (
            ("calibration", report.calibration_cases, (s.before.calibration, s.after.calibration)),
            ("held_out", report.held_out_cases, (s.before.held_out, s.after.held_out))):
        sel = [t for t in trials if t.case.key in keys]
        if not sel:
            continue
        before, after = (gap_split(sel, res[role], split_compression).total_rel_rms
                         for role in ROLES)
        out[part] = {"before": before, "after": after,
                     "shrinkage": 1.0 - after / before if before > 0 else float("nan"),
                     "emulated_before": emulated[0].total_rel_rms,
                     "emulated_after": emulated[1].total_rel_rms}
    return out
