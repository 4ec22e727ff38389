"""The finite-element model is the judge: a diagnosis's baseline and its best candidate simulated
at their fitted values, and the gap before and after read from those runs, not the emulators.

The diagnosis fits through emulators, so a cause it names could be an emulator's artefact. For
the report's baseline and its best candidate (``best_candidate``, the model its shrinkage is
of), every case of the data is simulated on the library's mesh (:func:`cordsim.gap.library.run_case`)
at the model's fitted values for that case: the calibration fit's, and for a held-out case its
refitted nuisances; nuisances the fit held fixed keep their fixed value. As in the fit, each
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
from cordsim.gap.emulator import Emulator
from cordsim.gap.fit import discretisation_key, residuals
from cordsim.gap.library import Case
from cordsim.gap.trials import Trial, by_case
from cordsim.gap.where import gap_split

#: the two simulated models of a report: its baseline and its best candidate
ROLES = ("baseline", "candidate")


def model_of(report: Mapping[str, Any], role: str) -> str:
    """The model a role stands for in ``report``."""
    if role not in ROLES:
        raise ValueError(f"role = {role!r}; allowed: {', '.join(ROLES)}")
    return space.BASELINE if role == "baseline" else report["best_candidate"]


def fitted_values(report: Mapping[str, Any], role: str, case: str) -> dict[str, float]:
    """The fitted values of the role's model for ``case`` (effect parameters, nuisances and
    the discretisation amplitude, as the fit holds them)."""
    model = model_of(report, role)
    try:
        return dict(report["fitted"][model]["values"][case])
    except KeyError:
        raise ValueError(f"the report has no fitted values of {model!r} for case {case!r} "
                         f"(cases: {sorted(report['fitted'].get(model, {}).get('values', {}))})"
                         ) from None


def run_point(report: Mapping[str, Any], role: str, case: str,
              nuisance: Mapping[str, tuple[float, float]]) -> dict[str, float]:
    """The library-run point (:func:`cordsim.gap.library.run_case`) of the role's model for
    ``case``: its fitted effect parameters and nuisances over the nuisances' fixed values,
    without the discretisation amplitude (a run is on the library mesh itself)."""
    values = fitted_values(report, role, case)
    return {**space.fixed_nuisances(nuisance),
            **{k: float(v) for k, v in values.items() if not k.startswith(space.DISCRETISATION)}}


@dataclass(frozen=True)
class _Runs:
    """The simulated curves of one model by case, each plus its discretisation mode (for
    :func:`cordsim.gap.fit.residuals`, which reads a model through ``curve``)."""

    curves: Mapping[str, tuple[np.ndarray, np.ndarray]]
    modes: Mapping[str, Emulator]

    def curve(self, case: str, values: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        x, y = self.curves[case]
        mode = self.modes.get(case)
        amplitude = values.get(discretisation_key(Case.from_key(case).channel), 0.0)
        if mode is not None and amplitude:
            y = y + amplitude * mode.predict(values)
        return x, y


def confirmation(trials: Sequence[Trial], report: Mapping[str, Any],
                 curves: Mapping[tuple[str, str], tuple[np.ndarray, np.ndarray]],
                 modes: Mapping[str, Emulator], split_compression: float) -> dict[str, Any]:
    """The gap of the simulated baseline and best candidate (``curves``: (role, case) -> the
    run's (x, y) on the library grid; ``modes``: case -> the discretisation-mode emulator) on
    the calibration and the held-out trials, and the shrinkage, beside the emulated one."""
    groups = by_case(trials)
    res: dict[str, dict[str, np.ndarray]] = {}
    for role in ROLES:
        runs = _Runs({case: curves[(role, case)] for case in groups}, modes)
        taus = report["fitted"][model_of(report, role)]["taus"]
        res[role] = {}
        for case, group in groups.items():
            res[role].update(residuals(runs, group, fitted_values(report, role, case), taus))
    out: dict[str, Any] = {"model": report["best_candidate"],
                           "source": "virtual (finite-element runs at the fitted values)"}
    emulated = report["shrinkage"]
    for part, keys in (("calibration", report["calibration_cases"]),
                       ("held_out", report["held_out_cases"])):
        sel = [t for t in trials if t.case.key in keys]
        if not sel:
            continue
        before, after = (gap_split(sel, res[role], split_compression)["total_rel_rms"]
                         for role in ROLES)
        out[part] = {"before": before, "after": after,
                     "shrinkage": 1.0 - after / before if before > 0 else float("nan"),
                     "emulated_before": emulated["before"][part]["total_rel_rms"],
                     "emulated_after": emulated["after"][part]["total_rel_rms"]}
    return out
