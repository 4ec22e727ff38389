"""Compile-time dispatch from a law's parameter type to its point kernel, and the loop over a
block of points through which the solver calls every law.

A jitted function that takes a kernel as an argument is typed by that dispatcher object, on
which Numba (0.68) cannot key its disk cache: every process compiled the element kernels anew,
10-20 s per simulation job. Instead the loops call :func:`point_update` with the parameters;
Numba resolves it while typing to the kernel :func:`register`-ed for that parameter type
(the engine and the uniaxial driver register each material they are given) and inlines it, so
the loops' signatures hold data types only and are cached. A parameter type belongs to one
kernel: registering another for it raises, so a cached loop can never call the wrong law.

:func:`update_block` evaluates the law at a block of points whose deformation gradients are
given as a structure of arrays; it is the only way the element kernels reach a law. Its loop
body is the whole law inlined (:data:`cordsim.materials.jit.point`), F enters as a nested tuple
of values and the results leave as whole component rows, so LLVM turns the loop into SIMD code
across points for laws written without libm calls and data-dependent loops (the Ogden and QLV
laws; docs/performance.md). Each point's result is the same whether it ran in a vector lane or
in the scalar remainder (no fast-math, no contraction), so results do not depend on how the
points are blocked or threaded.

The cache index of a loop lists every signature it was compiled for, and each process that loads
it unpickles them all: a parameter type defined outside the package (a test's or a user's own
law) would make that index unreadable wherever its module cannot be imported. Loops therefore
keep an uncached twin for such laws (:func:`cacheable` decides).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numba
import numpy as np
from numba import njit
from numba.extending import overload

from cordsim.materials.jit import block

_KERNELS: dict = {}
_CACHEABLE: dict = {}

#: rows of the ``out`` array of :func:`update_block`: Cauchy stress (Voigt), sound speed, energy
OUT_SIGMA, OUT_C, OUT_W = slice(0, 6), 6, 7
N_OUT = 8


def register(params: NamedTuple, kernel: Callable) -> None:
    """Bind the Numba type of ``params`` to ``kernel`` (idempotent for the same pair)."""
    key = numba.typeof(params)
    known = _KERNELS.setdefault(key, kernel)
    if known is not kernel:
        raise ValueError(f"parameter type {key} is already bound to {known.__name__}; a law "
                         f"needs its own parameter type to bind {kernel.__name__}")
    _CACHEABLE[key] = cacheable(params)


def cacheable(params: NamedTuple) -> bool:
    """Whether loops over this law's points may use the disk cache: only for parameter types of
    the package itself (importable by every process that reads the cache), the wrapped ones too
    (a law of elsewhere inside ``QLVParams``)."""
    return type(params).__module__.startswith("cordsim.") and all(
        cacheable(v) for v in params if hasattr(v, "_fields"))


def point_update(p, state, q, F, dt):
    """The contract kernel registered for the type of ``p`` (docs/architecture.md); for jitted
    code only. From Python, call the material's ``kernel`` directly."""
    raise TypeError("point_update is resolved while compiling; call Material.kernel instead")


@overload(point_update, inline="always")
def _point_update(p, state, q, F, dt):
    kernel = _KERNELS.get(p)
    if kernel is None:
        raise numba.errors.TypingError(f"no kernel registered for parameters of type {p}")

    def impl(p, state, q, F, dt):
        return kernel(p, state, q, F, dt)
    return impl


@block
def _block_loop(p, state, first, n, Fs, col, dt, out):
    """Points ``first .. first + n - 1`` of ``state``; point j of the block has the deformation
    gradient ``Fs[:, :, col + j]`` and writes column ``col + j`` of ``out`` (rows
    :data:`N_OUT`). Point and column indices are unsigned so that their address arithmetic is
    affine (no negative-index wrap-around), which LLVM's vectoriser needs to bound the
    accesses."""
    base, c0 = np.uint64(first), np.uint64(col)
    for j in range(n):
        c = c0 + np.uint64(j)
        F = ((Fs[0, 0, c], Fs[0, 1, c], Fs[0, 2, c]),
             (Fs[1, 0, c], Fs[1, 1, c], Fs[1, 2, c]),
             (Fs[2, 0, c], Fs[2, 1, c], Fs[2, 2, c]))
        sigma, sound, w = point_update(p, state, base + np.uint64(j), F, dt)
        out[0, c], out[1, c], out[2, c] = sigma[0], sigma[1], sigma[2]
        out[3, c], out[4, c], out[5, c] = sigma[3], sigma[4], sigma[5]
        out[6, c] = sound
        out[7, c] = w


_block_loop_uncached = njit(_nrt=False, error_model="numpy")(_block_loop.py_func)


def update_block(p, state, first, n, Fs, col, dt, out):
    """The law registered for the type of ``p`` at ``n`` consecutive points from ``first``:
    deformation gradients ``Fs[:, :, col : col + n]``, results into the same columns of ``out``
    (rows :data:`N_OUT`); for jitted code only (the cached or the uncached loop, by
    :func:`cacheable`)."""
    raise TypeError("update_block is resolved while compiling")


@overload(update_block)
def _update_block(p, state, first, n, Fs, col, dt, out):
    if p not in _KERNELS:
        raise numba.errors.TypingError(f"no kernel registered for parameters of type {p}")
    loop = _block_loop if _CACHEABLE[p] else _block_loop_uncached

    def impl(p, state, first, n, Fs, col, dt, out):
        loop(p, state, first, n, Fs, col, dt, out)
    return impl
