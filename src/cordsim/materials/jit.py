"""Compile options of the point-level functions (the laws' kernels and their helpers, which run
once per integration point every cycle) and of the loops over a block of points that call them.

``point``: no reference-counting runtime (NRT), the NumPy error model, and force-inlined by LLVM
into its callers. These functions never allocate; with NRT on, every array view or array pulled
out of a parameter or state tuple costs an atomic incref/decref call pair (55 of the 130 ns of a
QLV update, docs/performance.md), and a function compiled this way cannot create arrays, which
keeps the laws honest about allocation. Under the Python error model every division tests its
divisor and may raise ZeroDivisionError: that branch keeps a loop over points scalar, and the
laws already flag a bad point by NaN (division by zero gives inf/NaN here). Inlining makes the
whole law one straight-line body inside the block loop, which LLVM can vectorise across points.
It is LLVM's inlining (``forceinline``), not Numba's (``inline="always"``, which re-types the
callee inside every caller: one block loop took 100 s to compile that way, 4 s this way), so each
function keeps its own options wherever it is called from.

``shared``: the options of ``point`` without the disk cache, for the bodies that take a law's
parameters whole (the push-forward, the QLV recursion, the effect variants); they are compiled
into, and cached with, each law's kernel.

``block``: a loop over the points of a block (structure-of-arrays inputs and outputs), with the
options of ``point`` but compiled on its own. LLVM vectorises such a loop only after proving at
run time that its arrays do not overlap; every component row of a state array is a separate
stream, so a law with Prony histories needs a few hundred address comparisons per block, above
LLVM's default limit (8), which would leave the loop scalar. The limit is raised here, for this
process, before anything is compiled (the comparisons run once per block of ~100 points, not per
point). ``_nrt`` is a Numba compile option (numba.core.options), pinned with Numba in
environment.lock.
"""

from __future__ import annotations

import llvmlite.binding as llvm
from numba import njit

llvm.set_option("cordsim", "-runtime-memory-check-threshold=4096")
llvm.set_option("cordsim", "-vectorize-memory-check-threshold=4096")

#: compile options of point-level code (also those of overloads that generate it)
POINT_OPTIONS = {"_nrt": False, "error_model": "numpy", "forceinline": True}

#: decorator for point-level law functions: cached, no reference counting, inlined
point = njit(cache=True, **POINT_OPTIONS)

#: decorator for point-level bodies that every law's kernel calls with its whole parameters
#: (:mod:`cordsim.materials.law`): as ``point`` but not cached on its own, so a law defined outside
#: the package never puts its parameter type into a package file's cache index (unreadable
#: wherever that law's module cannot be imported, :mod:`cordsim.materials.dispatch`); each law's
#: cached kernel holds the compiled body
shared = njit(**POINT_OPTIONS)

#: decorator for loops over a block of points that call ``point`` functions
block = njit(cache=True, _nrt=False, error_model="numpy")
