"""What every stage of the workflow shares (workflow/rules/common.smk): the warm-up's flag file
(:data:`NUMBA_WARMUP`) and :class:`CommonPlan`, the simulation rules' source hashes and the
configuration files the run merged.

A source hash is a param of each simulation rule: the hash of the sources its results depend on
(:func:`cordsim.source_hash`: the solver, the laws and the scenario that builds the model and
computes the outputs), so that an edit reruns exactly the simulations it can change. The
warm-up's is that of the compiled code, as the Numba cache directory's is
(:data:`cordsim.JIT_SOURCES`): every simulation takes the warm-up as input, so an edit that reran
it would rerun them all.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from cordsim import JIT_SOURCES, source_hash
from cordsim.gap.jobs import SIMULATION_SOURCES as GAP_SIMULATION_SOURCES

#: the flag file of the Numba warm-up, an input of every simulation
NUMBA_WARMUP = "results/.warmup/numba.done"
#: the plotting modules a figure rule is drawn by (cordsim.reporting.plots)
PLOT_MODULES = ("setup", "materials", "indentation", "impact", "studies")
#: the solver and the material laws
_SOLVER = JIT_SOURCES
_SCENARIO = (*_SOLVER, "scenarios/common.py")


@dataclass(frozen=True)
class CommonPlan:
    """What the stages share.

    ``material_hash``: the single-element and fitting rules' (the laws, the fit);
    ``impact_hash``: the impact case's modules (settings, model, run, its metrics; not
    :mod:`cordsim.plan.impact`: the plan reaches the runs as their params);
    ``indentation_hash``: the indentation case's modules (settings, model, run, its metrics; not
    :mod:`cordsim.plan.indentation` nor :mod:`cordsim.validation.indentation`: the plan reaches
    the runs as their params, the comparison reads their results); ``gap_hash``: the gap
    library's and the virtual experiments' sources (:data:`cordsim.gap.jobs.SIMULATION_SOURCES`),
    not the diagnosis modules (fit, stats, where, report ...): like every analysis rule the
    diagnoses follow their scripts, so an edit of those modules is rerun with ``--forcerun
    gap_diagnose_blind`` and no simulation reruns for it; ``jit_hash``: the warm-up's;
    ``plot_hash``: plotting module -> the hash of the module and the plotting modules it imports,
    a figure rule's param, so that an edit there redraws exactly its figures; ``config_files``:
    the files the run merged, the base first, then each ``--configfile`` overlay in order (the
    report's banner and the shipped library's manifest name them)."""

    material_hash: str
    impact_hash: str
    indentation_hash: str
    gap_hash: str
    jit_hash: str
    plot_hash: dict[str, str]
    config_files: list[str]


def config_files(configfiles: Sequence[str | Path], overlays: Sequence[str | Path]) -> list[str]:
    """The configuration files a run merged, relative to the working directory: those of
    ``configfiles`` (every file Snakemake read) that are not ``overlays`` (the ``--configfile``
    files), then the overlays in order."""
    tail = [os.path.relpath(f) for f in overlays]
    return [os.path.relpath(f) for f in configfiles if os.path.relpath(f) not in tail] + tail


def common_plan(configfiles: Sequence[str | Path], overlays: Sequence[str | Path],
                plot_sources: Callable[[str], Sequence[str]]) -> CommonPlan:
    """The shared plan of a run that read ``configfiles``, ``overlays`` the ``--configfile``
    ones (Snakemake's ``workflow.configfiles`` and ``workflow.overwrite_configfiles``);
    ``plot_sources``: plotting module -> the package parts that draw its figures
    (:func:`cordsim.reporting.plots.sources`, which the report's layer holds)."""
    return CommonPlan(
        material_hash=source_hash(*_SOLVER, "fitting/fit.py"),
        impact_hash=source_hash(*_SCENARIO, "scenarios/impact.py", "scenarios/impact_settings.py",
                                "scenarios/impact_model.py", "scenarios/impact_metrics.py",
                                "scenarios/metrics.py", "analysis"),
        indentation_hash=source_hash(*_SCENARIO, "scenarios/indentation.py",
                                     "scenarios/indentation_settings.py",
                                     "scenarios/indentation_model.py",
                                     "scenarios/indentation_metrics.py"),
        gap_hash=source_hash(*GAP_SIMULATION_SOURCES),
        jit_hash=source_hash(*JIT_SOURCES),
        plot_hash={name: source_hash(*plot_sources(name)) for name in PLOT_MODULES},
        config_files=config_files(configfiles, overlays))
