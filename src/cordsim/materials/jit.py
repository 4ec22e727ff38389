"""Compile options of the point-level functions: the laws' kernels and their helpers, which run
once per integration point every cycle.

``point`` compiles without Numba's reference-counting runtime (NRT). These functions never
allocate; with NRT on, every array view or array pulled out of a parameter or state tuple costs
an atomic incref/decref call pair, which measured 55 of the 130 ns of a QLV update
(docs/performance.md). ``_nrt`` is a Numba compile option (numba.core.options), pinned with Numba
in environment.lock; a function compiled this way cannot create arrays, which keeps the laws
honest about allocation.
"""

from __future__ import annotations

from numba import njit

#: decorator for point-level law functions: cached, no reference counting
point = njit(cache=True, _nrt=False)
