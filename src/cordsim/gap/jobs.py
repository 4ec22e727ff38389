"""What a gap-stage simulation job is made from: the code it runs (:data:`SIMULATION_SOURCES`)
and the parameters a library run is given (:func:`job_params`). The workflow's rules take both
as their jobs' parameters (:mod:`cordsim.plan.common`, :mod:`cordsim.plan.gap`) and a shipped
library's stamp is made of the same (:mod:`cordsim.gap.shipped`), so the two cannot disagree on
what makes a run.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from cordsim import JIT_SOURCES
from cordsim.gap.library import Case, run_settings

#: the package parts whose code a gap-stage simulation's result depends on: the solver and the
#: laws, the scenarios and their metrics, the effects, the design, the run plan and reduction,
#: the trials and the virtual experiments (not this module: it only passes values on)
SIMULATION_SOURCES = (*JIT_SOURCES, "scenarios", "analysis", "gap/effects.py", "gap/space.py",
                      "gap/library.py", "gap/trials.py", "gap/virtual_experiment.py")


#: ``impact`` keys the gap stage's runs do not take: the field output step (they write no
#: frames) and the working precision (they run in float64: the effect variants have no float32
#: form, and a library compares its runs with one another)
NOT_GAP_IMPACT_KEYS = ("field_output_interval_us", "precision")


def impact_section(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The ``impact`` section as the gap stage's runs read it, without
    :data:`NOT_GAP_IMPACT_KEYS` (so that those values rerun none of them)."""
    return {k: v for k, v in cfg["impact"].items() if k not in NOT_GAP_IMPACT_KEYS}


def materials(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The cord and pia materials every gap-stage run is built from."""
    return {"cord": cfg["materials"]["cord"], "pia": cfg["materials"]["pia"]}


def job_params(cfg: Mapping[str, Any], run: Mapping[str, Any]) -> dict[str, Any]:
    """What library run ``run`` (an entry of :func:`cordsim.gap.library.plan`) is computed
    from, its mesh and code aside: its case and point, its channel's section (``impact`` or
    ``indentation``; ``None`` for the other), the ``gap.library`` keys a run of its channel
    reads and the cord and pia materials."""
    channel = Case.from_key(run["case"]).channel
    return {"case": run["case"], "point": run["point"],
            "impact": impact_section(cfg) if channel == "impact" else None,
            "indentation": cfg["indentation"] if channel == "indentation" else None,
            "library": run_settings(cfg["gap"]["library"], [channel]),
            "materials": materials(cfg)}
