"""Post-processing for the studies: ratings, grid convergence, trajectory phases, volume fractions.

Pure NumPy/SciPy on plain arrays (no solver, no mesh), so every function can be checked on
hand-computable inputs and used on solver output and digitised experiments alike:

* :mod:`~cordsim.analysis.cora` and :mod:`~cordsim.analysis.iso18571`: objective signal ratings;
* :mod:`~cordsim.analysis.richardson`: Celik et al. (2008) Richardson extrapolation and GCI;
* :mod:`~cordsim.analysis.phases`: loading / rebound / unloading split, fits, trial averages;
* :mod:`~cordsim.analysis.volume_fraction`: volume-weighted value distributions (Figs 12-13);
* :mod:`~cordsim.analysis.curves`: a common uniform time base for any set of curves.
"""

from cordsim.analysis.cora import CoraParameters, CoraRating, cora
from cordsim.analysis.curves import CommonTimeBase, common_time_base
from cordsim.analysis.iso18571 import IsoParameters, IsoRating, iso18571
from cordsim.analysis.phases import (
    PhaseSplit,
    TrialAverage,
    average_trials,
    duration_difference,
    split_phases,
    until_return,
)
from cordsim.analysis.richardson import GciResult, gci, grid_size, observed_order
from cordsim.analysis.volume_fraction import (
    VolumeDistribution,
    cumulative_distribution,
    fraction_at_or_above,
    impact_zone_mask,
)

__all__ = [
    "CommonTimeBase", "CoraParameters", "CoraRating", "GciResult", "IsoParameters", "IsoRating",
    "PhaseSplit", "TrialAverage", "VolumeDistribution", "average_trials", "common_time_base",
    "cora", "cumulative_distribution", "duration_difference", "fraction_at_or_above", "gci",
    "grid_size", "impact_zone_mask", "iso18571", "observed_order", "split_phases",
    "until_return",
]
